// A BitLut with a box around each of the renderer's class colours (render/renderer.h) in YUV, what a
// calibration on rendered frames would give: for tests and tools that classify rendered pixels, with
// their noise and shading, rather than reading the renderer's exact class map.
#pragma once

#include "naovi/color/lut.h"

namespace naovi::render {

color::BitLut classBoxLut();

}  // namespace naovi::render
