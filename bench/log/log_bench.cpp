// Log benchmarks, each against a baseline in the same run:
//   replay: QVGA (320x240 YUYV) frames from a naokit log in the page cache, copied out as a player
//           does (target >= 1000 frames/s), vs pread() of the same bytes from a raw file;
//           plus opening the log (chunk scan with CRC-32 checks) and compressed-frame decoding;
//   record: LogWriter::writeFrame on the caller's thread (target <= 1 ms per frame) vs one memcpy.
#include <benchmark/benchmark.h>
#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <string>
#include <thread>
#include <vector>

#include "naokit/log/reader.h"
#include "naokit/log/writer.h"

namespace nl = naokit::log;

namespace {
constexpr int kW = 320, kH = 240, kFrames = 120;
constexpr std::size_t kBytes = 2u * kW * kH;

std::vector<std::uint8_t> frame(int k) {
  // A smooth synthetic picture with a little noise (a real image compresses about as badly).
  std::vector<std::uint8_t> px(kBytes);
  std::uint32_t s = 12345u + static_cast<std::uint32_t>(k);
  for (std::size_t i = 0; i < kBytes; ++i) {
    s = s * 1664525u + 1013904223u;
    px[i] = static_cast<std::uint8_t>((i % 640) / 4 + (s >> 29));
  }
  return px;
}

naovi::ImageView view(const std::vector<std::uint8_t>& px, std::int64_t t) {
  naovi::ImageView v;
  v.data = px.data();
  v.width = kW;
  v.height = kH;
  v.stride = 2 * kW;
  v.timestamp_us = t;
  return v;
}

std::string path(const char* tag) { return "/tmp/naokit-log-bench-" + std::to_string(::getpid()) + "-" + tag; }

struct Files {
  std::string log, logz, raw;
  Files() : log(path("log")), logz(path("logz")), raw(path("raw")) {
    nl::WriterOptions o;
    o.background = false;
    o.fsync = nl::FsyncPolicy::Never;
    nl::LogWriter w(log, o);
    o.compressFrames = true;
    nl::LogWriter wz(logz, o);
    const auto s = w.addStream(nl::StreamType::Frame, "camera/top");
    const auto sz = wz.addStream(nl::StreamType::Frame, "camera/top");
    std::FILE* f = std::fopen(raw.c_str(), "wb");
    for (int k = 0; k < kFrames; ++k) {
      const auto px = frame(k);
      w.writeFrame(s, view(px, k * 33333));
      wz.writeFrame(sz, view(px, k * 33333));
      std::fwrite(px.data(), 1, px.size(), f);
    }
    std::fclose(f);
  }
  ~Files() {
    std::remove(log.c_str());
    std::remove(logz.c_str());
    std::remove(raw.c_str());
  }
};
Files& files() {
  static Files f;
  return f;
}

void BM_Replay_Baseline_PreadRawFile(benchmark::State& st) {
  const int fd = ::open(files().raw.c_str(), O_RDONLY);
  std::vector<std::uint8_t> buf(kBytes);
  int k = 0;
  for (auto _ : st) {
    if (::pread(fd, buf.data(), kBytes, static_cast<off_t>(k) * static_cast<off_t>(kBytes)) !=
        static_cast<ssize_t>(kBytes))
      st.SkipWithError("short read");
    benchmark::DoNotOptimize(buf.data());
    k = (k + 1) % kFrames;
  }
  ::close(fd);
  st.SetItemsProcessed(st.iterations());
}
BENCHMARK(BM_Replay_Baseline_PreadRawFile);

void BM_Replay_NaokitLog(benchmark::State& st) {
  const nl::LogReader r = nl::LogReader::open(files().log);
  std::vector<std::uint8_t> px;
  std::size_t k = 0;
  for (auto _ : st) {
    const nl::Record& rec = r.records()[k];
    nl::decodeFramePixels(r.data(rec), rec.size, px);  // header checks and a copy out of the mapping
    benchmark::DoNotOptimize(px.data());
    k = (k + 1) % r.records().size();
  }
  st.SetItemsProcessed(st.iterations());
}
BENCHMARK(BM_Replay_NaokitLog);

void BM_Replay_NaokitLog_OpenAndIndex(benchmark::State& st) {
  for (auto _ : st) {
    const nl::LogReader r = nl::LogReader::open(files().log);  // scan + CRC-32 of every chunk
    benchmark::DoNotOptimize(r.records().size());
  }
  st.SetItemsProcessed(st.iterations() * kFrames);
}
BENCHMARK(BM_Replay_NaokitLog_OpenAndIndex);

void BM_Replay_NaokitLog_Compressed(benchmark::State& st) {
  const nl::LogReader r = nl::LogReader::open(files().logz);
  std::vector<std::uint8_t> px;
  std::size_t k = 0;
  for (auto _ : st) {
    const nl::Record& rec = r.records()[k];
    nl::decodeFramePixels(r.data(rec), rec.size, px);
    benchmark::DoNotOptimize(px.data());
    k = (k + 1) % r.records().size();
  }
  st.counters["ratio"] = static_cast<double>(r.stream(1)->bytes) / static_cast<double>(kFrames * kBytes);
  st.SetItemsProcessed(st.iterations());
}
BENCHMARK(BM_Replay_NaokitLog_Compressed);

void BM_Record_Baseline_Memcpy(benchmark::State& st) {
  const auto px = frame(0);
  std::vector<std::uint8_t> dst(kBytes);
  for (auto _ : st) {
    std::memcpy(dst.data(), px.data(), kBytes);
    benchmark::DoNotOptimize(dst.data());
  }
  st.SetItemsProcessed(st.iterations());
}
BENCHMARK(BM_Record_Baseline_Memcpy);

// The recorder as the vision thread sees it: background writer, periodic fdatasync, one frame every
// 5 ms (200 frames/s, well above the camera's 30: the writer keeps up, so nothing is dropped and the
// figure is the real cost of a recorded frame). Timed per call on the caller's thread only (manual
// time); the pause between frames is not counted.
void BM_Record_WriteFrame(benchmark::State& st) {
  const std::string p = path("rec");
  nl::WriterOptions o;
  o.compressFrames = st.range(0) != 0;
  nl::LogWriter w(p, o);
  const auto s = w.addStream(nl::StreamType::Frame, "camera/top");
  const auto px = frame(0);
  std::int64_t t = 0;
  std::vector<double> times;
  for (auto _ : st) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    const auto t0 = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(w.writeFrame(s, view(px, t += 33333)));
    const double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    times.push_back(dt);
    st.SetIterationTime(dt);
  }
  w.close();
  std::sort(times.begin(), times.end());
  st.counters["dropped"] = static_cast<double>(w.stats().droppedRecords);
  st.counters["median_us"] = times[times.size() / 2] * 1e6;
  st.counters["p99_us"] = times[times.size() * 99 / 100] * 1e6;
  st.counters["max_us"] = times.back() * 1e6;
  st.SetItemsProcessed(st.iterations());
  std::remove(p.c_str());
}
BENCHMARK(BM_Record_WriteFrame)
    ->Arg(0)
    ->Arg(1)
    ->ArgName("compress")
    ->UseManualTime()
    ->Iterations(200)
    ->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
