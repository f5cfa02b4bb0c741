#!/usr/bin/env python3
"""Writes the fixtures of binary32 grids (format 0.6: the header's flag bit 0 and the generic
attributes' grid kind 2; extension_spec/bitstream.md, "Header" and "Attribute sections"), and
only those (`streams/*/binary32_*`, `streams/invalid/flags_bit_15`): run from the repository root
after a build,
    python3 conformance/generators/make_binary32_fixtures.py build/gltf_tool/gencode [--out DIR]
Two are written by the reference encoder (its default grids); the others are those streams, or the
committed `attributes_every_kind`, edited at the byte level. Each pair written both ways (binary32
fields, and the equal binary64 fields) is checked to decode to the same content."""
import math, os, struct, subprocess

from fixture_files import Fixtures, arguments
from stream_container import build, parse, read_varint

gencode, out = arguments(__doc__)
fixtures = Fixtures(gencode, out)
tmp = fixtures.tmp


def content(text):
    """A dump without its version line: what two labels of one stream share."""
    return [line for line in text.split(b"\n") if not line.startswith(b"version ")]


def valid(name, data, same_as=None):
    text = fixtures.valid("streams", name, data)
    if same_as is not None:
        twin = fixtures.dump(fixtures.path("streams", "valid", same_as))
        assert content(text) == content(twin), name


def invalid(name, data, expect):
    fixtures.invalid("streams", name, data, expect)


def encode(name, points, triangles=(), method="classic"):
    """The reference encoder's stream of a mesh, with its default (binary32) grid, no checksum."""
    src = os.path.join(tmp, name + ".obj")
    with open(src, "w") as f:
        f.writelines(f"v {x!r} {y!r} {z!r}\n" for x, y, z in points)
        f.writelines(f"f {a + 1} {b + 1} {c + 1}\n" for a, b, c in triangles)
    stream_path = os.path.join(tmp, name + ".gnc")
    subprocess.run([gencode, "encode", src, stream_path, "--bits", "11", "--method", method, "--no-checksum", "--no-axis-residuals", "--quiet"],
                   check=True)
    return open(stream_path, "rb").read()


def grid_fields(stream):
    """(offset of the step, d, binary32?) of a stream's header."""
    d, pos = read_varint(stream, 8)
    _, pos = read_varint(stream, pos + 1)  # bits, then the vertex count
    return pos, d, bool(stream[6] & 1)


def with_binary64_header(stream, label):
    """The same stream with its binary32 step and origin written as the equal binary64 values."""
    at, d, binary32 = grid_fields(stream)
    assert binary32 and stream[5] == 6
    values = struct.unpack_from(f"<{d + 1}f", stream, at)
    out = bytearray(stream[:at]) + struct.pack(f"<{d + 1}d", *values) + stream[at + 4 * (d + 1):]
    out[5], out[6] = label, 0
    return bytes(out)


def with_f32(stream, at, value):
    out = bytearray(stream)
    out[at:at + 4] = struct.pack("<f", value)
    return bytes(out)


# --- The header's binary32 grid (flag bit 0) -------------------------------------------------
# Points off the binary32 values (0.1 is not one), so the encoder moves origin and step.
points = [(0.1 + 0.37 * math.cos(i * 2.4), -2.3 + 0.29 * math.sin(i * 1.7), 5.05 + 0.01 * i) for i in range(40)]
cloud = encode("binary32_grid_points", points)
at, d, binary32 = grid_fields(cloud)
assert binary32 and cloud[5] == 6, "the reference encoder writes binary32 grids, labelled 0.6"
valid("binary32_grid_points", cloud)
valid("binary32_grid_points_as_binary64", with_binary64_header(cloud, 4), same_as="binary32_grid_points")
# A subnormal binary32 step is a valid step (every grid point then decodes to about the origin).
valid("binary32_grid_subnormal_step", with_f32(cloud, at, 2.0 ** -140))

side = 7
surface = [(x * 0.3 + 0.01, y * 0.3 - 0.02, 0.05 * ((x * 3 + y * 5) % 4)) for y in range(side) for x in range(side)]
triangles = []
for y in range(side - 1):
    for x in range(side - 1):
        a = y * side + x
        triangles += [(a, a + 1, a + side + 1), (a, a + side + 1, a + side)]
mixed = encode("binary32_grid_mixed", surface, triangles, "mixed")
assert mixed[6] & 1 and mixed[5] == 6
valid("binary32_grid_mixed", mixed)
valid("binary32_grid_mixed_as_binary64", with_binary64_header(mixed, 5), same_as="binary32_grid_mixed")

invalid("binary32_grid_step_zero", with_f32(cloud, at, 0.0), "quantisation step must be positive")
invalid("binary32_grid_step_negative", with_f32(cloud, at, -0.5), "quantisation step must be positive")
invalid("binary32_grid_step_nan", with_f32(cloud, at, math.nan), "quantisation step must be positive")
invalid("binary32_grid_origin_infinite", with_f32(cloud, at + 8, -math.inf), "quantisation origin must be finite")
invalid("binary32_grid_origin_nan", with_f32(cloud, at + 4, math.nan), "quantisation origin must be finite")
# Cut inside the d + 1 four-byte fields: 8-byte fields would need more, 4-byte ones are missing.
invalid("binary32_grid_truncated", cloud[:at + 4 * d], "truncated header (grid)")
bad = bytearray(cloud)
bad[7] = 0x80  # flag bit 15
invalid("flags_bit_15", bytes(bad), "unknown stream flags")


# --- A generic attribute's binary32 grid (grid kind 2) ---------------------------------------
head, sections = parse(fixtures.committed("streams", "valid", "attributes_every_kind"))
uv = [i for i, (t, p) in enumerate(sections) if t == 3 and p[2] == 0 and p[3] == 2][0]  # Generic, 2 components
payload = sections[uv][1]
assert payload[7] == 0, "texture coordinates: grid kind 0"
m = payload[3]
origin_step = struct.unpack_from(f"<{m + 1}d", payload, 8)
narrow = [struct.unpack("<f", struct.pack("<f", v))[0] for v in origin_step]  # each to binary32


def with_attribute(kind, values, width):
    fmt = "f" if width == 4 else "d"
    p = bytes(payload[:7]) + bytes([kind]) + struct.pack(f"<{m + 1}{fmt}", *values) + payload[8 + 8 * (m + 1):]
    edited = list(sections)
    edited[uv] = (3, p)
    return build(head, edited)


with32 = bytearray(with_attribute(2, narrow, 4))
with32[5] = 6  # a 0.6 feature: labelled so
valid("binary32_attribute_grid", bytes(with32))
valid("binary32_attribute_grid_as_binary64", with_attribute(0, narrow, 8), same_as="binary32_attribute_grid")
invalid("binary32_attribute_grid_step_zero", with_attribute(2, narrow[:m] + [0.0], 4),
        "grid step must be positive and finite")
invalid("binary32_attribute_grid_origin_nan", with_attribute(2, [math.nan] + narrow[1:], 4),
        "grid origin must be finite")
edited = list(sections)
edited[uv] = (3, bytes(payload[:7]) + bytes([2]) + struct.pack(f"<{m}f", *narrow[:m]))  # no step
invalid("binary32_attribute_grid_truncated", build(head, edited), "truncated grid parameters")
print("binary32 fixtures written")
