#include <gtest/gtest.h>

#include <string>

#include "broker_test_util.h"
#include "naokit/broker/broker.h"
#include "naokit/broker/control.h"

using namespace brokertest;
using naokit::ControlClient;
using naokit::ControlError;
using naokit::Value;

TEST(BrokerControl, ValueEncodingRoundTrips) {
  Value::List inner{Value(1), Value("x")};
  Value v(Value::List{Value(), Value(true), Value(-7), Value(1.5f), Value("héllo"), Value(std::vector<float>{1, -2.5f}),
                      Value(naokit::Binary{{0, 255, 7}}), Value(inner)});
  std::vector<std::uint8_t> bytes;
  naokit::encodeValue(v, bytes);
  std::size_t off = 0;
  EXPECT_EQ(naokit::decodeValue(bytes, off), v);
  EXPECT_EQ(off, bytes.size());
  // Byte layout of an int: type byte, little-endian int32.
  std::vector<std::uint8_t> i;
  naokit::encodeValue(Value(0x01020304), i);
  EXPECT_EQ(i, (std::vector<std::uint8_t>{static_cast<std::uint8_t>(naokit::ValueType::Int), 4, 3, 2, 1}));
}

TEST(BrokerControl, MalformedMessagesNameTheByteOffset) {
  std::vector<std::uint8_t> bytes;
  naokit::encodeValue(Value("abcdef"), bytes);
  bytes.resize(bytes.size() - 2);
  std::size_t off = 0;
  try {
    naokit::decodeValue(bytes, off);
    FAIL() << "no error";
  } catch (const ControlError& e) {
    EXPECT_STREQ(e.what(), "control message: length 6 exceeds the 4 bytes left at byte 1");
  }
  std::vector<std::uint8_t> unknown{42};
  off = 0;
  EXPECT_THROW(naokit::decodeValue(unknown, off), ControlError);
}

TEST(BrokerControl, CallsThroughTheSocket) {
  std::string inst = uniqueInstance("ctl");
  naokit::Config c =
      naokit::parseConfig("[broker]\ninstance = " + inst + "\n" + module("a", "thread = motion"), "t.conf");
  naokit::Broker b(c, quiet());
  b.load();
  b.start();
  ControlClient client(inst);
  EXPECT_EQ(client.listModules(), (std::vector<std::string>{"a"}));
  std::vector<std::string> ms = client.listMethods("a");
  ASSERT_FALSE(ms.empty());
  EXPECT_EQ(ms[0], "add(a: int, b: int) -> int");
  EXPECT_NE(client.methodHelp("a", "add").find("returns: the sum"), std::string::npos);
  EXPECT_EQ(client.callText("a", "add", {"40", "2"}).asInt(), 42);
  EXPECT_EQ(client.call("a", "echo", {Value(std::vector<float>{1, 2})}), Value(std::vector<float>{1, 2}));
  try {
    client.callText("a", "nope", {});
    FAIL() << "no error";
  } catch (const ControlError& e) {
    EXPECT_NE(std::string(e.what()).find("a.nope: module 'a' has no method 'nope'"), std::string::npos) << e.what();
  }
  try {
    client.callText("a", "add", {"1"});
    FAIL() << "no error";
  } catch (const ControlError& e) {
    EXPECT_STREQ(e.what(), "a.add: expects 2 argument(s) (a: int, b: int), got 1");
  }
  b.shutdown();
  try {
    client.listModules();
    FAIL() << "no error";
  } catch (const ControlError& e) {
    EXPECT_NE(std::string(e.what()).find("no broker instance '" + inst + "'"), std::string::npos) << e.what();
  }
}
