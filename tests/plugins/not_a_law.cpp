// A shared library that is no law plugin: it exports neither of the ABI's functions.
extern "C" __attribute__((visibility("default"))) int not_a_law() { return 0; }
