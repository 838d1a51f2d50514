#include "naovi/image.h"

#include <string>

namespace naovi {

const char* toString(PixelFormat f) { return f == PixelFormat::YUYV ? "yuyv" : "uyvy"; }
const char* toString(CameraId c) { return c == CameraId::Top ? "top" : "bottom"; }

bool ImageView::valid() const { return data && width > 0 && width % 2 == 0 && height > 0 && stride >= 2 * width; }

Image::Image(int width, int height, PixelFormat format) : width_(width), height_(height), format_(format) {
  if (width <= 0 || height <= 0 || width % 2 != 0)
    throw std::invalid_argument("YUV422 image size " + std::to_string(width) + "x" + std::to_string(height) +
                                ": the width must be even and both positive");
  bytes_.resize(static_cast<std::size_t>(2 * width) * static_cast<std::size_t>(height));
}

ImageView Image::view() const {
  ImageView v;
  v.data = bytes_.data();
  v.width = width_;
  v.height = height_;
  v.stride = 2 * width_;
  v.format = format_;
  v.pixelAspect = pixelAspect;
  v.timestamp_us = timestamp_us;
  v.camera = camera;
  return v;
}

}  // namespace naovi
