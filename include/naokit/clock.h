// Monotonic time, the one clock every timestamp in naokit is taken from (CLOCK_MONOTONIC, so other
// processes attached to the blackboard agree with the broker).
#pragma once

#include <cstdint>

namespace naokit {

// Microseconds since an unspecified start (boot), never going backwards.
std::int64_t monotonicMicros();

}  // namespace naokit
