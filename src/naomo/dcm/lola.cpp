#include "naomo/dcm/lola.h"

#include <poll.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "naokit/clock.h"

#ifndef MSGPACK_NO_BOOST
#define MSGPACK_NO_BOOST
#endif
#include <msgpack.hpp>

namespace naomo::dcm {

namespace {
// Copy every string and array into the object's zone (never reference the receive buffer).
bool copyAll(msgpack::type::object_type, std::size_t, void*) { return false; }
}  // namespace

struct LolaClient::Impl {
  // Bounded: a LoLA packet is a map of 13 keys with arrays of at most 25 numbers or strings.
  msgpack::unpacker unpacker{&copyAll, nullptr, 4096, msgpack::unpack_limit(64, 64, 256, 256, 256, 4)};
  std::size_t pending = 0;  // bytes fed but not yet consumed by a complete packet
  std::int64_t partialSince_us = 0;
};

namespace {
float number(const msgpack::object& o, const char* key, std::size_t i) {
  switch (o.type) {
    case msgpack::type::FLOAT32:
    case msgpack::type::FLOAT64:
      return static_cast<float>(o.via.f64);
    case msgpack::type::POSITIVE_INTEGER:
      return static_cast<float>(o.via.u64);
    case msgpack::type::NEGATIVE_INTEGER:
      return static_cast<float>(o.via.i64);
    case msgpack::type::BOOLEAN:
      return o.via.boolean ? 1.0f : 0.0f;
    default:
      throw std::runtime_error(std::string("key ") + key + "[" + std::to_string(i) + "] is not a number");
  }
}
const msgpack::object& array(const msgpack::object& map, const char* key, std::size_t n) {
  for (std::uint32_t i = 0; i < map.via.map.size; ++i) {
    const msgpack::object_kv& kv = map.via.map.ptr[i];
    if (kv.key.type != msgpack::type::STR || kv.key.via.str.size != std::strlen(key) ||
        std::memcmp(kv.key.via.str.ptr, key, kv.key.via.str.size) != 0)
      continue;
    if (kv.val.type != msgpack::type::ARRAY) throw std::runtime_error(std::string("key ") + key + " is not an array");
    if (kv.val.via.array.size < n)
      throw std::runtime_error(std::string("key ") + key + " has " + std::to_string(kv.val.via.array.size) +
                               " entries, expected " + std::to_string(n));
    return kv.val;
  }
  throw std::runtime_error(std::string("key ") + key + " missing");
}
template <std::size_t N>
void floats(const msgpack::object& map, const char* key, std::array<float, N>& out) {
  const msgpack::object& a = array(map, key, N);
  for (std::size_t i = 0; i < N; ++i) out[i] = number(a.via.array.ptr[i], key, i);
}
void joints(const msgpack::object& map, const char* key, JointVector& out) {
  std::array<float, kLolaJointCount> v;
  floats(map, key, v);
  for (std::size_t i = 0; i < kLolaJointCount; ++i) out[index(kLolaJoints[i])] = v[i];
  out[index(Joint::RHipYawPitch)] = out[index(Joint::LHipYawPitch)];
}
}  // namespace

LolaClient::LolaClient(LolaOptions o) : opt_(std::move(o)), impl_(std::make_unique<Impl>()) {}
LolaClient::~LolaClient() { disconnect(); }

std::int64_t LolaClient::getTime(int offset_ms) const {
  return naokit::monotonicMicros() + std::int64_t{offset_ms} * 1000;
}
std::string LolaClient::describe() const { return "LoLA client on " + opt_.socketPath; }

void LolaClient::disconnect() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  impl_ = std::make_unique<Impl>();
}

CycleStatus LolaClient::fail(CycleStatus s, const std::string& msg) {
  lastError_ = describe() + ": " + msg;
  if (s == CycleStatus::Disconnected) disconnect();
  return s;
}

bool LolaClient::connect() {
  sockaddr_un addr{};
  if (opt_.socketPath.size() >= sizeof addr.sun_path) {
    lastError_ = describe() + ": socket path too long";
    return false;
  }
  int fd = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd < 0) {
    lastError_ = describe() + ": socket(): " + std::strerror(errno);
    return false;
  }
  addr.sun_family = AF_UNIX;
  std::memcpy(addr.sun_path, opt_.socketPath.c_str(), opt_.socketPath.size() + 1);
  if (::connect(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0) {
    lastError_ = describe() + ": cannot connect: " + std::strerror(errno);
    ::close(fd);
    return false;
  }
  fd_ = fd;
  impl_ = std::make_unique<Impl>();
  return true;
}

bool LolaClient::parse(const void* p, SensorFrame& out) {
  const msgpack::object& m = *static_cast<const msgpack::object*>(p);
  if (m.type != msgpack::type::MAP)
    throw std::runtime_error("packet is not a map (msgpack type " + std::to_string(static_cast<int>(m.type)) + ")");
  joints(m, "Position", out.position);
  joints(m, "Stiffness", out.stiffness);
  joints(m, "Current", out.current);
  joints(m, "Temperature", out.temperature);
  floats(m, "Accelerometer", out.accelerometer);
  floats(m, "Gyroscope", out.gyroscope);
  std::array<float, 2> angles;
  floats(m, "Angles", angles);
  out.angles = {angles[0], angles[1], 0.0f};
  floats(m, "FSR", out.fsr);
  std::array<float, 2> sonar;
  floats(m, "Sonar", sonar);
  out.sonarLeft = sonar[0];
  out.sonarRight = sonar[1];
  std::array<float, 14> touch;
  floats(m, "Touch", touch);
  out.touch = 0;
  for (std::size_t i = 0; i < touch.size(); ++i)
    if (touch[i] > 0.5f) out.touch |= bit(kLolaTouch[i]);
  std::array<float, 4> battery;  // Charge, Current, Status, Temperature
  floats(m, "Battery", battery);
  out.batteryCharge = battery[0];
  out.batteryCurrent = battery[1];
  out.batteryStatus = static_cast<std::uint32_t>(battery[2] < 0 ? 0 : battery[2]);
  out.batteryTemperature = battery[3];
  std::array<float, kLolaJointCount> status;
  floats(m, "Status", status);
  for (std::size_t i = 0; i < kLolaJointCount; ++i) status_[i] = static_cast<int>(status[i]);
  // RobotConfig is optional in practice (some firmware sends it only at first); take it when present.
  for (std::uint32_t i = 0; i < m.via.map.size; ++i) {
    const msgpack::object_kv& kv = m.via.map.ptr[i];
    if (kv.key.type == msgpack::type::STR && kv.key.via.str.size == 11 &&
        std::memcmp(kv.key.via.str.ptr, "RobotConfig", 11) == 0 && kv.val.type == msgpack::type::ARRAY) {
      for (std::uint32_t k = 0; k < kv.val.via.array.size && k < 4; ++k)
        if (kv.val.via.array.ptr[k].type == msgpack::type::STR)
          robotConfig_[k].assign(kv.val.via.array.ptr[k].via.str.ptr, kv.val.via.array.ptr[k].via.str.size);
    }
  }
  return true;
}

bool LolaClient::send(const JointVector& position, const JointVector& stiffness) {
  msgpack::sbuffer buf(1024);
  msgpack::packer<msgpack::sbuffer> pk(buf);
  pk.pack_map(11);
  // Always msgpack float32 (0xca, big endian), as LoLA sends them: msgpack-cxx's pack_float would
  // write integral values such as 0.0 as integers.
  auto packFloats = [&pk, &buf](const char* key, const float* v, std::size_t n) {
    pk.pack(key);
    pk.pack_array(static_cast<std::uint32_t>(n));
    for (std::size_t i = 0; i < n; ++i) {
      std::uint32_t u;
      std::memcpy(&u, &v[i], 4);
      const char b[5] = {static_cast<char>(0xca), static_cast<char>(u >> 24), static_cast<char>(u >> 16),
                         static_cast<char>(u >> 8), static_cast<char>(u)};
      buf.write(b, 5);
    }
  };
  std::array<float, kLolaJointCount> q, s;
  for (std::size_t i = 0; i < kLolaJointCount; ++i) {
    q[i] = position[index(kLolaJoints[i])];
    s[i] = stiffness[index(kLolaJoints[i])];
  }
  packFloats("Position", q.data(), q.size());
  packFloats("Stiffness", s.data(), s.size());
  packFloats("Chest", opt_.chest.data(), 3);
  const std::array<float, 24> off{};
  packFloats("LEar", off.data(), 10);
  packFloats("REar", off.data(), 10);
  packFloats("LEye", off.data(), 24);
  packFloats("REye", off.data(), 24);
  packFloats("LFoot", off.data(), 3);
  packFloats("RFoot", off.data(), 3);
  packFloats("Skull", off.data(), 12);
  pk.pack("Sonar");
  pk.pack_array(2);
  pk.pack(opt_.sonarLeft);
  pk.pack(opt_.sonarRight);
  std::size_t done = 0;
  while (done < buf.size()) {
    ssize_t k = ::send(fd_, buf.data() + done, buf.size() - done, MSG_NOSIGNAL);
    if (k < 0) {
      if (errno == EINTR) continue;
      lastError_ = describe() + ": sending actuator packet " + std::to_string(packets_) + ": " + std::strerror(errno);
      return false;
    }
    done += static_cast<std::size_t>(k);
  }
  return true;
}

CycleStatus LolaClient::cycle(SensorFrame& out, int timeout_ms) {
  if (fd_ < 0 && !connect()) return CycleStatus::Disconnected;
  const std::int64_t deadline = timeout_ms < 0 ? -1 : naokit::monotonicMicros() + std::int64_t{timeout_ms} * 1000;
  msgpack::object_handle newest;
  bool have = false;
  for (;;) {
    // Complete packets already buffered: keep the newest (drain when late).
    try {
      msgpack::object_handle oh;
      while (impl_->unpacker.next(oh)) {
        if (have) ++skipped_;
        newest = std::move(oh);
        have = true;
        ++packets_;
        impl_->pending = impl_->unpacker.nonparsed_size();
        impl_->partialSince_us = naokit::monotonicMicros();
      }
    } catch (const std::exception& e) {
      return fail(CycleStatus::Disconnected, "garbage in sensor packet " + std::to_string(packets_ + 1) + " (" +
                                                 std::to_string(impl_->unpacker.parsed_size()) +
                                                 " bytes into the stream): " + e.what());
    }
    if (have) {
      pollfd more{fd_, POLLIN, 0};
      if (::poll(&more, 1, 0) <= 0 || !(more.revents & POLLIN)) break;  // nothing newer waiting
    }
    int wait_ms = -1;
    if (deadline >= 0) {
      const std::int64_t left = deadline - naokit::monotonicMicros();
      wait_ms = left <= 0 ? 0 : static_cast<int>((left + 999) / 1000);
    }
    pollfd p{fd_, POLLIN, 0};
    const int r = have ? 1 : ::poll(&p, 1, wait_ms);
    if (r < 0 && errno != EINTR) return fail(CycleStatus::Disconnected, std::string("poll: ") + std::strerror(errno));
    if (r == 0) {
      if (impl_->unpacker.nonparsed_size() > 0 &&
          naokit::monotonicMicros() - impl_->partialSince_us > std::int64_t{timeout_ms} * 1000)
        return fail(CycleStatus::Disconnected, "incomplete sensor packet " + std::to_string(packets_ + 1) + " (" +
                                                   std::to_string(impl_->unpacker.nonparsed_size()) +
                                                   " bytes) not finished within " + std::to_string(timeout_ms) + " ms");
      lastError_ = describe() + ": no sensor packet within " + std::to_string(timeout_ms) + " ms";
      return CycleStatus::Timeout;
    }
    if (r < 0) continue;
    impl_->unpacker.reserve_buffer(4096);
    ssize_t k = ::recv(fd_, impl_->unpacker.buffer(), impl_->unpacker.buffer_capacity(), 0);
    if (k < 0 && (errno == EINTR || errno == EAGAIN)) continue;
    if (k < 0) return fail(CycleStatus::Disconnected, std::string("recv: ") + std::strerror(errno));
    if (k == 0)
      return fail(CycleStatus::Disconnected,
                  "peer closed the connection after " + std::to_string(packets_) + " packets");
    if (impl_->unpacker.nonparsed_size() == 0) impl_->partialSince_us = naokit::monotonicMicros();
    impl_->unpacker.buffer_consumed(static_cast<std::size_t>(k));
  }
  SensorFrame s;
  try {
    parse(&newest.get(), s);
  } catch (const std::exception& e) {
    return fail(CycleStatus::Disconnected, "sensor packet " + std::to_string(packets_) + ": " + e.what());
  }
  s.timestamp_us = naokit::monotonicMicros();
  s.cycle = ++cycles_;
  if (!started_) {
    // Start from where the robot is, with its stiffness: no jump before the first command.
    resetTimelines(s.timestamp_us, s.position, s.stiffness);
    started_ = true;
  }
  JointVector q, k;
  targetsAt(s.timestamp_us, q, k);
  if (!send(q, k)) {
    disconnect();
    return CycleStatus::Disconnected;
  }
  out = s;
  return CycleStatus::Ok;
}

}  // namespace naomo::dcm
