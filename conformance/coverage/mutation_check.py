#!/usr/bin/env python3
"""The mutation check: change one decoder branch at a time to its other reading, rebuild
`gencode`, and confirm that some conformance fixture fails. A mutant that passes every fixture is
a decoder bug the suite cannot see.

    conformance/coverage/mutation_check.py BUILD_DIR [TEXT]   (a configured build tree, e.g. build-cov;
                                                              TEXT: only the mutants whose description has it)

Each mutant is applied to the worktree's source, built (`cmake --build BUILD_DIR --target
gencode`), run over streams/, attributes/ and gltf/ (exit status only: run.sh --any-error), and
reverted; the tree is rebuilt unmutated at the end. Prints one line per mutant; exits non-zero
when a mutant survives or does not apply. Slow (a rebuild per mutant): a step for scripts, not a
ctest test."""
import os, subprocess, sys

here = os.path.dirname(os.path.abspath(__file__))
repo = os.path.dirname(os.path.dirname(here))

# (file under codec/src, text, replacement, what the mutant decodes differently)
MUTANTS = [
    ("stream_format.cpp", "if (expected != actual)", "if (false && expected != actual)",
     "the checksum is never compared"),
    ("stream_format.cpp", "} else if (s.type < kFirstAncillarySection) {", "} else if (s.type != 0) {",
     "ancillary sections refused"),
    ("connectivity/range_arithmetic.h", "(uint64_t(top) & 0xFFFFFFFFull)", "(uint64_t(top) & 0xFFFFFFFEull)",
     "the face key keeps 31 bits after the leading one, not 32"),
    ("connectivity/range_arithmetic.h", "const u128 top = len > 33 ? x >> (len - 33) : x << (33 - len);",
     "const u128 top = len > 33 ? (x >> (len - 33)) | (x & 1) : x << (33 - len);",
     "the face key's truncation keeps the lowest bit of x"),
    ("connectivity/coder.cpp", "tuple[0] = previous_first_ += step;", "tuple[0] = previous_first_ + step;",
     "a seed's first vertex is coded from the first seed's, not the previous one's"),
    ("attribute_coder.cpp", "  double side_memory_ = 1.0;", "  double side_memory_ = -1.0;",
     "shape-preserving texture coordinates: the side memory starts at -1"),
    ("attribute_coder.cpp", "if (!oct_from_int(g, n[0], n[1], n[2], s, t)) predict_unit_neighbours(v, g, s, t);",
     "if (!oct_from_int(g, n[0], n[1], n[2], s, t)) s = t = g.centre;",
     "geometric normals: N = 0 predicts +z instead of method 0's prediction"),
    ("attribute_coder.cpp", "if (x < range.lo || x > range.hi) return \"integer outside its component type's range\";",
     "if (x < range.lo || x >= range.hi) return \"integer outside its component type's range\";",
     "integers: the type's largest value refused (float32: 2^24)"),
    ("connectivity/symbols.h", "range = int64_t(symbol) - kRangeOffset;",
     "range = int64_t(symbol) < kRangeOffset ? 0 : int64_t(symbol) - kRangeOffset;",
     "a negative range symbol read as range 0"),
    ("connectivity/symbols.h", "range = z == 0 ? kRawApex : unzigzag(z);", "range = z == 0 ? kRawApex : -unzigzag(z);",
     "the range escape's zigzag with the other sign"),
    ("connectivity/coder.cpp", "if (has_repeated_vertex(tuple, cell_size))",
     "if (false && has_repeated_vertex(tuple, cell_size))", "a seed cell that repeats a vertex accepted"),
    ("connectivity/delaunay_apex.h", "if (visits++ == kDelaunayVisits) return false;",
     "if (visits++ == 2 * kDelaunayVisits) return false;", "the Delaunay search's cap at 1024 visits, not 512"),
    ("connectivity/apex_ranges.h", "if (visits++ == kMaxRank) return false;",
     "if (visits++ == 2 * kMaxRank) return false;", "a circumradius range's walk capped at 8192 visits, not 4096"),
]


def run(cmd, **kw):
    return subprocess.run(cmd, capture_output=True, text=True, **kw)


def build(build_dir):
    r = run(["cmake", "--build", build_dir, "--target", "gencode", "-j2"])
    if r.returncode != 0:
        sys.exit("build failed:\n" + r.stdout[-2000:] + r.stderr[-2000:])


def failing_fixtures(gencode):
    failed = []
    for suite in ("streams", "attributes", "gltf"):
        r = run([os.path.join(repo, "conformance", "run.sh"), f"{gencode} dump", os.path.join(repo, "conformance", suite),
                 "--any-error"])
        failed += [l.split()[1].rstrip(":") for l in r.stdout.splitlines() if l.startswith("FAIL ")]
    return failed


def main():
    if len(sys.argv) not in (2, 3):
        sys.exit(__doc__)
    build_dir = os.path.abspath(sys.argv[1])
    only = sys.argv[2] if len(sys.argv) == 3 else ""  # the mutants whose description contains it
    mutants = [m for m in MUTANTS if only in m[3]]
    gencode = os.path.join(build_dir, "gltf_tool", "gencode")
    survivors = 0
    try:
        for file, old, new, what in mutants:
            path = os.path.join(repo, "codec", "src", file)
            source = open(path).read()
            if source.count(old) != 1:
                print(f"DOES NOT APPLY  {file}: {what}")
                survivors += 1
                continue
            open(path, "w").write(source.replace(old, new))
            try:
                build(build_dir)
                failed = failing_fixtures(gencode)
            finally:
                open(path, "w").write(source)
            verdict = f"killed by {len(failed)} fixtures ({', '.join(failed[:3])}{', ...' if len(failed) > 3 else ''})" \
                if failed else "SURVIVED"
            survivors += not failed
            print(f"{verdict:70s} {file}: {what}", flush=True)
    finally:
        build(build_dir)
    print(f"mutation check: {len(mutants) - survivors} of {len(mutants)} mutants killed")
    sys.exit(1 if survivors else 0)


if __name__ == "__main__":
    main()
