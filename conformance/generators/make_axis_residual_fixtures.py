#!/usr/bin/env python3
"""Writes the fixtures of axis residuals (format 0.7: the mixed section's prediction modes 8 to
15, whose new-vertex residuals are on the grid axes, the gate triangle's normal axis first;
extension_spec/bitstream.md, "New apex" and "Axis residuals"), and only those
(`streams/valid/axis_residuals_*`): run from the repository root after a build,
    python3 conformance/generators/make_axis_residual_fixtures.py build/gltf_tool/gencode [--out DIR]
Each mesh is written by the reference encoder twice: with --no-magnitude-contexts (it must pick an
axis mode, and label the stream 0.7) and with --no-axis-residuals (a frame mode, labelled 0.6); both must decode
to the same content. The meshes are chosen for the decoder's branches: a height field (the normal
along z), the six faces of a subdivided box (the normal along each axis, both signs), an octahedron's
faces (|n| equal on all three axes: the tie rule) and a sliver of collinear points (a zero normal).
Modes the encoder does not pick on them are written by editing the mode byte of the box stream (a
stream that decodes is valid whatever wrote it: its expected output is the reference decoder's)."""
import math

from fixture_files import Fixtures, arguments, content
from stream_container import mixed_mode_at

gencode, out = arguments(__doc__)
fixtures = Fixtures(gencode, out)


def pair(name, points, triangles):
    """The stream in its axis mode (checked) and its frame twin; returns the axis stream."""
    axes = fixtures.encode_mesh(name, points, triangles, "--no-magnitude-contexts")  # 0.7 streams (0.8 adds magnitudes)
    frame = fixtures.encode_mesh(name + "_frame", points, triangles, "--no-axis-residuals")
    _, mode = mixed_mode_at(axes)
    assert mode & 8 and axes[5] == 7, (name, mode, axes[5])
    assert not mixed_mode_at(frame)[1] & 8 and frame[5] == 6, name
    assert len(axes) < len(frame), (name, len(axes), len(frame))
    text = fixtures.valid("streams", "axis_residuals_" + name, axes)
    twin = fixtures.valid("streams", "axis_residuals_" + name + "_in_the_frame", frame)
    assert content(text) == content(twin), name
    return axes


# A height field: the lattice is exact on x and y, only z carries the surface.
side = 9
field = [(x * 0.25, y * 0.25, 0.3 * math.sin(0.7 * x) * math.cos(0.5 * y)) for y in range(side) for x in range(side)]
cells = []
for y in range(side - 1):
    for x in range(side - 1):
        a = y * side + x
        cells += [(a, a + 1, a + side + 1), (a, a + side + 1, a + side)]
pair("height_field", field, cells)

# A box whose six faces are 5 x 5 lattices, slightly domed: normals along +-x, +-y, +-z.
n = 5
points, index = [], {}


def vertex(p):
    key = tuple(round(c * 1000) for c in p)
    if key not in index:
        index[key] = len(points)
        dome = 0.04 * sum((1 - abs(c)) for c in p)
        points.append(tuple(c * (1 + dome) for c in p))
    return index[key]


box = []
for axis in range(3):
    for sign in (-1, 1):
        u, v = [k for k in range(3) if k != axis]
        grid = []
        for j in range(n + 1):
            row = []
            for i in range(n + 1):
                p = [0.0, 0.0, 0.0]
                p[axis], p[u], p[v] = sign, -1 + 2 * i / n, -1 + 2 * j / n
                row.append(vertex(p))
            grid.append(row)
        for j in range(n):
            for i in range(n):
                a, b, c, d = grid[j][i], grid[j][i + 1], grid[j + 1][i + 1], grid[j + 1][i]
                quad = [(a, b, c), (a, c, d)]
                box += quad if (sign > 0) == (axis != 1) else [(t[0], t[2], t[1]) for t in quad]
box_stream = pair("box_faces", points, box)

# An octahedron's faces, each a lattice of 4 x 4 x 4 small triangles, on integer coordinates
# that the grid keeps exactly (two lone points set the box to 0..1023 on every axis at 10 bits:
# step 1): the normals are (+-1, +-1, +-1) times an integer and tie on all three axes (the lowest
# axis goes first). One sliver of collinear points on an edge gives a gate triangle whose normal
# is zero, and a new vertex across it.
k, r, o = 4, 400, 500
points, index = [(0, 0, 0), (1023, 1023, 1023)], {}


def lattice_point(p):
    if p not in index:
        index[p] = len(points)
        points.append(p)
    return index[p]


octa = []
for sx in (-1, 1):
    for sy in (-1, 1):
        for sz in (-1, 1):
            face = {}
            for i in range(k + 1):
                for j in range(k + 1 - i):
                    face[i, j] = lattice_point((o + sx * r * i // k, o + sy * r * j // k, o + sz * r * (k - i - j) // k))
            for i in range(k):
                for j in range(k - i):
                    tris = [(face[i, j], face[i + 1, j], face[i, j + 1])]
                    if i + j < k - 1:
                        tris.append((face[i + 1, j], face[i + 1, j + 1], face[i, j + 1]))
                    octa += [(t[0], t[2], t[1]) if sx * sy * sz < 0 else t for t in tris]
a, b = index[(o + r, o, o)], index[(o + 3 * r // 4, o + r // 4, o)]
mid, tip = lattice_point((o + 7 * r // 8, o + r // 8, o)), lattice_point((o + r + 60, o + 90, o + 40))
octa += [(a, mid, b), (a, tip, mid)]  # a zero-area triangle, and a new vertex across its edge
# A second component, an integer height field, so that the encoder picks an axis mode.
side = 16
base = len(points)
points += [(30 + 20 * x, 30 + 20 * y, 60 + round(25 * math.sin(0.8 * x) * math.cos(0.6 * y)))
           for y in range(side) for x in range(side)]
for y in range(side - 1):
    for x in range(side - 1):
        c = base + y * side + x
        octa += [(c, c + 1, c + side + 1), (c, c + side + 1, c + side)]
pair("octahedron_ties_and_a_sliver", points, octa)

# The axis modes the encoder did not pick above, by editing the box stream's mode byte.
at, picked = mixed_mode_at(box_stream)
for mode in range(8, 16):
    if mode == picked:
        continue
    edited = bytearray(box_stream)
    edited[at] = mode
    error = fixtures.refusal(bytes(edited))
    if error is None:
        fixtures.valid("streams", f"axis_residuals_mode_{mode}", bytes(edited))
print("axis residual fixtures written")
