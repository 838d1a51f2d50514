#include "naovi/color/lut.h"

#include <cstring>

namespace naovi::color {

std::vector<ColorClass> defaultClasses2009() {
  return {{"green", {0, 160, 0}}, {"white", {255, 255, 255}}, {"orange", {255, 128, 0}},   {"yellow", {255, 255, 0}},
          {"blue", {0, 64, 255}}, {"red", {220, 0, 0}},       {"robotblue", {0, 200, 255}}};
}

int Classifier::findClass(const std::string& name) const {
  for (std::size_t i = 0; i < classes_.size(); ++i)
    if (classes_[i].name == name) return static_cast<int>(i) + 1;
  return 0;
}

void Classifier::setClasses(std::vector<ColorClass> classes, std::vector<int> priority) {
  if (classes.empty() || classes.size() > static_cast<std::size_t>(kMaxClasses))
    throw LutError("a LUT needs 1 to " + std::to_string(kMaxClasses) + " colour classes, got " +
                   std::to_string(classes.size()));
  for (std::size_t i = 0; i < classes.size(); ++i) {
    if (classes[i].name.empty()) throw LutError("colour class " + std::to_string(i + 1) + " has an empty name");
    for (std::size_t j = 0; j < i; ++j)
      if (classes[j].name == classes[i].name) throw LutError("colour class name '" + classes[i].name + "' twice");
  }
  const int n = static_cast<int>(classes.size());
  if (priority.empty())
    for (int i = 1; i <= n; ++i) priority.push_back(i);
  if (static_cast<int>(priority.size()) != n)
    throw LutError("priority list has " + std::to_string(priority.size()) + " entries for " + std::to_string(n) +
                   " classes");
  std::array<bool, kMaxClasses + 1> seen{};
  for (int p : priority) {
    if (p < 1 || p > n || seen[p])
      throw LutError("priority list is not a permutation of the classes 1.." + std::to_string(n));
    seen[p] = true;
  }
  classes_ = std::move(classes);
  priority_ = std::move(priority);
  for (int m = 0; m < 256; ++m) {
    std::uint8_t idx = 0;
    for (int p : priority_)
      if (m & (1 << (p - 1))) {
        idx = static_cast<std::uint8_t>(p);
        break;
      }
    maskToIndex_[m] = idx;
  }
}

void Classifier::classifyPair(const std::uint8_t* p, PixelFormat format, std::uint8_t out[2], ClassOutput what) const {
  std::uint8_t y0, y1, u, v;
  if (format == PixelFormat::YUYV) {
    y0 = p[0], u = p[1], y1 = p[2], v = p[3];
  } else {
    u = p[0], y0 = p[1], v = p[2], y1 = p[3];
  }
  if (what == ClassOutput::Index) {
    out[0] = classIndex(y0, u, v);
    out[1] = classIndex(y1, u, v);
  } else {
    out[0] = mask(y0, u, v);
    out[1] = mask(y1, u, v);
  }
}

void Classifier::classify(const ImageView& img, std::uint8_t* out, std::ptrdiff_t outStride, ClassOutput what) const {
  if (!img.valid())
    throw std::invalid_argument("classify: invalid image view " + std::to_string(img.width) + "x" +
                                std::to_string(img.height) + " stride " + std::to_string(img.stride));
  if (!out || outStride < img.width) throw std::invalid_argument("classify: output stride below the image width");
  for (int v = 0; v < img.height; ++v) classifyRow(img.row(v), img.width, img.format, out + v * outStride, what);
}

ClassImage Classifier::classify(const ImageView& img, ClassOutput what) const {
  ClassImage ci;
  if (!img.valid())
    throw std::invalid_argument("classify: invalid image view " + std::to_string(img.width) + "x" +
                                std::to_string(img.height) + " stride " + std::to_string(img.stride));
  ci.width = img.width;
  ci.height = img.height;
  ci.data.resize(static_cast<std::size_t>(img.width) * static_cast<std::size_t>(img.height));
  classify(img, ci.data.data(), img.width, what);
  return ci;
}

// ---- BitLut ------------------------------------------------------------------------------------

BitLut::BitLut() : BitLut(defaultClasses2009()) {}

BitLut::BitLut(std::vector<ColorClass> classes, std::vector<int> priority) {
  setClasses(std::move(classes), std::move(priority));
  tablesChanged();
}

void BitLut::tablesChanged() {
  // Four pixels' masks in one 32-bit word, pixel k in the byte at address offset k.
  auto shift = [](int k) {
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_BIG_ENDIAN__
    return 8 * (3 - k);
#else
    return 8 * k;
#endif
  };
  for (int i = 0; i < 256; ++i) {
    for (int k = 0; k < 4; ++k) y4_[k][i] = static_cast<std::uint32_t>(y_[i]) << shift(k);
    for (int k = 0; k < 2; ++k) {
      u2_[k][i] =
          (static_cast<std::uint32_t>(u_[i]) << shift(2 * k)) | (static_cast<std::uint32_t>(u_[i]) << shift(2 * k + 1));
      v2_[k][i] =
          (static_cast<std::uint32_t>(v_[i]) << shift(2 * k)) | (static_cast<std::uint32_t>(v_[i]) << shift(2 * k + 1));
    }
  }
}

void BitLut::setRange(int index, int channel, int lo, int hi, bool on) {
  if (index < 1 || index > classCount())
    throw std::out_of_range("BitLut::setRange: class index " + std::to_string(index));
  if (channel < 0 || channel > 2) throw std::out_of_range("BitLut::setRange: channel " + std::to_string(channel));
  if (lo < 0) lo = 0;
  if (hi > 255) hi = 255;
  auto& t = table(channel);
  const std::uint8_t bit = static_cast<std::uint8_t>(1u << (index - 1));
  for (int i = lo; i <= hi; ++i) t[i] = static_cast<std::uint8_t>(on ? (t[i] | bit) : (t[i] & ~bit));
  tablesChanged();
}

void BitLut::setBox(int index, int y0, int y1, int u0, int u1, int v0, int v1) {
  for (int c = 0; c < 3; ++c) setRange(index, c, 0, 255, false);
  setRange(index, 0, y0, y1);
  setRange(index, 1, u0, u1);
  setRange(index, 2, v0, v1);
}

std::array<std::uint8_t, 768> BitLut::bytes() const {
  std::array<std::uint8_t, 768> b{};
  std::memcpy(b.data(), y_.data(), 256);
  std::memcpy(b.data() + 256, u_.data(), 256);
  std::memcpy(b.data() + 512, v_.data(), 256);
  return b;
}

void BitLut::classifyRowReference(const std::uint8_t* row, int width, PixelFormat format, std::uint8_t* out,
                                  ClassOutput what) const {
  const int oy = format == PixelFormat::YUYV ? 0 : 1, ou = format == PixelFormat::YUYV ? 1 : 0;
  for (int x = 0; x < width; ++x) {
    const std::uint8_t* mp = row + 4 * (x / 2);
    const std::uint8_t y = row[2 * x + oy], u = mp[ou], v = mp[ou + 2];
    out[x] = what == ClassOutput::Index ? classIndex(y, u, v) : mask(y, u, v);
  }
}

namespace {
// The fast path: per macropixel, the two pixels' masks as one 16-bit word:
//   (yLo[y0] | yHi[y1]) & uw[u] & vw[v]
// (yLo/yHi the Y table shifted into the first/second byte, uw/vw the U/V tables in both bytes).
template <int OY0, int OU, int OY1, int OV>
void maskRow(const std::uint8_t* __restrict row, int pairs, std::uint8_t* __restrict out,
             const std::array<std::uint32_t, 256>* y4, const std::array<std::uint32_t, 256>* u2,
             const std::array<std::uint32_t, 256>* v2) {
  // Two macropixels (four pixels) per 32-bit word of four masks:
  //   (Y0[y0] | Y1[y1] | Y2[y2] | Y3[y3]) & (U0[u0] | U1[u1]) & (V0[v0] | V1[v1])
  // with Yk the Y table shifted into byte k and U0/U1 (V0/V1) the U (V) table in bytes 0-1 / 2-3;
  // two words per iteration, so that the loop costs half an instruction per pixel.
  auto word = [&](const std::uint8_t* p) {
    return (y4[0][p[OY0]] | y4[1][p[OY1]] | y4[2][p[4 + OY0]] | y4[3][p[4 + OY1]]) & (u2[0][p[OU]] | u2[1][p[4 + OU]]) &
           (v2[0][p[OV]] | v2[1][p[4 + OV]]);
  };
  const std::uint8_t* p = row;
  std::uint8_t* o = out;
  for (const std::uint8_t* end = row + 16 * (pairs / 4); p != end; p += 16, o += 8) {
    const std::uint32_t m0 = word(p), m1 = word(p + 8);
    std::memcpy(o, &m0, 4);
    std::memcpy(o + 4, &m1, 4);
  }
  int i = 4 * (pairs / 4);
  for (; i + 2 <= pairs; i += 2) {
    const std::uint32_t m = word(row + 4 * i);
    std::memcpy(out + 2 * i, &m, 4);
  }
  if (i < pairs) {
    const std::uint8_t* p = row + 4 * i;
    const std::uint32_t m = (y4[0][p[OY0]] | y4[1][p[OY1]]) & u2[0][p[OU]] & v2[0][p[OV]];
    std::uint8_t b[4];
    std::memcpy(b, &m, 4);
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_BIG_ENDIAN__
    out[2 * i] = b[3], out[2 * i + 1] = b[2];
#else
    out[2 * i] = b[0], out[2 * i + 1] = b[1];
#endif
  }
}
template <int OY0, int OU, int OY1, int OV>
inline void indexPair(const std::uint8_t* p, std::uint8_t* o, const std::uint8_t* yt, const std::uint8_t* ut,
                      const std::uint8_t* vt, const std::uint8_t* toIndex) {
  const unsigned uv = static_cast<unsigned>(ut[p[OU]] & vt[p[OV]]);
  o[0] = toIndex[yt[p[OY0]] & uv];
  o[1] = toIndex[yt[p[OY1]] & uv];
}
template <int OY0, int OU, int OY1, int OV>
void indexRow(const std::uint8_t* __restrict row, int pairs, std::uint8_t* __restrict out, const std::uint8_t* yt,
              const std::uint8_t* ut, const std::uint8_t* vt, const std::uint8_t* toIndex) {
  int i = 0;
  for (; i + 4 <= pairs; i += 4) {
    indexPair<OY0, OU, OY1, OV>(row + 4 * i, out + 2 * i, yt, ut, vt, toIndex);
    indexPair<OY0, OU, OY1, OV>(row + 4 * i + 4, out + 2 * i + 2, yt, ut, vt, toIndex);
    indexPair<OY0, OU, OY1, OV>(row + 4 * i + 8, out + 2 * i + 4, yt, ut, vt, toIndex);
    indexPair<OY0, OU, OY1, OV>(row + 4 * i + 12, out + 2 * i + 6, yt, ut, vt, toIndex);
  }
  for (; i < pairs; ++i) indexPair<OY0, OU, OY1, OV>(row + 4 * i, out + 2 * i, yt, ut, vt, toIndex);
}
}  // namespace

void BitLut::classify(const ImageView& img, std::uint8_t* out, std::ptrdiff_t outStride, ClassOutput what) const {
  if (!img.valid())
    throw std::invalid_argument("classify: invalid image view " + std::to_string(img.width) + "x" +
                                std::to_string(img.height) + " stride " + std::to_string(img.stride));
  if (!out || outStride < img.width) throw std::invalid_argument("classify: output stride below the image width");
  // The row loops called directly (no virtual call per row).
  const int pairs = img.width / 2;
  const bool yuyv = img.format == PixelFormat::YUYV;
  for (int v = 0; v < img.height; ++v) {
    const std::uint8_t* row = img.row(v);
    std::uint8_t* o = out + v * outStride;
    if (what == ClassOutput::Mask) {
      if (yuyv)
        maskRow<0, 1, 2, 3>(row, pairs, o, y4_.data(), u2_.data(), v2_.data());
      else
        maskRow<1, 0, 3, 2>(row, pairs, o, y4_.data(), u2_.data(), v2_.data());
    } else {
      if (yuyv)
        indexRow<0, 1, 2, 3>(row, pairs, o, y_.data(), u_.data(), v_.data(), maskToIndex_.data());
      else
        indexRow<1, 0, 3, 2>(row, pairs, o, y_.data(), u_.data(), v_.data(), maskToIndex_.data());
    }
  }
}

void BitLut::classifyRow(const std::uint8_t* row, int width, PixelFormat format, std::uint8_t* out,
                         ClassOutput what) const {
  const int pairs = width / 2;
  if (what == ClassOutput::Mask) {
    if (format == PixelFormat::YUYV)
      maskRow<0, 1, 2, 3>(row, pairs, out, y4_.data(), u2_.data(), v2_.data());
    else
      maskRow<1, 0, 3, 2>(row, pairs, out, y4_.data(), u2_.data(), v2_.data());
  } else {
    if (format == PixelFormat::YUYV)
      indexRow<0, 1, 2, 3>(row, pairs, out, y_.data(), u_.data(), v_.data(), maskToIndex_.data());
    else
      indexRow<1, 0, 3, 2>(row, pairs, out, y_.data(), u_.data(), v_.data(), maskToIndex_.data());
  }
  if (width & 1) classifyRowReference(row + 4 * pairs, 1, format, out + 2 * pairs, what);
}

// ---- CubeLut -----------------------------------------------------------------------------------

CubeLut::CubeLut() : CubeLut(defaultClasses2009()) {}

CubeLut::CubeLut(std::vector<ColorClass> classes) : cells_(kCells, 0) {
  setClasses(std::move(classes));
  indexToMask_.fill(0);
  for (int i = 1; i <= classCount(); ++i) indexToMask_[i] = static_cast<std::uint8_t>(1u << (i - 1));
}

void CubeLut::set(int yc, int uc, int vc, std::uint8_t index) {
  if (index > classCount()) throw std::out_of_range("CubeLut::set: class index " + std::to_string(index));
  if (yc < 0 || yc >= kSide || uc < 0 || uc >= kSide || vc < 0 || vc >= kSide)
    throw std::out_of_range("CubeLut::set: cell outside 64^3");
  cells_[(static_cast<std::size_t>(yc) << 12) | (static_cast<std::size_t>(uc) << 6) | vc] = index;
}

void CubeLut::setCells(std::vector<std::uint8_t> cells) {
  if (cells.size() != kCells) throw LutError("CubeLut: " + std::to_string(cells.size()) + " cells, need 262144");
  for (std::size_t i = 0; i < cells.size(); ++i)
    if (cells[i] > classCount())
      throw LutError("CubeLut: cell " + std::to_string(i) + " holds class " + std::to_string(cells[i]) + " of " +
                     std::to_string(classCount()));
  cells_ = std::move(cells);
}

namespace {
template <int OY0, int OU, int OY1, int OV>
void cubeRow(const std::uint8_t* __restrict row, int pairs, std::uint8_t* __restrict out,
             const std::uint8_t* __restrict cells, const std::uint8_t* map) {
  for (int i = 0; i < pairs; ++i) {
    const std::uint8_t* p = row + 4 * i;
    const unsigned uv = ((p[OU] >> 2u) << 6u) | (p[OV] >> 2u);
    out[2 * i] = map[cells[((p[OY0] >> 2u) << 12u) | uv]];
    out[2 * i + 1] = map[cells[((p[OY1] >> 2u) << 12u) | uv]];
  }
}
template <int OY0, int OU, int OY1, int OV>
void cubeRowIndex(const std::uint8_t* __restrict row, int pairs, std::uint8_t* __restrict out,
                  const std::uint8_t* __restrict cells) {
  for (int i = 0; i < pairs; ++i) {
    const std::uint8_t* p = row + 4 * i;
    const unsigned uv = ((p[OU] >> 2u) << 6u) | (p[OV] >> 2u);
    out[2 * i] = cells[((p[OY0] >> 2u) << 12u) | uv];
    out[2 * i + 1] = cells[((p[OY1] >> 2u) << 12u) | uv];
  }
}
}  // namespace

void CubeLut::classifyRow(const std::uint8_t* row, int width, PixelFormat format, std::uint8_t* out,
                          ClassOutput what) const {
  const int pairs = width / 2;
  const bool yuyv = format == PixelFormat::YUYV;
  if (what == ClassOutput::Index) {
    if (yuyv)
      cubeRowIndex<0, 1, 2, 3>(row, pairs, out, cells_.data());
    else
      cubeRowIndex<1, 0, 3, 2>(row, pairs, out, cells_.data());
  } else {
    if (yuyv)
      cubeRow<0, 1, 2, 3>(row, pairs, out, cells_.data(), indexToMask_.data());
    else
      cubeRow<1, 0, 3, 2>(row, pairs, out, cells_.data(), indexToMask_.data());
  }
  if (width & 1) {
    const std::uint8_t* mp = row + 4 * pairs;
    const std::uint8_t y = mp[yuyv ? 0 : 1], u = mp[yuyv ? 1 : 0], v = mp[yuyv ? 3 : 2];
    out[2 * pairs] = what == ClassOutput::Index ? classIndex(y, u, v) : mask(y, u, v);
  }
}

}  // namespace naovi::color
