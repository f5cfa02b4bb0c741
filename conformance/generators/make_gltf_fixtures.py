#!/usr/bin/env python3
"""Regenerates conformance/gltf/ and conformance/attributes/ with the reference transcoder (run
from the repo root after a build: python3 conformance/generators/make_gltf_fixtures.py build/gltf_tool/gencode).

gltf/valid/NAME.glb: assets compressed with EXT_gencode_compression, with NAME.txt, the canonical
glTF dump of the decoded asset (conformance/README.md). gltf/invalid/NAME.glb: a valid one damaged
in the one way its name says, with NAME.err, the reference decoder's error text.
attributes/valid|invalid/NAME.gnc: the raw streams of those primitives (format 0.3 attribute
sections), with their stream dumps, and streams whose attribute section headers are damaged.
Only rerun it for a deliberate format change: the fixtures pin the format."""
import base64, json, math, os, struct, subprocess, sys

from fixture_files import Fixtures, arguments, repo
from stream_container import read_varint as varint

gencode, here = arguments(__doc__)  # here: where the fixtures go (conformance/ unless --out)
fixtures = Fixtures(gencode, here)
testdata = os.path.join(repo, "testdata", "gltf")
tmp = fixtures.tmp
for sub in ("gltf/valid", "gltf/invalid", "attributes/valid", "attributes/invalid"):
    os.makedirs(os.path.join(here, sub), exist_ok=True)


def run(*args, ok=True):
    r = subprocess.run([gencode, *args], capture_output=True)
    if ok and r.returncode != 0:
        sys.exit(f"{' '.join(args)}: {r.stderr.decode()}")
    return r


# --- GLB reading and writing ------------------------------------------------------------------
def read_glb(path):
    data = open(path, "rb").read()
    assert data[:4] == b"glTF"
    jlen = struct.unpack_from("<I", data, 12)[0]
    doc = json.loads(data[20:20 + jlen])
    bin_chunk = b""
    at = 20 + jlen
    if at + 8 <= len(data):
        blen = struct.unpack_from("<I", data, at)[0]
        bin_chunk = data[at + 8:at + 8 + blen]
    return doc, bytearray(bin_chunk)


def write_glb(path, doc, bin_chunk):
    text = json.dumps(doc, separators=(",", ":")).encode()
    text += b" " * (-len(text) % 4)
    body = bytes(bin_chunk) + b"\0" * (-len(bin_chunk) % 4)
    out = struct.pack("<4sII", b"glTF", 2, 12 + 8 + len(text) + (8 + len(body) if body else 0))
    out += struct.pack("<I4s", len(text), b"JSON") + text
    if body:
        out += struct.pack("<I4s", len(body), b"BIN\0") + body
    open(path, "wb").write(out)


def write_gltf(path, doc, buffer):
    doc["buffers"] = [{"byteLength": len(buffer),
                       "uri": "data:application/octet-stream;base64," + base64.b64encode(buffer).decode()}]
    json.dump(doc, open(path, "w"))


# --- Small generated assets: the modes and attribute kinds the shipped samples lack ------------
class Asset:
    def __init__(self):
        self.buf = bytearray()
        self.doc = {"asset": {"version": "2.0", "generator": "make_gltf_fixtures.py"},
                    "accessors": [], "bufferViews": [], "meshes": [], "nodes": [], "scenes": [{"nodes": []}],
                    "scene": 0}

    def accessor(self, values, gltf_type, fmt, component_type, normalized=False, minmax=False):
        self.buf += b"\0" * (-len(self.buf) % 4)
        off = len(self.buf)
        flat = [x for v in values for x in (v if isinstance(v, (list, tuple)) else [v])]
        self.buf += struct.pack("<" + fmt * len(flat), *flat)
        self.doc["bufferViews"].append({"buffer": 0, "byteOffset": off, "byteLength": len(self.buf) - off})
        a = {"bufferView": len(self.doc["bufferViews"]) - 1, "componentType": component_type,
             "count": len(values), "type": gltf_type}
        if normalized:
            a["normalized"] = True
        if minmax:
            n = len(values[0])
            a["min"] = [min(v[i] for v in values) for i in range(n)]
            a["max"] = [max(v[i] for v in values) for i in range(n)]
        self.doc["accessors"].append(a)
        return len(self.doc["accessors"]) - 1

    def mesh(self, primitives):
        self.doc["meshes"].append({"primitives": primitives})
        self.doc["nodes"].append({"mesh": len(self.doc["meshes"]) - 1})
        self.doc["scenes"][0]["nodes"].append(len(self.doc["nodes"]) - 1)


def generated_assets():
    # Points with colours (POINTS: the geometry coder alone) and a custom float attribute.
    a = Asset()
    pts = [(math.cos(i * 2.4) * (1 + i % 7), math.sin(i * 2.4) * (1 + i % 7), 0.1 * (i % 11)) for i in range(60)]
    col = [((i * 37) % 256, (i * 91) % 256, 200, 255) for i in range(60)]
    a.mesh([{"mode": 0, "attributes": {
        "POSITION": a.accessor(pts, "VEC3", "f", 5126, minmax=True),
        "COLOR_0": a.accessor(col, "VEC4", "B", 5121, normalized=True),
        "_INTENSITY": a.accessor([0.01 * i for i in range(60)], "SCALAR", "f", 5126)}}])
    write_gltf(os.path.join(tmp, "points_colors.gltf"), a.doc, a.buf)
    # A line strip with a feature id, and a triangle strip with 16-bit normalised texture coordinates.
    a = Asset()
    curve = [(math.cos(i * 0.4), math.sin(i * 0.4), 0.05 * i) for i in range(30)]
    a.mesh([{"mode": 3, "attributes": {
        "POSITION": a.accessor(curve, "VEC3", "f", 5126, minmax=True),
        "_FEATURE_ID_0": a.accessor([i // 10 for i in range(30)], "SCALAR", "H", 5123)}}])
    grid = [(x * 0.5, (x % 2) * 0.7, 0.0) for x in range(12)]
    uv = [(int(65535 * x / 11), 65535 * (x % 2)) for x in range(12)]
    a.mesh([{"mode": 5, "attributes": {
        "POSITION": a.accessor(grid, "VEC3", "f", 5126, minmax=True),
        "TEXCOORD_0": a.accessor(uv, "VEC2", "H", 5123, normalized=True)}}])
    write_gltf(os.path.join(tmp, "line_strip_and_triangle_strip.gltf"), a.doc, a.buf)


generated_assets()
inputs = [
    ("box", os.path.join(testdata, "Box.glb"), []),
    ("box_from_draco", os.path.join(testdata, "Box_draco.glb"), []),
    ("simple_skin", os.path.join(testdata, "SimpleSkin", "simple_skin.gltf"), []),
    ("morph_cube_tangents", os.path.join(testdata, "AnimatedMorphCube", "AnimatedMorphCube.gltf"), []),
    ("pos_color", os.path.join(testdata, "draco_test_pos_color", "test_pos_color.gltf"), []),
    ("points_colors", os.path.join(tmp, "points_colors.gltf"), []),
    ("line_strip_and_triangle_strip", os.path.join(tmp, "line_strip_and_triangle_strip.gltf"), []),
    ("box_fallback", os.path.join(testdata, "Box.glb"), ["--fallback"]),
    ("box_low_bits", os.path.join(testdata, "Box.glb"), ["-qp", "6", "-qn", "4", "--per-primitive-grid"]),
    # 30-bit positions: the geometric normals' octahedral quotients need 128 bits (octahedral.h).
    ("box_30_bit_positions", os.path.join(testdata, "Box.glb"), ["-qp", "30"]),
]
for name, src, extra in inputs:
    out = os.path.join(here, "gltf", "valid", name + ".glb")
    run("compress", src, out, "--method", "classic", "--no-checksum", "--binary64-grids", "--quiet", *extra)  # the classic method's assets
    if extra == ["--fallback"]:
        # The fallback buffer is a file beside the .glb; conformance keeps single files, so the
        # fallback copy moves into the GLB's BIN chunk (a second buffer view set in buffer 0).
        doc, binc = read_glb(out)
        side = os.path.join(os.path.dirname(out), doc["buffers"][1]["uri"])
        fb = open(side, "rb").read()
        os.remove(side)
        binc += b"\0" * (-len(binc) % 4)
        base = len(binc)
        binc += fb
        for v in doc["bufferViews"]:
            if v["buffer"] == 1:
                v["buffer"], v["byteOffset"] = 0, v.get("byteOffset", 0) + base
        doc["buffers"] = [{"byteLength": len(binc)}]
        write_glb(out, doc, binc)
    open(out[:-4] + ".txt", "wb").write(run("dump", out).stdout)
    # Each primitive's raw stream, for stream-level decoders.
    doc, binc = read_glb(out)
    k = 0
    for m in doc["meshes"]:
        for p in m["primitives"]:
            ext = p.get("extensions", {}).get("EXT_gencode_compression")
            if not ext:
                continue
            v = doc["bufferViews"][ext["bufferView"]]
            stream = binc[v.get("byteOffset", 0):v.get("byteOffset", 0) + v["byteLength"]]
            g = os.path.join(here, "attributes", "valid", f"{name}_{k}.gnc")
            open(g, "wb").write(stream)
            open(g[:-4] + ".txt", "wb").write(run("dump", g).stdout)
            k += 1


# --- Invalid assets ---------------------------------------------------------------------------
def invalid_glb(name, damage, expect):
    doc, binc = read_glb(os.path.join(here, "gltf", "valid", "simple_skin.glb"))
    prim = doc["meshes"][0]["primitives"][0]
    damage(doc, prim, binc)
    path = os.path.join(here, "gltf", "invalid", name + ".glb")
    write_glb(path, doc, binc)
    fixtures.invalid("gltf", name, open(path, "rb").read(), expect, ext=".glb")


def ext(p):
    return p["extensions"]["EXT_gencode_compression"]


invalid_glb("no_buffer_view", lambda d, p, b: ext(p).pop("bufferView"), "has no integer bufferView")
invalid_glb("buffer_view_out_of_range", lambda d, p, b: ext(p).update(bufferView=99), "bad bufferView")
invalid_glb("position_id_not_0", lambda d, p, b: ext(p)["attributes"].update(POSITION=1), "POSITION must have id 0")
invalid_glb("no_position_entry", lambda d, p, b: ext(p)["attributes"].pop("POSITION"), "must name POSITION")
invalid_glb("attribute_id_not_in_stream", lambda d, p, b: ext(p)["attributes"].update(JOINTS_0=9),
            "the stream has no attribute 9")
invalid_glb("attribute_not_in_extension", lambda d, p, b: ext(p)["attributes"].pop("WEIGHTS_0"),
            "is not in EXT_gencode_compression")
invalid_glb("mode_lines_for_triangles", lambda d, p, b: p.update(mode=1), "does not match the stream's cells")
invalid_glb("no_indices", lambda d, p, b: p.pop("indices"), "need an indices accessor")
invalid_glb("vertex_count_mismatch",
            lambda d, p, b: d["accessors"][p["attributes"]["POSITION"]].update(
                count=d["accessors"][p["attributes"]["POSITION"]]["count"] + 1), "POSITION says")
invalid_glb("component_type_mismatch",
            lambda d, p, b: d["accessors"][p["attributes"]["JOINTS_0"]].update(componentType=5121),
            "the accessor describes something else")
invalid_glb("index_count_mismatch",
            lambda d, p, b: d["accessors"][p["indices"]].update(count=d["accessors"][p["indices"]]["count"] - 3),
            "corner indices")
invalid_glb("stream_truncated",
            lambda d, p, b: d["bufferViews"][ext(p)["bufferView"]].update(
                byteLength=d["bufferViews"][ext(p)["bufferView"]]["byteLength"] - 5), "truncated stream")


# --- Invalid attribute sections ---------------------------------------------------------------


def attribute_sections(stream):
    """Offsets of each attribute section's payload (type 3), from the container header."""
    at = 8
    d, at = varint(stream, at)
    at += 1
    _, at = varint(stream, at)
    at += 8 * (d + 1)
    for _ in range(d):
        _, at = varint(stream, at)
    count, at = varint(stream, at)
    table = []
    for _ in range(count):
        t, at = varint(stream, at)
        s, at = varint(stream, at)
        table.append((t, s))
    out, offset = [], at
    for t, s in table:
        if t == 3:
            out.append(offset)
        offset += s
    return out


base = open(os.path.join(here, "attributes", "valid", "simple_skin_0.gnc"), "rb").read()
first = attribute_sections(base)[0]
_, after_id = varint(base, first + 1)


def invalid_stream(name, data, expect):
    fixtures.invalid("attributes", name, data, expect)


def damaged(at, value):
    b = bytearray(base)
    b[at] = value
    return bytes(b)


invalid_stream("attribute_unknown_method", damaged(first, 0x7F), "")
invalid_stream("attribute_unknown_kind", damaged(after_id, 9), "")
invalid_stream("attribute_zero_components", damaged(after_id + 1, 0), "components must be 1..16")
invalid_stream("attribute_unknown_type", damaged(after_id + 2, 9), "")
invalid_stream("attribute_normalized_2", damaged(after_id + 3, 2), "normalized must be 0 or 1")
invalid_stream("attribute_truncated", base[:-2], "")
print("fixtures written")
