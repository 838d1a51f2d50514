// naokit: the command-line front end to a running broker and to naokit's files. Subcommands:
// version (here), memory_command.cpp, call_command.cpp, log_command.cpp.
#include <cstdio>

#include "cli.h"
#include "naokit/version.h"

namespace {
int version(int, char**) {
  std::printf("naokit %s (%s)\n", naokit::versionString(), naokit::buildDescription());
  return 0;
}
NAOKIT_COMMAND({"version", "print the version and how this binary was built", version});
}  // namespace

int main(int argc, char** argv) { return naokit::cli::runMain("naokit", argc, argv); }
