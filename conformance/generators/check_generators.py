#!/usr/bin/env python3
"""Checks that the generators reproduce the committed fixtures byte for byte.

Runs every generator (make_fixtures.py, make_gltf_fixtures.py, make_mixed_fixtures.py,
make_spec_fixtures.py, make_binary32_fixtures.py, make_axis_residual_fixtures.py,
make_magnitude_context_fixtures.py, make_surface_point_fixtures.py, and gencode_attribute_fixture, whose valid streams get their dump) into a
temporary directory, then fails when

  * a file a generator writes differs from the committed one, or is not committed, or
  * a committed fixture (streams/, attributes/, gltf/) is written by no generator and its name
    does not start with `format_0_M_`: those are the fixtures written by the encoder of an
    earlier format version 0.M, kept as committed (no generator writes them any more), which
    check that older streams still decode.

    check_generators.py --gencode build/gltf_tool/gencode \\
        --attribute-fixture build/codec/gencode_attribute_fixture [--keep DIR]
"""
import argparse, filecmp, os, re, shutil, subprocess, sys, tempfile

here = os.path.dirname(os.path.abspath(__file__))
conformance = os.path.dirname(here)
SUITES = ("streams", "attributes", "gltf")
FIXTURE = re.compile(r"\.(gnc|glb|txt|err)$")
FROZEN = re.compile(r"^format_0_\d+_")
GENERATORS = ("make_fixtures.py", "make_gltf_fixtures.py", "make_mixed_fixtures.py", "make_spec_fixtures.py",
              "make_binary32_fixtures.py", "make_axis_residual_fixtures.py", "make_magnitude_context_fixtures.py",
              "make_surface_point_fixtures.py")


def files(root):
    out = set()
    for suite in SUITES:
        for kind in ("valid", "invalid"):
            d = os.path.join(root, suite, kind)
            if os.path.isdir(d):
                out.update(os.path.join(suite, kind, f) for f in os.listdir(d) if FIXTURE.search(f))
    return out


def attribute_fixtures(tool, gencode, out):
    """Runs the C++ writer into out/streams; dumps its valid streams, and gives its invalid ones
    the committed error text once the decoder is checked to refuse them with it."""
    before = files(out)
    subprocess.run([tool, os.path.join(out, "streams")], check=True, capture_output=True)
    for rel in sorted(files(out) - before):
        path = os.path.join(out, rel)
        r = subprocess.run([gencode, "dump", path], capture_output=True)
        if "/valid/" in rel:
            if r.returncode != 0:
                sys.exit(f"{rel}: gencode_attribute_fixture wrote a stream that does not decode")
            open(path[:-4] + ".txt", "wb").write(r.stdout)
        else:
            err = os.path.join(conformance, rel[:-4] + ".err")
            expect = open(err).read() if os.path.exists(err) else None
            if r.returncode == 0 or expect is None or expect not in r.stderr.decode():
                sys.exit(f"{rel}: not refused with its committed error text {expect!r}")
            shutil.copy(err, path[:-4] + ".err")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--gencode", required=True)
    ap.add_argument("--attribute-fixture", required=True)
    ap.add_argument("--keep", help="write into DIR (kept) instead of a temporary directory")
    args = ap.parse_args()
    out = os.path.abspath(args.keep) if args.keep else tempfile.mkdtemp()
    try:
        for g in GENERATORS:
            r = subprocess.run([sys.executable, os.path.join(here, g), args.gencode, "--out", out],
                               capture_output=True, text=True)
            if r.returncode != 0:
                sys.exit(f"{g} failed:\n{r.stdout[-2000:]}{r.stderr[-2000:]}")
        attribute_fixtures(args.attribute_fixture, args.gencode, out)
        produced, committed = files(out), files(conformance)
        differ = sorted(f for f in produced & committed
                        if not filecmp.cmp(os.path.join(out, f), os.path.join(conformance, f), shallow=False))
        new = sorted(produced - committed)
        orphans = sorted(f for f in committed - produced if not FROZEN.match(os.path.basename(f)))
        frozen = len(committed - produced) - len(orphans)
        print(f"generators: {len(produced)} files written, {len(produced & committed) - len(differ)} identical to the "
              f"committed ones; {frozen} committed files of earlier format versions (format_0_M_*) kept as they are")
        for f in differ:
            print("DIFFERS", f)
        for f in new:
            print("NOT COMMITTED", f)
        for f in orphans:
            print("WRITTEN BY NO GENERATOR", f)
        if differ or new or orphans:
            sys.exit("the generators do not reproduce the committed fixtures (conformance/generators/README.md)")
        print("generators: every fixture reproduced byte for byte")
    finally:
        if not args.keep:
            shutil.rmtree(out, ignore_errors=True)


if __name__ == "__main__":
    main()
