// Multi-process tests: no torn value over a million checksummed writes with several reader
// processes, held frames that never change, stale segments left by a process that died, a live
// owner in another process, attaching from a forked process, damaged segments.
#include <fcntl.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <functional>
#include <thread>

#include "broker/memory/layout.h"
#include "memory_test_util.h"
#include "naokit/clock.h"
#include "naokit/memory/memory.h"

using naokit::Binary;
using naokit::HeldBinary;
using naokit::KeyError;
using naokit::Memory;
using naokit::MemoryError;
using naokit::Stamp;
using naokit::Value;
using naokit::test::messageOf;
using naokit::test::smallOptions;
using naokit::test::uniqueInstance;
using testing::HasSubstr;

namespace {

// Counts chosen so that each test takes a few seconds at most natively and under ASan. Under qemu
// (the i386 build: every instruction is emulated, about 10-50x slower, and the emulated processes
// share the host's two cores) the torn-value test makes 200,000 writes instead of 1,000,000.
#if defined(__i386__)
constexpr std::uint32_t kJointWrites = 200000;
constexpr std::uint32_t kFrameWrites = 500;
constexpr std::uint64_t kMinConcurrentReads = 2000;
#else
constexpr std::uint32_t kJointWrites = 1000000;
constexpr std::uint32_t kFrameWrites = 3000;
constexpr std::uint64_t kMinConcurrentReads = 20000;
#endif
constexpr int kReaders = 3;

// A child process: runs f, exits 0 if it returned true, 1 if false, 2 with a message on an exception.
// _exit: the child must not run the parent's atexit handlers or unlink the parent's segment.
pid_t forkChild(const std::function<bool()>& f) {
  std::fflush(nullptr);
  pid_t pid = fork();
  if (pid == 0) {
    int code = 1;
    try {
      code = f() ? 0 : 1;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "child %d: %s\n", static_cast<int>(getpid()), e.what());
      code = 2;
    }
    std::fflush(nullptr);
    _exit(code);
  }
  return pid;
}

int waitChild(pid_t pid) {
  int status = 0;
  if (waitpid(pid, &status, 0) != pid) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

struct Pipe {
  int fd[2] = {-1, -1};
  Pipe() { EXPECT_EQ(pipe(fd), 0); }
  ~Pipe() {
    closeRead();
    closeWrite();
  }
  void closeRead() {
    if (fd[0] >= 0) close(fd[0]);
    fd[0] = -1;
  }
  void closeWrite() {
    if (fd[1] >= 0) close(fd[1]);
    fd[1] = -1;
  }
  void put(const void* p, std::size_t n) {
    if (write(fd[1], p, n) != static_cast<ssize_t>(n)) std::perror("pipe write");
  }
  bool get(void* p, std::size_t n) {
    auto* b = static_cast<char*>(p);
    while (n) {
      ssize_t r = read(fd[0], b, n);
      if (r <= 0) return false;
      b += r;
      n -= static_cast<std::size_t>(r);
    }
    return true;
  }
};

// The joint vector of write number i: every element follows from i, the last is a checksum.
std::uint32_t checksum(std::uint32_t i) { return (i * 2654435761u) >> 8; }  // < 2^24: exact as a float
void joints(std::uint32_t i, float* v) {
  i &= 0xffffffu;
  for (std::uint32_t k = 0; k < 25; ++k) v[k] = static_cast<float>((i + k * 1000003u) & 0xffffffu);
  v[25] = static_cast<float>(checksum(i));
}
bool jointsValid(const float* v, std::uint64_t sequence) {
  auto i = static_cast<std::uint32_t>(v[0]);
  for (std::uint32_t k = 0; k < 25; ++k)
    if (v[k] != static_cast<float>((i + k * 1000003u) & 0xffffffu)) return false;
  return v[25] == static_cast<float>(checksum(i)) && ((sequence - 1) & 0xffffffu) == i;
}

inline void cpuRelaxForTest() { asm volatile("" ::: "memory"); }

struct ReaderReport {
  std::uint64_t reads = 0, concurrent = 0, torn = 0, backwards = 0, changes = 0, index = 0;
};

// Shared between the test's processes (an anonymous shared mapping made before fork). The writer
// makes at least kJointWrites writes, and goes on until every reader has seen kMinDistinct different
// values and the unsynchronised control has seen a torn one: proof that reads and writes overlapped
// (on a loaded host the scheduler may otherwise run them one after the other, and a torn-value
// test would prove nothing). It gives up after kOverlapSeconds, and the test fails.
struct Progress {
  std::atomic<std::uint32_t> distinct[kReaders + 1];
  std::atomic<std::uint32_t> controlTorn;
  std::atomic<std::uint32_t> done;  // the last sequence number once the writer has finished, else 0
};
#if defined(__i386__)
constexpr std::uint32_t kMinDistinct = 20;
#else
constexpr std::uint32_t kMinDistinct = 50;
#endif
constexpr int kOverlapSeconds = 30;

// The control: reads the joint vector's payload straight from the segment, word by word (atomic, so
// well-defined) but without the seqlock. It must see torn values, or the test did not overlap reads
// with writes.
class UnsynchronisedReader {
 public:
  UnsynchronisedReader(const std::string& instance, const std::string& key) {
    using namespace naokit::memory_detail;
    fd_ = shm_open(("/naokit-" + instance).c_str(), O_RDONLY, 0);
    struct stat st {};
    fstat(fd_, &st);
    bytes_ = static_cast<std::size_t>(st.st_size);
    m_.base = static_cast<std::uint8_t*>(mmap(nullptr, bytes_, PROT_READ, MAP_SHARED, fd_, 0));
    m_.bytes = bytes_;
    std::uint32_t slots = m_.get(hdr::kTableSlots), table = m_.get(hdr::kTableOff);
    for (std::uint32_t i = 0; i < slots; ++i) {
      std::uint32_t e = table + i * kEntryBytes;
      if (m_.get(e + ent::kNameLen) == key.size() && !std::memcmp(m_.base + e + ent::kName, key.data(), key.size()))
        payload_ = m_.get(e + ent::kStorage) + sv::kPayload;
    }
  }
  ~UnsynchronisedReader() {
    munmap(m_.base, bytes_);
    close(fd_);
  }
  bool found() const { return payload_ != 0; }
  void read(float* v) const { naokit::memory_detail::loadBytes(m_, payload_, v, 26 * 4); }

 private:
  int fd_ = -1;
  std::size_t bytes_ = 0;
  naokit::memory_detail::Mapping m_;
  std::uint32_t payload_ = 0;
};

bool jointsConsistent(const float* v) {  // as jointsValid, without the sequence number
  auto i = static_cast<std::uint32_t>(v[0]);
  for (std::uint32_t k = 0; k < 25; ++k)
    if (v[k] != static_cast<float>((i + k * 1000003u) & 0xffffffu)) return false;
  return v[25] == static_cast<float>(checksum(i));
}

}  // namespace

TEST(Processes, NoReaderEverSeesATornJointVector) {
  const std::string name = uniqueInstance("torn");
  auto m = Memory::create(smallOptions(name));
  m->floatVectorWriter("Device/Joints", 26, "Motion");  // declared by the broker, written by a child
  void* shared = mmap(nullptr, sizeof(Progress), PROT_READ | PROT_WRITE, MAP_SHARED | MAP_ANONYMOUS, -1, 0);
  ASSERT_NE(shared, MAP_FAILED);
  auto* progress = new (shared) Progress;
  for (auto& p : progress->distinct) p.store(0);
  progress->controlTorn.store(0);
  progress->done.store(0);
  Pipe ready, results, go;
  std::vector<pid_t> readers;
  // Readers 0..kReaders-1 use the blackboard (read-write and read-only attachments in turn); reader
  // kReaders is the unsynchronised control.
  for (int r = 0; r <= kReaders; ++r) {
    readers.push_back(forkChild([&, r] {
      go.closeWrite();
      auto mem = Memory::attach(name, r % 2 ? Memory::Access::ReadOnly : Memory::Access::ReadWrite);
      auto reader = mem->floatVectorReader("Device/Joints");
      UnsynchronisedReader raw(name, "Device/Joints");
      if (!raw.found()) return false;
      char c = 'r';
      ready.put(&c, 1);
      go.get(&c, 1);
      ReaderReport rep;
      rep.index = static_cast<std::uint64_t>(r);
      float v[26];
      std::uint64_t last = 0;
      const std::int64_t deadline = naokit::monotonicMicros() + (kOverlapSeconds + 60) * 1000000ll;
      for (;;) {
        std::uint32_t done = progress->done.load(std::memory_order_acquire);
        if ((done && last >= done) || naokit::monotonicMicros() > deadline) break;
        std::uint64_t seq;
        bool valid;
        if (r < kReaders) {
          seq = reader.read(v, 26).sequence;
          if (seq == 0) continue;
          valid = jointsValid(v, seq);
        } else {
          raw.read(v);
          valid = jointsConsistent(v);
          seq = reader.sequence();
          if (!valid) progress->controlTorn.fetch_add(1, std::memory_order_relaxed);
        }
        ++rep.reads;
        if (!done) ++rep.concurrent;
        if (!valid) ++rep.torn;
        if (seq < last) ++rep.backwards;
        if (seq != last)
          progress->distinct[r].store(static_cast<std::uint32_t>(++rep.changes), std::memory_order_relaxed);
        last = std::max(last, seq);
      }
      results.put(&rep, sizeof rep);
      return true;
    }));
  }
  for (int r = 0; r <= kReaders; ++r) {
    char c;
    ASSERT_TRUE(ready.get(&c, 1));
  }
  pid_t writer = forkChild([&] {
    go.closeWrite();
    char c;
    go.get(&c, 1);
    auto mem = Memory::attach(name, Memory::Access::ReadWrite);
    auto w = mem->floatVectorWriter("Device/Joints", 26, "Motion");
    float v[26];
    const std::int64_t giveUp = naokit::monotonicMicros() + kOverlapSeconds * 1000000ll;
    std::uint32_t i = 0;
    for (;; ++i) {
      if (i >= kJointWrites && i % 4096 == 0) {
        bool overlapped = progress->controlTorn.load(std::memory_order_relaxed) > 0;
        for (int r = 0; r < kReaders; ++r)
          overlapped = overlapped && progress->distinct[r].load(std::memory_order_relaxed) >= kMinDistinct;
        if (overlapped || naokit::monotonicMicros() > giveUp) break;
      }
      joints(i, v);
      if (w.write(v, 26) != static_cast<std::uint64_t>(i) + 1) return false;
    }
    progress->done.store(i, std::memory_order_release);
    return true;
  });
  go.closeWrite();  // everyone reading go.get() starts now
  EXPECT_EQ(waitChild(writer), 0);
  const std::uint32_t writes = progress->done.load();
  ReaderReport total, control;
  for (int r = 0; r <= kReaders; ++r) {
    ReaderReport rep;
    ASSERT_TRUE(results.get(&rep, sizeof rep));
    if (rep.index == kReaders) {
      control = rep;
      continue;
    }
    EXPECT_EQ(rep.torn, 0u) << "reader " << rep.index;
    EXPECT_EQ(rep.backwards, 0u) << "reader " << rep.index;
    EXPECT_GE(rep.changes, kMinDistinct) << "reader " << rep.index;
    total.reads += rep.reads;
    total.concurrent += rep.concurrent;
    total.torn += rep.torn;
    total.changes += rep.changes;
  }
  for (pid_t p : readers) EXPECT_EQ(waitChild(p), 0);
  munmap(shared, sizeof(Progress));
  std::printf(
      "%u writes; %d readers: %llu reads, %llu while the writer ran, %llu distinct values seen, %llu torn; "
      "unsynchronised control: %llu reads, %llu torn\n",
      writes, kReaders, static_cast<unsigned long long>(total.reads), static_cast<unsigned long long>(total.concurrent),
      static_cast<unsigned long long>(total.changes), static_cast<unsigned long long>(total.torn),
      static_cast<unsigned long long>(control.reads), static_cast<unsigned long long>(control.torn));
  EXPECT_GE(writes, kJointWrites);
  EXPECT_EQ(total.torn, 0u);
  EXPECT_GE(total.concurrent, kMinConcurrentReads);
  // Without the seqlock, reads overlapping writes do tear: the test really overlapped them.
  EXPECT_GT(control.torn, 0u) << "the control reader saw no torn value in " << kOverlapSeconds
                              << " s: reads and writes did not overlap (is the host overloaded?)";
  EXPECT_EQ(m->info("Device/Joints")->sequence, writes);
}

namespace {
// Frame number i, as 32-bit words: the first says i, every other follows from i and its place.
std::uint32_t frameWord(std::uint32_t i, std::uint32_t k) { return i * 0x9e3779b1u + k * 0x85ebca6bu; }
void frame(std::uint32_t i, std::uint8_t* p, std::size_t n) {
  std::memcpy(p, &i, 4);
  for (std::uint32_t k = 1; k < n / 4; ++k) {
    std::uint32_t w = frameWord(i, k);
    std::memcpy(p + 4 * k, &w, 4);
  }
}
bool frameValid(const std::uint8_t* p, std::size_t n) {
  std::uint32_t i;
  std::memcpy(&i, p, 4);
  bool ok = true;
  for (std::uint32_t k = 1; k < n / 4; ++k) {
    std::uint32_t w;
    std::memcpy(&w, p + 4 * k, 4);
    ok &= w == frameWord(i, k);
  }
  return ok;
}
}  // namespace

TEST(Processes, HeldFramesNeverChangeWhileTheWriterGoesOn) {
  const std::string name = uniqueInstance("frames");
  constexpr std::size_t kBytes = 320 * 240 * 2;
  auto m = Memory::create(smallOptions(name, 8u << 20));
  m->binaryWriter("Camera/Top/Image", kBytes, "Camera", 4);
  Pipe ready, results, go;
  std::vector<pid_t> readers;
  for (int r = 0; r < 2; ++r) {
    readers.push_back(forkChild([&] {
      go.closeWrite();
      auto mem = Memory::attach(name, Memory::Access::ReadWrite);
      auto reader = mem->binaryReader("Camera/Top/Image");
      char c = 'r';
      ready.put(&c, 1);
      go.get(&c, 1);
      ReaderReport rep;
      std::uint64_t last = 0;
      const std::int64_t deadline = naokit::monotonicMicros() + 120000000;
      while (last < kFrameWrites && naokit::monotonicMicros() < deadline) {
        HeldBinary h = reader.hold();
        if (!h) continue;
        ++rep.reads;
        if (h.stamp().sequence < kFrameWrites) ++rep.concurrent;
        std::uint32_t i;
        std::memcpy(&i, h.data(), 4);
        if (h.size() != kBytes || !frameValid(h.data(), h.size()) || h.stamp().sequence != i + 1ull) ++rep.torn;
        // Hold it a little longer while the writer goes on; the bytes must not change.
        for (int spin = 0; spin < 2000; ++spin) cpuRelaxForTest();
        if (!frameValid(h.data(), h.size())) ++rep.torn;
        std::uint32_t j;
        std::memcpy(&j, h.data(), 4);
        if (j != i) ++rep.torn;
        if (h.stamp().sequence < last) ++rep.backwards;
        last = h.stamp().sequence;
      }
      results.put(&rep, sizeof rep);
      return true;
    }));
  }
  for (int r = 0; r < 2; ++r) {
    char c;
    ASSERT_TRUE(ready.get(&c, 1));
  }
  pid_t writer = forkChild([&] {
    go.closeWrite();
    char c;
    go.get(&c, 1);
    auto mem = Memory::attach(name, Memory::Access::ReadWrite);
    auto w = mem->binaryWriter("Camera/Top/Image", kBytes, "Camera", 4);
    for (std::uint32_t i = 0; i < kFrameWrites; ++i) {
      frame(i, w.begin(), kBytes);
      if (w.commit(kBytes) != i + 1ull) return false;
    }
    return true;
  });
  go.closeWrite();
  EXPECT_EQ(waitChild(writer), 0);
  ReaderReport total;
  for (int r = 0; r < 2; ++r) {
    ReaderReport rep;
    ASSERT_TRUE(results.get(&rep, sizeof rep));
    EXPECT_EQ(rep.torn, 0u);
    EXPECT_EQ(rep.backwards, 0u);
    total.reads += rep.reads;
    total.concurrent += rep.concurrent;
  }
  for (pid_t p : readers) EXPECT_EQ(waitChild(p), 0);
  std::printf("%u frames written; held and checked %llu, %llu of them while the writer ran\n", kFrameWrites,
              static_cast<unsigned long long>(total.reads), static_cast<unsigned long long>(total.concurrent));
  EXPECT_GE(total.concurrent, 20u);
}

TEST(Processes, AStaleSegmentOfADeadBrokerIsDetectedAndReplaced) {
  const std::string name = uniqueInstance("stale");
  pid_t child = forkChild([&] {
    auto mem = Memory::create(smallOptions(name));
    mem->insertData("Left/Behind", 1, "Dead");
    mem.release();  // no destructor: the segment stays, as after a crash
    return true;
  });
  ASSERT_EQ(waitChild(child), 0);
  EXPECT_FALSE(Memory::running(name));
  std::string msg = messageOf<MemoryError>([&] { Memory::attach(name, Memory::Access::ReadOnly); });
  EXPECT_THAT(msg, HasSubstr("(pid " + std::to_string(child) + ") is no longer running"));
  EXPECT_THAT(msg, HasSubstr("stale"));
  testing::internal::CaptureStderr();
  auto m = Memory::create(smallOptions(name));
  std::string err = testing::internal::GetCapturedStderr();
  EXPECT_THAT(err, HasSubstr("replacing stale blackboard /naokit-" + name + ": its broker (pid " +
                             std::to_string(child) + ") is no longer running"));
  EXPECT_TRUE(m->getDataList().empty());  // replaced, not reused
  EXPECT_TRUE(Memory::running(name));
  m->insertData("Fresh", 2);
  EXPECT_EQ(Memory::attach(name, Memory::Access::ReadOnly)->getData("Fresh"), Value(2));
}

namespace {
// A hand-made segment: `words` written at their offsets, the rest zero.
void craftSegment(const std::string& name, std::size_t bytes,
                  const std::vector<std::pair<std::uint32_t, std::uint32_t>>& words, std::uint8_t fill = 0) {
  int fd = shm_open(("/naokit-" + name).c_str(), O_RDWR | O_CREAT | O_EXCL, 0600);
  ASSERT_GE(fd, 0) << std::strerror(errno);
  ASSERT_EQ(ftruncate(fd, static_cast<off_t>(bytes)), 0);
  if (bytes) {
    void* p = mmap(nullptr, bytes, PROT_READ | PROT_WRITE, MAP_SHARED, fd, 0);
    ASSERT_NE(p, MAP_FAILED);
    std::memset(p, fill, bytes);
    for (auto [off, v] : words) std::memcpy(static_cast<char*>(p) + off, &v, 4);
    munmap(p, bytes);
  }
  close(fd);
}
constexpr std::uint32_t kMagic = 0x424d4b4eu;
}  // namespace

TEST(Processes, AReusedPidIsNotTakenForTheOwner) {
  // A segment whose owner pid is alive (this very process) but whose start time is not that
  // process's: the broker that made it died and its pid was given to someone else.
  const std::string name = uniqueInstance("reused");
  craftSegment(name, 4096, {{0, kMagic}, {4, 1}, {8, 1}, {12, static_cast<std::uint32_t>(getpid())}, {16, 1}, {20, 0}});
  EXPECT_FALSE(Memory::running(name));
  testing::internal::CaptureStderr();
  auto m = Memory::create(smallOptions(name));
  std::string err = testing::internal::GetCapturedStderr();
  EXPECT_THAT(err, HasSubstr("has exited and the pid now belongs to another process"));
  m->insertData("k", 1);
  EXPECT_EQ(m->getData("k"), Value(1));
}

TEST(Processes, ASegmentThatIsNotABlackboardIsReplaced) {
  const std::string name = uniqueInstance("garbage");
  craftSegment(name, 8192, {}, 0xee);
  EXPECT_THAT(messageOf<MemoryError>([&] { Memory::attach(name, Memory::Access::ReadOnly); }),
              HasSubstr("is not a naokit blackboard"));
  testing::internal::CaptureStderr();
  auto m = Memory::create(smallOptions(name));
  EXPECT_THAT(testing::internal::GetCapturedStderr(), HasSubstr("it is not a naokit blackboard"));
  m.reset();
  const std::string empty = uniqueInstance("empty");
  craftSegment(empty, 0, {});
  testing::internal::CaptureStderr();
  m = Memory::create(smallOptions(empty));
  EXPECT_THAT(testing::internal::GetCapturedStderr(), HasSubstr("it is not a naokit blackboard"));
}

TEST(Processes, DamagedOrIncompatibleHeadersAreRefused) {
  auto m = Memory::create(smallOptions(uniqueInstance("damaged")));
  const std::string shm = "/naokit-" + m->instance();
  int fd = shm_open(shm.c_str(), O_RDWR, 0);
  ASSERT_GE(fd, 0);
  void* p = mmap(nullptr, 4096, PROT_READ | PROT_WRITE, MAP_SHARED, fd, 0);
  ASSERT_NE(p, MAP_FAILED);
  auto* w = static_cast<std::uint32_t*>(p);
  w[1] = 99;  // layout version
  EXPECT_THAT(messageOf<MemoryError>([&] { Memory::attach(m->instance(), Memory::Access::ReadOnly); }),
              HasSubstr("layout version 99, this program reads version 2"));
  w[1] = 2;
  std::uint32_t size = w[6];
  w[6] = size + 4096;  // segment size
  EXPECT_THAT(messageOf<MemoryError>([&] { Memory::attach(m->instance(), Memory::Access::ReadOnly); }),
              HasSubstr("inconsistent header"));
  w[6] = size;
  EXPECT_NO_THROW(Memory::attach(m->instance(), Memory::Access::ReadOnly));
  munmap(p, 4096);
  close(fd);
}

TEST(Processes, ABrokerInAnotherProcessOwnsItsInstance) {
  const std::string name = uniqueInstance("owner");
  Pipe ready, done;
  pid_t child = forkChild([&] {
    done.closeWrite();
    auto mem = Memory::create(smallOptions(name));
    mem->insertData("Owner/Pid", static_cast<int>(getpid()), "Owner");
    char c = 'r';
    ready.put(&c, 1);
    done.get(&c, 1);  // until the parent closes its end
    mem.reset();      // a clean exit unlinks
    return true;
  });
  done.closeRead();
  char c;
  ASSERT_TRUE(ready.get(&c, 1));
  EXPECT_TRUE(Memory::running(name));
  std::string msg = messageOf<MemoryError>([&] { Memory::create(smallOptions(name)); });
  EXPECT_THAT(msg, HasSubstr("belongs to running process " + std::to_string(child)));
  EXPECT_EQ(Memory::attach(name, Memory::Access::ReadOnly)->getData("Owner/Pid"), Value(static_cast<int>(child)));
  done.closeWrite();
  EXPECT_EQ(waitChild(child), 0);
  EXPECT_FALSE(Memory::running(name));
  EXPECT_THROW(Memory::attach(name, Memory::Access::ReadOnly), MemoryError);
}

TEST(Processes, AForkedProcessAttachesReadOnlyAndReadWrite) {
  auto m = Memory::create(smallOptions(uniqueInstance("forked")));
  const std::string name = m->instance();
  m->insertData("Device/Joints", std::vector<float>(26, 0.5f), "Motion");
  m->insertData("Vision/Frame", Binary{{1, 2, 3, 4}}, "Camera");
  m->insertData("Player/Role", "striker", "Behaviour");
  pid_t ro = forkChild([&] {
    auto mem = Memory::attach(name, Memory::Access::ReadOnly);
    bool ok = mem->getData("Device/Joints") == Value(std::vector<float>(26, 0.5f)) &&
              mem->getData("Vision/Frame") == Value(Binary{{1, 2, 3, 4}}) &&
              mem->getData("Player/Role") == Value("striker") && mem->getDataList().size() == 3 &&
              mem->info("Player/Role")->writer == "Behaviour";
    try {
      mem->insertData("Player/Role", "goalie", "Behaviour");
      ok = false;
    } catch (const MemoryError&) {
    }
    return ok;
  });
  EXPECT_EQ(waitChild(ro), 0);
  pid_t rw = forkChild([&] {
    auto mem = Memory::attach(name, Memory::Access::ReadWrite);
    mem->insertData("Player/Role", "goalie", "Behaviour");
    mem->insertData("FromChild", 42, "Child");
    auto h = mem->binaryReader("Vision/Frame").hold();
    return h && h.size() == 4 && h.data()[3] == 4;
  });
  EXPECT_EQ(waitChild(rw), 0);
  EXPECT_EQ(m->getData("Player/Role"), Value("goalie"));
  EXPECT_EQ(m->getData("FromChild"), Value(42));
  EXPECT_EQ(m->info("FromChild")->writer, "Child");
  // The child's hold was released (by HeldBinary's destructor): all buffers can be written again.
  for (int i = 0; i < 10; ++i) m->insertData("Vision/Frame", Binary{{5}}, "Camera");
}
