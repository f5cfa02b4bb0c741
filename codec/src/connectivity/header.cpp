#include "connectivity/header.h"

#include <string>

#include "byte_io.h"
#include "connectivity/constants.h"
#include "connectivity/legacy/method0.h"
#include "message.h"

namespace gencode {

using namespace connectivity;

namespace {

// Method 1's flags byte (and step): bit 0 topology, bits 1-3 prior, bits 4-5 the range precision
// m in {0, 1, 2} or 3 for a step s as a varint after the byte, bit 6 zero, bit 7 circumradius
// ranges. (The same choices as the range byte above, in four bits.)
void write_packed_flags(ByteWriter& w, const ConnectivityOptions& options, bool manifold) {
  const uint32_t s = range_step_of(options), kind = options.range_kind == RangeKind::Circumradius ? 1 : 0;
  uint32_t code = 3;
  for (uint32_t m = 0; m <= 2; ++m)
    if (s == uint32_t(kOctave >> m)) code = m;
  w.u8(uint8_t((manifold ? 1 : 0) | (uint32_t(options.prior) << 1) | (code << 4) | (kind << 7)));
  if (code == 3) w.varint(s);
}
// The range byte that method 1's flags stand for (bit 6 set when they are malformed).
uint32_t range_byte_of_flags(uint32_t flags) {
  const uint32_t code = (flags >> 4) & 3;
  return (flags & 0x80) | (code == 3 ? kRangeExplicitStep : code) | ((flags & 0x40) ? 0x7F : 0);
}

// The range byte (and step) of method 0's header: bit 7 set for circumradius ranges; then either
// m in {0, 1, 2} (the step 2^(16 - m): every stream before these kinds), or 0x40 and the step s
// as a varint after the byte. (Method 1 packs the same choices into its flags byte.)
// Fills options' range fields from it; the refusal of a bad one.
Status read_range_header(uint32_t byte, uint64_t step, ConnectivityOptions& options) {
  const uint32_t low = byte & 0x7F;
  options.range_kind = (byte & kRangeCircumradius) ? RangeKind::Circumradius : RangeKind::Distance;
  if (low == kRangeExplicitStep) {
    if (step < 1 || step > kMaxRangeStep)
      return failure({"connectivity section: range step ", step, " (1 .. ", kMaxRangeStep, ")"});
    options.range_step = uint32_t(step);
  } else if (low <= 2) {
    options.range_precision = low;
  } else {
    return failure({"connectivity section: range precision ", byte});
  }
  return Status::success();
}

}  // namespace

Status connectivity_read_header(const uint8_t* data, size_t size, uint32_t dimension, uint64_t vertex_count,
                                const Limits& limits, ConnectivityHeader& h) {
  h = ConnectivityHeader{};
  ByteReader r(data, size);
  h.method = r.u8();
  h.cell_size = r.u8();
  h.cell_count = r.varint();
  if (h.method != kMethodAdvancingFront && h.method != kMethodPacked && !r.failed())
    return failure({"connectivity section: unknown method ", h.method});
  uint32_t range_byte = 0, topology = 0, prior = 0;
  uint64_t coded_size = 0, step = 0;
  if (h.method == kMethodPacked) {
    const uint32_t flags = r.u8();
    topology = flags & 1;
    prior = (flags >> 1) & 7;
    range_byte = range_byte_of_flags(flags);
    if ((range_byte & 0x7F) == kRangeExplicitStep) step = r.varint();
    coded_size = r.remaining();
  } else {
    legacy::read_method0_fields(r, range_byte, step, topology, prior, h.irregular, coded_size);
  }
  if (r.failed()) return failure("connectivity section: truncated header");
  if (h.cell_size < 2 || h.cell_size > kMaxCellSize || h.cell_size - 1 > dimension)
    return failure({"connectivity section: cells of ", h.cell_size, " vertices in dimension ", dimension});
  h.options.prior = Prior(prior);  // checked below, before it is used
  const Status range = read_range_header(range_byte, step, h.options);
  if (!range) return range;
  if (topology > 1) return failure({"connectivity section: unknown topology ", topology});
  h.manifold = topology == 1;
  if (prior > 4) return failure({"connectivity section: unknown prior ", prior});
  if (h.cell_count > limits.max_cells || h.cell_count > limits.max_cells_per_byte * (uint64_t(size) + 1))
    return failure({"connectivity section: ", h.cell_count, " cells exceed the decoder's limits"});
  if (h.cell_count > 0 && vertex_count == 0) return failure("connectivity section: cells without vertices");
  if (coded_size > r.remaining()) return failure("connectivity section: the coded part is larger than the section");
  h.coded_offset = r.position();
  h.coded_size = size_t(coded_size);
  return Status::success();
}

void connectivity_write_header(uint32_t cell_size, uint64_t cell_count, const ConnectivityOptions& options,
                               bool manifold, std::vector<uint8_t>& out) {
  ByteWriter w(out);
  w.u8(kMethodPacked);
  w.u8(uint8_t(cell_size));
  w.varint(cell_count);
  write_packed_flags(w, options, manifold);
}

}  // namespace gencode
