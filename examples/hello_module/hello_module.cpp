// hello_module: the module a team copies to start their own. It reads two parameters from the
// broker's configuration, writes a counter on the blackboard every cycle of its thread, and binds
// three methods that `naokit call hello ...` (or another module's Proxy) can call by name.
#include <naokit/broker/broker.h>  // Proxy, CallError (only needed to call other modules)
#include <naokit/memory/memory.h>
#include <naokit/module.h>

#include <string>

namespace {

class HelloModule : public naokit::Module {
 public:
  // Parameters, declarations and method bindings. No blackboard access yet.
  void configure() override {
    greeting_ = params().getString("greeting", "hello");
    step_ = params().getInt("step", 1);
    key_ = params().getString("counter_key", "Hello/" + name() + "/Counter");
    writes(key_);  // the broker orders this module before any reader of the key on its thread

    bindMethod("greet", "Returns the configured greeting for someone.",
               [this](const naokit::Value::List& a) { return naokit::Value(greeting_ + ", " + a[0].asString()); })
        .param("who", naokit::ValueType::String, "whom to greet")
        .returns(naokit::ValueType::String, "the greeting");
    bindMethod("getCounter", "The number of cycles so far times the step.", [this](const naokit::Value::List&) {
      return naokit::Value(counter_);
    }).returns(naokit::ValueType::Int, "the counter");
    bindMethod("setStep", "Changes how much the counter grows per cycle.", [this](const naokit::Value::List& a) {
      step_ = a[0].asInt();
      return naokit::Value();
    }).param("step", naokit::ValueType::Int, "the new step");
  }

  // Resolve the blackboard handle once (getDataPtr style): no lookup on the hot path.
  void init() override { counterOut_ = memory().writer<std::int32_t>(key_, name()); }

  // Every period of the module's thread. Methods run on this same thread, so no locking.
  void cycle() override {
    counter_ += step_;
    counterOut_.write(counter_);
  }

 private:
  std::string greeting_, key_;
  std::int32_t step_ = 1, counter_ = 0;
  naokit::Writer<std::int32_t> counterOut_;
};

}  // namespace

extern "C" NAOKIT_MODULE_EXPORT const naokit::ModuleDescriptor* naokit_module_entry() {
  return naokit::describeModule<HelloModule>("HelloModule");
}
