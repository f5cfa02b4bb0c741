#!/usr/bin/env python3
"""Writes the fixtures that pin the spec points of issue 15 (extension_spec/bitstream.md), without
touching any other fixture: run from the repo root after a build,
    python3 conformance/generators/make_spec_fixtures.py build/gltf_tool/gencode
Each fixture is named in the spec paragraph it pins. Some are written by the reference encoder,
others are committed streams edited at the byte level (a new label, bytes added to a coded part,
an appended ancillary section, a shortened coded part), with their section table rebuilt. Like
every fixture they pin the format: rerun only for a deliberate format change."""
import math, os, random, struct, subprocess

from fixture_files import Fixtures, arguments, conformance

gencode, out = arguments(__doc__)
fixtures = Fixtures(gencode, out)
streams = os.path.join(conformance, "streams")  # the committed fixtures, read
tmp = fixtures.tmp
rng = random.Random(15)


# --- Writing fixtures (as make_fixtures.py does) ---------------------------------------------
def encode(name, points, dim, bits, extra=(), cells=None):
    node = os.path.join(tmp, name + ".node")
    with open(node, "w") as f:
        f.write(f"{len(points)} {dim} 0 0\n")
        for i, p in enumerate(points):
            f.write(f"{i} " + " ".join(repr(float(x)) for x in p) + "\n")
    if cells:
        with open(node[:-5] + ".ele", "w") as f:
            f.write(f"{len(cells)} {len(cells[0])} 0\n")
            for i, c in enumerate(cells):
                f.write(f"{i} " + " ".join(str(v) for v in c) + "\n")
    out = os.path.join(tmp, name + ".gnc")
    # These fixtures pin the classic method (the mixed ones: make_mixed_fixtures.py), and were
    # written before the checksum section: without it, unless `extra` asks for it.
    checksum = [] if "--checksum" in extra else ["--no-checksum"]
    extra = [e for e in extra if e != "--checksum"]
    subprocess.run([gencode, "encode", node, out, "--bits", str(bits), "--method", "classic", "--quiet", *checksum,
                    "--binary64-grids", *extra], check=True)
    return open(out, "rb").read()


dump = fixtures.dump


def valid(name, data, same_as=None):
    text = fixtures.valid("streams", name, data)
    if same_as is not None:  # an edited stream must decode exactly as the one it was made from
        def content(t):  # the dump without its version line (the label may differ)
            return [line for line in t.split(b"\n") if not line.startswith(b"version ")]
        assert content(text) == content(dump(os.path.join(streams, "valid", same_as + ".gnc"))), name


def invalid(name, data, expect):
    fixtures.invalid("streams", name, data, expect)


def committed(name):
    return open(os.path.join(streams, "valid", name + ".gnc"), "rb").read()


# The container, parsed and rebuilt.
from stream_container import CHECKSUM, build, crc32c, parse, read_varint, varint, with_checksum  # noqa: E402


def with_unread_coded_bytes(payload, coded_size_at, extra):
    """The payload with `extra` appended to its coded part: coded_size is the varint at
    coded_size_at, and the coded part follows it."""
    size, start = read_varint(payload, coded_size_at)
    end = start + size
    return payload[:coded_size_at] + varint(size + len(extra)) + payload[start:end] + extra + payload[end:]


# --- Container and versioning ----------------------------------------------------------------
# Point 16: features are not gated by the version label. A 0.4 stream (connectivity method 1,
# prior 4) relabelled 0.2 decodes as it is.
def grid_triangles(side):
    """Two triangles a square of a side x side grid of vertices (row-major)."""
    cells = []
    for y in range(side - 1):
        for x in range(side - 1):
            a = y * side + x
            cells += [[a, a + 1, a + side + 1], [a, a + side + 1, a + side]]
    return cells


grid = [[x, y, 0.1 * ((x * 7 + y * 3) % 5)] for y in range(6) for x in range(6)]
grid_cells = grid_triangles(6)
packed = encode("grid", grid, 3, 12, cells=grid_cells)
head, sections = parse(packed)
assert dict(sections)[2][0] == 1, "the current encoder writes connectivity method 1"
valid("grid_surface_delaunay_prior_method_1", packed)
relabelled = bytearray(packed)
relabelled[5] = 2
valid("version_0_2_label_with_0_4_features", bytes(relabelled), same_as="grid_surface_delaunay_prior_method_1")

# Ancillary sections (types 64 and above) are skipped: one of type 64 and one of type 300 (a
# two-byte varint type), before and after the others.
head, sections = parse(committed("format_0_2_sphere_300"))
valid("ancillary_sections_skipped",
      build(head, [(64, b"\x01\x02\x03")] + sections + [(300, b"")]), same_as="format_0_2_sphere_300")

# --- The checksum section (type 65, CRC-32C) ---------------------------------------------------
# Valid: a committed stream with a checksum section appended decodes as before; a stream the
# encoder wrote with its default checksum (method 1 connectivity, the same content as the
# fixture without it); a stream of every attribute kind, its checksum after an ancillary section
# of another type.
head, sections = parse(committed("format_0_2_sphere_300"))
valid("checksum_sphere_300", with_checksum(head, sections), same_as="format_0_2_sphere_300")
valid("checksum_grid_surface_method_1", encode("grid_checked", grid, 3, 12, ("--checksum",), cells=grid_cells),
      same_as="grid_surface_delaunay_prior_method_1")
head, sections = parse(committed("format_0_3_attributes_every_kind"))
valid("checksum_after_ancillary_section_attributes_every_kind",
      with_checksum(head, sections + [(300, b"\x07")]), same_as="format_0_3_attributes_every_kind")
# Invalid: the stored value, a payload byte, the header (a version label that is valid without
# the check) changed; the check section truncated to 3 bytes or grown to 5; the checksum not last,
# or twice; the stream's last byte dropped.
head, sections = parse(committed("format_0_2_sphere_300"))
good = with_checksum(head, sections)
damaged = bytearray(good)
damaged[-1] ^= 0x01
invalid("checksum_mismatch_stored_value", bytes(damaged), "checksum mismatch")
damaged = bytearray(good)
damaged[len(good) // 2] ^= 0x20  # a geometry byte
invalid("checksum_mismatch_geometry_byte", bytes(damaged), "checksum mismatch")
damaged = bytearray(good)
damaged[5] = 0  # version 0.0: a valid label, so only the checksum refuses it
invalid("checksum_mismatch_version_label", bytes(damaged), "checksum mismatch")
crc = crc32c(build(head, sections + [(CHECKSUM, b"")])).to_bytes(4, "little")
invalid("checksum_section_truncated_3_bytes", build(head, sections + [(CHECKSUM, crc[:3])]), "not 4")
invalid("checksum_section_5_bytes", build(head, sections + [(CHECKSUM, crc + b"\0")]), "not 4")
invalid("checksum_section_not_last", build(head, [(CHECKSUM, crc)] + sections), "not the last section")
invalid("checksum_section_twice", with_checksum(head, sections + [(CHECKSUM, crc)]), "not the last section")
invalid("checksum_stream_truncated", good[:-1], "truncated stream")

# --- Entropy coder and trailing bytes (points 9 and 10) ---------------------------------------
# The range decoder reads its 4 initial bytes even when no coded bit follows: an empty point set
# whose geometry section's coded part holds 3 bytes is an overrun.
head, sections = parse(committed("format_0_2_empty_3d"))
(t, geometry), = sections
assert geometry[0] == 0 and geometry[2] == 4, "method 0, context levels, coded_size 4"
invalid("empty_geometry_coded_part_3_bytes",
        build(head, [(t, geometry[:2] + b"\x03" + geometry[3:6])]), "geometry section is truncated")
# Bytes of a coded part that the range decoder never reads are ignored (geometry, and method 0's
# connectivity section); bytes after the raw part are not (make_fixtures.py: trailing_byte).
head, sections = parse(committed("format_0_2_sphere_300"))
(t, geometry), = sections
valid("sphere_300_coded_part_with_unread_bytes",
      build(head, [(t, with_unread_coded_bytes(geometry, 2, b"\xA5\x5A"))]), same_as="format_0_2_sphere_300")
head, sections = parse(committed("format_0_2_grid_surface_with_boundary"))
conn = dict(sections)[2]
assert conn[0] == 0 and conn[3] in (0, 1, 2), "method 0, one cell-count byte, range byte without step"
# method, cell_size, cell_count (1 byte for 50 cells), range, topology, prior, irregular_count
# (1 byte), then coded_size.
conn = with_unread_coded_bytes(conn, 7, b"\x00\xFF")
valid("format_0_2_connectivity_coded_part_with_unread_bytes",
      build(head, [(t, conn if t == 2 else p) for t, p in sections]), same_as="format_0_2_grid_surface_with_boundary")

# --- Connectivity ----------------------------------------------------------------------------
# Point 4: method 1's seeds, p is the previous seed's first vertex before its swap bit. Disjoint
# triangles of both orientations: every triangle is a seed, and about half the swap bits are 1.
tri_pts, tri_cells = [], []
for i in range(40):
    cx, cy = (i % 8) * 10.0, (i // 8) * 10.0
    base = len(tri_pts)
    tri_pts += [[cx + rng.uniform(0, 3), cy + rng.uniform(0, 3), rng.uniform(0, 1)] for _ in range(3)]
    cell = [base, base + 1, base + 2]
    rng.shuffle(cell)
    tri_cells.append(cell)
valid("seeds_swapped_in_many_components", encode("seeds", tri_pts, 3, 12, cells=tri_cells))

# Point 8: with circumradius ranges a k = 1 cell whose apex coincides with the face's vertex is
# degenerate (no range, coded raw) and no candidate. A curve along the x axis of a 4-bit grid
# whose vertices come in coincident groups of 10, one grid step apart: each face's near list is
# filled by its coincident copies, so its edge to the next group (G = 1: range 0) is coded by a
# rank in range 0, counted without the copies.
curve_pts, curve_cells = [], []
for g in range(16):
    for _ in range(10):
        curve_pts.append([float(g), 0.0, 0.0])
for g in range(15):
    for c in range(10):
        curve_cells.append([g * 10 + c, (g + 1) * 10 + (c * 3) % 10])
valid("curve_coincident_candidates_circumradius_ranges",
      encode("curve_coincident", curve_pts, 3, 4, ("--range", "circumradius"), cells=curve_cells))

# Points 6 and 7: irregular cells are not attached and do not make their vertices closed. A
# manifold surface (the manifold prior) with degenerate triangles on interior vertices, which the
# front must still reach as apexes.
irregular_cells = grid_cells + [[7, 7, 8], [14, 14, 14], [21, 22, 21]]
manifold = encode("grid_irregular", grid, 3, 12, cells=irregular_cells)
head, sections = parse(manifold)
conn = dict(sections)[2]
assert conn[0] == 1 and conn[3] & 1, "method 1 with the manifold prior"
valid("grid_surface_manifold_with_irregular_cells", manifold)

# Prior 4 with the general topology on triangles (a face of three cells), with irregular cells:
# method 1's vertex indices as bypass bits.
book = [[0, 0, 0], [0, 0, 1], [1, 0, 0], [-1, 0, 0], [0, 1, 0], [3, 3, 3], [0.5, 0.5, 2]]
book_cells = [[0, 1, 2], [1, 0, 3], [0, 1, 4], [2, 2, 3], [1, 2, 6], [6, 6, 5]]
book_stream = encode("book4", book, 3, 12, cells=book_cells)
conn = dict(parse(book_stream)[1])[2]
assert conn[0] == 1 and not conn[3] & 1 and (conn[3] >> 1) & 7 == 4, "method 1, general, prior 4"
valid("book_nonmanifold_delaunay_prior_irregular_cells", book_stream)

# Point 5: the Delaunay apex search starts at g0, the largest G of the near list (its 8th entry in
# (G, v) order before the prior's reordering), and stops before its 513th visit. On a 12-bit grid
# (step 1): the edge ab, its first triangle's apex c below it, the apex w above at G = 10^6 (under
# 8 N = 1.28 * 10^6), a vertex at the edge's midpoint (G = 0, collinear: degenerate, so last after
# the reordering) and 512 unused vertices below the edge, at distances 150 to 499 from the
# midpoint. The search from ab visits 507 vertices up to w (the cloud past the near list, and
# c): w is found. Starting from the G of the reordered list's last entry instead (the midpoint's
# 0) adds 10 visits (the list and a, b), and the search would stop before w.
a, b, c, w, mid = (1948, 2000), (2148, 2000), (1900, 1800), (2048, 2500), (2048, 2000)


def below_the_edge(count, seed):
    """The points: a, b, c, w, the midpoint, two far corners, and `count` unused vertices below the
    edge at distinct G from the midpoint, 150 to 499 away."""
    cloud, seen, cloud_rng = [], {0, 4 * 500 * 500}, random.Random(seed)
    while len(cloud) < count:
        x, y = cloud_rng.randint(mid[0] - 499, mid[0] + 499), cloud_rng.randint(mid[1] - 499, mid[1] - 1)
        g = 4 * ((x - mid[0]) ** 2 + (y - mid[1]) ** 2)
        if 4 * 150 ** 2 <= g < 4 * 499 ** 2 and g not in seen and (x, y) not in (a, b, c):
            seen.add(g)
            cloud.append((x, y))
    return [[x, y, 0.0] for x, y in [a, b, c, w, mid, (0, 2000), (4095, 2000)] + cloud]


valid("delaunay_search_cap_from_the_largest_g", encode("cap", below_the_edge(512, 5), 3, 12, cells=[[0, 1, 2], [1, 0, 3]]))

# The same with 700 unused vertices: the search stops at its cap, the 513th visit, before w, so w
# is not the face's Delaunay apex (the 'another' bit's context row and the near list's order
# follow from that), and the encoder names w by its range and rank. A decoder without the cap
# finds w and decodes the cells differently.
valid("delaunay_search_stops_at_its_cap",
      encode("cap_reached", below_the_edge(700, 6), 3, 12, cells=[[0, 1, 2], [1, 0, 3]]))

# Escapes. A seed whose second vertex has rank 4095 or more by distance from its first: 4200
# unused vertices around the first, the other two far away (seed escape, a vertex index). In
# circumradius ranges, an apex whose cell is degenerate (here collinear with the face) and not in
# the near list is coded raw (the raw-apex escape): 12 unused vertices closer to the face.
esc_rng = random.Random(4095)
esc_pts = [[0.0, 0.0, 0.0], [100.0, 3.0, 0.0], [100.0, 0.0, 5.0]]
esc_pts += [[esc_rng.uniform(0, 2), esc_rng.uniform(0, 2), esc_rng.uniform(0, 2)] for _ in range(4200)]
valid("seed_escape_rank_4095", encode("seed_escape", esc_pts, 3, 12, cells=[[0, 1, 2]]))
raw_pts = [[0.0, 0.0, 0.0], [10.0, 0.0, 0.0], [5.0, -4.0, 0.0], [16.0, 0.0, 0.0]]
raw_pts += [[5.0 + esc_rng.uniform(-3, 3), esc_rng.uniform(0.5, 3), 0.0] for _ in range(12)]
valid("raw_apex_degenerate_cell_circumradius_ranges",
      encode("raw_apex", raw_pts, 3, 12, ("--range", "circumradius"), cells=[[0, 1, 2], [1, 0, 3]]))

# The face key keeps 32 bits after x's leading one (x = the face's largest squared edge, here
# about 2^40 on a 22-bit grid of step 1): two edges whose x differ by 9 have equal keys, so the
# front pops the one pushed first, not the longer. The seed (v, p, q) is the only cell of v, the
# grid's first decoded vertex but one (so the encoder starts there); across pq the cell
# T = (q, p, r), whose new faces pr and rq tie, with a cell across each. Of the two variants (pr
# or rq the longer), the fixture keeps the one where the face T pushes first is the shorter, so
# that a decoder that compares whole lengths decodes the two cells in the other order and fails.
def cell_order_in_dump(text, marks):
    """The positions, in decoded cell order, of the cells holding each vertex of `marks` (grid
    coordinates)."""
    lines = text.decode().split("\n")
    verts = [tuple(int(x) for x in l.split()[1:4]) for l in lines if l.startswith("v ")]
    cells = [[int(x) for x in l.split()[1:]] for l in lines if l.startswith("c ")]
    return [next(i for i, c in enumerate(cells) if any(verts[v] == m for v in c)) for m in marks]


side, half = (1 << 22) - 1, 1 << 19
for longer in ("rq", "pr"):
    r = (3 << 20, 1 << 20)
    p = (r[0] - (1 << 20), r[1] - (3 if longer == "pr" else 0))
    q = (r[0] - (3 if longer == "rq" else 0), r[1] + (1 << 20))
    v, u, w = (1000, 1000), (r[0] - half, r[1] - half), (r[0] + half, r[1] + half)
    pts = [v, p, q, r, u, w, (0, 0), (side, 0)]  # the last two unused: origin 0, step 1
    stream = encode("key33_" + longer, [[x, y, 0.0] for x, y in pts], 3, 22,
                    cells=[[0, 1, 2], [2, 1, 3], [3, 1, 4], [2, 3, 5]])
    path = os.path.join(tmp, "key33.gnc")
    open(path, "wb").write(stream)
    text = dump(path)
    assert b"step 0x1p+0" in text, "a grid of step 1"
    seed_at, t_at, u_at, w_at = cell_order_in_dump(text, [v + (0,), r + (0,), u + (0,), w + (0,)])
    assert (seed_at, t_at) == (0, 1), "the seed, then T"
    # The shorter edge's cell (pr: u, rq: w) decoded first means its face was pushed first.
    if (u_at < w_at) == (longer == "rq"):
        valid("face_key_33_bit_truncation_pops_the_first_pushed", stream)
        break
else:
    raise SystemExit("no variant pops the shorter of two equal-key faces first")

# Prior 4 with the general topology on tetrahedra (faces of k = 3 vertices): three tetrahedra on
# one triangle, and two more around them.
tet_pts = [[0, 0, 0], [4, 0, 0], [0, 4, 0], [1, 1, 3], [1, 1, -3], [-3, -2, 1], [3, 3, 3], [0.5, 3, -2]]
tet_cells = [[0, 1, 2, 3], [1, 0, 2, 4], [0, 1, 2, 5], [1, 2, 3, 6], [0, 2, 4, 7]]
tet_stream = encode("tets_general", tet_pts, 3, 12, cells=tet_cells)
conn = dict(parse(tet_stream)[1])[2]
assert conn[0] == 1 and conn[1] == 4 and not conn[3] & 1 and (conn[3] >> 1) & 7 == 4, "method 1, tets, general, prior 4"
valid("tetrahedra_on_one_triangle_delaunay_prior_general", tet_stream)

# Bareiss elimination's row swap (exact/circumsphere_key.h): a 4-D face whose edge vectors
# u0 = e1, u1 = e2, u2 = e1 + e3 make a cofactor of its Gram matrix (rows 1, 2, columns 0, 2:
# [[u1.u0, u1.u2], [u2.u0, u2.u2]] = [[0, 0], [1, 2]]) start with a zero pivot above a non-zero
# entry. Two 4-simplices on that face and one more beside them.
swap_pts = [[0, 0, 0, 0], [1, 0, 0, 0], [0, 1, 0, 0], [1, 0, 1, 0], [0.3, 0.2, 0.1, 1], [0.2, 0.3, 0.2, -1],
            [0.9, 0.8, 0.7, 0.5]]
swap_cells = [[0, 1, 2, 3, 4], [0, 1, 2, 3, 5], [1, 2, 3, 4, 6]]
valid("bareiss_row_swap_4d_face_delaunay_prior", encode("bareiss", swap_pts, 4, 8, cells=swap_cells))

# The tie row's binary64 values of wide integers (their leading 64 bits, then rounded): a
# bumpy surface on a 26-bit grid, whose keys' Pn exceed 2^64.
wide = [[x * 1.0, y * 1.0, 0.37 * math.sin(x * 1.3 + y * 0.7)] for y in range(7) for x in range(7)]
valid("grid_surface_26_bits_tie_row_of_wide_keys", encode("wide", wide, 3, 26, cells=grid_triangles(7)))

# --- Geometry --------------------------------------------------------------------------------
# Context-level passes 2 and 3 (K >= 2 d + 1 levels below a lone node).
sphere = []
for _ in range(200):
    v = [rng.gauss(0, 1) for _ in range(3)]
    r = math.sqrt(sum(x * x for x in v))
    sphere.append([x / r for x in v])
valid("sphere_200_context_levels_12", encode("sph12", sphere, 3, 12, ("--context-levels", "12")))

# --- Decoder coverage (conformance/coverage/): branches the fixtures above did not reach ------
# The circumradius prior (1) on triangles and on tetrahedra (the decoder's near list without the
# Delaunay search), and circumradius ranges on a 30-bit grid, where triangles take the general
# circumsphere key (the 128-bit circumcentre key's bound is exceeded), with unused vertices near
# the surface so that apexes fall outside near lists.
valid("grid_surface_circumradius_prior", encode("grid_p1", grid, 3, 12, ("--prior", "circumradius"), cells=grid_cells))
valid("tetrahedra_on_one_triangle_circumradius_prior",
      encode("tets_p1", tet_pts, 3, 12, ("--prior", "circumradius"), cells=tet_cells))
# (In 5 dimensions at 30 bits: 2 * 30 + bit_length(5 - 1) > 62.)
cloud_rng = random.Random(30)
near_pts = grid + [[cloud_rng.uniform(0, 5), cloud_rng.uniform(0, 5), cloud_rng.uniform(-0.3, 0.8)] for _ in range(60)]
valid("grid_surface_5d_30_bits_circumradius_ranges_with_unused_vertices",
      encode("grid30", [p + [0.01 * i % 0.07, 0.0] for i, p in enumerate(near_pts)], 5, 30, ("--range", "circumradius"),
             cells=grid_cells))
# Simplices of a Kuhn triangulation (cells of d + 1 vertices: the path from the cube's corner 0
# along the axes in the order of a permutation): in 4-D under the volume and the aspect priors
# (the exact Gram determinants of 4 and more points), in 8-D under the Delaunay prior (faces of
# 8 vertices: the circumsphere key without the adjugate shortcut).
import itertools  # noqa: E402


def kuhn(dim, permutations, jitter_seed):
    jr = random.Random(jitter_seed)
    corners = {}
    cells = []
    for perm in permutations:
        corner, cell = [0] * dim, []
        for axis in (None,) + tuple(perm):
            if axis is not None:
                corner[axis] = 1
            key = tuple(corner)
            if key not in corners:
                corners[key] = len(corners)
            cell.append(corners[key])
        cells.append(cell)
    pts = [[10.0 * x + jr.uniform(-1, 1) for x in key] for key in sorted(corners, key=corners.get)]
    return pts, cells


k4_pts, k4_cells = kuhn(4, list(itertools.permutations(range(4))), 4)
valid("kuhn_4d_volume_prior", encode("k4v", k4_pts, 4, 12, ("--prior", "volume"), cells=k4_cells))
valid("kuhn_4d_aspect_prior", encode("k4a", k4_pts, 4, 12, ("--prior", "aspect"), cells=k4_cells))
perms8 = [tuple(range(8))] + [tuple(range(i)) + (i + 1, i) + tuple(range(i + 2, 8)) for i in range(0, 7, 2)]
k8_pts, k8_cells = kuhn(8, perms8, 8)
valid("kuhn_8d_delaunay_prior", encode("k8", k8_pts, 8, 12, cells=k8_cells))


def replace_varint(payload, at, value):
    """The payload with the varint at `at` replaced by `value`."""
    _, end = read_varint(payload, at)
    return payload[:at] + varint(value) + payload[end:]


def header_with_vertex_count(head, n):
    pos = 8
    _, pos = read_varint(head, pos)  # dimension
    return replace_varint(head, pos + 1, n)  # after bits


# Container and section headers: the decoder's limits and the coded parts' sizes.
head, sections = parse(committed("format_0_2_sphere_300"))
(t, geometry), = sections
invalid("vertex_count_beyond_the_decoder_limit", build(header_with_vertex_count(head, (1 << 27) + 1), sections),
        "exceeds the decoder limit")
invalid("geometry_section_cannot_hold_its_vertices", build(header_with_vertex_count(head, 1 << 26), sections),
        "cannot hold")
invalid("dimension_varint_of_10_continued_bytes", bytes(head[:8]) + b"\x80" * 10 + bytes(head[9:]),
        "truncated header (dimension)")
invalid("geometry_raw_part_truncated", build(head, [(t, geometry[:-1])]), "geometry section is truncated")
invalid("section_count_65", bytes(head) + varint(65) + b"\x01\x00" * 65, "section count 65 exceeds 64")
invalid("geometry_coded_part_larger_than_the_section",
        build(head, [(t, replace_varint(geometry, 2, len(geometry)))]), "geometry section: the coded part is larger")
head, sections = parse(committed("format_0_2_grid_surface_with_boundary"))
conn = dict(sections)[2]
invalid("format_0_2_connectivity_coded_part_larger_than_the_section",
        build(head, [(t, replace_varint(p, 7, len(p)) if t == 2 else p) for t, p in sections]),
        "connectivity section: the coded part is larger")
invalid("format_0_2_connectivity_unused_raw_byte",
        build(head, [(t, p + b"\x00" if t == 2 else p) for t, p in sections]), "unused bytes after the raw bits")
head, sections = parse(committed("grid_surface_delaunay_prior_method_1"))
invalid("connectivity_cells_beyond_the_decoder_limit",
        build(head, [(t, replace_varint(p, 2, 1 << 27) if t == 2 else p) for t, p in sections]),
        "cells exceed the decoder's limits")

# The attributes' output limit (2^32 bytes, summed over the attributes): 17 Integer attributes of
# 16 uint32 components (64 bytes a vertex each, a 256 MiB output) on 4,000,000 vertices, which
# the point set's geometry section of 1.1 KiB may declare (4096 a byte): only their sum, 4.35 *
# 10^9 bytes, is beyond the limit. Refused from the headers, before any section is decoded.
head, sections = parse(committed("format_0_2_sphere_300"))
integer_16_uint32 = lambda i: bytes([0]) + varint(i) + bytes([4, 16, 5, 0, 0])  # noqa: E731
invalid("attributes_output_beyond_the_decoder_limit",
        build(header_with_vertex_count(head, 4000000), sections + [(3, integer_16_uint32(i)) for i in range(1, 18)]),
        "the attributes decode to more than the decoder's limit of 4294967296 bytes")

# A seed cell that repeats a vertex: method 0 keeps seeds as raw indices after the coded part (6
# bits each for 36 vertices), so the first seed's second index set to its first.
head, sections = parse(committed("format_0_2_grid_surface_with_boundary"))
conn = dict(sections)[2]
coded_size, coded_at = read_varint(conn, 7)
raw_bits = "".join(f"{x:08b}" for x in conn[coded_at + coded_size:])
raw_bits = raw_bits[:6] + raw_bits[:6] + raw_bits[12:]
seed_repeat = conn[:coded_at + coded_size] + bytes(int(raw_bits[i:i + 8], 2) for i in range(0, len(raw_bits), 8))
invalid("format_0_2_connectivity_seed_repeats_a_vertex",
        build(head, [(t, seed_repeat if t == 2 else p) for t, p in sections]),
        "connectivity section: seed cell repeats a vertex")

# An integer residual beyond its type: the uint32 Integer attribute (values up to 2^32 - 1) of a
# committed stream relabelled uint16 (type 4). Its residuals are then beyond 65535 in magnitude,
# which the decoder refuses before it forms the value.
head, sections = parse(committed("attributes_inward_normals_int8_uint32_integers"))
uint32_at = [i for i, (t, p) in enumerate(sections) if t == 3 and p[2] == 4 and p[4] == 5]
assert len(uint32_at) == 1, "one uint32 Integer attribute"
relabelled = list(sections)
relabelled[uint32_at[0]] = (3, sections[uint32_at[0]][1][:4] + b"\x04" + sections[uint32_at[0]][1][5:])
invalid("attribute_integer_residual_beyond_its_type", build(head, relabelled), "integer residual out of range")

# --- Hand-coded connectivity symbols --------------------------------------------------------
# Symbols no encoder writes (a negative range, a range escape beyond 2^21, a seed that repeats a
# vertex), range-coded here with codec/test/reference_range_coder.py (the spec's entropy coder,
# written from bitstream.md): a method-1 section of 2 triangles on the 36 vertices of
# grid_surface_distance_prior, flags 0 (general topology, prior 0 distance, rough distance
# ranges), whose symbols are, in the decoder's order: the irregular count 0; the seed (first
# vertex increment 0, ranks 0 and 0, flip 0); on the first face popped, 'another' 1, the 8 near
# bits 1 (not in the near list), the range symbol, rank 0, orientation 0. Each model is fresh or
# used only by these symbols, so their states are known. The valid twins (range 0, and the
# escape's z = 2: range 1) check that the hand coding is the decoder's; the negative ranges would
# decode under either other reading (r < 0 as range 0, or as |r|).
import sys  # noqa: E402

sys.path.insert(0, os.path.join(os.path.dirname(conformance), "codec", "test"))
from reference_range_coder import Encoder, Model, exp_golomb as coded_exp_golomb  # noqa: E402


def hand_coded(tree_symbol, escape=None, seed_ranks=(0, 0), index_bits=6, rank=0, flags=0, source=None):
    """The stream above, with range tree symbol u (r = u - 64; 127: the escape, whose value is
    `escape`: an int z, or ('ones', n) for n prefix bits 1) and the apex's rank; a seed rank of
    4095 is followed by a raw index (a tuple: (4095, index)). source: (head, sections) of another
    stream whose geometry to use; flags: the connectivity flags byte."""
    e = Encoder()
    fresh = lambda n: [Model() for _ in range(n)]  # noqa: E731
    counts, seed_first, seed_rank, rank_models, range_escape, near, tree = (fresh(16), fresh(16), fresh(16), fresh(16),
                                                                            fresh(16), fresh(8), fresh(128))
    coded_exp_golomb(e, counts, 0)
    coded_exp_golomb(e, seed_first, 0)
    for r in seed_ranks:
        if isinstance(r, tuple):
            coded_exp_golomb(e, seed_rank, r[0])
            e.bypass(r[1], index_bits)
        else:
            coded_exp_golomb(e, seed_rank, r)
    e.bypass(0, 1)  # the seed's flip
    e.bit(Model(), 1)  # another
    for m in near:
        e.bit(m, 1)
    node = 1
    for b in range(6, -1, -1):
        bit = (tree_symbol >> b) & 1
        e.bit(tree[node], bit)
        node = node * 2 + bit
    if isinstance(escape, tuple):
        for i in range(escape[1]):
            e.bit(range_escape[min(i, 15)], 1)
    elif escape is not None:
        coded_exp_golomb(e, range_escape, escape)
    coded_exp_golomb(e, rank_models, rank)
    e.bit(Model(), 0)  # orientation
    payload = bytes([1, 3]) + varint(2) + bytes([flags]) + e.finish_short()
    head, sections = source or (hand_head, hand_sections)
    return build(head, [(t, payload if t == 2 else p) for t, p in sections])


hand_head, hand_sections = parse(committed("grid_surface_distance_prior"))
valid("hand_coded_range_0", hand_coded(64))
valid("hand_coded_range_escape_z_2_is_range_1", hand_coded(127, 2))
invalid("hand_coded_negative_range_tree_symbol_63", hand_coded(63), "an apex rank beyond its candidates")
invalid("hand_coded_negative_range_tree_symbol_0", hand_coded(0), "an apex rank beyond its candidates")
invalid("hand_coded_negative_range_escape_z_1", hand_coded(127, 1), "an apex rank beyond its candidates")
invalid("hand_coded_range_escape_z_2_21_plus_1", hand_coded(127, (1 << 21) + 1), "range index out of bounds")
invalid("hand_coded_range_escape_prefix_of_22_ones", hand_coded(127, ("ones", 22)), "range index out of bounds")
invalid("hand_coded_seed_escape_repeats_its_first_vertex", hand_coded(64, seed_ranks=((4095, 0), 0)),
        "seed cell repeats a vertex")
# Circumradius ranges (flags 0x80) on seed_escape_rank_4095's 4203 vertices (4200 of them in a
# cluster around the first): a range's walk through the ball stops at its 4096th vertex. In
# range 18 the only candidate, a far vertex, lies beyond the cluster, and range 8's 926th
# candidate beyond the cap too (its 925th is reached): both are refused, and a decoder without
# the cap would accept them (checked with a decoder built without it).
cluster = parse(committed("seed_escape_rank_4095"))
for r, rank in ((18, 0), (8, 925)):
    invalid(f"hand_coded_circumradius_range_{r}_rank_{rank}_beyond_the_4096_visit_cap",
            hand_coded(64 + r, rank=rank, flags=0x80, source=cluster), "an apex rank beyond its candidates")

# Attribute section headers (method, id, kind, components, type, normalized, bits, parameters),
# on the committed stream of every kind: 1 Normal, 2 Generic (texture coordinates, grid 0),
# 3 Tangent, 4 Generic (colours, uint8 normalized: grid 1, the lattice), 5 Weights, 6 Integer.
head, sections = parse(committed("format_0_3_attributes_every_kind"))
attrs = [i for i, (t, _) in enumerate(sections) if t == 3]


def attribute_edit(name, which, edit, expect):
    i = attrs[which]
    edited = list(sections)
    edited[i] = (3, edit(bytearray(sections[i][1])))
    invalid(name, build(head, edited), expect)


def set_bytes(**at):
    def edit(p):
        for k, v in at.items():
            p[int(k[1:])] = v
        return bytes(p)
    return edit


assert sections[attrs[1]][1][2] == 0 and sections[attrs[1]][1][7] == 0, "texture coordinates: Generic, grid 0"
assert sections[attrs[3]][1][7] == 1, "colours: the lattice"
attribute_edit("attribute_float32_normalized", 1, set_bytes(b5=1), "only 8- and 16-bit integer types can be normalized")
attribute_edit("attribute_generic_bits_31", 1, set_bytes(b6=31), "bits 31 is outside 1..30")
attribute_edit("attribute_normal_int8_not_normalized", 0, set_bytes(b4=1, b5=0),
               "Normal, Tangent and Weights are Float32 or normalized integers")
attribute_edit("attribute_geometric_method_on_3_components", 3, set_bytes(b0=1),
               "geometric prediction does not apply")
attribute_edit("attribute_geometric_method_on_weights", 4, set_bytes(b0=1), "geometric prediction does not apply")
attribute_edit("attribute_lattice_origin_outside_the_type", 3, lambda p: replace_varint(bytes(p), 8, 2 * 300),
               "lattice origin outside the type's range")
attribute_edit("attribute_grid_step_negative", 1,
               lambda p: bytes(p[:24]) + struct.pack("<d", -1.0) + bytes(p[32:]), "grid step must be positive")
attribute_edit("attribute_unknown_grid_kind", 1, set_bytes(b7=3), "unknown grid kind 3")
assert sections[attrs[2]][1][3] == 4, "the tangents: 4 components"
attribute_edit("attribute_tangent_components", 2, set_bytes(b3=3), "a Tangent has 4 components")


# Coded bytes changed, one at a time, until the decoder reports the branch's own error (the
# first change in a fixed order that does): refusals that need range-coded symbols no encoder
# writes.
def corrupted(name, source, section_type, skip, expect, which=0):
    head, sections = parse(committed(source))
    index = [i for i, (t, _) in enumerate(sections) if t == section_type][which]
    payload = sections[index][1]
    for at in range(skip, len(payload)):
        for flip in (0x01, 0x80, 0x10, 0xFF, 0x04, 0x40, 0x02, 0x20, 0x08):
            edited = list(sections)
            edited[index] = (section_type, payload[:at] + bytes([payload[at] ^ flip]) + payload[at + 1:])
            data = build(head, edited)
            error = fixtures.refusal(data)
            if error is not None and expect in error:
                invalid(name, data, expect)
                return
    print("no single changed byte of", source, "gives", repr(expect))


corrupted("connectivity_seed_vertex_beyond_the_vertices", "seeds_swapped_in_many_components", 2, 3,
          "a seed vertex beyond the vertices")
corrupted("connectivity_seed_rank_beyond_the_vertices", "seeds_swapped_in_many_components", 2, 3,
          "a seed rank beyond the vertices")
corrupted("connectivity_seed_rank_out_of_bounds", "seed_escape_rank_4095", 2, 3, "a seed rank out of bounds")
corrupted("connectivity_apex_rank_beyond_its_candidates", "grid_surface_delaunay_prior_method_1", 2, 3,
          "an apex rank beyond its candidates")
corrupted("connectivity_bad_raw_apex", "raw_apex_degenerate_cell_circumradius_ranges", 2, 3, "a bad raw apex")
corrupted("connectivity_more_irregular_cells_than_cells", "book_nonmanifold_delaunay_prior_irregular_cells", 2, 3,
          "more irregular cells than cells")
corrupted("geometry_grid_point_holds_more_vertices_than_declared", "curve_coincident_candidates_circumradius_ranges",
          1, 3, "more vertices than the header declares")
for which, expect in ((1, "residual out of range"), (0, "octahedral residual out of range"),
                      (4, "weight residual out of range")):
    corrupted("attribute_" + expect.replace(" ", "_"), "format_0_3_attributes_every_kind", 3, 8, expect, which)

print("issue-15 fixtures written to", streams)
