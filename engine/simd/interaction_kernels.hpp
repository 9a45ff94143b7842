/// @brief The hot interaction loops of a step, each written once as a template on the batch width
/// W (simd/batch.hpp): W = 1 is the scalar path and gives exactly the sums of the plain loops
/// (same terms, same order); W > 1 keeps W partial sums, one per lane, added in a fixed order at
/// the end, so results differ from W = 1 only by rounding and never depend on the thread count.
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <type_traits>

#include "mps/types.hpp"
#include "neighbors/position_columns.hpp"
#include "simd/batch.hpp"

namespace mps::simd {

/// Width the engine's stages use: the widest native batch of Real on the compile target.
inline constexpr std::size_t engine_width = native_width<Real>;

/// Width of the number density eq. (4): in 2D only a third of the list entries lie within re,
/// and the scalar loop skips the square root and division of the others; two lanes (SSE2) then
/// lose to it (0.9x measured, docs/performance.md), four or more win.
template <int Dim>
inline constexpr std::size_t number_density_width = Dim == 2 && engine_width < 4 ? 1 : engine_width;

/// sum_k weights[k] x[columns[k]] over one compressed row of `count` entries: the off-diagonal
/// part of the Laplacian matvec of eq. (13) with cached pair weights (Weight = double or float).
template <std::size_t W, class Weight>
[[gnu::always_inline]] inline Real row_dot(const Weight* weights, const std::uint32_t* columns,
                                           std::size_t count, const Real* x) {
  std::size_t k = 0;
  Real sum = 0;
  if constexpr (W > 1) {
    Batch<Real, W> lanes = broadcast<W>(Real(0));
    for (; k + W <= count; k += W)
      lanes += load<W, Real>(weights + k) * gather<W, Real>(x, columns + k);
    sum = reduce_add(lanes);
  }
  for (; k < count; ++k)
    sum += static_cast<Real>(weights[k]) * x[columns[k]];
  return sum;
}

/// Squared distances |x_j - x_i|^2 of W neighbours j = neighbors[0..W) and their differences.
template <std::size_t W, int Dim>
Batch<Real, W> squared_distance(const PositionColumns<Dim>& x, const std::array<Real, Dim>& xi,
                                const std::uint32_t* neighbors,
                                std::array<Batch<Real, W>, Dim>& delta) {
  Batch<Real, W> r2 = broadcast<W>(Real(0));
  for (int d = 0; d < Dim; ++d) {
    delta[d] = gather<W, Real>(x[d].data(), neighbors) - broadcast<W>(xi[d]);
    r2 += delta[d] * delta[d];
  }
  return r2;
}

/// The kernel w(r) = re / r - 1 of eq. (3) for 0 < r < re, else 0, from r^2, per lane.
template <class B>
B kernel_weight_lanes(const B& r2, Real re) {
  const B zero(0);
  const auto inside = both(r2<B(re * re), r2> zero);
  return select(inside, B(re) / simd::sqrt(r2) - B(1), zero);
}

/// sum_j (phi_j - phi_i) w(|x_j - x_i|) for every component phi = u_0 .. u_{Dim-1} at once: the
/// sum of the Laplacian eq. (7) of a vector field (the viscous term of eq. (9)), one pass over
/// the neighbour list row instead of Dim.
template <std::size_t W, int Dim>
std::array<Real, Dim> vector_laplacian_sum_row(const PositionColumns<Dim>& x,
                                               const std::array<std::span<const Real>, Dim>& phi,
                                               std::size_t i,
                                               std::span<const std::uint32_t> neighbors, Real re) {
  const Vec<Dim> xi = position_of<Dim>(x, i);
  const std::uint32_t* row = neighbors.data();
  const std::size_t count = neighbors.size();
  std::size_t k = 0;
  std::array<Real, Dim> sum{};
  if constexpr (W > 1) {
    std::array<Batch<Real, W>, Dim> lanes;
    lanes.fill(broadcast<W>(Real(0)));
    std::array<Batch<Real, W>, Dim> delta;
    for (; k + W <= count; k += W) {
      const auto w = kernel_weight_lanes(squared_distance<W, Dim>(x, xi, row + k, delta), re);
      for (int d = 0; d < Dim; ++d)
        lanes[d] += (gather<W, Real>(phi[d].data(), row + k) - broadcast<W>(phi[d][i])) * w;
    }
    for (int d = 0; d < Dim; ++d)
      sum[d] = reduce_add(lanes[d]);
  }
  std::array<Real, Dim> delta;
  for (; k < count; ++k) {
    const Real w = kernel_weight_lanes(squared_distance<1, Dim>(x, xi, row + k, delta), re);
    for (int d = 0; d < Dim; ++d)
      sum[d] += (phi[d][row[k]] - phi[d][i]) * w;
  }
  return sum;
}

/// w(r) of eq. (3) for pairs with 0 < r2 < re^2 in every lane (no mask needed): for Real
/// exactly kernel_weight_squared(r2, re), as the plain loops compute it.
template <class B>
B kernel_weight_within(const B& r2, Real re) {
  if constexpr (std::is_arithmetic_v<B>)
    return kernel_weight_squared(r2, re);
  else
    return B(re) / simd::sqrt(r2) - B(1);
}

/// The sums of the pressure gradient eq. (6) with P_min subtracted over one neighbourhood, in
/// lanes of B (Real or a batch), gathered pair by pair in one pass: sum_j (phi_j - phi_min) c_ij
/// r_ij = sum_j phi_j c_ij r_ij - phi_min sum_j c_ij r_ij with c_ij = w(r_ij) / r_ij^2, phi_min
/// the smallest phi over i and the same pairs, so that no separate pass finds the minimum first
/// (the two sums lose about log10(phi / (phi - phi_min)) digits to cancellation, two in a 2D tank
/// of 100 l0 depth: the scalar two-pass gradient of tests/support/reference_operators.hpp to
/// about 1e-13). Where WithMoment, also the moment sum_j c_ij r_ij r_ij^T of the corrective
/// matrix, moment[a * Dim + b]; with B = Real its entries are add_to_moment's
/// (operators/corrective_matrix.hpp), bit for bit.
template <class B, int Dim, bool WithMoment>
struct GradientLanes {
  std::array<B, Dim> weighted, plain;
  std::array<B, Dim * Dim> moment;
  B lowest;

  explicit GradientLanes(Real phi_i) : lowest(phi_i) {
    weighted.fill(B(0));
    plain.fill(B(0));
    moment.fill(B(0));
  }
  /// Pairs with 0 < r2 < re^2 in every lane.
  void add(const B& phi_j, const B& r2, const std::array<B, Dim>& delta, Real re) {
    lowest = minimum(phi_j, lowest);
    const B scale = kernel_weight_within(r2, re) / r2;
    for (int d = 0; d < Dim; ++d) {
      weighted[d] += phi_j * scale * delta[d];
      plain[d] += scale * delta[d];
    }
    if constexpr (WithMoment) {
      for (int a = 0; a < Dim; ++a) {
        for (int b = 0; b < Dim; ++b)
          moment[a * Dim + b] += scale * delta[a] * delta[b];
      }
    }
  }
  /// d / n0 times the sum (B = Real).
  std::array<Real, Dim> gradient(Real n0) const {
    std::array<Real, Dim> out;
    for (int d = 0; d < Dim; ++d)
      out[d] = (weighted[d] - lowest * plain[d]) * (Real(Dim) / n0);
    return out;
  }
};

/// Candidates of a row that for_each_packed_pair tests and packs at a time (on the stack).
inline constexpr std::size_t pair_pack = 64;

/// Writes candidate j of particle i (at xi) into slot `slot` of a pack: its index, r_ij =
/// x_j - x_i and r^2, summed as every kernel here sums them; returns r^2.
template <int Dim>
Real pack_candidate(const PositionColumns<Dim>& x, const std::array<Real, Dim>& xi, std::uint32_t j,
                    std::size_t slot, std::uint32_t* index, Real* distance2,
                    Real (&delta)[Dim][pair_pack]) {
  Real r2 = 0;
  for (int d = 0; d < Dim; ++d) {
    const Real dx = x[d][j] - xi[d];
    delta[d][slot] = dx;
    r2 += dx * dx;
  }
  index[slot] = j;
  distance2[slot] = r2;
  return r2;
}

/// Visits the `packed` pairs of a pack (their neighbours index[k], r^2 distance2[k] and r_ij
/// delta[d][k]) W at a time (r2 and delta[d] of type Batch<Real, W>, index pointing at W
/// neighbours), the rest one at a time (Real).
template <std::size_t W, int Dim, class Visit>
void visit_pack(const std::uint32_t* index, const Real* distance2,
                const Real (&delta)[Dim][pair_pack], std::size_t packed, const Visit& visit) {
  std::size_t k = 0;
  for (; k + W <= packed; k += W) {
    std::array<Batch<Real, W>, Dim> dx;
    for (int d = 0; d < Dim; ++d)
      dx[d] = load<W, Real>(delta[d] + k);
    visit(index + k, load<W, Real>(distance2 + k), dx);
  }
  for (; k < packed; ++k) {
    std::array<Real, Dim> dx;
    for (int d = 0; d < Dim; ++d)
      dx[d] = delta[d][k];
    visit(index + k, distance2[k], dx);
  }
}

/// Visits the neighbours j in `neighbors` of particle i with 0 < r_ij < re and counts(j), in
/// row order: the candidates are tested in packs of pair_pack without a branch (each is written
/// with its r^2 and r_ij = x_j - x_i, the end advances past those that pass: in 3D about a
/// quarter of a row lies within re, and a branch mispredicts on them), then
/// visit(index, r2, delta) runs on the packed pairs W at a time (r2 and delta[d] of type
/// Batch<Real, W>, index pointing at W neighbours), the rest of each pack one at a time (Real).
/// At W = 1 every pair is visited as Real, as a plain loop over the pairs visits them.
template <std::size_t W, int Dim, class Counts, class Visit>
void for_each_packed_pair(const PositionColumns<Dim>& x, std::size_t i,
                          std::span<const std::uint32_t> neighbors, Real re, const Counts& counts,
                          const Visit& visit) {
  const Vec<Dim> xi = position_of<Dim>(x, i);
  const Real re2 = re * re;
  alignas(64) std::uint32_t index[pair_pack];
  alignas(64) Real distance2[pair_pack];
  alignas(64) Real delta[Dim][pair_pack];
  for (std::size_t start = 0; start < neighbors.size(); start += pair_pack) {
    const std::size_t end = std::min(neighbors.size(), start + pair_pack);
    std::size_t packed = 0;
    for (std::size_t k = start; k < end; ++k) {
      const std::uint32_t j = neighbors[k];
      const Real r2 = pack_candidate<Dim>(x, xi, j, packed, index, distance2, delta);
      packed += static_cast<std::size_t>((r2 < re2) & (r2 > 0) & static_cast<bool>(counts(j)));
    }
    visit_pack<W, Dim>(index, distance2, delta, packed, visit);
  }
}

/// for_each_packed_pair over the pairs of a row recorded by an earlier scan at the same
/// positions: `listed` holds the positions k in `neighbors` (ascending) of every pair with 0 <
/// r_ij < re, and the pairs with counts(j) among them are visited in the packs and batches that
/// for_each_packed_pair gives them (a pack holds the pairs of pair_pack candidates), with r^2
/// and r_ij computed as it computes them: the same visits with the same arguments, without the
/// scan of the candidates outside re (three quarters of a 3D row).
template <std::size_t W, int Dim, class Counts, class Visit>
void for_each_listed_pair(const PositionColumns<Dim>& x, std::size_t i,
                          std::span<const std::uint32_t> neighbors,
                          std::span<const std::uint16_t> listed, const Counts& counts,
                          const Visit& visit) {
  const Vec<Dim> xi = position_of<Dim>(x, i);
  alignas(64) std::uint32_t index[pair_pack];
  alignas(64) Real distance2[pair_pack];
  alignas(64) Real delta[Dim][pair_pack];
  std::size_t next = 0;
  while (next < listed.size()) {
    const std::size_t pack = listed[next] / pair_pack;
    std::size_t packed = 0;
    for (; next < listed.size() && listed[next] / pair_pack == pack; ++next) {
      const std::uint32_t j = neighbors[listed[next]];
      pack_candidate<Dim>(x, xi, j, packed, index, distance2, delta);
      packed += static_cast<std::size_t>(static_cast<bool>(counts(j)));
    }
    visit_pack<W, Dim>(index, distance2, delta, packed, visit);
  }
}

/// GradientLanes of particle i, summed to one lane, over the pairs that for_each_pair(visit)
/// hands to visit as for_each_packed_pair does (W at a time, then one at a time).
template <std::size_t W, int Dim, bool WithMoment, class ForEachPair>
GradientLanes<Real, Dim, WithMoment> gradient_sums(const Real* phi, std::size_t i, Real re,
                                                   const ForEachPair& for_each_pair) {
  GradientLanes<Batch<Real, W>, Dim, WithMoment> lanes(phi[i]);
  GradientLanes<Real, Dim, WithMoment> rest(phi[i]);
  for_each_pair([&](const std::uint32_t* j, const auto& r2, const auto& dx) {
    if constexpr (std::is_arithmetic_v<std::decay_t<decltype(r2)>>)
      rest.add(phi[*j], r2, dx, re);
    else
      lanes.add(gather<W, Real>(phi, j), r2, dx, re);
  });
  if constexpr (W > 1) {
    for (int d = 0; d < Dim; ++d) {
      rest.weighted[d] += reduce_add(lanes.weighted[d]);
      rest.plain[d] += reduce_add(lanes.plain[d]);
    }
    for (std::size_t e = 0; e < std::size_t(Dim * Dim); ++e)
      rest.moment[e] += reduce_add(lanes.moment[e]);
    rest.lowest = minimum(reduce_min(lanes.lowest), rest.lowest);
  }
  return rest;
}

/// GradientLanes of particle i, summed to one lane, over the neighbours j in `neighbors` with
/// 0 < r_ij < re and counts(j) (for_each_packed_pair). W = 1 gives the bits of the plain loop
/// (GradientLanes<Real>::add pair by pair).
template <std::size_t W, int Dim, bool WithMoment, class Counts>
GradientLanes<Real, Dim, WithMoment> gradient_sums_row(const PositionColumns<Dim>& x,
                                                       const Real* phi, std::size_t i,
                                                       std::span<const std::uint32_t> neighbors,
                                                       Real re, const Counts& counts) {
  return gradient_sums<W, Dim, WithMoment>(phi, i, re, [&](const auto& visit) {
    for_each_packed_pair<W, Dim>(x, i, neighbors, re, counts, visit);
  });
}

/// The same over the pairs an earlier scan of the row recorded at the same positions
/// (for_each_listed_pair): the same pairs in the same batches, hence the same bits.
template <std::size_t W, int Dim, bool WithMoment, class Counts>
GradientLanes<Real, Dim, WithMoment> gradient_sums_listed(const PositionColumns<Dim>& x,
                                                          const Real* phi, std::size_t i,
                                                          std::span<const std::uint32_t> neighbors,
                                                          std::span<const std::uint16_t> listed,
                                                          Real re, const Counts& counts) {
  return gradient_sums<W, Dim, WithMoment>(phi, i, re, [&](const auto& visit) {
    for_each_listed_pair<W, Dim>(x, i, neighbors, listed, counts, visit);
  });
}

/// The sum of the mixed source term's divergence model, ((u_j - u_i) . r_ij) w(r_ij) / r_ij^2
/// per pair, as the pack kernels hand the pairs over: add() takes W pairs (Batch<Real, W>) or
/// one (Real), and sum() adds the lanes to the single pairs' sum at the end.
template <std::size_t W, int Dim>
class DivergenceSums {
 public:
  DivergenceSums(const std::array<std::span<const Real>, Dim>& u, std::size_t i, Real re)
      : u_(u), ui_(position_of<Dim>(u, i)), re_(re) {}
  template <class B, class Delta>
  void add(const std::uint32_t* j, const B& r2, const Delta& dx) {
    constexpr std::size_t lanes_of = std::is_arithmetic_v<B> ? 1 : W;
    B projection(0);
    for (int d = 0; d < Dim; ++d)
      projection += (gather<lanes_of, Real>(u_[d].data(), j) - B(ui_[d])) * dx[d];
    const B term = projection / r2 * kernel_weight_within(r2, re_);
    if constexpr (std::is_arithmetic_v<B>)
      rest_ += term;
    else
      lanes_ += term;
  }
  Real sum() const {
    if constexpr (W > 1)
      return rest_ + reduce_add(lanes_);
    else
      return rest_;
  }

 private:
  const std::array<std::span<const Real>, Dim>& u_;
  std::array<Real, Dim> ui_;
  Real re_;
  Batch<Real, W> lanes_ = broadcast<W>(Real(0));
  Real rest_ = 0;
};

/// n_i of eq. (4) and the velocity divergence sum of velocity_divergence_sum_row (the two scans
/// it fuses are in tests/support/reference_operators.hpp), from one scan
/// of the row (the mixed source term needs both at r*, u*), and how many of the row's pairs
/// within re were recorded for for_each_listed_pair.
struct NumberDensityAndDivergence {
  Real number_density = 0;
  Real divergence_sum = 0;
  std::size_t listed = 0;  ///< pairs recorded, or listing_overflow
};

/// NumberDensityAndDivergence::listed where the pairs were not recorded: more than there was
/// room for, or a row too long for 16-bit positions.
inline constexpr std::size_t listing_overflow = std::size_t(-1);

/// number_density_row<WN> and velocity_divergence_sum_row<W> of particle i in one pass over the
/// candidates in `neighbors`: each pack of pair_pack candidates is tested once and packed twice,
/// every pair with 0 < r_ij < re for the number density and those of them with
/// in_divergence(j) for the divergence, and each sum then visits its pairs as its own kernel
/// would (for_each_packed_pair's packs and batches). So the divergence has the bits of
/// velocity_divergence_sum_row<W>, and at WN = 1 (2D) the number density those of
/// number_density_row<1>; at WN > 1 its lanes hold the packed pairs instead of every W-th row
/// entry (the same terms, another rounding). Without WithDivergence only n_i is summed. Where
/// `listed` is not empty, the positions k in the row of the pairs within re are written there
/// (ascending) for for_each_listed_pair, a later stage at the same positions.
template <std::size_t WN, std::size_t W, int Dim, bool WithDivergence, class InDivergence>
NumberDensityAndDivergence number_density_and_divergence_row(
    const PositionColumns<Dim>& x, const std::array<std::span<const Real>, Dim>& u, std::size_t i,
    std::span<const std::uint32_t> neighbors, Real re, const InDivergence& in_divergence,
    std::span<std::uint16_t> listed = {}) {
  const Vec<Dim> xi = position_of<Dim>(x, i);
  const Real re2 = re * re;
  alignas(64) Real density_distance2[pair_pack];
  alignas(64) std::uint16_t density_position[pair_pack];
  alignas(64) std::uint32_t index[pair_pack];
  alignas(64) Real distance2[pair_pack];
  alignas(64) Real delta[Dim][pair_pack];
  Batch<Real, WN> density_lanes = broadcast<WN>(Real(0));
  std::optional<DivergenceSums<W, Dim>> divergence;
  if constexpr (WithDivergence)
    divergence.emplace(u, i, re);
  NumberDensityAndDivergence out;
  const bool record = !listed.empty() && neighbors.size() <= 0xffff;
  if (!listed.empty() && !record)
    out.listed = listing_overflow;
  for (std::size_t start = 0; start < neighbors.size(); start += pair_pack) {
    const std::size_t end = std::min(neighbors.size(), start + pair_pack);
    std::size_t density_packed = 0, packed = 0;
    for (std::size_t k = start; k < end; ++k) {
      const std::uint32_t j = neighbors[k];
      Real r2 = 0;
      for (int d = 0; d < Dim; ++d) {
        const Real dx = x[d][j] - xi[d];
        if constexpr (WithDivergence)
          delta[d][packed] = dx;
        r2 += dx * dx;
      }
      const bool inside = (r2 < re2) & (r2 > 0);
      density_distance2[density_packed] = r2;
      density_position[density_packed] = static_cast<std::uint16_t>(k);
      density_packed += static_cast<std::size_t>(inside);
      if constexpr (WithDivergence) {
        index[packed] = j;
        distance2[packed] = r2;
        packed += static_cast<std::size_t>(inside & static_cast<bool>(in_divergence(j)));
      }
    }
    if (record && out.listed != listing_overflow) {
      if (out.listed + density_packed > listed.size()) {
        out.listed = listing_overflow;
      } else {
        std::copy_n(density_position, density_packed, listed.begin() + out.listed);
        out.listed += density_packed;
      }
    }
    // Eq. (4): w(r) of the pairs within re.
    std::size_t k = 0;
    if constexpr (WN > 1) {
      for (; k + WN <= density_packed; k += WN)
        density_lanes += kernel_weight_within(load<WN, Real>(density_distance2 + k), re);
    }
    for (; k < density_packed; ++k)
      out.number_density += kernel_weight_within(density_distance2[k], re);
    if constexpr (WithDivergence) {
      // As velocity_divergence_sum_row visits its pairs.
      visit_pack<W, Dim>(
          index, distance2, delta, packed,
          [&](const auto* j, const auto& r2, const auto& dx) { divergence->add(j, r2, dx); });
    }
  }
  if constexpr (WN > 1)
    out.number_density += reduce_add(density_lanes);
  if constexpr (WithDivergence)
    out.divergence_sum = divergence->sum();
  return out;
}

}  // namespace mps::simd
