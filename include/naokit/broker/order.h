// Execution order from declared data: the writer of a blackboard key runs before its readers.
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

namespace naokit {

// A dependency cycle or two writers of one key; the message names the modules and keys.
class OrderError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct TaskDecl {
  std::string module;
  std::vector<std::string> reads, writes;
  std::vector<std::string> dependsOn;  // module names (method calls): those come first
};

// Returns indices into `tasks` in execution order: a stable topological order (among tasks free to
// run, the earliest in `tasks` first). Keys nobody in `tasks` writes are inputs and impose nothing.
// `what` prefixes messages (e.g. "thread motion"). Throws OrderError for a cycle, naming every module
// and key on it ("A writes x read by B; B writes y read by A"), and for two writers of one key.
std::vector<std::size_t> orderTasks(const std::vector<TaskDecl>& tasks, const std::string& what);

// Like orderTasks, but a cycle is not an error: it is broken at the earliest task in `tasks` order
// (lifecycle order across threads, where data flows asynchronously). Two writers remain an error.
std::vector<std::size_t> orderTasksLenient(const std::vector<TaskDecl>& tasks, const std::string& what);

}  // namespace naokit
