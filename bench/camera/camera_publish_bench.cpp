// Per frame, from "the driver has delivered a frame" to "it is the newest value of Camera/Top/Image":
//   BM_Publish_Copy     (baseline) the MMAP path: FramePublisher::publish copies the driver's buffer into
//                       a free blackboard buffer (plus header, metadata keys and the event);
//   BM_Publish_InPlace  the USERPTR path: the driver wrote into a reserved blackboard buffer; the module
//                       reserves the next one (for the driver's queue), writes the 48-byte header and
//                       publishes (plus the same metadata keys and event).
// Arg: 0 QVGA (320x240, the robot's default), 1 VGA. The "driver" buffer is written once outside the
// timed loop in both cases (its cost is the driver's, the same for both paths).
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <cstring>
#include <string>
#include <vector>

#include "frame_blob.h"
#include "naokit/memory/memory.h"

namespace {

namespace M = naokit::modules;

std::unique_ptr<naokit::Memory> makeMemory(const char* tag) {
  naokit::Memory::Options o;
  o.instance = std::string("cambench-") + tag + "-" + std::to_string(::getpid());
  o.capacityBytes = 16u << 20;
  return naokit::Memory::create(o);
}

naovi::ImageView view(std::uint8_t* data, int w, int h) {
  naovi::ImageView v;
  v.data = data;
  v.width = w;
  v.height = h;
  v.stride = 2 * w;
  return v;
}

void BM_Publish_Copy(benchmark::State& st) {
  const int w = st.range(0) ? 640 : 320, h = st.range(0) ? 480 : 240;
  auto mem = makeMemory("copy");
  M::FramePublisher pub(*mem, naovi::CameraId::Top, "camera", M::kFrameBlobHeader + 2 * std::size_t(w * h), 8);
  std::vector<std::uint8_t> driver(2 * std::size_t(w * h), 0x5a);  // the driver's mmap'd buffer
  naovi::ImageView v = view(driver.data(), w, h);
  std::uint64_t i = 0;
  for (auto _ : st) {
    v.timestamp_us = static_cast<std::int64_t>(++i) * 33333;
    pub.publish(v, i, 0);
  }
  st.SetBytesProcessed(static_cast<std::int64_t>(st.iterations()) * 2 * w * h);
}
BENCHMARK(BM_Publish_Copy)->Arg(0)->Arg(1);

void BM_Publish_InPlace(benchmark::State& st) {
  const int w = st.range(0) ? 640 : 320, h = st.range(0) ? 480 : 240;
  auto mem = makeMemory("inplace");
  M::FramePublisher pub(*mem, naovi::CameraId::Top, "camera", M::inPlaceCapacity(2 * std::size_t(w), h), 8);
  // The frame the driver filled, then for each frame: reserve the replacement, publish the filled one.
  naokit::BinaryWriter::Reservation filled = pub.reserve();
  std::memset(filled.data + M::kInPlacePixelOffset, 0x5a, 2 * std::size_t(w * h));
  std::uint64_t i = 0;
  for (auto _ : st) {
    const naokit::BinaryWriter::Reservation next = pub.reserve();
    naovi::ImageView v = view(filled.data + M::kInPlacePixelOffset, w, h);
    v.timestamp_us = static_cast<std::int64_t>(++i) * 33333;
    pub.publishInPlace(filled.index, v, i, 0);
    filled = next;
  }
  pub.unreserve(filled.index);
  st.SetBytesProcessed(static_cast<std::int64_t>(st.iterations()) * 2 * w * h);
}
BENCHMARK(BM_Publish_InPlace)->Arg(0)->Arg(1);

}  // namespace

BENCHMARK_MAIN();
