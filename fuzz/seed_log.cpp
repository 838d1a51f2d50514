// Writes a small naokit log with every stream type (frames raw and compressed) as the fuzzers' seed.
#include <cmath>
#include <cstdio>

#include "naokit/log/writer.h"

int main(int argc, char** argv) {
  if (argc != 3) return 2;
  namespace nl = naokit::log;
  nl::WriterOptions o;
  o.background = false;
  o.fsync = nl::FsyncPolicy::Never;
  o.chunkBytes = 512;
  o.compressFrames = argv[2][0] == '1';
  nl::LogWriter w(argv[1], o);
  const auto f = w.addStream(nl::StreamType::Frame, "camera/top");
  const auto j = w.addStream(nl::StreamType::JointSensors, "joints/sensors");
  const auto c = w.addStream(nl::StreamType::JointCommands, "joints/commands");
  const auto i = w.addStream(nl::StreamType::Imu, "imu");
  const auto s = w.addStream(nl::StreamType::Sonar, "sonar");
  const auto v = w.addStream(nl::StreamType::Value, "key");
  std::uint8_t px[2 * 8 * 4];
  for (int k = 0; k < 3; ++k) {
    for (std::size_t p = 0; p < sizeof px; ++p) px[p] = static_cast<std::uint8_t>(k * 7 + (p / 8));
    naovi::ImageView im;
    im.data = px;
    im.width = 8;
    im.height = 4;
    im.stride = 16;
    im.timestamp_us = k * 1000;
    w.writeFrame(f, im);
    w.write(j, k * 1000, nl::JointSensorsRecord{});
    w.write(c, k * 1000, nl::JointCommandsRecord{});
    w.write(i, k * 1000, nl::ImuRecord{});
    w.write(s, k * 1000, nl::SonarRecord{0.5f, 1.0f});
    w.write(v, k * 1000, naokit::Value(naokit::Value::List{naokit::Value(k), naokit::Value("x")}));
  }
  w.close();
  return 0;
}
