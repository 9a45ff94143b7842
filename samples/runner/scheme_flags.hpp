/// @brief Applies the runner's scheme flags to mps::Options (errors name the flag and value).
#pragma once

#include "mps/error.hpp"
#include "mps/options.hpp"
#include "run_options.hpp"

namespace mps::runner {

/// "on" / "off" / "" (keep) for a boolean flag.
inline void apply_switch(const char* flag, const std::string& value, bool& target) {
  if (value == "on") {
    target = true;
  } else if (value == "off") {
    target = false;
  } else if (!value.empty()) {
    throw InputError(flag, value, "expected on or off");
  }
}

/// The numerical flags that override Options (time step, lists, preconditioner blocks); the
/// scheme flags are applied by apply_scheme_flags.
inline void apply_numeric_flags(const RunOptions& run, Options& options) {
  if (run.dt_max > 0)
    options.time_step.dt_max = run.dt_max;
  if (run.cfl >= 0)
    options.time_step.cfl = run.cfl;
  if (run.resort_interval >= 0)
    options.resort_interval = run.resort_interval;
  if (run.neighbor_skin >= 0)
    options.neighbor_skin = run.neighbor_skin;
  if (run.preconditioner_blocks >= 0)
    options.solver.preconditioner_blocks = run.preconditioner_blocks;
}

inline void apply_scheme_flags(const RunOptions& run, Options& options) {
  auto& scheme = options.scheme;
  if (run.scheme == "seed") {
    scheme = SchemeOptions::seed();
  } else if (run.scheme == "default") {
    scheme = SchemeOptions{};  // also replaces a scene file's scheme
  } else if (!run.scheme.empty()) {
    throw InputError("--scheme", run.scheme, "expected seed or default");
  }
  if (run.source == "nd") {
    scheme.source = SourceTerm::number_density;
  } else if (run.source == "mixed") {
    scheme.source = SourceTerm::mixed;
  } else if (run.source == "hs") {
    scheme.source = SourceTerm::higher_order;
  } else if (!run.source.empty()) {
    throw InputError("--source", run.source, "expected nd, mixed or hs");
  }
  if (run.laplacian == "std") {
    scheme.laplacian = LaplacianModel::standard;
  } else if (run.laplacian == "hl") {
    scheme.laplacian = LaplacianModel::higher_order;
  } else if (!run.laplacian.empty()) {
    throw InputError("--laplacian", run.laplacian, "expected std or hl");
  }
  if (run.gradient == "min") {
    scheme.gradient = GradientModel::minimum_pressure;
  } else if (run.gradient == "cmps") {
    scheme.gradient = GradientModel::cmps;
  } else if (!run.gradient.empty()) {
    throw InputError("--gradient", run.gradient, "expected min or cmps");
  }
  auto& kind = options.solver.preconditioner;
  if (run.preconditioner == "auto") {
    kind = PreconditionerKind::automatic;
  } else if (run.preconditioner == "jacobi") {
    kind = PreconditionerKind::jacobi;
  } else if (run.preconditioner == "ic") {
    kind = PreconditionerKind::incomplete_cholesky;
  } else if (run.preconditioner == "eigen-ic") {
    kind = PreconditionerKind::eigen_incomplete_cholesky;
  } else if (run.preconditioner == "ssor") {
    kind = PreconditionerKind::multicolor_ssor;
  } else if (run.preconditioner == "chebyshev") {
    kind = PreconditionerKind::chebyshev;
  } else if (run.preconditioner == "amg") {
    kind = PreconditionerKind::aggregation_multigrid;
  } else if (!run.preconditioner.empty()) {
    throw InputError("--preconditioner", run.preconditioner,
                     "expected auto, jacobi, ic, eigen-ic, ssor, chebyshev or amg");
  }
  apply_switch("--gradient-correction", run.gradient_correction, scheme.gradient_correction);
  apply_switch("--dummy-pressure", run.dummy_pressure, scheme.dummy_pressure);
  if (run.surface == "nd") {
    scheme.surface = SurfaceDetection::number_density;
  } else if (run.surface == "count") {
    scheme.surface = SurfaceDetection::neighbor_count;
  } else if (run.surface == "distribution") {
    scheme.surface = SurfaceDetection::distribution;
  } else if (!run.surface.empty()) {
    throw InputError("--surface", run.surface, "expected nd, count or distribution");
  }
}

}  // namespace mps::runner
