// The subcommands of the `naokit` tool. Each lives in its own file and registers itself with a
// static NAOKIT_COMMAND(...) line, so adding one touches nothing else:
//   memory_command.cpp  list / get / watch on a running broker's blackboard
//   call_command.cpp    call a bound method of a module
//   log_command.cpp     info / extract / cut / convert naokit logs
#pragma once

#include <vector>

namespace naokit::cli {

struct Command {
  const char* name;
  const char* summary;  // one line for `naokit --help`
  // Takes the arguments after the tool's name (argv[0] is the subcommand); returns the exit code.
  int (*run)(int argc, char** argv);
};

bool registerCommand(const Command& c);
const std::vector<Command>& commands();

}  // namespace naokit::cli

#define NAOKIT_CLI_CAT2(a, b) a##b
#define NAOKIT_CLI_CAT(a, b) NAOKIT_CLI_CAT2(a, b)
#define NAOKIT_COMMAND(...) \
  static const bool NAOKIT_CLI_CAT(naokit_command_, __LINE__) = ::naokit::cli::registerCommand(__VA_ARGS__)
