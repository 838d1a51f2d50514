#include "naokit/broker/scheduler.h"

#include <pthread.h>
#include <sched.h>
#include <time.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

#include "naokit/clock.h"

namespace naokit {

PeriodicTimer::PeriodicTimer(std::int64_t periodUs) : periodUs_(periodUs > 0 ? periodUs : 1) {
  nextUs_ = monotonicMicros() + periodUs_;
}

std::int64_t PeriodicTimer::waitNext() {
  std::int64_t now = monotonicMicros();
  if (now >= nextUs_ + periodUs_) {
    // Overran by whole periods: skip them rather than run a burst of late cycles.
    std::int64_t behind = (now - nextUs_) / periodUs_;
    skipped_ += static_cast<std::uint64_t>(behind);
    nextUs_ += behind * periodUs_;
  }
  timespec ts;
  ts.tv_sec = static_cast<time_t>(nextUs_ / 1000000);
  ts.tv_nsec = static_cast<long>((nextUs_ % 1000000) * 1000);
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
  std::int64_t late = monotonicMicros() - nextUs_;
  nextUs_ += periodUs_;
  return late > 0 ? late : 0;
}

TimingStats::TimingStats(std::size_t window) : ring_(window ? window : 1, 0.0), scratch_(ring_.size(), 0.0) {}

void TimingStats::add(double us) {
  ring_[next_] = us;
  next_ = (next_ + 1) % ring_.size();
  ++count_;
  sum_ += us;
  if (us > max_) max_ = us;
}

double TimingStats::percentile(double q) {
  std::size_t n = static_cast<std::size_t>(std::min<std::uint64_t>(count_, ring_.size()));
  if (n == 0) return 0.0;
  std::copy(ring_.begin(), ring_.begin() + static_cast<std::ptrdiff_t>(n), scratch_.begin());
  q = std::clamp(q, 0.0, 1.0);
  std::size_t k = static_cast<std::size_t>(q * static_cast<double>(n - 1) + 0.5);
  std::nth_element(scratch_.begin(), scratch_.begin() + static_cast<std::ptrdiff_t>(k),
                   scratch_.begin() + static_cast<std::ptrdiff_t>(n));
  return scratch_[k];
}

bool setRealtimePriority(int priority, std::string* why) {
  sched_param sp{};
  sp.sched_priority = priority;
  int rc = pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp);
  if (rc != 0) {
    if (why)
      *why = std::string("SCHED_FIFO priority ") + std::to_string(priority) + " refused: " + std::strerror(rc) +
             (rc == EPERM ? " (needs CAP_SYS_NICE or an rtprio limit, see ulimit -r)" : "");
    return false;
  }
  return true;
}

}  // namespace naokit
