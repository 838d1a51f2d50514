// A program outside the naokit tree, built against the installed package.
#include <naokit/value.h>
#include <naokit/version.h>
#include <naomo/joints.h>
#include <naovi/yuv.h>

#include <cstdio>

int main() {
  const auto knee = naomo::jointFromName("LKneePitch");
  const naovi::Rgb grey = naovi::yuvToRgb(128, 128, 128);
  const naokit::Value v(std::vector<float>{0.5f, -0.25f});
  std::printf("naokit %s: LKneePitch=%zu grey=(%d,%d,%d) value=%s\n", naokit::versionString(),
              knee ? naomo::index(*knee) : 999, grey.r, grey.g, grey.b, v.toString().c_str());
  return knee && naomo::index(*knee) == 11 && grey.r == 128 && grey.g == 128 && grey.b == 128 ? 0 : 1;
}
