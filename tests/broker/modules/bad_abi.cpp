// A module library whose descriptor claims another ABI version (loader test).
#include "naokit/module.h"

namespace {
class Nothing : public naokit::Module {};
naokit::Module* make() { return new Nothing(); }
void destroy(naokit::Module* m) { delete m; }
const naokit::ModuleDescriptor kDescriptor{999, sizeof(naokit::ModuleDescriptor), "Nothing", make, destroy};
}  // namespace

extern "C" NAOKIT_MODULE_EXPORT const naokit::ModuleDescriptor* naokit_module_entry() { return &kDescriptor; }
