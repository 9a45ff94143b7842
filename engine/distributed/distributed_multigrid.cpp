/// @brief The coarse levels of DistributedMultigridPreconditioner: their numbering across the
/// ranks, the coarsening, the cycle with its refreshes, and the gathered coarsest solve.
#include "distributed/distributed_multigrid.hpp"

#include <algorithm>
#include <cstring>
#include <limits>
#include <stdexcept>

namespace mps::distributed {
namespace {

constexpr std::uint64_t no_global = std::numeric_limits<std::uint64_t>::max();

std::vector<std::byte> to_bytes(std::span<const std::uint64_t> values) {
  std::vector<std::byte> bytes(values.size_bytes());
  if (!values.empty())
    std::memcpy(bytes.data(), values.data(), values.size_bytes());
  return bytes;
}

std::vector<std::uint64_t> from_bytes(const std::vector<std::byte>& bytes) {
  std::vector<std::uint64_t> values(bytes.size() / sizeof(std::uint64_t));
  if (!values.empty())
    std::memcpy(values.data(), bytes.data(), bytes.size());
  return values;
}

/// The scratch of a level: b and r over its own rows, x (and a W-cycle's first iterate) over
/// its own rows and ghost copies.
void prepare(DistributedLevel& level, const AggregationMultigridOptions& options) {
  multigrid_detail::prepare_level(level.rows, options);
  level.rows.x.assign(level.local_size(), 0);
  if (options.cycles_per_level > 1)
    level.rows.first.assign(level.local_size(), 0);
}

}  // namespace

void number_coarse_level(const Communicator& comm, const HaloPattern& fine_pattern,
                         std::size_t fine_own, std::size_t fine_local, std::size_t own_count,
                         multigrid_detail::Level& fine, DistributedLevel& coarse) {
  const std::vector<std::uint64_t> counts = comm.all_gather(std::uint64_t{own_count});
  const auto ranks = static_cast<std::size_t>(comm.size());
  std::vector<std::uint64_t> offsets(ranks + 1, 0);
  for (std::size_t r = 0; r < ranks; ++r)
    offsets[r + 1] = offsets[r] + counts[r];
  const auto me = static_cast<std::size_t>(comm.rank());
  coarse.first_global = offsets[me];
  coarse.global_size = offsets[ranks];

  // Every fine node's coarse number: the own ones from the aggregation, the ghosts' from their
  // owners.
  std::vector<std::uint64_t> global(fine_local, no_global);
  for (std::size_t i = 0; i < fine_own; ++i) {
    if (fine.aggregate[i] != multigrid_detail::no_aggregate)
      global[i] = coarse.first_global + fine.aggregate[i];
  }
  HaloExchange exchange;
  exchange.refresh(comm, fine_pattern, std::span<std::uint64_t>(global));
  std::vector<std::uint64_t>& ghosts = coarse.ghost_global;
  ghosts.clear();
  for (std::size_t i = fine_own; i < fine_local; ++i) {
    if (global[i] != no_global)
      ghosts.push_back(global[i]);
  }
  std::sort(ghosts.begin(), ghosts.end());
  ghosts.erase(std::unique(ghosts.begin(), ghosts.end()), ghosts.end());
  fine.aggregate.resize(fine_local, multigrid_detail::no_aggregate);
  for (std::size_t i = fine_own; i < fine_local; ++i) {
    if (global[i] == no_global)
      continue;
    const auto at = std::lower_bound(ghosts.begin(), ghosts.end(), global[i]) - ghosts.begin();
    fine.aggregate[i] = static_cast<std::uint32_t>(own_count + static_cast<std::size_t>(at));
  }

  // The pattern: each owner learns which of its coarse nodes this rank copies (ascending).
  const auto owner_of = [&](std::uint64_t g) {
    return static_cast<std::size_t>(std::upper_bound(offsets.begin(), offsets.end(), g) -
                                    offsets.begin() - 1);
  };
  std::vector<std::vector<std::uint64_t>> wanted(ranks);
  std::vector<std::vector<std::uint32_t>> receive(ranks);
  for (std::size_t k = 0; k < ghosts.size(); ++k) {
    const std::size_t owner = owner_of(ghosts[k]);
    if (owner == me)
      throw std::logic_error("number_coarse_level: a ghost's aggregate is this rank's own");
    wanted[owner].push_back(ghosts[k]);
    receive[owner].push_back(static_cast<std::uint32_t>(own_count + k));
  }
  std::vector<std::vector<std::byte>> requests(ranks);
  for (std::size_t r = 0; r < ranks; ++r)
    requests[r] = to_bytes(wanted[r]);
  const std::vector<std::vector<std::byte>> asked = comm.all_to_all(requests);
  HaloPattern& pattern = coarse.pattern;
  pattern = HaloPattern{};
  pattern.owned = own_count;
  for (std::size_t r = 0; r < ranks; ++r) {
    std::vector<std::uint32_t> send;
    for (const std::uint64_t g : from_bytes(asked[r])) {
      if (g < coarse.first_global || g >= coarse.first_global + own_count)
        throw std::logic_error("number_coarse_level: rank " + std::to_string(r) +
                               " asked for coarse node " + std::to_string(g) + ", not this rank's");
      send.push_back(static_cast<std::uint32_t>(g - coarse.first_global));
    }
    if (send.empty() && receive[r].empty())
      continue;
    pattern.peers.push_back(static_cast<int>(r));
    pattern.send.push_back(std::move(send));
    pattern.receive.push_back(std::move(receive[r]));
  }
}

DistributedCoarseLevels::DistributedCoarseLevels(const Communicator& comm, DistributedLevel first,
                                                 const AggregationMultigridOptions& options)
    : comm_(comm),
      shape_{options.smoothing_steps, options.correction_scale, options.cycles_per_level} {
  levels_.push_back(std::move(first));
  prepare(levels_.back(), options);
  // The fine level counts among options.max_levels.
  while (levels_.back().global_size > options.coarsest_nodes &&
         static_cast<int>(levels_.size()) + 1 < options.max_levels) {
    DistributedLevel& fine = levels_.back();
    multigrid_detail::Level& rows = fine.rows;
    const auto row = [&](std::size_t i) {
      const std::size_t begin = rows.offsets[i], end = rows.offsets[i + 1];
      return std::pair{std::span<const std::uint32_t>(rows.columns.data() + begin, end - begin),
                       std::span<const Real>(rows.weights.data() + begin, end - begin)};
    };
    const std::size_t own = rows.size();
    const std::size_t count = multigrid_detail::aggregate_nodes(
        own, row, [](std::size_t) { return true; }, options.aggregate_size, rows);
    if (comm.sum(std::uint64_t{count}) * 10 > fine.global_size * 9)
      break;  // hardly coarser: gather and factorise this level
    DistributedLevel coarse;
    number_coarse_level(comm, fine.pattern, own, fine.local_size(), count, rows, coarse);
    multigrid_detail::galerkin_product(
        row, [&](std::size_t i) { return rows.diagonal[i]; }, rows, count,
        count + coarse.ghost_global.size(), coarse.rows);
    prepare(coarse, options);
    levels_.push_back(std::move(coarse));
  }
  levels_.back().rows.aggregate.clear();

  // The coarsest level, whole, on every rank: its rows in global order (rank by rank).
  const DistributedLevel& last = levels_.back();
  const multigrid_detail::Level& rows = last.rows;
  const std::size_t own = rows.size();
  std::vector<std::uint64_t> lengths(own), columns;
  std::vector<double> weights, diagonal(own);
  for (std::size_t i = 0; i < own; ++i) {
    lengths[i] = rows.offsets[i + 1] - rows.offsets[i];
    diagonal[i] = rows.diagonal[i];
    for (std::size_t k = rows.offsets[i]; k < rows.offsets[i + 1]; ++k) {
      const std::uint32_t j = rows.columns[k];
      columns.push_back(j < own ? last.first_global + j : last.ghost_global[j - own]);
      weights.push_back(rows.weights[k]);
    }
  }
  const std::vector<std::uint64_t> all_lengths = comm.all_gather_varying(lengths);
  const std::vector<std::uint64_t> all_columns = comm.all_gather_varying(columns);
  const std::vector<double> all_weights = comm.all_gather_varying(std::span<const double>(weights));
  gathered_.diagonal = comm.all_gather_varying(std::span<const double>(diagonal));
  const std::size_t n = gathered_.diagonal.size();
  gathered_.offsets.assign(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i)
    gathered_.offsets[i + 1] = gathered_.offsets[i] + all_lengths[i];
  gathered_.columns.assign(all_columns.begin(), all_columns.end());
  gathered_.weights.assign(all_weights.begin(), all_weights.end());
  gathered_.b.assign(n, 0);
  gathered_.x.assign(n, 0);
  coarsest_.factorize(gathered_);
}

void DistributedCoarseLevels::solve() const {
  coarse_solve(0);
}

DistributedSolveCounts DistributedCoarseLevels::counts() const {
  DistributedSolveCounts counts;
  counts.halo_refreshes = refreshes_;
  counts.reductions = gathers_;
  counts.halo_bytes = exchange_.bytes_sent();
  return counts;
}

void DistributedCoarseLevels::refresh(std::size_t at) const {
  ++refreshes_;
  exchange_.refresh(comm_, levels_[at].pattern, std::span<Real>(levels_[at].rows.x));
}

void DistributedCoarseLevels::solve_coarsest() const {
  const DistributedLevel& last = levels_.back();
  const std::size_t own = last.rows.size();
  ++gathers_;
  const std::vector<double> b =
      comm_.all_gather_varying(std::span<const double>(last.rows.b.data(), own));
  std::copy(b.begin(), b.end(), gathered_.b.begin());
  coarsest_.solve(gathered_);
  const auto first = static_cast<std::ptrdiff_t>(last.first_global);
  std::copy(gathered_.x.begin() + first,
            gathered_.x.begin() + first + static_cast<std::ptrdiff_t>(own), last.rows.x.begin());
}

void DistributedCoarseLevels::cycle(std::size_t at) const {
  const multigrid_detail::Level& level = levels_[at].rows;
  const multigrid_detail::Level& coarse = levels_[at + 1].rows;
  const std::size_t own = level.size();
  parallel::TbbLoops loops;
  loops.for_each_index(
      own, [&](std::size_t i) { level.x[i] = level.damped_inverse_diagonal[i] * level.b[i]; });
  for (int s = 1; s < shape_.smoothing_steps; ++s) {
    refresh(at);
    multigrid_detail::sweep(level, loops);
  }
  refresh(at);
  multigrid_detail::residual(level, loops);
  multigrid_detail::restrict_to_coarse(level, level.r, coarse.b, loops);
  coarse_solve(at + 1);
  multigrid_detail::prolong_and_add(level, shape_.correction_scale, coarse.x,
                                    std::span<Real>(level.x.data(), own), loops);
  for (int s = 0; s < shape_.smoothing_steps; ++s) {
    refresh(at);
    multigrid_detail::sweep(level, loops);
  }
}

void DistributedCoarseLevels::coarse_solve(std::size_t at) const {
  if (at + 1 == levels_.size()) {
    solve_coarsest();
    return;
  }
  cycle(at);
  const multigrid_detail::Level& level = levels_[at].rows;
  for (int again = 1; again < shape_.cycles_per_level; ++again) {
    // x = x_first + cycle(b - A x_first), as one process's W-cycle.
    refresh(at);
    parallel::TbbLoops loops;
    multigrid_detail::residual(level, loops);
    level.first.swap(level.x);
    level.b.swap(level.r);
    cycle(at);
    for (std::size_t i = 0; i < level.size(); ++i)
      level.x[i] += level.first[i];
  }
}

}  // namespace mps::distributed
