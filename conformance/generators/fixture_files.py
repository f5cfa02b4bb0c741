"""Writing fixtures, shared by the generators: the command line (`GENCODE [--out DIR]`), and the
valid and invalid fixture writers with their checks.

A valid fixture is written with its expected output (`NAME.txt`, what `gencode dump` prints); an
invalid one with the text the reference decoder's error contains (`NAME.err`), after checking
that the decoder refuses it with that text. `--out DIR` writes under DIR instead of
conformance/ (DIR/streams/valid, ...): check_generators.py runs every generator into a temporary
directory and compares with the committed fixtures."""
import argparse, os, subprocess, tempfile

conformance = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
repo = os.path.dirname(conformance)


def arguments(doc):
    """(gencode, out): the generator's command line."""
    ap = argparse.ArgumentParser(description=doc, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("gencode", help="the reference `gencode` (build/gltf_tool/gencode)")
    ap.add_argument("--out", default=conformance, help="where to write (default: conformance/ itself)")
    args = ap.parse_args()
    return os.path.abspath(args.gencode), os.path.abspath(args.out)


class Lcg:
    """A fixed pseudo-random sequence (the same on every Python): Knuth's MMIX constants."""

    def __init__(self, seed):
        self.state = seed

    def uniform(self):
        self.state = (self.state * 6364136223846793005 + 1442695040888963407) % (1 << 64)
        return (self.state >> 11) / float(1 << 53)


def content(text):
    """A dump without its version line: what two labels of one stream share."""
    return [line for line in text.split(b"\n") if not line.startswith(b"version ")]


class Fixtures:
    """Writes fixtures under out/SUITE/valid and out/SUITE/invalid (SUITE: streams, attributes,
    gltf), and reads committed ones from conformance/."""

    def __init__(self, gencode, out):
        self.gencode, self.out = gencode, out
        self.tmp = tempfile.mkdtemp()
        self.written = []  # (suite, kind, name, ext, bytes, what: the dump or the error text)

    def path(self, suite, kind, name, ext=".gnc"):
        d = os.path.join(self.out, suite, kind)
        os.makedirs(d, exist_ok=True)
        return os.path.join(d, name + ext)

    def committed(self, suite, kind, name, ext=".gnc"):
        return open(os.path.join(conformance, suite, kind, name + ext), "rb").read()

    def run(self, path):
        return subprocess.run([self.gencode, "dump", path], capture_output=True)

    def dump(self, path):
        r = self.run(path)
        if r.returncode != 0:
            raise SystemExit(f"{path} does not decode: {r.stderr.decode()}")
        return r.stdout

    def valid(self, suite, name, data, ext=".gnc"):
        path = self.path(suite, "valid", name, ext)
        open(path, "wb").write(data)
        text = self.dump(path)
        open(path[: -len(ext)] + ".txt", "wb").write(text)
        self.written.append((suite, "valid", name, ext, data, text))
        return text

    def invalid(self, suite, name, data, expect, ext=".gnc"):
        path = self.path(suite, "invalid", name, ext)
        open(path, "wb").write(data)
        r = self.run(path)
        assert r.returncode != 0, f"{name}: decodes, but is meant to be invalid"
        assert expect in r.stderr.decode(), (name, r.stderr.decode())
        open(path[: -len(ext)] + ".err", "w").write(expect)
        self.written.append((suite, "invalid", name, ext, data, expect))

    def encode_mesh(self, name, points, triangles, *extra):
        """The stream of a triangle mesh (points, 0-based triangles) by the mixed method at 10 bits
        without a checksum, with `extra` encoder options."""
        src = os.path.join(self.tmp, name + ".obj")
        with open(src, "w") as f:
            f.writelines(f"v {x!r} {y!r} {z!r}\n" for x, y, z in points)
            f.writelines(f"f {a + 1} {b + 1} {c + 1}\n" for a, b, c in triangles)
        stream_path = os.path.join(self.tmp, name + ".gnc")
        subprocess.run([self.gencode, "encode", src, stream_path, "--bits", "10", "--method", "mixed",
                        "--no-checksum", "--quiet", *extra], check=True)
        return open(stream_path, "rb").read()

    def refusal(self, data):
        """The reference decoder's error text for data, or None when it decodes."""
        path = os.path.join(self.tmp, "probe.gnc")
        open(path, "wb").write(data)
        r = self.run(path)
        return None if r.returncode == 0 else r.stderr.decode()
