// naokit memory: looks at a running broker's blackboard from another process (attached read-only).
//   naokit memory list [FILTER] [--instance NAME]
//   naokit memory get KEY [--instance NAME]
//   naokit memory watch KEY [--count N] [--timeout SECONDS] [--instance NAME]
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <thread>
#include <vector>

#include "cli.h"
#include "naokit/clock.h"
#include "naokit/memory/memory.h"

namespace {

const char kUsage[] =
    "usage: naokit memory list [FILTER] [--instance NAME]\n"
    "       naokit memory get KEY [--instance NAME]\n"
    "       naokit memory watch KEY [--count N] [--timeout SECONDS] [--instance NAME]\n"
    "Attaches read-only to the blackboard of a running broker (instance from --instance, else\n"
    "$NAOKIT_INSTANCE, else \"default\").\n"
    "  list   every key containing FILTER: type, sequence number, age, writer, value\n"
    "  get    the newest value of KEY\n"
    "  watch  prints each new sequence number of KEY with its value, until N values (or SECONDS)\n";

struct Args {
  std::string sub, key, instance;
  long count = -1;
  double timeout = -1;
};

int usageError(const std::string& msg) {
  std::fprintf(stderr, "naokit memory: %s\n%s", msg.c_str(), kUsage);
  return 2;
}

bool parseNumber(const char* s, double& out) {
  char* end = nullptr;
  out = std::strtod(s, &end);
  return end && *end == '\0' && end != s;
}

std::string clip(std::string s, std::size_t n) {
  if (s.size() > n) s = s.substr(0, n - 3) + "...";
  return s;
}

std::string age(std::int64_t timestamp_us, std::uint64_t sequence) {
  if (!sequence) return "-";
  double ms = static_cast<double>(naokit::monotonicMicros() - timestamp_us) / 1000.0;
  char buf[32];
  if (ms < 10000)
    std::snprintf(buf, sizeof buf, "%.1f ms", ms);
  else
    std::snprintf(buf, sizeof buf, "%.1f s", ms / 1000);
  return buf;
}

int list(const naokit::Memory& m, const std::string& filter) {
  std::vector<std::string> keys = m.getDataList(filter);
  std::printf("%-56s %-12s %10s %10s %-16s %s\n", "KEY", "TYPE", "SEQUENCE", "AGE", "WRITER", "VALUE");
  for (const std::string& k : keys) {
    naokit::Memory::KeyInfo info;
    std::string value;
    try {
      value = m.getData(k, info).toString();
    } catch (const naokit::KeyError&) {  // declared, not written yet (or removed meanwhile)
      if (auto i = m.info(k)) info = *i;
      value = "(no value yet)";
    }
    std::printf("%-56s %-12s %10llu %10s %-16s %s\n", k.c_str(), naokit::toString(info.type),
                static_cast<unsigned long long>(info.sequence), age(info.timestamp_us, info.sequence).c_str(),
                info.writer.c_str(), clip(value, 60).c_str());
  }
  naokit::Memory::Usage u = m.usage();
  std::printf("%zu key%s shown; instance '%s': %zu of %zu keys, %zu of %zu KiB of value storage used\n", keys.size(),
              keys.size() == 1 ? "" : "s", m.instance().c_str(), u.keys, u.maxKeys, u.storageBytes / 1024,
              u.storageCapacity / 1024);
  return 0;
}

int watch(const naokit::Memory& m, const Args& a) {
  std::uint64_t last = 0;
  long shown = 0;
  const std::int64_t start = naokit::monotonicMicros();
  std::int64_t lastLiveCheck = start;
  if (!m.info(a.key)) throw naokit::KeyError("unknown key '" + a.key + "'");
  while (a.count < 0 || shown < a.count) {
    naokit::Memory::KeyInfo info;
    naokit::Value v;
    bool have = false;
    try {
      v = m.getData(a.key, info);
      have = true;
    } catch (const naokit::KeyError&) {
      if (!m.info(a.key)) throw naokit::KeyError("key '" + a.key + "' was removed");
    }
    if (have && info.sequence != last) {
      std::string skipped;
      if (last && info.sequence > last + 1) skipped = "  (" + std::to_string(info.sequence - last - 1) + " skipped)";
      std::printf("%llu %lld %s%s\n", static_cast<unsigned long long>(info.sequence),
                  static_cast<long long>(info.timestamp_us), v.toString().c_str(), skipped.c_str());
      std::fflush(stdout);
      last = info.sequence;
      ++shown;
      continue;
    }
    std::int64_t now = naokit::monotonicMicros();
    if (a.timeout >= 0 && static_cast<double>(now - start) > a.timeout * 1e6) {
      std::fprintf(stderr, "naokit memory: watch: %ld value%s of '%s' in %.1f s\n", shown, shown == 1 ? "" : "s",
                   a.key.c_str(), a.timeout);
      return a.count < 0 ? 0 : 1;
    }
    if (now - lastLiveCheck > 1000000) {
      lastLiveCheck = now;
      if (!naokit::Memory::running(m.instance()))
        throw naokit::MemoryError("the broker of instance '" + m.instance() + "' has stopped");
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return 0;
}

int memoryCommand(int argc, char** argv) {
  Args a;
  const char* env = std::getenv("NAOKIT_INSTANCE");
  a.instance = env && *env ? env : "default";
  std::vector<std::string> positional;
  for (int i = 1; i < argc; ++i) {
    std::string s = argv[i];
    if (s == "--help" || s == "-h") {
      std::printf("%s", kUsage);
      return 0;
    }
    if (s == "--instance" || s == "--count" || s == "--timeout") {
      if (i + 1 >= argc) return usageError(s + " needs a value");
      std::string v = argv[++i];
      double d = 0;
      if (s == "--instance") {
        a.instance = v;
      } else if (!parseNumber(v.c_str(), d) || d < 0 || (s == "--count" && (d != static_cast<long>(d) || d < 1))) {
        return usageError(s + ": '" + v + "' is not a " +
                          (s == "--count" ? "positive whole number" : "number of seconds"));
      } else if (s == "--count") {
        a.count = static_cast<long>(d);
      } else {
        a.timeout = d;
      }
      continue;
    }
    if (s.size() > 1 && s[0] == '-') return usageError("unknown option '" + s + "'");
    positional.push_back(s);
  }
  if (positional.empty()) return usageError("which subcommand: list, get or watch?");
  a.sub = positional[0];
  if (a.sub == "list") {
    if (positional.size() > 2) return usageError("list takes at most one FILTER");
    if (a.count >= 0 || a.timeout >= 0) return usageError("--count and --timeout are for watch");
    a.key = positional.size() == 2 ? positional[1] : "";
  } else if (a.sub == "get" || a.sub == "watch") {
    if (positional.size() != 2) return usageError(a.sub + " takes one KEY");
    if (a.sub == "get" && (a.count >= 0 || a.timeout >= 0)) return usageError("--count and --timeout are for watch");
    a.key = positional[1];
  } else {
    return usageError("unknown subcommand '" + a.sub + "'");
  }
  try {
    auto m = naokit::Memory::attach(a.instance, naokit::Memory::Access::ReadOnly);
    if (a.sub == "list") return list(*m, a.key);
    if (a.sub == "get") {
      std::printf("%s\n", m->getData(a.key).toString().c_str());
      return 0;
    }
    return watch(*m, a);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "naokit memory: %s\n", e.what());
    return 1;
  }
}

NAOKIT_COMMAND({"memory", "list, get or watch the keys of a running broker's blackboard", memoryCommand});

}  // namespace
