#include "calib/gaps.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "calib/detail/spline.hpp"
#include "core/error.hpp"

namespace bodytwin::calib {
namespace {

void mark_filled(Marker& m, Eigen::Index f) {
  if (m.residual.size() == m.position.cols()) m.residual[f] = 0.0;
}

/// Least-squares rigid motion (R, t) with dst ≈ R src + t (Arun, Huang, Blostein 1987).
void kabsch(const Eigen::Matrix3Xd& src, const Eigen::Matrix3Xd& dst, Eigen::Matrix3d& R, Eigen::Vector3d& t) {
  const Eigen::Vector3d cs = src.rowwise().mean(), cd = dst.rowwise().mean();
  const Eigen::Matrix3d H = (src.colwise() - cs) * (dst.colwise() - cd).transpose();
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  if ((svd.matrixV() * svd.matrixU().transpose()).determinant() < 0) D(2, 2) = -1;  // no reflections
  R = svd.matrixV() * D * svd.matrixU().transpose();
  t = cd - R * cs;
}

Eigen::Index rigid_fill(Recording& rec, const std::vector<int>& cluster, Eigen::Index max_gap) {
  Eigen::Index filled = 0;
  const Eigen::Index n = rec.frames();
  for (int target : cluster) {
    Marker& tm = rec.markers[static_cast<std::size_t>(target)];
    for (const Gap& g : find_gaps(tm)) {
      if (max_gap > 0 && g.length > max_gap) continue;
      for (Eigen::Index f = g.first; f < g.first + g.length; ++f) {
        std::vector<int> seen;
        for (int o : cluster)
          if (o != target && rec.markers[static_cast<std::size_t>(o)].visible(f)) seen.push_back(o);
        if (seen.size() < 3) continue;
        // Nearest reference frame where the target and all of `seen` are visible.
        Eigen::Index ref = -1;
        for (Eigen::Index d = 1; d < n && ref < 0; ++d) {
          for (Eigen::Index cand : {f - d, f + d}) {
            if (cand < 0 || cand >= n || !tm.visible(cand)) continue;
            bool all = true;
            for (int o : seen) all = all && rec.markers[static_cast<std::size_t>(o)].visible(cand);
            if (all) {
              ref = cand;
              break;
            }
          }
        }
        if (ref < 0) continue;
        Eigen::Matrix3Xd src(3, static_cast<Eigen::Index>(seen.size())), dst(3, static_cast<Eigen::Index>(seen.size()));
        for (std::size_t k = 0; k < seen.size(); ++k) {
          src.col(static_cast<Eigen::Index>(k)) = rec.markers[static_cast<std::size_t>(seen[k])].at(ref);
          dst.col(static_cast<Eigen::Index>(k)) = rec.markers[static_cast<std::size_t>(seen[k])].at(f);
        }
        Eigen::Matrix3d R;
        Eigen::Vector3d t;
        kabsch(src, dst, R, t);
        tm.position.col(f) = (R * tm.at(ref) + t).cast<float>();
        mark_filled(tm, f);
        ++filled;
      }
    }
  }
  return filled;
}

}  // namespace

std::vector<Gap> find_gaps(const Marker& m) {
  std::vector<Gap> gaps;
  const Eigen::Index n = m.position.cols();
  for (Eigen::Index f = 0; f < n;) {
    if (m.visible(f)) {
      ++f;
      continue;
    }
    Gap g{f, 0};
    while (f < n && !m.visible(f)) ++f, ++g.length;
    gaps.push_back(g);
  }
  return gaps;
}

GapReport gap_report(const Recording& rec) {
  GapReport r;
  r.frames = rec.frames();
  for (const auto& m : rec.markers) {
    MarkerGapReport mr;
    mr.marker = m.name;
    mr.gaps = find_gaps(m);
    for (const Gap& g : mr.gaps) mr.missing += g.length, mr.longest = std::max(mr.longest, g.length);
    r.missing_samples += mr.missing;
    r.markers.push_back(std::move(mr));
  }
  return r;
}

std::string GapFillOptions::validate() const {
  if (max_gap < 0) return "max_gap must be >= 0 frames";
  if (support < 2) return "support must be >= 2 frames per side";
  if (max_rigid_gap < 0) return "max_rigid_gap must be >= 0 frames (0 = any length)";
  return "";
}

std::string GapFillSummary::brief() const {
  return "filled " + std::to_string(filled_rigid) + " samples from rigid clusters and " +
         std::to_string(filled_spline) + " by cubic splines; " + std::to_string(still_missing) + " still missing";
}

GapFillSummary fill_gaps(Recording& rec, const GapFillOptions& options) {
  if (const std::string m = options.validate(); !m.empty()) throw InputError("gap filling: " + m);
  GapFillSummary s;
  for (const auto& names : options.clusters) {
    std::vector<int> idx;
    for (const auto& nm : names)
      if (const int i = rec.find_marker(nm); i >= 0) idx.push_back(i);
    if (idx.size() >= 4) s.filled_rigid += rigid_fill(rec, idx, options.max_rigid_gap);
  }
  if (options.max_gap > 0) {
    for (auto& m : rec.markers) {
      const Eigen::Index n = m.position.cols();
      for (const Gap& g : find_gaps(m)) {
        if (g.first == 0 || g.first + g.length >= n || g.length > options.max_gap) continue;
        std::vector<double> t;
        std::vector<Eigen::Vector3d> y;
        for (Eigen::Index f = g.first - 1, k = 0; f >= 0 && k < options.support && m.visible(f); --f, ++k) {
          t.insert(t.begin(), static_cast<double>(f));
          y.insert(y.begin(), m.at(f));
        }
        for (Eigen::Index f = g.first + g.length, k = 0; f < n && k < options.support && m.visible(f); ++f, ++k) {
          t.push_back(static_cast<double>(f));
          y.push_back(m.at(f));
        }
        for (int a = 0; a < 3; ++a) {
          std::vector<double> ya(y.size());
          for (std::size_t i = 0; i < y.size(); ++i) ya[i] = y[i][a];
          const detail::NaturalSpline sp(t, ya);
          for (Eigen::Index f = g.first; f < g.first + g.length; ++f) m.position(a, f) = sp(static_cast<double>(f));
        }
        for (Eigen::Index f = g.first; f < g.first + g.length; ++f) mark_filled(m, f);
        s.filled_spline += g.length;
      }
    }
  }
  s.still_missing = rec.missing_samples();
  return s;
}

}  // namespace bodytwin::calib
