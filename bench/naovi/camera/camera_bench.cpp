// Replay throughput: QVGA raw frames from files in the page cache through ReplayCamera (one mapped
// file; a directory of frame files), against plain fread + memcpy and open + read baselines in the same
// run, and the B-Human 2009 JPEG macropixel decode rate. Every variant hands the consumer the same
// work: one byte read from each 64-byte cache line of the frame (so mapped pages are really touched).
//
//   build/.../bench/naovi/camera/naovi_camera_bench [--benchmark_filter=...]
// NAOKIT_DATA_DIR (or the configured data folder) must hold bhuman2009/logfile.log for the decode runs.
#include <benchmark/benchmark.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "naovi/camera/bhuman_log.h"
#include "naovi/camera/replay.h"

namespace cam = naovi::camera;

namespace {

constexpr int kW = 320, kH = 240;
constexpr std::size_t kFrameBytes = 2 * kW * kH;
constexpr int kFrames = 120;  // 18 MB: stays in the page cache

std::uint32_t consume(const std::uint8_t* p, std::size_t n) {
  std::uint32_t s = 0;
  for (std::size_t i = 0; i < n; i += 64) s += p[i];
  return s;
}

// Test frames written once to a temporary folder (removed at exit), then read once so they are cached.
struct Files {
  std::string dir, single;
  std::vector<std::string> frames;
  Files() {
    const char* t = std::getenv("TMPDIR");
    std::string tmpl = std::string(t && *t ? t : "/tmp") + "/naokit-camera-bench-XXXXXX";
    std::vector<char> b(tmpl.begin(), tmpl.end());
    b.push_back(0);
    if (!::mkdtemp(b.data())) std::abort();
    dir = b.data();
    ::mkdir((dir + "/frames").c_str(), 0700);
    single = dir + "/qvga.yuyv";
    std::vector<std::uint8_t> frame(kFrameBytes);
    std::FILE* all = std::fopen(single.c_str(), "wb");
    std::uint32_t seed = 1;
    for (int i = 0; i < kFrames; ++i) {
      for (auto& v : frame) seed = seed * 1664525u + 1013904223u, v = static_cast<std::uint8_t>(seed >> 24);
      std::fwrite(frame.data(), 1, frame.size(), all);
      char name[64];
      std::snprintf(name, sizeof name, "/frames/f%04d.yuyv", i);
      frames.push_back(dir + name);
      std::FILE* f = std::fopen(frames.back().c_str(), "wb");
      std::fwrite(frame.data(), 1, frame.size(), f);
      std::fclose(f);
    }
    std::fclose(all);
    warm(single);
    for (auto& f : frames) warm(f);
  }
  ~Files() {
    for (auto& f : frames) ::unlink(f.c_str());
    ::rmdir((dir + "/frames").c_str());
    ::unlink(single.c_str());
    ::rmdir(dir.c_str());
  }
  static void warm(const std::string& p) {
    std::vector<std::uint8_t> b(1 << 20);
    const int fd = ::open(p.c_str(), O_RDONLY);
    while (::read(fd, b.data(), b.size()) > 0) {
    }
    ::close(fd);
  }
};

Files& files() {
  static Files f;
  return f;
}

// Baseline: fread each frame into a buffer and memcpy it out (what a naive replay would do).
void BM_Baseline_FreadMemcpy(benchmark::State& state) {
  std::FILE* f = std::fopen(files().single.c_str(), "rb");
  std::vector<std::uint8_t> buf(kFrameBytes), out(kFrameBytes);
  for (auto _ : state) {
    if (std::fread(buf.data(), 1, kFrameBytes, f) != kFrameBytes) {
      std::rewind(f);
      if (std::fread(buf.data(), 1, kFrameBytes, f) != kFrameBytes) state.SkipWithError("fread");
    }
    std::memcpy(out.data(), buf.data(), kFrameBytes);
    benchmark::DoNotOptimize(consume(out.data(), kFrameBytes));
  }
  std::fclose(f);
  state.SetItemsProcessed(state.iterations());
  state.SetBytesProcessed(state.iterations() * static_cast<std::int64_t>(kFrameBytes));
}
BENCHMARK(BM_Baseline_FreadMemcpy);

// Baseline for directories: open, read and close one file per frame.
void BM_Baseline_OpenReadPerFile(benchmark::State& state) {
  std::vector<std::uint8_t> buf(kFrameBytes);
  std::size_t i = 0;
  for (auto _ : state) {
    const int fd = ::open(files().frames[i++ % files().frames.size()].c_str(), O_RDONLY);
    if (::read(fd, buf.data(), kFrameBytes) != static_cast<ssize_t>(kFrameBytes)) state.SkipWithError("read");
    ::close(fd);
    benchmark::DoNotOptimize(consume(buf.data(), kFrameBytes));
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_Baseline_OpenReadPerFile);

void replayLoop(benchmark::State& state, const std::string& path) {
  cam::ReplayOptions o;
  o.rawWidth = kW;
  o.rawHeight = kH;
  o.loop = true;
  auto camera = cam::openReplay(path, o);
  camera->start();
  cam::Frame f;
  for (auto _ : state) {
    if (camera->waitFrame(f, 0) != cam::WaitStatus::Frame) state.SkipWithError("no frame");
    benchmark::DoNotOptimize(consume(f.image.data, f.image.byteSize()));
    camera->release(f);
  }
  state.SetItemsProcessed(state.iterations());
  state.SetBytesProcessed(state.iterations() * static_cast<std::int64_t>(kFrameBytes));
}

// ReplayCamera over one raw file: frames are views of its mapping (no copy).
void BM_Replay_RawFileMapped(benchmark::State& state) { replayLoop(state, files().single); }
BENCHMARK(BM_Replay_RawFileMapped);

// ReplayCamera over a directory of raw frame files: one pread per frame into a replay buffer.
void BM_Replay_RawDirectory(benchmark::State& state) { replayLoop(state, files().dir + "/frames"); }
BENCHMARK(BM_Replay_RawDirectory);

std::string logPath() {
  const char* env = std::getenv("NAOKIT_DATA_DIR");
  return std::string(env && *env ? env : NAOKIT_DATA_DIR_DEFAULT) + "/bhuman2009/logfile.log";
}

// The B-Human 2009 images: libjpeg(-turbo) decoding 4-component 320x240 JPEGs into 640x240 YUYV.
void BM_BHumanJpegDecode(benchmark::State& state) {
  std::vector<naovi::bhuman2009::JpegImage> images;
  try {
    for (auto& r : naovi::bhuman2009::readLog(logPath(), {false, true}).records)
      if (auto* i = std::get_if<naovi::bhuman2009::JpegImage>(&r.payload)) images.push_back(std::move(*i));
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
    return;
  }
  if (images.empty()) {
    state.SkipWithError("no images in the log");
    return;
  }
  naovi::Image out;
  std::size_t k = 0;
  for (auto _ : state) {
    const auto& im = images[k++ % images.size()];
    naovi::bhuman2009::decodeJpegImage(im.jpeg.data(), im.jpeg.size(), im.width, im.height, "bench", out);
    benchmark::DoNotOptimize(consume(out.data(), out.byteSize()));
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_BHumanJpegDecode);

// The whole B-Human log through ReplayCamera (decode + delivery), looping.
void BM_Replay_BHumanLog(benchmark::State& state) {
  std::unique_ptr<cam::ReplayCamera> camera;
  try {
    cam::ReplayOptions o;
    o.loop = true;
    camera = cam::openReplay(logPath(), o);
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
    return;
  }
  camera->start();
  cam::Frame f;
  for (auto _ : state) {
    if (camera->waitFrame(f, 0) != cam::WaitStatus::Frame) state.SkipWithError("no frame");
    benchmark::DoNotOptimize(consume(f.image.data, f.image.byteSize()));
    camera->release(f);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_Replay_BHumanLog);

}  // namespace

BENCHMARK_MAIN();
