// Motion-thread wake-up jitter: how late the broker's periodic timer (naokit::PeriodicTimer, absolute
// clock_nanosleep deadlines on CLOCK_MONOTONIC) wakes up, over --seconds at --period-ms, while the
// other cores are kept busy by spinning threads at normal priority. Baseline in the same run: a loop
// that sleeps a relative period with nanosleep (how a naive motion loop is written), measured the same
// way against its requested wake-up time, plus the drift it accumulates against the ideal schedule.
//
//   broker_jitter_bench [--seconds 60] [--period-ms 20] [--baseline-seconds 10] [--no-load] [--realtime]
//
// Reports p50, p99, max (us). The target: p99 <= 1 ms at 20 ms on the build host.
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <thread>
#include <vector>

#include "naokit/broker/scheduler.h"
#include "naokit/clock.h"

namespace {

struct Summary {
  double p50, p99, max, mean;
  std::size_t n;
};

Summary summarize(std::vector<double> v) {
  Summary s{0, 0, 0, 0, v.size()};
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  auto at = [&](double q) { return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1) + 0.5)]; };
  s.p50 = at(0.50);
  s.p99 = at(0.99);
  s.max = v.back();
  double sum = 0;
  for (double x : v) sum += x;
  s.mean = sum / static_cast<double>(v.size());
  return s;
}

void print(const char* what, const Summary& s) {
  std::printf("  %-44s n=%zu  p50 %8.1f us  p99 %8.1f us  max %8.1f us  mean %8.1f us\n", what, s.n, s.p50, s.p99,
              s.max, s.mean);
}

double arg(int argc, char** argv, const char* name, double def) {
  for (int i = 1; i + 1 < argc; ++i)
    if (std::strcmp(argv[i], name) == 0) return std::atof(argv[i + 1]);
  return def;
}

bool flag(int argc, char** argv, const char* name) {
  for (int i = 1; i < argc; ++i)
    if (std::strcmp(argv[i], name) == 0) return true;
  return false;
}

}  // namespace

int main(int argc, char** argv) {
  if (flag(argc, argv, "--help")) {
    std::printf("usage: %s [--seconds 60] [--period-ms 20] [--baseline-seconds 10] [--no-load] [--realtime]\n",
                argv[0]);
    return 0;
  }
  double seconds = arg(argc, argv, "--seconds", 60);
  double periodMs = arg(argc, argv, "--period-ms", 20);
  double baselineSeconds = arg(argc, argv, "--baseline-seconds", 10);
  bool load = !flag(argc, argv, "--no-load");
  if (seconds <= 0 || periodMs <= 0) {
    std::fprintf(stderr, "broker_jitter_bench: --seconds and --period-ms must be positive\n");
    return 2;
  }
  auto periodUs = static_cast<std::int64_t>(periodMs * 1000.0);
  bool realtime = false;
  if (flag(argc, argv, "--realtime")) {
    std::string why;
    realtime = naokit::setRealtimePriority(50, &why);
    if (!realtime) std::printf("warning: %s; measuring at normal priority\n", why.c_str());
  }

  // Keep the other cores busy (normal priority): the situation of the robot's vision thread.
  std::atomic<bool> done{false};
  std::vector<std::thread> spinners;
  unsigned cores = std::max(1u, std::thread::hardware_concurrency());
  unsigned nSpin = load ? std::max(1u, cores - 1) : 0;
  for (unsigned i = 0; i < nSpin; ++i)
    spinners.emplace_back([&done] {
      std::uint64_t x = 0;
      while (!done.load(std::memory_order_relaxed)) x = x * 6364136223846793005ull + 1;
      if (x == 42) std::printf(" ");
    });

  std::printf(
      "motion-thread wake-up jitter: period %.1f ms, %.1f s, %u core(s), %u spinning thread(s) at normal priority,\n"
      "  measuring thread at %s\n",
      periodMs, seconds, cores, nSpin, realtime ? "SCHED_FIFO priority 50" : "normal priority (SCHED_OTHER)");
  std::fflush(stdout);

  std::vector<double> lat;
  lat.reserve(static_cast<std::size_t>(seconds * 1000.0 / periodMs) + 16);
  {
    naokit::PeriodicTimer timer(periodUs);
    std::int64_t end = naokit::monotonicMicros() + static_cast<std::int64_t>(seconds * 1e6);
    while (naokit::monotonicMicros() < end) lat.push_back(static_cast<double>(timer.waitNext()));
    std::uint64_t skipped = timer.skipped();
    Summary s = summarize(lat);
    print("absolute deadlines (naokit::PeriodicTimer):", s);
    std::printf(
        "  skipped periods: %llu; wake-ups later than one period: %zu\n", static_cast<unsigned long long>(skipped),
        static_cast<std::size_t>(std::count_if(lat.begin(), lat.end(), [&](double x) { return x > periodUs; })));
    std::printf("  target p99 <= 1000 us: %s\n", s.p99 <= 1000.0 ? "met" : "NOT met");
  }

  if (baselineSeconds > 0) {
    std::vector<double> base;
    std::int64_t start = naokit::monotonicMicros();
    std::int64_t end = start + static_cast<std::int64_t>(baselineSeconds * 1e6);
    std::int64_t n = 0;
    while (naokit::monotonicMicros() < end) {
      std::int64_t before = naokit::monotonicMicros();
      timespec ts{static_cast<time_t>(periodUs / 1000000), static_cast<long>((periodUs % 1000000) * 1000)};
      nanosleep(&ts, nullptr);
      base.push_back(static_cast<double>(naokit::monotonicMicros() - (before + periodUs)));
      ++n;
    }
    double drift = static_cast<double>(naokit::monotonicMicros() - start - n * periodUs) / 1000.0;
    print("baseline, relative nanosleep(period):", summarize(base));
    std::printf("  baseline drift against the ideal schedule after %lld periods: %.1f ms (absolute deadlines: none)\n",
                static_cast<long long>(n), drift);
  }
  done.store(true);
  for (auto& t : spinners) t.join();
  return 0;
}
