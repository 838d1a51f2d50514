#pragma once

namespace naokit {

const char* versionString();
// Describes the build: compiler, target, flags that matter on the robot (x87 maths, SSE or not).
const char* buildDescription();

}  // namespace naokit
