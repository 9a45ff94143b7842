/// @brief Every scheme option (docs/schemes.md) and every preconditioner runs the coarse 2D dam
/// break (L/10, 0.3 s): finite, contained, mass conserved, every solve converged; the
/// preconditioners solve the same systems, so they give the same surge front.
#include <catch2/catch.hpp>

#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "mps/mps.hpp"

namespace {

struct Outcome {
  std::size_t bad_particles = 0;  ///< non-finite or outside the tank (open top)
  std::size_t fluid = 0;
  std::size_t unconverged = 0;
  std::size_t cg_iterations = 0;  ///< summed over the steps
  double front = 0;
};

Outcome run_coarse_dam_break(const mps::Options& options) {
  mps::DamBreakParameters parameters;
  parameters.resolution = 10;
  const auto scene = mps::dam_break_scene<2>(parameters);
  mps::Simulation<2> simulation(scene, options);
  Outcome outcome;
  simulation.advance_to(0.3, [&](const mps::StepReport& report) {
    if (!report.solver.converged)
      ++outcome.unconverged;
    outcome.cg_iterations += static_cast<std::size_t>(report.solver.iterations);
  });
  const auto view = simulation.particles();
  const double slack = 0.5 * scene.l0;
  for (std::size_t i = 0; i < view.size(); ++i) {
    if (view.kind[i] != mps::ParticleKind::fluid)
      continue;
    ++outcome.fluid;
    const double x = view.position[0][i], y = view.position[1][i];
    const bool ok = std::isfinite(x) && std::isfinite(y) && std::isfinite(view.pressure[i]) &&
                    x >= scene.tank.lo[0] - slack && x <= scene.tank.hi[0] + slack &&
                    y >= scene.tank.lo[1] - slack;
    if (!ok)
      ++outcome.bad_particles;
  }
  mps::FrontProbeOptions where;
  where.l0 = scene.l0;
  outcome.front = mps::surge_front(view, where);
  return outcome;
}

}  // namespace

TEST_CASE("every scheme option runs the coarse dam break stably", "[unit][scheme]") {
  using Change = std::function<void(mps::SchemeOptions&)>;
  const std::vector<std::pair<std::string, Change>> variants = {
      {"K&O 1996", [](mps::SchemeOptions&) {}},
      {"K&O 1996 + mixed source", [](mps::SchemeOptions& s) { s.source = mps::SourceTerm::mixed; }},
      {"K&O 1996 + higher-order source",
       [](mps::SchemeOptions& s) { s.source = mps::SourceTerm::higher_order; }},
      {"K&O 1996 + higher-order Laplacian",
       [](mps::SchemeOptions& s) { s.laplacian = mps::LaplacianModel::higher_order; }},
      {"K&O 1996 + CMPS gradient",
       [](mps::SchemeOptions& s) { s.gradient = mps::GradientModel::cmps; }},
      {"K&O 1996 + gradient correction",
       [](mps::SchemeOptions& s) { s.gradient_correction = true; }},
      {"K&O 1996 + dummy pressure", [](mps::SchemeOptions& s) { s.dummy_pressure = true; }},
      {"K&O 1996 + neighbour-count surface",
       [](mps::SchemeOptions& s) { s.surface = mps::SurfaceDetection::neighbor_count; }},
      {"K&O 1996 + distribution surface",
       [](mps::SchemeOptions& s) { s.surface = mps::SurfaceDetection::distribution; }},
      {"default", [](mps::SchemeOptions& s) { s = mps::SchemeOptions{}; }},
  };
  for (const auto& [name, change] : variants) {
    mps::Options options;
    options.scheme = mps::SchemeOptions::koshizuka_oka_1996();
    change(options.scheme);
    const Outcome outcome = run_coarse_dam_break(options);
    INFO(name);
    CHECK(outcome.bad_particles == 0);
    CHECK(outcome.fluid == 200);
    CHECK(outcome.unconverged == 0);
    // The column has collapsed and spread: the front is past 2 L after 0.3 s in every variant.
    CHECK(outcome.front > 2 * 0.146);
  }
}

TEST_CASE("every preconditioner gives the same dam break", "[unit][solver]") {
  mps::Options reference_options;
  reference_options.solver.preconditioner = mps::PreconditionerKind::jacobi;
  const Outcome reference = run_coarse_dam_break(reference_options);
  REQUIRE(reference.unconverged == 0);
  const double l0 = 0.146 / 10;
  for (const auto kind : {mps::PreconditionerKind::incomplete_cholesky,
                          mps::PreconditionerKind::aggregation_multigrid}) {
    mps::Options options;
    options.solver.preconditioner = kind;
    const Outcome outcome = run_coarse_dam_break(options);
    INFO("preconditioner " << static_cast<int>(kind));
    CHECK(outcome.unconverged == 0);
    CHECK(outcome.bad_particles == 0);
    // Each solve meets the same 1e-8 relative residual: the fronts agree to a particle spacing.
    CHECK(std::abs(outcome.front - reference.front) <= l0);
  }
}

TEST_CASE("the matrix-free operator gives the dam break of the cached one", "[unit][solver]") {
  // SolverOptions::cache_weights = false recomputes the weights a w_ij from the positions in
  // every product (PressureOperator) instead of gathering them once per solve
  // (CachedPressureOperator); with double weights both are the same operator, summed in
  // another order. Each preconditioner that the engine pairs with it runs.
  for (const auto kind : {mps::PreconditionerKind::jacobi, mps::PreconditionerKind::automatic}) {
    mps::Options cached_options;
    cached_options.solver.preconditioner = kind;
    cached_options.solver.operator_precision = mps::Precision::double_precision;
    mps::Options matrix_free_options = cached_options;
    matrix_free_options.solver.cache_weights = false;
    const Outcome cached = run_coarse_dam_break(cached_options);
    const Outcome matrix_free = run_coarse_dam_break(matrix_free_options);
    INFO("preconditioner " << static_cast<int>(kind));
    CHECK(matrix_free.unconverged == 0);
    CHECK(matrix_free.bad_particles == 0);
    CHECK(matrix_free.fluid == cached.fluid);
    // The same systems to a relative residual of 1e-8: the fronts agree to a tenth of l0.
    CHECK(std::abs(matrix_free.front - cached.front) <= 0.1 * 0.146 / 10);
    // Without assembled rows the matrix-free solve preconditions with Jacobi: under `automatic`
    // it takes more iterations than the cached operator's multigrid (the path did change).
    if (kind == mps::PreconditionerKind::automatic)
      CHECK(matrix_free.cg_iterations > cached.cg_iterations);
  }
}
