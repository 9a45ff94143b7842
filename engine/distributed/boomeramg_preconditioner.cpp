/// @brief The IJ matrix of the own rows, BoomerAMG set up on it, one V-cycle per application.
#include "distributed/boomeramg_preconditioner.hpp"

#include <numeric>
#include <stdexcept>
#include <string>

#include <HYPRE.h>
#include <HYPRE_IJ_mv.h>
#include <HYPRE_parcsr_ls.h>

namespace mps::distributed {
namespace {

void check(HYPRE_Int code, const char* call) {
  if (code != 0) {
    char text[256] = {};
    HYPRE_DescribeError(code, text);
    HYPRE_ClearAllErrors();
    throw std::runtime_error(std::string("hypre ") + call + " failed: " + text);
  }
}

}  // namespace

struct BoomerAmgPreconditioner::Handles {
  ~Handles() {
    if (amg)
      HYPRE_BoomerAMGDestroy(amg);
    if (rhs)
      HYPRE_IJVectorDestroy(rhs);
    if (solution)
      HYPRE_IJVectorDestroy(solution);
    if (matrix)
      HYPRE_IJMatrixDestroy(matrix);
  }
  HYPRE_IJMatrix matrix = nullptr;
  HYPRE_IJVector rhs = nullptr, solution = nullptr;
  HYPRE_ParCSRMatrix parcsr = nullptr;
  HYPRE_ParVector par_rhs = nullptr, par_solution = nullptr;
  HYPRE_Solver amg = nullptr;
  std::vector<HYPRE_BigInt> rows;  ///< the own rows' global numbers
  std::vector<double> zero;        ///< the V-cycle's start
};

template <class Rows>
BoomerAmgPreconditioner::BoomerAmgPreconditioner(const Communicator& comm,
                                                 const HaloPattern& pattern, const Rows& local) {
  const std::size_t owned = pattern.owned;
  const std::size_t m = local.size();
  // The global number of every local unknown: own ones from this rank's offset, ghosts their
  // owners'.
  const std::vector<std::uint64_t> counts = comm.all_gather(std::uint64_t{owned});
  std::int64_t first = 0;
  for (int r = 0; r < comm.rank(); ++r)
    first += static_cast<std::int64_t>(counts[static_cast<std::size_t>(r)]);
  std::vector<std::int64_t> global(m, -1);
  for (std::size_t u = 0; u < owned; ++u)
    global[u] = first + static_cast<std::int64_t>(u);
  HaloExchange exchange;
  exchange.refresh(comm, pattern, std::span<std::int64_t>(global));
  std::vector<std::vector<std::int64_t>> columns(owned);
  std::vector<std::vector<double>> values(owned);
  const auto diagonal = local.diagonal();
  for (std::size_t u = 0; u < owned; ++u) {
    columns[u].push_back(global[u]);
    values[u].push_back(diagonal[u]);
    const auto row_columns = local.row_columns(u);
    const auto row_weights = local.row_weights(u);
    for (std::size_t k = 0; k < row_columns.size(); ++k) {
      columns[u].push_back(global[row_columns[k]]);
      values[u].push_back(-row_weights[k]);
    }
  }
  first_ = first;
  build(comm, owned, columns, values);
}

void BoomerAmgPreconditioner::build(const Communicator& comm, std::size_t owned,
                                    const std::vector<std::vector<std::int64_t>>& columns,
                                    const std::vector<std::vector<double>>& values) {
  owned_ = owned;
  handles_ = std::make_unique<Handles>();
  Handles& h = *handles_;
  const auto lower = static_cast<HYPRE_BigInt>(first_);
  const auto upper = static_cast<HYPRE_BigInt>(first_ + static_cast<std::int64_t>(owned) - 1);
  MPI_Comm mpi = comm.handle();
  check(HYPRE_IJMatrixCreate(mpi, lower, upper, lower, upper, &h.matrix), "IJMatrixCreate");
  check(HYPRE_IJMatrixSetObjectType(h.matrix, HYPRE_PARCSR), "IJMatrixSetObjectType");
  std::vector<HYPRE_Int> sizes(owned);
  for (std::size_t u = 0; u < owned; ++u)
    sizes[u] = static_cast<HYPRE_Int>(columns[u].size());
  check(HYPRE_IJMatrixSetRowSizes(h.matrix, sizes.data()), "IJMatrixSetRowSizes");
  check(HYPRE_IJMatrixInitialize(h.matrix), "IJMatrixInitialize");
  for (std::size_t u = 0; u < owned; ++u) {
    HYPRE_Int count = sizes[u];
    HYPRE_BigInt row = lower + static_cast<HYPRE_BigInt>(u);
    std::vector<HYPRE_BigInt> cols(columns[u].begin(), columns[u].end());
    check(HYPRE_IJMatrixSetValues(h.matrix, 1, &count, &row, cols.data(), values[u].data()),
          "IJMatrixSetValues");
  }
  check(HYPRE_IJMatrixAssemble(h.matrix), "IJMatrixAssemble");
  check(HYPRE_IJMatrixGetObject(h.matrix, reinterpret_cast<void**>(&h.parcsr)), "GetObject");
  for (HYPRE_IJVector* vector : {&h.rhs, &h.solution}) {
    check(HYPRE_IJVectorCreate(mpi, lower, upper, vector), "IJVectorCreate");
    check(HYPRE_IJVectorSetObjectType(*vector, HYPRE_PARCSR), "IJVectorSetObjectType");
    check(HYPRE_IJVectorInitialize(*vector), "IJVectorInitialize");
    check(HYPRE_IJVectorAssemble(*vector), "IJVectorAssemble");
  }
  check(HYPRE_IJVectorGetObject(h.rhs, reinterpret_cast<void**>(&h.par_rhs)), "GetObject");
  check(HYPRE_IJVectorGetObject(h.solution, reinterpret_cast<void**>(&h.par_solution)),
        "GetObject");
  check(HYPRE_BoomerAMGCreate(&h.amg), "BoomerAMGCreate");
  HYPRE_BoomerAMGSetPrintLevel(h.amg, 0);
  HYPRE_BoomerAMGSetMaxIter(h.amg, 1);  // one V-cycle: a preconditioner
  HYPRE_BoomerAMGSetTol(h.amg, 0.0);
  // Measured on the 3D dam break (docs/scaling.md): PMIS coarsening with one level of aggressive
  // coarsening and strength threshold 0.5 set up 3.5x faster than HMIS at 0.25 for 2 more
  // iterations; extended+i interpolation, at most 4 entries per row.
  HYPRE_BoomerAMGSetCoarsenType(h.amg, 8);  // PMIS
  HYPRE_BoomerAMGSetAggNumLevels(h.amg, 1);
  HYPRE_BoomerAMGSetStrongThreshold(h.amg, 0.5);
  HYPRE_BoomerAMGSetInterpType(h.amg, 6);
  HYPRE_BoomerAMGSetPMaxElmts(h.amg, 4);
  HYPRE_BoomerAMGSetRelaxType(h.amg, 6);  // symmetric hybrid Gauss-Seidel: M stays symmetric
  HYPRE_BoomerAMGSetNumSweeps(h.amg, 1);
  check(HYPRE_BoomerAMGSetup(h.amg, h.parcsr, h.par_rhs, h.par_solution), "BoomerAMGSetup");
  h.rows.resize(owned);
  std::iota(h.rows.begin(), h.rows.end(), lower);
  h.zero.assign(owned, 0.0);
}

BoomerAmgPreconditioner::~BoomerAmgPreconditioner() = default;

void BoomerAmgPreconditioner::apply(std::span<const Real> r, std::span<Real> z) const {
  Handles& h = *handles_;
  const auto count = static_cast<HYPRE_Int>(owned_);
  check(HYPRE_IJVectorSetValues(h.rhs, count, h.rows.data(), r.data()), "IJVectorSetValues");
  check(HYPRE_IJVectorSetValues(h.solution, count, h.rows.data(), h.zero.data()),
        "IJVectorSetValues");
  check(HYPRE_BoomerAMGSolve(h.amg, h.parcsr, h.par_rhs, h.par_solution), "BoomerAMGSolve");
  check(HYPRE_IJVectorGetValues(h.solution, count, h.rows.data(), z.data()), "IJVectorGetValues");
}

template BoomerAmgPreconditioner::BoomerAmgPreconditioner(const Communicator&, const HaloPattern&,
                                                          const CachedPressureOperator<2, Real>&);
template BoomerAmgPreconditioner::BoomerAmgPreconditioner(const Communicator&, const HaloPattern&,
                                                          const CachedPressureOperator<3, Real>&);
template BoomerAmgPreconditioner::BoomerAmgPreconditioner(const Communicator&, const HaloPattern&,
                                                          const StrongCouplings<2, Real>&);
template BoomerAmgPreconditioner::BoomerAmgPreconditioner(const Communicator&, const HaloPattern&,
                                                          const StrongCouplings<3, Real>&);

}  // namespace mps::distributed
