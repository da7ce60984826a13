// Reading large C3D files: a generated 100-marker x 100 000-frame recording
// stored as float (160 MB) and as integer (80 MB). Reports decode throughput
// (file MB/s) and the peak resident memory added by a read relative to the
// decoded data (float positions + residuals, camera masks) and to the file size.
//
// "cold" runs allocate fresh memory each time, as a program reading one file
// does; on virtual machines first-touch page faults then dominate. "warm" runs
// keep freed memory in the process (mallopt), isolating the decoder itself.
#include <benchmark/benchmark.h>
#include <malloc.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include "calib/c3d.hpp"
#include "core/atomic_file.hpp"

using namespace bodytwin::calib;

namespace {

constexpr int kMarkers = 100;
constexpr Eigen::Index kFrames = 100000;

std::string path_for(bool is_float) {
  return (std::filesystem::temp_directory_path() / (is_float ? "bodytwin_bench_float.c3d" : "bodytwin_bench_int.c3d"))
      .string();
}

const std::string& generated(bool is_float) {
  static std::string paths[2];
  std::string& p = paths[is_float ? 1 : 0];
  if (!p.empty()) return p;
  Recording r;
  r.point_rate = 200;
  std::vector<std::string> names;
  for (int i = 0; i < kMarkers; ++i) names.push_back("M" + std::to_string(i));
  r.allocate_markers(names, kFrames, true);
  std::mt19937 rng(7);
  std::normal_distribution<double> step(0.0, 0.0005);
  for (auto& m : r.markers) {
    Eigen::Vector3d x(0.5, 0.2, 1.0);
    for (Eigen::Index f = 0; f < kFrames; ++f) {
      x += Eigen::Vector3d(step(rng), step(rng), step(rng));
      m.position.col(f) = x.cast<float>();
      m.residual[f] = 0.001;
    }
    for (Eigen::Index f = 1000; f < 1010; ++f) m.position.col(f).setConstant(NAN);
  }
  C3DWriteOptions o;
  o.storage = is_float ? C3DWriteOptions::Storage::Float : C3DWriteOptions::Storage::Integer;
  o.point_scale = 0.05;  // mm per count: +-1.6 m range
  p = path_for(is_float);
  bodytwin::write_file_atomic(p, c3d_bytes(r, o));
  return p;
}

long status_kb(const char* key) {
  std::ifstream in("/proc/self/status");
  for (std::string line; std::getline(in, line);)
    if (line.rfind(key, 0) == 0) return std::stol(line.substr(std::string(key).size()));
  return -1;
}

void reset_peak() { std::ofstream("/proc/self/clear_refs") << "5"; }

void read_bench(benchmark::State& state, bool is_float, bool warm) {
  const std::string& p = generated(is_float);
  if (warm) {
    mallopt(M_MMAP_THRESHOLD, 32 << 20);  // glibc maximum: per-marker arrays come from the heap,
    mallopt(M_TRIM_THRESHOLD, -1);        // which is never trimmed, so the next read reuses touched pages
  }
  const auto bytes = static_cast<double>(std::filesystem::file_size(p));
  double decoded = 0, peak_ratio = 0, peak_over_file = 0;
  for (auto _ : state) {
    state.PauseTiming();
    reset_peak();
    const long base = status_kb("VmRSS:");
    state.ResumeTiming();
    const Recording r = read_c3d(p);
    benchmark::DoNotOptimize(r.markers.front().position.data());
    state.PauseTiming();
    const long peak = status_kb("VmHWM:");
    decoded = 0;
    for (const auto& m : r.markers)
      decoded += static_cast<double>(m.position.size() + m.residual.size()) * sizeof(float) +
                 static_cast<double>(m.cameras.size());
    peak_ratio = static_cast<double>(peak - base) * 1024.0 / decoded;
    peak_over_file = static_cast<double>(peak - base) * 1024.0 / bytes;
    state.ResumeTiming();
  }
  state.SetBytesProcessed(static_cast<int64_t>(bytes) * state.iterations());
  state.counters["file_MB"] = bytes / 1e6;
  state.counters["decoded_MB"] = decoded / 1e6;
  state.counters["peak_over_decoded"] = peak_ratio;
  state.counters["peak_over_file"] = peak_over_file;
}

void BM_ReadC3D_Float_Cold(benchmark::State& s) { read_bench(s, true, false); }
void BM_ReadC3D_Int_Cold(benchmark::State& s) { read_bench(s, false, false); }
void BM_ReadC3D_Float_Warm(benchmark::State& s) { read_bench(s, true, true); }
void BM_ReadC3D_Int_Warm(benchmark::State& s) { read_bench(s, false, true); }

}  // namespace

// Cold first: the warm runs change the allocator's settings for the rest of the process.
BENCHMARK(BM_ReadC3D_Float_Cold)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1)
    ->Repetitions(3)
    ->ReportAggregatesOnly(true);
BENCHMARK(BM_ReadC3D_Int_Cold)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1)
    ->Repetitions(3)
    ->ReportAggregatesOnly(true);
BENCHMARK(BM_ReadC3D_Float_Warm)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);
BENCHMARK(BM_ReadC3D_Int_Warm)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);
