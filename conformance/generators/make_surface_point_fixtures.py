#!/usr/bin/env python3
"""Writes the fixtures of surface points (format 0.9: leftover points of the mixed section coded
from a front triangle near them, flag bit 1; extension_spec/bitstream.md, "Surface points"), and
only those (`streams/valid/surface_points_*`, `streams/invalid/mixed_surface_points_*`,
`streams/invalid/mixed_hand_coded_surface_point_*`): run from the repository root after a build,
    python3 conformance/generators/make_surface_point_fixtures.py build/gltf_tool/gencode [--out DIR]
The encoder's streams: a noisy geodesic sphere with points on its surface that no triangle uses
(as a cleaned or decimated scan keeps them), a needle (a triangle of three collinear vertices,
whose plane is degenerate) with a point beside it, and points far from every triangle (left to
the kd-tree part). It is written twice: by default (the encoder must code the sphere's and the
needle's points as surface points and label the stream 0.9) and with --no-surface-points
(labelled 0.8, every leftover point by the kd-tree); both must decode to the same content. So
are the sphere with its surface points only and the sphere alone, whose streams have no kd-tree
part (flag bit 2).
Hand-coded streams (mixed_hand_coding.py) cover what the encoder does not write: several points
on one triangle of a seed, and the refusals of a surface point's symbols. Invalid streams are
valid ones damaged in the one way their name says."""
import math

from fixture_files import Fixtures, Lcg, arguments, content
from mixed_hand_coding import HandCoded
from reference_range_coder import Model, exp_golomb
from stream_container import edit_field, join_mixed, mixed_header, mixed_of, split_mixed, with_mixed

gencode, out = arguments(__doc__)
fixtures = Fixtures(gencode, out)


rng = Lcg(909)


def geodesic_sphere(radius, levels):
    """An octahedron subdivided `levels` times, its vertices pushed to the sphere, with a little
    noise (outward-facing triangles)."""
    pts = [(1, 0, 0), (-1, 0, 0), (0, 1, 0), (0, -1, 0), (0, 0, 1), (0, 0, -1)]
    tris = [(0, 2, 4), (2, 1, 4), (1, 3, 4), (3, 0, 4), (2, 0, 5), (1, 2, 5), (3, 1, 5), (0, 3, 5)]
    for _ in range(levels):
        mid, out = {}, []

        def m(a, b):
            key = (min(a, b), max(a, b))
            if key not in mid:
                p = [(pts[a][k] + pts[b][k]) / 2 for k in range(3)]
                n = math.sqrt(sum(c * c for c in p))
                mid[key] = len(pts)
                pts.append(tuple(c / n for c in p))
            return mid[key]

        for a, b, c in tris:
            ab, bc, ca = m(a, b), m(b, c), m(c, a)
            out += [(a, ab, ca), (ab, b, bc), (ca, bc, c), (ab, bc, ca)]
        tris = out
    noisy = [tuple(radius * c * (1 + 0.004 * (rng.uniform() - 0.5)) for c in p) for p in pts]
    return noisy, tris


points, cells = geodesic_sphere(100.0, 3)
# Leftover points on the surface: a random place in a random triangle, pushed to the sphere (a
# few on one triangle).
for i in range(48):
    a, b, c = cells[int(rng.uniform() * len(cells)) if i % 12 else 7]
    u, v = rng.uniform(), rng.uniform()
    if u + v > 1:
        u, v = 1 - u, 1 - v
    p = [points[a][k] + u * (points[b][k] - points[a][k]) + v * (points[c][k] - points[a][k]) for k in range(3)]
    n = math.sqrt(sum(x * x for x in p))
    points.append(tuple(100.0 * x / n for x in p))
# The needle: three collinear vertices, a point beside its middle.
base = len(points)
points += [(150.0, 0.0, 0.0), (160.0, 0.0, 0.0), (170.0, 0.0, 0.0), (160.5, 0.0, 1.5)]
cells.append((base, base + 1, base + 2))
# Far from every triangle: the kd-tree part's.
points += [(-150.0, 120.0, 110.0), (-140.0, -130.0, 120.0), (-145.0, 125.0, -115.0)]

name = "sphere_and_needle"
with_them = fixtures.encode_mesh(name, points, cells)
without = fixtures.encode_mesh(name + "_plain", points, cells, "--no-surface-points")
header = mixed_header(with_them)
assert with_them[5] == 9 and header["flags"] & 2, (with_them[5], header)
assert header["surface_points"] == 49 and header["rest_vertices"] == 52, header
assert without[5] == 8 and not mixed_header(without)["flags"] & 2, without[5]
assert len(with_them) < len(without), (len(with_them), len(without))
text = fixtures.valid("streams", "surface_points_" + name, with_them)
twin = fixtures.valid("streams", "surface_points_" + name + "_without_them", without)
# The same content but for the leftover points' order (the kd-tree's order there, the triangles'
# here): the same vertex lines as a multiset, the rest line for line.
def vertices_apart(text):
    lines = content(text)
    return sorted(x for x in lines if x.startswith(b"v ")), [x for x in lines if not x.startswith(b"v ")]


assert vertices_apart(text) == vertices_apart(twin)

# No kd-tree part (flag bit 2): the sphere without its far points (every leftover point a surface
# point) and without any leftover point, each beside its 0.8 twin (an empty kd-tree part).
sphere_vertices = base  # the sphere's vertices and its points on the surface, before the needle
for what, count in (("every_leftover_point_on_the_surface", sphere_vertices), ("no_leftover_point", 258)):
    pts, tris = points[:count], [c for c in cells if max(c) < 258]
    stream = fixtures.encode_mesh(what, pts, tris)
    plain = fixtures.encode_mesh(what + "_plain", pts, tris, "--no-surface-points")
    values = mixed_header(stream)
    assert stream[5] == 9 and values["flags"] & 4 and values["rest_vertices"] == values["surface_points"], values
    assert plain[5] == 8 and len(stream) < len(plain), (plain[5], len(stream), len(plain))
    a = fixtures.valid("streams", "surface_points_without_kdtree_part_" + what, stream)
    b = fixtures.valid("streams", "surface_points_without_kdtree_part_" + what + "_twin", plain)
    assert vertices_apart(a) == vertices_apart(b)

# Header rules (bitstream.md, "Mixed header", rules 12 and 13).
fixtures.invalid("streams", "mixed_surface_points_no_kdtree_part_for_kdtree_points",
                 edit_field(with_them, "flags", header["flags"] | 4),
                 "mixed section: no kd-tree part for the leftover points it must code")
refusal = "mixed section: surface points without leftover points or without front triangles"
for field, value, what in (("surface_points", 0, "zero"),
                           ("surface_points", header["rest_vertices"] + 1, "above_the_leftover_points"),
                           ("irregular_cells", header["cell_count"], "without_front_triangles")):
    fixtures.invalid("streams", "mixed_surface_points_" + what, edit_field(with_them, field, value), refusal)
_, _, payload = mixed_of(with_them)
values, offsets, _ = split_mixed(payload)
fixtures.invalid("streams", "mixed_surface_points_truncated_header",
                 with_mixed(with_them, payload[:offsets["surface_points"]]), "mixed section: truncated header")

# Hand-coded: a stream of one seed triangle and S surface points, every leftover point a surface
# point (the kd-tree part for 0 points: context levels 0, coded size 4, the 4 zero bytes).
KD_EMPTY = bytes([0, 4, 0, 0, 0, 0])
source = fixtures.encode_mesh("one_triangle", [(0.0, 0.0, 0.0), (100.0, 0.0, 0.0), (0.0, 100.0, 0.0),
                                               (20.0, 20.0, 0.0), (30.0, 10.0, 5.0)], [(0, 1, 2)])


def surface_stream(h, surface, **fields):
    """The source's stream with the coded part of h and a header of one seed triangle and
    `surface` surface points (all its leftover points)."""
    _, _, p = mixed_of(source)
    v, _, _ = split_mixed(p)
    v = dict(v, cell_count=1, front_vertices=3, rest_vertices=surface, irregular_cells=0, flags=2,
             surface_points=surface, kdtree_bytes=len(KD_EMPTY), **fields)
    out = bytearray(with_mixed(source, join_mixed(v, KD_EMPTY + h.e.finish())))
    out[5] = 9  # the label: a stream with surface points is a 0.9 stream
    return bytes(out)


def seed(h, third):
    """The seed (0, 0, 0), (1, 0, 0), and the third at `third` from the first two's mean."""
    h.new_seed_vertex(0, (0, 0, 0))
    h.new_seed_vertex(1, (1, 0, 0))
    h.new_seed_vertex(2, third)


class Points:
    """The surface points' models (bitstream.md, "Surface points")."""

    def __init__(self, h):
        self.h, self.gap = h, [Model() for _ in range(16)]
        self.residuals = {}

    def point(self, gap, du, dv, dn, contexts=(0, 16, 32)):
        exp_golomb(self.h.e, self.gap, gap)
        for w, c in zip((du, dv, dn), contexts):
            self.h.residual(self.residuals.setdefault(c, HandCoded.residual_models()), w)


# Valid: the needle's degenerate plane as a seed (its points on u = y and v = z: the spans and
# sections of one point, contexts 0 and 16), two points on it.
h = HandCoded()
seed(h, (2, 0, 0))
pts = Points(h)
pts.point(0, 0, 1, 1)
pts.point(0, 0, 0, 0)
fixtures.valid("streams", "surface_points_hand_coded_on_a_degenerate_seed", surface_stream(h, 2))
# Invalid: the second point's triangle beyond the last (gap 1, one triangle); a residual whose
# prefix has 34 ones; a point pushed outside the grid.
h = HandCoded()
seed(h, (2, 0, 0))
pts = Points(h)
pts.point(0, 0, 1, 1)
exp_golomb(h.e, pts.gap, 1)
fixtures.invalid("streams", "mixed_hand_coded_surface_point_triangle_out_of_range", surface_stream(h, 2),
                 "mixed section: a surface point's triangle out of range")
h = HandCoded()
seed(h, (2, 0, 0))
pts = Points(h)
exp_golomb(h.e, pts.gap, 0)
h.residual(HandCoded.residual_models(), 0, prefix_ones=34)
fixtures.invalid("streams", "mixed_hand_coded_surface_point_residual_prefix_of_34_ones", surface_stream(h, 1),
                 "mixed section: corrupt surface point residual")
for axis, w in (("u", (-1, 0, 0)), ("v", (0, 1 << 20, 0)), ("n", (0, 0, -5))):
    h = HandCoded()
    seed(h, (2, 0, 0))
    Points(h).point(0, *w)
    fixtures.invalid("streams", f"mixed_hand_coded_surface_point_outside_the_grid_on_{axis}", surface_stream(h, 1),
                     "mixed section: a surface point outside the grid")
print("surface point fixtures written")
