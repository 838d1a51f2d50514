// Blackboard benchmark. The job: the motion thread writes the 26 joint angles every cycle and other
// threads read them. Measured in one run, each against the baseline in the same run:
//   - naokit's typed handles (FloatVectorWriter / FloatVectorReader, resolved once at init, as
//     NAOqi's getDataPtr): write reading the clock, write with the caller's timestamp (the motion
//     thread's path: the DCM cycle time), read;
//   - naokit's by-name API (insertData / getData with a naokit::Value);
//   - the baseline, ALMemory's design: a std::mutex-guarded std::map<std::string, naokit::Value>.
//     Its insert is ALMemory's insertData(name, ALValue): the caller builds the variant from the
//     joint vector (an allocation and a copy), the store copies it in under the lock. Its read is
//     getData(name): a variant returned by value (an allocation and a copy); the "IntoArray" read
//     copies the floats out under the lock instead (kinder to the baseline than ALMemory is). The
//     plain baseline keeps no timestamp (less work than naokit does); "Stamped" also reads the
//     clock per insert, as ALMemory keeps one per key (getTimestamp).
// Two stores, both built the same way for naokit and for the baseline:
//   - Single: the joint key only;
//   - Populated: kPopulatedKeys more ALMemory-style keys with long shared prefixes
//     ("Device/SubDeviceList/LHipPitch/Position/Sensor/Value", ...), as a robot's ALMemory holds.
// Contended: the same while a second thread works on the same key all the while (a reader during
// writes, a writer during reads), and a write while a reader works on the key next to it in the
// segment (false sharing, if slots shared cache lines). At the end the program prints every naokit
// figure as a ratio to its baseline (CPU time of the measuring thread, and wall time).
//
// Instruction counts (deterministic, unlike these times): docs/memory.md, "Performance", gives the
// valgrind --tool=callgrind command.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "naokit/clock.h"
#include "naokit/memory/memory.h"

#if __has_include(<valgrind/callgrind.h>)
#include <valgrind/callgrind.h>
#define NAOKIT_BENCH_CALLGRIND 1
#endif

namespace {

constexpr int kJoints = 26;
constexpr int kPopulatedKeys = 1000;
const char* const kJointKey = "Device/SubDeviceList/Joints/Position/Sensor/Value";
const char* const kByNameKey = "Device/SubDeviceList/Joints/Position/Sensor/ByName";
const char* const kNeighbourKey = "Device/SubDeviceList/Joints/Position/Sensor/Neighbour";

// ALMemory-style names: 26 joints x 10 leaves, the inertial unit, foot pressure, sonar, battery,
// then the boards' device list, up to n keys.
std::vector<std::string> almemoryKeys(int n) {
  static const char* joints[] = {"HeadYaw",        "HeadPitch",     "LShoulderPitch", "LShoulderRoll", "LElbowYaw",
                                 "LElbowRoll",     "LWristYaw",     "LHand",          "LHipYawPitch",  "LHipRoll",
                                 "LHipPitch",      "LKneePitch",    "LAnklePitch",    "LAnkleRoll",    "RHipYawPitch",
                                 "RHipRoll",       "RHipPitch",     "RKneePitch",     "RAnklePitch",   "RAnkleRoll",
                                 "RShoulderPitch", "RShoulderRoll", "RElbowYaw",      "RElbowRoll",    "RWristYaw",
                                 "RHand"};
  static const char* leaves[] = {"Position/Sensor/Value",    "Position/Actuator/Value",
                                 "Stiffness/Actuator/Value", "ElectricCurrent/Sensor/Value",
                                 "Temperature/Sensor/Value", "Temperature/Sensor/Status",
                                 "Hardness/Actuator/Value",  "Position/Actuator/Max",
                                 "Position/Actuator/Min",    "ElectricCurrent/Sensor/Max"};
  static const char* sensors[] = {"InertialSensor/AccX",
                                  "InertialSensor/AccY",
                                  "InertialSensor/AccZ",
                                  "InertialSensor/GyrX",
                                  "InertialSensor/GyrY",
                                  "InertialSensor/GyrZ",
                                  "InertialSensor/AngleX",
                                  "InertialSensor/AngleY",
                                  "LFoot/FSR/FrontLeft",
                                  "LFoot/FSR/FrontRight",
                                  "LFoot/FSR/RearLeft",
                                  "LFoot/FSR/RearRight",
                                  "RFoot/FSR/FrontLeft",
                                  "RFoot/FSR/FrontRight",
                                  "RFoot/FSR/RearLeft",
                                  "RFoot/FSR/RearRight",
                                  "US/Left",
                                  "US/Right",
                                  "Battery/Charge",
                                  "Battery/Current",
                                  "Battery/Temperature",
                                  "ChestBoard/Button",
                                  "LFoot/Bumper/Left",
                                  "LFoot/Bumper/Right",
                                  "RFoot/Bumper/Left",
                                  "RFoot/Bumper/Right",
                                  "Head/Touch/Front",
                                  "Head/Touch/Middle"};
  std::vector<std::string> keys;
  for (const char* j : joints)
    for (const char* l : leaves) keys.push_back(std::string("Device/SubDeviceList/") + j + "/" + l);
  for (const char* s : sensors) {
    keys.push_back(std::string("Device/SubDeviceList/") + s + "/Sensor/Value");
    keys.push_back(std::string("Device/SubDeviceList/") + s + "/Sensor/Status");
  }
  static const char* boards[] = {"ChestBoard",     "HeadBoard",       "LeftShoulderBoard", "RightShoulderBoard",
                                 "LeftArmBoard",   "RightArmBoard",   "LeftHipBoard",      "RightHipBoard",
                                 "LeftThighBoard", "RightThighBoard", "LeftShinBoard",     "RightShinBoard",
                                 "LeftFootBoard",  "RightFootBoard",  "InertialSensor",    "USBoard"};
  for (int i = 0; static_cast<int>(keys.size()) < n; ++i)
    keys.push_back(std::string("Device/DeviceList/") + boards[i % 16] + "/Register" + std::to_string(i / 16) +
                   "/Value");
  keys.resize(static_cast<std::size_t>(n));
  return keys;
}

// The joint vectors a write benchmark writes, two in turn. A loop that changed one float of a single
// vector before each write would also measure a store-forwarding stall (a 4-byte store, then the
// copy's 16-byte loads over it: about 2 ns of a 6 ns write on this host), which a motion cycle, whose
// vector was computed long before it is written, does not have. The baselines write the same way.
struct Sources {
  float a[kJoints] = {}, b[kJoints] = {};
  unsigned i = 0;
  Sources() { b[0] = 1.0f; }
  const float* next() { return (++i & 1u) ? b : a; }
};

// The baseline: ALMemory's design.
struct Baseline {
  struct Entry {
    naokit::Value value;
    std::int64_t timestamp_us = 0;
  };
  std::mutex mu;
  std::map<std::string, Entry> map;
  void insertData(const std::string& k, const naokit::Value& v) {
    std::lock_guard<std::mutex> g(mu);
    map[k].value = v;
  }
  void insertDataStamped(const std::string& k, const naokit::Value& v) {
    std::int64_t now = naokit::monotonicMicros();
    std::lock_guard<std::mutex> g(mu);
    Entry& e = map[k];
    e.value = v;
    e.timestamp_us = now;
  }
  naokit::Value getData(const std::string& k) {
    std::lock_guard<std::mutex> g(mu);
    auto it = map.find(k);
    if (it == map.end()) throw std::runtime_error("getData: unknown key '" + k + "'");
    return it->second.value;
  }
  void getInto(const std::string& k, float* out) {
    std::lock_guard<std::mutex> g(mu);
    auto it = map.find(k);
    if (it == map.end()) throw std::runtime_error("getData: unknown key '" + k + "'");
    const std::vector<float>& v = it->second.value.asFloatVector();
    std::copy(v.begin(), v.end(), out);
  }
};

struct Stores {
  std::unique_ptr<naokit::Memory> mem;
  Baseline base;
  naokit::FloatVectorWriter writer;
  naokit::FloatVectorReader reader, neighbour;
  explicit Stores(int otherKeys) {
    naokit::Memory::Options o;
    o.instance = "bench-" + std::to_string(getpid()) + "-" + std::to_string(otherKeys);
    o.maxKeys = static_cast<std::size_t>(otherKeys) + 16;
    o.capacityBytes = 8u << 20;
    mem = naokit::Memory::create(o);
    for (const std::string& k : almemoryKeys(otherKeys)) {
      mem->insertData(k, 0.5f, "Dcm");
      base.insertData(k, 0.5f);
    }
    std::vector<float> j(kJoints);
    for (int i = 0; i < kJoints; ++i) j[i] = 0.01f * static_cast<float>(i);
    writer = mem->floatVectorWriter(kJointKey, kJoints, "Motion");
    writer.write(j);
    reader = mem->floatVectorReader(kJointKey);
    mem->floatVectorWriter(kNeighbourKey, kJoints, "Motion").write(j);  // the next slot in the segment
    neighbour = mem->floatVectorReader(kNeighbourKey);
    mem->insertData(kByNameKey, naokit::Value(j), "Motion");
    base.insertData(kJointKey, naokit::Value(j));
  }
};

Stores& single() {
  static Stores s(0);
  return s;
}
Stores& populated() {
  static Stores s(kPopulatedKeys);
  return s;
}
using Get = Stores& (*)();

void MonotonicClock(benchmark::State& s) {
  for (auto _ : s) benchmark::DoNotOptimize(naokit::monotonicMicros());
}

void HandleWrite(benchmark::State& s, Get get) {
  Stores& f = get();
  Sources src;
  for (auto _ : s) {
    const float* v = src.next();
    benchmark::DoNotOptimize(f.writer.write(v, kJoints));
  }
}
void HandleWriteGivenTime(benchmark::State& s, Get get) {
  Stores& f = get();
  Sources src;
  std::int64_t t = naokit::monotonicMicros();
  for (auto _ : s) {
    const float* v = src.next();
    benchmark::DoNotOptimize(f.writer.write(v, kJoints, ++t));
  }
}
void HandleRead(benchmark::State& s, Get get) {
  Stores& f = get();
  float v[kJoints];
  for (auto _ : s) {
    benchmark::DoNotOptimize(f.reader.read(v, kJoints));
    benchmark::ClobberMemory();
  }
}
void ByNameInsert(benchmark::State& s, Get get) {
  Stores& f = get();
  const std::string key = kByNameKey;
  Sources src;
  for (auto _ : s) {
    const float* v = src.next();
    f.mem->insertData(key, naokit::Value(std::vector<float>(v, v + kJoints)), "Motion");
  }
}
void ByNameGet(benchmark::State& s, Get get) {
  Stores& f = get();
  const std::string key = kByNameKey;
  for (auto _ : s) benchmark::DoNotOptimize(f.mem->getData(key));
}
void BaselineInsert(benchmark::State& s, Get get) {
  Stores& f = get();
  const std::string key = kJointKey;
  Sources src;
  for (auto _ : s) {
    const float* v = src.next();
    f.base.insertData(key, naokit::Value(std::vector<float>(v, v + kJoints)));
  }
}
void BaselineInsertStamped(benchmark::State& s, Get get) {
  Stores& f = get();
  const std::string key = kJointKey;
  Sources src;
  for (auto _ : s) {
    const float* v = src.next();
    f.base.insertDataStamped(key, naokit::Value(std::vector<float>(v, v + kJoints)));
  }
}
void BaselineGet(benchmark::State& s, Get get) {
  Stores& f = get();
  const std::string key = kJointKey;
  for (auto _ : s) benchmark::DoNotOptimize(f.base.getData(key));
}
void BaselineGetIntoArray(benchmark::State& s, Get get) {
  Stores& f = get();
  const std::string key = kJointKey;
  float v[kJoints];
  for (auto _ : s) {
    f.base.getInto(key, v);
    benchmark::ClobberMemory();
  }
}

// A second thread working all the while (as on the robot: the motion thread writes while other
// threads read).
template <class Background, class Op>
void contended(benchmark::State& s, Background background, Op op) {
  std::atomic<bool> stop{false};
  std::thread t([&] {
    while (!stop.load(std::memory_order_relaxed)) background();
  });
  for (auto _ : s) op();
  stop = true;
  t.join();
}
void HandleWriteContended(benchmark::State& s, Get get) {
  Stores& f = get();
  Sources src;
  float r[kJoints];
  auto reader = f.reader;
  std::int64_t t = naokit::monotonicMicros();
  contended(
      s, [&] { reader.read(r, kJoints); },
      [&] {
        const float* v = src.next();
        benchmark::DoNotOptimize(f.writer.write(v, kJoints, ++t));
      });
}
void HandleWriteNeighbourRead(benchmark::State& s, Get get) {
  Stores& f = get();
  Sources src;
  float r[kJoints];
  auto neighbour = f.neighbour;
  std::int64_t t = naokit::monotonicMicros();
  contended(
      s, [&] { neighbour.read(r, kJoints); },
      [&] {
        const float* v = src.next();
        benchmark::DoNotOptimize(f.writer.write(v, kJoints, ++t));
      });
}
void HandleReadContended(benchmark::State& s, Get get) {
  Stores& f = get();
  float v[kJoints], w[kJoints] = {};
  std::int64_t t = naokit::monotonicMicros();
  contended(
      s, [&] { f.writer.write(w, kJoints, ++t); },
      [&] {
        benchmark::DoNotOptimize(f.reader.read(v, kJoints));
        benchmark::ClobberMemory();
      });
}
void BaselineInsertContended(benchmark::State& s, Get get) {
  Stores& f = get();
  const std::string key = kJointKey;
  Sources src;
  float r[kJoints];
  contended(
      s, [&] { f.base.getInto(key, r); },
      [&] {
        const float* v = src.next();
        f.base.insertData(key, naokit::Value(std::vector<float>(v, v + kJoints)));
      });
}
void BaselineGetContended(benchmark::State& s, Get get) {
  Stores& f = get();
  const std::string key = kJointKey;
  float w[kJoints] = {};
  contended(
      s, [&] { f.base.insertData(key, naokit::Value(std::vector<float>(w, w + kJoints))); },
      [&] { benchmark::DoNotOptimize(f.base.getData(key)); });
}

// Keeps each benchmark's time per iteration (ns) for the ratios printed at the end.
class RatioReporter : public benchmark::ConsoleReporter {
 public:
  std::map<std::string, double> ns, cpu;
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& r : runs)
      if (!r.error_occurred) {
        ns[r.benchmark_name()] = r.GetAdjustedRealTime();
        cpu[r.benchmark_name()] = r.GetAdjustedCPUTime();
      }
    ConsoleReporter::ReportRuns(runs);
  }
};

// --instructions=N: runs each operation N times between callgrind client requests (zero the
// counts, then dump them named after the operation), for instruction counts per operation; see
// docs/memory.md, "Performance". Each figure includes the loop (about 3 instructions).
template <class F>
[[gnu::noinline]] void countOps(const char* name, long n, F&& f) {
#if NAOKIT_BENCH_CALLGRIND
  CALLGRIND_ZERO_STATS;
#endif
  for (long i = 0; i < n; ++i) f();
#if NAOKIT_BENCH_CALLGRIND
  CALLGRIND_DUMP_STATS_AT(name);
#endif
  std::printf("%s: %ld operations\n", name, n);
}

int countInstructions(long n) {
#if !NAOKIT_BENCH_CALLGRIND
  std::fprintf(stderr, "--instructions: built without valgrind/callgrind.h\n");
  return 1;
#else
  if (!RUNNING_ON_VALGRIND) std::fprintf(stderr, "--instructions: not running under valgrind --tool=callgrind\n");
  for (const auto& [name, get] : {std::pair<std::string, Get>{"Single", single}, {"Populated", populated}}) {
    Stores& f = get();
    const std::string key = kJointKey, byName = kByNameKey;
    Sources src;
    float out[kJoints];
    std::int64_t t = naokit::monotonicMicros();
    auto tag = [&](const char* what) { return (name + "/" + what); };
    countOps(tag("HandleWrite").c_str(), n, [&] {
      const float* v = src.next();
      benchmark::DoNotOptimize(f.writer.write(v, kJoints));
    });
    countOps(tag("HandleWriteGivenTime").c_str(), n, [&] {
      const float* v = src.next();
      benchmark::DoNotOptimize(f.writer.write(v, kJoints, ++t));
    });
    countOps(tag("HandleRead").c_str(), n, [&] {
      benchmark::DoNotOptimize(f.reader.read(out, kJoints));
      benchmark::ClobberMemory();
    });
    countOps(tag("ByNameInsert").c_str(), n, [&] {
      const float* v = src.next();
      f.mem->insertData(byName, naokit::Value(std::vector<float>(v, v + kJoints)), "Motion");
    });
    countOps(tag("ByNameGet").c_str(), n, [&] { benchmark::DoNotOptimize(f.mem->getData(byName)); });
    countOps(tag("BaselineInsert").c_str(), n, [&] {
      const float* v = src.next();
      f.base.insertData(key, naokit::Value(std::vector<float>(v, v + kJoints)));
    });
    countOps(tag("BaselineInsertStamped").c_str(), n, [&] {
      const float* v = src.next();
      f.base.insertDataStamped(key, naokit::Value(std::vector<float>(v, v + kJoints)));
    });
    countOps(tag("BaselineGet").c_str(), n, [&] { benchmark::DoNotOptimize(f.base.getData(key)); });
    countOps(tag("BaselineGetIntoArray").c_str(), n, [&] {
      f.base.getInto(key, out);
      benchmark::ClobberMemory();
    });
  }
  countOps("MonotonicClock", n, [] { benchmark::DoNotOptimize(naokit::monotonicMicros()); });
  return 0;
#endif
}

}  // namespace

int main(int argc, char** argv) {
  for (int i = 1; i < argc; ++i)
    if (std::string(argv[i]).rfind("--instructions=", 0) == 0) return countInstructions(std::atol(argv[i] + 15));
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RegisterBenchmark("MonotonicClock", MonotonicClock);
  const std::pair<const char*, Get> stores[] = {{"Single", single}, {"Populated", populated}};
  for (const auto& [name, get] : stores) {
    auto reg = [&, name = std::string(name), get = get](const char* what, void (*fn)(benchmark::State&, Get)) {
      benchmark::RegisterBenchmark((name + "/" + what).c_str(), fn, get);
    };
    reg("HandleWrite", HandleWrite);
    reg("HandleWriteGivenTime", HandleWriteGivenTime);
    reg("HandleRead", HandleRead);
    reg("ByNameInsert", ByNameInsert);
    reg("ByNameGet", ByNameGet);
    reg("BaselineInsert", BaselineInsert);
    reg("BaselineInsertStamped", BaselineInsertStamped);
    reg("BaselineGet", BaselineGet);
    reg("BaselineGetIntoArray", BaselineGetIntoArray);
  }
  benchmark::RegisterBenchmark("Populated/HandleWriteContended", HandleWriteContended, populated);
  benchmark::RegisterBenchmark("Populated/HandleWriteNeighbourRead", HandleWriteNeighbourRead, populated);
  benchmark::RegisterBenchmark("Populated/HandleReadContended", HandleReadContended, populated);
  benchmark::RegisterBenchmark("Populated/BaselineInsertContended", BaselineInsertContended, populated);
  benchmark::RegisterBenchmark("Populated/BaselineGetContended", BaselineGetContended, populated);

  RatioReporter rep;
  benchmark::RunSpecifiedBenchmarks(&rep);
  // Ratios of CPU time (the measuring thread's own time: on a shared, loaded host the wall time
  // also counts the time other processes had the core) and of wall time.
  auto ratio = [&](const std::string& mine, const std::string& base) {
    if (!rep.cpu.count(mine) || !rep.cpu.count(base)) return;
    std::printf("%-36s %7.1f ns  vs %-37s %7.1f ns: %6.1fx faster (wall time: %6.1fx)\n", mine.c_str(), rep.cpu[mine],
                base.c_str(), rep.cpu[base], rep.cpu[base] / rep.cpu[mine], rep.ns[base] / rep.ns[mine]);
  };
  std::printf(
      "\nRatios to the baseline (mutex-guarded std::map<std::string, naokit::Value>; Single: 1 key, Populated: %d "
      "keys more in both stores), CPU time:\n",
      kPopulatedKeys);
  for (std::string st : {"Single/", "Populated/"}) {
    ratio(st + "HandleWrite", st + "BaselineInsert");
    ratio(st + "HandleWrite", st + "BaselineInsertStamped");
    ratio(st + "HandleWriteGivenTime", st + "BaselineInsert");
    ratio(st + "HandleRead", st + "BaselineGet");
    ratio(st + "HandleRead", st + "BaselineGetIntoArray");
    ratio(st + "ByNameInsert", st + "BaselineInsert");
    ratio(st + "ByNameGet", st + "BaselineGet");
  }
  ratio("Populated/HandleWriteContended", "Populated/BaselineInsertContended");
  ratio("Populated/HandleWriteNeighbourRead", "Populated/BaselineInsertContended");
  ratio("Populated/HandleReadContended", "Populated/BaselineGetContended");
  benchmark::Shutdown();
  return 0;
}
