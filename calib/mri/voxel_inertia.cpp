#include "calib/mri/voxel_inertia.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/SVD>
#include <cmath>

#include "core/error.hpp"

namespace bodytwin::mri {

LabelDensities::LabelDensities(const std::map<std::int32_t, double>& density_of_label) {
  for (const auto& [label, rho] : density_of_label) {
    if (label >= 0 && label < (1 << 20)) {
      if (static_cast<std::size_t>(label) >= dense_.size()) dense_.resize(label + 1, 0.0);
      dense_[label] = rho;
    } else {
      sparse_[label] = rho;
    }
  }
}

void principal_decomposition(const Eigen::Matrix3d& inertia, Eigen::Vector3d& moments, Eigen::Matrix3d& axes) {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(0.5 * (inertia + inertia.transpose()));
  moments = eig.eigenvalues();  // Eigen returns them ascending
  axes = eig.eigenvectors();
  for (int c = 0; c < 2; ++c) {
    Eigen::Index k;
    axes.col(c).cwiseAbs().maxCoeff(&k);
    if (axes(k, c) < 0) axes.col(c) *= -1.0;
  }
  axes.col(2) = axes.col(0).cross(axes.col(1));
}

InertialProperties voxel_inertia(const LabelVolume& volume, const std::vector<std::uint32_t>& voxels,
                                 const LabelDensities& density) {
  InertialProperties p;
  p.voxel_count = voxels.size();
  if (voxels.empty()) return p;
  const double dv = volume.voxel_volume();
  const std::size_t nx = volume.dim[0], nxy = nx * volume.dim[1];
  // Index coordinates relative to the grid centre keep the sums well conditioned.
  const Eigen::Vector3d ref(0.5 * (volume.dim[0] - 1), 0.5 * (volume.dim[1] - 1), 0.5 * (volume.dim[2] - 1));
  double m = 0, mi = 0, mj = 0, mk = 0, mii = 0, mjj = 0, mkk = 0, mij = 0, mik = 0, mjk = 0;
  for (const std::uint32_t v : voxels) {
    const double w = density(volume.labels[v]);
    const double i = static_cast<double>(v % nx) - ref[0];
    const double j = static_cast<double>((v / nx) % volume.dim[1]) - ref[1];
    const double k = static_cast<double>(v / nxy) - ref[2];
    m += w;
    mi += w * i, mj += w * j, mk += w * k;
    mii += w * i * i, mjj += w * j * j, mkk += w * k * k;
    mij += w * i * j, mik += w * i * k, mjk += w * j * k;
  }
  p.volume = dv * static_cast<double>(voxels.size());
  p.mass = m * dv;
  if (!(m > 0)) return p;
  const Eigen::Vector3d mean(mi / m, mj / m, mk / m);
  Eigen::Matrix3d cov;  // mass-weighted covariance of the voxel centres, index units
  cov << mii / m, mij / m, mik / m, mij / m, mjj / m, mjk / m, mik / m, mjk / m, mkk / m;
  cov -= mean * mean.transpose();
  const Eigen::Matrix3d E = volume.edges();
  p.com = E * (ref + mean) + volume.index_to_scanner.topRightCorner<3, 1>();
  const Eigen::Matrix3d J = p.mass * (E * cov * E.transpose() + E * E.transpose() / 12.0);
  p.inertia_com = J.trace() * Eigen::Matrix3d::Identity() - J;
  principal_decomposition(p.inertia_com, p.principal_moments, p.principal_axes);
  return p;
}

RigidFit fit_rigid(const std::vector<Eigen::Vector3d>& scanner, const std::vector<Eigen::Vector3d>& model) {
  if (scanner.size() != model.size())
    throw InputError("rigid registration: " + std::to_string(scanner.size()) + " scanner points but " +
                     std::to_string(model.size()) + " model points");
  const int n = static_cast<int>(scanner.size());
  if (n < 3) throw InputError("rigid registration needs at least 3 point pairs, got " + std::to_string(n));
  Eigen::Vector3d cs = Eigen::Vector3d::Zero(), cm = Eigen::Vector3d::Zero();
  for (int i = 0; i < n; ++i) cs += scanner[i], cm += model[i];
  cs /= n, cm /= n;
  Eigen::Matrix3d H = Eigen::Matrix3d::Zero();  // cross-covariance Σ (m_i - cm)(s_i - cs)^T
  double spread = 0;
  for (int i = 0; i < n; ++i) {
    H += (model[i] - cm) * (scanner[i] - cs).transpose();
    spread += (scanner[i] - cs).squaredNorm();
  }
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::Vector3d sv = svd.singularValues();
  // Collinear points leave the rotation about their line undetermined.
  if (!(spread > 0) || sv[1] <= 1e-9 * sv[0] || sv[0] <= 0)
    throw InputError("rigid registration: the " + std::to_string(n) +
                     " landmarks are (nearly) collinear or coincident; give at least 3 points that span a plane");
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  if ((svd.matrixU() * svd.matrixV().transpose()).determinant() < 0) D(2, 2) = -1;  // reflection -> rotation
  RigidFit fit;
  fit.R = svd.matrixU() * D * svd.matrixV().transpose();
  fit.t = cm - fit.R * cs;
  fit.points = n;
  double ss = 0;
  for (int i = 0; i < n; ++i) {
    const double r = (fit.R * scanner[i] + fit.t - model[i]).norm();
    ss += r * r;
    fit.max_residual = std::max(fit.max_residual, r);
  }
  fit.rms_residual = std::sqrt(ss / n);
  return fit;
}

InertialProperties transformed(const InertialProperties& p, const RigidFit& fit) {
  InertialProperties q = p;
  q.com = fit.R * p.com + fit.t;
  q.inertia_com = fit.R * p.inertia_com * fit.R.transpose();
  principal_decomposition(q.inertia_com, q.principal_moments, q.principal_axes);
  return q;
}

}  // namespace bodytwin::mri
