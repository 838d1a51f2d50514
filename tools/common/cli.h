// Subcommand registry shared by the command-line programs (naokit, naovi, naomo). Each subcommand
// lives in its own file and registers itself with one NAOKIT_COMMAND(...) line, so adding one touches
// nothing else.
#pragma once

#include <string>
#include <vector>

namespace naokit::cli {

struct Command {
  const char* name;
  const char* summary;  // one line for `TOOL --help`
  // Takes the arguments after the tool's name (argv[0] is the subcommand); returns the exit code.
  int (*run)(int argc, char** argv);
};

bool registerCommand(const Command& c);
const std::vector<Command>& commands();

// The whole main(): dispatches argv[1] to its command; `--help` lists them.
int runMain(const char* tool, int argc, char** argv);

// The value after option argv[i] (advancing i to it); std::invalid_argument "OPTION needs a value"
// when argv[i] is the last argument.
std::string optionValue(int argc, char** argv, int& i);

}  // namespace naokit::cli

#define NAOKIT_CLI_CAT2(a, b) a##b
#define NAOKIT_CLI_CAT(a, b) NAOKIT_CLI_CAT2(a, b)
#define NAOKIT_COMMAND(...) \
  static const bool NAOKIT_CLI_CAT(naokit_command_, __LINE__) = ::naokit::cli::registerCommand(__VA_ARGS__)
