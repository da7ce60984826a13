#pragma once
/// \file
/// The engine's and the catalogue's names the predictive tasks use
/// unqualified: a task is written against these (ocp/ builds and solves its
/// problem, devices/ builds its exoskeleton) and adds only its own.

#include "devices/exoskeleton.hpp"
#include "ocp/design_value.hpp"
#include "ocp/parameter_uncertainty.hpp"
#include "ocp/problem.hpp"
#include "ocp/reduced_model.hpp"
#include "ocp/solver.hpp"

namespace bodytwin::predict {

using devices::Exoskeleton;
using ocp::DesignValue;
using ocp::InitialGuess;
using ocp::IntegratorOptions;
using ocp::kInf;
using ocp::ParameterUncertainty;
using ocp::Problem;
using ocp::ReducedModel;
using ocp::Solution;
using ocp::SolverOptions;
using ocp::UncertaintyOptions;

}  // namespace bodytwin::predict
