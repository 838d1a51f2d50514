// Binary buffer reservations (BinaryWriter::reserve / publish / unreserve, for V4L2 USERPTR
// capture), page-aligned binary buffers, and writes with a timestamp the caller gives.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdint>
#include <cstring>
#include <set>
#include <vector>

#include "broker/memory/layout.h"
#include "memory_test_util.h"
#include "naokit/memory/memory.h"

using naokit::BinaryReader;
using naokit::BinaryWriter;
using naokit::HeldBinary;
using naokit::Memory;
using naokit::MemoryError;
using naokit::Stamp;
using naokit::Value;
using naokit::test::makeMemory;
using naokit::test::messageOf;
using testing::HasSubstr;

namespace {

std::vector<std::uint8_t> pattern(std::size_t n, std::uint8_t seed) {
  std::vector<std::uint8_t> p(n);
  for (std::size_t i = 0; i < n; ++i) p[i] = static_cast<std::uint8_t>(seed * 37 + i * 11 + (i >> 8));
  return p;
}

void fill(const BinaryWriter::Reservation& r, const std::vector<std::uint8_t>& p) {
  std::memcpy(r.data, p.data(), p.size());
}

bool pageAligned(const void* p) { return reinterpret_cast<std::uintptr_t>(p) % 4096 == 0; }

constexpr std::size_t kFrame = 320 * 240 * 2;  // a QVGA YUYV frame

}  // namespace

TEST(Reserve, SeveralOutstandingPublishedOutOfOrder) {
  auto m = makeMemory("reserve");
  BinaryWriter w = m->binaryWriter("Camera/Top", kFrame, "Camera", 4);
  BinaryReader r = m->binaryReader("Camera/Top");
  EXPECT_EQ(w.bufferCount(), 4u);
  BinaryWriter::Reservation a = w.reserve(), b = w.reserve(), c = w.reserve();
  std::set<std::uint32_t> indices{a.index, b.index, c.index};
  EXPECT_EQ(indices.size(), 3u);
  for (auto* res : {&a, &b, &c}) {
    EXPECT_LT(res->index, 4u);
    EXPECT_TRUE(pageAligned(res->data));
  }
  auto pa = pattern(kFrame, 1), pb = pattern(kFrame, 2), pc = pattern(kFrame, 3);
  fill(a, pa);
  fill(b, pb);
  fill(c, pc);
  // Nothing is visible before a publish.
  EXPECT_EQ(r.sequence(), 0u);
  EXPECT_FALSE(static_cast<bool>(r.hold()));
  // The second reserved is published first; then the first, with an earlier time (stored as given).
  EXPECT_EQ(w.publish(b.index, kFrame, 2000), 1u);
  {
    HeldBinary h = r.hold();
    ASSERT_TRUE(static_cast<bool>(h));
    EXPECT_EQ(h.stamp().sequence, 1u);
    EXPECT_EQ(h.stamp().timestamp_us, 2000);
    EXPECT_EQ(h.data(), b.data);  // zero copy: the reader sees the very buffer that was filled
    EXPECT_EQ(0, std::memcmp(h.data(), pb.data(), kFrame));
  }
  EXPECT_EQ(w.publish(a.index, 1000, 1500), 2u);
  HeldBinary h = r.hold();
  EXPECT_EQ(h.stamp().sequence, 2u);
  EXPECT_EQ(h.stamp().timestamp_us, 1500);
  EXPECT_EQ(h.size(), 1000u);
  EXPECT_EQ(0, std::memcmp(h.data(), pa.data(), 1000));
  EXPECT_EQ(m->info("Camera/Top")->timestamp_us, 1500);
  // The third is given back unpublished: the newest stays the first.
  w.unreserve(c.index);
  EXPECT_EQ(r.sequence(), 2u);
  // begin()/commit() and write() still work beside reservations.
  BinaryWriter::Reservation d = w.reserve();
  EXPECT_NE(d.index, a.index);  // the newest, and held
  std::uint8_t* p = w.begin();
  std::memset(p, 0x5a, 10);
  EXPECT_EQ(w.commit(10), 3u);
  EXPECT_EQ(w.publish(d.index, 0, 4000), 4u);
  EXPECT_EQ(r.hold().size(), 0u);
  // The held buffer never changed.
  EXPECT_EQ(0, std::memcmp(h.data(), pa.data(), 1000));
}

TEST(Reserve, NoFreeBufferIsAMemoryError) {
  auto m = makeMemory("reservefull");
  BinaryWriter w = m->binaryWriter("f", 5000, "Camera", 3);
  BinaryReader r = m->binaryReader("f");
  auto p = pattern(5000, 7);
  w.write(p.data(), p.size());  // buffer X is the newest
  HeldBinary held = r.hold();   // ... and held by a reader
  BinaryWriter::Reservation a = w.reserve();
  w.publish(a.index, 5000, 1);  // the newest is now a; X is still held
  BinaryWriter::Reservation b = w.reserve();
  // X is held, a is the newest, b is reserved: nothing is left.
  std::string msg = messageOf<MemoryError>([&] { w.reserve(); });
  EXPECT_THAT(msg, HasSubstr("key 'f': all 3 buffers but the newest are held by readers or reserved by the writer"));
  EXPECT_THAT(msg, HasSubstr("1 held, 1 reserved"));
  EXPECT_THROW(w.begin(), MemoryError);
  EXPECT_THROW(w.write(p.data(), 10), MemoryError);
  EXPECT_THROW(m->insertData("f", Value(naokit::Binary{p}), "Camera"), MemoryError);
  EXPECT_EQ(0, std::memcmp(held.data(), p.data(), p.size()));
  held.release();
  BinaryWriter::Reservation c = w.reserve();  // the released buffer
  EXPECT_NE(c.index, a.index);
  EXPECT_NE(c.index, b.index);
  EXPECT_THROW(w.reserve(), MemoryError);
  w.unreserve(b.index);
  EXPECT_EQ(w.reserve().index, b.index);
}

TEST(Reserve, BadIndicesAndSizesAreErrors) {
  auto m = makeMemory("reservebad");
  BinaryWriter w = m->binaryWriter("f", 100, "Camera", 2);
  BinaryWriter::Reservation a = w.reserve();
  std::uint32_t other = 1 - a.index;
  EXPECT_EQ(messageOf<MemoryError>([&] { w.publish(other, 10, 0); }),
            "key 'f': publish of buffer " + std::to_string(other) +
                ", which this writer has not reserved (it has 2 buffers)");
  EXPECT_THAT(messageOf<MemoryError>([&] { w.unreserve(7); }), HasSubstr("unreserve of buffer 7"));
  EXPECT_THAT(messageOf<MemoryError>([&] { w.publish(UINT32_MAX, 10, 0); }), HasSubstr("not reserved"));
  EXPECT_THAT(messageOf<MemoryError>([&] { w.publish(a.index, 101, 0); }),
              HasSubstr("publish of 101 bytes exceeds its capacity of 100 bytes"));
  EXPECT_EQ(w.publish(a.index, 100, 0), 1u);              // still reserved after the failed publish
  EXPECT_THROW(w.publish(a.index, 100, 0), MemoryError);  // published: no longer reserved
  EXPECT_THROW(w.unreserve(a.index), MemoryError);
  BinaryWriter empty;
  EXPECT_THROW(empty.reserve(), naokit::KeyError);
  EXPECT_EQ(empty.bufferCount(), 0u);
}

TEST(Reserve, ReservationsAreGivenBackByTheDestructorAndByMoves) {
  auto m = makeMemory("reservedtor");
  {
    BinaryWriter w = m->binaryWriter("f", 64, "Camera", 4);
    w.reserve();
    w.reserve();
    w.reserve();
    w.begin();
    EXPECT_THROW(w.reserve(), MemoryError);
    BinaryWriter moved = std::move(w);  // the reservations move with the handle
    EXPECT_THROW(moved.reserve(), MemoryError);
    EXPECT_THROW(w.reserve(), naokit::KeyError);
  }
  BinaryWriter w = m->binaryWriter("f", 64, "Camera", 4);
  std::set<std::uint32_t> got;
  for (int i = 0; i < 4; ++i) got.insert(w.reserve().index);
  EXPECT_EQ(got.size(), 4u);
  w = m->binaryWriter("f", 64, "Camera", 4);  // a move-assignment gives back the old handle's four
  for (int i = 0; i < 4; ++i) w.reserve();
}

TEST(Reserve, ADeadWritersReservationsAreFree) {
  auto m = makeMemory("reservedead");
  BinaryWriter w = m->binaryWriter("f", 64, "Camera", 3);
  pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    int rc = 1;
    try {
      auto mine = Memory::attach(m->instance(), Memory::Access::ReadWrite);
      BinaryWriter cw = mine->binaryWriter("f", 64, "Camera", 3);
      cw.reserve();
      cw.reserve();
      cw.reserve();
      rc = 0;
    } catch (...) {
    }
    _exit(rc);  // no destructors: the three reservations stay behind
  }
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status));
  ASSERT_EQ(WEXITSTATUS(status), 0);
  for (int i = 0; i < 3; ++i) EXPECT_NO_THROW(w.reserve()) << i;
}

TEST(Reserve, LargeBinaryBuffersStartOnPageBoundaries) {
  auto m = makeMemory("pagealign", 16u << 20);
  const std::size_t caps[] = {4096, 4097, 5000, kFrame, 640 * 480 * 2, 100000};
  unsigned k = 0;
  for (std::size_t cap : caps) {
    // Small keys in between move the allocator off any page boundary.
    m->insertData("pad" + std::to_string(k), std::string(17 * k + 3, 'x'), "M");
    unsigned buffers = 2 + k % 3;
    std::string key = "frame" + std::to_string(k++);
    BinaryWriter w = m->binaryWriter(key, cap, "Camera", buffers);
    std::set<const std::uint8_t*> seen;
    for (unsigned i = 0; i < buffers; ++i) {
      BinaryWriter::Reservation r = w.reserve();
      EXPECT_TRUE(pageAligned(r.data)) << key << " capacity " << cap << " buffer " << r.index;
      std::memset(r.data, 0xee, cap);  // the whole capacity is inside the segment (ASan would see)
      seen.insert(r.data);
    }
    EXPECT_EQ(seen.size(), buffers);
    // begin() hands out the same aligned buffers.
    BinaryWriter w2 = m->binaryWriter(key, cap, "Camera", buffers);
    w = BinaryWriter();
    EXPECT_TRUE(pageAligned(w2.begin())) << key;
  }
  // Below 4096 bytes nothing is promised beyond 64-byte alignment.
  BinaryWriter small = m->binaryWriter("small", 100, "Camera", 2);
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(small.reserve().data) % 64, 0u);
}

TEST(Timestamps, TypedWritesAndInsertDataTakeTheCallersTime) {
  auto m = makeMemory("givenstamp");
  auto wf = m->writer<float>("f", "Player");
  auto ws = m->writer<std::string>("s", "Player");
  auto wb = m->writer<bool>("b", "Player");
  auto wi = m->writer<std::int32_t>("i", "Player");
  EXPECT_EQ(wf.write(1.5f, 123456789012345), 1u);
  EXPECT_EQ(ws.write("recorded", -5), 1u);  // stored as given, even before the clock's start
  EXPECT_EQ(wb.write(true, 7), 1u);
  EXPECT_EQ(wi.write(42, 8), 1u);
  EXPECT_EQ(wi.write(43, 6), 2u);  // times need not increase: the sequence still does
  float f = 0;
  Stamp st = m->reader<float>("f").read(f);
  EXPECT_EQ(f, 1.5f);
  EXPECT_EQ(st.timestamp_us, 123456789012345);
  std::string s;
  EXPECT_EQ(m->reader<std::string>("s").read(s).timestamp_us, -5);
  EXPECT_EQ(s, "recorded");
  EXPECT_EQ(m->info("b")->timestamp_us, 7);
  EXPECT_EQ(m->info("i")->timestamp_us, 6);
  EXPECT_EQ(m->info("i")->sequence, 2u);

  m->insertData("Joints", Value(std::vector<float>{1, 2, 3}), "Player", 1000);
  m->insertData("Joints", Value(std::vector<float>{4, 5, 6}), "Player", 2000);
  Memory::KeyInfo info;
  EXPECT_EQ(m->getData("Joints", info), Value(std::vector<float>{4, 5, 6}));
  EXPECT_EQ(info.timestamp_us, 2000);
  EXPECT_EQ(info.sequence, 2u);
  m->insertData("Frame", Value(naokit::Binary{{1, 2, 3}}), "Player", 3000);
  EXPECT_EQ(m->binaryReader("Frame").hold().stamp().timestamp_us, 3000);
  m->insertData("Name", "x", "Player", 4000);
  EXPECT_EQ(m->info("Name")->timestamp_us, 4000);
  EXPECT_THROW(m->insertData("Name", "y", "Other", 5000), naokit::KeyError);
  // Without a time the clock is read.
  m->insertData("Name", "z", "Player");
  EXPECT_GT(m->info("Name")->timestamp_us, 4000);
}

// The seqlock payload copies (plain memcpy between compiler barriers) agree byte for byte with the
// reference copies made of relaxed atomic words, for every length up to three cache lines and from
// every source alignment a caller may have.
TEST(PayloadCopy, AgreesWithTheAtomicWordReference) {
  using namespace naokit::memory_detail;
  alignas(64) std::uint8_t fast[256], ref[256];
  std::vector<std::uint8_t> src(256 + 8), outFast(256 + 8), outRef(256 + 8);
  for (std::size_t i = 0; i < src.size(); ++i) src[i] = static_cast<std::uint8_t>(i * 7 + 3);
  for (std::size_t n = 0; n <= 192; ++n)
    for (std::size_t shift : {0, 1, 4}) {
      std::memset(fast, 0xcc, sizeof fast);
      std::memset(ref, 0xcc, sizeof ref);
      payloadCopyIn(fast, src.data() + shift, n);
      referenceCopyIn(ref, src.data() + shift, n);
      ASSERT_EQ(0, std::memcmp(fast, ref, n)) << n << " " << shift;
      ASSERT_EQ(0, std::memcmp(fast, src.data() + shift, n)) << n << " " << shift;
      std::fill(outFast.begin(), outFast.end(), 0x11);
      std::fill(outRef.begin(), outRef.end(), 0x11);
      payloadCopyOut(outFast.data() + shift, fast, n);
      referenceCopyOut(outRef.data() + shift, fast, n);
      ASSERT_EQ(outFast, outRef) << n << " " << shift;
    }
}
