// LogWriter: appends time-stamped records to a naokit log (docs/log-format.md).
//
// Records are gathered into chunks in memory; a chunk is sealed (length and CRC-32 written into its
// header) when it reaches `chunkBytes`, when it is older than `maxChunkAge_us`, or on flush(), and is
// then written by a background thread: the caller never waits for the disk. A robot switched off
// mid-write loses at most the chunk being written plus the records not yet sealed (at most
// maxChunkAge_us worth); every earlier chunk is recovered by the reader.
//
// Fsync policy: FsyncPolicy::Periodic (default) calls fdatasync() on the writer thread at most every
// fsyncPeriod_us (1 s), so what the kernel holds is also bounded; EveryChunk syncs after each chunk;
// Never leaves it to the kernel (tests, tools). close() always syncs unless the policy is Never.
//
// Never blocking: the chunk buffers are allocated when the writer is created (maxQueuedBytes); when
// all of them wait for the disk (a slow or full medium), new records are dropped and counted
// (stats().droppedRecords) instead of blocking or allocating. A record call takes one mutex shared only
// with other recording threads and copies the record's bytes; the CRCs, write() and fdatasync() run on
// the writer thread, which runs at a lower priority (writerNice). With compression on, frames are also
// compressed in the caller's thread (leave it off on the robot's vision thread).
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "naokit/log/format.h"
#include "naovi/image.h"

namespace naokit::log {

enum class FsyncPolicy : std::uint8_t { Never, Periodic, EveryChunk };

struct WriterOptions {
  std::size_t chunkBytes = 1u << 20;
  std::int64_t maxChunkAge_us = 200000;
  FsyncPolicy fsync = FsyncPolicy::Periodic;
  std::int64_t fsyncPeriod_us = 1000000;
  // Memory for chunks waiting for the disk, allocated (and touched) when the writer is created:
  // max(2, maxQueuedBytes / chunkBytes) buffers of chunkBytes + 88 KiB.
  std::size_t maxQueuedBytes = 8u << 20;
  bool compressFrames = false;  // FrameCodec::Delta instead of Raw
  // false: chunks are written in the calling thread when sealed (tools converting files).
  bool background = true;
  // Nice value of the writer thread (0: unchanged); it should not preempt the threads it records.
  int writerNice = 10;
};

struct WriterStats {
  std::uint64_t records = 0;         // accepted data records
  std::uint64_t droppedRecords = 0;  // refused because the queue was full
  std::uint64_t chunks = 0;          // chunks written to the file
  std::uint64_t bytesWritten = 0;    // file size so far
};

class LogWriter {
 public:
  // Creates (or truncates) `path` and writes the file header. Throws LogError naming the file.
  explicit LogWriter(const std::string& path, WriterOptions options = {});
  ~LogWriter();  // close(); errors are printed to stderr
  LogWriter(const LogWriter&) = delete;
  LogWriter& operator=(const LogWriter&) = delete;

  // Declares a stream and returns its id (1, 2, ...). Declaring an existing name again with the same
  // type returns the same id; with another type it throws LogError.
  std::uint16_t addStream(StreamType type, const std::string& name, std::uint8_t camera = 0);

  // Each returns false when the record was dropped (queue full); throws LogError for a stream id of
  // the wrong type or a closed writer.
  bool writeFrame(std::uint16_t stream, const naovi::ImageView& image);  // time: image.timestamp_us
  bool write(std::uint16_t stream, std::int64_t timestamp_us, const JointSensorsRecord& r);
  bool write(std::uint16_t stream, std::int64_t timestamp_us, const JointCommandsRecord& r);
  bool write(std::uint16_t stream, std::int64_t timestamp_us, const ImuRecord& r);
  bool write(std::uint16_t stream, std::int64_t timestamp_us, const FsrRecord& r);
  bool write(std::uint16_t stream, std::int64_t timestamp_us, const SonarRecord& r);
  bool write(std::uint16_t stream, std::int64_t timestamp_us, const TouchRecord& r);
  bool write(std::uint16_t stream, std::int64_t timestamp_us, const BatteryRecord& r);
  bool write(std::uint16_t stream, std::int64_t timestamp_us, const naokit::Value& v);
  // A record's data already encoded (copying records between logs: `naokit log cut`).
  bool writeEncoded(std::uint16_t stream, std::int64_t timestamp_us, const std::uint8_t* data, std::size_t n);

  // Seals the open chunk and waits until everything accepted so far is in the file (and synced
  // unless FsyncPolicy::Never). Throws LogError if writing failed.
  void flush();
  // flush(), stops the thread, closes the file. Further writes throw. Idempotent.
  void close();

  WriterStats stats() const;
  const std::string& path() const { return path_; }

 private:
  struct Stream {
    StreamType type;
    std::string name;
    std::uint8_t camera;
  };
  bool append(std::uint16_t stream, StreamType want, std::int64_t t, const std::uint8_t* a, std::size_t na,
              const std::uint8_t* b, std::size_t nb);
  bool beginChunkLocked();
  void sealLocked();
  void writerLoop();
  void finishChunk(std::vector<std::uint8_t>& c);
  void writeChunk(std::vector<std::uint8_t>& c);
  void syncFile();

  std::string path_;
  WriterOptions opt_;
  int fd_ = -1;
  // Lock order: appendMu_, then queueMu_, then errorMu_. The caller's record path takes appendMu_
  // (shared only with other producers and the rare age seal) and queueMu_ once per sealed chunk; the
  // writer thread takes queueMu_ only between writes, so a descheduled writer never stalls a record.
  mutable std::mutex appendMu_;          // streams_, current_*, scratch_, sequence_, closed_, record counts
  mutable std::mutex queueMu_;           // queue_, pool_, writing_, stop_, chunk count
  mutable std::mutex errorMu_;           // error_, bytesWritten
  std::condition_variable wake_, done_;  // with queueMu_
  std::vector<Stream> streams_;          // index = id - 1
  std::vector<std::uint8_t> current_;
  std::uint32_t currentRecords_ = 0;
  std::int64_t currentSince_us_ = 0;
  std::deque<std::vector<std::uint8_t>> queue_;
  std::vector<std::vector<std::uint8_t>> pool_;
  std::atomic<std::size_t> queuedBytes_{0};
  bool writing_ = false;
  std::uint32_t sequence_ = 0;
  WriterStats stats_;
  std::string error_;
  bool stop_ = false, closed_ = false;
  std::int64_t lastSync_us_ = 0;       // writer thread (or the caller in synchronous mode)
  std::vector<std::uint8_t> scratch_;  // encoding buffer (under appendMu_)
  std::thread thread_;
};

}  // namespace naokit::log
