#pragma once
// What every pdlvo command-line tool shares: flag parsing with a --help that
// lists only the tool's own flags, and one-line errors with exit status 1.
#include <functional>
#include <string>
#include <vector>

namespace pdlvo::tools {

// Parses flags. `usage` is the tool's description; `source_file` (pass
// __FILE__) selects the flags that --help lists. Unknown flags are an error
// (exit 1). --help prints and exits 0.
void ParseFlags(int* argc, char*** argv, const std::string& usage, const char* source_file);
// The same, listing the flags of several source files (e.g. the tool's and
// DatasetFlagsSource()).
void ParseFlags(int* argc, char*** argv, const std::string& usage, const std::vector<std::string>& source_files);

// True when the flag was given on the command line, even with its default
// value (so that it wins over a config file).
bool FlagWasGiven(const char* name);

// Runs `body`, turning any exception into "<tool>: error: <message>" on one
// line of stderr and exit status 1.
int RunTool(const std::string& tool, const std::function<int()>& body);

// Keeps the memory the process frees for its next allocations instead of
// handing it back to the system: every frame allocates and frees blocks of
// megabytes (tracking and BA residual blocks), and glibc would otherwise map
// them afresh and fault their pages in each time. The process holds its peak
// memory to the end. Measured on full-size campus_day (one core, 150
// frames, alternately, the thresholds given through GLIBC_TUNABLES):
// 40-52 -> 29-30 ms per frame, the window BA's median
// 48-63 -> 29 ms; 300 frames: 28-29 ms per frame, max RSS 205 MB.
void ReuseFreedMemory();

// "1,2,5" -> {1, 2, 5}; raises InputError naming `flag` on anything else.
std::vector<int> ParseIntList(const std::string& text, const std::string& flag);
std::vector<double> ParseDoubleList(const std::string& text, const std::string& flag);

}  // namespace pdlvo::tools
