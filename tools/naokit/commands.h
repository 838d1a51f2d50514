// The subcommands of the `naokit` tool, each in its own file.
#pragma once

namespace naokit::cli {

// Each takes the arguments after its own name (argv[0] is the subcommand) and returns the exit code.
int memoryCommand(int argc, char** argv);  // memory_command.cpp: list / get / watch on a blackboard
int callCommand(int argc, char** argv);    // call_command.cpp: call a bound method of a module
int logCommand(int argc, char** argv);     // log_command.cpp: info / extract / cut / convert

}  // namespace naokit::cli
