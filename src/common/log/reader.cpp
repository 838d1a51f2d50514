#include "naokit/log/reader.h"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

#include "naokit/log/bytes.h"
#include "naokit/log/crc32.h"

namespace naokit::log {

LogReader LogReader::open(const std::string& path) {
  LogReader r;
  r.name_ = path;
  int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw LogError(path + ": cannot open: " + std::strerror(errno));
  struct stat st {};
  if (::fstat(fd, &st) != 0) {
    int e = errno;
    ::close(fd);
    throw LogError(path + ": cannot stat: " + std::strerror(e));
  }
  r.size_ = static_cast<std::uint64_t>(st.st_size);
  if (r.size_ > 0) {
    void* m = ::mmap(nullptr, static_cast<std::size_t>(r.size_), PROT_READ, MAP_PRIVATE, fd, 0);
    if (m == MAP_FAILED) {
      int e = errno;
      ::close(fd);
      throw LogError(path + ": cannot map: " + std::strerror(e));
    }
    r.map_ = m;
    r.base_ = static_cast<const std::uint8_t*>(m);
  }
  ::close(fd);
  r.scan();
  return r;
}

LogReader LogReader::fromBytes(std::vector<std::uint8_t> bytes, const std::string& name) {
  LogReader r;
  r.name_ = name;
  r.owned_ = std::move(bytes);
  r.size_ = r.owned_.size();
  r.base_ = r.owned_.data();
  r.scan();
  return r;
}

LogReader::LogReader(LogReader&& o) noexcept { *this = std::move(o); }
LogReader& LogReader::operator=(LogReader&& o) noexcept {
  if (this == &o) return *this;
  if (map_) ::munmap(map_, static_cast<std::size_t>(size_));
  name_ = std::move(o.name_);
  const bool ownedData = o.map_ == nullptr;
  owned_ = std::move(o.owned_);  // moving a vector keeps its buffer
  map_ = o.map_;
  size_ = o.size_;
  base_ = ownedData ? owned_.data() : o.base_;
  chunks_ = o.chunks_;
  streams_ = std::move(o.streams_);
  streamIndex_ = std::move(o.streamIndex_);
  records_ = std::move(o.records_);
  damage_ = std::move(o.damage_);
  o.map_ = nullptr;
  o.base_ = nullptr;
  o.size_ = 0;
  return *this;
}
LogReader::~LogReader() {
  if (map_) ::munmap(map_, static_cast<std::size_t>(size_));
}

const StreamInfo* LogReader::stream(std::uint16_t id) const {
  if (id >= streamIndex_.size() || streamIndex_[id] < 0) return nullptr;
  return &streams_[static_cast<std::size_t>(streamIndex_[id])];
}
const StreamInfo* LogReader::findStream(const std::string& name) const {
  for (const auto& s : streams_)
    if (s.name == name) return &s;
  return nullptr;
}

std::vector<std::size_t> LogReader::byTime() const {
  std::vector<std::size_t> idx(records_.size());
  for (std::size_t i = 0; i < idx.size(); ++i) idx[i] = i;
  std::stable_sort(idx.begin(), idx.end(), [this](std::size_t a, std::size_t b) {
    return records_[a].timestamp_us < records_[b].timestamp_us;
  });
  return idx;
}
std::int64_t LogReader::first_us() const {
  bool any = false;
  std::int64_t t = 0;
  for (const auto& s : streams_)
    if (s.count && (!any || s.first_us < t)) t = s.first_us, any = true;
  return t;
}
std::int64_t LogReader::last_us() const {
  bool any = false;
  std::int64_t t = 0;
  for (const auto& s : streams_)
    if (s.count && (!any || s.last_us > t)) t = s.last_us, any = true;
  return t;
}

void LogReader::addDamage(std::uint64_t off, std::uint64_t skipped, const std::string& what) {
  Damage d;
  d.offset = off;
  d.skipped = skipped;
  d.what = what;
  d.message =
      name_ + ": byte " + std::to_string(off) + ": " + what + " (" + std::to_string(skipped) + " bytes skipped)";
  damage_.push_back(std::move(d));
}

// True when a complete, intact chunk starts at `off`; otherwise `why` says what is wrong.
bool LogReader::chunkAt(std::uint64_t off, std::string& why) const {
  const std::uint64_t left = size_ - off;
  if (left < kChunkHeaderSize) {
    why = "cut chunk header (" + std::to_string(left) + " of " + std::to_string(kChunkHeaderSize) + " bytes)";
    return false;
  }
  const std::uint8_t* h = base_ + off;
  if (std::memcmp(h, kChunkMagic, 4) != 0) {
    why = "no chunk magic";
    return false;
  }
  if (crc32(h, 20) != loadU32(h + 20)) {
    why = "chunk header checksum mismatch";
    return false;
  }
  const std::uint32_t len = loadU32(h + 8);
  if (len > kMaxChunkPayload) {
    why = "chunk length " + std::to_string(len) + " too large";
    return false;
  }
  if (len > left - kChunkHeaderSize) {
    why = "cut chunk (payload " + std::to_string(len) + " bytes, " + std::to_string(left - kChunkHeaderSize) +
          " present)";
    return false;
  }
  if (crc32(h + kChunkHeaderSize, len) != loadU32(h + 16)) {
    why = "chunk payload checksum mismatch";
    return false;
  }
  return true;
}

void LogReader::scan() {
  if (size_ < kFileHeaderSize)
    throw LogError(name_ + ": not a naokit log: " + std::to_string(size_) + " bytes, shorter than the 16-byte header");
  if (std::memcmp(base_, kFileMagic, 8) != 0) throw LogError(name_ + ": not a naokit log: bad magic at byte 0");
  if (crc32(base_, 12) != loadU32(base_ + 12)) throw LogError(name_ + ": file header checksum mismatch at byte 12");
  const std::uint16_t version = loadU16(base_ + 8);
  if (version != kFormatVersion)
    throw LogError(name_ + ": unsupported log format version " + std::to_string(version) + " at byte 8");
  streamIndex_.assign(1, -1);
  std::uint64_t off = kFileHeaderSize;
  while (off < size_) {
    std::string why;
    if (chunkAt(off, why)) {
      parseChunk(off);
      off += kChunkHeaderSize + loadU32(base_ + off + 8);
      continue;
    }
    // Resynchronise: the next offset where an intact chunk starts.
    std::uint64_t next = off + 1;
    for (; next + kChunkHeaderSize <= size_; ++next) {
      const std::uint8_t* p = static_cast<const std::uint8_t*>(
          std::memchr(base_ + next, kChunkMagic[0], static_cast<std::size_t>(size_ - next)));
      if (!p) {
        next = size_;
        break;
      }
      next = static_cast<std::uint64_t>(p - base_);
      std::string ignored;
      if (next + kChunkHeaderSize <= size_ && chunkAt(next, ignored)) break;
    }
    if (next + kChunkHeaderSize > size_) next = size_;
    addDamage(off, next - off, next == size_ ? why + ", to the end of the file" : why);
    off = next;
  }
}

void LogReader::parseChunk(std::uint64_t off) {
  const std::uint32_t len = loadU32(base_ + off + 8);
  const std::uint32_t count = loadU32(base_ + off + 12);
  const std::uint64_t start = off + kChunkHeaderSize, end = start + len;
  const std::uint32_t chunkIndex = static_cast<std::uint32_t>(chunks_++);
  std::uint64_t p = start;
  std::uint32_t n = 0;
  while (p < end) {
    if (end - p < kRecordHeaderSize) {
      addDamage(p, end - p, "record header cut at the end of an intact chunk (writer bug)");
      break;
    }
    const std::uint8_t* h = base_ + p;
    Record r;
    r.stream = loadU16(h);
    r.size = loadU32(h + 4);
    r.timestamp_us = static_cast<std::int64_t>(loadU64(h + 8));
    r.offset = p + kRecordHeaderSize;
    r.chunk = chunkIndex;
    if (r.size > end - r.offset) {
      addDamage(p, end - p, "record length " + std::to_string(r.size) + " runs past its chunk");
      break;
    }
    p = r.offset + r.size;
    ++n;
    if (r.stream == kDefinitionStream) {
      const std::uint8_t* d = base_ + r.offset;
      if (r.size < 6 || loadU16(d + 4) != r.size - 6u || loadU16(d) == 0 || !validStreamType(d[2])) {
        addDamage(r.offset, r.size, "malformed stream definition");
        continue;
      }
      const std::uint16_t id = loadU16(d);
      StreamInfo s;
      s.id = id;
      s.type = static_cast<StreamType>(d[2]);
      s.camera = d[3];
      s.name.assign(reinterpret_cast<const char*>(d + 6), r.size - 6u);
      if (const StreamInfo* old = stream(id)) {
        if (old->type != s.type || old->name != s.name || old->camera != s.camera)
          addDamage(r.offset, r.size,
                    "stream " + std::to_string(id) + " redefined ('" + old->name + "' became '" + s.name + "')");
        continue;
      }
      if (streamIndex_.size() <= id) streamIndex_.resize(std::size_t{id} + 1, -1);
      streamIndex_[id] = static_cast<int>(streams_.size());
      streams_.push_back(std::move(s));
      continue;
    }
    if (r.stream >= streamIndex_.size() || streamIndex_[r.stream] < 0) {
      addDamage(p - r.size - kRecordHeaderSize, kRecordHeaderSize + r.size,
                "record of undeclared stream " + std::to_string(r.stream));
      continue;
    }
    StreamInfo& s = streams_[static_cast<std::size_t>(streamIndex_[r.stream])];
    if (s.count == 0 || r.timestamp_us < s.first_us) s.first_us = r.timestamp_us;
    if (s.count == 0 || r.timestamp_us > s.last_us) s.last_us = r.timestamp_us;
    ++s.count;
    s.bytes += r.size;
    records_.push_back(r);
  }
  if (n != count)
    addDamage(off + 12, 0, "chunk says " + std::to_string(count) + " records, holds " + std::to_string(n));
}

}  // namespace naokit::log
