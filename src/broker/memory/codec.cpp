#include "broker/memory/codec.h"

#include <cstring>

#include "naokit/memory/memory.h"

namespace naokit::memory_detail {

namespace {
constexpr int kMaxDepth = 64;

void put32(std::vector<std::uint8_t>& out, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
}
std::uint32_t floatBits(float f) {
  std::uint32_t u;
  std::memcpy(&u, &f, 4);
  return u;
}

class Decoder {
 public:
  Decoder(const std::uint8_t* d, std::size_t n, const std::string& key) : d_(d), n_(n), key_(key) {}
  Value value(int depth) {
    if (depth > kMaxDepth) fail("lists nested deeper than " + std::to_string(kMaxDepth));
    std::size_t at = pos_;
    std::uint8_t t = byte();
    switch (static_cast<ValueType>(t)) {
      case ValueType::None:
        return Value();
      case ValueType::Bool: {
        std::uint8_t b = byte();
        if (b > 1) fail("bool byte " + std::to_string(b), at + 1);
        return Value(b == 1);
      }
      case ValueType::Int:
        return Value(static_cast<std::int32_t>(u32()));
      case ValueType::Float:
        return Value(toFloat(u32()));
      case ValueType::String: {
        std::uint32_t len = count(1);
        std::string s(reinterpret_cast<const char*>(d_ + pos_), len);
        pos_ += len;
        return Value(std::move(s));
      }
      case ValueType::FloatVector: {
        std::uint32_t len = count(4);
        std::vector<float> f(len);
        for (auto& x : f) x = toFloat(u32());
        return Value(std::move(f));
      }
      case ValueType::Binary: {
        std::uint32_t len = count(1);
        Binary b;
        b.bytes.assign(d_ + pos_, d_ + pos_ + len);
        pos_ += len;
        return Value(std::move(b));
      }
      case ValueType::List: {
        std::uint32_t len = count(1);
        Value::List l;
        l.reserve(len);
        for (std::uint32_t i = 0; i < len; ++i) l.push_back(value(depth + 1));
        return Value(std::move(l));
      }
    }
    fail("unknown type byte " + std::to_string(t), at);
  }
  void end() {
    if (pos_ != n_) fail(std::to_string(n_ - pos_) + " bytes after the value");
  }

 private:
  [[noreturn]] void fail(const std::string& what, std::size_t at = SIZE_MAX) {
    throw MemoryError("key '" + key_ + "': malformed list value at byte " + std::to_string(at == SIZE_MAX ? pos_ : at) +
                      ": " + what);
  }
  std::uint8_t byte() {
    if (pos_ >= n_) fail("truncated");
    return d_[pos_++];
  }
  std::uint32_t u32() {
    if (n_ - pos_ < 4) fail("truncated");
    std::uint32_t v = 0;
    for (int i = 0; i < 4; ++i) v |= static_cast<std::uint32_t>(d_[pos_ + i]) << (8 * i);
    pos_ += 4;
    return v;
  }
  // A length prefix whose elements take at least `each` bytes: checked against what is left.
  std::uint32_t count(std::size_t each) {
    std::size_t at = pos_;
    std::uint32_t c = u32();
    if (c > (n_ - pos_) / each) fail("length " + std::to_string(c) + " exceeds the remaining bytes", at);
    return c;
  }
  static float toFloat(std::uint32_t u) {
    float f;
    std::memcpy(&f, &u, 4);
    return f;
  }
  const std::uint8_t* d_;
  std::size_t n_;
  const std::string& key_;
  std::size_t pos_ = 0;
};
}  // namespace

void encodeValue(const Value& v, std::vector<std::uint8_t>& out) {
  out.push_back(static_cast<std::uint8_t>(v.type()));
  switch (v.type()) {
    case ValueType::None:
      break;
    case ValueType::Bool:
      out.push_back(v.asBool() ? 1 : 0);
      break;
    case ValueType::Int:
      put32(out, static_cast<std::uint32_t>(v.asInt()));
      break;
    case ValueType::Float:
      put32(out, floatBits(v.asFloat()));
      break;
    case ValueType::String:
      put32(out, static_cast<std::uint32_t>(v.asString().size()));
      out.insert(out.end(), v.asString().begin(), v.asString().end());
      break;
    case ValueType::FloatVector:
      put32(out, static_cast<std::uint32_t>(v.asFloatVector().size()));
      for (float f : v.asFloatVector()) put32(out, floatBits(f));
      break;
    case ValueType::Binary:
      put32(out, static_cast<std::uint32_t>(v.asBinary().bytes.size()));
      out.insert(out.end(), v.asBinary().bytes.begin(), v.asBinary().bytes.end());
      break;
    case ValueType::List:
      put32(out, static_cast<std::uint32_t>(v.asList().size()));
      for (const Value& e : v.asList()) encodeValue(e, out);
      break;
  }
}

Value decodeValue(const std::uint8_t* data, std::size_t n, const std::string& key) {
  Decoder d(data, n, key);
  Value v = d.value(0);
  d.end();
  return v;
}

}  // namespace naokit::memory_detail
