#include "calib/mri/cleanup.hpp"

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <map>

#include "core/error.hpp"

namespace bodytwin::mri {

std::string CleanupOptions::validate() const {
  if (!(min_island_area >= 0)) return "min_island_area must be >= 0 m^2";
  if (!(max_hole_area >= 0)) return "max_hole_area must be >= 0 m^2";
  return "";
}

std::size_t CleanupReport::voxels_removed() const {
  std::size_t n = 0;
  for (const auto& l : labels) n += l.voxels_removed;
  return n;
}
std::size_t CleanupReport::voxels_filled() const {
  std::size_t n = 0;
  for (const auto& l : labels) n += l.voxels_filled;
  return n;
}

namespace {

struct Box {
  int i0 = 1 << 30, j0 = 1 << 30, i1 = -1, j1 = -1;
  bool empty() const { return i1 < 0; }
};

// One label in one slice: `roi` is the label's bounding box; the masks carry a
// one-pixel background border so that background reaching the ROI edge is
// never mistaken for an enclosed hole.
void clean_slice(LabelVolume& vol, std::int32_t L, int k, const Box& roi, double min_px, double max_hole_px,
                 bool keep_continuing, LabelCleanup& rep) {
  const int w = roi.i1 - roi.i0 + 1, h = roi.j1 - roi.j0 + 1;
  cv::Mat mask = cv::Mat::zeros(h + 2, w + 2, CV_8U);
  for (int j = 0; j < h; ++j) {
    const std::int32_t* row = &vol.labels[vol.index(roi.i0, roi.j0 + j, k)];
    unsigned char* m = mask.ptr<unsigned char>(j + 1) + 1;
    for (int i = 0; i < w; ++i) m[i] = row[i] == L ? 1 : 0;
  }
  cv::Mat comp, stats, centroids;
  if (min_px > 0) {
    const int n = cv::connectedComponentsWithStats(mask, comp, stats, centroids, 8, CV_32S);
    std::vector<char> remove(n, 0);
    bool any = false;
    for (int c = 1; c < n; ++c)
      if (stats.at<int>(c, cv::CC_STAT_AREA) < min_px) remove[c] = 1, any = true;
    if (any && keep_continuing) {
      // An island continuing into the neighbouring slices is part of a 3D structure.
      for (int j = 0; j < h; ++j)
        for (int i = 0; i < w; ++i) {
          const int c = comp.at<int>(j + 1, i + 1);
          if (!remove[c]) continue;
          for (int dk : {-1, 1}) {
            const int kk = k + dk;
            if (kk >= 0 && kk < vol.dim[2] && vol.labels[vol.index(roi.i0 + i, roi.j0 + j, kk)] == L) remove[c] = 0;
          }
        }
    }
    for (int c = 1; c < n; ++c)
      if (remove[c]) ++rep.islands_removed;
    for (int j = 0; j < h; ++j)
      for (int i = 0; i < w; ++i)
        if (remove[comp.at<int>(j + 1, i + 1)]) {
          vol.labels[vol.index(roi.i0 + i, roi.j0 + j, k)] = 0;
          mask.at<unsigned char>(j + 1, i + 1) = 0;
          ++rep.voxels_removed;
        }
  }
  if (max_hole_px > 0) {
    cv::Mat background = (mask == 0) / 255;
    const int n = cv::connectedComponentsWithStats(background, comp, stats, centroids, 4, CV_32S);
    std::vector<char> fill(n, 0);
    for (int c = 1; c < n; ++c) {
      const int x = stats.at<int>(c, cv::CC_STAT_LEFT), y = stats.at<int>(c, cv::CC_STAT_TOP);
      const int cw = stats.at<int>(c, cv::CC_STAT_WIDTH), ch = stats.at<int>(c, cv::CC_STAT_HEIGHT);
      const bool touches_border = x == 0 || y == 0 || x + cw == w + 2 || y + ch == h + 2;
      fill[c] = !touches_border && stats.at<int>(c, cv::CC_STAT_AREA) <= max_hole_px;
    }
    // A region holding another label is tissue, not a hole.
    for (int j = 0; j < h; ++j)
      for (int i = 0; i < w; ++i) {
        const int c = comp.at<int>(j + 1, i + 1);
        if (fill[c] && vol.labels[vol.index(roi.i0 + i, roi.j0 + j, k)] != 0) fill[c] = 0;
      }
    for (int c = 1; c < n; ++c)
      if (fill[c]) ++rep.holes_filled;
    for (int j = 0; j < h; ++j)
      for (int i = 0; i < w; ++i)
        if (fill[comp.at<int>(j + 1, i + 1)]) {
          vol.labels[vol.index(roi.i0 + i, roi.j0 + j, k)] = L;
          ++rep.voxels_filled;
        }
  }
}

}  // namespace

CleanupReport clean_labels(LabelVolume& vol, const CleanupOptions& o, std::vector<std::int32_t> labels) {
  if (const std::string why = o.validate(); !why.empty()) throw InputError("clean-up options: " + why);
  // Per label and slice: the in-slice bounding box.
  std::map<std::int32_t, std::vector<Box>> boxes;
  const bool all = labels.empty();
  for (auto l : labels) boxes[l].resize(vol.dim[2]);
  for (int k = 0; k < vol.dim[2]; ++k)
    for (int j = 0; j < vol.dim[1]; ++j) {
      const std::int32_t* row = &vol.labels[vol.index(0, j, k)];
      std::int32_t last = 0;
      std::vector<Box>* b = nullptr;
      for (int i = 0; i < vol.dim[0]; ++i) {
        const std::int32_t l = row[i];
        if (l <= 0) continue;
        if (l != last || !b) {
          auto it = boxes.find(l);
          if (it == boxes.end()) {
            if (!all) {
              last = l;
              b = nullptr;
              continue;
            }
            it = boxes.emplace(l, std::vector<Box>(vol.dim[2])).first;
          }
          b = &it->second;
          last = l;
        }
        Box& x = (*b)[k];
        x.i0 = std::min(x.i0, i), x.i1 = std::max(x.i1, i), x.j0 = std::min(x.j0, j), x.j1 = std::max(x.j1, j);
      }
    }
  const Eigen::Matrix3d E = vol.edges();
  const double pixel_area = E.col(0).cross(E.col(1)).norm();
  const double min_px = o.min_island_area / pixel_area, max_hole_px = o.max_hole_area / pixel_area;
  CleanupReport report;
  for (auto& [label, per_slice] : boxes) {
    LabelCleanup rep;
    rep.label = label;
    for (int k = 0; k < vol.dim[2]; ++k)
      if (!per_slice[k].empty())
        clean_slice(vol, label, k, per_slice[k], min_px, max_hole_px, o.keep_islands_continuing_across_slices, rep);
    report.labels.push_back(rep);
  }
  return report;
}

}  // namespace bodytwin::mri
