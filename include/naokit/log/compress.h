// The frame codec of naokit logs (FrameCodec::Delta): a byte-wise delta filter followed by a small
// LZ77 coder, both defined in docs/log-format.md. Simple and bounded; it gains most on flat or
// synthetic images and little on sensor noise (figures in docs/log-format.md).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace naokit::log {

// Appends the coded form of `n` bytes to `out`.
void compressDelta(const std::uint8_t* in, std::size_t n, std::vector<std::uint8_t>& out);
// Decodes exactly `rawBytes` bytes into `out` (resized). Throws LogError on malformed input (offset
// named) or a size mismatch.
void decompressDelta(const std::uint8_t* in, std::size_t n, std::size_t rawBytes, std::vector<std::uint8_t>& out);

}  // namespace naokit::log
