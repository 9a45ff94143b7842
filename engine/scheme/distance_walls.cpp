/// @brief The distance-field wall model: the wall region of the tank and the obstacles as sums
/// and differences of the wall weight table's plane, edge and corner terms.
#include "scheme/distance_walls.hpp"

#include <array>
#include <cmath>

#include "geometry/vector3.hpp"
#include "parallel/parallel.hpp"
#include "scheme/stage_helpers.hpp"

namespace mps {
namespace {

/// One choice along an axis of the wall region's product form: the whole axis (free) or the
/// points at sign * offset >= distance, with its coefficient.
struct AxisFactor {
  bool free = true;
  Real sign = 1;
  Real distance = 0;
  Real coefficient = 1;
};

/// Up to three choices per axis (free, the face above, the face below).
struct AxisChoices {
  std::array<AxisFactor, 3> factor;
  int count = 0;
  void add(const AxisFactor& f) { factor[static_cast<std::size_t>(count++)] = f; }
};

/// Adds region_coefficient times the sums of every product of one choice per axis that
/// constrains at least one axis: the expansion of prod_a (sum of the axis's choices).
template <int Dim>
void add_products(const std::array<AxisChoices, Dim>& choices, Real region_coefficient,
                  const WallWeightTable<Dim>& table, WallSums<Dim>& sums) {
  for (int a = 0; a < Dim; ++a) {
    if (choices[a].count == 0)
      return;
  }
  std::array<int, Dim> pick{};
  while (true) {
    Real coefficient = region_coefficient;
    std::array<Real, Dim> distance{};
    std::array<int, Dim> axis{};
    std::array<Real, Dim> sign{};
    int constrained = 0;
    for (int a = 0; a < Dim; ++a) {
      const AxisFactor& f = choices[a].factor[static_cast<std::size_t>(pick[a])];
      coefficient *= f.coefficient;
      if (!f.free) {
        distance[constrained] = f.distance;
        axis[constrained] = a;
        sign[constrained] = f.sign;
        ++constrained;
      }
    }
    if (constrained > 0) {
      int local = constrained;
      for (int a = 0; a < Dim; ++a) {
        const AxisFactor& f = choices[a].factor[static_cast<std::size_t>(pick[a])];
        if (f.free) {
          axis[local] = a;
          sign[local] = 1;
          ++local;
        }
      }
      sums.add_mapped(table.lookup(constrained, distance), coefficient, axis, sign);
    }
    int a = 0;
    for (; a < Dim; ++a) {
      if (++pick[a] < choices[a].count)
        break;
      pick[a] = 0;
    }
    if (a == Dim)
      return;
  }
}

}  // namespace

template <int Dim>
DistanceWalls<Dim>::DistanceWalls(const Scene<Dim>& scene, const Options& options,
                                  Real re_number_density, Real re_laplacian, Real lambda,
                                  Real n0_laplacian)
    : tank_(scene.tank), obstacles_(scene.obstacles), half_spacing_(Real(0.5) * scene.l0) {
  if (options.scheme.wall_model != WallModel::distance_field)
    return;
  for (const SolidMesh& solid : scene.meshes)
    meshes_.emplace_back(solid.mesh);
  for (const SolidProfile& solid : scene.solids)
    solids_.emplace_back(solid);
  WallSumRadii radii;
  radii.l0 = scene.l0;
  radii.re_number_density = re_number_density;
  radii.re_laplacian = re_laplacian;
  radii.pressure_weight =
      LaplacianPairWeight{options.scheme.laplacian, Dim, re_laplacian, lambda, n0_laplacian};
  table_.emplace(radii);
}

template <int Dim>
bool DistanceWalls<Dim>::near(const Vec<Dim>& p) const {
  const Real reach = table_->radii().reach() - half_spacing_;
  for (int a = 0; a < Dim; ++a) {
    if (p[a] - tank_.lo[a] < reach || (a != Dim - 1 && tank_.hi[a] - p[a] < reach))
      return true;
  }
  for (const Box<Dim>& box : obstacles_) {
    bool inside = true;
    for (int a = 0; a < Dim && inside; ++a)
      inside = p[a] > box.lo[a] - reach && p[a] < box.hi[a] + reach;
    if (inside)
      return true;
  }
  for (const BoundedProfile& solid : solids_) {
    if (solid.near(profile_of<Dim>(p), reach))
      return true;
  }
  if constexpr (Dim == 3) {
    for (const MeshDistance& mesh : meshes_) {
      if (within_bounds(mesh, p, reach))
        return true;
    }
  }
  return false;
}

template <int Dim>
WallSums<Dim> DistanceWalls<Dim>::sums_at(const Vec<Dim>& p) const {
  const WallWeightTable<Dim>& table = *table_;
  const Real reach = table.radii().reach();
  const Real h = half_spacing_;
  WallSums<Dim> sums;
  // The tank: everything outside its interior box (its top open), = the whole lattice minus
  // prod_a (free - above_a - below_a); the whole lattice cancels the product's all-free term.
  {
    std::array<AxisChoices, Dim> choices;
    for (int a = 0; a < Dim; ++a) {
      choices[a].add({});
      const Real above = tank_.hi[a] - p[a] + h, below = p[a] - tank_.lo[a] + h;
      if (a != Dim - 1 && above < reach)
        choices[a].add({false, 1, above, -1});
      if (below < reach)
        choices[a].add({false, -1, below, -1});
    }
    add_products<Dim>(choices, -1, table, sums);
  }
  // Each obstacle: its interior box, prod_a (the points inside along a), with the near face's
  // half-space minus the far face's along an axis that p is outside of.
  for (const Box<Dim>& box : obstacles_) {
    std::array<AxisChoices, Dim> choices;
    bool in_reach = true;
    for (int a = 0; a < Dim && in_reach; ++a) {
      const Real to_lo = box.lo[a] - p[a] + h, to_hi = box.hi[a] - p[a] + h;
      const Real from_hi = p[a] - box.hi[a] + h, from_lo = p[a] - box.lo[a] + h;
      if (p[a] < box.lo[a]) {
        in_reach = to_lo < reach;
        choices[a].add({false, 1, to_lo, 1});
        if (to_hi < reach)
          choices[a].add({false, 1, to_hi, -1});
      } else if (p[a] > box.hi[a]) {
        in_reach = from_hi < reach;
        choices[a].add({false, -1, from_hi, 1});
        if (from_lo < reach)
          choices[a].add({false, -1, from_lo, -1});
      } else {
        choices[a].add({});
        if (to_hi < reach)
          choices[a].add({false, 1, to_hi, -1});
        if (from_lo < reach)
          choices[a].add({false, -1, from_lo, -1});
      }
    }
    if (in_reach)
      add_products<Dim>(choices, 1, table, sums);
  }
  // Each solid profile: the half-plane (in 3D the half-space, the profile extruded across axis 1)
  // behind the line through its nearest boundary point; local axis 0 points into the solid.
  for (const BoundedProfile& solid : solids_) {
    const ProfilePoint q = profile_of<Dim>(p);
    if (!solid.near(q, reach))
      continue;
    const ProfileClosest surface = closest_on_profile(solid.vertices, q[0], q[1]);
    const Real distance = surface.distance + h;
    if (distance >= reach)
      continue;
    std::array<Vec<Dim>, Dim> frame{};
    frame[0] = from_profile<Dim>({-surface.normal[0], -surface.normal[1]});
    if constexpr (Dim == 2) {
      frame[1] = {-frame[0][1], frame[0][0]};
      sums.add_rotated(table.lookup(1, {distance, 0}), frame);
    } else {
      frame[1] = {0, 1, 0};  // the extrusion axis
      frame[2] = geometry::cross(frame[0], frame[1]);
      sums.add_rotated(table.lookup(1, {distance, 0, 0}), frame);
    }
  }
  // Each mesh: the half-space behind the tangent plane at its nearest surface point, the wall
  // layer half a spacing behind it; local axis 0 points into the solid (-n).
  if constexpr (Dim == 3) {
    for (const MeshDistance& mesh : meshes_) {
      if (!within_bounds(mesh, p, reach))
        continue;
      const MeshDistance::Closest surface = mesh.closest(p);
      const Real distance = surface.distance + h;
      if (distance >= reach)
        continue;
      std::array<Vec<3>, 3> frame;
      for (int d = 0; d < 3; ++d)
        frame[0][d] = -surface.normal[d];
      // Two tangents: any pair completes the frame (the plane's sums are symmetric about n).
      Vec<3> a{1, 0, 0};
      if (std::abs(frame[0][0]) > Real(0.9))
        a = {0, 1, 0};
      const Real along = a[0] * frame[0][0] + a[1] * frame[0][1] + a[2] * frame[0][2];
      Real length = 0;
      for (int d = 0; d < 3; ++d) {
        frame[1][d] = a[d] - along * frame[0][d];
        length += frame[1][d] * frame[1][d];
      }
      for (int d = 0; d < 3; ++d)
        frame[1][d] /= std::sqrt(length);
      frame[2] = geometry::cross(frame[0], frame[1]);
      sums.add_rotated(table.lookup(1, {distance, 0, 0}), frame);
    }
  }
  return sums;
}

template <int Dim>
void DistanceWalls<Dim>::evaluate(const ParticleStore<Dim>& particles) {
  const std::size_t n = particles.size();
  const auto kind = particles.kind();
  const auto x = particles.positions();
  const auto position = [&](std::size_t i) {
    Vec<Dim> p;
    for (int d = 0; d < Dim; ++d)
      p[d] = x[d][i];
    return p;
  };
  slot_.assign(n, no_slot);
  parallel::for_each_index(n, [&](std::size_t i) {
    if (is_fluid(kind[i]) && near(position(i)))
      slot_[i] = 0;
  });
  std::uint32_t next = 0;
  for (auto& slot : slot_) {
    if (slot != no_slot)
      slot = next++;
  }
  sums_.resize(next);
  parallel::for_each_index(n, [&](std::size_t i) {
    if (slot_[i] != no_slot)
      sums_[slot_[i]] = sums_at(position(i));
  });
}

template class DistanceWalls<2>;
template class DistanceWalls<3>;

}  // namespace mps
