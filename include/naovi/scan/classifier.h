// What the scan stage needs from a colour classifier: a callable  cls(image, u, v) -> class index
// (0 = no class, else the 1-based index of the class in the LUT). Scan code takes it as a template
// parameter so that the call inlines in the hot loops. Two adapters: one over any LUT type with
// classIndex(y, u, v) (include/naovi/color/lut.h), one over a per-pixel class map (the renderer's
// exact truth, for tests that must not depend on a calibration). A classifier declares
// `static constexpr bool kFromYuv`: true when it also has yuv(y, u, v) (then the scan loops read the
// bytes through a pointer walk down the column).
#pragma once

#include <cstddef>
#include <cstdint>
#include <type_traits>
#include <utility>

#include "naovi/image.h"

namespace naovi::scan {

using ClassIndex = std::uint8_t;

}  // namespace naovi::scan
namespace naovi::color {
class BitLut;
}
namespace naovi::scan {

template <class Lut>
struct LutClassifier {
  const Lut* lut;
  // Classifiers that work on the pixel's bytes say so: the scan loops then walk a byte pointer down
  // the column instead of addressing every sample through the view.
  static constexpr bool kFromYuv = true;
  ClassIndex yuv(std::uint8_t y, std::uint8_t u, std::uint8_t v) const {
    return static_cast<ClassIndex>(lut->classIndex(y, u, v));
  }
  ClassIndex operator()(const ImageView& img, int u, int v) const {
    return yuv(img.y(u, v), img.cb(u, v), img.cr(u, v));
  }
  // Run keys (see ScanKey below): for the bit-packed table the class mask (Y[y] & U[u] & V[v], the
  // mask-to-index lookup is then only needed where the mask changes), else the class index.
  static constexpr bool kMaskKey = std::is_same_v<Lut, color::BitLut>;
  std::uint8_t key(std::uint8_t y, std::uint8_t u, std::uint8_t v) const {
    if constexpr (kMaskKey)
      return lut->mask(y, u, v);
    else
      return static_cast<std::uint8_t>(lut->classIndex(y, u, v));
  }
  ClassIndex classOfKey(std::uint8_t k) const {
    if constexpr (kMaskKey)
      return static_cast<ClassIndex>(lut->indexOfMask(k));
    else
      return k;
  }
};

// What the scanline loops compare along a scanline: a key per sample such that equal keys always mean
// equal classes (two keys may still give one class: the loops check the class where the key changes).
// A byte-level classifier with key(y, u, v) and classOfKey(k) uses them; any other uses its class.
template <class Classifier, class = void>
struct ScanKey {
  static ClassIndex key(const Classifier& c, std::uint8_t y, std::uint8_t u, std::uint8_t v) { return c.yuv(y, u, v); }
  static ClassIndex classOf(const Classifier&, ClassIndex k) { return k; }
};
template <class Classifier>
struct ScanKey<Classifier, std::void_t<decltype(std::declval<const Classifier&>().classOfKey(std::uint8_t{}))>> {
  static std::uint8_t key(const Classifier& c, std::uint8_t y, std::uint8_t u, std::uint8_t v) {
    return c.key(y, u, v);
  }
  static ClassIndex classOf(const Classifier& c, std::uint8_t k) { return c.classOfKey(k); }
};
template <class Lut>
LutClassifier<Lut> lutClassifier(const Lut& lut) {
  return LutClassifier<Lut>{&lut};
}

// Classes from a map of one byte per luma sample (row-major, `stride` bytes a row).
struct ClassMapClassifier {
  static constexpr bool kFromYuv = false;
  const std::uint8_t* classes;
  int stride;
  ClassIndex operator()(const ImageView&, int u, int v) const { return classes[v * stride + u]; }
};

// Walks one column of an image downwards, `step` rows at a time, classifying each sample.
template <class Classifier, bool FromYuv = Classifier::kFromYuv>
class ColumnWalker {
 public:
  ColumnWalker(const ImageView& img, const Classifier& cls, int u, int step)
      : img_(img), cls_(cls), u_(u), step_(step) {}
  ClassIndex at(int v) const { return cls_(img_, u_, v); }
  // Samples rows v0, v0 + step, ... below vEnd; f(v, cls) for each.
  template <class F>
  void walk(int v0, int vEnd, F&& f) const {
    for (int v = v0; v < vEnd; v += step_)
      if (!f(v, cls_(img_, u_, v))) return;
  }

 private:
  const ImageView& img_;
  const Classifier& cls_;
  int u_, step_;
};

// A YUV classifier: the column's bytes through a pointer, and the classifier and image layout held by
// value, so that a caller's stores (of the walk's results) cannot make them reload in its loops.
template <class Classifier>
class ColumnWalker<Classifier, true> {
 public:
  ColumnWalker(const ImageView& img, const Classifier& cls, int u, int step)
      : cls_(cls), col_(img.data + 4 * (u / 2)), stride_(img.stride), step_(step) {
    const bool yuyv = img.format == PixelFormat::YUYV;
    yOff_ = 2 * (u & 1) + (yuyv ? 0 : 1);
    cbOff_ = yuyv ? 1 : 0;
    crOff_ = yuyv ? 3 : 2;
  }
  ClassIndex at(int v) const {
    const std::uint8_t* p = col_ + static_cast<std::ptrdiff_t>(v) * stride_;
    return cls_.yuv(p[yOff_], p[cbOff_], p[crOff_]);
  }
  template <class F>
  void walk(int v0, int vEnd, F&& f) const {
    const std::ptrdiff_t inc = stride_ * step_;
    const std::uint8_t* p = col_ + static_cast<std::ptrdiff_t>(v0) * stride_;
    for (int v = v0; v < vEnd; v += step_, p += inc)
      if (!f(v, cls_.yuv(p[yOff_], p[cbOff_], p[crOff_]))) return;
  }

 private:
  const Classifier cls_;
  const std::uint8_t* col_;
  std::ptrdiff_t stride_;
  int step_;
  int yOff_, cbOff_, crOff_;
};

}  // namespace naovi::scan
