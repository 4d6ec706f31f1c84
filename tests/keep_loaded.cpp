// Preloaded into the GUI tests of the sanitizer build only (tests/CMakeLists.txt): dlclose does
// nothing, so shared libraries stay loaded until the process ends. Mesa unloads its software
// driver (swrast_dri.so) at exit, and LeakSanitizer, which runs after that, no longer sees the
// driver's static data and reports the 112 bytes it still references as leaked from an
// "<unknown module>" that no suppression can name (docs/robustness.md, Sanitizers). With the
// driver kept loaded those blocks are reachable; leaks of our own code are still reported.
extern "C" int dlclose(void*) { return 0; }
