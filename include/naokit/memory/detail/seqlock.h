// Internal to naokit::Memory; not an API. The part of the blackboard's seqlock protocol that the
// typed handles' hot paths (FloatVectorWriter::write, FloatVectorReader::read in memory.h) inline
// into the caller: the value storage offsets, the writer's and the reader's steps, and the payload
// copies. Everything else of the segment layout is in src/broker/memory/layout.h, the rest of the
// protocols in src/broker/memory/access.h; docs/memory.md, "Concurrency", says why each step is there.
//
// Code that includes memory.h compiles these steps and offsets in: a change to anything here is a
// change of the segment layout (layout.h's kLayoutVersion) and of what modules compile in
// (naokit/module.h's kModuleAbiVersion).
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>

namespace naokit::memory_detail {

using Word = std::atomic<std::uint32_t>;
static_assert(Word::is_always_lock_free, "the blackboard needs lock-free 32-bit atomics");
static_assert(sizeof(Word) == 4 && alignof(Word) == 4, "std::atomic<uint32_t> must be a plain 32-bit word");

// The generation word of a key table entry (layout.h, namespace ent, has the other fields).
namespace ent {
constexpr std::uint32_t kGeneration = 8;  // +1 on each (re)definition and removal; handles compare
}  // namespace ent

// Seqlock value storage (every type but binary). A 64-bit write counter C (2 per write; C/2 is the
// sequence number of the newest value, 0 = never written) whose low word is the seqlock word: odd
// while a write is in progress. The header is 24 bytes, so that the 26 joint angles (104 bytes)
// fill exactly two 64-byte cache lines.
namespace sv {
constexpr std::uint32_t kSeq = 0;      // C's low word: even: stable; odd: a write is in progress
constexpr std::uint32_t kCountHi = 4;  // C's high word
constexpr std::uint32_t kGen = 8;      // the key's definition generation the value was written under
constexpr std::uint32_t kSize = 12;    // valid payload bytes
constexpr std::uint32_t kTimeLo = 16;
constexpr std::uint32_t kTimeHi = 20;
constexpr std::uint32_t kPayload = 24;  // 8-byte aligned (storage is 64-byte aligned)
}  // namespace sv

// The payload of a seqlock value, copied in and out inside the seqlock (see docs/memory.md, "Plain
// payload copies"). By default a plain memcpy between compiler barriers: the bytes a reader copies
// while a write overlaps are garbage that the seqlock check discards before anyone looks at them,
// and wide moves make a 104-byte copy a handful of instructions instead of 26 word accesses. In the
// C++ memory model such a racing copy is a data race (the proposed fix is P1478's
// atomic_load_per_byte_memcpy, which compilers do not offer yet); real compilers and CPUs treat
// it as the Linux kernel's seqlocks rely on. Build with -DNAOKIT_MEMORY_ATOMIC_COPY (the whole
// build, library and everything that includes memory.h alike) for the reference version made of
// relaxed atomic word accesses only (for ThreadSanitizer); the tests check that the two agree byte
// for byte.
inline void compilerBarrier() { asm volatile("" ::: "memory"); }
// The reference copies: relaxed atomic 32-bit words (payloads are 4-byte aligned).
inline void referenceCopyIn(std::uint8_t* payload, const void* src, std::size_t n) {
  const auto* s = static_cast<const std::uint8_t*>(src);
  Word* w = reinterpret_cast<Word*>(payload);
  std::size_t full = n / 4;
  for (std::size_t i = 0; i < full; ++i) {
    std::uint32_t v;
    std::memcpy(&v, s + 4 * i, 4);
    w[i].store(v, std::memory_order_relaxed);
  }
  if (n % 4) {
    std::uint32_t v = 0;
    std::memcpy(&v, s + 4 * full, n % 4);
    w[full].store(v, std::memory_order_relaxed);
  }
}
inline void referenceCopyOut(void* dst, const std::uint8_t* payload, std::size_t n) {
  auto* d = static_cast<std::uint8_t*>(dst);
  const Word* w = reinterpret_cast<const Word*>(payload);
  std::size_t full = n / 4;
  for (std::size_t i = 0; i < full; ++i) {
    std::uint32_t v = w[i].load(std::memory_order_relaxed);
    std::memcpy(d + 4 * i, &v, 4);
  }
  if (n % 4) {
    std::uint32_t v = w[full].load(std::memory_order_relaxed);
    std::memcpy(d + 4 * full, &v, n % 4);
  }
}
// A payload starts 8 bytes past a 16-byte boundary (the storage is 64-byte aligned, the header is
// 24 bytes). The copies move its first 8 bytes alone and the rest as 16-byte aligned blocks: copied
// from the payload's start instead, 16-byte moves would straddle the boundary between its two cache
// lines, and a straddling access costs about two.
template <class P>
[[gnu::always_inline]] inline P* alignedAfterHead(P* payload) {
  static_assert(sv::kPayload % 16 == 8, "the payload is 8 bytes past a 16-byte boundary");
  return static_cast<P*>(__builtin_assume_aligned(payload + 8, 16));
}
[[gnu::always_inline]] inline void payloadCopyOut(void* dst, const std::uint8_t* payload, std::size_t n) {
#if defined(NAOKIT_MEMORY_ATOMIC_COPY)
  referenceCopyOut(dst, payload, n);
#else
  compilerBarrier();
  if (n >= 8) {
    std::memcpy(dst, payload, 8);
    std::memcpy(static_cast<std::uint8_t*>(dst) + 8, alignedAfterHead(payload), n - 8);
  } else if (n) {
    std::memcpy(dst, payload, n);
  }
  compilerBarrier();
#endif
}
[[gnu::always_inline]] inline void payloadCopyIn(std::uint8_t* payload, const void* src, std::size_t n) {
#if defined(NAOKIT_MEMORY_ATOMIC_COPY)
  referenceCopyIn(payload, src, n);
#else
  compilerBarrier();
  if (n >= 8) {
    std::memcpy(payload, src, 8);
    std::memcpy(alignedAfterHead(payload), static_cast<const std::uint8_t*>(src) + 8, n - 8);
  } else if (n) {
    std::memcpy(payload, src, n);
  }
  compilerBarrier();
#endif
}

// The storage of one seqlock value, addressed from a pointer kept in a register (the hot paths).
struct SmallValue {
  std::uint8_t* p;
  explicit SmallValue(std::uint8_t* storage) : p(storage) {}
  Word& word(std::uint32_t off) const { return *reinterpret_cast<Word*>(p + off); }
  std::uint32_t get(std::uint32_t off) const { return word(off).load(std::memory_order_relaxed); }
  void set(std::uint32_t off, std::uint32_t v) const { word(off).store(v, std::memory_order_relaxed); }
};

// A write found the seqlock word odd: another write is in progress (a second writer breaking the
// one-writer rule) or its writer died in the middle of it. Waits for an even word (MemoryError after
// 2 s, naming the key). Out of line, in the library.
std::uint32_t waitForEven(const Word& seq, const std::string& key);

// How a write takes the seqlock word: Owner, with a plain store (the typed handles: their writer
// was checked when the handle claimed the key); Shared, with a CAS (the by-name insertData, whose
// callers may share a writer name across threads, e.g. two threads raising one event, and are slow
// anyway), so that such writers are serialised among themselves.
enum class Writing { Owner, Shared };

// One complete write into the value storage at `storage`: payload bytes [0, n) (n <= the key's
// capacity), stamped with the given time, the next sequence number and the definition generation.
// Returns the sequence number (C / 2). One writer per key: the writer turns the seqlock word odd
// with a plain store (Owner), a release fence, the stores of the header words and the payload, then
// the word even again with a release store.
template <Writing W = Writing::Owner>
[[gnu::always_inline]] inline std::uint64_t writeSeqlock(std::uint8_t* storage, std::uint32_t generation,
                                                         const void* data, std::size_t n, std::int64_t timestamp_us,
                                                         const std::string& key) {
  const SmallValue v(storage);
  Word& seq = v.word(sv::kSeq);
  std::uint32_t c = seq.load(std::memory_order_relaxed);
  if constexpr (W == Writing::Shared) {
    for (;;) {
      if (c & 1u) c = waitForEven(seq, key);
      if (seq.compare_exchange_weak(c, c + 1, std::memory_order_acquire, std::memory_order_relaxed)) break;
    }
  } else {
    if (__builtin_expect(c & 1u, 0)) c = waitForEven(seq, key);
    seq.store(c + 1, std::memory_order_relaxed);
  }
  std::atomic_thread_fence(std::memory_order_release);
#if defined(NAOKIT_MEMORY_ATOMIC_COPY)
  v.set(sv::kGen, generation);
  v.set(sv::kSize, static_cast<std::uint32_t>(n));
  v.set(sv::kTimeLo, static_cast<std::uint32_t>(timestamp_us));
  v.set(sv::kTimeHi, static_cast<std::uint32_t>(static_cast<std::uint64_t>(timestamp_us) >> 32));
#else
  // The four header words as two 8-byte stores, copied like the payload (the seqlock check covers
  // them alike): little-endian, so the words land where kGen..kTimeHi say.
  static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "the segment layout is little-endian");
  static_assert(sv::kSize == sv::kGen + 4 && sv::kTimeLo == sv::kGen + 8 && sv::kTimeHi == sv::kGen + 12);
  const std::uint64_t genSize = generation | static_cast<std::uint64_t>(n) << 32;
  const std::uint64_t time = static_cast<std::uint64_t>(timestamp_us);
  compilerBarrier();
  std::memcpy(v.p + sv::kGen, &genSize, 8);
  std::memcpy(v.p + sv::kTimeLo, &time, 8);
#endif
  payloadCopyIn(v.p + sv::kPayload, data, n);
  std::uint32_t hi = v.get(sv::kCountHi);
  if (__builtin_expect(c == 0xfffffffeu, 0)) v.set(sv::kCountHi, ++hi);  // the low word wraps
  seq.store(c + 2, std::memory_order_release);
  return (static_cast<std::uint64_t>(hi) << 32 | static_cast<std::uint32_t>(c + 2)) >> 1;
}

// One read attempt of the value storage at `storage`: the seqlock word (acquire) even, the header
// words, the payload copy, an acquire fence, the seqlock word again (relaxed): equal means no write
// overlapped the copy. copy(payload, size) copies the payload (size is clamped to `capacity`, so a
// torn size never reads outside the slot; copy with payloadCopyOut); it may run more than once.
// NoValue (nothing copied) when the storage holds no value of definition `generation`; Retry when a
// write was in progress or overlapped.
enum class ReadResult { Retry, Value, NoValue };
template <class Copy, class StampT>
[[gnu::always_inline]] inline ReadResult tryReadSeqlock(std::uint8_t* storage, std::uint32_t generation,
                                                        std::uint32_t capacity, StampT& stamp, std::uint32_t& size,
                                                        Copy& copy) {
  const SmallValue v(storage);
  const Word& seq = v.word(sv::kSeq);
  std::uint32_t c1 = seq.load(std::memory_order_acquire);
  if (c1 & 1u) return ReadResult::Retry;
  std::uint64_t sequence = (static_cast<std::uint64_t>(v.get(sv::kCountHi)) << 32 | c1) >> 1;
  std::uint32_t gen = v.get(sv::kGen);
  std::uint32_t n = v.get(sv::kSize);
  std::uint64_t t = v.get(sv::kTimeLo) | static_cast<std::uint64_t>(v.get(sv::kTimeHi)) << 32;
  bool ours = sequence != 0 && gen == generation;
  if (n > capacity) n = capacity;
  if (ours) copy(v.p + sv::kPayload, n);
  std::atomic_thread_fence(std::memory_order_acquire);
  if (seq.load(std::memory_order_relaxed) != c1) return ReadResult::Retry;
  if (!ours) return ReadResult::NoValue;
  stamp.sequence = sequence;
  stamp.timestamp_us = static_cast<std::int64_t>(t);
  size = n;
  return ReadResult::Value;
}

// The entry's generation word still holds `generation` (checked after every read, so that a value
// read from reused storage is never taken for the old definition's, and before every write).
inline bool sameGeneration(const std::uint8_t* base, std::uint32_t entry, std::uint32_t generation) {
  return reinterpret_cast<const Word*>(base + entry + ent::kGeneration)->load(std::memory_order_relaxed) == generation;
}

}  // namespace naokit::memory_detail
