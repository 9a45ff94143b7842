/// @brief hypre's BoomerAMG (Debian libhypre-dev; Henson & Yang 2002) as the preconditioner of the
/// distributed PCG: one V-cycle of algebraic multigrid over the whole run's operator, its coarse
/// levels coupled across the ranks (the rank-local blocks are not).
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "distributed/communicator.hpp"
#include "distributed/halo.hpp"
#include "mps/types.hpp"
#include "solver/pressure_operator.hpp"

namespace mps::distributed {

class BoomerAmgPreconditioner {
 public:
  /// The own rows [0, pattern.owned) of `local` (whole rows over own and ghost unknowns, as
  /// solve_distributed_pressure gathers them), numbered across the ranks. Collective.
  template <class Rows>
  BoomerAmgPreconditioner(const Communicator& comm, const HaloPattern& pattern, const Rows& local);
  ~BoomerAmgPreconditioner();
  BoomerAmgPreconditioner(const BoomerAmgPreconditioner&) = delete;
  BoomerAmgPreconditioner& operator=(const BoomerAmgPreconditioner&) = delete;

  /// z = M^-1 r on the own entries (one V-cycle from zero). Collective.
  void apply(std::span<const Real> r, std::span<Real> z) const;

 private:
  /// The IJ matrix of rows first_ .. first_ + owned - 1 (global columns and values by row), and
  /// BoomerAMG set up on it.
  void build(const Communicator& comm, std::size_t owned,
             const std::vector<std::vector<std::int64_t>>& columns,
             const std::vector<std::vector<double>>& values);

  struct Handles;  ///< hypre's objects (boomeramg_preconditioner.cpp)
  std::unique_ptr<Handles> handles_;
  std::size_t owned_ = 0;
  std::int64_t first_ = 0;
};

}  // namespace mps::distributed
