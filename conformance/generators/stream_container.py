"""The stream container, parsed and rebuilt (extension_spec/bitstream.md, "Stream container"):
what the generators that edit streams at the byte level share."""


def read_varint(b, pos):
    value, shift = 0, 0
    while True:
        byte = b[pos]
        pos += 1
        value |= (byte & 0x7F) << shift
        shift += 7
        if not byte & 0x80:
            return value, pos


def varint(v):
    out = bytearray()
    while True:
        byte = v & 0x7F
        v >>= 7
        out.append(byte | (0x80 if v else 0))
        if not v:
            return bytes(out)


def parse(stream):
    """(header bytes up to the section count, [(type, payload)])."""
    pos = 8
    d, pos = read_varint(stream, pos)
    pos += 1  # bits
    _, pos = read_varint(stream, pos)  # vertex count
    width = 4 if stream[6] & 1 else 8  # flag bit 0: binary32 step and origin (format 0.6)
    pos += width * (1 + d)  # step, origin
    for _ in range(d):
        _, pos = read_varint(stream, pos)
    head = stream[:pos]
    count, pos = read_varint(stream, pos)
    table = []
    for _ in range(count):
        t, pos = read_varint(stream, pos)
        size, pos = read_varint(stream, pos)
        table.append((t, size))
    sections = []
    for t, size in table:
        sections.append((t, stream[pos:pos + size]))
        pos += size
    assert pos == len(stream)
    return head, sections


def build(head, sections):
    out = bytearray(head) + varint(len(sections))
    for t, payload in sections:
        out += varint(t) + varint(len(payload))
    for _, payload in sections:
        out += payload
    return bytes(out)


def crc32c(data):
    """CRC-32C (bitstream.md, "Checksum section"), bit by bit as the spec states it."""
    c = 0xFFFFFFFF
    for x in data:
        c ^= x
        for _ in range(8):
            c = (c >> 1) ^ (0x82F63B78 if c & 1 else 0)
    return c ^ 0xFFFFFFFF


CHECKSUM = 65  # the checksum section's type


def with_checksum(head, sections):
    """The stream of these sections followed by a checksum section over all of it."""
    body = build(head, list(sections) + [(CHECKSUM, b"\0\0\0\0")])[:-4]
    return body + crc32c(body).to_bytes(4, "little")


def mixed_mode_at(stream):
    """(offset of the mixed section's prediction mode byte in the stream, its value)."""
    _, sections = parse(stream)
    start = len(stream) - sum(len(p) for _, p in sections)
    for t, p in sections:
        if t == 4:
            pos = 1  # method
            for _ in range(5):  # cell_size, cell_count, front_vertices, rest_vertices, irregular_cells
                _, pos = read_varint(p, pos)
            pos += 2  # flags, search_shift
            return start + pos, p[pos]
        start += len(p)
    raise AssertionError("no mixed section")


# The mixed section's header (bitstream.md, "Mixed header"): `surface_points` is present when flag
# bit 1 is set, `kdtree_bytes` unless flag bit 2 is (format 0.9).
FIELDS = ["method", "cell_size", "cell_count", "front_vertices", "rest_vertices", "irregular_cells",
          "flags", "search_shift", "prediction_mode", "surface_points", "kdtree_bytes"]
BYTE_FIELDS = {"method", "flags", "search_shift", "prediction_mode"}
SURFACE_POINTS = 2  # the flag


NO_KDTREE = 4  # the flag: no kd-tree part, and no `kdtree_bytes` field


def present(field, values):
    if field == "surface_points":
        return values["flags"] & SURFACE_POINTS
    return field != "kdtree_bytes" or not values["flags"] & NO_KDTREE


def split_mixed(payload):
    """{field: value}, {field: offset}, offset of the kd-tree part (surface_points, kdtree_bytes: 0 when
    absent)."""
    values, offsets, pos = {"surface_points": 0, "kdtree_bytes": 0}, {}, 0
    for f in FIELDS:
        if not present(f, values):
            continue
        offsets[f] = pos
        if f in BYTE_FIELDS:
            values[f], pos = payload[pos], pos + 1
        else:
            values[f], pos = read_varint(payload, pos)
    return values, offsets, pos


def join_mixed(values, rest):
    out = bytearray()
    for f in FIELDS:
        if present(f, values):
            out += bytes([values[f]]) if f in BYTE_FIELDS else varint(values[f])
    return bytes(out) + rest


def mixed_of(stream):
    head, sections = parse(stream)
    (payload,) = [p for t, p in sections if t == 4]
    return head, sections, payload


def mixed_header(stream):
    _, _, payload = mixed_of(stream)
    return split_mixed(payload)[0]


def with_mixed(stream, payload):
    head, sections, _ = mixed_of(stream)
    return build(head, [(t, payload if t == 4 else p) for t, p in sections])


def edit_field(stream, field, value):
    _, _, payload = mixed_of(stream)
    values, _, end = split_mixed(payload)
    values = dict(values, **{field: value})
    return with_mixed(stream, join_mixed(values, payload[end:]))
