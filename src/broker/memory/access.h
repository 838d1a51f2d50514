// The blackboard's lock-free protocols, shared by the by-name API (memory.cpp) and the typed
// handles (handles.cpp). See docs/memory.md, "Concurrency", for why each step is there.
#pragma once

#include <sched.h>

#include <string>
#include <vector>

#include "broker/memory/layout.h"
#include "naokit/clock.h"
#include "naokit/memory/memory.h"

namespace naokit::memory_detail {

inline void cpuRelax() {
#if defined(__i386__) || defined(__x86_64__)
  asm volatile("rep; nop" ::: "memory");  // PAUSE; a plain NOP on CPUs that predate it (the Geode)
#endif
}

// Waiting for another process or thread to finish a short critical section (a seqlock write, a
// buffer switch, a table change): spin briefly, then yield; if it lasts longer than kStuckMicros
// the other side has most likely died in the middle of it, and the wait ends with a MemoryError.
constexpr std::int64_t kStuckMicros = 2000000;

class Backoff {
 public:
  Backoff(const char* what, const std::string& key) : what_(what), key_(key) {}
  void pause() {
    if (++n_ < 64) {
      cpuRelax();
      return;
    }
    slow();
  }

 private:
  void slow() {
    sched_yield();
    if ((n_ & 63) != 0) return;
    std::int64_t now = monotonicMicros();
    if (!start_) {
      start_ = now;
    } else if (now - start_ > kStuckMicros) {
      throw MemoryError("key '" + key_ + "': " + what_ + " has been in progress for more than " +
                        std::to_string(kStuckMicros / 1000000) + " s (did a process die in the middle of it?)");
    }
  }
  const char* what_;
  const std::string& key_;
  unsigned n_ = 0;
  std::int64_t start_ = 0;
};

// ---- Seqlock values -------------------------------------------------------------------------
// One writer per key: the key's writer is named when it is declared or claimed, and a second,
// differently named writer is refused then (KeyError), so a write needs no read-modify-write. The
// writer turns the seqlock word odd with a plain store, a release fence, the stores of the header
// words and the payload, then the word even again with a release store. One writer means one
// thread writing at a time: two threads writing one key at once under the same writer name are
// not protected against each other (a write that finds a write in progress waits for it, which
// catches most such overlaps, but not all). See docs/memory.md, "Concurrency".

// The writer's and the reader's steps (writeSeqlock, tryReadSeqlock) are in
// naokit/memory/detail/seqlock.h, which the typed handles' inline hot paths share; here they are
// applied to a Slot. waitForEven (a write that finds a write in progress) is in handles.cpp.

// One complete write: payload bytes [0, n) (n <= the slot's capacity), stamped with the given time,
// the next sequence number and the definition generation. Returns the sequence number (C / 2).
template <Writing W = Writing::Owner>
[[gnu::always_inline]] inline std::uint64_t writeSmall(const Mapping& m, const Slot& s, const void* data, std::size_t n,
                                                       std::int64_t timestamp_us) {
  return writeSeqlock<W>(m.base + s.storage, s.generation, data, n, timestamp_us, s.key);
}

// Reader: one attempt (see tryReadSeqlock). copy(payload, size) copies the payload (size is clamped
// to the capacity, so a torn size never reads outside the slot; copy with payloadCopyOut); it may
// run more than once.
template <class Copy>
[[gnu::always_inline]] inline ReadResult tryReadSmall(const Mapping& m, const Slot& s, Stamp& stamp,
                                                      std::uint32_t& size, Copy& copy) {
  return tryReadSeqlock(m.base + s.storage, s.generation, s.capacity, stamp, size, copy);
}

// readSmall's retries, with a Backoff (kept out of the fast path).
template <class Copy>
[[gnu::noinline]] bool readSmallSlow(const Mapping& m, const Slot& s, Stamp& stamp, std::uint32_t& size, Copy& copy) {
  Backoff b("a write", s.key);
  for (;;) {
    b.pause();
    ReadResult r = tryReadSmall(m, s, stamp, size, copy);
    if (r != ReadResult::Retry) return r == ReadResult::Value;
  }
}

// A complete read; returns false (and copies nothing) when the storage holds no value of the
// slot's definition.
template <class Copy>
[[gnu::always_inline]] inline bool readSmall(const Mapping& m, const Slot& s, Stamp& stamp, std::uint32_t& size,
                                             Copy&& copy) {
  ReadResult r = tryReadSmall(m, s, stamp, size, copy);
  if (__builtin_expect(r != ReadResult::Retry, 1)) return r == ReadResult::Value;
  return readSmallSlow(m, s, stamp, size, copy);
}

// Newest sequence number of a seqlock value (0 if none of this definition).
inline std::uint64_t smallSequence(const Mapping& m, const Slot& s) {
  Stamp st;
  std::uint32_t n = 0;
  return readSmall(m, s, st, n, [](const std::uint8_t*, std::uint32_t) {}) ? st.sequence : 0;
}

// ---- Binary values (N buffers) --------------------------------------------------------------
inline std::uint32_t bufferOff(const Slot& s, std::uint32_t i) {
  return s.storage + bv::kHeaderBytes + i * binaryStride(s.capacity);
}

// Holding (read-write attachments): count ourselves in as a reader of the newest buffer, then
// check it is still the newest (both seq_cst: the writer publishes, then checks counts, in the same
// total order, so either it sees our count or we see its newer buffer and let go). Returns the
// buffer index, or bv::kNone if never written.
inline std::uint32_t holdNewest(const Mapping& m, const Slot& s) {
  const Word& current = m.word(s.storage + bv::kCurrent);
  Backoff b("switching buffers", s.key);
  for (;;) {
    std::uint32_t i = current.load(std::memory_order_seq_cst);
    if (i == bv::kNone) return i;
    if (i >= s.buffers) throw MemoryError("key '" + s.key + "': corrupt buffer index " + std::to_string(i));
    Word& readers = m.word(bufferOff(s, i) + bv::kReaders);
    readers.fetch_add(1, std::memory_order_seq_cst);
    if (current.load(std::memory_order_seq_cst) == i) return i;
    readers.fetch_sub(1, std::memory_order_release);
    b.pause();
  }
}

inline void releaseBuffer(const Mapping& m, std::uint32_t readersOff) {
  m.word(readersOff).fetch_sub(1, std::memory_order_release);
}

// Binary writing (handles.cpp). Each step takes the key's write lock for a few instructions only.
// binaryReserve returns a buffer that is neither the newest, nor held, nor reserved, and marks it
// reserved by this process (MemoryError if there is none; a reservation of a dead process counts as
// free); binaryPublish makes a reserved buffer the newest; binaryUnreserve gives it back unpublished.
std::uint32_t binaryReserve(const Mapping& m, const Slot& s);
std::uint64_t binaryPublish(const Mapping& m, const Slot& s, std::uint32_t i, std::size_t n, std::int64_t timestamp_us);
void binaryUnreserve(const Mapping& m, const Slot& s, std::uint32_t i);
// Copy of the newest binary value without holding it (read-only attachments cannot count themselves
// in as readers): the buffer's write counter is checked before and after the copy, as a seqlock.
// Returns false if the key holds no value of the slot's definition.
bool copyNewestBinary(const Mapping& m, const Slot& s, std::vector<std::uint8_t>& out, Stamp& stamp);
// The newest binary value's stamp and size only (no copy, no hold); false if none of this definition.
bool newestBinaryStamp(const Mapping& m, const Slot& s, Stamp& stamp, std::uint32_t& size);

// Owner pid liveness (used for the segment lock and binary write locks).
bool processAlive(std::uint32_t pid);

// A lock word holding the pid of its holder (0 = free): the segment lock and binary write locks.
// A holder that died is detected after kStuckMicros and its lock taken over.
void lockWord(const Mapping& m, std::uint32_t off, const std::string& key, const char* what);
inline void unlockWord(const Mapping& m, std::uint32_t off) { m.word(off).store(0, std::memory_order_release); }

}  // namespace naokit::memory_detail
