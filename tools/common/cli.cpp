#include "cli.h"

#include <cstdio>
#include <cstring>
#include <stdexcept>

namespace naokit::cli {

namespace {
std::vector<Command>& table() {
  static std::vector<Command> t;
  return t;
}
int usage(const char* tool, FILE* out) {
  std::fprintf(out, "usage: %s COMMAND [ARGS]   (%s COMMAND --help for its options)\ncommands:\n", tool, tool);
  for (const Command& c : commands()) std::fprintf(out, "  %-14s %s\n", c.name, c.summary);
  return out == stdout ? 0 : 2;
}
}  // namespace

bool registerCommand(const Command& c) {
  table().push_back(c);
  return true;
}
const std::vector<Command>& commands() { return table(); }

std::string optionValue(int argc, char** argv, int& i) {
  if (i + 1 >= argc) throw std::invalid_argument(std::string(argv[i]) + " needs a value");
  return argv[++i];
}

int runMain(const char* tool, int argc, char** argv) {
  if (argc < 2) return usage(tool, stderr);
  if (!std::strcmp(argv[1], "--help") || !std::strcmp(argv[1], "-h") || !std::strcmp(argv[1], "help"))
    return usage(tool, stdout);
  for (const Command& c : commands())
    if (!std::strcmp(argv[1], c.name)) return c.run(argc - 1, argv + 1);
  std::fprintf(stderr, "%s: unknown command '%s'\n", tool, argv[1]);
  return usage(tool, stderr);
}

}  // namespace naokit::cli
