#include "io/open_dataset.h"

#include <filesystem>

#include "common/errors.h"
#include "io/sequence.h"

namespace fs = std::filesystem;

namespace pdlvo {
namespace {

struct Layout {
  DatasetFormat format;
  const char* name;
  std::vector<const char*> required;  // paths relative to the folder, all of which must exist
};

const std::vector<Layout>& Layouts() {
  static const std::vector<Layout> layouts = {
      {DatasetFormat::kPdlvo, "pdlvo", {"rig.yaml", "frames.csv"}},
      {DatasetFormat::kKitti, "kitti", {"velodyne_points/data"}},
      {DatasetFormat::kNclt, "nclt", {"lb3", "velodyne_sync"}},
      {DatasetFormat::kFord, "ford", {"IMAGES", "Timestamp.log"}},
  };
  return layouts;
}

std::string LayoutText(const Layout& layout) {
  std::string text;
  for (const char* path : layout.required) text += (text.empty() ? "" : " + ") + std::string(path);
  return text + " (" + layout.name + ")";
}

}  // namespace

DatasetFormat ParseDatasetFormat(const std::string& name) {
  if (name == "auto") return DatasetFormat::kAuto;
  for (const Layout& layout : Layouts())
    if (name == layout.name) return layout.format;
  std::string names = "auto";
  for (const Layout& layout : Layouts()) names += std::string("|") + layout.name;
  throw InputError("unknown dataset format '" + name + "' (expected " + names + ")");
}

std::string DatasetFormatName(DatasetFormat format) {
  for (const Layout& layout : Layouts())
    if (layout.format == format) return layout.name;
  return "auto";
}

DatasetFormat DetectDatasetFormat(const std::string& dir) {
  if (!fs::is_directory(dir)) throw FileError(dir, "dataset folder does not exist");
  std::string looked_for;
  for (const Layout& layout : Layouts()) {
    bool all = true;
    for (const char* path : layout.required) all = all && fs::exists(fs::path(dir) / path);
    if (all) return layout.format;
    looked_for += (looked_for.empty() ? "" : ", ") + LayoutText(layout);
  }
  throw FileError(dir, "no known dataset layout; looked for " + looked_for + " (or give --format)");
}

std::unique_ptr<Dataset> OpenDataset(const std::string& dir, DatasetFormat format, const DatasetOptions& options) {
  if (format == DatasetFormat::kAuto) format = DetectDatasetFormat(dir);
  switch (format) {
    case DatasetFormat::kPdlvo:
      return std::make_unique<SequenceReader>(dir);
    case DatasetFormat::kKitti:
      return std::make_unique<KittiRawReader>(dir, options.kitti);
    case DatasetFormat::kNclt:
      return std::make_unique<NcltReader>(dir, options.nclt);
    case DatasetFormat::kFord:
      return std::make_unique<FordReader>(dir, options.ford);
    case DatasetFormat::kAuto:
      break;
  }
  throw InputError(dir + ": no reader for format '" + DatasetFormatName(format) + "'");
}

}  // namespace pdlvo
