// Where the time of reading a frame goes: a full-size campus_day frame (5 x
// 616x808 PNG + one HDL-32E scan as binary PCD), whole and by part: the file
// bytes, PNG decoding, the conversion to float, the PCD parse. Renders two
// frames once (a few seconds) before timing.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <string>

#include "common/read_file.h"
#include "image/image.h"
#include "io/sequence.h"
#include "lidar/lidar_scan_io.h"
#include "synthetic/synthesizer.h"

namespace pdlvo {
namespace {

struct Rendered {
  Rendered() : dir((std::filesystem::temp_directory_path() / "pdlvo_bench_read").string()) {
    std::filesystem::remove_all(dir);
    synthetic::SynthesisOptions options;
    options.frames = 2;
    synthetic::SynthesizeSequence(synthetic::ReadScenarioYaml(PDLVO_DATA_DIR "/scenarios/campus_day.yaml"), dir,
                                  options);
    reader = std::make_unique<SequenceReader>(dir);
  }
  ~Rendered() { std::filesystem::remove_all(dir); }
  std::string Image(int camera) const { return reader->ImagePath(camera, reader->stamps()[1].index); }
  std::string Scan() const { return reader->ScanPath(reader->stamps()[1].index); }
  std::string dir;
  std::unique_ptr<SequenceReader> reader;
};

const Rendered& TheSequence() {
  static const Rendered rendered;
  return rendered;
}

void BM_ReadFrame(benchmark::State& state) {
  const Rendered& s = TheSequence();
  for (auto _ : state) benchmark::DoNotOptimize(s.reader->ReadFrameTolerant(1));
}

// The bytes of all five images and the scan (the page cache keeps them warm).
void BM_FileBytes(benchmark::State& state) {
  const Rendered& s = TheSequence();
  for (auto _ : state) {
    for (int c = 0; c < s.reader->rig().num_cameras(); ++c) benchmark::DoNotOptimize(ReadFileBytes(s.Image(c)));
    benchmark::DoNotOptimize(ReadFileBytes(s.Scan()));
  }
}

void BM_DecodePngs(benchmark::State& state) {
  const Rendered& s = TheSequence();
  for (auto _ : state)
    for (int c = 0; c < s.reader->rig().num_cameras(); ++c)
      benchmark::DoNotOptimize(cv::imread(s.Image(c), cv::IMREAD_UNCHANGED));
}

void BM_ToFloat(benchmark::State& state) {
  const Rendered& s = TheSequence();
  std::vector<cv::Mat1b> images;
  for (int c = 0; c < s.reader->rig().num_cameras(); ++c) images.push_back(cv::imread(s.Image(c), cv::IMREAD_UNCHANGED));
  for (auto _ : state)
    for (const cv::Mat1b& image : images) benchmark::DoNotOptimize(ToFloat(image));
}

void BM_ReadScan(benchmark::State& state) {
  const Rendered& s = TheSequence();
  LidarScan scan;
  for (auto _ : state) {
    scan = ReadPcdScan(s.Scan());
    benchmark::DoNotOptimize(scan);
  }
  state.counters["points"] = static_cast<double>(scan.size());
}

BENCHMARK(BM_ReadFrame)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FileBytes)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_DecodePngs)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ToFloat)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReadScan)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace pdlvo

BENCHMARK_MAIN();
