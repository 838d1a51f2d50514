// The typed handles: round trips, stamps, type and size errors, removal, binary buffers and holds.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstring>
#include <thread>

#include "memory_test_util.h"
#include "naokit/memory/memory.h"

using naokit::Binary;
using naokit::BinaryReader;
using naokit::BinaryWriter;
using naokit::FloatVectorReader;
using naokit::FloatVectorWriter;
using naokit::HeldBinary;
using naokit::KeyError;
using naokit::Memory;
using naokit::MemoryError;
using naokit::Stamp;
using naokit::TypeError;
using naokit::Value;
using naokit::ValueType;
using naokit::test::makeMemory;
using naokit::test::messageOf;
using testing::HasSubstr;

TEST(Handles, ScalarsAndStringsRoundTrip) {
  auto m = makeMemory("scalars");
  auto wb = m->writer<bool>("b", "M");
  auto wi = m->writer<std::int32_t>("i", "M");
  auto wf = m->writer<float>("f", "M");
  auto ws = m->writer<std::string>("s", "M");
  auto rb = m->reader<bool>("b");
  auto ri = m->reader<std::int32_t>("i");
  auto rf = m->reader<float>("f");
  auto rs = m->reader<std::string>("s");
  EXPECT_EQ(ri.sequence(), 0u);
  std::int32_t untouched = 77;
  EXPECT_EQ(ri.read(untouched).sequence, 0u);
  EXPECT_EQ(untouched, 77);
  EXPECT_EQ(messageOf<KeyError>([&] { ri.get(); }), "key 'i' has been declared but not written yet");
  EXPECT_EQ(wb.write(true), 1u);
  EXPECT_EQ(wi.write(-5), 1u);
  EXPECT_EQ(wi.write(123456789), 2u);
  EXPECT_EQ(wf.write(-0.125f), 1u);
  EXPECT_EQ(ws.write("hello"), 1u);
  EXPECT_EQ(rb.get(), true);
  EXPECT_EQ(ri.get(), 123456789);
  EXPECT_EQ(rf.get(), -0.125f);
  EXPECT_EQ(rs.get(), "hello");
  EXPECT_EQ(ri.sequence(), 2u);
  std::string s;
  Stamp st = rs.read(s);
  EXPECT_EQ(s, "hello");
  EXPECT_EQ(st.sequence, 1u);
  EXPECT_GT(st.timestamp_us, 0);
  // The by-name API sees what the handles wrote, and the other way round.
  EXPECT_EQ(m->getData("i"), Value(123456789));
  m->insertData("s", "by name", "M");
  EXPECT_EQ(rs.get(), "by name");
  EXPECT_EQ(rs.sequence(), 2u);
  EXPECT_EQ(ws.key(), "s");
  EXPECT_TRUE(static_cast<bool>(ws));
  EXPECT_FALSE(static_cast<bool>(naokit::Reader<float>()));
}

TEST(Handles, BadHandlesAreClearErrors) {
  auto m = makeMemory("badhandles");
  EXPECT_EQ(messageOf<KeyError>([&] { m->reader<float>("nothing"); }), "reader: unknown key 'nothing'");
  m->insertData("i", 1, "M");
  EXPECT_EQ(messageOf<TypeError>([&] { m->reader<float>("i"); }), "reader: key 'i' holds int, not float");
  EXPECT_EQ(messageOf<TypeError>([&] { m->floatVectorReader("i"); }),
            "floatVectorReader: key 'i' holds int, not float vector");
  EXPECT_THROW(m->binaryReader("i"), TypeError);
  EXPECT_EQ(messageOf<TypeError>([&] { m->writer<float>("i", "M"); }), "key 'i' holds int, not float");
  EXPECT_THAT(messageOf<KeyError>([&] { m->writer<std::int32_t>("i", "Other"); }), HasSubstr("'M'"));
  naokit::Reader<float> empty;
  EXPECT_THAT(messageOf<KeyError>([&] { empty.get(); }), HasSubstr("empty handle"));
  EXPECT_THROW(m->floatVectorWriter("v", 0, "M"), MemoryError);
  auto ws = m->writer<std::string>("s", "M");
  EXPECT_THAT(messageOf<MemoryError>([&] { ws.write(std::string(257, 'x')); }),
              HasSubstr("257 bytes exceeds its capacity of 256"));
  m->declareData("long", ValueType::String, 4000, "M");
  auto wl = m->writer<std::string>("long", "M");  // takes the declared capacity
  wl.write(std::string(4000, 'y'));
  EXPECT_EQ(m->reader<std::string>("long").get(), std::string(4000, 'y'));
}

TEST(Handles, HandlesOfARemovedKeyFail) {
  auto m = makeMemory("removed");
  auto w = m->writer<std::int32_t>("k", "M");
  auto r = m->reader<std::int32_t>("k");
  w.write(1);
  m->removeData("k");
  EXPECT_EQ(messageOf<KeyError>([&] { w.write(2); }), "key 'k' was removed or redefined since this handle was made");
  EXPECT_THROW(r.get(), KeyError);
  EXPECT_THROW(r.sequence(), KeyError);
  // Made again (reusing the storage, same type): the old handles still fail, new ones work.
  m->insertData("k", 9, "M");
  EXPECT_THROW(r.get(), KeyError);
  EXPECT_EQ(m->reader<std::int32_t>("k").get(), 9);
}

TEST(Handles, ARedefinedKeyNeverShowsItsOldValueAsNew) {
  auto m = makeMemory("redefine");
  m->insertData("k", 41, "M");
  m->removeData("k");
  // Declared again with the same type: the storage (still holding 41) is reused, but the value
  // belongs to the old definition and does not count.
  m->declareData("k", ValueType::Int, 4, "M");
  auto r = m->reader<std::int32_t>("k");
  EXPECT_EQ(r.sequence(), 0u);
  EXPECT_THROW(r.get(), KeyError);
  EXPECT_THROW(m->getData("k"), KeyError);
  m->insertData("k", 42, "M");
  EXPECT_EQ(r.get(), 42);
}

TEST(Handles, FloatVectors) {
  auto m = makeMemory("floatvec");
  FloatVectorWriter w = m->floatVectorWriter("Joints", 26, "Motion");
  FloatVectorReader r = m->floatVectorReader("Joints");
  EXPECT_EQ(w.size(), 26u);
  EXPECT_EQ(r.size(), 26u);
  std::vector<float> v(26);
  for (int i = 0; i < 26; ++i) v[i] = 0.01f * i - 0.1f;
  EXPECT_EQ(w.write(v), 1u);
  float out[26] = {};
  Stamp st = r.read(out, 26);
  EXPECT_EQ(st.sequence, 1u);
  EXPECT_EQ(0, std::memcmp(out, v.data(), sizeof out));
  EXPECT_EQ(r.get(), v);
  EXPECT_EQ(m->getData("Joints"), Value(v));
  EXPECT_EQ(messageOf<TypeError>([&] { w.write(v.data(), 25); }), "key 'Joints' holds 26 floats, cannot store 25");
  // A buffer of the wrong length, and the n that goes with it (the inline read copies n floats once
  // n is checked; a 26-float buffer passed with n = 27 is a bug that GCC's -Warray-bounds reports).
  float out27[27] = {};
  EXPECT_EQ(messageOf<TypeError>([&] { r.read(out27, 27); }), "key 'Joints' holds 26 floats, cannot read 27");
  EXPECT_THROW(m->floatVectorWriter("Joints", 25, "Motion"), TypeError);
  EXPECT_THROW(m->floatVectorWriter("Joints", 26, "Vision"), KeyError);
  FloatVectorWriter again = m->floatVectorWriter("Joints", 26, "Motion");  // the same writer may have two
  EXPECT_EQ(again.write(v), 2u);
  EXPECT_EQ(r.sequence(), 2u);
}

namespace {
std::vector<std::uint8_t> pattern(std::size_t n, std::uint8_t seed) {
  std::vector<std::uint8_t> p(n);
  for (std::size_t i = 0; i < n; ++i) p[i] = static_cast<std::uint8_t>(seed * 31 + i * 7);
  return p;
}
}  // namespace

TEST(Handles, BinaryWriteHoldAndZeroCopyFill) {
  auto m = makeMemory("binary");
  BinaryWriter w = m->binaryWriter("Camera/Top", 640 * 480 * 2, "Camera");
  BinaryReader r = m->binaryReader("Camera/Top");
  EXPECT_EQ(r.capacity(), 640u * 480 * 2);
  EXPECT_FALSE(static_cast<bool>(r.hold()));
  EXPECT_EQ(r.sequence(), 0u);
  auto frame = pattern(640 * 480 * 2, 1);
  EXPECT_EQ(w.write(frame.data(), frame.size()), 1u);
  {
    HeldBinary h = r.hold();
    ASSERT_TRUE(static_cast<bool>(h));
    EXPECT_EQ(h.size(), frame.size());
    EXPECT_EQ(h.stamp().sequence, 1u);
    EXPECT_EQ(0, std::memcmp(h.data(), frame.data(), frame.size()));
    HeldBinary moved = std::move(h);
    EXPECT_FALSE(static_cast<bool>(h));
    EXPECT_TRUE(static_cast<bool>(moved));
  }
  std::uint8_t* p = w.begin();
  std::memset(p, 0xab, 100);
  EXPECT_EQ(r.sequence(), 1u);  // nothing visible before commit
  EXPECT_EQ(w.commit(100), 2u);
  HeldBinary h = r.hold();
  EXPECT_EQ(h.size(), 100u);
  EXPECT_EQ(h.data()[99], 0xab);
  EXPECT_EQ(m->getData("Camera/Top").asBinary().bytes, std::vector<std::uint8_t>(100, 0xab));
  EXPECT_THAT(messageOf<MemoryError>([&] { w.commit(10); }), HasSubstr("commit() without begin()"));
  w.begin();
  EXPECT_THAT(messageOf<MemoryError>([&] { w.commit(640 * 480 * 2 + 1); }), HasSubstr("exceeds its capacity"));
  EXPECT_THROW(w.write(frame.data(), frame.size() + 1), MemoryError);
  EXPECT_EQ(r.sequence(), 2u);
  w.begin();  // abandoned: the destructor of a writer gives the lock back
  w = BinaryWriter();
  BinaryWriter w2 = m->binaryWriter("Camera/Top", 100, "Camera");
  EXPECT_EQ(w2.write(frame.data(), 50), 3u);
}

TEST(Handles, AHeldBufferNeverChangesAndHoldingAllBuffersIsAnError) {
  auto m = makeMemory("hold");
  BinaryWriter w = m->binaryWriter("f", 4096, "Camera", 4);
  BinaryReader r = m->binaryReader("f");
  std::vector<HeldBinary> held;
  std::vector<std::vector<std::uint8_t>> copies;
  for (std::uint8_t i = 0; i < 3; ++i) {
    auto p = pattern(4096, i);
    w.write(p.data(), p.size());
    held.push_back(r.hold());
    copies.push_back(p);
  }
  // Three buffers held (the newest among them): the fourth is free, once.
  auto p = pattern(4096, 3);
  EXPECT_EQ(w.write(p.data(), p.size()), 4u);
  held.push_back(r.hold());  // now every buffer is held
  std::string msg = messageOf<MemoryError>([&] { w.write(p.data(), p.size()); });
  EXPECT_THAT(msg, HasSubstr("key 'f': all 4 buffers but the newest are held by readers"));
  for (std::size_t i = 0; i < 3; ++i) EXPECT_EQ(0, std::memcmp(held[i].data(), copies[i].data(), 4096)) << i;
  held[0].release();
  EXPECT_FALSE(static_cast<bool>(held[0]));
  EXPECT_EQ(w.write(p.data(), p.size()), 5u);  // the released buffer is used again
  for (std::size_t i = 1; i < 3; ++i) EXPECT_EQ(0, std::memcmp(held[i].data(), copies[i].data(), 4096)) << i;
  EXPECT_EQ(held[1].stamp().sequence, 2u);
}

TEST(Handles, HeldFrameStaysIntactWhileAThreadKeepsWriting) {
  auto m = makeMemory("holdthread");
  BinaryWriter w = m->binaryWriter("f", 65536, "Camera", 3);
  BinaryReader r = m->binaryReader("f");
  auto first = pattern(65536, 200);
  w.write(first.data(), first.size());
  HeldBinary h = r.hold();
  std::atomic<bool> stop{false};
  std::atomic<int> written{0};
  std::thread writer([&] {
    for (std::uint8_t k = 0; !stop.load(); ++k) {
      std::uint8_t* p = w.begin();
      std::memset(p, k, 65536);
      w.commit(65536);
      written.fetch_add(1);
    }
  });
  int checks = 0, bad = 0;
  do {
    if (std::memcmp(h.data(), first.data(), first.size()) != 0) ++bad;
    ++checks;
  } while (written.load() < 1000);
  stop = true;
  writer.join();
  EXPECT_EQ(0, std::memcmp(h.data(), first.data(), first.size()));
  EXPECT_EQ(bad, 0);
  EXPECT_GT(checks, 0);
  EXPECT_GE(r.sequence(), 1001u);
}

TEST(Handles, AReadOnlyAttachmentCopiesInsteadOfHolding) {
  auto m = makeMemory("rohold");
  BinaryWriter w = m->binaryWriter("f", 1000, "Camera");
  auto ro = Memory::attach(m->instance(), Memory::Access::ReadOnly);
  BinaryReader r = ro->binaryReader("f");
  EXPECT_FALSE(static_cast<bool>(r.hold()));
  auto p = pattern(1000, 5);
  w.write(p.data(), p.size());
  HeldBinary h = r.hold();
  ASSERT_TRUE(static_cast<bool>(h));
  auto q = pattern(1000, 6);
  for (int i = 0; i < 10; ++i) w.write(q.data(), q.size());
  EXPECT_EQ(0, std::memcmp(h.data(), p.data(), p.size()));
  EXPECT_EQ(h.stamp().sequence, 1u);
  EXPECT_EQ(r.sequence(), 11u);
  HeldBinary moved = std::move(h);
  EXPECT_EQ(0, std::memcmp(moved.data(), p.data(), p.size()));
}
