#include "frame_blob.h"

#include <cctype>
#include <cstring>
#include <stdexcept>

namespace naokit::modules {
namespace {

void put16(std::uint8_t* p, std::uint16_t v) {
  p[0] = static_cast<std::uint8_t>(v);
  p[1] = static_cast<std::uint8_t>(v >> 8);
}
void put32(std::uint8_t* p, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<std::uint8_t>(v >> (8 * i));
}
void put64(std::uint8_t* p, std::uint64_t v) {
  for (int i = 0; i < 8; ++i) p[i] = static_cast<std::uint8_t>(v >> (8 * i));
}
std::uint16_t get16(const std::uint8_t* p) { return static_cast<std::uint16_t>(p[0] | (p[1] << 8)); }
std::uint32_t get32(const std::uint8_t* p) {
  std::uint32_t v = 0;
  for (int i = 3; i >= 0; --i) v = (v << 8) | p[i];
  return v;
}
std::uint64_t get64(const std::uint8_t* p) {
  std::uint64_t v = 0;
  for (int i = 7; i >= 0; --i) v = (v << 8) | p[i];
  return v;
}

}  // namespace

const char* cameraName(naovi::CameraId c) { return c == naovi::CameraId::Top ? "Top" : "Bottom"; }

naovi::CameraId parseCamera(const std::string& s, const std::string& what) {
  std::string l;
  for (char ch : s) l += static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  if (l == "top") return naovi::CameraId::Top;
  if (l == "bottom") return naovi::CameraId::Bottom;
  throw std::invalid_argument(what + ": camera must be 'top' or 'bottom', got '" + s + "'");
}

std::string frameKey(naovi::CameraId c) { return cameraKey(c, "Image"); }
std::string cameraKey(naovi::CameraId c, const std::string& leaf) {
  return std::string("Camera/") + cameraName(c) + "/" + leaf;
}

void writeFrameHeader(std::uint8_t* out, const naovi::ImageView& img, std::uint64_t sequence, std::uint32_t dropped) {
  std::memcpy(out, "NKFB", 4);
  put16(out + 4, 1);
  out[6] = static_cast<std::uint8_t>(img.format);
  out[7] = static_cast<std::uint8_t>(img.camera);
  put16(out + 8, static_cast<std::uint16_t>(img.width));
  put16(out + 10, static_cast<std::uint16_t>(img.height));
  std::uint32_t aspect = 0;
  static_assert(sizeof(float) == 4, "IEEE binary32");
  std::memcpy(&aspect, &img.pixelAspect, 4);
  put32(out + 12, aspect);
  put64(out + 16, static_cast<std::uint64_t>(img.timestamp_us));
  put64(out + 24, sequence);
  put32(out + 32, dropped);
  put32(out + 36, static_cast<std::uint32_t>(2 * img.width * img.height));
}

void writeFrameHeaderV2(std::uint8_t* out, const naovi::ImageView& img, std::uint64_t sequence, std::uint32_t dropped,
                        std::uint32_t pixelOffset) {
  writeFrameHeader(out, img, sequence, dropped);
  put16(out + 4, 2);
  put32(out + 36, static_cast<std::uint32_t>(img.stride) * static_cast<std::uint32_t>(img.height));
  put32(out + 40, pixelOffset);
  put32(out + 44, static_cast<std::uint32_t>(img.stride));
}

bool parseFrameBlob(const std::uint8_t* p, std::size_t n, FrameBlob& out, std::string* why) {
  auto fail = [&](const std::string& w) {
    if (why) *why = w;
    return false;
  };
  if (n < kFrameBlobHeader)
    return fail("frame blob of " + std::to_string(n) + " bytes is shorter than its 40-byte header");
  if (std::memcmp(p, "NKFB", 4) != 0) return fail("frame blob: byte 0: bad magic (not NKFB)");
  const unsigned version = get16(p + 4);
  if (version != 1 && version != 2) return fail("frame blob: byte 4: unsupported version " + std::to_string(version));
  if (version == 2 && n < kFrameBlobHeaderV2)
    return fail("frame blob: version 2 blob of " + std::to_string(n) + " bytes is shorter than its 48-byte header");
  if (p[6] > 1) return fail("frame blob: byte 6: unknown pixel format " + std::to_string(p[6]));
  if (p[7] > 1) return fail("frame blob: byte 7: unknown camera " + std::to_string(p[7]));
  const int w = get16(p + 8), h = get16(p + 10);
  if (w <= 0 || h <= 0 || (w & 1))
    return fail("frame blob: byte 8: bad size " + std::to_string(w) + "x" + std::to_string(h));
  const std::uint32_t bytes = get32(p + 36);
  std::size_t offset = kFrameBlobHeader;
  std::uint32_t stride = static_cast<std::uint32_t>(2 * w);
  if (version == 2) {
    offset = get32(p + 40);
    stride = get32(p + 44);
    if (offset < kFrameBlobHeaderV2 || offset > n)
      return fail("frame blob: byte 40: pixel offset " + std::to_string(offset) + " outside the blob of " +
                  std::to_string(n) + " bytes");
    if (stride < static_cast<std::uint32_t>(2 * w))
      return fail("frame blob: byte 44: stride " + std::to_string(stride) + " is less than a row of " +
                  std::to_string(2 * w) + " bytes");
  }
  if (static_cast<std::uint64_t>(bytes) != static_cast<std::uint64_t>(stride) * static_cast<std::uint64_t>(h) ||
      n - offset < bytes)
    return fail("frame blob: byte 36: pixel byte count " + std::to_string(bytes) + " does not match " +
                std::to_string(w) + "x" + std::to_string(h) + " (stride " + std::to_string(stride) + ") in a blob of " +
                std::to_string(n) + " bytes");
  naovi::ImageView v;
  v.data = p + offset;
  v.width = w;
  v.height = h;
  v.stride = static_cast<int>(stride);
  v.format = static_cast<naovi::PixelFormat>(p[6]);
  v.camera = static_cast<naovi::CameraId>(p[7]);
  const std::uint32_t a = get32(p + 12);
  std::memcpy(&v.pixelAspect, &a, 4);
  v.timestamp_us = static_cast<std::int64_t>(get64(p + 16));
  out.image = v;
  out.sequence = get64(p + 24);
  out.dropped = get32(p + 32);
  return true;
}

FramePublisher::FramePublisher(Memory& memory, naovi::CameraId camera, const std::string& writer,
                               std::size_t capacityBytes, unsigned buffers)
    : memory_(&memory), camera_(camera) {
  image_ = memory.binaryWriter(frameKey(camera), capacityBytes, writer, buffers);
  width_ = memory.writer<std::int32_t>(cameraKey(camera, "Width"), writer);
  height_ = memory.writer<std::int32_t>(cameraKey(camera, "Height"), writer);
  frames_out_ = memory.writer<std::int32_t>(cameraKey(camera, "Frames"), writer);
  dropped_out_ = memory.writer<std::int32_t>(cameraKey(camera, "Dropped"), writer);
  held_out_ = memory.writer<std::int32_t>(cameraKey(camera, "DroppedHeld"), writer);
  aspect_ = memory.writer<float>(cameraKey(camera, "PixelAspect"), writer);
  format_ = memory.writer<std::string>(cameraKey(camera, "Format"), writer);
  memory.declareEvent(kNewFrameEvent);
  eventValue_ = cameraName(camera);
}

void FramePublisher::publish(const naovi::ImageView& img, std::uint64_t sequence, std::uint32_t dropped) {
  if (!memory_) throw std::logic_error("FramePublisher used before construction");
  const std::size_t rowBytes = static_cast<std::size_t>(2 * img.width);
  const std::size_t need = kFrameBlobHeader + rowBytes * static_cast<std::size_t>(img.height);
  if (!img.valid()) throw std::invalid_argument(image_.key() + ": invalid image view");
  if (need > image_.capacity())
    throw std::invalid_argument(image_.key() + ": a " + std::to_string(img.width) + "x" + std::to_string(img.height) +
                                " frame needs " + std::to_string(need) + " bytes, the key holds " +
                                std::to_string(image_.capacity()) + " (raise max_width/max_height)");
  naovi::ImageView tagged = img;
  tagged.camera = camera_;
  const std::uint32_t allDropped = dropped + pendingDropped_;
  const BinaryWriter::Reservation r = image_.reserve();
  std::uint8_t* out = r.data;
  writeFrameHeader(out, tagged, sequence, allDropped);
  if (img.stride == static_cast<int>(rowBytes)) {
    std::memcpy(out + kFrameBlobHeader, img.data, rowBytes * static_cast<std::size_t>(img.height));
  } else {
    for (int v = 0; v < img.height; ++v)
      std::memcpy(out + kFrameBlobHeader + rowBytes * static_cast<std::size_t>(v), img.row(v), rowBytes);
  }
  image_.publish(r.index, need, img.timestamp_us);
  after(img, allDropped);
}

BinaryWriter::Reservation FramePublisher::reserve() {
  if (!memory_) throw std::logic_error("FramePublisher used before construction");
  BinaryWriter::Reservation r = image_.reserve();
  if (r.index < Memory::kMaxBinaryBuffers) reserved_[r.index] = r.data;
  return r;
}

void FramePublisher::unreserve(std::uint32_t index) {
  image_.unreserve(index);
  if (index < Memory::kMaxBinaryBuffers) reserved_[index] = nullptr;
}

void FramePublisher::publishInPlace(std::uint32_t index, const naovi::ImageView& img, std::uint64_t sequence,
                                    std::uint32_t dropped) {
  if (!memory_) throw std::logic_error("FramePublisher used before construction");
  if (index >= Memory::kMaxBinaryBuffers || !reserved_[index])
    throw std::invalid_argument(image_.key() + ": publishInPlace of buffer " + std::to_string(index) +
                                ", which was not reserved");
  std::uint8_t* base = reserved_[index];
  if (!img.valid() || img.data != base + kInPlacePixelOffset)
    throw std::invalid_argument(image_.key() + ": publishInPlace of a frame that is not at byte " +
                                std::to_string(kInPlacePixelOffset) + " of reserved buffer " + std::to_string(index));
  const std::size_t need =
      kInPlacePixelOffset + static_cast<std::size_t>(img.stride) * static_cast<std::size_t>(img.height);
  if (need > image_.capacity())
    throw std::invalid_argument(image_.key() + ": a frame of " + std::to_string(need) + " bytes in a key of " +
                                std::to_string(image_.capacity()));
  naovi::ImageView tagged = img;
  tagged.camera = camera_;
  const std::uint32_t allDropped = dropped + pendingDropped_;
  writeFrameHeaderV2(base, tagged, sequence, allDropped, static_cast<std::uint32_t>(kInPlacePixelOffset));
  image_.publish(index, need, img.timestamp_us);
  reserved_[index] = nullptr;
  after(img, allDropped);
}

void FramePublisher::dropHeld(std::uint32_t drainedBefore, std::int64_t timestamp_us) {
  ++heldDrops_;
  pendingDropped_ += drainedBefore + 1;
  droppedTotal_ += drainedBefore + 1;
  held_out_.write(static_cast<std::int32_t>(heldDrops_), timestamp_us);
  dropped_out_.write(static_cast<std::int32_t>(droppedTotal_), timestamp_us);
}

void FramePublisher::after(const naovi::ImageView& img, std::uint32_t dropped) {
  const std::int64_t t = img.timestamp_us;
  ++frames_;
  droppedTotal_ += dropped - pendingDropped_;  // the pending ones were counted when they were dropped
  pendingDropped_ = 0;
  if (img.width != lastW_) width_.write(lastW_ = img.width, t);
  if (img.height != lastH_) height_.write(lastH_ = img.height, t);
  if (img.pixelAspect != lastAspect_) aspect_.write(lastAspect_ = img.pixelAspect, t);
  if (static_cast<int>(img.format) != lastFormat_) {
    lastFormat_ = static_cast<int>(img.format);
    format_.write(naovi::toString(img.format), t);
  }
  if (!heldWritten_) {
    held_out_.write(static_cast<std::int32_t>(heldDrops_), t);
    heldWritten_ = true;
  }
  frames_out_.write(static_cast<std::int32_t>(frames_), t);
  dropped_out_.write(static_cast<std::int32_t>(droppedTotal_), t);
  memory_->raiseEvent(kNewFrameEvent, Value(eventValue_));
}

}  // namespace naokit::modules
