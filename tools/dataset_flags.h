#pragma once
// The command-line flags that choose a dataset's reader (--format and the
// readers' own flags), shared by every tool that opens a sequence.
#include <memory>
#include <string>

#include "io/dataset.h"

namespace pdlvo::tools {

// The source file defining the flags, for ParseFlags' --help listing.
const char* DatasetFlagsSource();

// The reader flags given on the command line, as " --format=kitti --calib_dir=..."
// (empty when none was), to repeat a run's reading of its dataset.
std::string GivenDatasetFlags();

// Opens `dir` as the flags say.
std::unique_ptr<Dataset> OpenDatasetFromFlags(const std::string& dir);

// Prints the dataset's description and warnings on stderr, each line
// prefixed with "<tool>: " (after the tool checked its options, so that a
// fatal error stays the only line).
void ReportDataset(const Dataset& dataset, const std::string& tool);

}  // namespace pdlvo::tools
