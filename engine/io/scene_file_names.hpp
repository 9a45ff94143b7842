/// @brief Names of the enumerations in scene files, shared by the reader and the writer.
#pragma once

#include <array>
#include <optional>
#include <string_view>
#include <utility>

#include "mps/options.hpp"
#include "mps/scene.hpp"
#include "mps/scene_file.hpp"

namespace mps::scene_file {

template <class Enum, std::size_t N>
using NameTable = std::array<std::pair<std::string_view, Enum>, N>;

inline constexpr NameTable<PreconditionerKind, 7> preconditioner_names{{
    {"automatic", PreconditionerKind::automatic},
    {"jacobi", PreconditionerKind::jacobi},
    {"incomplete_cholesky", PreconditionerKind::incomplete_cholesky},
    {"eigen_incomplete_cholesky", PreconditionerKind::eigen_incomplete_cholesky},
    {"multicolor_ssor", PreconditionerKind::multicolor_ssor},
    {"chebyshev", PreconditionerKind::chebyshev},
    {"aggregation_multigrid", PreconditionerKind::aggregation_multigrid},
}};

inline constexpr NameTable<MultigridCycle, 3> multigrid_cycle_names{{
    {"v_cycle", MultigridCycle::v_cycle},
    {"w_cycle", MultigridCycle::w_cycle},
    {"automatic", MultigridCycle::automatic},
}};

inline constexpr NameTable<Precision, 2> precision_names{{
    {"double", Precision::double_precision},
    {"single", Precision::single_precision},
}};

inline constexpr NameTable<SourceTerm, 3> source_names{{
    {"number_density", SourceTerm::number_density},
    {"mixed", SourceTerm::mixed},
    {"higher_order", SourceTerm::higher_order},
}};

inline constexpr NameTable<LaplacianModel, 2> laplacian_names{{
    {"standard", LaplacianModel::standard},
    {"higher_order", LaplacianModel::higher_order},
}};

inline constexpr NameTable<GradientModel, 2> gradient_names{{
    {"minimum_pressure", GradientModel::minimum_pressure},
    {"cmps", GradientModel::cmps},
}};

inline constexpr NameTable<SurfaceDetection, 3> surface_names{{
    {"number_density", SurfaceDetection::number_density},
    {"neighbor_count", SurfaceDetection::neighbor_count},
    {"distribution", SurfaceDetection::distribution},
}};

inline constexpr NameTable<GuardPolicy, 2> guard_policy_names{{
    {"retry_half_dt", GuardPolicy::retry_half_dt},
    {"stop", GuardPolicy::stop},
}};

inline constexpr NameTable<PistonWave::Theory, 2> wave_theory_names{{
    {"cnoidal", PistonWave::Theory::cnoidal},
    {"solitary", PistonWave::Theory::solitary},
}};

/// The `type` of a [[probes]] entry.
inline constexpr std::string_view water_level_type = "water_level";
inline constexpr std::string_view pressure_type = "pressure";
inline constexpr std::string_view wall_force_type = "wall_force";

inline constexpr NameTable<FrontProbe::Quantity, 2> front_probe_types{{
    {"surge_front", FrontProbe::Quantity::surge_front},
    {"column_height", FrontProbe::Quantity::column_height},
}};

inline constexpr NameTable<FluidProbe::Quantity, 2> fluid_probe_types{{
    {"energies", FluidProbe::Quantity::energies},
    {"volume_drift", FluidProbe::Quantity::volume_drift},
}};

/// The enumerator named `name` in `table`, if any.
template <class Enum, std::size_t N>
constexpr std::optional<Enum> value_of(const NameTable<Enum, N>& table, std::string_view name) {
  for (const auto& [candidate, value] : table) {
    if (candidate == name)
      return value;
  }
  return std::nullopt;
}

/// The name of `value` in `table` (every enumerator is listed, so one always matches).
template <class Enum, std::size_t N>
constexpr std::string_view name_of(const NameTable<Enum, N>& table, Enum value) {
  for (const auto& [name, entry] : table) {
    if (entry == value)
      return name;
  }
  return table[0].first;
}

}  // namespace mps::scene_file
