#include "naokit/log/compress.h"

#include <cstring>
#include <string>

#include "naokit/log/format.h"

namespace naokit::log {
namespace {
constexpr std::size_t kMinMatch = 4;
constexpr std::size_t kShortMatch = 130;                     // 0x80 | (len - 4), len 4..130
constexpr std::size_t kMaxMatch = kShortMatch + 1 + 0xFFFF;  // 0xFF, u16 offset, u16 (len - 131)
constexpr std::size_t kMaxLiteral = 128;
constexpr std::size_t kWindow = 65535;
constexpr int kHashBits = 14;

std::uint32_t hash4(const std::uint8_t* p) {
  std::uint32_t v;
  std::memcpy(&v, p, 4);  // byte order only affects which slot is used, not the output's validity
  return (v * 2654435761u) >> (32 - kHashBits);
}

void flushLiterals(const std::uint8_t* lit, std::size_t n, std::vector<std::uint8_t>& out) {
  while (n) {
    std::size_t k = n < kMaxLiteral ? n : kMaxLiteral;
    out.push_back(static_cast<std::uint8_t>(k - 1));
    out.insert(out.end(), lit, lit + k);
    lit += k;
    n -= k;
  }
}
}  // namespace

void compressDelta(const std::uint8_t* in, std::size_t n, std::vector<std::uint8_t>& out) {
  // Delta filter (same component of the previous macropixel).
  std::vector<std::uint8_t> d(n);
  for (std::size_t i = 0; i < n; ++i) d[i] = static_cast<std::uint8_t>(in[i] - (i >= 4 ? in[i - 4] : 0));
  // Greedy LZ77 with one hash slot per 4-byte sequence. The hash's byte order (memcpy) only picks
  // slots; every match is verified byte by byte, so the output is the same on every host of the
  // same endianness and always valid.
  std::vector<std::uint32_t> table(std::size_t{1} << kHashBits, 0xFFFFFFFFu);
  std::size_t i = 0, litStart = 0;
  while (i + kMinMatch <= n) {
    std::uint32_t h = hash4(&d[i]);
    std::uint32_t cand = table[h];
    table[h] = static_cast<std::uint32_t>(i);
    std::size_t len = 0;
    if (cand != 0xFFFFFFFFu && i - cand <= kWindow) {
      while (len < kMaxMatch && i + len < n && d[cand + len] == d[i + len]) ++len;
    }
    // Runs of one byte value (flat image areas) as matches at offset 1.
    if (len < kMinMatch && i > 0) {
      std::size_t rl = 0;
      while (rl < kMaxMatch && i + rl < n && d[i + rl] == d[i - 1]) ++rl;
      if (rl >= kMinMatch) {
        len = rl;
        cand = static_cast<std::uint32_t>(i - 1);
      }
    }
    if (len >= kMinMatch) {
      flushLiterals(&d[litStart], i - litStart, out);
      std::size_t off = i - cand;
      out.push_back(static_cast<std::uint8_t>(len <= kShortMatch ? 0x80 | (len - kMinMatch) : 0xFF));
      out.push_back(static_cast<std::uint8_t>(off));
      out.push_back(static_cast<std::uint8_t>(off >> 8));
      if (len > kShortMatch) {
        out.push_back(static_cast<std::uint8_t>(len - kShortMatch - 1));
        out.push_back(static_cast<std::uint8_t>((len - kShortMatch - 1) >> 8));
      }
      i += len;
      litStart = i;
    } else {
      ++i;
    }
  }
  flushLiterals(d.data() + litStart, n - litStart, out);
}

void decompressDelta(const std::uint8_t* in, std::size_t n, std::size_t rawBytes, std::vector<std::uint8_t>& out) {
  out.resize(rawBytes);
  std::size_t o = 0, i = 0;
  while (i < n) {
    std::uint8_t c = in[i++];
    if (c < 0x80) {
      std::size_t k = std::size_t{c} + 1;
      if (k > n - i || k > rawBytes - o)
        throw LogError("compressed frame: literal run of " + std::to_string(k) + " at byte " + std::to_string(i - 1) +
                       " runs past the end");
      std::memcpy(&out[o], in + i, k);
      i += k;
      o += k;
    } else {
      if (n - i < 2) throw LogError("compressed frame: match cut at byte " + std::to_string(i - 1));
      std::size_t len = std::size_t{c & 0x7Fu} + kMinMatch;
      std::size_t off = std::size_t{in[i]} | (std::size_t{in[i + 1]} << 8);
      if (c == 0xFF) {
        if (n - i < 4) throw LogError("compressed frame: long match cut at byte " + std::to_string(i - 1));
        len = kShortMatch + 1 + (std::size_t{in[i + 2]} | (std::size_t{in[i + 3]} << 8));
        i += 2;
      }
      if (off == 0 || off > o || len > rawBytes - o)
        throw LogError("compressed frame: bad match (offset " + std::to_string(off) + ", length " +
                       std::to_string(len) + ") at byte " + std::to_string(i - 1));
      i += 2;
      for (std::size_t k = 0; k < len; ++k, ++o) out[o] = out[o - off];
    }
  }
  if (o != rawBytes)
    throw LogError("compressed frame: decodes to " + std::to_string(o) + " bytes, expected " +
                   std::to_string(rawBytes));
  for (std::size_t k = 4; k < rawBytes; ++k) out[k] = static_cast<std::uint8_t>(out[k] + out[k - 4]);
}

}  // namespace naokit::log
