#include "ocp/block_sr1.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstring>

namespace bodytwin::ocp {

namespace {

using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

}  // namespace

BlockSr1::BlockSr1(const Transcription& tr) : tr_(tr) {
  elements_.resize(static_cast<size_t>(tr.element_count()));
  for (int e = 0; e < tr.element_count(); ++e) {
    Element& el = elements_[static_cast<size_t>(e)];
    el.cols = tr.element_columns(e);
    el.at = tr.element_first_order(e);
    const auto nc = static_cast<Eigen::Index>(el.cols.size());
    el.B = Eigen::MatrixXd::Zero(nc, nc);
  }
}

bool BlockSr1::update_block(Eigen::MatrixXd& B, const Eigen::VectorXd& s, const Eigen::VectorXd& y) {
  const Eigen::VectorXd v = y - B * s;
  const double vs = v.dot(s);
  if (!(v.norm() > 1e-12 * y.norm())) return false;  // B already satisfies the secant condition
  if (!(std::abs(vs) > 1e-8 * s.norm() * v.norm()) || !std::isfinite(vs)) return false;
  B.noalias() += (v * v.transpose()) / vs;
  return true;
}

Eigen::MatrixXd BlockSr1::positive_part(const Eigen::MatrixXd& B) {
  if (B.size() == 0 || B.isZero(0.0)) return B;
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(B);
  return eig.eigenvectors() * eig.eigenvalues().cwiseMax(0.0).asDiagonal() * eig.eigenvectors().transpose();
}

Eigen::VectorXd BlockSr1::gradient_difference(const Element& e, double sigma, const double* lambda,
                                              const Eigen::MatrixXd& J, const Eigen::VectorXd& obj) const {
  Eigen::VectorXd y = sigma * (obj - e.obj);
  if (e.at.jac0 >= 0) y += (J - e.J).transpose() * Eigen::Map<const Eigen::VectorXd>(lambda + e.at.row0, e.at.rows);
  return y;
}

void BlockSr1::update(const double* z, double sigma, const double* lambda, const double* jacobian,
                      const double* element_objective, double* values) {
  const bool first = last_z_.empty();
  const bool moved = first || std::memcmp(last_z_.data(), z, sizeof(double) * last_z_.size()) != 0;
  std::fill(values, values + tr_.nnz_exact_hessian(), 0.0);
  for (int e = 0; e < tr_.element_count(); ++e) {
    Element& el = elements_[static_cast<size_t>(e)];
    const auto nc = static_cast<Eigen::Index>(el.cols.size());
    if (moved) {
      Eigen::VectorXd zc(nc), obj = Eigen::VectorXd::Zero(nc);
      for (Eigen::Index c = 0; c < nc; ++c) zc[c] = z[el.cols[static_cast<size_t>(c)]];
      if (el.at.objective0 >= 0) obj = Eigen::Map<const Eigen::VectorXd>(element_objective + el.at.objective0, nc);
      const Eigen::MatrixXd J = el.at.jac0 >= 0
                                    ? Eigen::MatrixXd(Eigen::Map<const RowMajor>(jacobian + el.at.jac0, el.at.rows, nc))
                                    : Eigen::MatrixXd(0, nc);
      if (!first) {
        const bool ok = update_block(el.B, zc - el.z, gradient_difference(el, sigma, lambda, J, obj));
        ++(ok ? updates_ : skipped_);
      }
      el.z = std::move(zc), el.J = J, el.obj = std::move(obj);
    }
    const Eigen::MatrixXd P = positive_part(el.B);
    const std::vector<int>& entry = tr_.element_hessian_entries(e);
    for (Eigen::Index a = 0; a < nc; ++a)
      for (Eigen::Index c = 0; c < nc; ++c)
        if (const int at = entry[static_cast<size_t>(a * nc + c)]; at >= 0) values[at] += P(a, c);
  }
  if (moved) last_z_.assign(z, z + tr_.n());
}

}  // namespace bodytwin::ocp
