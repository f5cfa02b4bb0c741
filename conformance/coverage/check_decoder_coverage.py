#!/usr/bin/env python3
"""The decoder coverage check: every line of the decoder that a fixture can reach is reached.

Runs every conformance fixture (conformance/run.sh on streams/, attributes/, gltf/) through a
`gencode` built with -DGENCODE_COVERAGE=ON (the codec library instrumented for gcov at -O0), then
reads gcov's JSON (with branch counts) for the decoder's source files (DECODER_FILES below: the
classic method, the mixed section, the attributes, the container and the entropy coder) and
fails when a line that is not executed is neither

  * in a function no fixture enters whose name does not say it decodes (the encoder's functions
    in files shared with the decoder: `kdtree_encode`, the front's encoder side, ...), nor
  * in allowlist.txt, next to this script: each entry a file and a line's text, under a comment
    that says why no valid or invalid stream reaches it (a defensive check the earlier checks
    make unreachable, an encoder branch inside a shared function) or, marked GAP, which fixture
    is still missing;

and when a condition listed in branches.txt (the caps, escapes and bounds) has an outcome that
no fixture takes: line coverage alone counts a line holding a condition and its consequence
once the condition runs.

Also fails on allow-list entries that no longer match an unexecuted line (a fixture now reaches
them, or the code changed): the list stays exact.

    check_decoder_coverage.py --gencode build-cov/gltf_tool/gencode \\
        --objects build-cov/codec/CMakeFiles/gencode_objects.dir [--verbose]
"""
import argparse, glob, gzip, json, os, re, subprocess, sys, tempfile

here = os.path.dirname(os.path.abspath(__file__))
repo = os.path.dirname(os.path.dirname(here))
src = os.path.join(repo, "codec", "src")

# The decoder's files (paths under codec/src). Left out: quantization.cpp and
# connectivity/incidence.cpp (the encoder's only).
DECODER_FILES = [
    "byte_io.h", "crc32c.cpp", "stream_format.cpp", "pipeline.cpp", "range_coder.h", "range_coder.cpp",
    "dequantize.h", "kdtree_coder.cpp", "octahedral.h", "attribute_traversal.h", "attribute_traversal.cpp",
    "attribute_coder.cpp",
    "connectivity/coder.cpp", "connectivity/header.cpp", "connectivity/legacy/method0.h", "connectivity/front.h",
    "connectivity/near_list.h", "connectivity/delaunay_apex.h", "connectivity/apex_ranges.h",
    "connectivity/range_arithmetic.h", "connectivity/symbols.h", "connectivity/candidate_query.h",
    "connectivity/candidate_query.cpp", "connectivity/front_queue.h", "connectivity/face_table.h",
    "connectivity/tuples.h",
    "exact/int128.h", "exact/circumcentre_key.h", "exact/circumsphere_key.h", "exact/wide_int.h",
    "exact/wide_int.cpp", "exact/exact_geometry.h", "exact/exact_geometry.cpp",
    "mixed/mixed_coder.cpp", "mixed/coding_sides.h", "mixed/local_frame.h", "mixed/position_coder.h",
    "mixed/residual_coder.h", "mixed/surface_front.h", "mixed/surface_front.cpp", "mixed/surface_points.cpp",
    "mixed/vertex_copies.h", "mixed/vertex_copies.cpp",
]
# A function that no fixture enters is a gap when its name says it decodes or reads.
DECODER_NAME = re.compile(r"decode|Decode|parse|read|Reader|dequant")


def load_allowlist(path):
    entries = []  # (file, text, line of the list)
    for number, raw in enumerate(open(path), 1):
        line = raw.rstrip("\n")
        if not line.strip() or line.lstrip().startswith("#"):
            continue
        file, sep, text = line.partition(": ")
        if not sep or file not in DECODER_FILES:
            sys.exit(f"{path}:{number}: want 'FILE: LINE TEXT' with FILE one of the decoder's files")
        entries.append((file, text.strip(), number))
    return entries


def branch_gaps(path, source, branches):
    """The lines of branches.txt (FILE: LINE TEXT) with an outcome that no fixture takes, and the
    entries that match no line holding branches."""
    gaps, stale = [], []
    for file, text, number in load_allowlist(path):
        # "TEXT @M": the condition has M outcomes, and gcov lists a template's instantiations one
        # after the other on the line: outcome i is the condition's outcome i mod M.
        fold = re.search(r"\s+@(\d+)$", text)
        if fold:
            text = text[:fold.start()]
        lines = [i + 1 for i, l in enumerate(source[file]) if l.strip() == text]
        found = [n for n in lines if branches.get((file, n))]
        if not found:
            stale.append(f"{path}:{number}: {file}: {text} (no such line with branches)")
        for n in found:
            # The instantiations that run, grouped by their number of outcomes (the same
            # condition compiled alike): each outcome must be taken by one of its group.
            groups = {}
            for count, taken in branches[(file, n)].values():
                if count > 0:
                    group = groups.setdefault(len(taken), [0] * len(taken))
                    groups[len(taken)] = [a + b for a, b in zip(group, taken)]
            if not groups:
                gaps.append(f"codec/src/{file}:{n}: {text} (never executed)")
            if fold:
                m = int(fold.group(1))
                groups = {m: [sum(t[i] for t in groups.values() for i in range(j, len(t), m)) for j in range(m)]}
            for size, taken in sorted(groups.items()):
                missing = [i for i, c in enumerate(taken) if c == 0]
                if missing:
                    gaps.append(f"codec/src/{file}:{n}: {text} (outcomes {missing} of 0..{size - 1} never taken)")
    return gaps, stale


def run_fixtures(gencode):
    for suite in ("streams", "attributes", "gltf"):
        r = subprocess.run([os.path.join(repo, "conformance", "run.sh"), f"{gencode} dump",
                            os.path.join(repo, "conformance", suite)], capture_output=True, text=True)
        print(f"{suite}: {r.stdout.strip().splitlines()[-1] if r.stdout.strip() else r.stderr.strip()}")
        if r.returncode != 0:
            sys.exit(f"the conformance suite fails on {suite}:\n{r.stdout[-3000:]}")


def coverage(objects):
    """{(file, line): count} and {(file, line): {function}} over the decoder's files, and the set
    of functions entered, from gcov's JSON of every translation unit."""
    gcdas = glob.glob(os.path.join(os.path.abspath(objects), "**", "*.gcda"), recursive=True)
    if not gcdas:
        sys.exit(f"no .gcda under {objects}: is gencode built with -DGENCODE_COVERAGE=ON?")
    counts, functions, entered, branches = {}, {}, set(), {}
    names = {}
    with tempfile.TemporaryDirectory() as tmp:
        subprocess.run(["gcov", "-j", "-b", "-p", *gcdas], cwd=tmp, check=True, capture_output=True)
        for path in glob.glob(os.path.join(tmp, "*.gcov.json.gz")):
            data = json.load(gzip.open(path, "rt"))
            for f in data["files"]:
                name = os.path.relpath(os.path.realpath(os.path.join(data.get("current_working_directory", ""),
                                                                     f["file"])), src)
                for fn in f.get("functions", []):
                    names[fn["name"]] = fn["demangled_name"]
                    if fn["execution_count"] > 0:
                        entered.add(fn["name"])
                if name not in DECODER_FILES:
                    continue
                for ln in f["lines"]:
                    key = (name, ln["line_number"])
                    counts[key] = max(counts.get(key, 0), ln["count"])
                    functions.setdefault(key, set()).add(ln.get("function_name", ""))
                    # The line's branch outcomes (exceptional edges left out), per function: a
                    # template's line has them once per instantiation, and a header's once per
                    # translation unit (summed by the function's name).
                    outcomes = [b["count"] for b in ln.get("branches", []) if not b.get("throw")]
                    if outcomes:
                        per_function = branches.setdefault(key, {})
                        count, taken = per_function.get(ln.get("function_name", ""), (0, [0] * len(outcomes)))
                        if len(taken) == len(outcomes):
                            per_function[ln.get("function_name", "")] = (
                                count + ln["count"], [a + b for a, b in zip(taken, outcomes)])
    return counts, functions, entered, names, branches


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--gencode", required=True)
    ap.add_argument("--objects", required=True, help="the gencode_objects target's object directory")
    ap.add_argument("--allowlist", default=os.path.join(here, "allowlist.txt"))
    ap.add_argument("--branches", default=os.path.join(here, "branches.txt"))
    ap.add_argument("--verbose", action="store_true", help="also list the functions no fixture enters")
    ap.add_argument("--reuse", action="store_true", help="read the counts of the last run, without running the fixtures")
    args = ap.parse_args()
    if not args.reuse:
        for old in glob.glob(os.path.join(args.objects, "**", "*.gcda"), recursive=True):
            os.remove(old)
        run_fixtures(args.gencode)
    counts, functions, entered, names, branches = coverage(args.objects)
    source = {f: open(os.path.join(src, f)).read().split("\n") for f in DECODER_FILES}
    allow = load_allowlist(args.allowlist)
    allowed = {(f, t) for f, t, _ in allow}
    used, missed, skipped = set(), [], set()
    for (file, line), count in sorted(counts.items()):
        if count > 0:
            continue
        fns = functions[(file, line)]
        text = source[file][line - 1].strip()
        if not any(fn in entered for fn in fns) and not any(DECODER_NAME.search(names.get(fn, fn)) for fn in fns):
            skipped.update(names.get(fn, fn) for fn in fns)
            continue
        if (file, text) in allowed:
            used.add((file, text))
            continue
        missed.append(f"codec/src/{file}:{line}: {text}")
    stale = [f"{args.allowlist}:{n}: {f}: {t}" for f, t, n in allow if (f, t) not in used]
    hit = sum(1 for c in counts.values() if c > 0)
    print(f"decoder lines executed by the fixtures: {hit} of {len(counts)}; allowed unexecuted: {len(used)} "
          f"entries; functions no fixture enters, not decoders by name (ignored): {len(skipped)}")
    if args.verbose:
        for fn in sorted(skipped):
            print("  not entered:", fn)
    branch_missed, branch_stale = branch_gaps(args.branches, source, branches)
    checked = sum(1 for f, t, _ in load_allowlist(args.branches))
    print(f"branch-checked lines ({os.path.basename(args.branches)}): {checked} entries, "
          f"{len(branch_missed)} with an outcome no fixture takes")
    for m in missed:
        print("NOT COVERED", m)
    for s in stale:
        print("STALE ALLOW-LIST ENTRY", s)
    for m in branch_missed:
        print("BRANCH NOT TAKEN", m)
    for s in branch_stale:
        print("STALE BRANCH ENTRY", s)
    if missed or stale or branch_missed or branch_stale:
        sys.exit(f"{len(missed)} decoder lines no fixture reaches, {len(stale)} stale allow-list entries, "
                 f"{len(branch_missed)} branch-checked lines with an outcome no fixture takes, {len(branch_stale)} "
                 f"stale branch entries: add a fixture (conformance/generators/) or, when no stream can reach the "
                 f"line, an allow-list entry saying why")
    print("decoder coverage: every reachable line is reached")


if __name__ == "__main__":
    main()
