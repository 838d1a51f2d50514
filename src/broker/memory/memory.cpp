// naokit::Memory: the segment (create, stale detection, attach), the key table, the by-name API
// and events. The typed handles are in handles.cpp; the protocols in access.h.
#include "naokit/memory/memory.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>

#include "broker/memory/access.h"
#include "broker/memory/codec.h"

namespace naokit {

using namespace memory_detail;

namespace memory_detail {

bool processAlive(std::uint32_t pid) {
  if (pid == 0 || pid > static_cast<std::uint32_t>(INT32_MAX)) return false;
  if (kill(static_cast<pid_t>(pid), 0) == 0) return true;
  return errno == EPERM;
}

void lockWord(const Mapping& m, std::uint32_t off, const std::string& key, const char* what) {
  const auto self = static_cast<std::uint32_t>(getpid());
  Word& w = m.word(off);
  std::int64_t start = 0;
  for (unsigned n = 0;; ++n) {
    std::uint32_t holder = 0;
    if (w.compare_exchange_weak(holder, self, std::memory_order_acquire, std::memory_order_relaxed)) return;
    if (n < 64) {
      cpuRelax();
      continue;
    }
    sched_yield();
    if (n & 63) continue;
    std::int64_t now = monotonicMicros();
    if (!start) {
      start = now;
      continue;
    }
    if (now - start < kStuckMicros) continue;
    holder = w.load(std::memory_order_relaxed);
    if (holder != 0 && holder != self && !processAlive(holder)) {
      if (w.compare_exchange_strong(holder, self, std::memory_order_acquire, std::memory_order_relaxed)) {
        std::fprintf(stderr,
                     "naokit memory: '%s': took over the %s left held by process %u, which is no longer running\n",
                     key.c_str(), what, holder);
        return;
      }
      continue;
    }
    throw MemoryError("'" + key + "': the " + what + " has been held by process " + std::to_string(holder) +
                      " for more than " + std::to_string(kStuckMicros / 1000000) + " s");
  }
}

}  // namespace memory_detail

namespace {

std::string shmName(const std::string& instance) { return "/naokit-" + instance; }

void checkInstanceName(const std::string& instance) {
  if (instance.empty() || instance.size() > Memory::kMaxInstanceLength)
    throw MemoryError("instance name '" + instance + "' must have 1 to " + std::to_string(Memory::kMaxInstanceLength) +
                      " characters");
  for (char c : instance)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.'))
      throw MemoryError("instance name '" + instance + "' may contain only letters, digits, '-', '_' and '.'");
}

void checkKeyName(const std::string& key, const char* what = "key") {
  if (key.empty() || key.size() > Memory::kMaxKeyLength)
    throw KeyError(std::string(what) + " name '" + key + "' must have 1 to " + std::to_string(Memory::kMaxKeyLength) +
                   " bytes (it has " + std::to_string(key.size()) + ")");
  std::size_t nul = key.find('\0');
  if (nul != std::string::npos)
    throw KeyError(std::string(what) + " name '" + key.substr(0, nul) + "...' contains a NUL byte at offset " +
                   std::to_string(nul));
}

void checkWriterName(const std::string& writer, const std::string& key) {
  if (writer.size() > Memory::kMaxWriterLength)
    throw KeyError("key '" + key + "': writer name '" + writer + "' is longer than " +
                   std::to_string(Memory::kMaxWriterLength) + " bytes");
}

std::string writerLabel(const std::string& w) { return w.empty() ? "(unnamed writer)" : "'" + w + "'"; }

// Start time of a process in clock ticks after boot (/proc/PID/stat field 22). Read through
// /proc/PID/task/PID/stat, which is the same number natively; qemu-user fakes /proc/self/stat and
// /proc/<own pid>/stat for the emulated process but passes this path through to the kernel, so
// every process, emulated or not, reads the kernel's figure.
std::optional<std::uint64_t> processStartTime(std::uint32_t pid) {
  std::ifstream f("/proc/" + std::to_string(pid) + "/task/" + std::to_string(pid) + "/stat");
  std::string line;
  if (!f || !std::getline(f, line)) return std::nullopt;
  std::size_t close = line.rfind(')');  // the command name may contain spaces and parentheses
  if (close == std::string::npos) return std::nullopt;
  std::istringstream rest(line.substr(close + 1));
  std::string field;
  for (int i = 3; i <= 22; ++i)
    if (!(rest >> field)) return std::nullopt;
  try {
    return std::stoull(field);
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

enum class Owner { Alive, Dead, PidReused, NotNaokit };

struct OwnerCheck {
  Owner owner;
  std::uint32_t pid = 0;
};

// Who owns an existing segment. A creator writes the magic, its pid and start time right after
// sizing the segment; a segment too short or without the magic is given a quarter of a second to
// become one (a broker starting at this very moment) before it counts as not naokit's.
OwnerCheck inspectOwner(int fd) {
  for (int tries = 0;; ++tries) {
    struct stat st {};
    if (fstat(fd, &st) == 0 && st.st_size >= static_cast<off_t>(kHeaderBytes)) {
      void* p = mmap(nullptr, kHeaderBytes, PROT_READ, MAP_SHARED, fd, 0);
      if (p != MAP_FAILED) {
        Mapping h;
        h.base = static_cast<std::uint8_t*>(p);
        h.bytes = kHeaderBytes;
        std::uint32_t magic = h.word(hdr::kMagicOff).load(std::memory_order_acquire);
        OwnerCheck r{Owner::NotNaokit, h.get(hdr::kOwnerPid)};
        std::uint64_t start = h.get64(hdr::kOwnerStartLo);
        munmap(p, kHeaderBytes);
        if (magic == kMagic) {
          if (!processAlive(r.pid)) {
            r.owner = Owner::Dead;
          } else {
            std::optional<std::uint64_t> now = processStartTime(r.pid);
            // Alive with an unreadable start time (another user's /proc): take it as alive.
            r.owner = (!now || *now == start) ? Owner::Alive : Owner::PidReused;
          }
          return r;
        }
      }
    }
    if (tries >= 25) return {Owner::NotNaokit, 0};
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

std::string errnoText() { return std::strerror(errno); }

}  // namespace

// ---- Impl ----------------------------------------------------------------------------------

struct Memory::Impl {
  Mapping map;
  int fd = -1;
  bool creator = false;
  std::uint32_t creatorPid = 0;
  std::string instance;
  Access access = Access::ReadOnly;
  std::uint32_t slots = 0, tableOff = 0, storageOff = 0, storageCap = 0, maxKeys = 0;

  std::mutex tableMutex;  // this process's table changes, before the segment lock

  mutable std::mutex eventMutex;
  std::set<std::string> events;
  std::map<std::string, std::map<std::string, std::string>> subscriptions;  // event -> module -> method
  std::map<std::string, std::vector<EventDelivery>> mailboxes;
  std::map<std::string, std::function<void()>> notifiers;

  ~Impl() {
    if (map.base) munmap(map.base, map.bytes);
    if (fd >= 0) close(fd);
  }

  // A key's definition, read consistently under the entry's seqlock.
  struct Meta {
    bool live = false;
    std::uint32_t generation = 0, type = 0, capacity = 0, storage = 0, buffers = 0;
    std::uint32_t writerLen = 0;
    char writer[ent::kWriterMax] = {};
    std::string writerName() const { return std::string(writer, writerLen); }
    bool writerIs(const std::string& w) const {
      return w.size() == writerLen && !std::memcmp(w.data(), writer, writerLen);
    }
  };

  static std::uint32_t hash(const std::string& s) {
    std::uint32_t h = 2166136261u;  // FNV-1a
    for (unsigned char c : s) h = (h ^ c) * 16777619u;
    return h;
  }

  std::uint32_t entryOff(std::uint32_t i) const { return tableOff + i * kEntryBytes; }

  // Lock-free lookup: names are never taken out of the table (a removed key keeps its entry), so a
  // name lives before the first empty entry of its probe sequence.
  std::optional<std::uint32_t> find(const std::string& key) const {
    std::uint32_t h = hash(key);
    for (std::uint32_t k = 0; k < slots; ++k) {
      std::uint32_t e = entryOff((h + k) & (slots - 1));
      if (map.word(e + ent::kClaimed).load(std::memory_order_acquire) == 0) return std::nullopt;
      if (map.get(e + ent::kNameLen) == key.size() && !std::memcmp(map.base + e + ent::kName, key.data(), key.size()))
        return e;
    }
    return std::nullopt;
  }

  Meta readMeta(std::uint32_t e, const std::string& key) const {
    Meta m;
    const Word& seq = map.word(e + ent::kMetaSeq);
    Backoff b("a change of its definition", key);
    for (;;) {
      std::uint32_t c1 = seq.load(std::memory_order_acquire);
      if (c1 & 1u) {
        b.pause();
        continue;
      }
      m.generation = map.get(e + ent::kGeneration);
      m.live = map.get(e + ent::kLive) == 1;
      m.type = map.get(e + ent::kType);
      m.capacity = map.get(e + ent::kCapacity);
      m.storage = map.get(e + ent::kStorage);
      m.buffers = map.get(e + ent::kBuffers);
      m.writerLen = std::min<std::uint32_t>(map.get(e + ent::kWriterLen), Memory::kMaxWriterLength);
      loadBytes(map, e + ent::kWriter, m.writer, ent::kWriterMax);
      std::atomic_thread_fence(std::memory_order_acquire);
      if (seq.load(std::memory_order_relaxed) == c1) return m;
      b.pause();
    }
  }

  // Under the segment lock (one mutator at a time).
  void writeMeta(std::uint32_t e, const Meta& m) const {
    Word& seq = map.word(e + ent::kMetaSeq);
    std::uint32_t c = seq.load(std::memory_order_relaxed);
    seq.store(c + 1, std::memory_order_relaxed);
    std::atomic_thread_fence(std::memory_order_release);
    map.set(e + ent::kGeneration, m.generation);
    map.set(e + ent::kLive, m.live ? 1 : 0);
    map.set(e + ent::kType, m.type);
    map.set(e + ent::kCapacity, m.capacity);
    map.set(e + ent::kStorage, m.storage);
    map.set(e + ent::kBuffers, m.buffers);
    map.set(e + ent::kWriterLen, m.writerLen);
    storeBytes(map, e + ent::kWriter, m.writer, ent::kWriterMax);
    seq.store(c + 2, std::memory_order_release);
  }

  // A handle's view of a live key; the storage range is checked against the segment (a corrupt
  // segment gives a MemoryError, never a read outside the mapping).
  Slot slot(std::uint32_t e, const Meta& m, const std::string& key) const {
    Slot s;
    s.map = const_cast<Mapping*>(&map);
    s.base = map.base;
    s.entry = e;
    s.storage = m.storage;
    s.capacity = m.capacity;
    s.buffers = m.buffers;
    s.generation = m.generation;
    s.key = key;
    std::uint64_t bytes = m.buffers ? binaryStorageBytes(m.capacity, m.buffers) : smallStorageBytes(m.capacity);
    if (m.storage < storageOff || m.storage % 4 ||
        m.storage + bytes > static_cast<std::uint64_t>(storageOff) + storageCap ||
        m.type > static_cast<std::uint32_t>(ValueType::List) || m.buffers > Memory::kMaxBinaryBuffers ||
        (m.buffers == 0) != (m.type != static_cast<std::uint32_t>(ValueType::Binary)))
      throw MemoryError("instance '" + instance + "': key '" + key + "' has a corrupt table entry at byte " +
                        std::to_string(e));
    return s;
  }

  void checkWritable(const char* what) const {
    if (access != Access::ReadWrite)
      throw MemoryError(std::string(what) + ": instance '" + instance + "' is attached read-only");
  }

  struct TableLock {
    Impl& i;
    std::lock_guard<std::mutex> g;
    TableLock(Impl& impl, const std::string& key) : i(impl), g(impl.tableMutex) {
      lockWord(i.map, hdr::kLock, key, "segment lock");
    }
    ~TableLock() { unlockWord(i.map, hdr::kLock); }
  };

  std::uint32_t claimEntry(const std::string& key) {
    std::uint32_t h = hash(key);
    for (std::uint32_t k = 0; k < slots; ++k) {
      std::uint32_t e = entryOff((h + k) & (slots - 1));
      if (map.word(e + ent::kClaimed).load(std::memory_order_acquire) == 0) {
        if (map.get(hdr::kKeysClaimed) >= maxKeys)
          throw MemoryError("instance '" + instance + "': the key table is full (" + std::to_string(maxKeys) +
                            " keys, removed ones included) and cannot take key '" + key + "'");
        std::memset(map.base + e + ent::kName, 0, ent::kNameMax);
        std::memcpy(map.base + e + ent::kName, key.data(), key.size());
        map.set(e + ent::kNameLen, static_cast<std::uint32_t>(key.size()));
        map.word(e + ent::kClaimed).store(1, std::memory_order_release);
        map.set(hdr::kKeysClaimed, map.get(hdr::kKeysClaimed) + 1);
        return e;
      }
      if (map.get(e + ent::kNameLen) == key.size() && !std::memcmp(map.base + e + ent::kName, key.data(), key.size()))
        return e;
    }
    throw MemoryError("instance '" + instance + "': the key table is full; cannot take key '" + key + "'");
  }

  // Bump allocation of `bytes` at a segment offset that is `phase` modulo kPage (phase 0: anywhere;
  // every allocation is a multiple of kAlign, so offsets stay kAlign-aligned).
  std::uint32_t allocate(std::uint32_t bytes, const std::string& key, std::uint32_t phase = 0) {
    std::uint32_t used = map.get(hdr::kStorageUsed);
    std::uint32_t pad = phase ? (phase - (storageOff + used) % kPage + kPage) % kPage : 0;
    std::uint64_t need = static_cast<std::uint64_t>(bytes) + pad;
    if (need > storageCap - used)
      throw MemoryError("instance '" + instance + "': value storage is full: key '" + key + "' needs " +
                        std::to_string(need) + " bytes, " + std::to_string(storageCap - used) + " of " +
                        std::to_string(storageCap) + " are free");
    map.set(hdr::kStorageUsed, used + static_cast<std::uint32_t>(need));
    return storageOff + used + pad;
  }

  // Declares `key` with a type, payload capacity, writer and buffer count, or checks that it already
  // is so declared (an existing binary or string key may be larger than asked for).
  Slot define(const std::string& key, ValueType type, std::uint32_t capacity, const std::string& writer,
              std::uint32_t buffers) {
    TableLock lock(*this, key);
    std::uint32_t e = claimEntry(key);
    Meta m = readMeta(e, key);
    auto t = static_cast<std::uint32_t>(type);
    if (m.live) {
      if (m.type != t)
        throw TypeError("key '" + key + "' holds " + toString(static_cast<ValueType>(m.type)) + ", not " +
                        toString(type));
      if (!m.writerIs(writer))
        throw KeyError("key '" + key + "' is written by " + writerLabel(m.writerName()) + "; " + writerLabel(writer) +
                       " may not write it too (one writer per key)");
      if (type == ValueType::FloatVector && m.capacity != capacity)
        throw TypeError("key '" + key + "' holds " + std::to_string(m.capacity / 4) + " floats, not " +
                        std::to_string(capacity / 4));
      if (m.capacity < capacity)
        throw MemoryError("key '" + key + "' was declared with a capacity of " + std::to_string(m.capacity) +
                          " bytes, less than the " + std::to_string(capacity) + " asked for now");
      if (type == ValueType::Binary && m.buffers != buffers)
        throw MemoryError("key '" + key + "' was declared with " + std::to_string(m.buffers) + " buffers, not " +
                          std::to_string(buffers));
      return slot(e, m, key);
    }
    // New, or removed before: reuse the old storage if it is of the same kind and large enough.
    bool binary = type == ValueType::Binary;
    bool reuse =
        m.storage != 0 && (m.buffers != 0) == binary && m.capacity >= capacity && (!binary || m.buffers == buffers);
    Meta n;
    n.live = true;
    n.generation = m.generation + 1;
    n.type = t;
    n.buffers = binary ? buffers : 0;
    n.writerLen = static_cast<std::uint32_t>(writer.size());
    std::memcpy(n.writer, writer.data(), writer.size());
    bool exact = type == ValueType::FloatVector || type == ValueType::Bool || type == ValueType::Int ||
                 type == ValueType::Float || type == ValueType::None;
    if (reuse) {
      n.storage = m.storage;
      n.capacity = (exact && !binary) ? capacity : m.capacity;
    } else {
      std::uint32_t bytes = binary ? binaryStorageBytes(capacity, buffers) : smallStorageBytes(capacity);
      n.storage = allocate(bytes, key, binary && pageAligned(capacity) ? kPagePhase : 0);
      n.capacity = capacity;
      // Fresh storage is zero (the segment was sized with ftruncate and is never reused by another key).
      if (binary) {
        map.set(n.storage + bv::kCurrent, bv::kNone);
        map.set(n.storage + bv::kCount, buffers);
        map.set(n.storage + bv::kStride, binaryStride(capacity));
      }
    }
    writeMeta(e, n);
    map.word(hdr::kChanges).fetch_add(1, std::memory_order_release);
    return slot(e, n, key);
  }

  void remove(const std::string& key) {
    TableLock lock(*this, key);
    std::optional<std::uint32_t> e = find(key);
    Meta m;
    if (e) m = readMeta(*e, key);
    if (!e || !m.live) throw KeyError("removeData: unknown key '" + key + "'");
    m.live = false;
    m.generation += 1;
    writeMeta(*e, m);
    map.word(hdr::kChanges).fetch_add(1, std::memory_order_release);
  }

  // A live key's slot and definition, or nullopt.
  std::optional<std::pair<Slot, Meta>> lookup(const std::string& key) const {
    std::optional<std::uint32_t> e = find(key);
    if (!e) return std::nullopt;
    Meta m = readMeta(*e, key);
    if (!m.live) return std::nullopt;
    return std::make_pair(slot(*e, m, key), m);
  }

  // Reads a live key into a Value; false if it was never written under this definition.
  bool read(const Slot& s, ValueType type, Value& out, Stamp& stamp, std::uint32_t& bytes) const {
    if (type == ValueType::Binary) {
      Binary b;
      if (access == Access::ReadWrite) {
        std::uint32_t i = holdNewest(map, s);
        if (i == bv::kNone) return false;
        std::uint32_t off = bufferOff(s, i);
        bool ours = map.get(off + bv::kGen) == s.generation;
        if (ours) {
          std::uint32_t n = std::min(map.get(off + bv::kSize), s.capacity);
          b.bytes.assign(map.base + off + bv::kBufHeader, map.base + off + bv::kBufHeader + n);
          stamp.sequence = map.get64(off + bv::kSequenceLo);
          stamp.timestamp_us = static_cast<std::int64_t>(map.get64(off + bv::kTimeLo));
        }
        releaseBuffer(map, off + bv::kReaders);
        if (!ours) return false;
      } else if (!copyNewestBinary(map, s, b.bytes, stamp)) {
        return false;
      }
      bytes = static_cast<std::uint32_t>(b.bytes.size());
      out = Value(std::move(b));
      return true;
    }
    std::vector<std::uint8_t> buf(s.capacity);
    std::uint32_t n = 0;
    if (!readSmall(map, s, stamp, n, [&](const std::uint8_t* p, std::uint32_t k) { payloadCopyOut(buf.data(), p, k); }))
      return false;
    bytes = n;
    auto u32 = [&]() {
      std::uint32_t v = 0;
      std::memcpy(&v, buf.data(), std::min<std::size_t>(4, n));
      return v;
    };
    switch (type) {
      case ValueType::None:
        out = Value();
        break;
      case ValueType::Bool:
        out = Value(u32() != 0);
        break;
      case ValueType::Int:
        out = Value(static_cast<std::int32_t>(u32()));
        break;
      case ValueType::Float: {
        std::uint32_t u = u32();
        float f;
        std::memcpy(&f, &u, 4);
        out = Value(f);
        break;
      }
      case ValueType::String:
        out = Value(std::string(reinterpret_cast<const char*>(buf.data()), n));
        break;
      case ValueType::FloatVector: {
        std::vector<float> f(n / 4);
        std::memcpy(f.data(), buf.data(), f.size() * 4);
        out = Value(std::move(f));
        break;
      }
      case ValueType::List:
        out = decodeValue(buf.data(), n, s.key);
        break;
      case ValueType::Binary:
        break;
    }
    return true;
  }
};

// ---- Payload of a Value for a key of a given type --------------------------------------------

namespace {

// Default capacity of a new key made by insertData from its first value.
std::uint32_t defaultCapacity(const Value& v, std::size_t encoded) {
  switch (v.type()) {
    case ValueType::None:
      return 0;
    case ValueType::Bool:
    case ValueType::Int:
    case ValueType::Float:
      return 4;
    case ValueType::FloatVector:
      return static_cast<std::uint32_t>(v.asFloatVector().size() * 4);
    case ValueType::Binary:
      return static_cast<std::uint32_t>(std::max<std::size_t>(1, v.asBinary().bytes.size()));
    case ValueType::String:
    case ValueType::List:
      return static_cast<std::uint32_t>(
          std::min<std::size_t>(Memory::kMaxSmallValueBytes, std::max<std::size_t>(256, 2 * encoded)));
  }
  return 0;
}

constexpr std::size_t kMaxBinaryBytes = 16u << 20;

void checkCapacity(const std::string& key, ValueType type, std::size_t capacity) {
  std::size_t limit = type == ValueType::Binary ? kMaxBinaryBytes : Memory::kMaxSmallValueBytes;
  if (capacity > limit)
    throw MemoryError("key '" + key + "': a " + toString(type) + " value of " + std::to_string(capacity) +
                      " bytes exceeds the limit of " + std::to_string(limit) + " bytes");
  if (type == ValueType::FloatVector && capacity % 4)
    throw MemoryError("key '" + key + "': a float vector's capacity must be a multiple of 4 bytes");
  if (type == ValueType::Binary && capacity == 0) throw MemoryError("key '" + key + "': a binary key needs a capacity");
}

}  // namespace

// ---- Memory --------------------------------------------------------------------------------

Memory::Memory(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

Memory::~Memory() {
  if (impl_ && impl_->creator && static_cast<std::uint32_t>(getpid()) == impl_->creatorPid)
    shm_unlink(shmName(impl_->instance).c_str());
}

std::unique_ptr<Memory> Memory::create(const Options& o) {
  checkInstanceName(o.instance);
  if (o.maxKeys < 1 || o.maxKeys > (1u << 20))
    throw MemoryError("instance '" + o.instance + "': maxKeys must be 1 to 1048576, not " + std::to_string(o.maxKeys));
  if (o.capacityBytes < 4096 || o.capacityBytes > (1u << 30))
    throw MemoryError("instance '" + o.instance + "': capacityBytes must be 4 KiB to 1 GiB, not " +
                      std::to_string(o.capacityBytes));
  std::uint32_t slots = 1;
  while (slots < 2 * o.maxKeys) slots <<= 1;
  const std::uint32_t tableOff = kHeaderBytes;
  const std::uint32_t storageOff = tableOff + slots * kEntryBytes;
  const std::uint32_t storageCap = roundUp(static_cast<std::uint32_t>(o.capacityBytes), kAlign);
  const std::uint32_t total = storageOff + storageCap;
  const std::string name = shmName(o.instance);

  int fd = -1;
  for (int attempt = 0; fd < 0; ++attempt) {
    fd = shm_open(name.c_str(), O_RDWR | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
    if (fd >= 0) break;
    if (errno != EEXIST || attempt >= 3)
      throw MemoryError("instance '" + o.instance + "': cannot create shared memory " + name + ": " + errnoText());
    int old = shm_open(name.c_str(), O_RDONLY | O_CLOEXEC, 0);
    if (old < 0) continue;  // unlinked meanwhile: try again
    OwnerCheck c = inspectOwner(old);
    close(old);
    switch (c.owner) {
      case Owner::Alive:
        throw MemoryError("instance '" + o.instance + "' is in use: its blackboard " + name +
                          " belongs to running process " + std::to_string(c.pid) +
                          (c.pid == static_cast<std::uint32_t>(getpid()) ? " (this process)" : "") +
                          "; stop that broker or choose another instance name");
      case Owner::Dead:
        std::fprintf(stderr, "naokit memory: replacing stale blackboard %s: its broker (pid %u) is no longer running\n",
                     name.c_str(), c.pid);
        break;
      case Owner::PidReused:
        std::fprintf(stderr,
                     "naokit memory: replacing stale blackboard %s: its broker (pid %u) has exited and the pid now "
                     "belongs to another process\n",
                     name.c_str(), c.pid);
        break;
      case Owner::NotNaokit:
        std::fprintf(stderr, "naokit memory: replacing %s: it is not a naokit blackboard (no valid header)\n",
                     name.c_str());
        break;
    }
    shm_unlink(name.c_str());
  }

  auto impl = std::make_unique<Impl>();
  impl->fd = fd;
  impl->instance = o.instance;
  impl->access = Access::ReadWrite;
  if (ftruncate(fd, total) != 0) {
    std::string err = errnoText();
    shm_unlink(name.c_str());
    throw MemoryError("instance '" + o.instance + "': cannot size " + name + " to " + std::to_string(total) +
                      " bytes: " + err);
  }
  void* p = mmap(nullptr, total, PROT_READ | PROT_WRITE, MAP_SHARED, fd, 0);
  if (p == MAP_FAILED) {
    std::string err = errnoText();
    shm_unlink(name.c_str());
    throw MemoryError("instance '" + o.instance + "': cannot map " + name + ": " + err);
  }
  impl->creator = true;
  impl->creatorPid = static_cast<std::uint32_t>(getpid());
  Mapping& m = impl->map;
  m.base = static_cast<std::uint8_t*>(p);
  m.bytes = total;
  m.writable = true;
  m.instance = o.instance;
  std::uint64_t start = processStartTime(impl->creatorPid).value_or(0);
  m.set(hdr::kOwnerPid, impl->creatorPid);
  m.set64(hdr::kOwnerStartLo, start);
  m.set(hdr::kVersion, kLayoutVersion);
  m.word(hdr::kMagicOff).store(kMagic, std::memory_order_release);
  m.set(hdr::kSegmentBytes, total);
  m.set(hdr::kMaxKeys, static_cast<std::uint32_t>(o.maxKeys));
  m.set(hdr::kTableSlots, slots);
  m.set(hdr::kTableOff, tableOff);
  m.set(hdr::kEntryBytes, kEntryBytes);
  m.set(hdr::kStorageOff, storageOff);
  m.set(hdr::kStorageCapacity, storageCap);
  m.set(hdr::kStorageUsed, 0);
  m.set(hdr::kLock, 0);
  m.set(hdr::kKeysClaimed, 0);
  m.set(hdr::kChanges, 0);
  m.set(hdr::kInstanceLen, static_cast<std::uint32_t>(o.instance.size()));
  std::memcpy(m.base + hdr::kInstance, o.instance.data(), o.instance.size());
  m.word(hdr::kState).store(1, std::memory_order_release);
  impl->slots = slots;
  impl->tableOff = tableOff;
  impl->storageOff = storageOff;
  impl->storageCap = storageCap;
  impl->maxKeys = static_cast<std::uint32_t>(o.maxKeys);
  return std::unique_ptr<Memory>(new Memory(std::move(impl)));
}

std::unique_ptr<Memory> Memory::attach(const std::string& instance, Access a) {
  checkInstanceName(instance);
  const std::string name = shmName(instance);
  int fd = shm_open(name.c_str(), (a == Access::ReadWrite ? O_RDWR : O_RDONLY) | O_CLOEXEC, 0);
  if (fd < 0) {
    if (errno == ENOENT)
      throw MemoryError("no naokit broker instance '" + instance + "' is running (no shared memory " + name + ")");
    throw MemoryError("instance '" + instance + "': cannot open " + name + ": " + errnoText());
  }
  auto impl = std::make_unique<Impl>();
  impl->fd = fd;
  impl->instance = instance;
  impl->access = a;
  OwnerCheck c = inspectOwner(fd);
  if (c.owner == Owner::NotNaokit)
    throw MemoryError("instance '" + instance + "': " + name + " is not a naokit blackboard (no valid header)");
  if (c.owner != Owner::Alive)
    throw MemoryError("instance '" + instance + "': the broker that made " + name + " (pid " + std::to_string(c.pid) +
                      ") is no longer running; the segment is stale (the next broker replaces it)");
  struct stat st {};
  fstat(fd, &st);
  void* hp = mmap(nullptr, kHeaderBytes, PROT_READ, MAP_SHARED, fd, 0);
  if (hp == MAP_FAILED) throw MemoryError("instance '" + instance + "': cannot map " + name + ": " + errnoText());
  Mapping h;
  h.base = static_cast<std::uint8_t*>(hp);
  // The creator marks the header ready last; give a broker that is starting a moment to finish.
  for (int i = 0; i < 100 && h.word(hdr::kState).load(std::memory_order_acquire) != 1; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  std::uint32_t state = h.word(hdr::kState).load(std::memory_order_acquire);
  std::uint32_t version = h.get(hdr::kVersion), total = h.get(hdr::kSegmentBytes), slots = h.get(hdr::kTableSlots);
  std::uint32_t tableOff = h.get(hdr::kTableOff), entryBytes = h.get(hdr::kEntryBytes);
  std::uint32_t storageOff = h.get(hdr::kStorageOff), storageCap = h.get(hdr::kStorageCapacity);
  std::uint32_t maxKeys = h.get(hdr::kMaxKeys);
  munmap(hp, kHeaderBytes);
  if (version != kLayoutVersion)
    throw MemoryError("instance '" + instance + "': " + name + " has layout version " + std::to_string(version) +
                      ", this program reads version " + std::to_string(kLayoutVersion));
  if (state != 1) throw MemoryError("instance '" + instance + "': " + name + " is still being set up by its broker");
  bool ok = total == static_cast<std::uint64_t>(st.st_size) && slots && !(slots & (slots - 1)) &&
            entryBytes == kEntryBytes && tableOff >= kHeaderBytes &&
            static_cast<std::uint64_t>(tableOff) + static_cast<std::uint64_t>(slots) * kEntryBytes <= storageOff &&
            static_cast<std::uint64_t>(storageOff) + storageCap <= total && maxKeys <= slots;
  if (!ok)
    throw MemoryError("instance '" + instance + "': " + name + " has an inconsistent header (segment " +
                      std::to_string(st.st_size) + " bytes, header says " + std::to_string(total) + ")");
  void* p = mmap(nullptr, total, a == Access::ReadWrite ? PROT_READ | PROT_WRITE : PROT_READ, MAP_SHARED, fd, 0);
  if (p == MAP_FAILED) throw MemoryError("instance '" + instance + "': cannot map " + name + ": " + errnoText());
  Mapping& m = impl->map;
  m.base = static_cast<std::uint8_t*>(p);
  m.bytes = total;
  m.writable = a == Access::ReadWrite;
  m.instance = instance;
  impl->slots = slots;
  impl->tableOff = tableOff;
  impl->storageOff = storageOff;
  impl->storageCap = storageCap;
  impl->maxKeys = maxKeys;
  return std::unique_ptr<Memory>(new Memory(std::move(impl)));
}

bool Memory::running(const std::string& instance) {
  checkInstanceName(instance);
  int fd = shm_open(shmName(instance).c_str(), O_RDONLY | O_CLOEXEC, 0);
  if (fd < 0) return false;
  OwnerCheck c = inspectOwner(fd);
  close(fd);
  return c.owner == Owner::Alive;
}

const std::string& Memory::instance() const { return impl_->instance; }
Memory::Access Memory::access() const { return impl_->access; }

Memory::Usage Memory::usage() const {
  const Mapping& m = impl_->map;
  std::size_t keys = 0;
  for (std::uint32_t i = 0; i < impl_->slots; ++i) {
    std::uint32_t e = impl_->entryOff(i);
    if (m.word(e + ent::kClaimed).load(std::memory_order_acquire) && m.get(e + ent::kLive) == 1) ++keys;
  }
  return {keys, impl_->maxKeys, m.get(hdr::kStorageUsed), impl_->storageCap};
}

void Memory::insertData(const std::string& key, const Value& v, const std::string& writer) {
  insertData(key, v, writer, monotonicMicros());
}

void Memory::insertData(const std::string& key, const Value& v, const std::string& writer, std::int64_t now) {
  impl_->checkWritable(("insertData('" + key + "')").c_str());
  checkKeyName(key);
  checkWriterName(writer, key);
  std::vector<std::uint8_t> encoded;
  std::size_t size = 0;
  switch (v.type()) {
    case ValueType::String:
      size = v.asString().size();
      break;
    case ValueType::List:
      encodeValue(v, encoded);
      size = encoded.size();
      break;
    case ValueType::FloatVector:
      size = v.asFloatVector().size() * 4;
      break;
    case ValueType::Binary:
      size = v.asBinary().bytes.size();
      break;
    default:
      break;
  }
  std::optional<std::pair<Slot, Impl::Meta>> found = impl_->lookup(key);
  Slot s;
  ValueType type;
  if (found) {
    const Impl::Meta& m = found->second;
    if (!m.writerIs(writer))
      throw KeyError("key '" + key + "' is written by " + writerLabel(m.writerName()) + "; " + writerLabel(writer) +
                     " may not write it too (one writer per key)");
    type = static_cast<ValueType>(m.type);
    bool widen = type == ValueType::Float && v.type() == ValueType::Int;
    if (type != v.type() && !widen)
      throw TypeError("key '" + key + "' holds " + toString(type) + ", cannot store " + toString(v.type()));
    s = found->first;
  } else {
    type = v.type();
    std::uint32_t cap = defaultCapacity(v, size);
    checkCapacity(key, type, std::max<std::size_t>(cap, size));
    s = impl_->define(key, type, cap, writer, type == ValueType::Binary ? kDefaultBinaryBuffers : 0);
  }
  const Mapping& m = impl_->map;
  if (type == ValueType::FloatVector && size != s.capacity)
    throw TypeError("key '" + key + "' holds " + std::to_string(s.capacity / 4) + " floats, cannot store " +
                    std::to_string(size / 4));
  if (size > s.capacity)
    throw MemoryError("key '" + key + "': a value of " + std::to_string(size) + " bytes exceeds its capacity of " +
                      std::to_string(s.capacity) + " bytes (declare it larger with declareData)");
  switch (type) {
    case ValueType::None:
      writeSmall<Writing::Shared>(m, s, nullptr, 0, now);
      break;
    case ValueType::Bool: {
      std::uint32_t b = v.asBool() ? 1 : 0;
      writeSmall<Writing::Shared>(m, s, &b, 4, now);
      break;
    }
    case ValueType::Int: {
      std::int32_t i = v.asInt();
      writeSmall<Writing::Shared>(m, s, &i, 4, now);
      break;
    }
    case ValueType::Float: {
      float f = v.asFloat();
      writeSmall<Writing::Shared>(m, s, &f, 4, now);
      break;
    }
    case ValueType::String:
      writeSmall<Writing::Shared>(m, s, v.asString().data(), size, now);
      break;
    case ValueType::FloatVector:
      writeSmall<Writing::Shared>(m, s, v.asFloatVector().data(), size, now);
      break;
    case ValueType::List:
      writeSmall<Writing::Shared>(m, s, encoded.data(), size, now);
      break;
    case ValueType::Binary: {
      std::uint32_t i = binaryReserve(m, s);
      if (size) std::memcpy(m.base + bufferOff(s, i) + bv::kBufHeader, v.asBinary().bytes.data(), size);
      binaryPublish(m, s, i, size, now);
      break;
    }
  }
}

Value Memory::getData(const std::string& key) const {
  KeyInfo info;
  return getData(key, info);
}

Value Memory::getData(const std::string& key, KeyInfo& info) const {
  std::optional<std::pair<Slot, Impl::Meta>> found = impl_->lookup(key);
  if (!found) throw KeyError("getData: unknown key '" + key + "'");
  const Impl::Meta& m = found->second;
  Value out;
  Stamp st;
  std::uint32_t bytes = 0;
  if (!impl_->read(found->first, static_cast<ValueType>(m.type), out, st, bytes))
    throw KeyError("getData: key '" + key + "' has been declared but not written yet");
  info = KeyInfo{key, static_cast<ValueType>(m.type), st.sequence, st.timestamp_us, bytes, m.writerName(), m.capacity};
  return out;
}

std::optional<Memory::KeyInfo> Memory::info(const std::string& key) const {
  std::optional<std::pair<Slot, Impl::Meta>> found = impl_->lookup(key);
  if (!found) return std::nullopt;
  const Slot& s = found->first;
  const Impl::Meta& m = found->second;
  KeyInfo k{key, static_cast<ValueType>(m.type), 0, 0, 0, m.writerName(), m.capacity};
  Stamp st;
  std::uint32_t n = 0;
  if (m.buffers) {
    if (newestBinaryStamp(impl_->map, s, st, n)) {
      k.sequence = st.sequence;
      k.timestamp_us = st.timestamp_us;
      k.bytes = n;
    }
  } else if (readSmall(impl_->map, s, st, n, [](const std::uint8_t*, std::uint32_t) {})) {
    k.sequence = st.sequence;
    k.timestamp_us = st.timestamp_us;
    k.bytes = n;
  }
  return k;
}

std::vector<std::string> Memory::getDataList(const std::string& filter) const {
  std::vector<std::string> out;
  const Mapping& m = impl_->map;
  for (std::uint32_t i = 0; i < impl_->slots; ++i) {
    std::uint32_t e = impl_->entryOff(i);
    if (m.word(e + ent::kClaimed).load(std::memory_order_acquire) == 0) continue;
    std::uint32_t len = std::min<std::uint32_t>(m.get(e + ent::kNameLen), kMaxKeyLength);
    std::string name(reinterpret_cast<const char*>(m.base + e + ent::kName), len);
    if (!impl_->readMeta(e, name).live) continue;
    if (filter.empty() || name.find(filter) != std::string::npos) out.push_back(std::move(name));
  }
  std::sort(out.begin(), out.end());
  return out;
}

void Memory::removeData(const std::string& key) {
  impl_->checkWritable(("removeData('" + key + "')").c_str());
  impl_->remove(key);
}

void Memory::declareData(const std::string& key, ValueType type, std::size_t capacityBytes, const std::string& writer,
                         unsigned binaryBuffers) {
  claim(key, type, capacityBytes, writer, binaryBuffers);
}

memory_detail::Slot Memory::claim(const std::string& key, ValueType type, std::size_t capacity,
                                  const std::string& writer, unsigned buffers) {
  impl_->checkWritable(("declaring key '" + key + "'").c_str());
  checkKeyName(key);
  checkWriterName(writer, key);
  switch (type) {
    case ValueType::None:
      capacity = 0;
      break;
    case ValueType::Bool:
    case ValueType::Int:
    case ValueType::Float:
      capacity = 4;
      break;
    default:
      break;
  }
  checkCapacity(key, type, capacity);
  if (type == ValueType::Binary && (buffers < 2 || buffers > kMaxBinaryBuffers))
    throw MemoryError("key '" + key + "': a binary key needs 2 to " + std::to_string(kMaxBinaryBuffers) +
                      " buffers, not " + std::to_string(buffers));
  return impl_->define(key, type, static_cast<std::uint32_t>(capacity), writer,
                       type == ValueType::Binary ? buffers : 0);
}

memory_detail::Slot Memory::resolve(const std::string& key, ValueType type, const char* what) const {
  std::optional<std::pair<Slot, Impl::Meta>> found = impl_->lookup(key);
  if (!found) throw KeyError(std::string(what) + ": unknown key '" + key + "'");
  auto t = static_cast<ValueType>(found->second.type);
  if (t != type)
    throw TypeError(std::string(what) + ": key '" + key + "' holds " + toString(t) + ", not " + toString(type));
  return found->first;
}

// ---- Typed handle factories ------------------------------------------------------------------

namespace {
template <class T>
constexpr ValueType typeOf() {
  if constexpr (std::is_same_v<T, bool>) return ValueType::Bool;
  if constexpr (std::is_same_v<T, std::int32_t>) return ValueType::Int;
  if constexpr (std::is_same_v<T, float>) return ValueType::Float;
  if constexpr (std::is_same_v<T, std::string>) return ValueType::String;
}
}  // namespace

template <class T>
Writer<T> Memory::writer(const std::string& key, const std::string& writerName) {
  Writer<T> w;
  std::optional<std::pair<Slot, Impl::Meta>> found = impl_->lookup(key);
  std::size_t cap = typeOf<T>() == ValueType::String ? 256 : 4;
  if (found && found->second.type == static_cast<std::uint32_t>(typeOf<T>())) cap = found->second.capacity;
  w.s_ = claim(key, typeOf<T>(), cap, writerName, 0);
  return w;
}

template <class T>
Reader<T> Memory::reader(const std::string& key) const {
  Reader<T> r;
  r.s_ = resolve(key, typeOf<T>(), "reader");
  return r;
}

template Writer<bool> Memory::writer<bool>(const std::string&, const std::string&);
template Writer<std::int32_t> Memory::writer<std::int32_t>(const std::string&, const std::string&);
template Writer<float> Memory::writer<float>(const std::string&, const std::string&);
template Writer<std::string> Memory::writer<std::string>(const std::string&, const std::string&);
template Reader<bool> Memory::reader<bool>(const std::string&) const;
template Reader<std::int32_t> Memory::reader<std::int32_t>(const std::string&) const;
template Reader<float> Memory::reader<float>(const std::string&) const;
template Reader<std::string> Memory::reader<std::string>(const std::string&) const;

FloatVectorWriter Memory::floatVectorWriter(const std::string& key, std::size_t count, const std::string& writer) {
  if (count == 0) throw MemoryError("floatVectorWriter: key '" + key + "' needs at least one float");
  FloatVectorWriter w;
  w.s_ = claim(key, ValueType::FloatVector, count * 4, writer, 0);
  return w;
}

FloatVectorReader Memory::floatVectorReader(const std::string& key) const {
  FloatVectorReader r;
  r.s_ = resolve(key, ValueType::FloatVector, "floatVectorReader");
  return r;
}

BinaryWriter Memory::binaryWriter(const std::string& key, std::size_t capacityBytes, const std::string& writer,
                                  unsigned buffers) {
  BinaryWriter w;
  w.s_ = claim(key, ValueType::Binary, capacityBytes, writer, buffers);
  return w;
}

BinaryReader Memory::binaryReader(const std::string& key) const {
  BinaryReader r;
  r.s_ = resolve(key, ValueType::Binary, "binaryReader");
  r.readOnly_ = impl_->access == Access::ReadOnly;
  return r;
}

// ---- Events ----------------------------------------------------------------------------------

void Memory::declareEvent(const std::string& name) {
  checkKeyName(name, "event");
  std::lock_guard<std::mutex> g(impl_->eventMutex);
  impl_->events.insert(name);
}

void Memory::raiseEvent(const std::string& name, const Value& v) {
  impl_->checkWritable(("raiseEvent('" + name + "')").c_str());
  std::vector<std::function<void()>> wake;
  {
    std::lock_guard<std::mutex> g(impl_->eventMutex);
    if (!impl_->events.count(name))
      throw KeyError("raiseEvent: event '" + name + "' was not declared (declareEvent first)");
    // The event's key takes each raised value; a value of another type or larger than the key's
    // capacity redefines the key.
    try {
      insertData(name, v, "");
    } catch (const TypeError&) {
      removeData(name);
      insertData(name, v, "");
    } catch (const MemoryError&) {
      if (!info(name)) throw;
      removeData(name);
      insertData(name, v, "");
    }
    std::int64_t now = monotonicMicros();
    auto it = impl_->subscriptions.find(name);
    if (it != impl_->subscriptions.end()) {
      for (const auto& [module, method] : it->second) {
        impl_->mailboxes[module].push_back(EventDelivery{name, module, method, v, now});
        auto n = impl_->notifiers.find(module);
        if (n != impl_->notifiers.end() && n->second) wake.push_back(n->second);
      }
    }
  }
  for (auto& w : wake) {
    try {
      w();
    } catch (const std::exception& e) {
      std::fprintf(stderr, "naokit memory: a notifier for event '%s' threw: %s\n", name.c_str(), e.what());
    }
  }
}

void Memory::subscribeToEvent(const std::string& name, const std::string& module, const std::string& method) {
  if (module.empty()) throw KeyError("subscribeToEvent('" + name + "'): empty module name");
  if (method.empty()) throw KeyError("subscribeToEvent('" + name + "', '" + module + "'): empty method name");
  std::lock_guard<std::mutex> g(impl_->eventMutex);
  if (!impl_->events.count(name))
    throw KeyError("subscribeToEvent: module '" + module + "' subscribes to undeclared event '" + name + "'");
  impl_->subscriptions[name][module] = method;
}

void Memory::unsubscribeToEvent(const std::string& name, const std::string& module) {
  std::lock_guard<std::mutex> g(impl_->eventMutex);
  if (!impl_->events.count(name)) throw KeyError("unsubscribeToEvent: undeclared event '" + name + "'");
  auto it = impl_->subscriptions.find(name);
  if (it == impl_->subscriptions.end() || !it->second.erase(module))
    throw KeyError("unsubscribeToEvent: module '" + module + "' is not subscribed to event '" + name + "'");
}

std::vector<Memory::EventDelivery> Memory::takeEvents(const std::string& module) {
  std::lock_guard<std::mutex> g(impl_->eventMutex);
  std::vector<EventDelivery> out;
  auto it = impl_->mailboxes.find(module);
  if (it != impl_->mailboxes.end()) out.swap(it->second);
  return out;
}

void Memory::setEventNotifier(const std::string& module, std::function<void()> wake) {
  std::lock_guard<std::mutex> g(impl_->eventMutex);
  if (wake)
    impl_->notifiers[module] = std::move(wake);
  else
    impl_->notifiers.erase(module);
}

std::vector<std::string> Memory::eventList() const {
  std::lock_guard<std::mutex> g(impl_->eventMutex);
  return {impl_->events.begin(), impl_->events.end()};
}

std::vector<std::string> Memory::subscribers(const std::string& name) const {
  std::lock_guard<std::mutex> g(impl_->eventMutex);
  if (!impl_->events.count(name)) throw KeyError("subscribers: undeclared event '" + name + "'");
  std::vector<std::string> out;
  auto it = impl_->subscriptions.find(name);
  if (it != impl_->subscriptions.end())
    for (const auto& kv : it->second) out.push_back(kv.first);
  return out;
}

}  // namespace naokit
