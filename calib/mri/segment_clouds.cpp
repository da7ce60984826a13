// The only translation unit that includes PCL (its headers are slow to compile).
#include "calib/mri/segment_clouds.hpp"

#include <pcl/features/moment_of_inertia_estimation.h>
#include <pcl/filters/statistical_outlier_removal.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include "core/error.hpp"

namespace bodytwin::mri {
namespace {

// Label -> segment id (-1: unmapped), segments numbered in order of their first label.
struct SegmentOfLabel {
  LabelIndex index;
  std::vector<int> segment_of_slot;
  std::vector<std::string> names;
  explicit SegmentOfLabel(const LabelMap& map) : index(map) {
    for (const auto& kv : map.labels) {
      auto it = std::find(names.begin(), names.end(), kv.second.segment);
      segment_of_slot.push_back(static_cast<int>(it - names.begin()));
      if (it == names.end()) names.push_back(kv.second.segment);
    }
  }
  int operator()(std::int32_t l) const {
    const int slot = index(l);
    return slot < 0 ? -1 : segment_of_slot[slot];
  }
};

// A segment's PCL cloud: voxel centres with the voxel mass [kg] as intensity.
pcl::PointCloud<pcl::PointXYZI>::Ptr make_cloud(const LabelVolume& vol, const std::vector<std::uint32_t>& voxels,
                                                const Eigen::Vector3d& origin, const LabelDensities& density) {
  pcl::PointCloud<pcl::PointXYZI>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZI>);
  cloud->points.reserve(voxels.size());
  const std::size_t nx = vol.dim[0], nxy = nx * vol.dim[1];
  const double dv = vol.voxel_volume();
  for (const std::uint32_t v : voxels) {
    // Coordinates relative to `origin` keep float precision at the sub-micrometre level.
    const Eigen::Vector3d p = vol.centre(v % nx, (v / nx) % vol.dim[1], v / nxy) - origin;
    pcl::PointXYZI q;
    q.x = static_cast<float>(p.x()), q.y = static_cast<float>(p.y()), q.z = static_cast<float>(p.z());
    q.intensity = static_cast<float>(density(vol.labels[v]) * dv);
    cloud->points.push_back(q);
  }
  cloud->width = static_cast<std::uint32_t>(cloud->points.size());
  cloud->height = 1;
  cloud->is_dense = true;
  return cloud;
}

LabelDensities densities_of(const LabelMap& map) {
  std::map<std::int32_t, double> rho;
  for (const auto& [label, e] : map.labels) rho[label] = map.density(e.tissue);
  return LabelDensities(rho);
}

}  // namespace

std::string CloudOptions::validate() const {
  if (outlier_neighbours < 1) return "outlier_neighbours must be >= 1 (got " + std::to_string(outlier_neighbours) + ")";
  if (!(outlier_stddev > 0)) return "outlier_stddev must be > 0";
  if (cross_check_max_points < 10) return "cross_check_max_points must be >= 10";
  return "";
}

std::vector<SegmentCloud> segment_clouds(const LabelVolume& vol, const LabelMap& map,
                                         std::vector<std::string>* warnings) {
  if (vol.size() > std::numeric_limits<std::uint32_t>::max())
    throw InputError(vol.source + ": " + std::to_string(vol.size()) +
                     " voxels are more than this tool indexes (2^32); crop the volume");
  const SegmentOfLabel seg(map);
  std::vector<SegmentCloud> clouds(seg.names.size());
  for (std::size_t s = 0; s < seg.names.size(); ++s) clouds[s].name = seg.names[s];
  for (const auto& [label, entry] : map.labels) clouds[seg(label)].labels.push_back(label);
  std::vector<std::size_t> count(seg.segment_of_slot.size(), 0);  // voxels per label slot
  for (std::size_t v = 0; v < vol.labels.size(); ++v) {
    const int slot = seg.index(vol.labels[v]);
    if (slot < 0) continue;
    clouds[seg.segment_of_slot[slot]].voxels.push_back(static_cast<std::uint32_t>(v));
    ++count[slot];
  }
  const std::string where = vol.source.empty() ? std::string("label volume") : vol.source;
  if (std::all_of(count.begin(), count.end(), [](std::size_t n) { return n == 0; }))
    throw InputError(where + ": none of the " + std::to_string(map.labels.size()) + " labels of " + map.source +
                     " occurs in the volume; check the label numbers against the segmentation");
  for (const auto& c : clouds) {
    std::string list;
    for (auto l : c.labels) list += (list.empty() ? "" : ", ") + std::to_string(l);
    if (c.voxels.empty())
      throw InputError(where + ": segment '" + c.name + "' is empty (label " + list + " has no voxels); fix " +
                       map.source + " or remove the segment");
    for (auto l : c.labels)
      if (count[seg.index(l)] == 0 && warnings)
        warnings->push_back(where + ": label " + std::to_string(l) + " of segment '" + c.name + "' has no voxels");
  }
  for (std::size_t ci = 0; ci < map.cuts.size(); ++ci) {
    const SegmentCut& cut = map.cuts[ci];
    auto it = std::find_if(clouds.begin(), clouds.end(), [&](const SegmentCloud& c) { return c.name == cut.segment; });
    if (it == clouds.end())
      throw InputError(map.source + ": cuts/" + std::to_string(ci) + ": segment '" + cut.segment +
                       "' does not exist (at this cut)");
    SegmentCloud source = std::move(*it);
    clouds.erase(it);
    SegmentCloud pos{cut.positive, source.labels, {}, 0}, neg{cut.negative, source.labels, {}, 0};
    const std::size_t nx = vol.dim[0], nxy = nx * vol.dim[1];
    for (const std::uint32_t v : source.voxels) {
      const Eigen::Vector3d p = vol.centre(v % nx, (v / nx) % vol.dim[1], v / nxy);
      ((p - cut.point).dot(cut.normal) > 0 ? pos : neg).voxels.push_back(v);
    }
    for (SegmentCloud* part : {&pos, &neg}) {
      if (part->voxels.empty())
        throw InputError(map.source + ": cuts/" + std::to_string(ci) + " leaves no voxels of '" + cut.segment +
                         "' for '" + part->name + "'; check point_m and normal");
      auto dst =
          std::find_if(clouds.begin(), clouds.end(), [&](const SegmentCloud& c) { return c.name == part->name; });
      if (dst == clouds.end()) {
        clouds.push_back(std::move(*part));
      } else {
        dst->voxels.insert(dst->voxels.end(), part->voxels.begin(), part->voxels.end());
        std::sort(dst->voxels.begin(), dst->voxels.end());
        for (auto l : part->labels)
          if (std::find(dst->labels.begin(), dst->labels.end(), l) == dst->labels.end()) dst->labels.push_back(l);
      }
    }
  }
  return clouds;
}

std::size_t remove_outliers(const LabelVolume& vol, const LabelMap& map, SegmentCloud& cloud, const CloudOptions& o) {
  if (!o.remove_outliers || cloud.voxels.size() <= static_cast<std::size_t>(o.outlier_neighbours) + 1) return 0;
  const SegmentOfLabel seg(map);
  const int nx = vol.dim[0], ny = vol.dim[1], nz = vol.dim[2];
  const std::size_t nxy = static_cast<std::size_t>(nx) * ny;
  std::vector<std::uint32_t> surface;
  for (const std::uint32_t v : cloud.voxels) {
    const int i = v % nx, j = (v / nx) % ny, k = static_cast<int>(v / nxy);
    const int s = seg(vol.labels[v]);
    const bool interior = i > 0 && i < nx - 1 && j > 0 && j < ny - 1 && k > 0 && k < nz - 1 &&
                          seg(vol.labels[v - 1]) == s && seg(vol.labels[v + 1]) == s && seg(vol.labels[v - nx]) == s &&
                          seg(vol.labels[v + nx]) == s && seg(vol.labels[v - nxy]) == s &&
                          seg(vol.labels[v + nxy]) == s;
    if (!interior) surface.push_back(v);
  }
  if (surface.size() <= static_cast<std::size_t>(o.outlier_neighbours) + 1) return 0;
  const auto pc = make_cloud(vol, surface, vol.centre(0, 0, 0), densities_of(map));
  pcl::StatisticalOutlierRemoval<pcl::PointXYZI> sor(true);  // true: keep the removed indices
  sor.setInputCloud(pc);
  sor.setMeanK(o.outlier_neighbours);
  sor.setStddevMulThresh(o.outlier_stddev);
  pcl::PointCloud<pcl::PointXYZI> kept;
  sor.filter(kept);
  const pcl::IndicesConstPtr removed = sor.getRemovedIndices();
  if (removed->empty()) return 0;
  std::vector<std::uint32_t> drop;
  drop.reserve(removed->size());
  for (const int idx : *removed) drop.push_back(surface[idx]);
  std::sort(drop.begin(), drop.end());
  std::vector<std::uint32_t> out;
  out.reserve(cloud.voxels.size() - drop.size());
  std::set_difference(cloud.voxels.begin(), cloud.voxels.end(), drop.begin(), drop.end(), std::back_inserter(out));
  const std::size_t n = cloud.voxels.size() - out.size();
  cloud.voxels.swap(out);
  cloud.outliers_removed += n;
  return n;
}

PclCrossCheck pcl_cross_check(const LabelVolume& vol, const std::vector<std::uint32_t>& voxels,
                              const LabelDensities& density, const InertialProperties& ref, const CloudOptions& o) {
  PclCrossCheck c;
  if (!o.pcl_cross_check || voxels.size() < 4) return c;
  const std::size_t stride = (voxels.size() + o.cross_check_max_points - 1) / o.cross_check_max_points;
  std::vector<std::uint32_t> sample;
  sample.reserve(voxels.size() / stride + 1);
  for (std::size_t v = 0; v < voxels.size(); v += stride) sample.push_back(voxels[v]);
  const auto pc = make_cloud(vol, sample, ref.com, density);
  pcl::MomentOfInertiaEstimation<pcl::PointXYZI> moi;
  moi.setInputCloud(pc);
  // Only the eigen decomposition and mass centre are used: the coarsest angle
  // step keeps PCL's per-angle moment/eccentricity sweep to 10 evaluations.
  moi.setAngleStep(90.0f);
  moi.compute();
  Eigen::Vector3f major, middle, minor, centre;
  if (!moi.getEigenVectors(major, middle, minor) || !moi.getMassCenter(centre)) return c;
  c.done = true;
  c.points = sample.size();
  c.centroid = ref.com + centre.cast<double>();
  c.centroid_distance = centre.cast<double>().norm();
  c.axes.col(0) = major.cast<double>().normalized();
  c.axes.col(1) = middle.cast<double>().normalized();
  c.axes.col(2) = minor.cast<double>().normalized();
  const Eigen::Vector3d& m = ref.principal_moments;
  for (int a = 0; a < 3; ++a) {
    const bool unique = (a == 0 || m[a] - m[a - 1] > 0.01 * m[a]) && (a == 2 || m[a + 1] - m[a] > 0.01 * m[a + 1]);
    const double dot = std::min(1.0, std::abs(c.axes.col(a).dot(ref.principal_axes.col(a))));
    c.axis_deviation_deg[a] = unique ? std::acos(dot) * 180.0 / M_PI : std::numeric_limits<double>::quiet_NaN();
  }
  return c;
}

}  // namespace bodytwin::mri
