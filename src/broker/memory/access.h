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

 private:
  const char* what_;
  const std::string& key_;
  unsigned n_ = 0;
  std::int64_t start_ = 0;
};

// ---- Seqlock values -------------------------------------------------------------------------
// Writer: take the seqlock by turning its counter odd with a CAS (so that even two writers that
// break the one-writer rule never interleave), a release fence, the stores (all relaxed atomic
// word stores), then the counter even again with a release store.
inline std::uint32_t beginSmallWrite(const Mapping& m, std::uint32_t storage, const std::string& key) {
  Word& seq = m.word(storage + sv::kSeq);
  std::uint32_t s = seq.load(std::memory_order_relaxed);
  Backoff b("a write", key);
  for (;;) {
    if (!(s & 1u) && seq.compare_exchange_weak(s, s + 1, std::memory_order_acquire, std::memory_order_relaxed)) break;
    b.pause();
    s = seq.load(std::memory_order_relaxed);
  }
  std::atomic_thread_fence(std::memory_order_release);
  return s;
}
inline void endSmallWrite(const Mapping& m, std::uint32_t storage, std::uint32_t s) {
  m.word(storage + sv::kSeq).store(s + 2, std::memory_order_release);
}

// One complete write: payload bytes [0, n) (n <= the slot's capacity), stamped now (or with the
// given time) with the next sequence number and the definition generation. Returns the sequence.
inline std::uint64_t writeSmall(const Mapping& m, const Slot& s, const void* data, std::size_t n,
                                std::int64_t timestamp_us) {
  std::uint32_t st = s.storage;
  std::uint32_t c = beginSmallWrite(m, st, s.key);
  std::uint64_t seq = m.get64(st + sv::kSequenceLo) + 1;
  m.set(st + sv::kGen, s.generation);
  m.set64(st + sv::kSequenceLo, seq);
  m.set64(st + sv::kTimeLo, static_cast<std::uint64_t>(timestamp_us));
  m.set(st + sv::kSize, static_cast<std::uint32_t>(n));
  storeBytes(m, st + sv::kPayload, data, n);
  endSmallWrite(m, st, c);
  return seq;
}

// Reader: counter (acquire) even, relaxed loads of everything, an acquire fence, the counter again
// (relaxed): equal means no write overlapped the copy. copy(size) copies the payload (size is
// clamped to the capacity, so a torn size never reads outside the slot); it may run more than once.
// Returns false (and copies nothing) when the storage holds no value of the slot's definition.
template <class Copy>
bool readSmall(const Mapping& m, const Slot& s, Stamp& stamp, std::uint32_t& size, Copy&& copy) {
  std::uint32_t st = s.storage;
  const Word& seq = m.word(st + sv::kSeq);
  Backoff b("a write", s.key);
  for (;;) {
    std::uint32_t c1 = seq.load(std::memory_order_acquire);
    if (c1 & 1u) {
      b.pause();
      continue;
    }
    std::uint32_t gen = m.get(st + sv::kGen);
    std::uint64_t sequence = m.get64(st + sv::kSequenceLo);
    std::int64_t t = static_cast<std::int64_t>(m.get64(st + sv::kTimeLo));
    std::uint32_t n = m.get(st + sv::kSize);
    bool ours = sequence != 0 && gen == s.generation;
    if (n > s.capacity) n = s.capacity;
    if (ours) copy(n);
    std::atomic_thread_fence(std::memory_order_acquire);
    if (seq.load(std::memory_order_relaxed) != c1) {
      b.pause();
      continue;
    }
    if (!ours) return false;
    stamp.sequence = sequence;
    stamp.timestamp_us = t;
    size = n;
    return true;
  }
}

// Newest sequence number of a seqlock value (0 if none of this definition).
inline std::uint64_t smallSequence(const Mapping& m, const Slot& s) {
  Stamp st;
  std::uint32_t n = 0;
  return readSmall(m, s, st, n, [](std::uint32_t) {}) ? st.sequence : 0;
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

// Binary writing (handles.cpp): binaryBegin takes the key's write lock and returns a buffer that is
// neither the newest nor held (MemoryError if there is none); binaryCommit publishes it and releases
// the lock, binaryAbort only releases the lock.
std::uint32_t binaryBegin(const Mapping& m, const Slot& s);
std::uint64_t binaryCommit(const Mapping& m, const Slot& s, std::uint32_t i, std::size_t n, std::int64_t timestamp_us);
void binaryAbort(const Mapping& m, const Slot& s, std::uint32_t i);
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
