#include "naokit/broker/order.h"

#include <functional>
#include <map>
#include <set>

namespace naokit {

namespace {

struct Edge {
  std::size_t to;
  std::string why;  // "x" (a key) or "" for a declared dependency
};

std::vector<std::vector<Edge>> buildGraph(const std::vector<TaskDecl>& tasks, const std::string& what) {
  std::map<std::string, std::size_t> writer;
  for (std::size_t i = 0; i < tasks.size(); ++i)
    for (const auto& k : tasks[i].writes) {
      auto [it, fresh] = writer.emplace(k, i);
      if (!fresh && it->second != i)
        throw OrderError(what + ": key '" + k + "' has two writers, " + tasks[it->second].module + " and " +
                         tasks[i].module + " (one writer per key)");
    }
  std::map<std::string, std::size_t> byName;
  for (std::size_t i = 0; i < tasks.size(); ++i) byName.emplace(tasks[i].module, i);
  std::vector<std::vector<Edge>> out(tasks.size());
  for (std::size_t i = 0; i < tasks.size(); ++i) {
    std::set<std::string> seen;
    for (const auto& k : tasks[i].reads) {
      auto it = writer.find(k);
      if (it != writer.end() && it->second != i && seen.insert(k).second) out[it->second].push_back({i, k});
    }
    for (const auto& d : tasks[i].dependsOn) {
      auto it = byName.find(d);
      if (it != byName.end() && it->second != i) out[it->second].push_back({i, ""});
    }
  }
  return out;
}

// Among the nodes left over by Kahn's algorithm, finds one cycle and describes it.
std::string describeCycle(const std::vector<TaskDecl>& tasks, const std::vector<std::vector<Edge>>& g,
                          const std::vector<bool>& left) {
  std::size_t n = tasks.size();
  std::vector<int> state(n, 0);  // 0 new, 1 on stack, 2 done
  std::vector<std::size_t> stack;
  std::vector<const Edge*> via;
  std::string result;
  std::function<bool(std::size_t)> dfs = [&](std::size_t u) -> bool {
    state[u] = 1;
    stack.push_back(u);
    for (const Edge& e : g[u]) {
      if (!left[e.to]) continue;
      via.push_back(&e);
      if (state[e.to] == 1) {
        // The cycle runs from e.to along the stack back to e.to.
        std::size_t start = 0;
        while (stack[start] != e.to) ++start;
        for (std::size_t i = start; i < stack.size(); ++i) {
          const Edge* step = via[via.size() - (stack.size() - i)];
          std::size_t from = stack[i];
          if (!result.empty()) result += "; ";
          if (step->why.empty())
            result += tasks[step->to].module + " depends on " + tasks[from].module;
          else
            result += tasks[from].module + " writes '" + step->why + "' read by " + tasks[step->to].module;
        }
        return true;
      }
      if (state[e.to] == 0 && dfs(e.to)) return true;
      via.pop_back();
    }
    stack.pop_back();
    state[u] = 2;
    return false;
  };
  for (std::size_t i = 0; i < n; ++i)
    if (left[i] && state[i] == 0 && dfs(i)) break;
  return result;
}

std::vector<std::size_t> order(const std::vector<TaskDecl>& tasks, const std::string& what, bool lenient) {
  auto g = buildGraph(tasks, what);
  std::size_t n = tasks.size();
  std::vector<std::size_t> indeg(n, 0);
  for (const auto& es : g)
    for (const Edge& e : es) ++indeg[e.to];
  std::vector<bool> left(n, true);
  std::vector<std::size_t> result;
  while (result.size() < n) {
    std::size_t pick = n;
    for (std::size_t i = 0; i < n; ++i)
      if (left[i] && indeg[i] == 0) {
        pick = i;
        break;
      }
    if (pick == n) {
      if (!lenient) throw OrderError(what + ": dependency cycle: " + describeCycle(tasks, g, left));
      for (std::size_t i = 0; i < n; ++i)
        if (left[i]) {
          pick = i;
          break;
        }
    }
    left[pick] = false;
    result.push_back(pick);
    for (const Edge& e : g[pick])
      if (indeg[e.to] > 0) --indeg[e.to];
  }
  return result;
}

}  // namespace

std::vector<std::size_t> orderTasks(const std::vector<TaskDecl>& tasks, const std::string& what) {
  return order(tasks, what, false);
}

std::vector<std::size_t> orderTasksLenient(const std::vector<TaskDecl>& tasks, const std::string& what) {
  return order(tasks, what, true);
}

}  // namespace naokit
