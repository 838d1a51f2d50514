// naokit logs (naokit/log/reader.h) as a replay input: openFrameSource recognises them by their magic
// (a built-in format, "naokit-log"), so a log replays through ReplayCamera like any recording.
// Raw frames are views into the mapped file (no copy); compressed ones are decoded into the caller's
// scratch image.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>

#include "naovi/camera/replay.h"

namespace naovi::camera {

// True when the first n bytes of a file start like a naokit log.
bool isNaokitLog(const std::uint8_t* head, std::size_t n);

// Opens the frame stream named `stream` of the naokit log at `path`, or else the first frame stream
// of options.camera, or else the first frame stream. Throws CameraError when the log has no frames.
std::unique_ptr<FrameSource> openNaokitLog(const std::string& path, const ReplayOptions& options,
                                           const std::string& stream = "");

}  // namespace naovi::camera
