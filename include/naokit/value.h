// naokit::Value: the variant that crosses module boundaries (method arguments and results, generic
// blackboard access), NAOqi's ALValue in spirit: none, bool, int, float, string, float vector (joint
// angles), binary (an image) and lists of values.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

namespace naokit {

enum class ValueType : std::uint8_t { None, Bool, Int, Float, String, FloatVector, Binary, List };

const char* toString(ValueType t);

struct Binary {
  std::vector<std::uint8_t> bytes;
  bool operator==(const Binary& o) const { return bytes == o.bytes; }
};

class TypeError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Value {
 public:
  using List = std::vector<Value>;

  Value() = default;
  Value(bool b) : v_(b) {}
  Value(int i) : v_(static_cast<std::int32_t>(i)) {}
  Value(float f) : v_(f) {}
  Value(double d) : v_(static_cast<float>(d)) {}
  Value(const char* s) : v_(std::string(s)) {}
  Value(std::string s) : v_(std::move(s)) {}
  Value(std::vector<float> f) : v_(std::move(f)) {}
  Value(Binary b) : v_(std::move(b)) {}
  Value(List l) : v_(std::move(l)) {}

  ValueType type() const { return static_cast<ValueType>(v_.index()); }
  bool isNone() const { return type() == ValueType::None; }

  bool asBool() const { return get<bool>(ValueType::Bool); }
  std::int32_t asInt() const { return get<std::int32_t>(ValueType::Int); }
  // An int widens to float (a caller that passes 1 for a float parameter means 1.0).
  float asFloat() const;
  const std::string& asString() const { return get<std::string>(ValueType::String); }
  const std::vector<float>& asFloatVector() const { return get<std::vector<float>>(ValueType::FloatVector); }
  const Binary& asBinary() const { return get<Binary>(ValueType::Binary); }
  const List& asList() const { return get<List>(ValueType::List); }

  // A readable, JSON-like rendering (binary as its size), for tools and error messages.
  std::string toString() const;

  bool operator==(const Value& o) const { return v_ == o.v_; }
  bool operator!=(const Value& o) const { return !(*this == o); }

 private:
  template <class T>
  const T& get(ValueType want) const {
    if (const T* p = std::get_if<T>(&v_)) return *p;
    throw TypeError(std::string("value is ") + naokit::toString(type()) + ", not " + naokit::toString(want));
  }
  std::variant<std::monostate, bool, std::int32_t, float, std::string, std::vector<float>, Binary, List> v_;
};

}  // namespace naokit
