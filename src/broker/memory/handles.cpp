// The typed handles: no name lookup, no allocation, no lock on their hot paths; and the binary
// (N-buffer) protocol they share with the by-name API.
#include <unistd.h>

#include <algorithm>
#include <cstring>
#include <type_traits>

#include "broker/memory/access.h"
#include "naokit/memory/memory.h"

namespace naokit {

using namespace memory_detail;

namespace memory_detail {

// The errors are thrown from functions of their own, out of the hot paths (which then need no
// stack frame for building a message).
void throwStaleHandle(const Slot& s) {
  throw KeyError("key '" + s.key + "' was removed or redefined since this handle was made");
}
void throwEmptyHandle(const char* what) { throw KeyError(std::string(what) + " through an empty handle"); }
void throwWrongCount(const Slot& s, std::size_t n, const char* verb) {
  throw TypeError("key '" + s.key + "' holds " + std::to_string(s.capacity / 4) + " floats, cannot " + verb + " " +
                  std::to_string(n));
}

std::uint32_t waitForEven(const Word& seq, const std::string& key) {
  Backoff b("a write", key);
  std::uint32_t c;
  while ((c = seq.load(std::memory_order_relaxed)) & 1u) b.pause();
  return c;
}

bool readFloatsSlow(const Slot& s, float* out, std::size_t n, Stamp& stamp) {
  std::uint32_t bytes = 0;
  auto copy = [out, n](const std::uint8_t* p, std::uint32_t) { payloadCopyOut(out, p, n * 4); };
  return readSmallSlow(*s.map, s, stamp, bytes, copy);
}

}  // namespace memory_detail

namespace {

inline const Mapping& mapOf(const Slot& s, const char* what) {
  if (__builtin_expect(!s.map, 0)) throwEmptyHandle(what);
  return *s.map;
}
// The key's entry still has the definition the handle was made for (checked after every read, so
// that a value read from reused storage is never taken for the old definition's).
inline void checkGeneration(const Mapping& m, const Slot& s) {
  if (__builtin_expect(m.get(s.entry + ent::kGeneration) != s.generation, 0)) throwStaleHandle(s);
}

}  // namespace

// ---- Binary protocol -------------------------------------------------------------------------

namespace memory_detail {

std::uint32_t binaryReserve(const Mapping& m, const Slot& s) {
  const auto self = static_cast<std::uint32_t>(getpid());
  lockWord(m, s.storage + bv::kWriteLock, s.key, "write lock");
  std::uint32_t cur = m.get(s.storage + bv::kCurrent);
  std::uint32_t pick = bv::kNone, held = 0, reserved = 0;
  for (std::uint32_t k = 0; k < s.buffers && pick == bv::kNone; ++k) {
    std::uint32_t i = cur == bv::kNone ? k : (cur + 1 + k) % s.buffers;
    if (i == cur) continue;
    std::uint32_t off = bufferOff(s, i);
    std::uint32_t owner = m.get(off + bv::kReserved);
    if (owner != 0 && (owner == self || processAlive(owner))) {
      ++reserved;
      continue;
    }
    if (m.word(off + bv::kReaders).load(std::memory_order_seq_cst) != 0) {
      ++held;
      continue;
    }
    pick = i;
  }
  if (pick == bv::kNone) {
    unlockWord(m, s.storage + bv::kWriteLock);
    throw MemoryError("key '" + s.key + "': all " + std::to_string(s.buffers) +
                      " buffers but the newest are held by readers or reserved by the writer (" + std::to_string(held) +
                      " held, " + std::to_string(reserved) +
                      " reserved; a reader holds values too long, or died holding one)");
  }
  std::uint32_t off = bufferOff(s, pick);
  m.set(off + bv::kReserved, self);
  Word& w = m.word(off + bv::kWseq);
  std::uint32_t c = w.load(std::memory_order_relaxed);
  w.store(c | 1u, std::memory_order_relaxed);  // odd: being written (already odd if a writer died here)
  std::atomic_thread_fence(std::memory_order_release);
  unlockWord(m, s.storage + bv::kWriteLock);
  return pick;
}

std::uint64_t binaryPublish(const Mapping& m, const Slot& s, std::uint32_t i, std::size_t n,
                            std::int64_t timestamp_us) {
  std::uint32_t off = bufferOff(s, i);
  lockWord(m, s.storage + bv::kWriteLock, s.key, "write lock");
  std::uint32_t cur = m.get(s.storage + bv::kCurrent);
  std::uint64_t seq = (cur == bv::kNone || cur >= s.buffers ? 0 : m.get64(bufferOff(s, cur) + bv::kSequenceLo)) + 1;
  m.set(off + bv::kSize, static_cast<std::uint32_t>(n));
  m.set(off + bv::kGen, s.generation);
  m.set64(off + bv::kSequenceLo, seq);
  m.set64(off + bv::kTimeLo, static_cast<std::uint64_t>(timestamp_us));
  Word& w = m.word(off + bv::kWseq);
  w.store((w.load(std::memory_order_relaxed) | 1u) + 1, std::memory_order_release);
  m.set(off + bv::kReserved, 0);
  m.word(s.storage + bv::kCurrent).store(i, std::memory_order_seq_cst);
  unlockWord(m, s.storage + bv::kWriteLock);
  return seq;
}

void binaryUnreserve(const Mapping& m, const Slot& s, std::uint32_t i) {
  std::uint32_t off = bufferOff(s, i);
  lockWord(m, s.storage + bv::kWriteLock, s.key, "write lock");
  Word& w = m.word(off + bv::kWseq);
  w.store((w.load(std::memory_order_relaxed) | 1u) + 1, std::memory_order_release);
  m.set(off + bv::kReserved, 0);
  unlockWord(m, s.storage + bv::kWriteLock);
}

// Optimistic read of the newest buffer: its write counter even before, the same after. Everything
// but the payload is atomic words; the payload is copied with memcpy (see docs/memory.md: the one
// place where a torn copy is possible and is discarded by the check).
template <class Copy>
static bool readNewestOptimistic(const Mapping& m, const Slot& s, Stamp& stamp, std::uint32_t& size, Copy&& copy) {
  const Word& current = m.word(s.storage + bv::kCurrent);
  Backoff b("a write", s.key);
  for (;;) {
    std::uint32_t i = current.load(std::memory_order_acquire);
    if (i == bv::kNone) return false;
    if (i >= s.buffers) throw MemoryError("key '" + s.key + "': corrupt buffer index " + std::to_string(i));
    std::uint32_t off = bufferOff(s, i);
    const Word& w = m.word(off + bv::kWseq);
    std::uint32_t w1 = w.load(std::memory_order_acquire);
    if (w1 & 1u) {
      b.pause();
      continue;
    }
    std::uint32_t n = std::min(m.get(off + bv::kSize), s.capacity);
    bool ours = m.get(off + bv::kGen) == s.generation;
    std::uint64_t seq = m.get64(off + bv::kSequenceLo);
    auto t = static_cast<std::int64_t>(m.get64(off + bv::kTimeLo));
    if (ours) copy(m.base + off + bv::kBufHeader, n);
    std::atomic_thread_fence(std::memory_order_acquire);
    if (w.load(std::memory_order_relaxed) != w1) {
      b.pause();
      continue;
    }
    if (!ours) return false;
    stamp = {seq, t};
    size = n;
    return true;
  }
}

bool copyNewestBinary(const Mapping& m, const Slot& s, std::vector<std::uint8_t>& out, Stamp& stamp) {
  std::uint32_t n = 0;
  return readNewestOptimistic(m, s, stamp, n, [&](const std::uint8_t* p, std::uint32_t k) {
    out.resize(k);
    if (k) std::memcpy(out.data(), p, k);
  });
}

bool newestBinaryStamp(const Mapping& m, const Slot& s, Stamp& stamp, std::uint32_t& size) {
  return readNewestOptimistic(m, s, stamp, size, [](const std::uint8_t*, std::uint32_t) {});
}

}  // namespace memory_detail

// ---- Reader<T> / Writer<T> -------------------------------------------------------------------

template <class T>
Stamp Reader<T>::read(T& out) const {
  const Mapping& m = mapOf(s_, "read");
  Stamp st;
  std::uint32_t n = 0;
  bool ok;
  if constexpr (std::is_same_v<T, std::string>) {
    ok = readSmall(m, s_, st, n, [&](const std::uint8_t* p, std::uint32_t k) {
      out.resize(k);
      payloadCopyOut(&out[0], p, k);
    });
  } else {
    std::uint32_t w = 0;
    ok = readSmall(m, s_, st, n, [&](const std::uint8_t* p, std::uint32_t) { payloadCopyOut(&w, p, 4); });
    if (ok) {
      if constexpr (std::is_same_v<T, bool>) {
        out = w != 0;
      } else {
        std::memcpy(&out, &w, 4);
      }
    }
  }
  checkGeneration(m, s_);
  return ok ? st : Stamp{};
}

template <class T>
T Reader<T>::get() const {
  T v{};
  if (read(v).sequence == 0) throw KeyError("key '" + s_.key + "' has been declared but not written yet");
  return v;
}

template <class T>
std::uint64_t Reader<T>::sequence() const {
  const Mapping& m = mapOf(s_, "sequence");
  std::uint64_t seq = smallSequence(m, s_);
  checkGeneration(m, s_);
  return seq;
}

template <class T>
std::uint64_t Writer<T>::write(const T& v) {
  return write(v, monotonicMicros());
}

template <class T>
std::uint64_t Writer<T>::write(const T& v, std::int64_t now) {
  const Mapping& m = mapOf(s_, "write");
  checkGeneration(m, s_);
  if constexpr (std::is_same_v<T, std::string>) {
    if (v.size() > s_.capacity)
      throw MemoryError("key '" + s_.key + "': a string of " + std::to_string(v.size()) +
                        " bytes exceeds its capacity of " + std::to_string(s_.capacity) + " bytes");
    return writeSmall(m, s_, v.data(), v.size(), now);
  } else if constexpr (std::is_same_v<T, bool>) {
    std::uint32_t b = v ? 1 : 0;
    return writeSmall(m, s_, &b, 4, now);
  } else {
    return writeSmall(m, s_, &v, 4, now);
  }
}

template class Reader<bool>;
template class Reader<std::int32_t>;
template class Reader<float>;
template class Reader<std::string>;
template class Writer<bool>;
template class Writer<std::int32_t>;
template class Writer<float>;
template class Writer<std::string>;

// ---- Float vectors ---------------------------------------------------------------------------

// FloatVectorWriter::write and FloatVectorReader::read(float*, n): inline, in memory.h.

Stamp FloatVectorReader::read(std::vector<float>& out) const {
  out.resize(size());
  return read(out.data(), out.size());
}

std::vector<float> FloatVectorReader::get() const {
  std::vector<float> v;
  if (read(v).sequence == 0) throw KeyError("key '" + s_.key + "' has been declared but not written yet");
  return v;
}

std::uint64_t FloatVectorReader::sequence() const {
  const Mapping& m = mapOf(s_, "sequence");
  std::uint64_t seq = smallSequence(m, s_);
  checkGeneration(m, s_);
  return seq;
}

// ---- Binary ----------------------------------------------------------------------------------

HeldBinary::HeldBinary(HeldBinary&& o) noexcept
    : map_(o.map_),
      counter_(o.counter_),
      data_(o.data_),
      size_(o.size_),
      stamp_(o.stamp_),
      held_(o.held_),
      copy_(std::move(o.copy_)) {
  if (!map_ && held_) data_ = copy_.data();
  o.map_ = nullptr;
  o.data_ = nullptr;
  o.size_ = 0;
  o.held_ = false;
}

HeldBinary& HeldBinary::operator=(HeldBinary&& o) noexcept {
  if (this != &o) {
    release();
    map_ = o.map_;
    counter_ = o.counter_;
    data_ = o.data_;
    size_ = o.size_;
    stamp_ = o.stamp_;
    held_ = o.held_;
    copy_ = std::move(o.copy_);
    if (!map_ && held_) data_ = copy_.data();
    o.map_ = nullptr;
    o.data_ = nullptr;
    o.size_ = 0;
    o.held_ = false;
  }
  return *this;
}

void HeldBinary::release() {
  if (map_) releaseBuffer(*map_, counter_);
  map_ = nullptr;
  data_ = nullptr;
  size_ = 0;
  held_ = false;
  copy_.clear();
}

HeldBinary BinaryReader::hold() const {
  const Mapping& m = mapOf(s_, "hold");
  HeldBinary h;
  if (readOnly_) {
    Stamp st;
    if (copyNewestBinary(m, s_, h.copy_, st)) {
      h.held_ = true;
      h.data_ = h.copy_.data();
      h.size_ = h.copy_.size();
      h.stamp_ = st;
    }
    checkGeneration(m, s_);
    return h;
  }
  std::uint32_t i = holdNewest(m, s_);
  if (i == bv::kNone) {
    checkGeneration(m, s_);
    return h;
  }
  std::uint32_t off = bufferOff(s_, i);
  h.map_ = s_.map;
  h.counter_ = off + bv::kReaders;
  if (m.get(off + bv::kGen) != s_.generation) {
    h.release();
    checkGeneration(m, s_);
    return h;
  }
  h.held_ = true;
  h.data_ = m.base + off + bv::kBufHeader;
  h.size_ = std::min(m.get(off + bv::kSize), s_.capacity);
  h.stamp_ = {m.get64(off + bv::kSequenceLo), static_cast<std::int64_t>(m.get64(off + bv::kTimeLo))};
  checkGeneration(m, s_);  // on a throw, h lets go of the buffer
  return h;
}

std::uint64_t BinaryReader::sequence() const {
  const Mapping& m = mapOf(s_, "sequence");
  Stamp st;
  std::uint32_t n = 0;
  bool ok = readNewestOptimistic(m, s_, st, n, [](const std::uint8_t*, std::uint32_t) {});
  checkGeneration(m, s_);
  return ok ? st.sequence : 0;
}

BinaryWriter::BinaryWriter(BinaryWriter&& o) noexcept
    : s_(std::move(o.s_)), pending_(o.pending_), reserved_(o.reserved_) {
  o.s_.map = nullptr;
  o.pending_ = UINT32_MAX;
  o.reserved_ = 0;
}

BinaryWriter& BinaryWriter::operator=(BinaryWriter&& o) noexcept {
  if (this != &o) {
    giveBackAll();
    s_ = std::move(o.s_);
    pending_ = o.pending_;
    reserved_ = o.reserved_;
    o.s_.map = nullptr;
    o.pending_ = UINT32_MAX;
    o.reserved_ = 0;
  }
  return *this;
}

BinaryWriter::~BinaryWriter() { giveBackAll(); }

// Gives back begin()'s buffer and every reservation. A write lock that cannot be had (its holder
// died and a live process keeps it) is a MemoryError, which a destructor cannot pass on: the
// buffers then stay reserved until this process ends (a dead process's reservations count as free).
void BinaryWriter::giveBackAll() noexcept {
  if (!s_.map) return;
  try {
    if (pending_ != UINT32_MAX) binaryUnreserve(*s_.map, s_, pending_);
    pending_ = UINT32_MAX;
    for (std::uint32_t i = 0; i < 32; ++i)
      if (reserved_ & (1u << i)) {
        binaryUnreserve(*s_.map, s_, i);
        reserved_ &= ~(1u << i);
      }
  } catch (const std::exception&) {
  }
  pending_ = UINT32_MAX;
  reserved_ = 0;
}

std::uint8_t* BinaryWriter::begin() {
  const Mapping& m = mapOf(s_, "begin");
  if (pending_ == UINT32_MAX) {
    checkGeneration(m, s_);
    pending_ = binaryReserve(m, s_);
  }
  return m.base + bufferOff(s_, pending_) + bv::kBufHeader;
}

std::uint64_t BinaryWriter::commit(std::size_t n) {
  const Mapping& m = mapOf(s_, "commit");
  if (pending_ == UINT32_MAX) throw MemoryError("key '" + s_.key + "': commit() without begin()");
  std::uint32_t i = pending_;
  pending_ = UINT32_MAX;
  if (n > s_.capacity) {
    binaryUnreserve(m, s_, i);
    throw MemoryError("key '" + s_.key + "': commit of " + std::to_string(n) + " bytes exceeds its capacity of " +
                      std::to_string(s_.capacity) + " bytes");
  }
  return binaryPublish(m, s_, i, n, monotonicMicros());
}

std::uint64_t BinaryWriter::write(const void* bytes, std::size_t n) {
  if (n > s_.capacity)
    throw MemoryError("key '" + s_.key + "': a value of " + std::to_string(n) + " bytes exceeds its capacity of " +
                      std::to_string(s_.capacity) + " bytes");
  std::uint8_t* p = begin();
  if (n) std::memcpy(p, bytes, n);
  return commit(n);
}

BinaryWriter::Reservation BinaryWriter::reserve() {
  const Mapping& m = mapOf(s_, "reserve");
  checkGeneration(m, s_);
  std::uint32_t i = binaryReserve(m, s_);
  reserved_ |= 1u << i;
  return {i, m.base + bufferOff(s_, i) + bv::kBufHeader};
}

namespace {
void checkReserved(const Slot& s, std::uint32_t reserved, std::uint32_t index, const char* what) {
  if (index >= s.buffers || !(reserved & (1u << index)))
    throw MemoryError("key '" + s.key + "': " + what + " of buffer " + std::to_string(index) +
                      ", which this writer has not reserved (it has " + std::to_string(s.buffers) + " buffers)");
}
}  // namespace

std::uint64_t BinaryWriter::publish(std::uint32_t index, std::size_t n, std::int64_t timestamp_us) {
  const Mapping& m = mapOf(s_, "publish");
  checkReserved(s_, reserved_, index, "publish");
  if (n > s_.capacity)
    throw MemoryError("key '" + s_.key + "': publish of " + std::to_string(n) + " bytes exceeds its capacity of " +
                      std::to_string(s_.capacity) + " bytes");
  if (m.get(s_.entry + ent::kGeneration) != s_.generation) {
    binaryUnreserve(m, s_, index);
    reserved_ &= ~(1u << index);
    throwStaleHandle(s_);
  }
  std::uint64_t seq = binaryPublish(m, s_, index, n, timestamp_us);
  reserved_ &= ~(1u << index);
  return seq;
}

void BinaryWriter::unreserve(std::uint32_t index) {
  const Mapping& m = mapOf(s_, "unreserve");
  checkReserved(s_, reserved_, index, "unreserve");
  binaryUnreserve(m, s_, index);
  reserved_ &= ~(1u << index);
}

}  // namespace naokit
