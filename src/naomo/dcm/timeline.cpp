#include "naomo/dcm/timeline.h"

#include <cmath>

namespace naomo::dcm {

const char* toString(UpdateMode m) {
  switch (m) {
    case UpdateMode::ClearAll:
      return "ClearAll";
    case UpdateMode::ClearAfter:
      return "ClearAfter";
    case UpdateMode::Merge:
      return "Merge";
  }
  return "unknown";
}

void Timeline::reset(std::int64_t t_us, float value) {
  n_ = 0;
  anchorTime_ = t_us;
  anchorValue_ = value;
}

void Timeline::apply(UpdateMode mode, const TimedCommand* c, std::size_t k, const std::string& name) {
  for (std::size_t i = 0; i < k; ++i) {
    if (!std::isfinite(c[i].value))
      throw CommandError(name + ": command " + std::to_string(i) + " has a non-finite value");
    if (i && c[i].time_us < c[i - 1].time_us)
      throw CommandError(name + ": command times not in order at index " + std::to_string(i));
  }
  if (k == 0) {
    if (mode == UpdateMode::ClearAll) n_ = 0;
    return;
  }
  std::size_t keep = n_;  // pending commands that stay before the merge
  if (mode == UpdateMode::ClearAll) {
    keep = 0;
  } else if (mode == UpdateMode::ClearAfter) {
    keep = 0;
    while (keep < n_ && cmds_[keep].time_us < c[0].time_us) ++keep;
  }
  // Size after merging (a new command at the time of a kept one replaces it).
  std::size_t dups = 0;
  for (std::size_t i = 0, j = 0; i < keep && j < k;) {
    if (cmds_[i].time_us < c[j].time_us) {
      ++i;
    } else if (cmds_[i].time_us > c[j].time_us) {
      ++j;
    } else {
      ++dups, ++i, ++j;
    }
  }
  const std::size_t m = keep + k - dups;
  if (m > kMaxPendingCommands)
    throw CommandError(name + ": " + std::to_string(m) + " pending commands after " + toString(mode) + ", at most " +
                       std::to_string(kMaxPendingCommands));
  // Merge from the back, in place.
  std::size_t i = keep, j = k, w = m;
  while (j > 0) {
    if (i > 0 && cmds_[i - 1].time_us > c[j - 1].time_us) {
      cmds_[--w] = cmds_[--i];
    } else {
      if (i > 0 && cmds_[i - 1].time_us == c[j - 1].time_us) --i;  // replaced
      cmds_[--w] = c[--j];
    }
  }
  n_ = m;
}

float Timeline::peek(std::int64_t t) const {
  std::int64_t t0 = anchorTime_;
  float v0 = anchorValue_;
  for (std::size_t i = 0; i < n_; ++i) {
    const TimedCommand& c = cmds_[i];
    if (c.time_us > t) {
      if (t <= t0) return v0;
      const double f = static_cast<double>(t - t0) / static_cast<double>(c.time_us - t0);
      return static_cast<float>(v0 + f * (static_cast<double>(c.value) - v0));
    }
    t0 = c.time_us;
    v0 = c.value;
  }
  return v0;
}

float Timeline::evaluate(std::int64_t t) {
  const float v = peek(t);
  std::size_t used = 0;
  while (used < n_ && cmds_[used].time_us <= t) ++used;
  if (used) {
    for (std::size_t i = used; i < n_; ++i) cmds_[i - used] = cmds_[i];
    n_ -= used;
  }
  // The new anchor lies on the same line segment, so later values are unchanged.
  if (t > anchorTime_) {
    anchorTime_ = t;
    anchorValue_ = v;
  }
  return v;
}

}  // namespace naomo::dcm
