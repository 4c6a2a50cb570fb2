#pragma once
// Opens a recorded sequence of any supported format behind the Dataset
// interface, by name or by recognising its layout.
#include <memory>
#include <string>

#include "io/dataset.h"
#include "io/ford_reader.h"
#include "io/kitti_raw_reader.h"
#include "io/nclt_reader.h"

namespace pdlvo {

enum class DatasetFormat { kAuto, kPdlvo, kKitti, kNclt, kFord };

// "auto", "pdlvo", "kitti", "nclt", "ford"; anything else raises InputError listing the names.
DatasetFormat ParseDatasetFormat(const std::string& name);
std::string DatasetFormatName(DatasetFormat format);

// The format whose layout `dir` has (never kAuto). Raises InputError naming
// the folder and what was looked for when no layout matches.
DatasetFormat DetectDatasetFormat(const std::string& dir);

// Reader options of every format (each reader uses its own).
struct DatasetOptions {
  KittiOptions kitti;
  NcltOptions nclt;
  FordOptions ford;
};

// Opens `dir` with the reader of `format` (kAuto: DetectDatasetFormat).
std::unique_ptr<Dataset> OpenDataset(const std::string& dir, DatasetFormat format, const DatasetOptions& options);

}  // namespace pdlvo
