// CRC-32C (Castagnoli): the stream's optional integrity check (bitstream.md, "Checksum
// section"). Reflected polynomial 0x82F63B78, initial value and final xor 0xFFFFFFFF, as iSCSI,
// ext4 and SSE4.2's crc32 instruction; crc32c("123456789") = 0xE3069283.
#pragma once

#include <cstddef>
#include <cstdint>

namespace gencode {

// The CRC-32C of size bytes (slicing by 8: eight bytes per step, a few GB/s, so that checking a
// stream costs little beside decoding it).
uint32_t crc32c(const uint8_t* data, size_t size);

}  // namespace gencode
