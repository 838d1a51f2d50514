// Blackboard benchmark. The job: the motion thread writes the 26 joint angles every cycle and other
// threads read them. Measured, in one run:
//   - naokit's typed handles (FloatVectorWriter / FloatVectorReader, resolved once at init);
//   - naokit's by-name API (insertData / getData with a naokit::Value);
//   - the baseline, ALMemory's design: a std::mutex-guarded std::map<std::string, naokit::Value>.
// Both stores hold the same kBackgroundKeys NAOqi-style keys besides the joint vector, as a robot's
// ALMemory holds thousands. The baseline stores no timestamp or sequence number (less work than
// naokit does); its read returns a Value (as ALMemory's getData does) or, in the "into array"
// variant, copies the floats out under the lock. At the end the program prints each naokit figure
// as a ratio to its baseline.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "naokit/clock.h"
#include "naokit/memory/memory.h"

namespace {

constexpr int kJoints = 26;
constexpr int kBackgroundKeys = 4000;
const char* const kJointKey = "Device/SubDeviceList/Joints/Position/Sensor/Value";

std::vector<std::string> backgroundKeys() {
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
  std::vector<std::string> keys;
  for (const char* j : joints)
    for (const char* l : leaves) keys.push_back(std::string("Device/SubDeviceList/") + j + "/" + l);
  for (int i = 0; static_cast<int>(keys.size()) < kBackgroundKeys; ++i)
    keys.push_back("Device/SubDeviceList/Board" + std::to_string(i % 60) + "/Sensor" + std::to_string(i) + "/Value");
  return keys;
}

struct Baseline {
  std::mutex mu;
  std::map<std::string, naokit::Value> map;
  void insertData(const std::string& k, const naokit::Value& v) {
    std::lock_guard<std::mutex> g(mu);
    map[k] = v;
  }
  naokit::Value getData(const std::string& k) {
    std::lock_guard<std::mutex> g(mu);
    return map.at(k);
  }
  void getInto(const std::string& k, float* out) {
    std::lock_guard<std::mutex> g(mu);
    const std::vector<float>& v = map.at(k).asFloatVector();
    std::copy(v.begin(), v.end(), out);
  }
};

struct Fixture {
  std::unique_ptr<naokit::Memory> mem;
  Baseline base;
  naokit::FloatVectorWriter writer;
  naokit::FloatVectorReader reader;
  naokit::Value value;
  Fixture() {
    naokit::Memory::Options o;
    o.instance = "bench-" + std::to_string(getpid());
    o.maxKeys = kBackgroundKeys + 16;
    o.capacityBytes = 8u << 20;
    mem = naokit::Memory::create(o);
    for (const std::string& k : backgroundKeys()) {
      mem->insertData(k, 0.5f, "Dcm");
      base.insertData(k, 0.5f);
    }
    std::vector<float> j(kJoints);
    for (int i = 0; i < kJoints; ++i) j[i] = 0.01f * static_cast<float>(i);
    value = naokit::Value(j);
    writer = mem->floatVectorWriter(kJointKey, kJoints, "Motion");
    writer.write(j);
    reader = mem->floatVectorReader(kJointKey);
    mem->insertData("Device/SubDeviceList/Joints/ByName", value, "Motion");
    base.insertData(kJointKey, value);
  }
};

Fixture& fixture() {
  static Fixture f;
  return f;
}

void HandleWriteJoints(benchmark::State& s) {
  Fixture& f = fixture();
  float v[kJoints] = {};
  for (auto _ : s) {
    v[0] += 1.0f;
    benchmark::DoNotOptimize(f.writer.write(v, kJoints));
  }
}
void HandleReadJoints(benchmark::State& s) {
  Fixture& f = fixture();
  float v[kJoints];
  for (auto _ : s) {
    benchmark::DoNotOptimize(f.reader.read(v, kJoints));
    benchmark::ClobberMemory();
  }
}
void ByNameInsertJoints(benchmark::State& s) {
  Fixture& f = fixture();
  const std::string key = "Device/SubDeviceList/Joints/ByName";
  for (auto _ : s) f.mem->insertData(key, f.value, "Motion");
}
void ByNameGetJoints(benchmark::State& s) {
  Fixture& f = fixture();
  const std::string key = "Device/SubDeviceList/Joints/ByName";
  for (auto _ : s) benchmark::DoNotOptimize(f.mem->getData(key));
}
void BaselineInsertJoints(benchmark::State& s) {
  Fixture& f = fixture();
  const std::string key = kJointKey;
  for (auto _ : s) f.base.insertData(key, f.value);
}
void BaselineGetJoints(benchmark::State& s) {
  Fixture& f = fixture();
  const std::string key = kJointKey;
  for (auto _ : s) benchmark::DoNotOptimize(f.base.getData(key));
}
void BaselineGetJointsIntoArray(benchmark::State& s) {
  Fixture& f = fixture();
  const std::string key = kJointKey;
  float v[kJoints];
  for (auto _ : s) {
    f.base.getInto(key, v);
    benchmark::ClobberMemory();
  }
}

void HandleWriteJointsGivenTime(benchmark::State& s) {
  Fixture& f = fixture();
  float v[kJoints] = {};
  std::int64_t t = naokit::monotonicMicros();
  for (auto _ : s) {
    v[0] += 1.0f;
    benchmark::DoNotOptimize(f.writer.write(v, kJoints, ++t));
  }
}
// The floor under every timestamped write: reading the clock.
void MonotonicClock(benchmark::State& s) {
  for (auto _ : s) benchmark::DoNotOptimize(naokit::monotonicMicros());
}

// The same with a second thread working on the same key all the while (as on the robot: the
// motion thread writes while other threads read): a reader thread during writes, a writer thread
// during reads.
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
void HandleWriteJointsContended(benchmark::State& s) {
  Fixture& f = fixture();
  float v[kJoints] = {}, r[kJoints];
  auto reader = f.reader;
  contended(
      s, [&] { reader.read(r, kJoints); },
      [&] {
        v[0] += 1.0f;
        benchmark::DoNotOptimize(f.writer.write(v, kJoints));
      });
}
void HandleReadJointsContended(benchmark::State& s) {
  Fixture& f = fixture();
  float v[kJoints], w[kJoints] = {};
  contended(
      s, [&] { f.writer.write(w, kJoints); },
      [&] {
        benchmark::DoNotOptimize(f.reader.read(v, kJoints));
        benchmark::ClobberMemory();
      });
}
void BaselineInsertJointsContended(benchmark::State& s) {
  Fixture& f = fixture();
  const std::string key = kJointKey;
  float r[kJoints];
  contended(
      s, [&] { f.base.getInto(key, r); }, [&] { f.base.insertData(key, f.value); });
}
void BaselineGetJointsContended(benchmark::State& s) {
  Fixture& f = fixture();
  const std::string key = kJointKey;
  naokit::Value w = f.value;
  contended(
      s, [&] { f.base.insertData(key, w); }, [&] { benchmark::DoNotOptimize(f.base.getData(key)); });
}

BENCHMARK(MonotonicClock);
BENCHMARK(HandleWriteJoints);
BENCHMARK(HandleWriteJointsGivenTime);
BENCHMARK(HandleReadJoints);
BENCHMARK(ByNameInsertJoints);
BENCHMARK(ByNameGetJoints);
BENCHMARK(BaselineInsertJoints);
BENCHMARK(BaselineGetJoints);
BENCHMARK(BaselineGetJointsIntoArray);
BENCHMARK(HandleWriteJointsContended);
BENCHMARK(HandleReadJointsContended);
BENCHMARK(BaselineInsertJointsContended);
BENCHMARK(BaselineGetJointsContended);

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

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  RatioReporter rep;
  benchmark::RunSpecifiedBenchmarks(&rep);
  // Ratios of CPU time (the thread's own time: on a shared, loaded host the wall time also counts
  // the time other processes had the core) and of wall time.
  auto ratio = [&](const char* mine, const char* base) {
    if (!rep.cpu.count(mine) || !rep.cpu.count(base)) return;
    std::printf("%-27s %7.1f ns  vs %-30s %7.1f ns: %5.1fx faster (wall time: %5.1fx)\n", mine, rep.cpu[mine], base,
                rep.cpu[base], rep.cpu[base] / rep.cpu[mine], rep.ns[base] / rep.ns[mine]);
  };
  std::printf("\nRatios to the baseline (mutex-guarded std::map<std::string, naokit::Value>, %d keys), CPU time:\n",
              kBackgroundKeys + 1);
  ratio("HandleWriteJoints", "BaselineInsertJoints");
  ratio("HandleWriteJointsGivenTime", "BaselineInsertJoints");
  ratio("HandleReadJoints", "BaselineGetJoints");
  ratio("HandleReadJoints", "BaselineGetJointsIntoArray");
  ratio("ByNameInsertJoints", "BaselineInsertJoints");
  ratio("ByNameGetJoints", "BaselineGetJoints");
  ratio("HandleWriteJointsContended", "BaselineInsertJointsContended");
  ratio("HandleReadJointsContended", "BaselineGetJointsContended");
  fixture().mem.reset();  // unlinks the segment
  benchmark::Shutdown();
  return 0;
}
