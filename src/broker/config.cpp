#include "naokit/broker/config.h"

#include <cctype>
#include <cerrno>
#include <cstdlib>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

namespace naokit {

const ThreadConfig* Config::thread(const std::string& name) const {
  for (const auto& t : threads)
    if (t.name == name) return &t;
  return nullptr;
}

namespace {

std::string trim(const std::string& s) {
  std::size_t b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  std::size_t e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

std::string num(double x) {
  std::ostringstream o;
  o << x;
  return o.str();
}

// Cuts a trailing comment: '#' or ';' after whitespace, outside double quotes.
std::string stripComment(const std::string& v) {
  bool quoted = false;
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (v[i] == '"') quoted = !quoted;
    if (!quoted && (v[i] == '#' || v[i] == ';') && i > 0 && (v[i - 1] == ' ' || v[i - 1] == '\t'))
      return v.substr(0, i);
  }
  return v;
}

bool validName(const std::string& s) {
  if (s.empty()) return false;
  for (char c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.')) return false;
  return true;
}

struct Parser {
  std::string file;
  int line = 0;
  std::string section;  // "broker", "thread NAME", "module NAME"
  Config cfg;
  std::set<std::string> seenKeys;  // keys of the current section
  std::map<std::string, int> moduleLines, threadLines;
  std::set<std::string> explicitThreads;
  long curT = -1, curM = -1;  // indices of the open section's thread or module

  [[noreturn]] void fail(const std::string& msg) const {
    throw ConfigError(file + ":" + std::to_string(line) + ": " + msg);
  }
  std::string in() const { return " in [" + section + "]"; }

  int toInt(const std::string& key, const std::string& v, long lo, long hi) const {
    errno = 0;
    char* end = nullptr;
    long x = std::strtol(v.c_str(), &end, 10);
    if (v.empty() || *end != '\0' || errno == ERANGE || x < lo || x > hi)
      fail("key '" + key + "'" + in() + ": expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) +
           "], got '" + v + "'");
    return static_cast<int>(x);
  }
  double toDouble(const std::string& key, const std::string& v, double lo, double hi) const {
    errno = 0;
    char* end = nullptr;
    double x = std::strtod(v.c_str(), &end);
    if (v.empty() || *end != '\0' || errno == ERANGE || !(x >= lo && x <= hi))
      fail("key '" + key + "'" + in() + ": expected a number in [" + num(lo) + ", " + num(hi) + "], got '" + v + "'");
    return x;
  }
  bool toBool(const std::string& key, const std::string& v) const {
    if (v == "true" || v == "yes" || v == "on" || v == "1") return true;
    if (v == "false" || v == "no" || v == "off" || v == "0") return false;
    fail("key '" + key + "'" + in() + ": expected true or false, got '" + v + "'");
  }

  ThreadConfig& threadNamed(const std::string& name) {
    for (auto& t : cfg.threads)
      if (t.name == name) return t;
    cfg.threads.push_back(ThreadConfig{});
    cfg.threads.back().name = name;
    return cfg.threads.back();
  }

  void openSection(const std::string& body) {
    std::istringstream is(body);
    std::string kind, name, extra;
    is >> kind >> name >> extra;
    if (!extra.empty())
      fail("malformed section header [" + body + "] (expected [broker], [thread NAME] or [module NAME])");
    seenKeys.clear();
    curT = -1;
    curM = -1;
    if (kind == "broker") {
      if (!name.empty()) fail("section [broker] takes no name");
      if (sawBroker) fail("duplicate section [broker]");
      sawBroker = true;
      section = "broker";
    } else if (kind == "thread" || kind == "module") {
      if (!validName(name))
        fail("section [" + kind + "] needs a name of letters, digits, '_', '-' or '.', got '" + name + "'");
      section = kind + " " + name;
      if (kind == "thread") {
        auto it = threadLines.find(name);
        if (it != threadLines.end())
          fail("duplicate thread name '" + name + "' (first at " + file + ":" + std::to_string(it->second) + ")");
        threadLines[name] = line;
        ThreadConfig& t = threadNamed(name);
        t = ThreadConfig{};
        t.name = name;
        t.file = file;
        t.line = line;
        for (std::size_t i = 0; i < cfg.threads.size(); ++i)
          if (cfg.threads[i].name == name) curT = static_cast<long>(i);
      } else {
        auto it = moduleLines.find(name);
        if (it != moduleLines.end())
          fail("duplicate module name '" + name + "' (first at " + file + ":" + std::to_string(it->second) + ")");
        moduleLines[name] = line;
        cfg.modules.push_back(ModuleConfig{});
        curM = static_cast<long>(cfg.modules.size()) - 1;
        cfg.modules[static_cast<std::size_t>(curM)].name = name;
        cfg.modules[static_cast<std::size_t>(curM)].params = Parameters(name);
        cfg.modules[static_cast<std::size_t>(curM)].file = file;
        cfg.modules[static_cast<std::size_t>(curM)].line = line;
      }
    } else {
      fail("unknown section [" + body + "] (expected [broker], [thread NAME] or [module NAME])");
    }
  }
  bool sawBroker = false;

  void keyValue(const std::string& key, const std::string& value) {
    if (section.empty())
      fail("key '" + key + "' outside a section (start with [broker], [thread NAME] or [module NAME])");
    if (!seenKeys.insert(key).second) fail("duplicate key '" + key + "'" + in());
    if (section == "broker") {
      if (key == "instance") {
        if (!validName(value))
          fail("key 'instance'" + in() + ": expected letters, digits, '_', '-' or '.', got '" + value + "'");
        cfg.instance = value;
      } else if (key == "module_path") {
        std::istringstream is(value);
        std::string dir;
        while (std::getline(is, dir, ':'))
          if (!trim(dir).empty()) cfg.modulePath.push_back(resolve(trim(dir)));
      } else if (key == "motion_thread") {
        cfg.motionThread = value;
      } else if (key == "motion_miss_limit") {
        cfg.motionMissLimit = toInt(key, value, 1, 1000);
      } else if (key == "control_socket") {
        cfg.controlSocket = toBool(key, value);
      } else if (key == "call_timeout_s") {
        cfg.callTimeoutS = toDouble(key, value, 0.001, 3600);
      } else {
        fail("unknown key '" + key + "'" + in() +
             " (known: instance, module_path, motion_thread, motion_miss_limit, control_socket, call_timeout_s)");
      }
    } else if (curT >= 0) {
      if (key == "period_ms") {
        cfg.threads[static_cast<std::size_t>(curT)].periodUs =
            static_cast<int>(toDouble(key, value, 1, 10000) * 1000.0 + 0.5);
      } else if (key == "event") {
        if (value.empty()) fail("key 'event'" + in() + ": empty event name");
        cfg.threads[static_cast<std::size_t>(curT)].event = value;
      } else if (key == "realtime") {
        cfg.threads[static_cast<std::size_t>(curT)].realtime = toBool(key, value);
      } else if (key == "priority") {
        cfg.threads[static_cast<std::size_t>(curT)].priority = toInt(key, value, 1, 99);
      } else if (key == "stall_limit_ms") {
        cfg.threads[static_cast<std::size_t>(curT)].stallLimitMs = toInt(key, value, 1, 3600000);
      } else {
        fail("unknown key '" + key + "'" + in() + " (known: period_ms, event, realtime, priority, stall_limit_ms)");
      }
      if (cfg.threads[static_cast<std::size_t>(curT)].periodUs > 0 &&
          !cfg.threads[static_cast<std::size_t>(curT)].event.empty())
        fail("thread '" + cfg.threads[static_cast<std::size_t>(curT)].name +
             "' has both period_ms and event (a thread is periodic or event-driven)");
    } else if (curM >= 0) {
      if (key == "library") {
        if (value.empty()) fail("key 'library'" + in() + ": empty");
        cfg.modules[static_cast<std::size_t>(curM)].library =
            value.find('/') != std::string::npos ? resolve(value) : value;
      } else if (key == "thread") {
        if (!validName(value)) fail("key 'thread'" + in() + ": malformed thread name '" + value + "'");
        cfg.modules[static_cast<std::size_t>(curM)].thread = value;
      } else if (key == "required") {
        cfg.modules[static_cast<std::size_t>(curM)].required = toBool(key, value);
      } else if (key == "optional") {
        cfg.modules[static_cast<std::size_t>(curM)].required = !toBool(key, value);
      } else if (key.rfind("param.", 0) == 0 && key.size() > 6) {
        cfg.modules[static_cast<std::size_t>(curM)].params.set(key.substr(6), Parameters::Entry{value, file, line});
      } else {
        fail("unknown key '" + key + "'" + in() + " (known: library, thread, required, optional, param.NAME)");
      }
    }
  }

  std::string resolve(const std::string& p) const {
    if (p.empty() || p[0] == '/') return p;
    std::size_t slash = file.rfind('/');
    if (slash == std::string::npos) return p;
    return file.substr(0, slash + 1) + p;
  }

  void finish() {
    // Checks that need the whole file; messages point at the module's section line.
    for (const auto& m : cfg.modules) {
      line = m.line;
      section = "module " + m.name;
      if (m.library.empty()) fail("module '" + m.name + "' has no 'library' key");
      if (!cfg.thread(m.thread))
        fail("module '" + m.name + "' uses unknown thread '" + m.thread + "' (declare it with [thread " + m.thread +
             "])");
    }
  }
};

}  // namespace

Config parseConfig(const std::string& text, const std::string& fileName) {
  Parser p;
  p.file = fileName.empty() ? "<config>" : fileName;
  p.cfg.file = fileName;
  // Built-in threads, which [thread ...] sections may redefine.
  ThreadConfig motion;
  motion.name = "motion";
  motion.periodUs = 20000;
  ThreadConfig mainThread;
  mainThread.name = "main";
  p.cfg.threads = {motion, mainThread};
  std::istringstream is(text);
  std::string raw;
  while (std::getline(is, raw)) {
    ++p.line;
    std::string s = trim(raw);
    if (s.empty() || s[0] == '#' || s[0] == ';') continue;
    if (s[0] == '[') {
      s = trim(stripComment(s));
      if (s.back() != ']') p.fail("malformed section header '" + s + "' (missing ']')");
      p.openSection(trim(s.substr(1, s.size() - 2)));
      continue;
    }
    std::size_t eq = s.find('=');
    if (eq == std::string::npos) p.fail("malformed line '" + s + "' (expected KEY = VALUE)");
    std::string key = trim(s.substr(0, eq));
    std::string value = trim(stripComment(s.substr(eq + 1)));
    if (key.empty()) p.fail("malformed line '" + s + "' (empty key)");
    for (char c : key)
      if (std::isspace(static_cast<unsigned char>(c))) p.fail("malformed key '" + key + "' (contains a space)");
    if (value.size() >= 2 && value.front() == '"' && value.back() == '"') value = value.substr(1, value.size() - 2);
    p.keyValue(key, value);
  }
  p.finish();
  return p.cfg;
}

Config loadConfig(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw ConfigError(path + ": cannot open the configuration file");
  std::ostringstream ss;
  ss << f.rdbuf();
  return parseConfig(ss.str(), path);
}

}  // namespace naokit
