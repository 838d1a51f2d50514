// Camera frames on the blackboard, as the camera module (robot: V4L2; elsewhere: replay) and the player
// publish them and NaoVi and the recorder read them (docs/modules.md, "Camera frames on the blackboard").
//
// One binary key per camera, `Camera/Top/Image` and `Camera/Bottom/Image`: a 40-byte header then the
// packed YUV422 rows (stride = 2 x width), little endian, defined byte by byte:
//
//   offset size field
//     0     4  magic "NKFB"
//     4     2  u16 version = 1
//     6     1  u8 pixel format (naovi::PixelFormat: 0 YUYV, 1 UYVY)
//     7     1  u8 camera (naovi::CameraId: 0 top, 1 bottom)
//     8     2  u16 width (luma samples per row, even)
//    10     2  u16 height (rows)
//    12     4  f32 pixel aspect (height of a pixel over its width; 2 for the B-Human 2009 frames)
//    16     8  i64 capture timestamp in microseconds (the camera's, or the log's when replaying)
//    24     8  u64 sequence (the backend's frame counter: driver sequence, or the frame's index in a log)
//    32     4  u32 frames dropped by the backend before this one (drain to newest)
//    36     4  u32 pixel bytes that follow (2 x width x height)
//    40     .  pixels
//
// Version 2, the frame the V4L2 driver wrote in place (camera module, USERPTR streaming; docs/hardware.md):
// the same first 36 bytes with version = 2, then
//    36     4  u32 pixel bytes (stride x height)
//    40     4  u32 offset of the first pixel from the blob's start (4096: the pixels start on a page, where
//              the driver wrote them; the bytes between 48 and it are reserved, their content undefined)
//    44     4  u32 stride (bytes per row as the driver wrote them, >= 2 x width)
//
// parseFrameBlob reads both; readers use FrameBlob::image (data, stride) and need not care which.
// Because the header travels in the same buffer as the pixels, a reader always gets a consistent frame.
// The blackboard stamp of the key (Stamp::timestamp_us) is the frame's capture time too (the recorded
// time when replaying).
// Metadata keys are written too (for tools and for modules that only want to know the format):
// `Camera/<C>/Width`, `/Height` (int), `/PixelAspect` (float), `/Format` (string "YUYV"/"UYVY"),
// `/Frames` (int, frames published), `/Dropped` (int, frames not published: drained by the backend or
// dropped for want of a free buffer) and `/DroppedHeld` (int, of those, frames dropped because readers
// held every free buffer); then the event `Camera/NewFrame` is raised with the camera's name ("Top" or
// "Bottom") as its value.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "naokit/memory/memory.h"
#include "naovi/image.h"

namespace naokit::modules {

inline constexpr const char* kNewFrameEvent = "Camera/NewFrame";
inline constexpr std::size_t kFrameBlobHeader = 40;
inline constexpr std::size_t kFrameBlobHeaderV2 = 48;
inline constexpr std::size_t kInPlacePixelOffset = 4096;
// Default capacity of a frame key: a VGA frame.
inline constexpr std::size_t kDefaultFrameCapacity = kFrameBlobHeader + 640 * 480 * 2;

// "Top" / "Bottom"
const char* cameraName(naovi::CameraId c);
// Parses "top"/"bottom" (any case); throws std::invalid_argument naming `what`.
naovi::CameraId parseCamera(const std::string& s, const std::string& what);
// "Camera/Top/Image" and "Camera/Top/" + leaf.
std::string frameKey(naovi::CameraId c);
std::string cameraKey(naovi::CameraId c, const std::string& leaf);

struct FrameBlob {
  naovi::ImageView image;  // data points into the blob (valid while it is held)
  std::uint64_t sequence = 0;
  std::uint32_t dropped = 0;
};

// Writes the header for `img` into out[0..40).
void writeFrameHeader(std::uint8_t* out, const naovi::ImageView& img, std::uint64_t sequence, std::uint32_t dropped);
// Writes a version-2 header (pixels at out + pixelOffset, rows of img.stride bytes) into out[0..48); the
// bytes up to pixelOffset are left as they are (no per-frame cost but the 48 bytes).
void writeFrameHeaderV2(std::uint8_t* out, const naovi::ImageView& img, std::uint64_t sequence, std::uint32_t dropped,
                        std::uint32_t pixelOffset);
// Key capacity for in-place frames of `stride` x `height` bytes.
inline std::size_t inPlaceCapacity(std::size_t stride, std::size_t height) {
  return kInPlacePixelOffset + (stride * height + 4095) / 4096 * 4096;
}
// Parses a blob; false (and the reason in *why, naming the byte offset) when it is malformed.
bool parseFrameBlob(const std::uint8_t* p, std::size_t n, FrameBlob& out, std::string* why);

// Publishes the frames of one camera: declares the keys at construction (init time), then per frame
// either one copy of the rows straight into a free blackboard buffer (publish(): replay, V4L2 MMAP) or
// no copy at all (reserve() a buffer, let the driver write the pixels at data + kInPlacePixelOffset,
// publishInPlace()), the metadata keys (written only when they change, except the counters) and the
// event. Every key is stamped with the frame's capture time.
class FramePublisher {
 public:
  FramePublisher() = default;
  FramePublisher(Memory& memory, naovi::CameraId camera, const std::string& writer,
                 std::size_t capacityBytes = kDefaultFrameCapacity, unsigned buffers = Memory::kDefaultBinaryBuffers);
  // Throws std::invalid_argument when the frame does not fit the key's capacity (names key and sizes),
  // MemoryError when readers hold every buffer but the newest.
  void publish(const naovi::ImageView& img, std::uint64_t sequence, std::uint32_t dropped);

  // Zero copy. reserve() takes a buffer out of rotation (MemoryError when none is free); the pixels go
  // at data + kInPlacePixelOffset. publishInPlace() checks that img.data is exactly there (no copy is
  // ever made), writes the version-2 header in front of the pixels and publishes the buffer.
  BinaryWriter::Reservation reserve();
  void unreserve(std::uint32_t index);
  void publishInPlace(std::uint32_t index, const naovi::ImageView& img, std::uint64_t sequence, std::uint32_t dropped);
  // A frame the camera could not publish because readers held every free buffer; `drainedBefore` frames
  // the backend skipped before it. Counted in /Dropped and /DroppedHeld and in the next blob's drop count.
  void dropHeld(std::uint32_t drainedBefore, std::int64_t timestamp_us);

  std::uint64_t published() const { return frames_; }
  std::uint64_t droppedHeld() const { return heldDrops_; }
  unsigned bufferCount() const { return image_.bufferCount(); }
  std::size_t capacity() const { return image_.capacity(); }
  explicit operator bool() const { return memory_ != nullptr; }

 private:
  void after(const naovi::ImageView& img, std::uint32_t dropped);
  Memory* memory_ = nullptr;
  naovi::CameraId camera_ = naovi::CameraId::Top;
  BinaryWriter image_;
  Writer<std::int32_t> width_, height_, frames_out_, dropped_out_, held_out_;
  Writer<float> aspect_;
  Writer<std::string> format_;
  int lastW_ = -1, lastH_ = -1, lastFormat_ = -1;
  float lastAspect_ = -1;
  bool heldWritten_ = false;
  std::uint64_t frames_ = 0, droppedTotal_ = 0, heldDrops_ = 0;
  std::uint32_t pendingDropped_ = 0;
  std::uint8_t* reserved_[Memory::kMaxBinaryBuffers] = {};
  std::string eventValue_;
};

}  // namespace naokit::modules
