// The control channel of a running broker: `naokit call` and other processes reach its method
// registry through a Unix stream socket per instance, $NAOKIT_RUNTIME_DIR/naokit-<instance>.sock
// (default /tmp). One request per connection; messages are length-prefixed and defined byte by byte
// (docs/broker.md), so robot (i386) and host (x86-64) builds talk to each other.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "naokit/value.h"
#include "naokit/value_codec.h"

namespace naokit {

class ControlError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

std::string controlSocketPath(const std::string& instance);

// Values travel in naokit's one Value encoding (naokit/value_codec.h); this overload throws
// ControlError naming the byte offset of a truncated or malformed message.
Value decodeValue(const std::vector<std::uint8_t>& in, std::size_t& offset);

class ControlClient {
 public:
  explicit ControlClient(std::string instance, double timeoutS = 10.0);
  std::vector<std::string> listModules() const;
  std::vector<std::string> listMethods(const std::string& module) const;  // signatures
  std::string methodHelp(const std::string& module, const std::string& method) const;
  // Arguments as text, converted by the broker to the declared parameter types.
  Value callText(const std::string& module, const std::string& method, const std::vector<std::string>& args) const;
  Value call(const std::string& module, const std::string& method, const Value::List& args) const;

 private:
  Value request(std::uint8_t op, const Value::List& fields) const;
  std::string instance_;
  double timeoutS_;
};

}  // namespace naokit
