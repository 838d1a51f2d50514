// The blackboard's shared-memory segment, byte by byte (docs/memory.md has the same tables).
// Every field is a little-endian 32-bit word at a fixed offset, accessed as std::atomic<uint32_t>
// (lock-free on x86-64 and i386 alike), so that a 32-bit and a 64-bit process agree on the layout.
// 64-bit quantities (sequence numbers, timestamps) are pairs of words (low word first) written
// inside a seqlock or by the one writer of a buffer.
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>

// Word, the seqlock value storage (namespace sv), the entry's generation word (ent::kGeneration)
// and the payload copies: the part the typed handles inline into their callers.
#include "naokit/memory/detail/seqlock.h"

namespace naokit::memory_detail {

constexpr std::uint32_t kMagic = 0x424d4b4eu;  // bytes 'N' 'K' 'M' 'B'
constexpr std::uint32_t kLayoutVersion = 2;    // 2: page-aligned binary buffers, buffer reservations

// Segment header (offset 0, kHeaderBytes long). Offsets 0..23 are frozen for every layout version,
// so that any version can tell whether a segment's owner is alive.
namespace hdr {
constexpr std::uint32_t kMagicOff = 0;
constexpr std::uint32_t kVersion = 4;
constexpr std::uint32_t kState = 8;  // 0 being initialised, 1 ready
constexpr std::uint32_t kOwnerPid = 12;
constexpr std::uint32_t kOwnerStartLo = 16;  // owner's start time, clock ticks after boot
constexpr std::uint32_t kOwnerStartHi = 20;  //   (/proc/PID/stat field 22)
constexpr std::uint32_t kSegmentBytes = 24;
constexpr std::uint32_t kMaxKeys = 28;
constexpr std::uint32_t kTableSlots = 32;  // a power of two >= 2 x max keys
constexpr std::uint32_t kTableOff = 36;
constexpr std::uint32_t kEntryBytes = 40;
constexpr std::uint32_t kStorageOff = 44;
constexpr std::uint32_t kStorageCapacity = 48;
constexpr std::uint32_t kStorageUsed = 52;  // bump allocator, changed under the segment lock
constexpr std::uint32_t kLock = 56;         // segment lock: 0 free, else the holder's pid
constexpr std::uint32_t kKeysClaimed = 60;  // table entries in use (live or removed)
constexpr std::uint32_t kChanges = 64;      // +1 on every key definition or removal
constexpr std::uint32_t kInstanceLen = 68;
constexpr std::uint32_t kInstance = 72;  // kInstanceMax bytes, NUL padded
constexpr std::uint32_t kInstanceMax = 256;
}  // namespace hdr
constexpr std::uint32_t kHeaderBytes = 4096;

// One key table entry (kEntryBytes long).
namespace ent {
constexpr std::uint32_t kClaimed = 0;  // 0 empty, 1 the name below is set (never cleared)
constexpr std::uint32_t kMetaSeq = 4;  // seqlock over the fields 8..103
// kGeneration = 8 (detail/seqlock.h): +1 on each (re)definition and removal; handles compare
constexpr std::uint32_t kLive = 12;      // 1 live, 0 removed (or claimed but not yet defined)
constexpr std::uint32_t kType = 16;      // naokit::ValueType code
constexpr std::uint32_t kCapacity = 20;  // payload capacity in bytes
constexpr std::uint32_t kStorage = 24;   // byte offset of the value storage
constexpr std::uint32_t kBuffers = 28;   // binary: number of buffers; else 0 (seqlock value)
constexpr std::uint32_t kNameLen = 32;
constexpr std::uint32_t kWriterLen = 36;
constexpr std::uint32_t kWriter = 40;  // 64 bytes, as 16 words
constexpr std::uint32_t kWriterMax = 64;
constexpr std::uint32_t kName = 104;  // 128 bytes, NUL padded, immutable once claimed is 1
constexpr std::uint32_t kNameMax = 128;
}  // namespace ent
constexpr std::uint32_t kEntryBytes = 256;

// Seqlock value storage (every type but binary): namespace sv, in detail/seqlock.h.

// Binary value storage: a small header, then N buffers, each kBufHeader bytes of header followed by
// its data. Capacity < 4096: buffers of kBufHeader + capacity rounded up to 64 bytes. Capacity
// >= 4096: buffers of kBufHeader + capacity rounded up to 4096 bytes, and the storage placed so that
// every buffer's data starts on a 4096-byte boundary of the segment (kPagePhase).
namespace bv {
constexpr std::uint32_t kCurrent = 0;  // index of the newest buffer, kNone before the first write
constexpr std::uint32_t kCount = 4;
constexpr std::uint32_t kStride = 8;
constexpr std::uint32_t kWriteLock = 12;  // 0 free, else the writing process's pid
constexpr std::uint32_t kHeaderBytes = 64;
constexpr std::uint32_t kNone = 0xffffffffu;
// Per buffer:
constexpr std::uint32_t kReaders = 0;  // readers holding this buffer
constexpr std::uint32_t kWseq = 4;     // odd while the writer fills this buffer
constexpr std::uint32_t kSize = 8;
constexpr std::uint32_t kGen = 12;
constexpr std::uint32_t kSequenceLo = 16;
constexpr std::uint32_t kSequenceHi = 20;
constexpr std::uint32_t kTimeLo = 24;
constexpr std::uint32_t kTimeHi = 28;
constexpr std::uint32_t kReserved = 32;  // 0, or the pid of the writer that reserved this buffer
constexpr std::uint32_t kBufHeader = 64;
}  // namespace bv

constexpr std::uint32_t kAlign = 64;
constexpr std::uint32_t roundUp(std::uint32_t n, std::uint32_t a) { return (n + a - 1) / a * a; }

inline std::uint32_t smallStorageBytes(std::uint32_t capacity) {
  return roundUp(sv::kPayload + roundUp(capacity, 4), kAlign);
}
constexpr std::uint32_t kPage = 4096;
// Binary keys of at least this capacity get page-aligned buffers.
constexpr std::uint32_t kPageAlignedCapacity = kPage;
inline bool pageAligned(std::uint32_t capacity) { return capacity >= kPageAlignedCapacity; }
inline std::uint32_t binaryStride(std::uint32_t capacity) {
  return pageAligned(capacity) ? roundUp(bv::kBufHeader + capacity, kPage) : bv::kBufHeader + roundUp(capacity, kAlign);
}
// Where (modulo kPage) a page-aligned binary key's storage starts: its first buffer's data then
// starts on a page boundary, and so does every other (the stride is a multiple of kPage).
constexpr std::uint32_t kPagePhase = kPage - bv::kHeaderBytes - bv::kBufHeader;
inline std::uint32_t binaryStorageBytes(std::uint32_t capacity, std::uint32_t buffers) {
  return bv::kHeaderBytes + buffers * binaryStride(capacity);
}

// A process's view of one segment.
struct Mapping {
  std::uint8_t* base = nullptr;
  std::size_t bytes = 0;
  bool writable = false;
  std::string instance;

  Word& word(std::uint32_t off) const { return *reinterpret_cast<Word*>(base + off); }
  std::uint32_t get(std::uint32_t off) const { return word(off).load(std::memory_order_relaxed); }
  void set(std::uint32_t off, std::uint32_t v) const { word(off).store(v, std::memory_order_relaxed); }
  std::uint64_t get64(std::uint32_t off) const { return get(off) | static_cast<std::uint64_t>(get(off + 4)) << 32; }
  void set64(std::uint32_t off, std::uint64_t v) const {
    set(off, static_cast<std::uint32_t>(v));
    set(off + 4, static_cast<std::uint32_t>(v >> 32));
  }
};

// Byte copies to and from atomic words (relaxed): the key table's writer names. The same word
// accesses as the reference payload copies (every access is atomic, so a reader racing a writer is
// not a data race in the C++ model, and the seqlock discards torn copies).
inline void storeBytes(const Mapping& m, std::uint32_t off, const void* src, std::size_t n) {
  referenceCopyIn(m.base + off, src, n);
}
inline void loadBytes(const Mapping& m, std::uint32_t off, void* dst, std::size_t n) {
  referenceCopyOut(dst, m.base + off, n);
}

// The payload copies of seqlock values (payloadCopyIn / payloadCopyOut, and the reference
// versions made of relaxed atomic words): detail/seqlock.h.

}  // namespace naokit::memory_detail
