// naovi classify: one byte per luma sample, 0 no class, else the 1-based class index of the LUT.
#include <cstdio>
#include <exception>
#include <string>

#include "cli.h"
#include "color_input.h"
#include "naovi/color/debug_image.h"
#include "naovi/color/lut.h"

namespace {

int usage(FILE* f) {
  std::fprintf(f,
               "usage: naovi classify --lut FILE --input FRAME --out CLASSES.pgm [--frame N]\n"
               "                      [--format yuyv|uyvy --width W --height H]\n"
               "Writes a binary PGM (0 = no class, else the 1-based class index) and prints the class names\n"
               "as a JSON list on stdout. A raw file of 307200 bytes without a size is a B-Human 2009 frame\n"
               "(640x240 YUYV).\n");
  return f == stdout ? 0 : 2;
}

std::string jsonString(const std::string& s) {
  std::string o = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') o += '\\';
    if (static_cast<unsigned char>(c) < 0x20) {
      char b[8];
      std::snprintf(b, sizeof b, "\\u%04x", c);
      o += b;
    } else {
      o += c;
    }
  }
  return o + "\"";
}

int run(int argc, char** argv) {
  try {
    std::string lutPath, input, out;
    naovi_tool::InputOptions io;
    int frameNo = 0;
    for (int i = 1; i < argc; ++i) {
      const std::string a = argv[i];
      if (naovi_tool::parseInputOption(argc, argv, i, io)) continue;
      if (a == "--help") return usage(stdout);
      if (i + 1 >= argc) throw std::invalid_argument("unknown option or missing value '" + a + "'");
      if (a == "--lut")
        lutPath = argv[++i];
      else if (a == "--input")
        input = argv[++i];
      else if (a == "--out")
        out = argv[++i];
      else if (a == "--frame")
        frameNo = std::atoi(argv[++i]);
      else
        throw std::invalid_argument("unknown option '" + a + "'");
    }
    if (lutPath.empty() || input.empty() || out.empty()) return usage(stderr);
    const auto lut = naovi::color::loadLut(lutPath);
    const auto frames = naovi_tool::readFrames(input, io);
    if (frameNo < 0 || static_cast<std::size_t>(frameNo) >= frames.size())
      throw std::invalid_argument(input + ": no frame " + std::to_string(frameNo) + " (" +
                                  std::to_string(frames.size()) + " frames)");
    naovi::color::writePgm(out, lut->classify(frames[frameNo].view()));
    std::string json = "[";
    for (std::size_t k = 0; k < lut->classes().size(); ++k)
      json += (k ? ", " : "") + jsonString(lut->classes()[k].name);
    std::printf("%s]\n", json.c_str());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "naovi classify: %s\n", e.what());
    return 1;
  }
}

}  // namespace

NAOKIT_COMMAND({"classify", "classify a frame's pixels with a LUT into a PGM of class indices", &run});
