// The byte encoding of list values: round trips and every kind of malformed input.
#include "broker/memory/codec.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "memory_test_util.h"
#include "naokit/memory/memory.h"

using naokit::Binary;
using naokit::encodeValue;
using naokit::MemoryError;
using naokit::Value;
using naokit::memory_detail::decodeValue;
using naokit::test::messageOf;

namespace {
std::vector<std::uint8_t> enc(const Value& v) {
  std::vector<std::uint8_t> out;
  encodeValue(v, out);
  return out;
}
Value dec(const std::vector<std::uint8_t>& b) { return decodeValue(b.data(), b.size(), "K"); }
}  // namespace

TEST(Codec, BytesAreAsDocumented) {
  EXPECT_EQ(enc(Value(1)), (std::vector<std::uint8_t>{2, 1, 0, 0, 0}));
  EXPECT_EQ(enc(Value(1.0f)), (std::vector<std::uint8_t>{3, 0, 0, 0x80, 0x3f}));
  EXPECT_EQ(enc(Value("ab")), (std::vector<std::uint8_t>{4, 2, 0, 0, 0, 'a', 'b'}));
  EXPECT_EQ(enc(Value(Value::List{Value(true), Value()})), (std::vector<std::uint8_t>{7, 2, 0, 0, 0, 1, 1, 0}));
}

TEST(Codec, RoundTripsNestedValues) {
  Value v(Value::List{Value(-7), Value(std::vector<float>{1.f, 2.5f}), Value(Binary{{0, 255}}),
                      Value(Value::List{Value("x"), Value(Value::List{})}), Value(false)});
  EXPECT_EQ(dec(enc(v)), v);
}

TEST(Codec, MalformedInputNamesKeyAndOffset) {
  EXPECT_EQ(messageOf<MemoryError>([&] { dec({}); }),
            "key 'K': malformed list value at byte 0: truncated: 1 bytes needed, 0 left");
  EXPECT_EQ(messageOf<MemoryError>([&] { dec({9}); }), "key 'K': malformed list value at byte 0: unknown value type 9");
  EXPECT_EQ(messageOf<MemoryError>([&] { dec({1, 2}); }), "key 'K': malformed list value at byte 1: bool byte 2");
  EXPECT_EQ(messageOf<MemoryError>([&] {
              dec({2, 1, 0});
            }),
            "key 'K': malformed list value at byte 1: truncated: 4 bytes needed, 2 left");
  EXPECT_EQ(messageOf<MemoryError>([&] {
              dec({4, 5, 0, 0, 0, 'a'});
            }),
            "key 'K': malformed list value at byte 1: length 5 exceeds the 1 bytes left");
  EXPECT_EQ(messageOf<MemoryError>([&] {
              dec({7, 0xff, 0xff, 0xff, 0xff});
            }),
            "key 'K': malformed list value at byte 1: length 4294967295 exceeds the 0 bytes left");
  EXPECT_EQ(messageOf<MemoryError>([&] {
              dec({0, 0});
            }),
            "key 'K': malformed list value at byte 1: 1 bytes after the value");
  std::vector<std::uint8_t> deep;
  for (int i = 0; i < 70; ++i) deep.insert(deep.end(), {7, 1, 0, 0, 0});
  deep.push_back(0);
  EXPECT_THAT(messageOf<MemoryError>([&] { dec(deep); }), testing::HasSubstr("nested deeper than 64"));
}
