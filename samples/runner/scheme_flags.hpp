/// @brief Applies the runner's scheme flags to mps::Options (errors name the flag and value).
#pragma once

#include "mps/error.hpp"
#include "mps/options.hpp"
#include "run_options.hpp"

namespace mps::runner {

inline void apply_scheme_flags(const RunOptions& run, Options& options) {
  auto& scheme = options.scheme;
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
  if (run.gradient_correction) scheme.gradient_correction = true;
  if (run.dummy_pressure) scheme.dummy_pressure = true;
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
