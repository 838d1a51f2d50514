// YUV422 images: the non-owning view every NaoVi stage reads (of a driver buffer, a replayed frame or
// a rendered one) and a small owning image for frames made or copied on the host.
#pragma once

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <vector>

namespace naovi {

// Byte order of a YUV422 macropixel (two luma samples sharing one U and one V).
enum class PixelFormat : std::uint8_t { YUYV, UYVY };
enum class CameraId : std::uint8_t { Top = 0, Bottom = 1 };

const char* toString(PixelFormat f);
const char* toString(CameraId c);

// A view of YUV422 data. Coordinates are in the luma-sample grid: u in [0, width), v in [0, height).
struct ImageView {
  const std::uint8_t* data = nullptr;
  int width = 0;   // luma samples per row; even
  int height = 0;  // rows
  int stride = 0;  // bytes from one row to the next, at least 2 * width
  PixelFormat format = PixelFormat::YUYV;
  // Height of a pixel over its width: 1 for full frames, 2 for the B-Human 2009 frames, whose rows
  // each stand for two sensor rows.
  float pixelAspect = 1.0f;
  std::int64_t timestamp_us = 0;  // capture time on naokit's monotonic clock (or the log's)
  CameraId camera = CameraId::Top;

  const std::uint8_t* row(int v) const { return data + static_cast<std::ptrdiff_t>(v) * stride; }
  std::uint8_t y(int u, int v) const { return row(v)[2 * u + (format == PixelFormat::YUYV ? 0 : 1)]; }
  // U (Cb) and V (Cr) of the macropixel that holds luma sample u.
  std::uint8_t cb(int u, int v) const { return row(v)[4 * (u / 2) + (format == PixelFormat::YUYV ? 1 : 0)]; }
  std::uint8_t cr(int u, int v) const { return row(v)[4 * (u / 2) + (format == PixelFormat::YUYV ? 3 : 2)]; }
  std::size_t byteSize() const { return static_cast<std::size_t>(stride) * static_cast<std::size_t>(height); }
  // True when the geometry is consistent (non-null data, even positive width, stride >= 2 * width).
  bool valid() const;
};

// An owning, tightly packed YUV422 image.
class Image {
 public:
  Image() = default;
  // Throws std::invalid_argument for a non-positive size or an odd width.
  Image(int width, int height, PixelFormat format = PixelFormat::YUYV);

  ImageView view() const;
  std::uint8_t* data() { return bytes_.data(); }
  const std::uint8_t* data() const { return bytes_.data(); }
  std::uint8_t* row(int v) {
    return bytes_.data() + static_cast<std::size_t>(v) * static_cast<std::size_t>(2 * width_);
  }
  int width() const { return width_; }
  int height() const { return height_; }
  PixelFormat format() const { return format_; }
  std::size_t byteSize() const { return bytes_.size(); }

  float pixelAspect = 1.0f;
  std::int64_t timestamp_us = 0;
  CameraId camera = CameraId::Top;

 private:
  int width_ = 0, height_ = 0;
  PixelFormat format_ = PixelFormat::YUYV;
  std::vector<std::uint8_t> bytes_;
};

}  // namespace naovi
