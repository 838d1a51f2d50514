// A shared library without the module entry point (loader test).
extern "C" __attribute__((visibility("default"))) int naokit_something_else() { return 42; }
