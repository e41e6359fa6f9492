// CSV parsing throughput of the ingest readers (MB/s of file bytes), on XJTU-format 32768-row
// snapshots and FEMTO-format 2560-row snapshots generated at start, and on the real FEMTO
// Bearing1_2 files when present. bench/ingest/run.sh times pandas.read_csv on the same files.
//
// $BT_BENCH_DIR: where to generate the files (kept, so pandas can read them); default a temp
// folder that is removed at exit.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "common/data_root.h"
#include "ingest/read_recording.h"

namespace {

namespace fs = std::filesystem;

constexpr int kXjtuFiles = 8;
constexpr int kFemtoFiles = 50;

struct FileSet {
  std::vector<fs::path> files;
  std::size_t bytes = 0;
};

fs::path BenchDir() {
  static const fs::path dir = [] {
    if (const char* env = std::getenv("BT_BENCH_DIR"); env && *env) return fs::path(env);
    return fs::temp_directory_path() / ("bt_ingest_bench_" + std::to_string(::getpid()));
  }();
  return dir;
}

void Write(const fs::path& p, const std::string& s) {
  fs::create_directories(p.parent_path());
  std::ofstream(p, std::ios::binary).write(s.data(), static_cast<std::streamsize>(s.size()));
}

// Values printed like the originals: XJTU carries ~14 significant digits, CRLF line ends.
FileSet MakeXjtu() {
  FileSet set;
  std::mt19937 rng(1);
  std::normal_distribution<double> g(0, 1);
  char buf[64];
  for (int n = 1; n <= kXjtuFiles; ++n) {
    std::string s = "Horizontal_vibration_signals,Vertical_vibration_signals\r\n";
    for (int i = 0; i < 32768; ++i) {
      std::snprintf(buf, sizeof buf, "%.14g,%.14g\r\n", g(rng), g(rng));
      s += buf;
    }
    const fs::path p = BenchDir() / "xjtu" / (std::to_string(n) + ".csv");
    Write(p, s);
    set.files.push_back(p);
    set.bytes += s.size();
  }
  return set;
}

// FEMTO: clock columns, microseconds in %g form and 3-decimal accelerations, as the originals.
FileSet MakeFemto() {
  FileSet set;
  std::mt19937 rng(2);
  std::normal_distribution<double> g(0, 0.5);
  char buf[96];
  for (int n = 1; n <= kFemtoFiles; ++n) {
    std::string s;
    for (int i = 0; i < 2560; ++i) {
      std::snprintf(buf, sizeof buf, "9,%d,%d,%.5g,%.3f,%.3f\n", n / 6, (n * 10) % 60,
                    196910.0 + i * 39.0625, g(rng), g(rng));
      s += buf;
    }
    char name[32];
    std::snprintf(name, sizeof name, "acc_%05d.csv", n);
    const fs::path p = BenchDir() / "femto" / name;
    Write(p, s);
    set.files.push_back(p);
    set.bytes += s.size();
  }
  return set;
}

FileSet RealFemto() {
  FileSet set;
  const auto root = bt::ResolveDataRoot();
  if (!root) return set;
  const fs::path dir = *root / "femto" / "Learning_set" / "Bearing1_2";
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return set;
  for (const auto& ref : bt::ingest::MakeReader(bt::ingest::Format::kFemto)->ListRun(dir)) {
    set.files.push_back(ref.path);
    set.bytes += fs::file_size(ref.path);
  }
  return set;
}

void ReadAll(benchmark::State& state, const FileSet& set, bt::ingest::Format format) {
  if (set.files.empty()) {
    state.SkipWithError("files not present");
    return;
  }
  std::size_t samples = 0;
  for (auto _ : state) {
    for (const auto& f : set.files) {
      const auto r = bt::ingest::ReadRecording(f, format);
      samples += r.num_samples();
      benchmark::DoNotOptimize(r.channels.data());
    }
  }
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations() * set.bytes));
  state.counters["files"] = static_cast<double>(set.files.size());
  state.counters["MB_per_s"] = benchmark::Counter(static_cast<double>(set.bytes) / 1e6,
                                                  benchmark::Counter::kIsIterationInvariantRate);
}

const FileSet& Xjtu() {
  static const FileSet s = MakeXjtu();
  return s;
}
const FileSet& Femto() {
  static const FileSet s = MakeFemto();
  return s;
}
const FileSet& Real() {
  static const FileSet s = RealFemto();
  return s;
}

void BM_XjtuCsv(benchmark::State& state) { ReadAll(state, Xjtu(), bt::ingest::Format::kXjtu); }
void BM_FemtoCsv(benchmark::State& state) { ReadAll(state, Femto(), bt::ingest::Format::kFemto); }
void BM_RealFemtoBearing1_2(benchmark::State& state) {
  ReadAll(state, Real(), bt::ingest::Format::kFemto);
}

BENCHMARK(BM_XjtuCsv)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FemtoCsv)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RealFemtoBearing1_2)->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  Xjtu();
  Femto();
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  if (!std::getenv("BT_BENCH_DIR")) {
    std::error_code ec;
    fs::remove_all(BenchDir(), ec);
  }
  return 0;
}
