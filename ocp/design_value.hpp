#pragma once
/// \file
/// A value of a model the optimisation may choose: fixed, or a global OCP
/// parameter (one per problem, constant over every stage) with bounds. Device
/// designs (devices/) and identified strength scales (predict/) are made of
/// them; `add_design_parameter` is how they enter a Problem.

#include <string>

#include "ocp/problem.hpp"

namespace bodytwin::ocp {

/// One design value: fixed at `value`, or an OCP parameter with bounds (and
/// `value` as the initial guess).
struct DesignValue {
  double value = 0;
  bool optimise = false;
  double lower = -kInf, upper = kInf;
  int index = -1;  ///< parameter index once added to a problem (-1 = fixed)

  static DesignValue fixed(double v) { return DesignValue{v, false, -kInf, kInf, -1}; }
  static DesignValue free(double guess, double lo, double hi) { return DesignValue{guess, true, lo, hi, -1}; }
  template <typename T>
  T get(const T* p) const {
    return index >= 0 ? p[index] : T(value);
  }
  /// Smallest value it can take: its value if fixed, else its lower bound.
  double least() const { return optimise ? lower : value; }
};

/// Appends a free value to the problem's parameters as `name` (its bounds and
/// an NLP scale of a quarter of the bound range, so that a stiffness in
/// [0, 400] N·m/rad and an angle in [-2, 2] rad both move by O(1) in IPOPT's
/// variables) and sets its index; a fixed value gets index -1. A name the
/// problem already has is the same parameter (values shared by mirrored
/// parts): the index is reused. Returns true if a parameter was added.
bool add_design_parameter(Problem& problem, const std::string& name, DesignValue& value);

}  // namespace bodytwin::ocp
