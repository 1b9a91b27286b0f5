// An ordinary shared library with no rmpkit symbols.
extern "C" __attribute__((visibility("default"))) int rmpkit_unrelated_function() { return 42; }
