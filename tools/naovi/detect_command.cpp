// naovi detect: the NaoVi pipeline over any input the replay camera reads, one JSON object per frame.
#include <sys/stat.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include "cli.h"
#include "naovi/camera/replay.h"
#include "naovi/color/debug_image.h"
#include "naovi/color/lut.h"
#include "naovi/detect/any_ball.h"
#include "naovi/detect/json.h"
#include "naovi/detect/pipeline.h"
#include "naovi/detect/robots.h"
#include "naovi/yuv.h"

namespace {

using namespace naovi;

int usage(FILE* f) {
  std::fprintf(f,
               "usage: naovi detect --input INPUT [--lut FILE] [--json OUT.jsonl] [--annotate DIR]\n"
               "                    [--ball orange|any|both] [--dark-patches] [--no-camera] [--max-frames N]\n"
               "                    [--views MODEL] [--verbose]\n"
               "                    [--format yuyv|uyvy --width W --height H]\n"
               "Runs the NaoVi pipeline (horizon, field boundary, scanlines, blobs, ball, goals, lines, ...) on\n"
               "every frame of INPUT (a B-Human 2009 log, raw YUV422, PNG, JPEG or a directory of them) and\n"
               "writes one JSON object per frame (docs/detection.md) to OUT.jsonl, or stdout without --json.\n"
               "The B-Human 2009 log's camera matrices give the camera model of each frame (frames whose matrix\n"
               "is flagged invalid run without one; --no-camera: never). --lut defaults to\n"
               "data/luts/field2009.lut. --ball any: the any-colour ball detector instead of the orange one\n"
               "(--dark-patches: the modern black-and-white ball); both: any-colour when no orange ball is seen.\n"
               "--views MODEL: a robot view model (`naovi train-views`); without it every robot's view is\n"
               "\"unknown\".\n"
               "--annotate DIR writes DIR/frame_NNN.png with the boundary (yellow), ball (cyan), goal posts\n"
               "(magenta) and lines (blue). Progress on stderr; --verbose adds every ball candidate and why it\n"
               "was rejected.\n");
  return f == stdout ? 0 : 2;
}

struct Canvas {
  color::RgbImage img;
  int rep = 1;
  void put(double u, double v, Rgb c) {
    const int x = static_cast<int>(std::floor(u));
    const int y0 = static_cast<int>(std::floor(v * rep));
    for (int y = y0; y < y0 + 1; ++y) {
      if (x < 0 || y < 0 || x >= img.width || y >= img.height) continue;
      std::uint8_t* p = &img.rgb[(static_cast<std::size_t>(y) * img.width + x) * 3];
      p[0] = c.r;
      p[1] = c.g;
      p[2] = c.b;
    }
  }
  void line(double u0, double v0, double u1, double v1, Rgb c) {
    const double n = std::max({std::abs(u1 - u0), std::abs(v1 - v0) * rep, 1.0});
    for (int i = 0; i <= static_cast<int>(n); ++i) put(u0 + (u1 - u0) * i / n, v0 + (v1 - v0) * i / n, c);
  }
};

Canvas toCanvas(const ImageView& f) {
  Canvas c;
  c.rep = std::max(1, static_cast<int>(std::lround(f.pixelAspect)));
  c.img.width = f.width;
  c.img.height = f.height * c.rep;
  c.img.rgb.resize(static_cast<std::size_t>(c.img.width) * c.img.height * 3);
  for (int v = 0; v < f.height; ++v)
    for (int u = 0; u < f.width; ++u) {
      const Rgb p = yuvToRgb(f.y(u, v), f.cb(u, v), f.cr(u, v));
      for (int k = 0; k < c.rep; ++k) {
        std::uint8_t* q = &c.img.rgb[((static_cast<std::size_t>(v) * c.rep + k) * f.width + u) * 3];
        q[0] = p.r;
        q[1] = p.g;
        q[2] = p.b;
      }
    }
  return c;
}

void annotate(const std::string& path, const ImageView& f, const detect::Pipeline& pl, const detect::Percepts& p) {
  Canvas c = toCanvas(f);
  const Rgb yellow{255, 255, 0}, cyan{0, 255, 255}, magenta{255, 0, 255}, blue{40, 80, 255};
  for (int u = 0; u < f.width; ++u) c.put(u + 0.5, pl.boundary().at(u + 0.5), yellow);
  for (const auto& l : p.lines) c.line(l.u0, l.v0, l.u1, l.v1, blue);
  for (const auto& g : p.goalPosts) {
    c.line(g.uBase - g.width / 2, g.vBase, g.uBase + g.width / 2, g.vBase, magenta);
    c.line(g.uBase, g.vBase, g.uTop, g.vTop, magenta);
  }
  if (p.ball) {
    const double a = f.pixelAspect > 0 ? f.pixelAspect : 1.0;
    const int n = std::max(64, static_cast<int>(p.ball->radius * 8));
    for (int i = 0; i < n; ++i) {
      const double t = 2 * 3.14159265358979323846 * i / n;
      c.put(p.ball->u + p.ball->radius * std::cos(t), p.ball->v + p.ball->radius / a * std::sin(t), cyan);
    }
    c.line(p.ball->u - 3, p.ball->v, p.ball->u + 3, p.ball->v, cyan);
  }
  color::writePng(path, c.img);
}

std::string baseName(const std::string& s) {
  const std::string b = std::filesystem::path(s).filename().string();
  return b.empty() ? s : b;
}

int run(int argc, char** argv) {
  try {
    std::string input, lutPath = "data/luts/field2009.lut", jsonPath, annotateDir, ballMode = "orange", viewsPath;
    bool noCamera = false, darkPatches = false, verbose = false;
    long maxFrames = -1;
    camera::ReplayOptions ro;
    for (int i = 1; i < argc; ++i) {
      const std::string a = argv[i];
      auto value = [&] { return naokit::cli::optionValue(argc, argv, i); };
      if (a == "--help") return usage(stdout);
      if (a == "--input")
        input = value();
      else if (a == "--lut")
        lutPath = value();
      else if (a == "--json")
        jsonPath = value();
      else if (a == "--annotate")
        annotateDir = value();
      else if (a == "--ball")
        ballMode = value();
      else if (a == "--views")
        viewsPath = value();
      else if (a == "--dark-patches")
        darkPatches = true;
      else if (a == "--verbose")
        verbose = true;
      else if (a == "--no-camera")
        noCamera = true;
      else if (a == "--max-frames")
        maxFrames = std::stol(value());
      else if (a == "--format") {
        const std::string f = value();
        if (f != "yuyv" && f != "uyvy") throw std::invalid_argument("--format: '" + f + "' (yuyv or uyvy)");
        ro.rawFormat = f == "uyvy" ? PixelFormat::UYVY : PixelFormat::YUYV;
        ro.rawFormatForced = true;
      } else if (a == "--width")
        ro.rawWidth = std::stoi(value());
      else if (a == "--height")
        ro.rawHeight = std::stoi(value());
      else
        throw std::invalid_argument("unknown option '" + a + "'");
    }
    if (input.empty()) return usage(stderr);
    if (ballMode != "orange" && ballMode != "any" && ballMode != "both")
      throw std::invalid_argument("--ball: '" + ballMode + "' (orange, any or both)");
    struct stat st {};
    if (::stat(lutPath.c_str(), &st) != 0)
      throw std::invalid_argument(lutPath + ": no such LUT file (give --lut FILE)");
    const auto lut = color::loadLut(lutPath);
    detect::PipelineConfig pcfg;
    if (!viewsPath.empty())
      pcfg.robotViews = std::make_shared<detect::RobotViewClassifier>(detect::RobotViewClassifier::load(viewsPath));
    auto src = camera::openFrameSource(input, ro);
    for (const auto& is : src->issues())
      std::fprintf(stderr, "naovi detect: %s (byte %zu): %s\n", is.file.c_str(), is.offset, is.message.c_str());
    auto* bh = dynamic_cast<camera::BHumanLogSource*>(src.get());
    std::FILE* out = stdout;
    std::unique_ptr<std::FILE, int (*)(std::FILE*)> file(nullptr, &std::fclose);
    if (!jsonPath.empty()) {
      file.reset(std::fopen(jsonPath.c_str(), "w"));
      if (!file) throw std::runtime_error(jsonPath + ": cannot open for writing");
      out = file.get();
    }
    if (!annotateDir.empty()) std::filesystem::create_directories(annotateDir);
    std::unique_ptr<detect::Pipeline> pipeline;
    detect::AnyBallConfig abc;
    abc.darkPatches = darkPatches;
    detect::AnyBallDetector anyBall(abc);
    Image scratch;
    const std::size_t n = maxFrames >= 0 ? std::min<std::size_t>(src->size(), maxFrames) : src->size();
    long balls = 0;
    int pw = 0, ph = 0;
    for (std::size_t i = 0; i < n; ++i) {
      ImageView f;
      try {
        f = src->frame(i, scratch);
      } catch (const std::exception& e) {
        std::fprintf(stderr, "naovi detect: frame %zu skipped: %s\n", i, e.what());
        continue;
      }
      if (!pipeline || f.width != pw || f.height != ph) {
        pipeline = std::make_unique<detect::Pipeline>(f.width, f.height, *lut, pcfg);
        pw = f.width;
        ph = f.height;
      }
      std::optional<geometry::CameraModel> cam;
      if (bh && !noCamera && f.width == 640 && f.height == 240) {
        const auto& m = bh->cameraMatrix(i);
        if (m.isValid) cam = detect::cameraFromBHuman2009(m);
      }
      detect::Percepts p = pipeline->process(f, cam ? &*cam : nullptr);
      if (ballMode == "any" || (ballMode == "both" && !p.ball)) {
        p.ball.reset();
        // The LUT's green only for the 2009 log it was made for; other inputs: the field colour from the frame.
        anyBall.detect(f, bh ? &pipeline->context() : nullptr, p);
      }
      balls += p.ball.has_value();
      if (verbose) {
        for (const auto& c : pipeline->ball().candidates())
          std::fprintf(stderr,
                       "frame %zu orange candidate (%.1f, %.1f) r %.1f area %.0f points %d/%d border %d "
                       "residual %.3f fill %.2f ring %.2f expected r %.1f: %s\n",
                       i, c.u, c.v, c.radius, c.blob.area, c.usedPoints, c.points, c.borderRays, c.residual, c.fill,
                       c.ring, c.expectedRadius, c.rejected ? c.rejected : "accepted");
        if (ballMode != "orange")
          for (const auto& c : anyBall.candidates())
            std::fprintf(stderr,
                         "frame %zu any candidate (%.1f, %.1f) r %.1f area %.0f aspect %.2f circ %.2f "
                         "density %.2f field %.2f dark %.2f bright %.2f%s: %s\n",
                         i, c.u, c.v, c.radius, c.area, c.aspect, c.circularity, c.density, c.fieldAround, c.dark,
                         c.bright, c.cut ? " cut" : "", c.rejected ? c.rejected : "accepted");
      }
      detect::JsonFrame jf;
      jf.index = static_cast<std::int64_t>(i);
      jf.width = f.width;
      jf.height = f.height;
      jf.frame = baseName(src->frameName(i));
      const std::string line = detect::perceptsToJson(p, jf);
      std::fprintf(out, "%s\n", line.c_str());
      if (!annotateDir.empty()) {
        char name[64];
        std::snprintf(name, sizeof name, "/frame_%03zu.png", i);
        annotate(annotateDir + name, f, *pipeline, p);
      }
      if ((i + 1) % 20 == 0 || i + 1 == n)
        std::fprintf(stderr, "naovi detect: %zu/%zu frames, %ld with a ball\n", i + 1, n, balls);
    }
    if (file && std::fflush(file.get()) != 0) throw std::runtime_error(jsonPath + ": write failed");
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "naovi detect: %s\n", e.what());
    return 1;
  }
}

}  // namespace

NAOKIT_COMMAND({"detect", "run the NaoVi detectors over an input, one JSON object per frame", &run});
