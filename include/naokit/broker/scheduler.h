// Scheduling primitives used by the broker's threads (and by bench/broker): an absolute-deadline
// periodic timer that sleeps (clock_nanosleep TIMER_ABSTIME on CLOCK_MONOTONIC, never spins), timing
// statistics with a bounded window (no allocation per sample), and the real-time priority switch.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace naokit {

class PeriodicTimer {
 public:
  explicit PeriodicTimer(std::int64_t periodUs);
  // Sleeps until the next deadline and returns how late the wake-up was (us, >= 0). If the caller
  // overran so that whole periods passed, the skipped deadlines are counted in skipped() and the next
  // deadline is the first one in the future.
  std::int64_t waitNext();
  std::int64_t deadlineUs() const { return nextUs_; }  // the deadline after the current cycle (monotonicMicros)
  std::int64_t periodUs() const { return periodUs_; }
  std::uint64_t skipped() const { return skipped_; }

 private:
  std::int64_t periodUs_;
  std::int64_t nextUs_;
  std::uint64_t skipped_ = 0;
};

// Mean and max over all samples, percentiles over the last `window` samples.
class TimingStats {
 public:
  explicit TimingStats(std::size_t window = 2048);
  void add(double us);
  std::uint64_t count() const { return count_; }
  double mean() const { return count_ ? sum_ / static_cast<double>(count_) : 0.0; }
  double max() const { return max_; }
  // q in [0, 1] over the window (uses a preallocated scratch buffer: no allocation).
  double percentile(double q);

 private:
  std::vector<double> ring_, scratch_;
  std::size_t next_ = 0;
  std::uint64_t count_ = 0;
  double sum_ = 0, max_ = 0;
};

// Switches the calling thread to SCHED_FIFO at `priority`; on failure returns false and sets `why`.
bool setRealtimePriority(int priority, std::string* why);

}  // namespace naokit
