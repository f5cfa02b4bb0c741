#!/usr/bin/env python3
"""Regenerates conformance/streams/ with the reference encoder (run from the repo root after a
build: python3 conformance/make_fixtures.py build/gltf_tool/gencode). Valid streams come with
their canonical dump; invalid ones are valid streams damaged in one documented way, each with
the reference decoder's error text. Only rerun it for a deliberate format change: the fixtures
pin the format."""
import os, random, struct, subprocess, sys, tempfile

gencode = sys.argv[1]
root = os.path.join(os.path.dirname(os.path.abspath(__file__)), "streams")
os.makedirs(os.path.join(root, "valid"), exist_ok=True)
os.makedirs(os.path.join(root, "invalid"), exist_ok=True)
tmp = tempfile.mkdtemp()
rng = random.Random(2026)


def encode(name, points, dim, bits, extra=()):
    node = os.path.join(tmp, name + ".node")
    with open(node, "w") as f:
        f.write(f"{len(points)} {dim} 0 0\n")
        for i, p in enumerate(points):
            f.write(f"{i} " + " ".join(repr(float(x)) for x in p) + "\n")
    out = os.path.join(tmp, name + ".gnc")
    subprocess.run([gencode, "encode", node, out, "--bits", str(bits), "--quiet", *extra], check=True)
    return open(out, "rb").read()


def valid(name, data):
    path = os.path.join(root, "valid", name + ".gnc")
    open(path, "wb").write(data)
    dump = subprocess.run([gencode, "dump", path], check=True, capture_output=True).stdout
    open(path[:-4] + ".txt", "wb").write(dump)


def invalid(name, data, expect):
    path = os.path.join(root, "invalid", name + ".gnc")
    open(path, "wb").write(data)
    r = subprocess.run([gencode, "dump", path], capture_output=True, text=True)
    assert r.returncode != 0, name
    assert expect in r.stderr, (name, r.stderr)
    open(path[:-4] + ".err", "w").write(expect)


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

base = encode("sph_inv", sphere[:50], 3, 12)
for cut in (0, 3, 7, 20, len(base) // 2, len(base) - 1):
    invalid(f"truncated_{cut}", base[:cut], "" if cut >= 8 else "not a GEncode stream")
b = bytearray(base); b[0] = ord("X"); invalid("bad_magic", bytes(b), "bad magic")
b = bytearray(base); b[4] = 1; invalid("major_version_1", bytes(b), "unsupported stream version")
b = bytearray(base); b[5] = 99; invalid("minor_version_99", bytes(b), "unsupported stream version")
b = bytearray(base); b[6] = 1; invalid("flags_set", bytes(b), "unknown stream flags")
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
