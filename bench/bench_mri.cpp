// MRI inertia end to end on a 256×256×200 label volume (1.5 × 1.5 × 2 mm): two
// thighs, each skin/fat shell + muscle + cortical bone with marrow, written as
// .nii.gz; timed: read the file, clean up, build clouds, outlier removal, mass
// properties, PCL cross-check, JSON. Goal: <= 2 s and <= 1 GB peak memory.
#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include <cmath>
#include <cstdio>

#include "calib/mri/mri_inertia.hpp"
#include "calib/mri/nifti.hpp"

namespace {

using bodytwin::mri::LabelVolume;

LabelVolume thighs() {
  LabelVolume v = LabelVolume::zeros(256, 256, 200, Eigen::Vector3d(1.5e-3, 1.5e-3, 2e-3));
  for (int k = 0; k < 200; ++k) {
    const double z = k * 2e-3, taper = 1.0 - 0.35 * z / 0.4;  // thighs narrow towards the knee
    for (int side = 0; side < 2; ++side) {
      const double cx = (side ? 0.28 : 0.10), cy = 0.19;
      const int base = side ? 10 : 0;
      for (int j = 0; j < 256; ++j)
        for (int i = 0; i < 256; ++i) {
          const double x = i * 1.5e-3 - cx, y = j * 1.5e-3 - cy;
          const double r = std::hypot(x / 1.1, y);  // slightly elliptic cross-section
          int label = 0;
          if (r < 0.012)
            label = base + 4;  // marrow
          else if (r < 0.016)
            label = base + 3;  // cortical bone
          else if (r < 0.065 * taper)
            label = base + 2;  // muscle
          else if (r < 0.080 * taper)
            label = base + 1;  // skin and fat
          if (label) v.labels[v.index(i, j, k)] = label;
        }
    }
  }
  return v;
}

const char* kMap = R"(labels:
  1: {segment: thigh_l, tissue: adipose}
  2: {segment: thigh_l, tissue: muscle}
  3: {segment: thigh_l, tissue: cortical_bone}
  4: {segment: thigh_l, tissue: yellow_marrow}
  11: {segment: thigh_r, tissue: adipose}
  12: {segment: thigh_r, tissue: muscle}
  13: {segment: thigh_r, tissue: cortical_bone}
  14: {segment: thigh_r, tissue: yellow_marrow}
)";

const std::string& volume_file() {
  static const std::string path = [] {
    const std::string p = "/tmp/bodytwin_bench_mri_256x256x200.nii.gz";
    bodytwin::mri::write_nifti(thighs(), p, bodytwin::mri::NiftiType::Int16);
    return p;
  }();
  return path;
}

void BM_MriInertiaEndToEnd(benchmark::State& state) {
  const std::string& file = volume_file();
  const bodytwin::mri::LabelMap map = bodytwin::mri::parse_label_map(kMap, "bench-map");
  double mass = 0;
  for (auto _ : state) {
    LabelVolume v = bodytwin::mri::read_nifti(file);
    const auto s = bodytwin::mri::compute_mri_inertia(v, map, bodytwin::mri::MriInertiaOptions{});
    const std::string json = bodytwin::mri::to_json(s);
    benchmark::DoNotOptimize(json.data());
    mass = s.segments[0].scanner.mass + s.segments[1].scanner.mass;
  }
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  state.counters["peak_rss_MB"] = ru.ru_maxrss / 1024.0;
  state.counters["mass_kg"] = mass;
}
BENCHMARK(BM_MriInertiaEndToEnd)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3)
    ->Repetitions(3)
    ->ReportAggregatesOnly(true);

// The same without file reading, and per stage: no clean-up / no outliers / no PCL check.
void BM_MriStages(benchmark::State& state) {
  const LabelVolume base = bodytwin::mri::read_nifti(volume_file());
  const bodytwin::mri::LabelMap map = bodytwin::mri::parse_label_map(kMap, "bench-map");
  bodytwin::mri::MriInertiaOptions o;
  o.clean = state.range(0) & 1;
  o.cloud.remove_outliers = state.range(0) & 2;
  o.cloud.pcl_cross_check = state.range(0) & 4;
  for (auto _ : state) {
    LabelVolume v = base;
    benchmark::DoNotOptimize(bodytwin::mri::compute_mri_inertia(v, map, o).segments.size());
  }
}
BENCHMARK(BM_MriStages)->Arg(0)->Arg(1)->Arg(2)->Arg(4)->Arg(7)->Unit(benchmark::kMillisecond)->Iterations(2);

}  // namespace
