#include "naomo/joints.h"

namespace naomo {

std::optional<Joint> jointFromName(std::string_view n) {
  for (std::size_t i = 0; i < kJointCount; ++i)
    if (kJointNames[i] == n) return static_cast<Joint>(i);
  return std::nullopt;
}

}  // namespace naomo
