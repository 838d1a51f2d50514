#include "naokit/broker/control.h"

#include "naokit/value_codec.h"

#include <poll.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>

#include "control_wire.h"
#include "naokit/clock.h"

namespace naokit {

std::string controlSocketPath(const std::string& instance) {
  const char* dir = std::getenv("NAOKIT_RUNTIME_DIR");
  std::string d = dir && *dir ? dir : "/tmp";
  return d + "/naokit-" + instance + ".sock";
}

namespace {

void put32(std::vector<std::uint8_t>& out, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
}

std::uint32_t get32(const std::vector<std::uint8_t>& in, std::size_t& off) {
  if (in.size() - off < 4 || off > in.size())
    throw ControlError("control message truncated at byte " + std::to_string(off) + " (need 4 bytes)");
  std::uint32_t v = 0;
  for (int i = 0; i < 4; ++i) v |= static_cast<std::uint32_t>(in[off + static_cast<std::size_t>(i)]) << (8 * i);
  off += 4;
  return v;
}

int connectTo(const std::string& instance) {
  std::string path = controlSocketPath(instance);
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  if (path.size() >= sizeof(addr.sun_path)) throw ControlError("control socket path too long: " + path);
  std::memcpy(addr.sun_path, path.c_str(), path.size() + 1);
  int fd = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd < 0) throw ControlError(std::string("socket(): ") + std::strerror(errno));
  if (::connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) != 0) {
    int e = errno;
    ::close(fd);
    throw ControlError("no broker instance '" + instance + "' answers on " + path + ": " + std::strerror(e) +
                       " (is naokit-broker running with this --instance?)");
  }
  return fd;
}

}  // namespace

Value decodeValue(const std::vector<std::uint8_t>& in, std::size_t& offset) {
  try {
    return naokit::decodeValue(in.data(), in.size(), offset);
  } catch (const ValueCodecError& e) {
    throw ControlError(std::string("control message: ") + e.what());
  }
}

namespace control {

void writeFrame(int fd, const std::vector<std::uint8_t>& payload, std::int64_t deadlineUs) {
  std::vector<std::uint8_t> buf;
  put32(buf, static_cast<std::uint32_t>(payload.size()));
  buf.insert(buf.end(), payload.begin(), payload.end());
  std::size_t done = 0;
  while (done < buf.size()) {
    std::int64_t left = deadlineUs - monotonicMicros();
    pollfd p{fd, POLLOUT, 0};
    if (left <= 0 || ::poll(&p, 1, static_cast<int>(left / 1000 + 1)) == 0)
      throw ControlError("control socket: timed out writing");
    ssize_t n = ::send(fd, buf.data() + done, buf.size() - done, MSG_NOSIGNAL);
    if (n < 0) {
      if (errno == EINTR || errno == EAGAIN) continue;
      throw ControlError(std::string("control socket: write failed: ") + std::strerror(errno));
    }
    done += static_cast<std::size_t>(n);
  }
}

static void readExact(int fd, std::uint8_t* dst, std::size_t n, std::int64_t deadlineUs) {
  std::size_t done = 0;
  while (done < n) {
    std::int64_t left = deadlineUs - monotonicMicros();
    pollfd p{fd, POLLIN, 0};
    if (left <= 0 || ::poll(&p, 1, static_cast<int>(left / 1000 + 1)) == 0)
      throw ControlError("control socket: timed out reading");
    ssize_t r = ::recv(fd, dst + done, n - done, 0);
    if (r < 0) {
      if (errno == EINTR || errno == EAGAIN) continue;
      throw ControlError(std::string("control socket: read failed: ") + std::strerror(errno));
    }
    if (r == 0) throw ControlError("control socket: peer closed the connection mid-message");
    done += static_cast<std::size_t>(r);
  }
}

std::vector<std::uint8_t> readFrame(int fd, std::int64_t deadlineUs) {
  std::vector<std::uint8_t> len(4);
  readExact(fd, len.data(), 4, deadlineUs);
  std::size_t off = 0;
  std::uint32_t n = get32(len, off);
  if (n > kMaxFrame) throw ControlError("control message of " + std::to_string(n) + " bytes exceeds the limit");
  std::vector<std::uint8_t> payload(n);
  readExact(fd, payload.data(), n, deadlineUs);
  return payload;
}

}  // namespace control

ControlClient::ControlClient(std::string instance, double timeoutS)
    : instance_(std::move(instance)), timeoutS_(timeoutS) {}

Value ControlClient::request(std::uint8_t op, const Value::List& fields) const {
  int fd = connectTo(instance_);
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  std::int64_t deadline = monotonicMicros() + static_cast<std::int64_t>(timeoutS_ * 1e6);
  std::vector<std::uint8_t> req{control::kMagic, control::kVersion, op};
  encodeValue(Value(fields), req);
  control::writeFrame(fd, req, deadline);
  std::vector<std::uint8_t> resp = control::readFrame(fd, deadline);
  if (resp.empty()) throw ControlError("control socket: empty response");
  std::size_t off = 1;
  Value v = decodeValue(resp, off);
  if (resp[0] != 0) throw ControlError(v.type() == ValueType::String ? v.asString() : v.toString());
  return v;
}

static std::vector<std::string> strings(const Value& v) {
  std::vector<std::string> out;
  for (const auto& e : v.asList()) out.push_back(e.asString());
  return out;
}

std::vector<std::string> ControlClient::listModules() const { return strings(request(control::ListModules, {})); }

std::vector<std::string> ControlClient::listMethods(const std::string& module) const {
  return strings(request(control::ListMethods, {Value(module)}));
}

std::string ControlClient::methodHelp(const std::string& module, const std::string& method) const {
  return request(control::Help, {Value(module), Value(method)}).asString();
}

Value ControlClient::callText(const std::string& module, const std::string& method,
                              const std::vector<std::string>& args) const {
  Value::List a;
  for (const auto& s : args) a.push_back(Value(s));
  return request(control::CallText, {Value(module), Value(method), Value(std::move(a))});
}

Value ControlClient::call(const std::string& module, const std::string& method, const Value::List& args) const {
  return request(control::Call, {Value(module), Value(method), Value(args)});
}

}  // namespace naokit
