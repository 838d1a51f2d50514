// File output of the renderer: raw frames, class maps, PNG previews (libpng) and the truth as JSON.
#include <png.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <stdexcept>

#include "naovi/render/renderer.h"
#include "naovi/yuv.h"

namespace naovi::render {

namespace {

void appendNumber(std::string& s, double x) {
  if (!std::isfinite(x)) {
    s += "null";
    return;
  }
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4f", x);
  s += buf;
}
void appendVec(std::string& s, const double* p, int n) {
  s += '[';
  for (int i = 0; i < n; ++i) {
    if (i) s += ',';
    appendNumber(s, p[i]);
  }
  s += ']';
}
void appendV2(std::string& s, const Eigen::Vector2d& v) { appendVec(s, v.data(), 2); }
void appendV3(std::string& s, const Eigen::Vector3d& v) { appendVec(s, v.data(), 3); }
void appendInts(std::string& s, const std::vector<int>& v) {
  s += '[';
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (i) s += ',';
    s += std::to_string(v[i]);
  }
  s += ']';
}
std::string quote(const std::string& x) {
  std::string q = "\"";
  for (char c : x) {
    if (c == '"' || c == '\\') q += '\\';
    q += c;
  }
  return q + "\"";
}
const char* caseName(geometry::Horizon::Case c) {
  switch (c) {
    case geometry::Horizon::Case::AboveImage:
      return "above_image";
    case geometry::Horizon::Case::InsideImage:
      return "inside_image";
    default:
      return "image_above_horizon";
  }
}

struct FileCloser {
  void operator()(FILE* f) const {
    if (f) std::fclose(f);
  }
};

// Writes RGB rows through libpng; rowFn(v, rgbRow) fills one row of the source image.
template <class RowFn>
void writeRgbPng(const std::string& path, int width, int height, int rowRepeat, RowFn rowFn) {
  std::unique_ptr<FILE, FileCloser> f(std::fopen(path.c_str(), "wb"));
  if (!f) throw std::runtime_error(path + ": cannot open for writing");
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  if (!png) throw std::runtime_error(path + ": png_create_write_struct failed");
  png_infop info = png_create_info_struct(png);
  if (!info) {
    png_destroy_write_struct(&png, nullptr);
    throw std::runtime_error(path + ": png_create_info_struct failed");
  }
  std::vector<png_byte> row(static_cast<std::size_t>(width) * 3);
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    throw std::runtime_error(path + ": libpng error while writing");
  }
  png_init_io(png, f.get());
  png_set_IHDR(png, info, static_cast<png_uint_32>(width), static_cast<png_uint_32>(height * rowRepeat), 8,
               PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  for (int v = 0; v < height; ++v) {
    rowFn(v, row.data());
    for (int r = 0; r < rowRepeat; ++r) png_write_row(png, row.data());
  }
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
}

void displayColour(int cls, png_byte* p) {
  static const png_byte colours[kClassCount][3] = {{0, 0, 0},     {0, 150, 0},   {255, 255, 255}, {255, 128, 0},
                                                   {255, 230, 0}, {0, 120, 255}, {220, 0, 0},     {0, 0, 140}};
  const png_byte* c = cls >= 0 && cls < kClassCount ? colours[cls] : colours[0];
  p[0] = c[0];
  p[1] = c[1];
  p[2] = c[2];
}

}  // namespace

void writeRaw(const std::string& path, const ImageView& img) {
  std::ofstream out(path, std::ios::binary);
  if (!out) throw std::runtime_error(path + ": cannot open for writing");
  for (int v = 0; v < img.height; ++v)
    out.write(reinterpret_cast<const char*>(img.row(v)), static_cast<std::streamsize>(2 * img.width));
  if (!out) throw std::runtime_error(path + ": write failed");
}

void writePgm(const std::string& path, const std::uint8_t* data, int width, int height) {
  std::ofstream out(path, std::ios::binary);
  if (!out) throw std::runtime_error(path + ": cannot open for writing");
  out << "P5\n" << width << " " << height << "\n255\n";
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(width) * height);
  if (!out) throw std::runtime_error(path + ": write failed");
}

void writePng(const std::string& path, const ImageView& img, int rowRepeat) {
  if (!img.valid()) throw std::invalid_argument(path + ": invalid image view");
  writeRgbPng(path, img.width, img.height, rowRepeat, [&](int v, png_byte* row) {
    for (int u = 0; u < img.width; ++u) {
      const Rgb c = yuvToRgb(img.y(u, v), img.cb(u, v), img.cr(u, v));
      row[3 * u] = c.r;
      row[3 * u + 1] = c.g;
      row[3 * u + 2] = c.b;
    }
  });
}

void writeClassPng(const std::string& path, const std::uint8_t* classes, int width, int height, int rowRepeat) {
  writeRgbPng(path, width, height, rowRepeat, [&](int v, png_byte* row) {
    for (int u = 0; u < width; ++u) displayColour(classes[static_cast<std::size_t>(v) * width + u], row + 3 * u);
  });
}

std::string truthToJson(const Truth& t, const Scene& sc, const geometry::CameraModel& cam, const std::string& frameFile,
                        const std::string& classesFile) {
  const auto& k = cam.intrinsics();
  std::string s = "{\n";
  s += "  \"format\": \"naokit-render-truth\", \"version\": 1,\n";
  s += "  \"frame\": " + quote(frameFile) + ", \"pixel_format\": \"yuyv\", \"width\": " + std::to_string(t.width) +
       ", \"height\": " + std::to_string(t.height) + ",\n";
  s += "  \"intrinsics\": {\"fx\": ";
  appendNumber(s, k.fx);
  s += ", \"fy\": ";
  appendNumber(s, k.fy);
  s += ", \"cx\": ";
  appendNumber(s, k.cx);
  s += ", \"cy\": ";
  appendNumber(s, k.cy);
  s += "},\n  \"camera_to_robot\": {\"rotation_row_major\": [";
  const Eigen::Matrix3d Rm = cam.cameraToRobot().linear();
  for (int i = 0; i < 9; ++i) {
    if (i) s += ',';
    appendNumber(s, Rm(i / 3, i % 3));
  }
  s += "], \"translation_m\": ";
  appendV3(s, cam.cameraToRobot().translation());
  s += "},\n  \"observer_field_pose\": ";
  appendV3(s, sc.observer);
  s += ",\n  \"horizon\": {\"case\": \"" + std::string(caseName(t.horizonCase)) + "\", \"v_left\": ";
  appendNumber(s, t.horizonLeft);
  s += ", \"v_right\": ";
  appendNumber(s, t.horizonRight);
  s += "},\n  \"field_boundary_row_per_column\": ";
  appendInts(s, t.fieldBoundary);
  s += ",\n  \"first_green_row_per_column\": ";
  appendInts(s, t.firstGreen);
  s += ",\n  \"objects\": [";
  for (std::size_t i = 0; i < t.objects.size(); ++i) {
    const ObjectTruth& o = t.objects[i];
    s += i ? ",\n    " : "\n    ";
    s += "{\"kind\": " + quote(o.kind) + ", \"class\": " + quote(className(o.cls)) + ", \"field\": ";
    appendV3(s, o.field);
    s += ", \"robot\": ";
    appendV3(s, o.robot);
    s += ", \"in_front\": " + std::string(o.inFront ? "true" : "false") + ", \"image\": ";
    appendV2(s, o.image);
    if (o.kind != "ball") {
      s += ", \"image_top\": ";
      appendV2(s, o.imageTop);
    } else {
      s += ", \"image_radius\": ";
      appendNumber(s, o.imageRadius);
    }
    s += ", \"visible_pixels\": " + std::to_string(o.visiblePixels) + "}";
  }
  s += "],\n  \"line_segments\": [";
  for (std::size_t i = 0; i < t.lines.size(); ++i) {
    const SegmentTruth& l = t.lines[i];
    s += i ? ",\n    " : "\n    ";
    s += "{\"field_a\": ";
    appendV2(s, l.field.a);
    s += ", \"field_b\": ";
    appendV2(s, l.field.b);
    s += ", \"in_front\": " + std::string(l.visible ? "true" : "false");
    if (l.visible) {
      s += ", \"image_a\": ";
      appendV2(s, l.imageA);
      s += ", \"image_b\": ";
      appendV2(s, l.imageB);
    }
    s += "}";
  }
  s += "],\n  \"centre_circle\": {\"centre\": [0,0], \"radius\": ";
  appendNumber(s, t.centreCircleRadius);
  s += "},\n  \"classes\": {\"file\": " + quote(classesFile) +
       ", \"encoding\": \"binary PGM, one byte per luma sample, 0 none, else 1-based index into names\", "
       "\"names\": [";
  for (int c = 1; c < kClassCount; ++c) {
    if (c > 1) s += ',';
    s += quote(className(c));
  }
  s += "]}\n}\n";
  return s;
}

}  // namespace naovi::render
