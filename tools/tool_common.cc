#include "tool_common.h"

#include <gflags/gflags.h>

#include <malloc.h>

#include <cmath>
#include <cstdlib>
#include <iostream>
#include <sstream>

#include "common/errors.h"
#include "common/parse_number.h"

// gflags defines these in its own library.
DECLARE_bool(help);
DECLARE_bool(helpshort);

namespace pdlvo::tools {
namespace {

// Splits "a,b,c"; an empty item anywhere (",a", "a,,b", "a,") stays in the
// list so that callers reject it.
std::vector<std::string> SplitCommas(const std::string& text) {
  std::vector<std::string> items;
  if (!text.empty() && text.back() == ',') {
    items = SplitCommas(text.substr(0, text.size() - 1));
    items.emplace_back();
    return items;
  }
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) items.push_back(item);
  return items;
}

}  // namespace

void ParseFlags(int* argc, char*** argv, const std::string& usage, const char* source_file) {
  ParseFlags(argc, argv, usage, std::vector<std::string>{source_file});
}

void ParseFlags(int* argc, char*** argv, const std::string& usage, const std::vector<std::string>& source_files) {
  gflags::SetUsageMessage(usage);
  gflags::ParseCommandLineNonHelpFlags(argc, argv, /*remove_flags=*/true);
  if (FLAGS_help || FLAGS_helpshort) {
    std::cout << usage << "\n\nFlags:\n";
    std::vector<gflags::CommandLineFlagInfo> flags;
    gflags::GetAllFlags(&flags);
    for (const std::string& source_file : source_files) {
      for (const auto& flag : flags) {
        if (flag.filename == source_file) std::cout << gflags::DescribeOneFlag(flag);
      }
    }
    std::exit(0);
  }
  gflags::HandleCommandLineHelpFlags();  // --version and friends
  if (*argc > 1) {
    std::cerr << gflags::ProgramInvocationShortName() << ": error: unexpected argument '" << (*argv)[1] << "' (see --help)\n";
    std::exit(1);
  }
}

bool FlagWasGiven(const char* name) { return !gflags::GetCommandLineFlagInfoOrDie(name).is_default; }

int RunTool(const std::string& tool, const std::function<int()>& body) {
  try {
    return body();
  } catch (const std::exception& e) {
    std::string message = e.what();
    for (char& c : message) {
      if (c == '\n') c = ' ';
    }
    std::cerr << tool << ": error: " << message << "\n";
    return 1;
  }
}

std::vector<int> ParseIntList(const std::string& text, const std::string& flag) {
  std::vector<int> out;
  for (const std::string& item : SplitCommas(text)) {
    std::size_t used = 0;
    int value = 0;
    try {
      value = std::stoi(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != item.size())
      throw InputError("--" + flag + ": '" + item + "' is not an integer (expected e.g. 1,2,3)");
    out.push_back(value);
  }
  if (out.empty()) throw InputError("--" + flag + ": empty list");
  return out;
}

std::vector<double> ParseDoubleList(const std::string& text, const std::string& flag) {
  std::vector<double> out;
  for (const std::string& item : SplitCommas(text)) {
    const std::optional<double> value = ParseFiniteNumber(item);
    if (!value) throw InputError("--" + flag + ": '" + item + "' is not a finite number");
    out.push_back(*value);
  }
  if (out.empty()) throw InputError("--" + flag + ": empty list");
  return out;
}

void ReuseFreedMemory() {
  // Blocks below 32 MB (glibc's largest mmap threshold on 64-bit) come from
  // the heap, and the heap keeps up to 1 GB of free memory at its top. Fixed
  // values also stop glibc's own adjustment of the thresholds.
  if (mallopt(M_MMAP_THRESHOLD, 32 << 20) != 1 || mallopt(M_TRIM_THRESHOLD, 1 << 30) != 1)
    std::cerr << "warning: malloc thresholds not set; freed memory goes back to the system\n";
}

}  // namespace pdlvo::tools
