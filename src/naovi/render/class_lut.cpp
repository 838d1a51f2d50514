#include "naovi/render/class_lut.h"

namespace naovi::render {

color::BitLut classBoxLut() {
  color::BitLut lut;
  lut.setBox(lut.findClass("green"), 40, 160, 80, 120, 65, 105);
  lut.setBox(lut.findClass("white"), 170, 255, 110, 150, 105, 150);
  lut.setBox(lut.findClass("orange"), 60, 220, 0, 80, 170, 255);
  lut.setBox(lut.findClass("red"), 40, 120, 85, 125, 190, 240);
  lut.setBox(lut.findClass("robotblue"), 30, 100, 155, 200, 95, 125);
  return lut;
}

}  // namespace naovi::render
