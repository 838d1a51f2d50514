// naokit::Memory: the blackboard, naokit's stand-in for NAOqi's ALMemory. It lives in POSIX shared
// memory ("/naokit-<instance>"), created by the broker; other processes (tools, a behaviour process)
// attach by instance name, read-only or read-write, and see the same keys and values.
//
// Keys are typed (none, bool, int, float, string, fixed-size float vector, binary, list); every write
// is stamped with a monotonic timestamp (naokit::monotonicMicros) and a per-key sequence number
// (1 for the first write). One writer per key (named by the writing module), any number of readers,
// lock-free: small values are read through a seqlock, binary values through N buffers that a reader
// can hold (zero-copy) while the writer fills another. See docs/memory.md for the segment layout
// and the concurrency design.
//
// Two ways in:
//   - the NAOqi names (insertData, getData, getDataList, removeData, events): by key name, with
//     naokit::Value, convenient, allocating;
//   - typed handles, resolved once at init like NAOqi's getDataPtr (Writer<T>, Reader<T>,
//     FloatVectorWriter/Reader, BinaryWriter/Reader with HeldBinary): no lookup, no allocation,
//     no lock on the hot path. A handle must not outlive the Memory it came from.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "naokit/clock.h"
#include "naokit/memory/detail/seqlock.h"
#include "naokit/value.h"

namespace naokit {

// An unknown key or event, a second writer of a key, a handle whose key was removed. The message
// names the key (and both writers).
class KeyError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Segment-level problems: no such instance, an instance owned by a live broker, a corrupt or
// incompatible segment, a full key table or value storage, a write through a read-only attachment.
class MemoryError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Memory;

// When a value was written: its sequence number (0 = never written) and monotonic time.
struct Stamp {
  std::uint64_t sequence = 0;
  std::int64_t timestamp_us = 0;
};

namespace memory_detail {
struct Mapping;
// The resolved position of one key in the segment (what a handle holds).
struct Slot {
  Mapping* map = nullptr;
  std::uint8_t* base = nullptr;  // map's first byte in this process (for the inline hot paths)
  std::uint32_t entry = 0;       // byte offset of the key's table entry
  std::uint32_t storage = 0;     // byte offset of its value storage
  std::uint32_t capacity = 0;    // payload capacity in bytes
  std::uint32_t buffers = 0;     // binary keys: number of buffers
  std::uint32_t generation = 0;  // the entry's definition counter when resolved
  std::string key;
};

// The handles' errors, thrown out of line (the inline hot paths then need no stack frame for
// building a message): a handle made by default, a handle whose key was removed or redefined, a
// float vector of another length than the key's.
[[noreturn, gnu::cold]] void throwEmptyHandle(const char* what);
[[noreturn, gnu::cold]] void throwStaleHandle(const Slot& s);
[[noreturn, gnu::cold]] void throwWrongCount(const Slot& s, std::size_t n, const char* verb);
// FloatVectorReader::read's retries when a write was in progress or overlapped (with a backoff).
bool readFloatsSlow(const Slot& s, float* out, std::size_t n, Stamp& stamp);
}  // namespace memory_detail

// Typed handles for bool, std::int32_t, float and std::string keys (seqlock values).
template <class T>
class Reader {
 public:
  Reader() = default;
  // Copies the newest value into `out` and returns its stamp; sequence 0 (out untouched) when the
  // key was declared but never written. No allocation (a string reuses out's capacity when it fits).
  Stamp read(T& out) const;
  // The newest value; KeyError if it was never written.
  T get() const;
  // The newest sequence number (0 = never written): cheap polling for a change.
  std::uint64_t sequence() const;
  const std::string& key() const { return s_.key; }
  explicit operator bool() const { return s_.map != nullptr; }

 private:
  friend class Memory;
  memory_detail::Slot s_;
};

template <class T>
class Writer {
 public:
  Writer() = default;
  // Stores v with a new sequence number and the current time; returns the sequence number.
  std::uint64_t write(const T& v);
  // The same with a time the caller gives (naokit::monotonicMicros time base), e.g. the log player
  // replaying recorded times; the timestamp is stored as given (it need not increase).
  std::uint64_t write(const T& v, std::int64_t timestamp_us);
  const std::string& key() const { return s_.key; }
  explicit operator bool() const { return s_.map != nullptr; }

 private:
  friend class Memory;
  memory_detail::Slot s_;
};

extern template class Reader<bool>;
extern template class Reader<std::int32_t>;
extern template class Reader<float>;
extern template class Reader<std::string>;
extern template class Writer<bool>;
extern template class Writer<std::int32_t>;
extern template class Writer<float>;
extern template class Writer<std::string>;

// A fixed-size float vector (joint angles: 26 floats), the motion thread's hot path.
class FloatVectorWriter {
 public:
  FloatVectorWriter() = default;
  // n must equal size(); otherwise TypeError naming the key and both sizes.
  // write(v, n[, timestamp_us]) and FloatVectorReader::read(out, n) are inline (below): the
  // seqlock steps are compiled into the caller, with n known there.
  [[gnu::always_inline]] std::uint64_t write(const float* v, std::size_t n) { return write(v, n, monotonicMicros()); }
  std::uint64_t write(const std::vector<float>& v) { return write(v.data(), v.size()); }
  // With a timestamp the caller already has (the motion cycle's, naokit::monotonicMicros time):
  // saves reading the clock once more.
  std::uint64_t write(const float* v, std::size_t n, std::int64_t timestamp_us);
  std::size_t size() const { return s_.capacity / 4; }
  const std::string& key() const { return s_.key; }
  explicit operator bool() const { return s_.map != nullptr; }

 private:
  friend class Memory;
  memory_detail::Slot s_;
};

class FloatVectorReader {
 public:
  FloatVectorReader() = default;
  // Copies the newest vector into out[0..n): n must equal size(). Sequence 0 = never written.
  Stamp read(float* out, std::size_t n) const;
  Stamp read(std::vector<float>& out) const;  // resizes out to size()
  std::vector<float> get() const;             // KeyError if never written
  std::uint64_t sequence() const;
  std::size_t size() const { return s_.capacity / 4; }
  const std::string& key() const { return s_.key; }
  explicit operator bool() const { return s_.map != nullptr; }

 private:
  friend class Memory;
  memory_detail::Slot s_;
};

// The float vector hot paths, inline. The same steps as every other seqlock value
// (detail/seqlock.h); the payload copy is n x 4 bytes with the caller's n (checked equal to the
// key's length, so it is the key's capacity and every value's size), which the compiler turns into
// a few wide moves when n is a constant. always_inline: GCC otherwise keeps them out of line (a
// local copy per program) once the copy is expanded.
[[gnu::always_inline]] inline std::uint64_t FloatVectorWriter::write(const float* v, std::size_t n,
                                                                     std::int64_t timestamp_us) {
  std::uint8_t* base = s_.base;
  if (__builtin_expect(!base, 0)) memory_detail::throwEmptyHandle("write");
  if (__builtin_expect(n != size(), 0)) memory_detail::throwWrongCount(s_, n, "store");
  if (__builtin_expect(!memory_detail::sameGeneration(base, s_.entry, s_.generation), 0))
    memory_detail::throwStaleHandle(s_);
  return memory_detail::writeSeqlock(base + s_.storage, s_.generation, v, n * 4, timestamp_us, s_.key);
}

[[gnu::always_inline]] inline Stamp FloatVectorReader::read(float* out, std::size_t n) const {
  std::uint8_t* base = s_.base;
  if (__builtin_expect(!base, 0)) memory_detail::throwEmptyHandle("read");
  if (__builtin_expect(n != size(), 0)) memory_detail::throwWrongCount(s_, n, "read");
  Stamp st;
  std::uint32_t bytes = 0;
  auto copy = [out, n](const std::uint8_t* p, std::uint32_t) { memory_detail::payloadCopyOut(out, p, n * 4); };
  memory_detail::ReadResult r =
      memory_detail::tryReadSeqlock(base + s_.storage, s_.generation, s_.capacity, st, bytes, copy);
  bool ok = __builtin_expect(r != memory_detail::ReadResult::Retry, 1) ? r == memory_detail::ReadResult::Value
                                                                       : memory_detail::readFloatsSlow(s_, out, n, st);
  if (__builtin_expect(!memory_detail::sameGeneration(base, s_.entry, s_.generation), 0))
    memory_detail::throwStaleHandle(s_);
  return ok ? st : Stamp{};
}

// A binary value held by a reader: the bytes stay valid and unchanged until the handle is released
// or destroyed, whatever the writer does meanwhile (it writes into another buffer). Move-only.
class HeldBinary {
 public:
  HeldBinary() = default;
  HeldBinary(HeldBinary&& o) noexcept;
  HeldBinary& operator=(HeldBinary&& o) noexcept;
  HeldBinary(const HeldBinary&) = delete;
  HeldBinary& operator=(const HeldBinary&) = delete;
  ~HeldBinary() { release(); }

  const std::uint8_t* data() const { return data_; }
  std::size_t size() const { return size_; }
  const Stamp& stamp() const { return stamp_; }
  // False when nothing is held (the key was never written, or after release()).
  explicit operator bool() const { return held_; }
  void release();

 private:
  friend class BinaryReader;
  memory_detail::Mapping* map_ = nullptr;  // null when nothing is held in shared memory
  std::uint32_t counter_ = 0;              // byte offset of the held buffer's reader count
  const std::uint8_t* data_ = nullptr;
  std::size_t size_ = 0;
  Stamp stamp_;
  bool held_ = false;
  std::vector<std::uint8_t> copy_;  // read-only attachments: a validated copy instead of a hold
};

// A binary value (a camera frame, up to the capacity given at declaration) in N buffers. A key of
// capacity >= 4096 bytes has every buffer start on a 4096-byte page boundary of the segment (and so
// of the process's mapping), as V4L2 USERPTR buffers need.
class BinaryWriter {
 public:
  // One buffer taken out of rotation by reserve(): index in [0, bufferCount()), data of capacity()
  // bytes, page-aligned when capacity() >= 4096.
  struct Reservation {
    std::uint32_t index = UINT32_MAX;
    std::uint8_t* data = nullptr;
  };

  BinaryWriter() = default;
  BinaryWriter(BinaryWriter&& o) noexcept;
  BinaryWriter& operator=(BinaryWriter&& o) noexcept;
  BinaryWriter(const BinaryWriter&) = delete;
  BinaryWriter& operator=(const BinaryWriter&) = delete;
  ~BinaryWriter();  // abandons a begin() without commit()
  // Copies bytes[0..n) (n <= capacity()) into a buffer nobody holds and publishes it. MemoryError
  // if every buffer but the newest is held by readers.
  std::uint64_t write(const void* bytes, std::size_t n);
  // Zero-copy writing: begin() returns a free buffer of capacity() bytes to fill, commit(n)
  // publishes its first n bytes. Nothing is visible to readers before commit.
  std::uint8_t* begin();
  std::uint64_t commit(std::size_t n);

  // Zero-copy writing with several buffers outstanding (a V4L2 driver keeps 3-4 buffers queued):
  // reserve() takes a buffer that nobody holds (not the newest, not held by a reader, not reserved)
  // out of rotation until publish() or unreserve(); MemoryError when none is free. Readers never see
  // a reserved buffer. publish(index, n, t) makes the first n bytes of a reserved buffer the newest
  // value (next sequence number, timestamp t as given), in whatever order the buffers were reserved;
  // unreserve(index) gives it back unpublished. Both are MemoryError for an index this handle has not
  // reserved (a failed publish, n > capacity(), leaves the buffer reserved). The destructor (and a
  // move-assignment over this handle) gives back every reservation still outstanding: stop the
  // device writing into them first.
  Reservation reserve();
  std::uint64_t publish(std::uint32_t index, std::size_t n, std::int64_t timestamp_us);
  void unreserve(std::uint32_t index);
  unsigned bufferCount() const { return s_.buffers; }

  std::size_t capacity() const { return s_.capacity; }
  const std::string& key() const { return s_.key; }
  explicit operator bool() const { return s_.map != nullptr; }

 private:
  friend class Memory;
  void giveBackAll() noexcept;
  memory_detail::Slot s_;
  std::uint32_t pending_ = UINT32_MAX;  // buffer index between begin() and commit()
  std::uint32_t reserved_ = 0;          // bit i: buffer i reserved through reserve()
};

class BinaryReader {
 public:
  BinaryReader() = default;
  // Holds the newest value (empty HeldBinary if never written). Lock-free, no copy. Through a
  // read-only attachment (which cannot count itself in as a reader) it is a validated copy instead.
  HeldBinary hold() const;
  std::uint64_t sequence() const;
  std::size_t capacity() const { return s_.capacity; }
  const std::string& key() const { return s_.key; }
  explicit operator bool() const { return s_.map != nullptr; }

 private:
  friend class Memory;
  memory_detail::Slot s_;
  bool readOnly_ = false;
};

class Memory {
 public:
  // Limits of the segment format.
  static constexpr std::size_t kMaxKeyLength = 127;    // bytes of a key name (and an event name)
  static constexpr std::size_t kMaxWriterLength = 63;  // bytes of a writer (module) name
  static constexpr std::size_t kMaxInstanceLength = 200;
  static constexpr std::size_t kMaxSmallValueBytes = 64u << 10;  // seqlock values (all but binary)
  static constexpr unsigned kDefaultBinaryBuffers = 4;
  static constexpr unsigned kMaxBinaryBuffers = 8;

  struct Options {
    std::string instance = "default";       // POSIX shm name is "/naokit-<instance>"
    std::size_t capacityBytes = 64u << 20;  // value storage
    std::size_t maxKeys = 4096;
  };
  enum class Access { ReadOnly, ReadWrite };

  // The broker creates the segment; a stale one left by a dead broker is detected, reported on
  // stderr and replaced; one owned by a live broker is a MemoryError.
  static std::unique_ptr<Memory> create(const Options& o);
  // Another process attaches by instance name (MemoryError if no broker runs it).
  static std::unique_ptr<Memory> attach(const std::string& instance, Access a);
  // True if a segment for `instance` exists and its owner is alive.
  static bool running(const std::string& instance);
  ~Memory();  // the creator unlinks the segment

  Memory(const Memory&) = delete;
  Memory& operator=(const Memory&) = delete;

  struct KeyInfo {
    std::string name;
    ValueType type = ValueType::None;
    std::uint64_t sequence = 0;  // 0: declared, never written
    std::int64_t timestamp_us = 0;
    std::size_t bytes = 0;  // of the newest value
    std::string writer;
    std::size_t capacity = 0;  // payload capacity in bytes
  };
  // NAOqi ALMemory names. `writer` names the module writing (one writer per key: a second writer of
  // the same key gets a KeyError naming both). A new key takes the value's type; a later write must
  // have the same type (an int is widened for a float key), else TypeError naming the key and both
  // types. A float vector keeps its length; a string or list must fit the capacity chosen when the key
  // was made (max(256, 2 x the first value's size) bytes, or declareData's).
  void insertData(const std::string& key, const Value& v, const std::string& writer = "");
  // The same, stamped with a time the caller gives (naokit::monotonicMicros time base, stored as
  // given): the log player replaying recorded times.
  void insertData(const std::string& key, const Value& v, const std::string& writer, std::int64_t timestamp_us);
  Value getData(const std::string& key) const;  // KeyError for an unknown or never-written key
  // The value and its info (sequence, timestamp, ...) from one consistent read.
  Value getData(const std::string& key, KeyInfo& info) const;
  std::vector<std::string> getDataList(const std::string& filter = "") const;  // substring filter
  void removeData(const std::string& key);

  // Declares a key without writing it: its type, its payload capacity in bytes (strings, lists,
  // binary: the largest value; float vectors: 4 x the number of floats; ignored for none, bool, int,
  // float) and its writer. Declaring again with the same type, capacity and writer is a no-op.
  void declareData(const std::string& key, ValueType type, std::size_t capacityBytes, const std::string& writer = "",
                   unsigned binaryBuffers = kDefaultBinaryBuffers);

  // Typed handles (resolved once, at init). A writer handle declares the key if absent and claims it
  // for `writer`; a reader handle needs an existing key of that type (KeyError / TypeError).
  template <class T>
  Writer<T> writer(const std::string& key, const std::string& writer);
  template <class T>
  Reader<T> reader(const std::string& key) const;
  FloatVectorWriter floatVectorWriter(const std::string& key, std::size_t count, const std::string& writer);
  FloatVectorReader floatVectorReader(const std::string& key) const;
  BinaryWriter binaryWriter(const std::string& key, std::size_t capacityBytes, const std::string& writer,
                            unsigned buffers = kDefaultBinaryBuffers);
  BinaryReader binaryReader(const std::string& key) const;

  void declareEvent(const std::string& name);
  void raiseEvent(const std::string& name, const Value& v);  // also stores v under the key `name`
  void subscribeToEvent(const std::string& name, const std::string& module, const std::string& method);
  void unsubscribeToEvent(const std::string& name, const std::string& module);
  // Event callbacks run on the subscriber's thread, never the raiser's: raiseEvent queues one
  // EventDelivery per subscriber into that module's mailbox and calls its notifier; the broker
  // drains the mailbox on the module's own thread and calls the method.
  struct EventDelivery {
    std::string event, module, method;
    Value value;
    std::int64_t timestamp_us;
  };
  std::vector<EventDelivery> takeEvents(const std::string& module);
  void setEventNotifier(const std::string& module, std::function<void()> wake);
  std::vector<std::string> eventList() const;                           // declared events (this process)
  std::vector<std::string> subscribers(const std::string& name) const;  // modules subscribed to an event

  std::optional<KeyInfo> info(const std::string& key) const;
  const std::string& instance() const;
  Access access() const;
  // Segment usage, for tools and tests.
  struct Usage {
    std::size_t keys, maxKeys, storageBytes, storageCapacity;
  };
  Usage usage() const;

  struct Impl;

 private:
  explicit Memory(std::unique_ptr<Impl> impl);
  memory_detail::Slot resolve(const std::string& key, ValueType type, const char* what) const;
  memory_detail::Slot claim(const std::string& key, ValueType type, std::size_t capacity, const std::string& writer,
                            unsigned buffers);
  std::unique_ptr<Impl> impl_;
};

}  // namespace naokit
