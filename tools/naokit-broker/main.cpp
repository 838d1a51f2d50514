// naokit-broker: the process that runs on the robot head. Loads the modules a configuration names,
// runs them on their threads until SIGINT or SIGTERM (or --run-for seconds), then stops them in
// reverse order. See docs/modules.md (configuration) and docs/broker.md (design).
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "naokit/broker/broker.h"
#include "naokit/version.h"

namespace {
void usage(FILE* f) {
  std::fprintf(f,
               "usage: naokit-broker --config FILE [--instance NAME] [--module-path DIR]... [--run-for SECONDS]\n"
               "  --config FILE       broker configuration (docs/modules.md)\n"
               "  --instance NAME     blackboard / control-socket name (overrides the config's [broker] instance)\n"
               "  --module-path DIR   folder searched for bare library names (before the config's module_path)\n"
               "  --run-for SECONDS   stop by itself after this long (default: until SIGINT/SIGTERM)\n");
}
}  // namespace

int main(int argc, char** argv) {
  std::string config;
  naokit::Broker::Options opt;
  double runFor = 0;
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    auto value = [&](const char* name) -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "naokit-broker: %s needs a value\n", name);
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--config") {
      config = value("--config");
    } else if (a == "--instance") {
      opt.instance = value("--instance");
    } else if (a == "--module-path") {
      opt.modulePath.push_back(value("--module-path"));
    } else if (a == "--run-for") {
      std::string v = value("--run-for");
      char* end = nullptr;
      runFor = std::strtod(v.c_str(), &end);
      if (v.empty() || *end || runFor < 0) {
        std::fprintf(stderr, "naokit-broker: --run-for expects seconds, got '%s'\n", v.c_str());
        return 2;
      }
    } else if (a == "--help" || a == "-h") {
      usage(stdout);
      return 0;
    } else if (a == "--version") {
      std::printf("naokit-broker %s\n", naokit::versionString());
      return 0;
    } else {
      std::fprintf(stderr, "naokit-broker: unknown option '%s'\n", a.c_str());
      usage(stderr);
      return 2;
    }
  }
  if (config.empty()) {
    usage(stderr);
    return 2;
  }
  naokit::Config cfg;
  try {
    cfg = naokit::loadConfig(config);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "naokit-broker: %s\n", e.what());
    return 1;
  }
  return naokit::runBrokerProcess(std::move(cfg), std::move(opt), runFor);
}
