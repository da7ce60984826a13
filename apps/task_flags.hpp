#pragma once
/// \file
/// The flags of the commands that solve a task on a subject's model end to
/// end (optimize-exo, track-lifting): the subject's `--model` and
/// `--muscles`, and IPOPT's `--tolerance`, `--max-time`, `--max-iterations`,
/// registered and checked in one place so their names, units and error
/// messages agree. (`ocp example` keeps its own solver flags: its default
/// tolerance depends on the example.)

#include <CLI/CLI.hpp>
#include <string>

#include "ocp/solver.hpp"

namespace bodytwin::app {

/// Adds the required `--model` (the scaling step's 39-DoF URDF) and
/// `--muscles` (its bodytwin-muscles JSON), both existing files.
void add_subject_flags(CLI::App& command, std::string& model, std::string& muscles);

struct SolverFlags {
  double tolerance = 1e-6;  ///< IPOPT tol and constr_viol_tol (scaled optimality / constraint error)
  double max_time = 600;    ///< [s] wall-time limit (checked by the solver's intermediate callback)
  int max_iterations = 3000;
};

/// Adds the three flags to `command`, showing the values in `flags` as defaults;
/// `scope` is appended to the limits' help (e.g. " per solve").
void add_solver_flags(CLI::App& command, SolverFlags& flags, const std::string& scope = "");

/// Copies the flags into `so`; throws InputError "<command>: <problem>
/// (--tolerance, --max-time, --max-iterations)" if SolverOptions rejects them.
void apply_solver_flags(const SolverFlags& flags, const std::string& command, ocp::SolverOptions& so);

}  // namespace bodytwin::app
