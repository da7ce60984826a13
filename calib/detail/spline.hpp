#pragma once
/// \file
/// Internal: natural cubic spline through (t_i, y_i), t strictly increasing
/// (second derivative 0 at both ends; tridiagonal solve, Burden & Faires §3.5).
/// With two points it is the straight line.

#include <algorithm>
#include <cstddef>
#include <vector>

namespace bodytwin::calib::detail {

class NaturalSpline {
 public:
  NaturalSpline(std::vector<double> t, std::vector<double> y) : t_(std::move(t)), y_(std::move(y)), m_(t_.size(), 0.0) {
    const std::size_t n = t_.size();
    if (n < 3) return;
    // Solve for the second derivatives m_1..m_{n-2}.
    std::vector<double> c(n, 0.0), d(n, 0.0);
    for (std::size_t i = 1; i + 1 < n; ++i) {
      const double h0 = t_[i] - t_[i - 1], h1 = t_[i + 1] - t_[i];
      const double diag = 2 * (h0 + h1) - h0 * c[i - 1];
      const double rhs = 6 * ((y_[i + 1] - y_[i]) / h1 - (y_[i] - y_[i - 1]) / h0) - h0 * d[i - 1];
      c[i] = h1 / diag;
      d[i] = rhs / diag;
    }
    for (std::size_t i = n - 2; i >= 1; --i) {
      m_[i] = d[i] - c[i] * m_[i + 1];
      if (i == 1) break;
    }
  }

  /// Value at t (clamped to the ends' cubic pieces outside [t_0, t_{n-1}]).
  double operator()(double t) const {
    const std::size_t n = t_.size();
    if (n == 0) return 0.0;
    if (n == 1) return y_[0];
    // Piece i covers [t_i, t_{i+1}]; binary search keeps long runs O(log n) per value.
    const auto it = std::upper_bound(t_.begin() + 1, t_.end() - 1, t);
    const auto i = static_cast<std::size_t>(it - t_.begin()) - 1;
    const double h = t_[i + 1] - t_[i], a = (t_[i + 1] - t) / h, b = (t - t_[i]) / h;
    return a * y_[i] + b * y_[i + 1] + ((a * a * a - a) * m_[i] + (b * b * b - b) * m_[i + 1]) * h * h / 6.0;
  }

 private:
  std::vector<double> t_, y_, m_;
};

}  // namespace bodytwin::calib::detail
