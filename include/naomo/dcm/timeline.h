// One actuator's queue of time-stamped commands, as NAOqi's DCM keeps it: the backend interpolates
// linearly from the actuator's last value to the next command, then between commands, and holds the
// last one. At most kMaxPendingCommands (512) commands wait per actuator.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

namespace naomo::dcm {

inline constexpr std::size_t kMaxPendingCommands = 512;

// How new commands combine with pending ones (DCM setAlias update types).
enum class UpdateMode : std::uint8_t {
  ClearAll,    // drop every pending command, then queue the new ones
  ClearAfter,  // drop pending commands at or after the first new command's time, then queue
  Merge,       // insert the new commands among the pending ones (same time: the new one replaces)
};
const char* toString(UpdateMode m);

struct TimedCommand {
  std::int64_t time_us = 0;  // on the backend's clock (JointBackend::getTime)
  float value = 0;
};

// Bad commands: more than 512 pending, times out of order, NaN values. what() names the actuator.
class CommandError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Timeline {
 public:
  // Starts holding `value` (from time `t_us`).
  void reset(std::int64_t t_us, float value);
  // Queues commands (times non-decreasing). Throws CommandError, changing nothing, when the result
  // would hold more than 512 commands or the input is malformed; `name` goes into the message.
  void apply(UpdateMode mode, const TimedCommand* cmds, std::size_t n, const std::string& name);
  // The value at time t (t non-decreasing between calls): commands at or before t are consumed.
  float evaluate(std::int64_t t_us);
  // The value at time t without consuming anything.
  float peek(std::int64_t t_us) const;
  std::size_t pending() const { return n_; }
  const TimedCommand& command(std::size_t i) const { return cmds_[i]; }
  float lastValue() const { return anchorValue_; }

 private:
  std::array<TimedCommand, kMaxPendingCommands> cmds_{};
  std::size_t n_ = 0;
  std::int64_t anchorTime_ = 0;
  float anchorValue_ = 0;
};

}  // namespace naomo::dcm
