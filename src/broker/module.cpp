#include "naokit/module.h"

#include <cerrno>
#include <cstdlib>
#include <sstream>

#include "module_access.h"
#include "naokit/broker/broker.h"

namespace naokit {

std::string MethodInfo::signature() const {
  std::string s = name + "(";
  for (std::size_t i = 0; i < params.size(); ++i) {
    if (i) s += ", ";
    s += params[i].name + ": " + (params[i].type == ValueType::None ? "any" : toString(params[i].type));
  }
  s += ")";
  if (returnType != ValueType::None) s += std::string(" -> ") + toString(returnType);
  return s;
}

std::string MethodInfo::help() const {
  std::ostringstream o;
  o << module << "." << signature() << "\n  " << description << "\n";
  for (const auto& p : params) o << "  " << p.name << ": " << p.description << "\n";
  if (returnType != ValueType::None || !returnDescription.empty()) o << "  returns: " << returnDescription << "\n";
  return o.str();
}

MethodBuilder& MethodBuilder::param(const std::string& name, ValueType type, const std::string& description) {
  info_->params.push_back({name, type, description});
  return *this;
}

MethodBuilder& MethodBuilder::returns(ValueType type, const std::string& description) {
  info_->returnType = type;
  info_->returnDescription = description;
  return *this;
}

std::vector<std::string> Parameters::names() const {
  std::vector<std::string> n;
  for (const auto& kv : map_) n.push_back(kv.first);
  return n;
}

const Parameters::Entry* Parameters::entry(const std::string& name) const {
  auto it = map_.find(name);
  return it == map_.end() ? nullptr : &it->second;
}

std::string Parameters::where(const Parameters::Entry& e) const {
  return e.file.empty() ? std::string() : e.file + ":" + std::to_string(e.line) + ": ";
}

const Parameters::Entry& Parameters::need(const std::string& name) const {
  auto it = map_.find(name);
  if (it == map_.end()) throw ModuleError("module " + module_ + ": missing parameter 'param." + name + "'");
  return it->second;
}

std::string Parameters::getString(const std::string& name) const { return need(name).value; }
std::string Parameters::getString(const std::string& name, const std::string& def) const {
  return has(name) ? getString(name) : def;
}

int Parameters::getInt(const std::string& name) const {
  const Entry& e = need(name);
  errno = 0;
  char* end = nullptr;
  long v = std::strtol(e.value.c_str(), &end, 10);
  if (e.value.empty() || *end != '\0' || errno == ERANGE || v < -2147483647L - 1 || v > 2147483647L)
    throw ModuleError(where(e) + "module " + module_ + ": parameter 'param." + name + "' must be an integer, got '" +
                      e.value + "'");
  return static_cast<int>(v);
}
int Parameters::getInt(const std::string& name, int def) const { return has(name) ? getInt(name) : def; }

double Parameters::getDouble(const std::string& name) const {
  const Entry& e = need(name);
  errno = 0;
  char* end = nullptr;
  double v = std::strtod(e.value.c_str(), &end);
  if (e.value.empty() || *end != '\0' || errno == ERANGE)
    throw ModuleError(where(e) + "module " + module_ + ": parameter 'param." + name + "' must be a number, got '" +
                      e.value + "'");
  return v;
}
double Parameters::getDouble(const std::string& name, double def) const { return has(name) ? getDouble(name) : def; }

bool Parameters::getBool(const std::string& name) const {
  const Entry& e = need(name);
  if (e.value == "true" || e.value == "yes" || e.value == "on" || e.value == "1") return true;
  if (e.value == "false" || e.value == "no" || e.value == "off" || e.value == "0") return false;
  throw ModuleError(where(e) + "module " + module_ + ": parameter 'param." + name + "' must be true or false, got '" +
                    e.value + "'");
}
bool Parameters::getBool(const std::string& name, bool def) const { return has(name) ? getBool(name) : def; }

Module::Module() = default;
Module::~Module() = default;

std::vector<MethodInfo> Module::methods() const {
  std::vector<MethodInfo> m;
  for (const auto& b : methods_) m.push_back(b->info);
  return m;
}

void Module::reads(const std::string& key) { reads_.push_back(key); }
void Module::writes(const std::string& key) { writes_.push_back(key); }
void Module::dependsOn(const std::string& module) { deps_.push_back(module); }

MethodBuilder Module::bindMethod(const std::string& name, const std::string& description, MethodFn fn) {
  for (const auto& b : methods_)
    if (b->info.name == name) throw ModuleError("module " + name_ + ": method '" + name + "' bound twice");
  if (!fn) throw ModuleError("module " + name_ + ": method '" + name + "' bound without a function");
  auto b = std::make_unique<Bound>();
  b->info.module = name_;
  b->info.name = name;
  b->info.description = description;
  b->fn = std::move(fn);
  methods_.push_back(std::move(b));
  return MethodBuilder(&methods_.back()->info);
}

Memory& Module::memory() const {
  if (!memory_) throw ModuleError("module " + name_ + ": memory() is not available before init()");
  return *memory_;
}

Broker& Module::broker() const {
  if (!broker_) throw ModuleError("module " + name_ + ": broker() is not available outside a broker");
  return *broker_;
}

Proxy Module::proxy(const std::string& module) const { return Proxy(broker(), module); }

}  // namespace naokit
