// LogReader: reads a naokit log, whole or damaged. Opening scans every chunk, checks its header and
// payload CRC-32s, and indexes the records; a damaged or cut region is reported in damage() (file
// name, byte offset, what was wrong, bytes skipped) and the scan resynchronises on the next intact
// chunk, so everything outside the damaged chunks is still delivered.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "naokit/log/format.h"

namespace naokit::log {

struct StreamInfo {
  std::uint16_t id = 0;
  StreamType type = StreamType::Value;
  std::string name;
  std::uint8_t camera = 0;  // frames: naovi::CameraId
  std::uint64_t count = 0;  // records
  std::uint64_t bytes = 0;  // data bytes
  std::int64_t first_us = 0, last_us = 0;
};

struct Damage {
  std::uint64_t offset = 0;   // byte offset in the file where the damage starts
  std::uint64_t skipped = 0;  // bytes not read (up to the next intact chunk or the end)
  std::string what;
  std::string message;  // "FILE: byte OFFSET: WHAT (N bytes skipped)"
};

struct Record {
  std::uint16_t stream = 0;
  std::int64_t timestamp_us = 0;
  std::uint64_t offset = 0;  // of the record's data in the file
  std::uint32_t size = 0;
  std::uint32_t chunk = 0;  // index of the chunk among the intact ones
};

class LogReader {
 public:
  // Maps the file. Throws LogError (naming the file) when it cannot be read or is not a naokit log
  // (bad magic, unsupported version, header shorter than 16 bytes). Damage after the header is not an
  // error: see damage().
  static LogReader open(const std::string& path);
  // Reads an in-memory copy (fuzzing, tests); `name` stands for the file in messages.
  static LogReader fromBytes(std::vector<std::uint8_t> bytes, const std::string& name = "<memory>");

  LogReader(LogReader&&) noexcept;
  LogReader& operator=(LogReader&&) noexcept;
  ~LogReader();

  const std::string& name() const { return name_; }
  std::uint64_t fileSize() const { return size_; }
  std::size_t chunkCount() const { return chunks_; }
  const std::vector<StreamInfo>& streams() const { return streams_; }
  const StreamInfo* stream(std::uint16_t id) const;
  const StreamInfo* findStream(const std::string& name) const;
  // Data records (not stream definitions) in file order.
  const std::vector<Record>& records() const { return records_; }
  // Indices into records() ordered by timestamp (ties keep file order).
  std::vector<std::size_t> byTime() const;
  const std::vector<Damage>& damage() const { return damage_; }
  std::int64_t first_us() const;
  std::int64_t last_us() const;

  const std::uint8_t* data(const Record& r) const { return base_ + r.offset; }

 private:
  LogReader() = default;
  void scan();
  bool chunkAt(std::uint64_t off, std::string& why) const;
  void parseChunk(std::uint64_t off);
  void addDamage(std::uint64_t off, std::uint64_t skipped, const std::string& what);

  std::string name_;
  std::vector<std::uint8_t> owned_;
  void* map_ = nullptr;
  std::uint64_t size_ = 0;
  const std::uint8_t* base_ = nullptr;
  std::size_t chunks_ = 0;
  std::vector<StreamInfo> streams_;
  std::vector<int> streamIndex_;  // id -> index in streams_, -1 none
  std::vector<Record> records_;
  std::vector<Damage> damage_;
};

}  // namespace naokit::log
