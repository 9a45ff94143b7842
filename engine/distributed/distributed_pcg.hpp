/// @brief Preconditioned conjugate gradient on a system whose rows are split across ranks
/// (Saad 2003, sec. 11.5): each rank holds its own unknowns [0, owned) and ghost copies of the
/// unknowns its rows couple to; before every product the ghost entries of the search
/// direction are refreshed from their owners, and every dot product is a sum over the own
/// entries reduced in rank order (Communicator::sum). The iterates are the same bits run to run
/// for a fixed rank count and thread count; they differ from one process's only by the order
/// of the sums (the solver's tolerance bounds the difference).
#pragma once

#include <cmath>
#include <span>
#include <vector>

#include "distributed/communicator.hpp"
#include "distributed/halo.hpp"
#include "mps/options.hpp"
#include "mps/report.hpp"
#include "parallel/parallel.hpp"

namespace mps::distributed {

/// What one solve cost in messages: the halo refreshes and the global reductions.
struct DistributedSolveCounts {
  std::size_t halo_refreshes = 0;
  std::size_t reductions = 0;
  std::size_t halo_bytes = 0;  ///< sent from this rank by the refreshes
};

/// Solves A x = b from the start in x. `A.apply(x, y)` computes the local rows (the own rows
/// [0, owned) must be complete; ghost rows are ignored) over vectors of the local length;
/// `M.apply(r, z)` preconditions the own entries alone (vectors of length owned: a block
/// preconditioner, or Jacobi); `pattern` is the unknowns' halo. Stops when ||r|| <=
/// tolerance ||b|| (global norms) or at the iteration cap.
template <class Op, class Pre>
SolverReport distributed_conjugate_gradient(const Communicator& comm, const HaloPattern& pattern,
                                            const Op& A, const Pre& M, std::span<const Real> b,
                                            std::span<Real> x, const SolverOptions& options,
                                            DistributedSolveCounts* counts = nullptr) {
  const std::size_t local = x.size();
  const std::size_t owned = pattern.owned;
  HaloExchange exchange;
  DistributedSolveCounts tally;
  const auto dot = [&](std::span<const Real> u, std::span<const Real> v) {
    ++tally.reductions;
    return comm.sum(parallel::deterministic_sum(owned, [&](std::size_t i) { return u[i] * v[i]; }));
  };
  const auto refresh = [&](std::span<Real> v) {
    ++tally.halo_refreshes;
    exchange.refresh(comm, pattern, v);
  };
  SolverReport report;
  const auto finish = [&] {
    tally.halo_bytes = exchange.bytes_sent();
    if (counts)
      *counts = tally;
    return report;
  };
  const Real b_norm = std::sqrt(dot(b, b));
  if (b_norm == 0) {
    for (std::size_t i = 0; i < local; ++i)
      x[i] = 0;
    report.converged = true;
    return finish();
  }
  std::vector<Real> r(local, 0), z(local, 0), p(local, 0), q(local, 0);
  refresh(x);
  A.apply(std::span<const Real>(x), std::span<Real>(r));
  parallel::for_each_index(owned, [&](std::size_t i) { r[i] = b[i] - r[i]; });
  Real r_norm = std::sqrt(dot(r, r));
  const Real target = options.tolerance * b_norm;
  if (r_norm <= target) {
    report.converged = true;
    report.relative_residual = r_norm / b_norm;
    return finish();
  }
  const auto own = [owned](std::vector<Real>& v) { return std::span<Real>(v.data(), owned); };
  M.apply(std::span<const Real>(own(r)), own(z));
  Real rz = dot(r, z);
  std::copy(z.begin(), z.begin() + static_cast<std::ptrdiff_t>(owned), p.begin());
  for (int iteration = 1; iteration <= options.max_iterations; ++iteration) {
    refresh(p);
    A.apply(std::span<const Real>(p), std::span<Real>(q));
    const Real pq = dot(p, q);
    if (!(pq > 0))
      break;  // not positive definite along p (or NaN): give up, report
    const Real alpha = rz / pq;
    parallel::for_each_index(owned, [&](std::size_t i) {
      x[i] += alpha * p[i];
      r[i] -= alpha * q[i];
    });
    r_norm = std::sqrt(dot(r, r));
    report.iterations = iteration;
    if (r_norm <= target) {
      report.converged = true;
      break;
    }
    M.apply(std::span<const Real>(own(r)), own(z));
    const Real rz_next = dot(r, z);
    const Real beta = rz_next / rz;
    rz = rz_next;
    parallel::for_each_index(owned, [&](std::size_t i) { p[i] = z[i] + beta * p[i]; });
  }
  report.relative_residual = r_norm / b_norm;
  refresh(x);  // the ghosts' pressures are their owners' solution
  return finish();
}

}  // namespace mps::distributed
