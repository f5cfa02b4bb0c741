#!/usr/bin/env python3
"""Writes the fixtures of magnitude contexts (format 0.8: the mixed section's prediction modes 16
to 31, whose third new-vertex residual takes its context on the bit length of the first two's
magnitudes; extension_spec/bitstream.md, "New apex" and "Magnitude contexts"), and only those
(`streams/valid/magnitude_contexts_*`): run from the repository root after a build,
    python3 conformance/generators/make_magnitude_context_fixtures.py build/gltf_tool/gencode [--out DIR]
The mesh, a height field whose points are displaced in random directions by lengths that vary
from calm regions (a twentieth of a grid cell) to rough ones (a third of a cell, with an
exponential tail), as a scan's noise does, so that the magnitude classes from 0 to 5+ all occur,
is written by the reference encoder twice: by default (it must pick a mode with magnitude
contexts and label the stream 0.8) and with --no-magnitude-contexts (labelled 0.7); both must
decode to the same content. Seven other modes with magnitude contexts (16, 17, 20, 22 in the
frame; 24, 25, 29 on the axes; 28 is the encoder's own pick) are written by editing the mode byte
of small streams (a stream that decodes is valid whatever wrote it: its expected output is the
reference decoder's)."""
import math

from fixture_files import Fixtures, Lcg, arguments, content
from stream_container import mixed_mode_at

gencode, out = arguments(__doc__)
fixtures = Fixtures(gencode, out)


rng = Lcg(2026)
side, step = 20, 40.0
SCALE = 12.0
points = []
for y in range(side):
    for x in range(side):
        # A displacement in a random direction whose length varies from point to point (an
        # exponential law of mean SCALE): large on every axis at once, or small on every one.
        u = [rng.uniform() - 0.5 for _ in range(3)]
        norm = math.sqrt(sum(c * c for c in u)) or 1.0
        region = SCALE * (0.05 + math.sin(0.3 * x + 0.2 * y) ** 8)  # calm and rough regions
        length = -region * math.log(1.0 - rng.uniform())
        jitter = [length * c / norm for c in u]
        z = 20.0 * math.sin(0.35 * x) * math.cos(0.25 * y)
        points.append((x * step + jitter[0], y * step + jitter[1], z + jitter[2]))
cells = []
for y in range(side - 1):
    for x in range(side - 1):
        a = y * side + x
        cells += [(a, a + 1, a + side + 1), (a, a + side + 1, a + side)]

name = "noisy_height_field"
magnitudes = fixtures.encode_mesh(name, points, cells, "--no-surface-points")  # a 0.8 stream (0.9 drops its kd-tree part)
plain = fixtures.encode_mesh(name + "_plain", points, cells, "--no-magnitude-contexts")
at, mode = mixed_mode_at(magnitudes)
assert mode & 16 and magnitudes[5] == 8, (mode, magnitudes[5])
assert not mixed_mode_at(plain)[1] & 16 and plain[5] == 7, mixed_mode_at(plain)
assert len(magnitudes) < len(plain), (len(magnitudes), len(plain))
text = fixtures.valid("streams", "magnitude_contexts_" + name, magnitudes)
twin = fixtures.valid("streams", "magnitude_contexts_" + name + "_without_them", plain)
assert content(text) == content(twin)

# The other modes with magnitude contexts, in the frame as well as on the axes: small noisy
# lattices coded without them, their mode byte given bit 4 (a stream of few vertices still
# decodes; its expected output is the reference decoder's). Each (side, seed) below gives the
# modes listed; the generator checks that each decodes.
def lattice(side, seed):
    r = Lcg(seed)
    pts = [(x * 40.0 + 30 * (r.uniform() - 0.5), y * 40.0 + 30 * (r.uniform() - 0.5),
            20 * math.sin(x) + 30 * (r.uniform() - 0.5)) for y in range(side) for x in range(side)]
    tris = []
    for y in range(side - 1):
        for x in range(side - 1):
            a = y * side + x
            tris += [(a, a + 1, a + side + 1), (a, a + side + 1, a + side)]
    return pts, tris


written = {mode}
for side, seed, modes in [(4, 4, (16, 20)), (5, 4, (17,)), (8, 2, (22,)), (4, 3, (24,)), (4, 1, (25, 29))]:
    small = fixtures.encode_mesh(f"lattice_{side}_{seed}", *lattice(side, seed), "--no-magnitude-contexts")
    at, base = mixed_mode_at(small)
    for other in modes:
        assert other not in written, (side, seed, base, other)
        edited = bytearray(small)
        edited[at] = other
        edited[5] = 8  # the label: a stream with a magnitude mode is a 0.8 stream
        assert fixtures.refusal(bytes(edited)) is None, (side, seed, other)
        fixtures.valid("streams", f"magnitude_contexts_mode_{other}", bytes(edited))
        written.add(other)
print("magnitude context fixtures written")
