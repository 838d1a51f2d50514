// A LoLA peer for the tests: a Unix-socket server that speaks LoLA's protocol (msgpack sensor maps,
// one actuator map answered per packet), driven packet by packet from the test thread, with faults
// on request (close, stall, garbage, malformed maps).
#pragma once

#include <poll.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <array>
#include <cstring>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#ifndef MSGPACK_NO_BOOST
#define MSGPACK_NO_BOOST
#endif
#include <msgpack.hpp>

namespace fakelola {

struct SensorPacket {
  std::map<std::string, std::vector<float>> arrays;
  std::vector<std::string> robotConfig = {"P0000074A05S94700000", "6.0.0", "P0000073A06S94700000", "6.0.0"};
};

// Every key LoLA sends, with distinct values: Position[i] = 0.01 * (i + 1), etc.
inline SensorPacket defaultPacket() {
  SensorPacket p;
  auto seq = [](std::size_t n, float base, float step) {
    std::vector<float> v(n);
    for (std::size_t i = 0; i < n; ++i) v[i] = base + step * static_cast<float>(i);
    return v;
  };
  p.arrays["Position"] = seq(25, 0.01f, 0.01f);
  p.arrays["Stiffness"] = seq(25, 0.5f, 0.0f);
  p.arrays["Current"] = seq(25, 0.1f, 0.001f);
  p.arrays["Temperature"] = seq(25, 30.0f, 1.0f);
  p.arrays["Status"] = seq(25, 0.0f, 0.0f);
  p.arrays["Accelerometer"] = {0.1f, -0.2f, -9.7f};
  p.arrays["Gyroscope"] = {0.01f, 0.02f, 0.03f};
  p.arrays["Angles"] = {0.05f, -0.06f};
  p.arrays["Battery"] = {0.87f, -1.2f, 3.0f, 41.0f};  // Charge, Current, Status, Temperature
  p.arrays["FSR"] = seq(8, 0.1f, 0.1f);
  p.arrays["Sonar"] = {0.8f, 1.6f};
  std::vector<float> touch(14, 0.0f);
  touch[0] = 1;  // ChestBoard/Button
  touch[9] = 1;  // RFoot/Bumper/Left
  p.arrays["Touch"] = touch;
  return p;
}

inline std::string pack(const SensorPacket& p) {
  msgpack::sbuffer buf;
  msgpack::packer<msgpack::sbuffer> pk(buf);
  pk.pack_map(static_cast<std::uint32_t>(p.arrays.size() + 1));
  for (const auto& [k, v] : p.arrays) {
    pk.pack(k);
    pk.pack_array(static_cast<std::uint32_t>(v.size()));
    for (float f : v) pk.pack_float(f);
  }
  pk.pack(std::string("RobotConfig"));
  pk.pack(p.robotConfig);
  return std::string(buf.data(), buf.size());
}

class Server {
 public:
  explicit Server(std::string path) : path_(std::move(path)) {
    ::unlink(path_.c_str());
    listen_ = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
    sockaddr_un a{};
    a.sun_family = AF_UNIX;
    std::strncpy(a.sun_path, path_.c_str(), sizeof a.sun_path - 1);
    if (::bind(listen_, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0 || ::listen(listen_, 4) != 0)
      throw std::runtime_error("fake LoLA: cannot listen on " + path_);
  }
  ~Server() {
    dropClient();
    ::close(listen_);
    ::unlink(path_.c_str());
  }
  const std::string& path() const { return path_; }
  // Accepts a pending client (the client connects inside its cycle(), so the test calls this after
  // the client has tried; the kernel queues the connection until then).
  bool accept(int timeout_ms = 2000) {
    pollfd p{listen_, POLLIN, 0};
    if (::poll(&p, 1, timeout_ms) != 1) return false;
    client_ = ::accept4(listen_, nullptr, nullptr, SOCK_CLOEXEC);
    return client_ >= 0;
  }
  void sendBytes(const std::string& b) { ::send(client_, b.data(), b.size(), MSG_NOSIGNAL); }
  void sendPacket(const SensorPacket& p = defaultPacket()) { sendBytes(pack(p)); }
  // Reads one actuator packet (a msgpack map of float arrays / bool arrays); false on timeout.
  bool receive(std::map<std::string, std::vector<float>>& out, int timeout_ms = 2000) {
    for (;;) {
      msgpack::object_handle oh;
      if (unp_.next(oh)) {
        out.clear();
        const msgpack::object& m = oh.get();
        if (m.type != msgpack::type::MAP) return false;
        for (std::uint32_t i = 0; i < m.via.map.size; ++i) {
          std::vector<float> v;
          const msgpack::object& a = m.via.map.ptr[i].val;
          for (std::uint32_t k = 0; k < a.via.array.size; ++k) {
            const msgpack::object& e = a.via.array.ptr[k];
            if (e.type == msgpack::type::FLOAT32) ++float32s_;
            v.push_back(e.type == msgpack::type::BOOLEAN ? (e.via.boolean ? 1.0f : 0.0f) : e.as<float>());
          }
          out[m.via.map.ptr[i].key.as<std::string>()] = v;
        }
        ++answers_;
        return true;
      }
      pollfd p{client_, POLLIN, 0};
      if (::poll(&p, 1, timeout_ms) != 1) return false;
      unp_.reserve_buffer(4096);
      ssize_t k = ::recv(client_, unp_.buffer(), unp_.buffer_capacity(), 0);
      if (k <= 0) return false;
      unp_.buffer_consumed(static_cast<std::size_t>(k));
    }
  }
  void dropClient() {
    if (client_ >= 0) ::close(client_);
    client_ = -1;
    unp_ = msgpack::unpacker();
  }
  int answers() const { return answers_; }
  int float32s() const { return float32s_; }  // float32 numbers received so far

 private:
  std::string path_;
  int listen_ = -1, client_ = -1;
  msgpack::unpacker unp_;
  int answers_ = 0;
  int float32s_ = 0;
};

}  // namespace fakelola
