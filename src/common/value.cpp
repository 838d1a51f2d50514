#include "naokit/value.h"

#include <cstdio>

namespace naokit {

const char* toString(ValueType t) {
  switch (t) {
    case ValueType::None:
      return "none";
    case ValueType::Bool:
      return "bool";
    case ValueType::Int:
      return "int";
    case ValueType::Float:
      return "float";
    case ValueType::String:
      return "string";
    case ValueType::FloatVector:
      return "float vector";
    case ValueType::Binary:
      return "binary";
    case ValueType::List:
      return "list";
  }
  return "unknown";
}

float Value::asFloat() const {
  if (type() == ValueType::Int) return static_cast<float>(std::get<std::int32_t>(v_));
  return get<float>(ValueType::Float);
}

namespace {
std::string quoted(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", static_cast<unsigned>(c));
      out += buf;
    } else {
      out += c;
    }
  }
  return out + "\"";
}
std::string number(float f) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", static_cast<double>(f));
  return buf;
}
}  // namespace

std::string Value::toString() const {
  switch (type()) {
    case ValueType::None:
      return "null";
    case ValueType::Bool:
      return asBool() ? "true" : "false";
    case ValueType::Int:
      return std::to_string(asInt());
    case ValueType::Float:
      return number(std::get<float>(v_));
    case ValueType::String:
      return quoted(asString());
    case ValueType::FloatVector: {
      std::string out = "[";
      for (std::size_t i = 0; i < asFloatVector().size(); ++i) out += (i ? ", " : "") + number(asFloatVector()[i]);
      return out + "]";
    }
    case ValueType::Binary:
      return "<binary " + std::to_string(asBinary().bytes.size()) + " bytes>";
    case ValueType::List: {
      std::string out = "[";
      for (std::size_t i = 0; i < asList().size(); ++i) out += (i ? ", " : "") + asList()[i].toString();
      return out + "]";
    }
  }
  return "?";
}

}  // namespace naokit
