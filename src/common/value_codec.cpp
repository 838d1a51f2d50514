#include "naokit/value_codec.h"

#include <cstring>

namespace naokit {

namespace {
constexpr int kMaxDepth = 64;

void put32(std::vector<std::uint8_t>& out, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
}
void putFloat(std::vector<std::uint8_t>& out, float f) {
  std::uint32_t u;
  std::memcpy(&u, &f, 4);
  put32(out, u);
}

class Decoder {
 public:
  Decoder(const std::uint8_t* d, std::size_t n, std::size_t pos) : d_(d), n_(n), pos_(pos) {}
  std::size_t position() const { return pos_; }

  Value value(int depth) {
    if (depth > kMaxDepth) throw ValueCodecError("lists nested deeper than " + std::to_string(kMaxDepth), pos_);
    const std::size_t at = pos_;
    const std::uint8_t t = byte();
    switch (static_cast<ValueType>(t)) {
      case ValueType::None:
        return Value();
      case ValueType::Bool: {
        const std::uint8_t b = byte();
        if (b > 1) throw ValueCodecError("bool byte " + std::to_string(b), at + 1);
        return Value(b == 1);
      }
      case ValueType::Int:
        return Value(static_cast<std::int32_t>(u32()));
      case ValueType::Float:
        return Value(toFloat(u32()));
      case ValueType::String: {
        const std::uint32_t len = count(1);
        std::string s(reinterpret_cast<const char*>(d_ + pos_), len);
        pos_ += len;
        return Value(std::move(s));
      }
      case ValueType::FloatVector: {
        const std::uint32_t len = count(4);
        std::vector<float> f(len);
        for (auto& x : f) x = toFloat(u32());
        return Value(std::move(f));
      }
      case ValueType::Binary: {
        const std::uint32_t len = count(1);
        Binary b;
        b.bytes.assign(d_ + pos_, d_ + pos_ + len);
        pos_ += len;
        return Value(std::move(b));
      }
      case ValueType::List: {
        const std::uint32_t len = count(1);  // every element takes at least one byte
        Value::List l;
        l.reserve(len);
        for (std::uint32_t i = 0; i < len; ++i) l.push_back(value(depth + 1));
        return Value(std::move(l));
      }
    }
    throw ValueCodecError("unknown value type " + std::to_string(t), at);
  }

 private:
  void need(std::uint64_t k) const {
    if (pos_ > n_ || k > n_ - pos_)
      throw ValueCodecError(
          "truncated: " + std::to_string(k) + " bytes needed, " + std::to_string(pos_ > n_ ? 0 : n_ - pos_) + " left",
          pos_);
  }
  std::uint8_t byte() {
    need(1);
    return d_[pos_++];
  }
  std::uint32_t u32() {
    need(4);
    std::uint32_t v = 0;
    for (int i = 0; i < 4; ++i) v |= static_cast<std::uint32_t>(d_[pos_ + i]) << (8 * i);
    pos_ += 4;
    return v;
  }
  // A length prefix, checked against what is left before anything is allocated.
  std::uint32_t count(std::uint64_t elementBytes) {
    const std::size_t at = pos_;
    const std::uint32_t len = u32();
    if (static_cast<std::uint64_t>(len) * elementBytes > n_ - pos_)
      throw ValueCodecError(
          "length " + std::to_string(len) + " exceeds the " + std::to_string(n_ - pos_) + " bytes left", at);
    return len;
  }
  static float toFloat(std::uint32_t u) {
    float f;
    std::memcpy(&f, &u, 4);
    return f;
  }

  const std::uint8_t* d_;
  std::size_t n_;
  std::size_t pos_;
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
      putFloat(out, v.asFloat());
      break;
    case ValueType::String:
      put32(out, static_cast<std::uint32_t>(v.asString().size()));
      out.insert(out.end(), v.asString().begin(), v.asString().end());
      break;
    case ValueType::FloatVector:
      put32(out, static_cast<std::uint32_t>(v.asFloatVector().size()));
      for (float f : v.asFloatVector()) putFloat(out, f);
      break;
    case ValueType::Binary:
      put32(out, static_cast<std::uint32_t>(v.asBinary().bytes.size()));
      out.insert(out.end(), v.asBinary().bytes.begin(), v.asBinary().bytes.end());
      break;
    case ValueType::List:
      put32(out, static_cast<std::uint32_t>(v.asList().size()));
      for (const auto& e : v.asList()) encodeValue(e, out);
      break;
  }
}

Value decodeValue(const std::uint8_t* data, std::size_t n, std::size_t& offset) {
  Decoder d(data, n, offset);
  Value v = d.value(0);
  offset = d.position();
  return v;
}

}  // namespace naokit
