#!/usr/bin/env python3
"""Writes the fixtures of the mixed section (section type 4, format 0.5; bitstream.md, "Mixed
section"), without touching any other fixture: run from the repo root after a build,
    python3 conformance/generators/make_mixed_fixtures.py build/gltf_tool/cli/gencode
Valid streams are written by the reference encoder (`--method mixed`) from small generated
meshes and from testdata/surfaces/beetle.obj, each chosen for the decoder branches its name
says; the prediction modes the encoder does not pick on them are covered by streams whose
`prediction_mode` byte was edited (a stream that decodes is valid whatever wrote it: their
expected output is the reference decoder's). Invalid streams are valid ones damaged in the
one way their name says. Like every fixture they pin the format: rerun only for a deliberate
format change."""
import math, os, random, subprocess

from fixture_files import Fixtures, arguments, repo as root

gencode, out = arguments(__doc__)
fixtures = Fixtures(gencode, out)
streams = os.path.join(out, "streams")  # written, and read back as the sources of the invalid ones
tmp = fixtures.tmp
rng = random.Random(45)
written = []


# --- Writing fixtures ------------------------------------------------------------------------
def encode_obj(name, points, faces, bits, method="mixed"):
    path = os.path.join(tmp, name + ".obj")
    with open(path, "w") as f:
        for p in points:
            f.write("v " + " ".join(repr(float(x)) for x in p) + "\n")
        for c in faces:
            f.write("f " + " ".join(str(v + 1) for v in c) + "\n")
    return encode_file(name, path, bits, method)


def encode_file(name, path, bits, method="mixed"):
    out = os.path.join(tmp, name + ".gnc")
    subprocess.run([gencode, "encode", path, out, "--bits", str(bits), "--method", method, "--no-checksum", "--binary64-grids", "--quiet"],
                   check=True)
    return open(out, "rb").read()


def valid(name, data):
    fixtures.valid("streams", name, data)
    written.append((name, len(data), mixed_header(data)))


def invalid(name, data, expect):
    fixtures.invalid("streams", name, data, expect)
    written.append((name, len(data), expect))


def decodes(data):
    error = fixtures.refusal(data)
    return error is None, (error or "").strip()


# The container, parsed and rebuilt.
from stream_container import (build, edit_field, mixed_header, mixed_of, parse, read_varint, split_mixed,  # noqa: E402
                              varint, with_mixed)


# --- Meshes ----------------------------------------------------------------------------------
def grid(w, h, bump=0.0, jitter=0.0):
    pts = [[x + rng.uniform(-jitter, jitter), y + rng.uniform(-jitter, jitter),
            bump * math.sin(0.7 * x) * math.cos(0.5 * y)] for y in range(h) for x in range(w)]
    faces = []
    for y in range(h - 1):
        for x in range(w - 1):
            a = y * w + x
            faces += [[a, a + 1, a + w + 1], [a, a + w + 1, a + w]]
    return pts, faces


# The worked example of bitstream.md ("Background"): a tetrahedron with a seam copy.
tet_pts = [[0, 0, 0], [10, 0, 0], [0, 10, 0], [0, 0, 10], [0, 0, 0]]
tet_faces = [[0, 2, 1], [0, 1, 3], [1, 2, 3], [4, 3, 2]]
valid("mixed_tetrahedron_seam_copy", encode_obj("tet", tet_pts, tet_faces, 4))

# A closed octahedron on the 30-bit grid: its gates span half the grid, so the squared
# distances of the score bin exceed 2^56 (the decoder's 128-bit path of score_bin).
octa_pts = [[1, 0, 0], [-1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1], [0, 0, -1]]
octa_faces = [[0, 2, 4], [2, 1, 4], [1, 3, 4], [3, 0, 4], [2, 0, 5], [1, 2, 5], [3, 1, 5], [0, 3, 5]]
valid("mixed_octahedron_30_bits", encode_obj("octahedron_30", octa_pts, octa_faces, 30))

# A bumpy grid with a boundary, a region of flipped orientation (the 'flipped' bit 1), and a
# seam: the vertices of column 5 duplicated for the triangles right of it (copies: same, fresh).
W = 10
pts, faces = grid(W, W, bump=1.5, jitter=0.2)
flipped = []
for f in faces:
    if all(v % W < 3 and v // W < 3 for v in f):
        f = [f[0], f[2], f[1]]
    flipped.append(f)
base = len(pts)
pts += [list(pts[y * W + 5]) for y in range(W)]
seamed = []
for f in flipped:
    if all(v % W >= 5 for v in f):
        f = [base + v // W if v % W == 5 else v for v in f]
    seamed.append(f)
valid("mixed_grid_boundary_seam_flipped_region", encode_obj("grid_seam", pts, seamed, 10))

# A fan whose centre has three copies used in turn (0, 1, 2, 0, 1, 2): the copies stage's
# 'other copy by index' branch, and the 'fresh' bit of a position with copies.
fan_pts = [[0, 0, 0]] + [[10 * math.cos(k * math.pi / 4), 10 * math.sin(k * math.pi / 4), (k % 3) * 1.0]
                         for k in range(8)] + [[0, 0, 0], [0, 0, 0]]
fan_faces = []
for k in range(8):
    centre = [0, 9, 10][k % 3]
    fan_faces.append([centre, 1 + k, 1 + (k + 1) % 8])
valid("mixed_fan_three_copies_of_the_centre", encode_obj("fan", fan_pts, fan_faces, 8))

# A Moebius strip: no consistent orientation, some triangle is attached flipped.
N = 24
mob_pts, mob_faces = [], []
for k in range(N):
    t = 2 * math.pi * k / N
    for s in (-1.0, 1.0):
        r = 10 + 3 * s * math.cos(t / 2)
        mob_pts.append([r * math.cos(t), r * math.sin(t), 3 * s * math.sin(t / 2)])
for k in range(N):
    a, b = 2 * k, 2 * k + 1
    if k + 1 < N:
        c, d = 2 * k + 2, 2 * k + 3
    else:
        c, d = 1, 0  # the half twist
    mob_faces += [[a, c, b], [b, c, d]]
valid("mixed_moebius_strip", encode_obj("moebius", mob_pts, mob_faces, 10))

# A book: five pages of two triangles on one spine edge (the 'more' bit on edges with 2 and 3+
# triangles), and a fin on a page's outer edge.
book_pts = [[0, 0, 0], [0, 0, 10]]
book_faces = []
for k in range(5):
    t = k * 2 * math.pi / 5 + 0.1 * k
    p, q = len(book_pts), len(book_pts) + 1
    book_pts += [[8 * math.cos(t), 8 * math.sin(t), 1 + k], [8 * math.cos(t), 8 * math.sin(t), 9 - k * 0.5]]
    book_faces += [[0, p, 1], [1, p, q]]
book_pts.append([12, 0, 5])
book_faces.append([2, 3, len(book_pts) - 1])
valid("mixed_book_nonmanifold_spine", encode_obj("book", book_pts, book_faces, 10))

# Bowties and components: two triangle pairs meeting at one vertex each (the later seed names an
# existing vertex), and two separate tetrahedra.
bow_pts = [[0, 0, 0], [4, 1, 0], [4, -1, 0], [-4, 1, 1], [-4, -1, 1],
           [0, 8, 3], [4, 9, 3], [4, 7, 3], [-4, 9, 2], [-4, 7, 2]]
bow_faces = [[0, 1, 2], [0, 3, 4], [5, 6, 7], [5, 8, 9]]
for off in ([20, 0, 0], [0, 20, 5]):
    b = len(bow_pts)
    bow_pts += [[off[0], off[1], off[2]], [off[0] + 5, off[1], off[2]], [off[0], off[1] + 5, off[2]],
                [off[0], off[1], off[2] + 5]]
    bow_faces += [[b, b + 2, b + 1], [b, b + 1, b + 3], [b + 1, b + 2, b + 3], [b, b + 3, b + 2]]
valid("mixed_bowtie_seeds_with_existing_vertices_components", encode_obj("bowtie", bow_pts, bow_faces, 8))

# Leftovers and irregular cells: a small grid, cells repeating a vertex index or a position
# (coincident vertices), one position reached only by an irregular cell, unreferenced vertices
# (one coincident with a grid vertex): leftover points by the kd-tree part.
pts, faces = grid(5, 5, bump=0.8)
faces.append([3, 3, 7])                     # repeats an index
pts.append(list(pts[12]))                   # a coincident copy of vertex 12
faces.append([12, len(pts) - 1, 18])        # repeats a position
pts.append([9.0, 9.0, 2.0])                 # only in an irregular cell
faces.append([len(pts) - 1, len(pts) - 1, 0])
pts += [[7.5, 1.0, 3.0], [-2.0, 6.0, -1.0], list(pts[6])]  # unreferenced
valid("mixed_leftover_points_irregular_cells", encode_obj("leftovers", pts, faces, 9))

# A triangle soup over a grid's vertices: apexes that are existing but not front neighbours (the
# near-vertex search's rank, the raw index), ranks >= 1 among the front neighbours.
W = 9
soup_pts = [[x + rng.uniform(0, 0.3), y + rng.uniform(0, 0.3), rng.uniform(0, 0.4)] for y in range(W) for x in range(W)]
soup_faces = []
for _ in range(220):
    x, y = rng.randrange(W - 1), rng.randrange(W - 1)
    a, b, c, d = y * W + x, y * W + x + 1, (y + 1) * W + x + 1, (y + 1) * W + x
    soup_faces.append([a, b, c] if rng.random() < 0.5 else [a, c, d])
    if rng.random() < 0.25:
        e = rng.randrange(W * W)
        if e not in (a, b):
            soup_faces.append([a, b, e])
valid("mixed_soup_near_vertex_rank_and_raw_index", encode_obj("soup", soup_pts, soup_faces, 8))

# A dense cluster under huge triangles (a large search_shift puts the cluster in a few search
# cells) and a triangle soup on it: near-vertex searches that stop at the 256-visit cap.
cap_pts = [[1000 + rng.randrange(40), 1000 + rng.randrange(40), 1000 + rng.randrange(40)] for _ in range(300)]
cap_faces = []
while len(cap_faces) < 420:
    a, b, c = rng.randrange(300), rng.randrange(300), rng.randrange(300)
    if len({a, b, c}) == 3 and len({tuple(cap_pts[a]), tuple(cap_pts[b]), tuple(cap_pts[c])}) == 3:
        cap_faces.append([a, b, c])
cap_pts += [[0, 0, 0], [60000, 0, 0], [0, 60000, 0], [0, 0, 60000]]
cap_faces += [[300, 301, 302]] * 12 + [[300, 301, 303]]
valid("mixed_cluster_near_vertex_search_cap", encode_obj("cap", cap_pts, cap_faces, 16))

# A real surface: the Beetle (testdata/surfaces/beetle.obj, from alecjacobson/common-3d-test-models
# data/beetle.obj; courtesy of Ivan Sutherland): non-manifold edges, boundaries, two components.
valid("mixed_beetle_real_nonmanifold", encode_file("beetle", os.path.join(root, "testdata", "surfaces", "beetle.obj"), 8))

# --- Prediction modes ------------------------------------------------------------------------
# One sheet per prediction mode, each a mesh on which the encoder picks that mode itself: square
# or triangular lattices (kind), jittered, bent, at a few precisions. The seeds were found by
# trying seeds; the assertion checks that the encoder still picks the mode the name says.
def lattice(seed):
    r = random.Random(seed)
    kind = seed % 4
    w = r.randrange(6, 12)
    jit = r.choice([0, 0.05, 0.15, 0.3])
    bump = r.choice([0, 0.5, 2, 4])
    pts = []
    for y in range(w):
        for x in range(w):
            X, Y = (x + 0.5 * (y % 2), y * 0.8660254) if kind in (0, 1) else (x, y)
            pts.append([X + r.uniform(-jit, jit), Y + r.uniform(-jit, jit),
                        bump * math.sin(0.6 * x) * math.cos(0.4 * y) + r.uniform(-jit, jit)])
    faces = []
    for y in range(w - 1):
        for x in range(w - 1):
            a = y * w + x
            if kind in (0, 1):
                faces += [[a, a + 1, a + w], [a + 1, a + w + 1, a + w]] if y % 2 == 0 else \
                         [[a, a + 1, a + w + 1], [a, a + w + 1, a + w]]
            else:
                faces += [[a, a + 1, a + w + 1], [a, a + w + 1, a + w]]
    return pts, faces, r.choice([8, 10, 12])


for mode, seed in [(0, 1), (1, 5), (2, 31), (3, 28), (4, 22), (5, 16), (6, 13), (7, 21)]:
    pts, faces, bits = lattice(seed)
    data = encode_obj(f"lattice_{seed}", pts, faces, bits)
    assert mixed_header(data)["prediction_mode"] == mode, (seed, mixed_header(data))
    valid(f"mixed_prediction_mode_{mode}", data)

# --- Invalid streams -------------------------------------------------------------------------
src = open(os.path.join(streams, "valid", "mixed_leftover_points_irregular_cells.gnc"), "rb").read()
head, sections, payload = mixed_of(src)
values, offsets, kd_at = split_mixed(payload)
invalid("mixed_truncated_stream", src[:len(src) - 3], "")
invalid("mixed_truncated_header", with_mixed(src, payload[:offsets["prediction_mode"]]), "mixed section: truncated header")
invalid("mixed_unknown_method", edit_field(src, "method", 1), "mixed section: unknown method 1")
invalid("mixed_cell_size_4", edit_field(src, "cell_size", 4), "mixed section: cells of 4 vertices (3 expected)")
invalid("mixed_unknown_flags", edit_field(src, "flags", 8), "mixed section: unknown flags")
invalid("mixed_search_shift_31", edit_field(src, "search_shift", 31), "mixed section: search shift above 30")
invalid("mixed_prediction_mode_32", edit_field(src, "prediction_mode", 32), "mixed section: unknown prediction mode")
invalid("mixed_more_positions_than_vertices",
        edit_field(src, "rest_vertices", values["rest_vertices"] + 30), "mixed section: more positions than vertices")
invalid("mixed_more_irregular_cells_than_cells",
        edit_field(src, "irregular_cells", values["cell_count"] + 1), "mixed section: more irregular cells than cells")
invalid("mixed_kdtree_part_larger_than_the_section",
        edit_field(src, "kdtree_bytes", len(payload)), "mixed section: kd-tree part larger than the section")
invalid("mixed_unused_trailing_bytes", with_mixed(src, payload + b"\x00\x00"), "mixed section: unused bytes at the end")
invalid("mixed_coded_part_cut", with_mixed(src, payload[:-2]), "mixed section: truncated")
# A mixed section and a geometry section: the geometry section of a classic stream of the same
# mesh added to the table.
classic = encode_file("classic", os.path.join(tmp, "leftovers.obj"), 9, "classic")
_, classic_sections = parse(classic)
geometry = [(t, p) for t, p in classic_sections if t == 1]
invalid("mixed_and_geometry_sections", build(head, geometry + sections),
        "a mixed section replaces the geometry and connectivity sections")
# A mixed section in a 2-D stream: the header of a 2-D point set of the same vertex count.
pts2 = [[rng.uniform(0, 10), rng.uniform(0, 10)] for _ in range(values["front_vertices"] + values["rest_vertices"])]
node = os.path.join(tmp, "flat.node")
with open(node, "w") as f:
    f.write(f"{len(pts2)} 2 0 0\n" + "".join(f"{i} {p[0]!r} {p[1]!r}\n" for i, p in enumerate(pts2)))
flat = os.path.join(tmp, "flat.gnc")
subprocess.run([gencode, "encode", node, flat, "--bits", "9", "--no-checksum", "--binary64-grids", "--quiet"], check=True)
flat_head, _ = parse(open(flat, "rb").read())
invalid("mixed_section_in_a_2d_stream", build(flat_head, [(4, payload)]),
        "mixed section: the grid must have 3 dimensions")

# Corrupted coded bytes: the first byte changes (in stream order) that make the decoder refuse
# the stream for each of these reasons.
# (Two rounds, the second with more bit patterns for the refusals added later, so that the
# first round's fixtures stay as committed.)
def first_refusals(wanted, flips):
    found = {}
    for pos in range(coded_at, len(payload)):
        for x in flips:
            damaged = bytearray(payload)
            damaged[pos] ^= x
            ok, err = decodes(with_mixed(src, bytes(damaged)))
            for w in wanted:
                if w not in found and not ok and w in err:
                    found[w] = (pos, x, bytes(damaged))
        if len(found) == len(wanted):
            break
    for w in wanted:
        assert w in found, f"no single changed coded byte gives {w!r}"
    for w, (pos, x, damaged) in sorted(found.items()):
        invalid("mixed_corrupt_coded_" + w.replace(" ", "_").replace(",", ""), with_mixed(src, damaged),
                "mixed section: " + w)


coded_at = kd_at + values["kdtree_bytes"]
first_refusals(["a triangle on a closed edge", "vertex index out of range", "a triangle repeats a vertex",
                "a position outside the grid"], (0x01, 0x10, 0x80, 0xFF, 0x55))
first_refusals(["a vertex index before any vertex", "copy index out of range"],
               (0x01, 0x10, 0x80, 0xFF, 0x55, 0x02, 0x04, 0x08, 0x20, 0x40))
# The header announces one new vertex more than the front decodes (and the copies still account
# for every vertex): the end check after the front.
invalid("mixed_front_vertices_one_more_than_decoded", edit_field(src, "front_vertices", values["front_vertices"] + 1),
        "mixed section: fewer new vertices than the header announces")

# Hand-coded front passes: symbols no encoder writes, range-coded with
# codec/test/reference_range_coder.py (the spec's entropy coder) in place of the source's coded
# part, on its header and kd-tree part. The first symbols of a front pass are the first seed's
# (bitstream.md, "Seeds": per vertex `existing`, then an index or a residual per coordinate), then
# per gate `more`, and for a triangle `flipped`, `is_new` and a new vertex's residuals (its
# prediction is computed, not coded); each model is fresh or used only by these symbols, so
# their states are known whichever context index the decoder picks.
from mixed_hand_coding import HandCoded, first_seed  # noqa: E402
from reference_range_coder import Model  # noqa: E402


h = HandCoded()
h.new_seed_vertex(0, (0, 0, 0))
h.e.bit(h.existing, 0)
h.residual(h.seed_residuals[1], 0, prefix_ones=34)
invalid("mixed_hand_coded_seed_residual_prefix_of_34_ones", h.stream(src), "mixed section: corrupt seed position")
h = HandCoded()
h.new_seed_vertex(0, (0, 0, 0))
h.existing_seed_vertex(0, 0)
h.existing_seed_vertex(0, 0)
invalid("mixed_hand_coded_seed_repeats_a_vertex", h.stream(src), "mixed section: a seed triangle repeats a vertex")
h = HandCoded()
first_seed(h)
more = Model()
for _ in range(3):
    h.e.bit(more, 0)  # each of the seed's gates closes
for i in range(3):
    h.existing_seed_vertex(i, 2)  # the same triangle again, as a second seed
invalid("mixed_hand_coded_seed_on_closed_edges", h.stream(src), "mixed section: a seed triangle on a closed edge")
h = HandCoded()
first_seed(h)
more = Model()
for _ in range(3):
    h.e.bit(more, 0)
h.new_seed_vertex(0, (5, 5, 0))  # a second seed's first vertex: a 4th, where the header says 3
invalid("mixed_hand_coded_seed_beyond_the_front_vertices", h.stream(src, front_vertices=3),
        "mixed section: more new vertices than the header announces")
# A triangle across the first gate with a new apex: the header allows none (3 front vertices),
# or its first residual is 2^33 + 1 (bitstream.md, "Residuals": |w| <= 2^33).
for name, fields, w, expect in (("apex_beyond_the_front_vertices", {"front_vertices": 3}, 1,
                                 "more new vertices than the header announces"),
                                ("residual_beyond_2_33", {}, (1 << 33) + 1, "residual out of range")):
    h = HandCoded()
    first_seed(h)
    h.e.bit(Model(), 1)  # more
    h.e.bit(Model(), 0)  # flipped
    h.e.bit(Model(), 1)  # is_new
    h.residual(HandCoded.residual_models(), w)
    invalid("mixed_hand_coded_" + name, h.stream(src, **fields), "mixed section: " + expect)
# The header's own rules the fixtures above do not reach.
invalid("mixed_more_cells_than_its_size_can_hold", edit_field(src, "cell_count", 1 << 20),
        "mixed section: more cells than its size can hold")
invalid("mixed_front_vertices_without_front_triangles",
        edit_field(src, "irregular_cells", values["cell_count"]), "mixed section: front vertices without front triangles")
no_cells = src
for f in ("irregular_cells", "cell_count", "front_vertices"):
    no_cells = edit_field(no_cells, f, 0)
invalid("mixed_copies_without_cells", no_cells, "mixed section: copies without cells")
# The container's vertex count one more than the positions and their copies make.
_, n_at = read_varint(head, 8)  # after the dimension
n, n_end = read_varint(head, n_at + 1)  # after the bits
invalid("mixed_copies_fewer_than_the_vertex_count", build(head[:n_at + 1] + varint(n + 1) + head[n_end:], sections),
        "mixed section: the copies make")

for name, size, what in written:
    print(f"{name}: {size} bytes, {what}")
