// Linked into every executable of a sanitizer build (-DANODE_SANITIZE=ON): default options of
// AddressSanitizer. Leak checking is off because OpenMPI and Trilinos, which deal.II loads,
// leave allocations behind at exit that are not ours; every other ASan and UBSan check stays on.
extern "C" const char* __asan_default_options() { return "detect_leaks=0"; }
