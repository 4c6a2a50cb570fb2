#pragma once
// The command-line flags that choose a dataset's reader (--format and the
// readers' own flags), shared by every tool that opens a sequence.
#include <memory>
#include <string>

#include "core/dataset.h"

namespace pdlvo::tools {

// The source file defining the flags, for ParseFlags' --help listing.
const char* DatasetFlagsSource();

// Opens `dir` as the flags say and prints the dataset's description and
// warnings on stderr, each line prefixed with "<tool>: ".
std::unique_ptr<Dataset> OpenDatasetFromFlags(const std::string& dir, const std::string& tool);

}  // namespace pdlvo::tools
