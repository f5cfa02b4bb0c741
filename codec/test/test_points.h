// Generated point sets shared by the codec tests.
#pragma once

#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

namespace gencode::testing {

inline std::vector<double> uniform_points(size_t n, uint32_t d, uint32_t seed, double scale = 1.0) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-scale, scale);
  std::vector<double> p(n * d);
  for (double& x : p) x = u(rng);
  return p;
}

inline std::vector<double> clustered_points(size_t n, uint32_t d, uint32_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0, 1);
  std::uniform_int_distribution<int> c(0, 4);
  std::vector<double> centers = uniform_points(5, d, seed + 1, 100.0);
  std::vector<double> p(n * d);
  for (size_t i = 0; i < n; ++i) {
    const int k = c(rng);
    for (uint32_t a = 0; a < d; ++a) p[i * d + a] = centers[k * d + a] + 0.5 * g(rng);
  }
  return p;
}

// Points on a unit sphere (a 2-manifold in R^3), as a scan would sample it.
inline std::vector<double> sphere_points(size_t n, uint32_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0, 1);
  std::vector<double> p(n * 3);
  for (size_t i = 0; i < n; ++i) {
    double v[3] = {g(rng), g(rng), g(rng)};
    const double r = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]) + 1e-300;
    for (int a = 0; a < 3; ++a) p[i * 3 + a] = v[a] / r;
  }
  return p;
}

}  // namespace gencode::testing
