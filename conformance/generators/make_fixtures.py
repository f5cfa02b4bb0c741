#!/usr/bin/env python3
"""Regenerates conformance/streams/ with the reference encoder (run from the repo root after a
build: python3 conformance/generators/make_fixtures.py build/gltf_tool/gencode). Valid streams come with
their canonical dump; invalid ones are valid streams damaged in one documented way, each with
the reference decoder's error text. Only rerun it for a deliberate format change: the fixtures
pin the format. Fixtures written by older encoders (format 0.1 to 0.3 streams, named in
conformance/README.md) are kept as committed after a rerun (git checkout them): they check that
older streams still decode."""
import os, random, struct, subprocess

from fixture_files import Fixtures, arguments

gencode, out = arguments(__doc__)
fixtures = Fixtures(gencode, out)
root = os.path.join(out, "streams")
tmp = fixtures.tmp
rng = random.Random(2026)


def encode(name, points, dim, bits, extra=(), cells=None):
    node = os.path.join(tmp, name + ".node")
    with open(node, "w") as f:
        f.write(f"{len(points)} {dim} 0 0\n")
        for i, p in enumerate(points):
            f.write(f"{i} " + " ".join(repr(float(x)) for x in p) + "\n")
    ele = node[:-5] + ".ele"
    if os.path.exists(ele):
        os.remove(ele)
    if cells:
        with open(ele, "w") as f:
            f.write(f"{len(cells)} {len(cells[0])} 0\n")
            for i, c in enumerate(cells):
                f.write(f"{i} " + " ".join(str(v) for v in c) + "\n")
    out = os.path.join(tmp, name + ".gnc")
    subprocess.run([gencode, "encode", node, out, "--bits", str(bits), "--method", "classic", "--no-checksum", "--binary64-grids", "--quiet", *extra],
                   check=True)  # these fixtures pin the classic method (the mixed ones: make_mixed_fixtures.py)
    return open(out, "rb").read()


def valid(name, data):
    fixtures.valid("streams", name, data)


def invalid(name, data, expect):
    fixtures.invalid("streams", name, data, expect)


def pts(n, dim, scale=100.0):
    return [[rng.uniform(-scale, scale) for _ in range(dim)] for _ in range(n)]


valid("empty_3d", encode("empty", [], 3, 12))
valid("single_point", encode("single", [[1.5, -2.0, 3.25]], 3, 12))
valid("line_1d_duplicates", encode("line", [[x] for x in [0, 1, 1, 2, 3, 5, 8, 8, 8, 13]], 1, 8))
valid("grid_2d", encode("grid", [[x, y] for y in range(9) for x in range(9)], 2, 4))
cube = [[x, y, z] for x in (0, 1) for y in (0, 1) for z in (0, 1)]
valid("cube_corners_coincident", encode("cube", cube + cube[:3] + [[0.5, 0.5, 0.5]] * 5, 3, 12))
valid("random_4d", encode("r4", pts(40, 4), 4, 10))
valid("random_8d", encode("r8", pts(12, 8), 8, 16))
valid("random_16d", encode("r16", pts(5, 16), 16, 6))
valid("bits_1", encode("b1", pts(30, 3), 3, 1))
valid("bits_30_extreme", encode("b30", [[-1e300, 1e300, 0.0], [1e300, -1e300, 1e-300], [0.0, 0.0, 0.0]], 3, 30))
sphere = []
for _ in range(300):
    v = [rng.gauss(0, 1) for _ in range(3)]
    r = sum(x * x for x in v) ** 0.5
    sphere.append([x / r for x in v])
valid("sphere_300", encode("sph", sphere, 3, 12))
valid("sphere_300_context_levels_6", encode("sphc", sphere, 3, 12, ("--context-levels", "6")))
flat = [[i * 0.5, (i % 3) * 0.001, 0.0] for i in range(100)]
valid("flat_extents", encode("flat", flat, 3, 12))

# Meshes (format 0.2): connectivity sections.
octa = [[1, 0, 0], [-1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1], [0, 0, -1]]
octa_cells = [[0, 2, 4], [2, 1, 4], [1, 3, 4], [3, 0, 4], [2, 0, 5], [1, 2, 5], [3, 1, 5], [0, 3, 5]]
valid("octahedron_closed_surface", encode("octa", octa, 3, 12, cells=octa_cells))
grid = [[x, y, 0.1 * ((x * 7 + y * 3) % 5)] for y in range(6) for x in range(6)]
grid_cells = []
for y in range(5):
    for x in range(5):
        a = y * 6 + x
        grid_cells += [[a, a + 1, a + 7], [a, a + 7, a + 6]]
valid("grid_surface_with_boundary", encode("grid", grid, 3, 12, cells=grid_cells))
book = [[0, 0, 0], [0, 0, 1], [1, 0, 0], [-1, 0, 0], [0, 1, 0], [3, 3, 3]]
valid("book_nonmanifold_unused_vertex", encode("book", book, 3, 12, cells=[[0, 1, 2], [1, 0, 3], [0, 1, 4], [0, 1, 2], [2, 2, 3]]))
tets = [[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1], [1, 1, 1]]
valid("two_tetrahedra", encode("tets", tets, 3, 12, cells=[[0, 1, 2, 3], [1, 2, 3, 4]]))
valid("curve_in_4d", encode("curve4", [[i, i * i % 7, i % 3, 1] for i in range(12)], 4, 10, cells=[[i, i + 1] for i in range(11)] + [[11, 0]]))
valid("simplex_4d", encode("s4", [[0, 0, 0, 0], [1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]], 4, 8, cells=[[0, 1, 2, 3, 4]]))
mesh_base = encode("grid_inv", grid, 3, 12, cells=grid_cells)
info = subprocess.run([gencode, "info", os.path.join(root, "valid", "grid_surface_with_boundary.gnc"), "--json"], check=True, capture_output=True, text=True).stdout
import json
sections = json.loads(info)["sections"]
c_off = [s for s in sections if s["name"] == "connectivity"][0]["offset"]
b = bytearray(mesh_base); b[c_off] = 9; invalid("unknown_connectivity_method", bytes(b), "unknown method 9")
b = bytearray(mesh_base); b[c_off + 1] = 5; invalid("cells_larger_than_dimension", bytes(b), "cells of 5 vertices")
# Method 1 (format 0.4): the flags byte after the cell count (bit 0 topology, bits 1-3 prior,
# bits 4-7 range precision). (Method 0's header fields, one byte each, are refused by the
# frozen fixtures format_0_2_unknown_range_precision, format_0_2_unknown_topology, ...)
flags_at = c_off + 3
b = bytearray(mesh_base); b[flags_at] = (b[flags_at] & 0x0F) | (7 << 4); invalid("packed_unknown_range_precision", bytes(b), "range precision")
b = bytearray(mesh_base); b[flags_at] = (b[flags_at] & 0xF1) | (7 << 1); invalid("packed_unknown_prior", bytes(b), "unknown prior 7")
b = bytearray(mesh_base); b[flags_at + 1] ^= 0xFF; invalid("packed_damaged_irregular_count", bytes(b), "")
valid("grid_surface_distance_prior", encode("gridd", grid, 3, 12, ("--prior", "distance"), cells=grid_cells))
valid("grid_surface_detailed_ranges", encode("gridr", grid, 3, 12, ("--range-precision", "detailed"), cells=grid_cells))
valid("grid_surface_aspect_prior", encode("grida", grid, 3, 12, ("--prior", "aspect"), cells=grid_cells))
valid("grid_surface_volume_prior", encode("gridv", grid, 3, 12, ("--prior", "volume"), cells=grid_cells))
# A Kuhn triangulation of a 3 x 3 x 3 block of cubes (6 tetrahedra per cube, positively oriented),
# jittered so that the priors see distinct shapes: the general signed-circumsphere key, and the
# aspect and volume priors, on tetrahedra.
import itertools
kuhn_pts = [[x + 0.013 * ((7 * x + 3 * y + 5 * z) % 5), y + 0.011 * ((x + 4 * y) % 3), z] for z in range(4) for y in range(4) for x in range(4)]
kuhn_cells = []
for x, y, z in itertools.product(range(3), repeat=3):
    for perm in itertools.permutations(range(3)):
        p = [x, y, z]
        chain = [p[:]]
        for axis in perm:
            p[axis] += 1
            chain.append(p[:])
        tet = [c[0] + 4 * c[1] + 16 * c[2] for c in chain]
        sign = 1
        for i in range(3):
            for j in range(i + 1, 3):
                if perm[i] > perm[j]:
                    sign = -sign
        if sign < 0:
            tet[0], tet[1] = tet[1], tet[0]
        kuhn_cells.append(tet)
for prior in ("circumradius", "aspect", "volume"):
    valid(f"kuhn_tetrahedra_{prior}_prior", encode(f"kuhn_{prior}", kuhn_pts, 3, 10, ("--prior", prior), cells=kuhn_cells))


# Format 0.4: prior 4 (delaunay, the default), the Delaunay apex searched beyond the near list.
def kuhn(dim, side, jitter):
    points = []
    for idx in itertools.product(range(side + 1), repeat=dim):
        c = list(reversed(idx))
        points.append([c[a] + jitter * ((3 * a + sum((a + 2) * x for x in c)) % 5) for a in range(dim)])
    cells = []
    for base in itertools.product(range(side), repeat=dim):
        for perm in itertools.permutations(range(dim)):
            p = list(base)
            chain = [p[:]]
            for axis in perm:
                p[axis] += 1
                chain.append(p[:])
            cell = [sum(c[a] * (side + 1) ** a for a in range(dim)) for c in chain]
            inversions = sum(1 for i in range(dim) for j in range(i + 1, dim) if perm[i] > perm[j])
            if inversions % 2:
                cell[0], cell[1] = cell[1], cell[0]
            cells.append(cell)
    return points, cells


def delaunay_2d(points):
    """Bowyer-Watson, O(n^2): the Delaunay triangulation of points in general position, CCW."""
    big = [[-1e5, -1e5], [1e5, -1e5], [0.0, 1e5]]
    pts = points + big
    n = len(points)
    tris = [(n, n + 1, n + 2)]
    def in_circle(t, p):
        (ax, ay), (bx, by), (cx, cy) = (pts[i] for i in t)
        ax, ay, bx, by, cx, cy = ax - p[0], ay - p[1], bx - p[0], by - p[1], cx - p[0], cy - p[1]
        return (ax * ax + ay * ay) * (bx * cy - cx * by) - (bx * bx + by * by) * (ax * cy - cx * ay) + (cx * cx + cy * cy) * (ax * by - bx * ay) > 0
    for i, p in enumerate(points):
        bad = [t for t in tris if in_circle(t, p)]
        edges = {}
        for t in bad:
            for e in ((t[0], t[1]), (t[1], t[2]), (t[2], t[0])):
                key = tuple(sorted(e))
                edges[key] = None if key in edges else e
        tris = [t for t in tris if t not in bad] + [(e[0], e[1], i) for e in edges.values() if e is not None]
    return [list(t) for t in tris if max(t) < n]


plane = [[rng.uniform(0, 100), rng.uniform(0, 100)] for _ in range(250)]
plane_cells = delaunay_2d(plane)
valid("delaunay_plane_250", encode("dplane", [p + [0.0] for p in plane], 3, 12, cells=plane_cells))
valid("delaunay_plane_250_circumradius_prior", encode("dplanec", [p + [0.0] for p in plane], 3, 12, ("--prior", "circumradius"), cells=plane_cells))
valid("kuhn_tetrahedra_delaunay_prior", encode("kuhn_delaunay", kuhn_pts, 3, 10, cells=kuhn_cells))
valid("kuhn_tetrahedra_30_bits_delaunay_prior", encode("kuhn_delaunay30", kuhn_pts, 3, 30, cells=kuhn_cells))
k4_pts, k4_cells = kuhn(4, 2, 0.017)
valid("kuhn_4d_delaunay_prior", encode("kuhn4", k4_pts, 4, 10, cells=k4_cells))
# Format 0.4: range kinds and steps (the range byte's bit 7, and 0x40 + a varint step).
valid("grid_surface_circumradius_ranges", encode("gridcr", grid, 3, 12, ("--range", "circumradius"), cells=grid_cells))
valid("grid_surface_range_ratio_1_5", encode("gridr15", grid, 3, 12, ("--range-precision", "1.5"), cells=grid_cells))
ratio_base = encode("gridcr15", grid, 3, 12, ("--range", "circumradius", "--range-precision", "1.5"), cells=grid_cells)
valid("grid_surface_circumradius_ranges_ratio_1_5", ratio_base)
valid("kuhn_tetrahedra_circumradius_ranges_detailed", encode("kuhn_cr", kuhn_pts, 3, 10, ("--range", "circumradius", "--range-precision", "detailed"), cells=kuhn_cells))
# A fan of long thin triangles around a hub: most apexes are outside the near list, so they are
# named by their range and rank (the shells of both kinds, with a fine and a coarse ratio).
fan_pts = [[50.0, 50.0, 0.0]] + [[rng.uniform(0, 100), rng.uniform(0, 100), rng.uniform(0, 3)] for _ in range(120)]
import math
fan_order = sorted(range(1, len(fan_pts)), key=lambda i: math.atan2(fan_pts[i][1] - 50.0, fan_pts[i][0] - 50.0))
fan_cells = [[0, fan_order[i], fan_order[(i + 1) % len(fan_order)]] for i in range(len(fan_order))]
valid("fan_distance_ranges_ratio_1_25", encode("fan_d", fan_pts, 3, 12, ("--prior", "distance", "--range-precision", "1.25"), cells=fan_cells))
valid("fan_circumradius_ranges", encode("fan_c", fan_pts, 3, 12, ("--range", "circumradius"), cells=fan_cells))
valid("fan_circumradius_ranges_ratio_3", encode("fan_c3", fan_pts, 3, 12, ("--range", "circumradius", "--range-precision", "3"), cells=fan_cells))
curve_pts = [[math.cos(i * 0.7) * (1 + i % 3), math.sin(i * 0.7) * (1 + i % 3), 0.1 * i] for i in range(40)]
valid("curve_circumradius_ranges_ratio_1_1", encode("curve_c", curve_pts, 3, 12, ("--range", "circumradius", "--range-precision", "1.1"), cells=[[i, (i * 7 + 3) % 40] for i in range(40)]))
b = bytearray(mesh_base); b[c_off + 3] |= 0x40; invalid("packed_flags_bit_6", bytes(b), "range precision")  # bit 6 of the flags must be zero
assert ratio_base[c_off + 3] in (0xC0, 0xB9) and ratio_base[c_off + 4] & 0x80 and ratio_base[c_off + 5] & 0x80 and not ratio_base[c_off + 6] & 0x80
b = bytearray(ratio_base); b[c_off + 4:c_off + 7] = bytes([0xFF, 0xFF, 0x7F]); invalid("range_step_too_large", bytes(b), "range step 2097151")
invalid("connectivity_truncated", mesh_base[:-3], "")
b = bytearray(mesh_base); b[c_off + 2] = 0x7F; invalid("cell_count_too_large", bytes(b), "")

base = encode("sph_inv", sphere[:50], 3, 12)
for cut in (0, 3, 7, 20, len(base) // 2, len(base) - 1):
    invalid(f"truncated_{cut}", base[:cut], "" if cut >= 8 else "not a GEncode stream")
b = bytearray(base); b[0] = ord("X"); invalid("bad_magic", bytes(b), "bad magic")
b = bytearray(base); b[4] = 1; invalid("major_version_1", bytes(b), "unsupported stream version")
b = bytearray(base); b[5] = 99; invalid("minor_version_99", bytes(b), "unsupported stream version")
b = bytearray(base); b[6] = 2; invalid("flags_set", bytes(b), "unknown stream flags")
b = bytearray(base); b[8] = 0; invalid("dimension_0", bytes(b), "ambient dimension 0")
b = bytearray(base); b[8] = 17; invalid("dimension_17", bytes(b), "ambient dimension 17")
b = bytearray(base); b[9] = 0; invalid("bits_0", bytes(b), "quantisation bits 0")
b = bytearray(base); b[9] = 31; invalid("bits_31", bytes(b), "quantisation bits 31")
b = bytearray(base); b[10] = 51; invalid("vertex_count_too_large", bytes(b), "")
b = bytearray(base); b[10] = 49; invalid("vertex_count_too_small", bytes(b), "")
invalid("trailing_byte", base + b"\x00", "trailing bytes")
b = bytearray(base); b[11:19] = struct.pack("<d", 0.0); invalid("step_zero", bytes(b), "step must be positive")
b = bytearray(base); b[11:19] = struct.pack("<d", float("nan")); invalid("step_nan", bytes(b), "step must be positive")
b = bytearray(base); b[19:27] = struct.pack("<d", float("inf")); invalid("origin_infinite", bytes(b), "origin must be finite")
# Header layout for this stream: magic(4) ver(2) flags(2) dim(1) bits(1) n(1) step(8) origin(24),
# then the extents (3 varints), the section count and the table (type, size varint).
pos = 11 + 8 + 24
ext = pos
for _ in range(3):
    while base[pos] & 0x80: pos += 1
    pos += 1
b = bytearray(base); b[ext:ext + 2] = bytes([0xFF, 0x7F]); invalid("extent_beyond_grid", bytes(b), "grid extent")
count_at = pos
b = bytearray(base); b[count_at] = 0; invalid("no_sections", bytes(b), "")
b = bytearray(base); b[count_at + 1] = 5; invalid("unknown_critical_section", bytes(b), "unknown critical section type 5")
b = bytearray(base); b[count_at + 1] = 0; invalid("section_type_0", bytes(b), "invalid section type 0")
geometry = count_at + 1 + 1 + (2 if base[count_at + 2] & 0x80 else 1)
b = bytearray(base); b[geometry] = 7; invalid("unknown_geometry_method", bytes(b), "unknown geometry method 7")
b = bytearray(base); b[geometry + 3] ^= 0x55; invalid("corrupt_geometry_payload", bytes(b), "")
print("fixtures written to", root)
