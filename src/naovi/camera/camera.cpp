#include "naovi/camera/camera.h"

namespace naovi::camera {

const char* toString(Control c) {
  switch (c) {
    case Control::AutoExposure:
      return "AutoExposure";
    case Control::Exposure:
      return "Exposure";
    case Control::Gain:
      return "Gain";
    case Control::AutoWhiteBalance:
      return "AutoWhiteBalance";
    case Control::WhiteBalance:
      return "WhiteBalance";
    case Control::Brightness:
      return "Brightness";
    case Control::Contrast:
      return "Contrast";
    case Control::Saturation:
      return "Saturation";
    case Control::HorizontalFlip:
      return "HorizontalFlip";
    case Control::VerticalFlip:
      return "VerticalFlip";
  }
  return "unknown";
}

}  // namespace naovi::camera
