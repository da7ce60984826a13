#pragma once
/// \file
/// The Python `Model`: a constant bodytwin::Model with the workspaces its
/// algorithms need, so that a call from Python allocates only its result.

#include <memory>
#include <string>
#include <vector>

#include "model/data.hpp"
#include "model/model.hpp"

namespace bodytwin {
// Complete only in model.cpp: its header pulls in Ceres' Jets, which the other
// binding files do not need.
template <typename S>
struct AbaDerivativesTpl;
}  // namespace bodytwin

namespace bodytwin::python {

struct PyModel {
  explicit PyModel(Model m);
  ~PyModel();
  Model model;
  Data data;
  /// Built on the first aba_derivatives call (it is ~nv² doubles more).
  std::unique_ptr<AbaDerivativesTpl<double>> derivatives;
  /// What the URDF reader could not take over exactly (also issued as Python warnings).
  std::vector<std::string> warnings;
};

}  // namespace bodytwin::python
