// `naokit call`: calls a bound method of a module in a running broker, through the broker's control
// socket ($NAOKIT_RUNTIME_DIR or /tmp)/naokit-<instance>.sock (docs/broker.md).
//   naokit call [--instance NAME] MODULE METHOD [ARGS...]   call; prints the result
//   naokit call [--instance NAME] --list                    the running modules
//   naokit call [--instance NAME] MODULE                    the module's methods
//   naokit call [--instance NAME] MODULE METHOD --help      the method's help
// Arguments are text, converted by the broker to the declared parameter types (int, float, bool,
// string; a float vector as 0.1,0.2,0.3).
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "cli.h"
#include "naokit/broker/control.h"

namespace {

void usage(FILE* f) {
  std::fprintf(f,
               "usage: naokit call [--instance NAME] MODULE METHOD [ARGS...]\n"
               "       naokit call [--instance NAME] --list | MODULE | MODULE METHOD --help\n"
               "  --instance NAME   the broker instance (default: $NAOKIT_INSTANCE or 'default')\n");
}

int callCommand(int argc, char** argv) {
  const char* env = std::getenv("NAOKIT_INSTANCE");
  std::string instance = env && *env ? env : "default";
  bool list = false, help = false;
  std::vector<std::string> pos;
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    if (a == "--instance") {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "naokit call: --instance needs a value\n");
        return 2;
      }
      instance = argv[++i];
    } else if (a == "--list") {
      list = true;
    } else if (a == "--help" || a == "-h") {
      help = true;
    } else if (a == "--") {
      for (++i; i < argc; ++i) pos.push_back(argv[i]);
    } else {
      pos.push_back(a);
    }
  }
  try {
    naokit::ControlClient client(instance);
    if (list) {
      for (const auto& m : client.listModules()) std::printf("%s\n", m.c_str());
      return 0;
    }
    if (pos.empty()) {
      usage(help ? stdout : stderr);
      return help ? 0 : 2;
    }
    if (pos.size() == 1) {
      for (const auto& m : client.listMethods(pos[0])) std::printf("%s.%s\n", pos[0].c_str(), m.c_str());
      return 0;
    }
    if (help) {
      std::printf("%s", client.methodHelp(pos[0], pos[1]).c_str());
      return 0;
    }
    std::vector<std::string> args(pos.begin() + 2, pos.end());
    naokit::Value v = client.callText(pos[0], pos[1], args);
    if (!v.isNone()) std::printf("%s\n", v.toString().c_str());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "naokit call: %s\n", e.what());
    return 1;
  }
}

NAOKIT_COMMAND({"call", "call a method of a module in a running broker (--list, MODULE, METHOD --help)", callCommand});

}  // namespace
