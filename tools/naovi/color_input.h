// Input options shared by `naovi lut ...` and `naovi classify`: frames from any input the replay
// camera reads (naovi/camera/replay.h), with --format, --width, --height for raw files. A raw file of
// 307200 bytes with no size given is taken as one B-Human 2009 frame: 640 luma samples x 240 rows,
// YUYV, pixel aspect 2.
#pragma once

#include <sys/stat.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "cli.h"
#include "naovi/camera/replay.h"
#include "naovi/image.h"

namespace naovi_tool {

struct InputOptions {
  std::string format;  // "", "yuyv", "uyvy"
  int width = 0, height = 0;
};

// Parses --format/--width/--height at argv[i]; returns true (and advances i) if it was one of them.
inline bool parseInputOption(int argc, char** argv, int& i, InputOptions& o) {
  const std::string a = argv[i];
  auto value = [&] { return naokit::cli::optionValue(argc, argv, i); };
  auto number = [&](const std::string& s) {
    char* end = nullptr;
    const long v = std::strtol(s.c_str(), &end, 10);
    if (s.empty() || *end || v <= 0 || v > 100000)
      throw std::invalid_argument(a + ": '" + s + "' is not a positive size");
    return static_cast<int>(v);
  };
  if (a == "--format") {
    o.format = value();
    if (o.format != "yuyv" && o.format != "uyvy")
      throw std::invalid_argument("--format: unknown format '" + o.format + "' (yuyv or uyvy)");
  } else if (a == "--width") {
    o.width = number(value());
  } else if (a == "--height") {
    o.height = number(value());
  } else {
    return false;
  }
  return true;
}

inline std::vector<naovi::Image> readFrames(const std::string& path, const InputOptions& o);

// A directory: the frames of its regular files in name order (each file read as below, so that the
// 640x240 rule applies to every file); anything else: readFrames.
inline std::vector<naovi::Image> readInput(const std::string& path, const InputOptions& o) {
  std::error_code ec;
  if (!std::filesystem::is_directory(path, ec)) return readFrames(path, o);
  std::vector<std::string> files;
  for (const auto& e : std::filesystem::directory_iterator(path))
    if (e.is_regular_file()) files.push_back(e.path().string());
  std::sort(files.begin(), files.end());
  if (files.empty()) throw std::invalid_argument(path + ": empty directory");
  std::vector<naovi::Image> out;
  for (const auto& f : files)
    for (auto& img : readFrames(f, o)) out.push_back(std::move(img));
  return out;
}

// All frames of one input, copied (each an owning Image with its aspect, time and camera).
inline std::vector<naovi::Image> readFrames(const std::string& path, const InputOptions& o) {
  naovi::camera::ReplayOptions ro;
  if ((o.width == 0) != (o.height == 0)) throw std::invalid_argument(path + ": give both --width and --height");
  ro.rawWidth = o.width;
  ro.rawHeight = o.height;
  if (!o.format.empty()) {
    ro.rawFormat = o.format == "uyvy" ? naovi::PixelFormat::UYVY : naovi::PixelFormat::YUYV;
    ro.rawFormatForced = true;
  }
  struct stat st {};
  if (o.width == 0 && ::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode) && st.st_size == 307200) {
    ro.rawWidth = 640;  // a B-Human 2009 frame
    ro.rawHeight = 240;
    ro.rawPixelAspect = 2.0f;
    ro.format = "raw";
  }
  auto src = naovi::camera::openFrameSource(path, ro);
  std::vector<naovi::Image> out;
  for (std::size_t i = 0; i < src->size(); ++i) {
    naovi::Image scratch;
    const naovi::ImageView v = src->frame(i, scratch);
    naovi::Image img(v.width, v.height, v.format);
    for (int r = 0; r < v.height; ++r) std::copy(v.row(r), v.row(r) + 2 * v.width, img.row(r));
    img.pixelAspect = v.pixelAspect;
    img.timestamp_us = v.timestamp_us;
    img.camera = v.camera;
    out.push_back(std::move(img));
  }
  for (const auto& is : src->issues()) std::fprintf(stderr, "warning: %s\n", is.message.c_str());
  return out;
}

}  // namespace naovi_tool
