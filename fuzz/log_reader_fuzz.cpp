// libFuzzer target: the naokit log reader and every record decoder on arbitrary bytes. Any input must
// give either a LogError or a result; never a crash, a hang or a sanitizer report.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "naokit/log/reader.h"

namespace nl = naokit::log;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const nl::LogReader r = nl::LogReader::fromBytes(std::vector<std::uint8_t>(data, data + size), "fuzz");
    std::vector<std::uint8_t> pixels;
    for (const nl::Record& rec : r.records()) {
      const nl::StreamInfo* s = r.stream(rec.stream);
      if (!s) __builtin_trap();  // the reader only indexes records of declared streams
      const std::uint8_t* d = r.data(rec);
      try {
        switch (s->type) {
          case nl::StreamType::Frame:
            nl::decodeFramePixels(d, rec.size, pixels);
            break;
          case nl::StreamType::JointSensors:
            nl::decodeJointSensors(d, rec.size);
            break;
          case nl::StreamType::JointCommands:
            nl::decodeJointCommands(d, rec.size);
            break;
          case nl::StreamType::Imu:
            nl::decodeImu(d, rec.size);
            break;
          case nl::StreamType::Fsr:
            nl::decodeFsr(d, rec.size);
            break;
          case nl::StreamType::Sonar:
            nl::decodeSonar(d, rec.size);
            break;
          case nl::StreamType::Touch:
            nl::decodeTouch(d, rec.size);
            break;
          case nl::StreamType::Battery:
            nl::decodeBattery(d, rec.size);
            break;
          case nl::StreamType::Value:
            nl::decodeValue(d, rec.size);
            break;
        }
      } catch (const nl::LogError&) {
      }
    }
    (void)r.byTime();
  } catch (const nl::LogError&) {
  }
  return 0;
}
