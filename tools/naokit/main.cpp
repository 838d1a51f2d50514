// naokit: the command-line front end to a running broker and to naokit's files.
#include <cstdio>
#include <cstring>

#include "naokit/version.h"

namespace {
int usage(FILE* out) {
  std::fprintf(out,
               "usage: naokit COMMAND [ARGS]\n"
               "commands:\n"
               "  version    print the version and how this binary was built\n");
  return out == stdout ? 0 : 2;
}
}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) return usage(stderr);
  if (!std::strcmp(argv[1], "--help") || !std::strcmp(argv[1], "help")) return usage(stdout);
  if (!std::strcmp(argv[1], "version")) {
    std::printf("naokit %s (%s)\n", naokit::versionString(), naokit::buildDescription());
    return 0;
  }
  std::fprintf(stderr, "naokit: unknown command '%s'\n", argv[1]);
  return usage(stderr);
}
