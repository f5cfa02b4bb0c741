#!/usr/bin/env python3
"""End-to-end CLI timings: `gencode encode/decode` against `draco_encoder -cl 10` / `draco_decoder`.

  scripts/e2e_bench.py [--gencode build/gltf_tool/gencode] [--bits 12] [--repeats 5]
                       [--grid N]... MESH...

For every mesh (OBJ/PLY; --grid N writes a binary PLY height field of about N triangles, the
same surface as gencode_bench --synthetic-mesh) both tools encode the same file at the same
quantisation and decode their own stream to a PLY file. Runs are interleaved (gencode, draco,
gencode, ...) so that the machine's load hits both alike; the medians and their ratios are
printed, then the ratios of the fastest runs (the least disturbed by other load). Quote the
ratios: absolute times on a shared machine are noisy.
"""
import argparse, math, os, statistics, struct, subprocess, sys, tempfile, time


def write_grid_ply(path, triangles):
    side = int(math.ceil(math.sqrt(triangles / 2)))
    with open(path, "wb") as f:
        nv, nf = (side + 1) ** 2, 2 * side * side
        f.write(("ply\nformat binary_little_endian 1.0\nelement vertex %d\nproperty float x\n"
                 "property float y\nproperty float z\nelement face %d\n"
                 "property list uchar int vertex_indices\nend_header\n" % (nv, nf)).encode())
        row = bytearray()
        for y in range(side + 1):
            row.clear()
            for x in range(side + 1):
                row += struct.pack("<fff", x, y, 3.0 * math.sin(x * 0.05) * math.cos(y * 0.07))
            f.write(row)
        for y in range(side):
            row.clear()
            for x in range(side):
                a = y * (side + 1) + x
                row += struct.pack("<Biii", 3, a, a + 1, a + side + 2)
                row += struct.pack("<Biii", 3, a, a + side + 2, a + side + 1)
            f.write(row)


def timed(cmd):
    t0 = time.perf_counter()
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    return time.perf_counter() - t0


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--gencode", default="build/gltf_tool/gencode")
    ap.add_argument("--bits", type=int, default=12)
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--grid", type=int, action="append", default=[])
    ap.add_argument("meshes", nargs="*")
    a = ap.parse_args()
    tmp = tempfile.mkdtemp(prefix="gencode_e2e_")
    inputs = list(a.meshes)
    for n in a.grid:
        p = os.path.join(tmp, "grid_%d.ply" % n)
        write_grid_ply(p, n)
        inputs.append(p)
    print("%-22s %9s %9s %6s | %9s %9s %6s | %13s" % ("mesh", "gnc enc", "drc enc", "ratio", "gnc dec", "drc dec", "ratio",
                                                     "fastest e/d"))
    for path in inputs:
        name = os.path.basename(path)
        g, d = os.path.join(tmp, "x.gnc"), os.path.join(tmp, "x.drc")
        gp, dp = os.path.join(tmp, "g.ply"), os.path.join(tmp, "d.ply")
        ge, de, gd, dd = [], [], [], []
        for _ in range(a.repeats):
            ge.append(timed([a.gencode, "encode", path, g, "--bits", str(a.bits), "--quiet"]))
            de.append(timed(["draco_encoder", "-i", path, "-o", d, "-cl", "10", "-qp", str(a.bits)]))
            gd.append(timed([a.gencode, "decode", g, gp, "--quiet"]))
            dd.append(timed(["draco_decoder", "-i", d, "-o", dp]))
        m = [statistics.median(x) * 1000 for x in (ge, de, gd, dd)]
        f = [min(x) for x in (ge, de, gd, dd)]  # the fastest runs: what the machine's load left alone
        print("%-22s %7.0fms %7.0fms %6.2f | %7.0fms %7.0fms %6.2f | %6.2f %6.2f" %
              (name, m[0], m[1], m[0] / m[1], m[2], m[3], m[2] / m[3], f[0] / f[1], f[2] / f[3]))
        sys.stdout.flush()


if __name__ == "__main__":
    main()
