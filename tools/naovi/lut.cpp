// naovi lut calibrate | import-bhuman | show: colour tables (docs/calibration.md, docs/lut-format.md).
#include <cstdio>
#include <cstring>
#include <exception>
#include <sstream>
#include <string>
#include <vector>

#include "cli.h"
#include "color_input.h"
#include "naovi/color/calibrate.h"
#include "naovi/color/debug_image.h"
#include "naovi/color/lut.h"

namespace {

using namespace naovi::color;

int usage(FILE* f) {
  std::fprintf(f,
               "usage: naovi lut calibrate --input FRAMES... --out FILE [--kind bits|cube64] [--previous LUT]\n"
               "                           [--format yuyv|uyvy --width W --height H] [--step N] [--quiet]\n"
               "       naovi lut import-bhuman COLTABLE.c64 --out FILE [--fit FILE [--fit-frames FRAMES...]]\n"
               "       naovi lut show LUT --input FRAME --out PNG [--frame N] [--format ... --width W --height H]\n"
               "Raw files of 307200 bytes without --width/--height are B-Human 2009 frames (640x240 YUYV).\n");
  return f == stdout ? 0 : 2;
}

void progressBar(double f, const std::string& stage) {
  const int n = static_cast<int>(f * 30 + 0.5);
  std::fprintf(stderr, "\r[%.*s%*s] %3d%% %-24s", n, "==============================", 30 - n, "",
               static_cast<int>(f * 100 + 0.5), stage.c_str());
  if (f >= 1.0) std::fprintf(stderr, "\n");
  std::fflush(stderr);
}

int calibrateCmd(int argc, char** argv) {
  std::vector<std::string> inputs;
  std::string out, kind = "bits", previous;
  naovi_tool::InputOptions io;
  CalibrationOptions opt;
  bool quiet = false;
  for (int i = 0; i < argc; ++i) {
    const std::string a = argv[i];
    if (naovi_tool::parseInputOption(argc, argv, i, io)) continue;
    auto need = [&] { return naokit::cli::optionValue(argc, argv, i); };
    if (a == "--input") {
      while (i + 1 < argc && std::strncmp(argv[i + 1], "--", 2) != 0) inputs.push_back(argv[++i]);
    } else if (a == "--out") {
      out = need();
    } else if (a == "--kind") {
      kind = need();
      if (kind != "bits" && kind != "cube64")
        throw std::invalid_argument("--kind: '" + kind + "' is not bits or cube64");
    } else if (a == "--previous") {
      previous = need();
    } else if (a == "--step") {
      opt.sampleStep = std::atoi(need().c_str());
      if (opt.sampleStep < 1) throw std::invalid_argument("--step must be at least 1");
    } else if (a == "--quiet") {
      quiet = true;
    } else if (a == "--help") {
      return usage(stdout);
    } else {
      throw std::invalid_argument("unknown option '" + a + "'");
    }
  }
  if (inputs.empty() || out.empty()) return usage(stderr);
  std::vector<naovi::Image> frames;
  for (std::size_t k = 0; k < inputs.size(); ++k) {
    for (auto& f : naovi_tool::readInput(inputs[k], io)) frames.push_back(std::move(f));
    if (!quiet) progressBar(0.5 * static_cast<double>(k + 1) / inputs.size(), "reading frames");
  }
  std::vector<naovi::ImageView> views;
  for (const auto& f : frames) views.push_back(f.view());
  std::vector<Centroid> prev;
  if (!previous.empty()) {
    auto p = loadLut(previous);
    opt.classes = p->classes();
    prev = loadCentroids(previous, opt.classes);
    if (prev.empty()) throw std::invalid_argument(previous + ": has no 'centroid' lines to start from");
  }
  Progress pr;
  if (!quiet) pr = [](double f, const std::string& s) { progressBar(0.5 + 0.5 * f, s); };
  const CalibrationResult r = calibrate(views, opt, prev, pr);
  std::ostringstream comment;
  comment << "made by: naovi lut calibrate (" << frames.size() << " frames, " << r.pixels << " pixels, step "
          << opt.sampleStep
          << (previous.empty() ? ", seeds from the nominal field colours" : ", seeds from " + previous) << ")";
  for (const auto& n : r.notes) comment << "\nnote: " << n;
  std::string text = kind == "bits" ? formatLut(r.bits, comment.str()) : formatLut(r.cube, comment.str());
  text += formatCentroids(r.centroids, opt.classes);
  {
    FILE* f = std::fopen(out.c_str(), "wb");
    if (!f || std::fwrite(text.data(), 1, text.size(), f) != text.size() || std::fclose(f) != 0)
      throw std::runtime_error(out + ": cannot write");
  }
  for (const auto& n : r.notes) std::fprintf(stderr, "note: %s\n", n.c_str());
  std::fprintf(stderr, "calibrated %zu frames (%ld pixels) in %.3f s -> %s\n", frames.size(), r.pixels, r.seconds,
               out.c_str());
  return 0;
}

int importCmd(int argc, char** argv) {
  std::string in, out, fit;
  std::vector<std::string> fitFrames;
  for (int i = 0; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--fit-frames") {
      while (i + 1 < argc && std::strncmp(argv[i + 1], "--", 2) != 0) fitFrames.push_back(argv[++i]);
    } else if (a == "--out" && i + 1 < argc) {
      out = argv[++i];
    } else if (a == "--fit" && i + 1 < argc) {
      fit = argv[++i];
    } else if (a == "--help") {
      return usage(stdout);
    } else if (a.rfind("--", 0) == 0) {
      throw std::invalid_argument("unknown option '" + a + "'");
    } else {
      in = a;
    }
  }
  if (in.empty() || out.empty()) return usage(stderr);
  const CubeLut cube = importBHumanColTable(in);
  saveLut(cube, out, "imported from B-Human 2009 " + in + " by naovi lut import-bhuman (black -> no class)");
  if (!fit.empty()) {
    FitOptions fo;
    std::string how = "every cell weighted 1";
    if (!fitFrames.empty()) {
      // Weighted by how often each cell occurs in the frames (plus half a pixel for every cell).
      fo.weights.assign(CubeLut::kCells, 0.5);
      std::size_t nFrames = 0;
      for (const auto& p : fitFrames)
        for (const auto& img : naovi_tool::readInput(p, {})) {
          const naovi::ImageView v = img.view();
          for (int r = 0; r < v.height; ++r)
            for (int x = 0; x < v.width; ++x) fo.weights[CubeLut::cellOf(v.y(x, r), v.cb(x, r), v.cr(x, r))] += 1.0;
          ++nFrames;
        }
      how = "cells weighted by their pixels in " + std::to_string(nFrames) + " frames";
    }
    saveLut(fitBitLut(cube, fo), fit,
            "3x256 boxes fitted to " + in + " by naovi lut import-bhuman --fit (" + how + ")");
  }
  return 0;
}

int showCmd(int argc, char** argv) {
  std::string lutPath, input, out;
  naovi_tool::InputOptions io;
  int frameNo = 0;
  for (int i = 0; i < argc; ++i) {
    const std::string a = argv[i];
    if (naovi_tool::parseInputOption(argc, argv, i, io)) continue;
    if (a == "--input" && i + 1 < argc) {
      input = argv[++i];
    } else if (a == "--out" && i + 1 < argc) {
      out = argv[++i];
    } else if (a == "--frame" && i + 1 < argc) {
      frameNo = std::atoi(argv[++i]);
    } else if (a == "--help") {
      return usage(stdout);
    } else if (a.rfind("--", 0) == 0) {
      throw std::invalid_argument("unknown option '" + a + "'");
    } else {
      lutPath = a;
    }
  }
  if (lutPath.empty() || input.empty() || out.empty()) return usage(stderr);
  const auto lut = loadLut(lutPath);
  const auto frames = naovi_tool::readFrames(input, io);
  if (frameNo < 0 || static_cast<std::size_t>(frameNo) >= frames.size())
    throw std::invalid_argument(input + ": no frame " + std::to_string(frameNo) + " (" + std::to_string(frames.size()) +
                                " frames)");
  writePng(out, classesSideBySide(*lut, frames[frameNo].view()));
  return 0;
}

int run(int argc, char** argv) {
  if (argc < 2) return usage(stderr);
  const std::string sub = argv[1];
  try {
    if (sub == "calibrate") return calibrateCmd(argc - 2, argv + 2);
    if (sub == "import-bhuman") return importCmd(argc - 2, argv + 2);
    if (sub == "show") return showCmd(argc - 2, argv + 2);
    if (sub == "--help") return usage(stdout);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "\nnaovi lut %s: %s\n", sub.c_str(), e.what());
    return 1;
  }
  std::fprintf(stderr, "naovi lut: unknown subcommand '%s'\n", sub.c_str());
  return usage(stderr);
}

}  // namespace

NAOKIT_COMMAND({"lut", "colour tables: calibrate, import-bhuman, show", &run});
