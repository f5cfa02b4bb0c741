#include "connectivity/candidate_query.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <random>

#include "connectivity/face_table.h"
#include "connectivity/front_queue.h"
#include "gencode.h"
#include "test_points.h"

namespace gencode {
namespace {

// Decoded (kd-ordered) grid points of a generated set, as the connectivity stage sees them.
DecodedMesh decoded_points(const std::vector<double>& p, uint32_t d, uint32_t bits) {
  EncodeResult enc;
  EXPECT_TRUE(encode_points(p.data(), p.size() / d, d, EncodeOptions{bits}, enc));
  DecodedMesh out;
  EXPECT_TRUE(decode(enc.stream.data(), enc.stream.size(), out));
  return out;
}

u128 scaled_distance(const uint32_t* p, const int64_t* centre, int64_t scale, uint32_t d) {
  u128 s = 0;
  for (uint32_t a = 0; a < d; ++a) {
    const int64_t t = scale * int64_t(p[a]) - centre[a];
    s += u128(uint64_t(t < 0 ? -t : t)) * uint64_t(t < 0 ? -t : t);
  }
  return s;
}

// The sum of k random points: a face's barycentre scaled by k.
std::vector<int64_t> random_centre(const DecodedMesh& pts, int64_t k, std::mt19937_64& rng) {
  const uint32_t d = pts.info.grid.dimension;
  std::vector<int64_t> centre(d, 0);
  for (int64_t j = 0; j < k; ++j) {
    const uint32_t* p = pts.grid_coords.data() + (rng() % pts.info.vertex_count) * d;
    for (uint32_t a = 0; a < d; ++a) centre[a] += p[a];
  }
  return centre;
}

void check_against_brute_force(const DecodedMesh& pts, uint32_t seed, int queries) {
  const uint32_t d = pts.info.grid.dimension;
  const size_t n = pts.info.vertex_count;
  CandidateQuery query;
  query.build(pts.grid_coords.data(), n, d, pts.info.grid.bits);
  EXPECT_LE(query.node_count(), 2 * n + 1);
  std::mt19937_64 rng(seed);
  for (int q = 0; q < queries; ++q) {
    const int64_t k = 1 + int64_t(rng() % 4);
    const std::vector<int64_t> centre = random_centre(pts, k, rng);
    // Annulus bounds from the distances of two random points (plus empty and full cases).
    u128 x = scaled_distance(pts.grid_coords.data() + (rng() % n) * d, centre.data(), k, d);
    u128 y = scaled_distance(pts.grid_coords.data() + (rng() % n) * d, centre.data(), k, d);
    if (x > y) std::swap(x, y);
    if (q % 10 == 0) x = 0;
    if (q % 17 == 0) y = ~u128(0);
    std::vector<uint32_t> got, want;
    query.annulus(centre.data(), k, x, y, [&](u128 g, uint32_t i) {
      EXPECT_EQ(g, scaled_distance(pts.grid_coords.data() + size_t(i) * d, centre.data(), k, d));
      got.push_back(i);
    });
    for (uint32_t i = 0; i < n; ++i) {
      const u128 s = scaled_distance(pts.grid_coords.data() + size_t(i) * d, centre.data(), k, d);
      if (s >= x && s < y) want.push_back(i);
    }
    ASSERT_EQ(got, want) << "query " << q;
  }
}

TEST(CandidateQuery, MatchesBruteForce) {
  check_against_brute_force(decoded_points(testing::sphere_points(3000, 1), 3, 12), 1, 300);
  check_against_brute_force(decoded_points(testing::clustered_points(2000, 3, 2), 3, 16), 2, 300);
  check_against_brute_force(decoded_points(testing::uniform_points(800, 2, 3), 2, 10), 3, 300);
  check_against_brute_force(decoded_points(testing::uniform_points(500, 5, 4), 5, 8), 4, 200);
  check_against_brute_force(decoded_points(testing::uniform_points(300, 16, 5), 16, 30), 5, 100);
  check_against_brute_force(decoded_points(testing::uniform_points(400, 1, 6), 1, 30), 6, 200);
  // Three dimensions on a 30-bit grid: the 128-bit path of the d = 3 specialisation.
  check_against_brute_force(decoded_points(testing::uniform_points(500, 3, 7), 3, 30), 7, 200);
}

TEST(CandidateQuery, NarrowArithmeticOnlyWhenEveryDistanceFits) {
  const auto pts = decoded_points(testing::uniform_points(50, 3, 8), 3, 30);
  CandidateQuery query;
  query.build(pts.grid_coords.data(), pts.info.vertex_count, 3, 30);
  const int64_t small[3] = {1, 2, 3};
  EXPECT_TRUE(query.narrow_enough(small, 2));   // 3 * (2 * 2^30)^2 = 0.75 * 2^64
  EXPECT_FALSE(query.narrow_enough(small, 3));  // 3 * (3 * 2^30)^2 > 2^64
  EXPECT_FALSE(query.narrow_enough(small, 4));
  const int64_t big[3] = {int64_t(1) << 32, 0, -(int64_t(1) << 32)};
  EXPECT_FALSE(query.narrow_enough(big, 1));  // |centre| rules: 3 * 2^64
  const int64_t negative[3] = {0, -(int64_t(1) << 31), 5};
  EXPECT_FALSE(query.narrow_enough(negative, 1));  // x - centre reaches 2^30 + 2^31
  const auto fine_pts = decoded_points(testing::uniform_points(50, 3, 9), 3, 12);
  CandidateQuery fine;
  fine.build(fine_pts.grid_coords.data(), fine_pts.info.vertex_count, 3, 12);
  EXPECT_TRUE(fine.narrow_enough(small, 1024));  // 3 * 2^44
  EXPECT_FALSE(fine.narrow_enough(big, 1));
}

// Runs body(query, q, k, centre, rng) for `queries` random query centres (the sum of k random
// points, k = 1..3) over a CandidateQuery built on pts.
template <class Body>
void for_random_centres(const DecodedMesh& pts, uint32_t seed, int queries, Body&& body) {
  CandidateQuery query;
  query.build(pts.grid_coords.data(), pts.info.vertex_count, pts.info.grid.dimension, pts.info.grid.bits);
  std::mt19937_64 rng(seed);
  for (int q = 0; q < queries; ++q) {
    const int64_t k = 1 + int64_t(rng() % 3);
    const std::vector<int64_t> centre = random_centre(pts, k, rng);
    body(query, q, k, centre, rng);
  }
}

// nearest() against a brute-force sort, with a rejection rule; also counts the balls the grid
// answered, so that both paths are exercised.
void check_nearest(const DecodedMesh& pts, uint32_t seed, int queries, size_t* grid_answers) {
  const uint32_t d = pts.info.grid.dimension;
  const size_t n = pts.info.vertex_count;
  for_random_centres(
      pts, seed, queries,
      [&](CandidateQuery& query, int q, int64_t k, const std::vector<int64_t>& centre, std::mt19937_64& rng) {
    // Small balls (the grid's) and large ones (the kd-tree's).
    u128 hi = scaled_distance(pts.grid_coords.data() + (rng() % n) * d, centre.data(), k, d);
    if (q % 2) hi /= 64 * (1 + rng() % 64);
    if (q % 13 == 0) hi = ~u128(0);
    const uint32_t count = 1 + uint32_t(rng() % 12), modulus = 2 + uint32_t(rng() % 5);
    auto reject = [&](uint32_t i) { return i % modulus == 0; };
    std::vector<std::pair<u128, uint32_t>> want;
    for (uint32_t i = 0; i < n; ++i) {
      const u128 g = scaled_distance(pts.grid_coords.data() + size_t(i) * d, centre.data(), k, d);
      if (g < hi && !reject(i)) want.push_back({g, i});
    }
    std::sort(want.begin(), want.end());
    want.resize(std::min<size_t>(want.size(), count));
    std::pair<u128, uint32_t> got[CandidateQuery::kMaxNearest];
    const uint32_t kept = query.nearest(centre.data(), k, hi, count, reject, got);
    ASSERT_EQ(kept, want.size()) << "query " << q;
    for (uint32_t j = 0; j < kept; ++j) ASSERT_TRUE(got[j] == want[j]) << "query " << q << " place " << j;
    auto ignore = [](u128, uint32_t) {};
    if (grid_answers) *grid_answers += query.ball_in_grid(centre.data(), k, hi, ignore);
    // The same with the rule as data (what the grid's lanes apply 8 points at a time): a face's
    // vertices, an extra vertex and a bit set of closed vertices, about a third of them.
    std::vector<uint8_t> closed(n / 8 + 3, 0);
    for (uint32_t i = 0; i < n; ++i)
      if (rng() % 3 == 0) closed[i >> 3] |= uint8_t(1u << (i & 7));
    const uint32_t face[3] = {uint32_t(rng() % n), uint32_t(rng() % n), uint32_t(rng() % n)};
    CandidateQuery::Exclusion exclusion;
    exclusion.vertices = face;
    exclusion.count = uint32_t(k);
    if (q % 3 != 0) exclusion.extra = uint32_t(rng() % n);
    if (q % 4 != 0) exclusion.closed = closed.data();
    want.clear();
    for (uint32_t i = 0; i < n; ++i) {
      const u128 g = scaled_distance(pts.grid_coords.data() + size_t(i) * d, centre.data(), k, d);
      bool out = i == exclusion.extra || (exclusion.closed && ((closed[i >> 3] >> (i & 7)) & 1));
      for (int64_t j = 0; j < k; ++j) out = out || face[j] == i;
      if (g < hi && !out) want.push_back({g, i});
    }
    std::sort(want.begin(), want.end());
    want.resize(std::min<size_t>(want.size(), count));
    const uint32_t excluded_kept = query.nearest(centre.data(), k, hi, count, exclusion, got);
    ASSERT_EQ(excluded_kept, want.size()) << "query " << q << " with an Exclusion";
    for (uint32_t j = 0; j < excluded_kept; ++j)
      ASSERT_TRUE(got[j] == want[j]) << "query " << q << " place " << j << " with an Exclusion";
      });
}

TEST(CandidateQuery, NearestMatchesBruteForceOnBothPaths) {
  size_t grid = 0;
  check_nearest(decoded_points(testing::sphere_points(3000, 1), 3, 12), 11, 400, &grid);
  check_nearest(decoded_points(testing::clustered_points(2000, 3, 2), 3, 16), 12, 300, &grid);
  check_nearest(decoded_points(testing::uniform_points(800, 2, 3), 2, 10), 13, 300, &grid);
  EXPECT_GT(grid, 100u);  // the grid answers small balls
  check_nearest(decoded_points(testing::uniform_points(500, 5, 4), 5, 8), 14, 200, nullptr);
  check_nearest(decoded_points(testing::uniform_points(500, 3, 7), 3, 30), 15, 200, nullptr);
  check_nearest(decoded_points(testing::uniform_points(300, 16, 5), 16, 30), 16, 100, nullptr);
}

// The prior-4 search walks an annulus in (G, i) order: nearest_first's order must be the grid
// ball's points in [lo, hi) sorted by (G, i) (what the decoder uses for small annuli).
void check_annulus_order(const DecodedMesh& pts, uint32_t seed, int queries, size_t& grid_answers) {
  const uint32_t d = pts.info.grid.dimension;
  const size_t n = pts.info.vertex_count;
  for_random_centres(
      pts, seed, queries,
      [&](CandidateQuery& query, int q, int64_t k, const std::vector<int64_t>& centre, std::mt19937_64& rng) {
    u128 lo = scaled_distance(pts.grid_coords.data() + (rng() % n) * d, centre.data(), k, d) / (1 + rng() % 256);
    u128 hi = lo * (1 + rng() % 4) + rng() % 3;
    if (q % 7 == 0) lo = 0;
    std::vector<std::pair<u128, uint32_t>> walked, from_grid;
    query.nearest_first(centre.data(), k, lo, hi, [&](u128 g, uint32_t i) {
      walked.push_back({g, i});
      return true;
    });
    auto collect = [&](u128 g, uint32_t i) {
      if (g >= lo) from_grid.push_back({g, i});
    };
    if (!query.ball_in_grid(centre.data(), k, hi, collect)) return;
    ++grid_answers;
    std::sort(from_grid.begin(), from_grid.end());
    ASSERT_EQ(walked.size(), from_grid.size()) << "query " << q;
    for (size_t j = 0; j < walked.size(); ++j)
      ASSERT_TRUE(walked[j] == from_grid[j]) << "query " << q << " place " << j;
      });
}

TEST(CandidateQuery, GridAnnulusSortedIsTheWalkOrder) {
  size_t grid = 0;
  check_annulus_order(decoded_points(testing::sphere_points(3000, 1), 3, 12), 21, 400, grid);
  check_annulus_order(decoded_points(testing::clustered_points(2000, 3, 2), 3, 16), 22, 300, grid);
  check_annulus_order(decoded_points(testing::clustered_points(2000, 3, 2), 3, 6), 23, 300, grid);  // coincident points
  check_annulus_order(decoded_points(testing::uniform_points(800, 2, 3), 2, 10), 24, 300, grid);
  EXPECT_GT(grid, 400u);
}

TEST(CandidateQuery, CoincidentPointsAndEdgeCases) {
  std::vector<double> p;
  for (int i = 0; i < 40; ++i) p.insert(p.end(), {1.0, 1.0, 1.0});
  for (int i = 0; i < 40; ++i) p.insert(p.end(), {double(i % 5), 0.0, 2.0});
  const auto pts = decoded_points(p, 3, 12);
  check_against_brute_force(pts, 7, 200);
  check_nearest(pts, 8, 200, nullptr);
  CandidateQuery query;
  query.build(pts.grid_coords.data(), pts.info.vertex_count, 3, 12);
  const int64_t centre[3] = {0, 0, 0};
  size_t count = 0;
  query.annulus(centre, 1, 5, 5, [&](u128, uint32_t) { ++count; });  // empty annulus
  EXPECT_EQ(count, 0u);
  CandidateQuery empty;
  empty.build(nullptr, 0, 3, 12);
  empty.annulus(centre, 1, 0, ~u128(0), [&](u128, uint32_t) { ++count; });
  EXPECT_EQ(count, 0u);
}

TEST(FrontQueue, LargestKeyFirstTiesInPushOrder) {
  FrontQueue q;
  const uint64_t keys[] = {5, 9, 5, 1, 9, 9, 0, 5};
  for (uint32_t i = 0; i < 8; ++i) q.push(keys[i], i);
  std::vector<uint32_t> order;
  while (!q.empty()) order.push_back(q.pop());
  EXPECT_EQ(order, (std::vector<uint32_t>{1, 4, 5, 0, 2, 7, 3, 6}));
}

// FrontQueue against a brute-force search: faces pushed from `first` on, with keys from key_of.
template <class Key>
void check_interleaved(uint32_t first, Key&& key_of) {
  std::mt19937 rng(3);
  FrontQueue q;
  std::vector<std::pair<uint64_t, uint32_t>> pending;  // (key, push index)
  uint32_t next = first;
  for (int step = 0; step < 20000; ++step) {
    if (pending.empty() || rng() % 3 != 0) {
      const uint64_t key = key_of(rng);
      q.push(key, next);
      pending.push_back({key, next++});
    } else {
      auto best = pending.begin();
      for (auto it = pending.begin(); it != pending.end(); ++it)
        if (it->first > best->first || (it->first == best->first && it->second < best->second)) best = it;
      ASSERT_EQ(q.pop(), best->second);
      pending.erase(best);
    }
  }
  EXPECT_EQ(q.size(), pending.size());
}

TEST(FrontQueue, InterleavedPushPopMatchesAStableSort) {
  check_interleaved(0, [](std::mt19937& rng) { return uint64_t(rng() % 50); });
  // Monotone keys (a bit length, then 32 bits) with many ties.
  check_interleaved(0, [](std::mt19937& rng) { return (uint64_t(1 + rng() % 3) << 32) | (rng() % 4); });
}

// The packed entries (faces below 2^24, keys below 2^40) turn into wide ones mid-way, when a
// face or a key does not fit: the same order throughout.
TEST(FrontQueue, PackedAndWideEntriesPopAlike) {
  check_interleaved((1u << 24) - 9000, [](std::mt19937& rng) { return uint64_t(rng() % 50); });
  check_interleaved(0, [](std::mt19937& rng) {
    return rng() % 5000 == 0 ? (uint64_t(1) << 40) + rng() % 3 : (uint64_t(rng() % 64) << 34) | (rng() % 3);
  });
}

// FaceTable with and without the local homes (vertex_count), through growth, against a map:
// random triangles' edges, and a fan piling thousands of edges on vertex 0 (a flooding stream)
// and on the last vertex, whose local runs overflow into the hashed slots.
TEST(FaceTable, LocalHomesFindEveryFaceOnce) {
  for (size_t vertex_count : {size_t(0), size_t(5000)}) {
    FaceTable table;
    table.reset(2, 16, vertex_count);  // grows many times
    std::map<std::pair<uint32_t, uint32_t>, uint32_t> ids;
    std::mt19937 rng(7);
    auto add = [&](uint32_t a, uint32_t b) {
      const uint32_t face[2] = {a, b};
      uint32_t sorted[2];
      bool created = false;
      const uint32_t id = table.find_or_insert(face, sorted, created);
      const auto key = std::make_pair(std::min(a, b), std::max(a, b));
      const auto it = ids.find(key);
      ASSERT_EQ(created, it == ids.end());
      if (created) {
        EXPECT_EQ(id, uint32_t(ids.size()));
        ids[key] = id;
      } else {
        EXPECT_EQ(id, it->second);
      }
      EXPECT_EQ(sorted[0], key.first);
      EXPECT_EQ(sorted[1], key.second);
    };
    for (uint32_t i = 0; i < 20000; ++i) {
      const uint32_t a = rng() % 5000, b = rng() % 5000;
      if (a != b) add(a, b);
      if (i % 3 == 0) add(0, 1 + i % 4999);  // the fan around vertex 0
      if (i % 5 == 0) add(4999, i % 4999);   // and around the last vertex
    }
    for (const auto& [key, id] : ids) {
      const uint32_t sorted[2] = {key.first, key.second};
      EXPECT_EQ(table.find_sorted(sorted), id);
    }
    const uint32_t absent[2] = {1, 1};
    EXPECT_EQ(table.find_sorted(absent), UINT32_MAX);
    EXPECT_EQ(table.size(), ids.size());
  }
}

}  // namespace
}  // namespace gencode
