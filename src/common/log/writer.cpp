#include "naokit/log/writer.h"

#include <fcntl.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>

#include "naokit/clock.h"
#include "naokit/log/bytes.h"
#include "naokit/log/compress.h"
#include "naokit/log/crc32.h"

namespace naokit::log {

LogWriter::LogWriter(const std::string& path, WriterOptions options) : path_(path), opt_(options) {
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) throw LogError(path + ": cannot create log: " + std::strerror(errno));
  std::vector<std::uint8_t> h(kFileMagic, kFileMagic + 8);
  putU16(h, kFormatVersion);
  putU16(h, 0);
  putU32(h, crc32(h.data(), h.size()));
  writeChunk(h);
  if (!error_.empty()) {
    ::close(fd_);
    throw LogError(error_);
  }
  lastSync_us_ = monotonicMicros();
  // All chunk buffers up front, pages touched: recording allocates nothing and takes no page faults.
  const std::size_t chunks = std::max<std::size_t>(2, opt_.maxQueuedBytes / std::max<std::size_t>(1, opt_.chunkBytes));
  const std::size_t capacity = opt_.chunkBytes + kChunkHeaderSize + 64 * 1024;
  for (std::size_t i = 0; i < chunks; ++i) {
    std::vector<std::uint8_t> b(capacity);
    b.clear();
    pool_.push_back(std::move(b));
  }
  if (opt_.background) thread_ = std::thread([this] { writerLoop(); });
}

LogWriter::~LogWriter() {
  try {
    close();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "naokit log writer: %s\n", e.what());
  }
}

std::uint16_t LogWriter::addStream(StreamType type, const std::string& name, std::uint8_t camera) {
  std::lock_guard<std::mutex> lock(appendMu_);
  if (closed_) throw LogError(path_ + ": writer is closed");
  for (std::size_t i = 0; i < streams_.size(); ++i) {
    if (streams_[i].name != name) continue;
    if (streams_[i].type != type || streams_[i].camera != camera)
      throw LogError(path_ + ": stream '" + name + "' already declared as " + toString(streams_[i].type));
    return static_cast<std::uint16_t>(i + 1);
  }
  if (streams_.size() >= 65535) throw LogError(path_ + ": too many streams");
  if (name.size() > 65535) throw LogError(path_ + ": stream name too long");
  streams_.push_back({type, name, camera});
  std::uint16_t id = static_cast<std::uint16_t>(streams_.size());
  if (!current_.empty()) {
    // The open chunk already lists the earlier streams: add this one.
    scratch_.clear();
    putU16(scratch_, id);
    putU8(scratch_, static_cast<std::uint8_t>(type));
    putU8(scratch_, camera);
    putU16(scratch_, static_cast<std::uint16_t>(name.size()));
    scratch_.insert(scratch_.end(), name.begin(), name.end());
    putU16(current_, kDefinitionStream);
    putU16(current_, 0);
    putU32(current_, static_cast<std::uint32_t>(scratch_.size()));
    putI64(current_, 0);
    current_.insert(current_.end(), scratch_.begin(), scratch_.end());
    ++currentRecords_;
  }
  return id;
}

bool LogWriter::beginChunkLocked() {
  {
    std::lock_guard<std::mutex> q(queueMu_);
    if (pool_.empty()) return false;  // every buffer waits for the disk: the caller drops
    current_ = std::move(pool_.back());
    pool_.pop_back();
  }
  current_.clear();
  current_.resize(kChunkHeaderSize);
  currentRecords_ = 0;
  currentSince_us_ = monotonicMicros();
  // Every chunk starts with the definitions of all streams so far, so a chunk is readable on its own
  // even when the chunk that first declared a stream is lost.
  for (std::size_t i = 0; i < streams_.size(); ++i) {
    const Stream& s = streams_[i];
    putU16(current_, kDefinitionStream);
    putU16(current_, 0);
    putU32(current_, static_cast<std::uint32_t>(6 + s.name.size()));
    putI64(current_, 0);
    putU16(current_, static_cast<std::uint16_t>(i + 1));
    putU8(current_, static_cast<std::uint8_t>(s.type));
    putU8(current_, s.camera);
    putU16(current_, static_cast<std::uint16_t>(s.name.size()));
    current_.insert(current_.end(), s.name.begin(), s.name.end());
    ++currentRecords_;
  }
  return true;
}

void LogWriter::sealLocked() {
  if (current_.empty()) return;
  std::uint8_t* h = current_.data();
  const std::uint32_t payload = static_cast<std::uint32_t>(current_.size() - kChunkHeaderSize);
  std::memcpy(h, kChunkMagic, 4);
  storeU32(h + 4, sequence_++);
  storeU32(h + 8, payload);
  storeU32(h + 12, currentRecords_);
  // The two CRCs are computed by whoever writes the chunk (finishChunk): off the caller's thread.
  queuedBytes_ += current_.size();
  {
    std::lock_guard<std::mutex> q(queueMu_);
    queue_.push_back(std::move(current_));
  }
  current_ = std::vector<std::uint8_t>();
  currentRecords_ = 0;
  if (opt_.background) {
    wake_.notify_one();
    return;
  }
  // Synchronous mode: write now, on the caller's thread.
  std::unique_lock<std::mutex> q(queueMu_);
  while (!queue_.empty()) {
    std::vector<std::uint8_t> c = std::move(queue_.front());
    queue_.pop_front();
    q.unlock();
    finishChunk(c);
    writeChunk(c);
    if (opt_.fsync == FsyncPolicy::EveryChunk) syncFile();
    queuedBytes_ -= c.size();
    c.clear();
    q.lock();
    ++stats_.chunks;
    pool_.push_back(std::move(c));
  }
}

bool LogWriter::append(std::uint16_t stream, StreamType want, std::int64_t t, const std::uint8_t* a, std::size_t na,
                       const std::uint8_t* b, std::size_t nb) {
  // Called with appendMu_ held.
  if (closed_) throw LogError(path_ + ": writer is closed");
  if (stream == 0 || stream > streams_.size()) throw LogError(path_ + ": no stream with id " + std::to_string(stream));
  if (streams_[stream - 1].type != want)
    throw LogError(path_ + ": stream '" + streams_[stream - 1].name + "' is " + toString(streams_[stream - 1].type) +
                   ", not " + toString(want));
  const std::size_t n = na + nb;
  if (n > kMaxChunkPayload / 2) throw LogError(path_ + ": record of " + std::to_string(n) + " bytes is too large");
  // A record that does not fit the open chunk's buffer goes into the next chunk.
  if (!current_.empty() && current_.size() + kRecordHeaderSize + n > current_.capacity()) sealLocked();
  if (current_.empty() && !beginChunkLocked()) {
    ++stats_.droppedRecords;
    return false;
  }
  putU16(current_, stream);
  putU16(current_, 0);
  putU32(current_, static_cast<std::uint32_t>(n));
  putI64(current_, t);
  current_.insert(current_.end(), a, a + na);
  if (nb) current_.insert(current_.end(), b, b + nb);
  ++currentRecords_;
  ++stats_.records;
  if (current_.size() - kChunkHeaderSize >= opt_.chunkBytes ||
      monotonicMicros() - currentSince_us_ >= opt_.maxChunkAge_us)
    sealLocked();
  return true;
}

bool LogWriter::writeFrame(std::uint16_t stream, const naovi::ImageView& im) {
  if (!im.data || im.width <= 0 || im.width % 2 || im.height <= 0 || im.stride < 2 * im.width || im.width > 65535 ||
      im.height > 65535)
    throw LogError(path_ + ": writeFrame: invalid image " + std::to_string(im.width) + "x" + std::to_string(im.height));
  std::lock_guard<std::mutex> lock(appendMu_);
  const std::size_t rowBytes = static_cast<std::size_t>(2 * im.width);
  const std::size_t raw = rowBytes * static_cast<std::size_t>(im.height);
  FrameHeader fh;
  fh.pixelFormat = static_cast<std::uint8_t>(im.format);
  fh.width = static_cast<std::uint16_t>(im.width);
  fh.height = static_cast<std::uint16_t>(im.height);
  fh.pixelAspect = im.pixelAspect;
  fh.rawBytes = static_cast<std::uint32_t>(raw);
  fh.codec = opt_.compressFrames ? FrameCodec::Delta : FrameCodec::Raw;
  scratch_.clear();
  encodeFrameHeader(scratch_, fh);
  const std::uint8_t* pixels = im.data;
  std::vector<std::uint8_t> packed;
  if (static_cast<std::size_t>(im.stride) != rowBytes) {
    packed.resize(raw);
    for (int v = 0; v < im.height; ++v) std::memcpy(&packed[v * rowBytes], im.row(v), rowBytes);
    pixels = packed.data();
  }
  if (opt_.compressFrames) {
    compressDelta(pixels, raw, scratch_);
    return append(stream, StreamType::Frame, im.timestamp_us, scratch_.data(), scratch_.size(), nullptr, 0);
  }
  return append(stream, StreamType::Frame, im.timestamp_us, scratch_.data(), scratch_.size(), pixels, raw);
}

#define NAOKIT_LOG_WRITE(RecordT, TYPE)                                                       \
  bool LogWriter::write(std::uint16_t stream, std::int64_t t, const RecordT& r) {             \
    std::lock_guard<std::mutex> lock(appendMu_);                                              \
    scratch_.clear();                                                                         \
    encode(scratch_, r);                                                                      \
    return append(stream, StreamType::TYPE, t, scratch_.data(), scratch_.size(), nullptr, 0); \
  }
NAOKIT_LOG_WRITE(JointSensorsRecord, JointSensors)
NAOKIT_LOG_WRITE(JointCommandsRecord, JointCommands)
NAOKIT_LOG_WRITE(ImuRecord, Imu)
NAOKIT_LOG_WRITE(FsrRecord, Fsr)
NAOKIT_LOG_WRITE(SonarRecord, Sonar)
NAOKIT_LOG_WRITE(TouchRecord, Touch)
NAOKIT_LOG_WRITE(BatteryRecord, Battery)
#undef NAOKIT_LOG_WRITE

bool LogWriter::write(std::uint16_t stream, std::int64_t t, const naokit::Value& v) {
  std::lock_guard<std::mutex> lock(appendMu_);
  scratch_.clear();
  naokit::encodeValue(v, scratch_);
  return append(stream, StreamType::Value, t, scratch_.data(), scratch_.size(), nullptr, 0);
}

bool LogWriter::writeEncoded(std::uint16_t stream, std::int64_t t, const std::uint8_t* data, std::size_t n) {
  std::lock_guard<std::mutex> lock(appendMu_);
  if (stream == 0 || stream > streams_.size()) throw LogError(path_ + ": no stream with id " + std::to_string(stream));
  return append(stream, streams_[stream - 1].type, t, data, n, nullptr, 0);
}

void LogWriter::finishChunk(std::vector<std::uint8_t>& c) {
  std::uint8_t* h = c.data();
  storeU32(h + 16, crc32(h + kChunkHeaderSize, c.size() - kChunkHeaderSize));
  storeU32(h + 20, crc32(h, 20));
}

void LogWriter::writeChunk(std::vector<std::uint8_t>& c) {
  std::size_t done = 0;
  while (done < c.size()) {
    ssize_t k = ::write(fd_, c.data() + done, c.size() - done);
    if (k < 0) {
      if (errno == EINTR) continue;
      std::lock_guard<std::mutex> lock(errorMu_);
      if (error_.empty()) error_ = path_ + ": write failed: " + std::strerror(errno);
      return;
    }
    done += static_cast<std::size_t>(k);
  }
  std::lock_guard<std::mutex> lock(errorMu_);
  stats_.bytesWritten += c.size();
}

void LogWriter::syncFile() {
  if (opt_.fsync == FsyncPolicy::Never) return;
  ::fdatasync(fd_);
  lastSync_us_ = monotonicMicros();
}

void LogWriter::writerLoop() {
  // Below the recording threads: a woken writer must not preempt the vision thread (Linux: per-thread
  // nice value; raising it needs no privileges).
  if (opt_.writerNice > 0) ::setpriority(PRIO_PROCESS, static_cast<id_t>(::syscall(SYS_gettid)), opt_.writerNice);
  std::unique_lock<std::mutex> lock(queueMu_);
  for (;;) {
    if (queue_.empty() && !stop_) {
      wake_.wait_for(lock, std::chrono::microseconds(opt_.maxChunkAge_us));
      if (queue_.empty() && !stop_) {
        // Seal an old open chunk (nobody has written for a while). try_lock: never wait for a
        // producer; lock order appendMu_ before queueMu_.
        lock.unlock();
        if (appendMu_.try_lock()) {
          if (!current_.empty() && monotonicMicros() - currentSince_us_ >= opt_.maxChunkAge_us) sealLocked();
          appendMu_.unlock();
        }
        lock.lock();
      }
    }
    if (queue_.empty()) {
      if (stop_) return;
      continue;
    }
    std::vector<std::uint8_t> c = std::move(queue_.front());
    queue_.pop_front();
    writing_ = true;
    lock.unlock();
    finishChunk(c);
    writeChunk(c);
    const bool sync = opt_.fsync == FsyncPolicy::EveryChunk ||
                      (opt_.fsync == FsyncPolicy::Periodic && monotonicMicros() - lastSync_us_ >= opt_.fsyncPeriod_us);
    if (sync) syncFile();
    queuedBytes_ -= c.size();
    c.clear();
    lock.lock();
    writing_ = false;
    ++stats_.chunks;
    pool_.push_back(std::move(c));
    done_.notify_all();
  }
}

void LogWriter::flush() {
  {
    std::lock_guard<std::mutex> a(appendMu_);
    sealLocked();
  }
  if (opt_.background) {
    std::unique_lock<std::mutex> q(queueMu_);
    done_.wait(q, [this] { return queue_.empty() && !writing_; });
  }
  if (fd_ >= 0) syncFile();
  std::lock_guard<std::mutex> el(errorMu_);
  if (!error_.empty()) throw LogError(error_);
}

void LogWriter::close() {
  {
    std::lock_guard<std::mutex> a(appendMu_);
    if (closed_) return;
  }
  std::string err;
  try {
    flush();
  } catch (const LogError& e) {
    err = e.what();
  }
  {
    std::lock_guard<std::mutex> a(appendMu_);
    closed_ = true;
  }
  {
    std::lock_guard<std::mutex> q(queueMu_);
    stop_ = true;
  }
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  if (!err.empty()) throw LogError(err);
}

WriterStats LogWriter::stats() const {
  std::lock_guard<std::mutex> a(appendMu_);
  std::lock_guard<std::mutex> q(queueMu_);
  std::lock_guard<std::mutex> el(errorMu_);
  return stats_;
}

}  // namespace naokit::log
