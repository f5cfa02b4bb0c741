"""Hand-coded range-coded parts of mixed sections: symbols no encoder writes, range-coded with
codec/test/reference_range_coder.py (the spec's entropy coder), put in place of a source stream's
coded part, on its header and kd-tree part (bitstream.md, "Mixed section"). Shared by the
generators of the mixed section's fixtures."""
import os, sys

from fixture_files import repo
from stream_container import edit_field, mixed_of, split_mixed, with_mixed

sys.path.insert(0, os.path.join(repo, "codec", "test"))
from reference_range_coder import Encoder, Model  # noqa: E402


class HandCoded:
    def __init__(self):
        self.e = Encoder()
        self.existing = Model()
        self.seed_residuals = [self.residual_models() for _ in range(3)]

    @staticmethod
    def residual_models():
        return {"nonzero": Model(), "negative": Model(), "prefix": [Model() for _ in range(34)],
                "suffix": [[Model() for _ in range(3)] for _ in range(34)]}

    def residual(self, m, v, prefix_ones=None):
        """v as a residual (bitstream.md, "Residuals"); prefix_ones: that many prefix bits 1 and
        nothing after (a prefix the decoder refuses)."""
        e = self.e
        e.bit(m["nonzero"], int(v != 0 or prefix_ones is not None))
        if v == 0 and prefix_ones is None:
            return
        e.bit(m["negative"], int(v < 0))
        if prefix_ones is not None:
            for k in range(prefix_ones):
                e.bit(m["prefix"][k], 1)
            return
        u = abs(v)
        k = u.bit_length() - 1
        for i in range(k):
            e.bit(m["prefix"][i], 1)
        e.bit(m["prefix"][k], 0)
        if k >= 1:
            b1 = (u >> (k - 1)) & 1
            e.bit(m["suffix"][k][0], b1)
            if k >= 2:
                b2 = (u >> (k - 2)) & 1
                e.bit(m["suffix"][k][1 + b1], b2)
                low = k - 2
                if low > 32:
                    e.bypass((u >> 32) & ((1 << (low - 32)) - 1), low - 32)
                if low > 0:
                    e.bypass(u & ((1 << min(low, 32)) - 1), min(low, 32))

    def new_seed_vertex(self, j, d):
        self.e.bit(self.existing, 0)
        for x in d:
            self.residual(self.seed_residuals[j], x)

    def existing_seed_vertex(self, index, bits):
        self.e.bit(self.existing, 1)
        if bits:
            self.e.bypass(index, bits)

    def stream(self, source, **fields):
        payload = mixed_of(source)[2]
        values, _, kd = split_mixed(payload)
        coded = payload[:kd + values["kdtree_bytes"]] + self.e.finish()
        out = with_mixed(source, coded)
        for f, v in fields.items():
            out = edit_field(out, f, v)
        return out


def first_seed(h):
    """A seed of three new vertices: (0, 0, 0), (1, 0, 0), (0, 1, 0) (the references: the previous
    seed's first vertex, initially the origin; the first vertex; the first two's mean)."""
    h.new_seed_vertex(0, (0, 0, 0))
    h.new_seed_vertex(1, (1, 0, 0))
    h.new_seed_vertex(2, (0, 1, 0))
