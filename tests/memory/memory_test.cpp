// The by-name (NAOqi) API of the blackboard, segment creation and attachment, and bad input.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "memory_test_util.h"
#include "naokit/clock.h"
#include "naokit/memory/memory.h"

using naokit::Binary;
using naokit::KeyError;
using naokit::Memory;
using naokit::MemoryError;
using naokit::TypeError;
using naokit::Value;
using naokit::ValueType;
using naokit::test::makeMemory;
using naokit::test::messageOf;
using naokit::test::smallOptions;
using naokit::test::uniqueInstance;
using testing::HasSubstr;

TEST(Memory, RoundTripsEveryType) {
  auto m = makeMemory("types");
  const std::vector<float> joints{0.1f, -0.2f, 1.5f};
  const Binary frame{{0, 1, 2, 250, 255}};
  const Value list(Value::List{Value(1), Value("two"), Value(Value::List{Value(3.5f), Value()}), Value(frame)});
  m->insertData("none", Value());
  m->insertData("bool", true);
  m->insertData("int", -42);
  m->insertData("float", 2.75f);
  m->insertData("string", "Device/SubDeviceList");
  m->insertData("joints", joints);
  m->insertData("frame", frame);
  m->insertData("list", list);
  EXPECT_TRUE(m->getData("none").isNone());
  EXPECT_EQ(m->getData("bool"), Value(true));
  EXPECT_EQ(m->getData("int"), Value(-42));
  EXPECT_EQ(m->getData("float"), Value(2.75f));
  EXPECT_EQ(m->getData("string"), Value("Device/SubDeviceList"));
  EXPECT_EQ(m->getData("joints"), Value(joints));
  EXPECT_EQ(m->getData("frame"), Value(frame));
  EXPECT_EQ(m->getData("list"), list);
  for (const char* k : {"none", "bool", "int", "float", "string", "joints", "frame", "list"})
    EXPECT_EQ(m->info(k)->sequence, 1u) << k;
  EXPECT_EQ(m->info("joints")->type, ValueType::FloatVector);
  EXPECT_EQ(m->info("frame")->type, ValueType::Binary);
  EXPECT_EQ(m->info("list")->type, ValueType::List);
}

TEST(Memory, OverwritesKeepTheNewestValueAndCountSequences) {
  auto m = makeMemory("seq");
  EXPECT_FALSE(m->info("k").has_value());
  std::int64_t before = naokit::monotonicMicros();
  for (int i = 0; i < 5; ++i) m->insertData("k", i, "Motion");
  std::int64_t after = naokit::monotonicMicros();
  EXPECT_EQ(m->getData("k"), Value(4));
  auto info = m->info("k");
  ASSERT_TRUE(info.has_value());
  EXPECT_EQ(info->name, "k");
  EXPECT_EQ(info->type, ValueType::Int);
  EXPECT_EQ(info->sequence, 5u);
  EXPECT_GE(info->timestamp_us, before);
  EXPECT_LE(info->timestamp_us, after);
  EXPECT_EQ(info->bytes, 4u);
  EXPECT_EQ(info->writer, "Motion");
  m->insertData("s", "abc");
  m->insertData("s", "a longer string");
  EXPECT_EQ(m->getData("s"), Value("a longer string"));
  EXPECT_EQ(m->info("s")->bytes, 15u);
  EXPECT_EQ(m->info("s")->capacity, 256u);
  m->insertData("f", Binary{{1, 2, 3}});
  m->insertData("f", Binary{{4, 5}});
  EXPECT_EQ(m->info("f")->sequence, 2u);
  EXPECT_EQ(m->info("f")->bytes, 2u);
  EXPECT_EQ(m->getData("f"), Value(Binary{{4, 5}}));
}

TEST(Memory, IntWidensIntoAFloatKeyButOtherTypeChangesAreTypeErrors) {
  auto m = makeMemory("widen");
  m->insertData("f", 1.5f);
  m->insertData("f", 3);
  EXPECT_EQ(m->getData("f"), Value(3.0f));
  m->insertData("i", 3);
  std::string msg = messageOf<TypeError>([&] { m->insertData("i", 1.5f); });
  EXPECT_EQ(msg, "key 'i' holds int, cannot store float");
  m->insertData("j", std::vector<float>(26, 0.f));
  msg = messageOf<TypeError>([&] { m->insertData("j", "text"); });
  EXPECT_EQ(msg, "key 'j' holds float vector, cannot store string");
  msg = messageOf<TypeError>([&] { m->insertData("j", std::vector<float>(25, 0.f)); });
  EXPECT_EQ(msg, "key 'j' holds 26 floats, cannot store 25");
  EXPECT_EQ(m->info("j")->sequence, 1u);  // the failed writes wrote nothing
}

TEST(Memory, UnknownAndRemovedKeysAreKeyErrors) {
  auto m = makeMemory("unknown");
  EXPECT_EQ(messageOf<KeyError>([&] { m->getData("Device/Nothing"); }), "getData: unknown key 'Device/Nothing'");
  EXPECT_EQ(messageOf<KeyError>([&] { m->removeData("Device/Nothing"); }), "removeData: unknown key 'Device/Nothing'");
  m->insertData("k", 1);
  m->removeData("k");
  EXPECT_THROW(m->getData("k"), KeyError);
  EXPECT_FALSE(m->info("k").has_value());
  EXPECT_THROW(m->removeData("k"), KeyError);
  // A removed key may be made again, with another type.
  m->insertData("k", "now a string");
  EXPECT_EQ(m->getData("k"), Value("now a string"));
  EXPECT_EQ(m->info("k")->type, ValueType::String);
}

TEST(Memory, ReinsertingARemovedKeyReusesItsStorageAndContinuesItsSequence) {
  auto m = makeMemory("reuse");
  m->insertData("k", 1);
  m->insertData("k", 2);
  std::size_t used = m->usage().storageBytes;
  m->removeData("k");
  m->insertData("k", 7);
  EXPECT_EQ(m->usage().storageBytes, used);
  EXPECT_EQ(m->getData("k"), Value(7));
  EXPECT_EQ(m->info("k")->sequence, 3u);
  // A different kind of value needs new storage.
  m->removeData("k");
  m->insertData("k", Binary{{1}});
  EXPECT_GT(m->usage().storageBytes, used);
  EXPECT_EQ(m->getData("k"), Value(Binary{{1}}));
}

TEST(Memory, OneWriterPerKey) {
  auto m = makeMemory("writer");
  m->insertData("Motion/Request", 1, "Behaviour");
  m->insertData("Motion/Request", 2, "Behaviour");
  std::string msg = messageOf<KeyError>([&] { m->insertData("Motion/Request", 3, "Vision"); });
  EXPECT_EQ(msg, "key 'Motion/Request' is written by 'Behaviour'; 'Vision' may not write it too (one writer per key)");
  msg = messageOf<KeyError>([&] { m->insertData("Motion/Request", 3); });
  EXPECT_THAT(msg, HasSubstr("(unnamed writer)"));
  EXPECT_EQ(m->getData("Motion/Request"), Value(2));
}

TEST(Memory, BadNamesAreRejected) {
  auto m = makeMemory("names");
  EXPECT_THAT(messageOf<KeyError>([&] { m->insertData("", 1); }), HasSubstr("must have 1 to 127 bytes"));
  std::string longKey(128, 'k');
  EXPECT_THAT(messageOf<KeyError>([&] { m->insertData(longKey, 1); }), HasSubstr("(it has 128)"));
  m->insertData(std::string(127, 'k'), 1);  // the longest allowed
  EXPECT_EQ(m->getData(std::string(127, 'k')), Value(1));
  EXPECT_THAT(messageOf<KeyError>([&] { m->insertData(std::string("a\0b", 3), 1); }),
              HasSubstr("contains a NUL byte at offset 1"));
  EXPECT_THAT(messageOf<KeyError>([&] { m->insertData("k", 1, std::string(64, 'w')); }),
              HasSubstr("longer than 63 bytes"));
  EXPECT_THAT(messageOf<MemoryError>([&] { Memory::create(smallOptions("bad/name")); }),
              HasSubstr("may contain only letters"));
  EXPECT_THROW(Memory::create(smallOptions("")), MemoryError);
  EXPECT_THROW(Memory::attach("bad name", Memory::Access::ReadOnly), MemoryError);
}

TEST(Memory, BadOptionsAreRejected) {
  EXPECT_THAT(messageOf<MemoryError>([&] { Memory::create(smallOptions(uniqueInstance("opt"), 100)); }),
              HasSubstr("capacityBytes"));
  EXPECT_THAT(messageOf<MemoryError>([&] { Memory::create(smallOptions(uniqueInstance("opt"), 1u << 20, 0)); }),
              HasSubstr("maxKeys"));
}

TEST(Memory, ListsFilteredKeysInOrder) {
  auto m = makeMemory("list");
  m->insertData("Device/SubDeviceList/HeadYaw/Position/Sensor/Value", 0.1f);
  m->insertData("Device/SubDeviceList/HeadPitch/Position/Sensor/Value", 0.2f);
  m->insertData("Device/SubDeviceList/HeadYaw/Position/Actuator/Value", 0.3f);
  m->insertData("Vision/Ball", 1);
  m->insertData("Gone", 1);
  m->removeData("Gone");
  EXPECT_THAT(m->getDataList(),
              testing::ElementsAre("Device/SubDeviceList/HeadPitch/Position/Sensor/Value",
                                   "Device/SubDeviceList/HeadYaw/Position/Actuator/Value",
                                   "Device/SubDeviceList/HeadYaw/Position/Sensor/Value", "Vision/Ball"));
  EXPECT_THAT(m->getDataList("HeadYaw"), testing::ElementsAre("Device/SubDeviceList/HeadYaw/Position/Actuator/Value",
                                                              "Device/SubDeviceList/HeadYaw/Position/Sensor/Value"));
  EXPECT_TRUE(m->getDataList("nothing").empty());
  EXPECT_EQ(m->usage().keys, 4u);
}

TEST(Memory, ManyKeysAllFoundAgain) {
  auto m = makeMemory("many", 4u << 20, 2000);
  for (int i = 0; i < 2000; ++i) m->insertData("Device/SubDeviceList/Key" + std::to_string(i) + "/Value", i);
  for (int i = 0; i < 2000; ++i)
    ASSERT_EQ(m->getData("Device/SubDeviceList/Key" + std::to_string(i) + "/Value"), Value(i)) << i;
  EXPECT_EQ(m->getDataList().size(), 2000u);
  EXPECT_THROW(m->insertData("one too many", 1), MemoryError);
}

TEST(Memory, DeclaredButUnwrittenKeys) {
  auto m = makeMemory("declare");
  m->declareData("Vision/Frame", ValueType::Binary, 640 * 480 * 2, "Camera");
  m->declareData("Vision/Frame", ValueType::Binary, 640 * 480 * 2, "Camera");  // again: a no-op
  m->declareData("Behaviour/Say", ValueType::String, 1000, "Behaviour");
  EXPECT_EQ(messageOf<KeyError>([&] { m->getData("Vision/Frame"); }),
            "getData: key 'Vision/Frame' has been declared but not written yet");
  auto info = m->info("Behaviour/Say");
  ASSERT_TRUE(info.has_value());
  EXPECT_EQ(info->sequence, 0u);
  EXPECT_EQ(info->capacity, 1000u);
  EXPECT_EQ(info->writer, "Behaviour");
  m->insertData("Behaviour/Say", std::string(1000, 'a'), "Behaviour");
  EXPECT_EQ(m->getData("Behaviour/Say").asString().size(), 1000u);
  EXPECT_THROW(m->declareData("Vision/Frame", ValueType::String, 10, "Camera"), TypeError);
  EXPECT_THROW(m->declareData("Vision/Frame", ValueType::Binary, 10, "Vision"), KeyError);
  EXPECT_THAT(messageOf<MemoryError>([&] { m->declareData("Vision/Frame", ValueType::Binary, 1u << 20, "Camera"); }),
              HasSubstr("capacity"));
  EXPECT_THAT(messageOf<MemoryError>([&] { m->declareData("b", ValueType::Binary, 100, "x", 1); }),
              HasSubstr("2 to 8 buffers"));
  EXPECT_THAT(messageOf<MemoryError>([&] { m->declareData("b", ValueType::Binary, 0, "x"); }), HasSubstr("capacity"));
  EXPECT_THAT(messageOf<MemoryError>([&] { m->declareData("s", ValueType::String, 1u << 20, "x"); }),
              HasSubstr("exceeds the limit"));
}

TEST(Memory, ValuesLargerThanTheirCapacityAreErrors) {
  auto m = makeMemory("capacity");
  m->insertData("s", "short");
  std::string msg = messageOf<MemoryError>([&] { m->insertData("s", std::string(300, 'x')); });
  EXPECT_THAT(msg, HasSubstr("key 's'"));
  EXPECT_THAT(msg, HasSubstr("300 bytes exceeds its capacity of 256"));
  m->insertData("b", Binary{std::vector<std::uint8_t>(100, 1)});
  m->insertData("b", Binary{std::vector<std::uint8_t>(50, 2)});  // smaller is fine
  EXPECT_EQ(m->getData("b").asBinary().bytes.size(), 50u);
  EXPECT_THROW(m->insertData("b", Binary{std::vector<std::uint8_t>(101, 1)}), MemoryError);
}

TEST(Memory, FullTableAndFullStorageAreClearErrors) {
  auto m = makeMemory("full", 8192, 4);
  for (int i = 0; i < 4; ++i) m->insertData("k" + std::to_string(i), i);
  std::string msg = messageOf<MemoryError>([&] { m->insertData("k4", 4); });
  EXPECT_THAT(msg, HasSubstr("key table is full (4 keys"));
  EXPECT_THAT(msg, HasSubstr("'k4'"));
  auto n = makeMemory("full", 8192, 16);
  msg = messageOf<MemoryError>([&] { n->insertData("big", Binary{std::vector<std::uint8_t>(8192, 0)}); });
  EXPECT_THAT(msg, HasSubstr("value storage is full: key 'big' needs"));
  n->insertData("small", 1);  // the failed key took no storage
  EXPECT_EQ(n->getData("small"), Value(1));
}

TEST(Memory, AttachSeesTheSameKeysAndTheCreatorUnlinks) {
  std::string name = uniqueInstance("attach");
  {
    auto m = Memory::create(smallOptions(name));
    m->insertData("k", 5, "A");
    m->insertData("frame", Binary{{9, 8, 7}}, "Camera");
    EXPECT_TRUE(Memory::running(name));
    auto ro = Memory::attach(name, Memory::Access::ReadOnly);
    auto rw = Memory::attach(name, Memory::Access::ReadWrite);
    EXPECT_EQ(ro->instance(), name);
    EXPECT_EQ(ro->access(), Memory::Access::ReadOnly);
    EXPECT_EQ(ro->getData("k"), Value(5));
    EXPECT_EQ(ro->getData("frame"), Value(Binary{{9, 8, 7}}));
    EXPECT_EQ(ro->info("frame")->sequence, 1u);
    rw->insertData("k", 6, "A");
    rw->insertData("fromRw", "hello");
    EXPECT_EQ(m->getData("k"), Value(6));
    EXPECT_EQ(ro->getData("fromRw"), Value("hello"));
    EXPECT_EQ(ro->getDataList(), m->getDataList());
    EXPECT_THAT(messageOf<MemoryError>([&] { ro->insertData("k", 7, "A"); }), HasSubstr("attached read-only"));
    EXPECT_THROW(ro->removeData("k"), MemoryError);
    EXPECT_THROW(ro->declareData("x", ValueType::Int, 4), MemoryError);
    EXPECT_THROW(ro->floatVectorWriter("x", 3, "A"), MemoryError);
    rw.reset();  // an attacher leaving does not unlink
    EXPECT_TRUE(Memory::running(name));
  }
  EXPECT_FALSE(Memory::running(name));
  EXPECT_EQ(messageOf<MemoryError>([&] { Memory::attach(name, Memory::Access::ReadOnly); }),
            "no naokit broker instance '" + name + "' is running (no shared memory /naokit-" + name + ")");
}

TEST(Memory, ALiveOwnerIsAnError) {
  auto m = makeMemory("live");
  std::string msg = messageOf<MemoryError>([&] { Memory::create(smallOptions(m->instance())); });
  EXPECT_THAT(msg, HasSubstr("is in use"));
  EXPECT_THAT(msg, HasSubstr("(this process)"));
  m->insertData("still", 1);
  EXPECT_EQ(m->getData("still"), Value(1));
}
