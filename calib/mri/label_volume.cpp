#include "calib/mri/label_volume.hpp"

#include <Eigen/LU>
#include <cmath>
#include <map>

namespace bodytwin::mri {

double LabelVolume::voxel_volume() const { return std::abs(edges().determinant()); }

LabelVolume LabelVolume::zeros(int nx, int ny, int nz, const Eigen::Vector3d& spacing_m) {
  LabelVolume v;
  v.dim = {{nx, ny, nz}};
  v.index_to_scanner.topLeftCorner<3, 3>() = spacing_m.asDiagonal();
  v.labels.assign(v.size(), 0);
  return v;
}

std::vector<std::pair<std::int32_t, std::size_t>> label_counts(const LabelVolume& volume) {
  std::map<std::int32_t, std::size_t> counts;
  for (std::int32_t l : volume.labels)
    if (l > 0) ++counts[l];
  return {counts.begin(), counts.end()};
}

}  // namespace bodytwin::mri
