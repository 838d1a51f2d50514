// libFuzzer target: the frame codec and the Value decoder on arbitrary bytes, and the codec's round
// trip (compressing any input and decoding it must give the input back).
#include <cstddef>
#include <cstdint>
#include <vector>

#include "naokit/log/compress.h"
#include "naokit/log/format.h"

namespace nl = naokit::log;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 2) return 0;
  // First two bytes: the claimed raw size for the decoder (bounded).
  const std::size_t raw = (std::size_t{data[0]} | (std::size_t{data[1]} << 8)) * 4;
  std::vector<std::uint8_t> out;
  try {
    nl::decompressDelta(data + 2, size - 2, raw, out);
  } catch (const nl::LogError&) {
  }
  try {
    nl::decodeValue(data + 2, size - 2);
  } catch (const nl::LogError&) {
  }
  std::vector<std::uint8_t> c, back;
  nl::compressDelta(data, size, c);
  nl::decompressDelta(c.data(), c.size(), size, back);
  if (back != std::vector<std::uint8_t>(data, data + size)) __builtin_trap();
  return 0;
}
