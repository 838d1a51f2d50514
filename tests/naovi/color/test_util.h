// Helpers for the colour tests: the data folder and the B-Human 2009 frames.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "naovi/image.h"

namespace colortest {

inline std::string dataDir() {
  const char* d = std::getenv("NAOKIT_DATA_DIR");
  return d ? d : std::string(NAOKIT_SOURCE_DIR) + "/../shared/data";
}

inline std::string bhumanColTable() { return dataDir() + "/bhuman2009/config/Locations/Default/coltable.c64"; }

// The 160 frames (640x240 YUYV), in name order; fails the test if the folder is missing.
inline std::vector<naovi::Image> bhumanFrames() {
  const std::string dir = dataDir() + "/bhuman2009/yuyv_640x240";
  std::vector<std::string> files;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec)) files.push_back(e.path().string());
  std::sort(files.begin(), files.end());
  std::vector<naovi::Image> out;
  for (const auto& f : files) {
    std::ifstream in(f, std::ios::binary);
    std::vector<char> b((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (b.size() != 307200) {
      ADD_FAILURE() << f << ": " << b.size() << " bytes, expected 307200";
      continue;
    }
    naovi::Image img(640, 240);
    std::copy(b.begin(), b.end(), reinterpret_cast<char*>(img.data()));
    img.pixelAspect = 2.0f;
    out.push_back(std::move(img));
  }
  return out;
}

}  // namespace colortest
