#include "dataset_flags.h"

#include <gflags/gflags.h>

#include <cstdio>

#include "core/open_dataset.h"

DEFINE_string(format, "auto", "Dataset format: auto (recognised by its layout) or pdlvo.");

namespace pdlvo::tools {

const char* DatasetFlagsSource() { return __FILE__; }

std::unique_ptr<Dataset> OpenDatasetFromFlags(const std::string& dir, const std::string& tool) {
  DatasetOptions options;
  std::unique_ptr<Dataset> dataset = OpenDataset(dir, ParseDatasetFormat(FLAGS_format), options);
  std::fprintf(stderr, "%s: %s\n", tool.c_str(), dataset->Description().c_str());
  for (const std::string& warning : dataset->Warnings())
    std::fprintf(stderr, "%s: warning: %s\n", tool.c_str(), warning.c_str());
  return dataset;
}

}  // namespace pdlvo::tools
