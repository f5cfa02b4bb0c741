#!/usr/bin/env python3
"""Second, independent implementation of the GEncode range coder, written from the spec
(extension_spec/bitstream.md, "Entropy coder"), used to derive the known-answer vectors of
range_coder_test.cpp. Run: python3 reference_range_coder.py"""


def adapt_shift(count):
    return min((count + 2).bit_length() - 1, 7)


class Model:
    def __init__(self):
        self.p0, self.count = 32768, 0

    def update(self, bit):
        s = adapt_shift(self.count)
        self.p0 = self.p0 - (self.p0 >> s) if bit else self.p0 + ((65536 - self.p0) >> s)
        self.count = min(self.count + 1, 255)


class Encoder:
    def __init__(self):
        self.low, self.range, self.cache, self.pending, self.out = 0, 0xFFFFFFFF, 0, 1, []
        self.first = True

    def _shift(self):
        if self.low < 0xFF000000 or self.low >= 1 << 32:
            carry = self.low >> 32
            byte = self.cache
            while self.pending:
                if self.first:
                    self.first = False
                else:
                    self.out.append((byte + carry) & 0xFF)
                byte = 0xFF
                self.pending -= 1
            self.cache = (self.low >> 24) & 0xFF
        self.pending += 1
        self.low = (self.low & 0xFFFFFF) << 8

    def _norm(self):
        while self.range < 1 << 24:
            self.range <<= 8
            self._shift()

    def bit(self, m, b):
        bound = (self.range >> 16) * m.p0
        if b:
            self.low += bound
            self.range -= bound
        else:
            self.range = bound
        m.update(b)
        self._norm()

    def bypass(self, value, n):
        for i in reversed(range(n)):
            self.range >>= 1
            if (value >> i) & 1:
                self.low += self.range
            self._norm()

    def finish(self):
        for _ in range(5):
            self._shift()
        return bytes(self.out)

    def finish_short(self):
        """The connectivity section's method 1: the value of [low, low + range) with the most
        zero low bytes (2^32, 2^24, 2^16 or 2^8 aligned), flushed, then up to 4 trailing zero
        bytes dropped (the decoder reads them back as virtual zeros)."""
        top = self.low + self.range
        for shift in (32, 24, 16, 8):
            v = -(-self.low // (1 << shift)) * (1 << shift)
            if v < top:
                self.low = v
                break
        before = len(self.out)
        out = list(self.finish())
        for _ in range(4):
            if len(out) > before and out[-1] == 0:
                out.pop()
        return bytes(out)


def fnv1a(data):
    h = 1469598103934665603
    for b in data:
        h = ((h ^ b) * 1099511628211) & 0xFFFFFFFFFFFFFFFF
    return h


def exp_golomb(e, models, v):
    """v as an Exp-Golomb value (bitstream.md, "Exp-Golomb values"): prefix bit i in models[min(i, 15)],
    then the suffix as bypass bits."""
    x = v + 1
    k = x.bit_length() - 1
    for i in range(k + 1):
        e.bit(models[min(i, 15)], int(i < k))
    if k:
        e.bypass(x - (1 << k), k)


def short_stream(e):
    m = Model()
    for b in [0, 1, 1, 0, 1, 1, 1, 0]:
        e.bit(m, b)
    e.bypass(0xA5, 8)
    return e


def lcg_stream(e):
    """4096 bits of a fixed LCG pattern through 3 contexts, interleaved with bypass fields."""
    ms, x = [Model(), Model(), Model()], 12345
    for i in range(4096):
        x = (x * 1103515245 + 12345) & 0x7FFFFFFF
        ctx = i % 3
        e.bit(ms[ctx], 1 if (x >> 16) % (ctx + 2) == 0 else 0)
        if i % 64 == 63:
            e.bypass(x & 0xFFFFF, 20)
    return e


if __name__ == "__main__":
    print("empty:", Encoder().finish().hex())
    print("short:", short_stream(Encoder()).finish().hex())
    out = lcg_stream(Encoder()).finish()
    print("lcg: size", len(out), "fnv1a", hex(fnv1a(out)))
    # The same three streams with the short flush.
    print("empty, short flush:", Encoder().finish_short().hex())
    print("short, short flush:", short_stream(Encoder()).finish_short().hex())
    out = lcg_stream(Encoder()).finish_short()
    print("lcg, short flush: size", len(out), "fnv1a", hex(fnv1a(out)))
