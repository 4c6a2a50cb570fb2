# Benchmarks: built by default, never run by ctest. Run them by hand (README).
