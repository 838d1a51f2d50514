// naokit: the command-line front end to a running broker and to naokit's files.
#include <cstdio>
#include <cstring>

#include "commands.h"
#include "naokit/version.h"

namespace naokit::cli {

std::vector<Command>& table() {
  static std::vector<Command> t;
  return t;
}
bool registerCommand(const Command& c) {
  table().push_back(c);
  return true;
}
const std::vector<Command>& commands() { return table(); }

namespace {
int version(int, char**) {
  std::printf("naokit %s (%s)\n", naokit::versionString(), naokit::buildDescription());
  return 0;
}
NAOKIT_COMMAND({"version", "print the version and how this binary was built", version});

int usage(FILE* out) {
  std::fprintf(out, "usage: naokit COMMAND [ARGS]   (naokit COMMAND --help for its options)\ncommands:\n");
  for (const Command& c : commands()) std::fprintf(out, "  %-10s %s\n", c.name, c.summary);
  return out == stdout ? 0 : 2;
}
}  // namespace
}  // namespace naokit::cli

int main(int argc, char** argv) {
  using namespace naokit::cli;
  if (argc < 2) return usage(stderr);
  if (!std::strcmp(argv[1], "--help") || !std::strcmp(argv[1], "help")) return usage(stdout);
  for (const Command& c : commands())
    if (!std::strcmp(argv[1], c.name)) return c.run(argc - 1, argv + 1);
  std::fprintf(stderr, "naokit: unknown command '%s'\n", argv[1]);
  return usage(stderr);
}
