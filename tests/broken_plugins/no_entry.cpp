// A shared library without the gestureflow entry point.
extern "C" __attribute__((visibility("default"))) int some_other_symbol(void) { return 42; }
