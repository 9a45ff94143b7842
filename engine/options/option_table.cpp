/// @brief The option table: one declaration per member of mps::Options, and what is derived from
/// it (parsing, formatting, range checks, presets, the Markdown reference).
#include "mps/option_table.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <type_traits>
#include <utility>

#include "mps/error.hpp"

namespace mps {
namespace {

// A member added to one of these structs must be declared in the table below.
static_assert(sizeof(Options) == 280, "Options changed: declare the new member in option_table");
static_assert(sizeof(SolverOptions) == 48, "SolverOptions changed: declare it in option_table");
static_assert(sizeof(TimeStepOptions) == 24, "TimeStepOptions changed: declare it in option_table");
static_assert(sizeof(SchemeOptions) == 80, "SchemeOptions changed: declare it in option_table");
static_assert(sizeof(GuardOptions) == 24, "GuardOptions changed: declare it in option_table");
static_assert(sizeof(DistributedOptions) == 16,
              "DistributedOptions changed: declare it in option_table");

constexpr double inf = std::numeric_limits<double>::infinity();

// Names of each enumeration, in enumerator order (a value's index is its enumerator).
constexpr std::array<std::string_view, 4> preconditioner_names{
    "automatic", "jacobi", "incomplete_cholesky", "aggregation_multigrid"};
constexpr std::array<std::string_view, 3> multigrid_cycle_names{"v_cycle", "w_cycle", "automatic"};
constexpr std::array<std::string_view, 2> precision_names{"double", "single"};
constexpr std::array<std::string_view, 3> source_names{"number_density", "mixed", "higher_order"};
constexpr std::array<std::string_view, 2> laplacian_names{"standard", "higher_order"};
constexpr std::array<std::string_view, 2> gradient_names{"minimum_pressure", "cmps"};
constexpr std::array<std::string_view, 2> wall_model_names{"particles", "distance_field"};
constexpr std::array<std::string_view, 3> surface_names{"number_density", "neighbor_count",
                                                        "distribution"};
constexpr std::array<std::string_view, 2> guard_policy_names{"retry_half_dt", "stop"};
constexpr std::array<std::string_view, 2> preset_names{"default", "koshizuka_oka_1996"};
constexpr std::array<std::string_view, 4> distributed_preconditioner_names{
    "automatic", "rank_blocks", "boomeramg", "multigrid"};
constexpr std::array<std::string_view, 5> distributed_decomposition_names{
    "automatic", "morton", "x_slabs", "y_slabs", "z_slabs"};

/// The member reached from Options through `Members` (a fold of .*: o.solver.tolerance).
template <auto... Members>
using MemberType = std::remove_cvref_t<decltype((std::declval<Options&>().*....*Members))>;

template <auto... Members>
OptionValue get_member(const Options& options) {
  const auto& value = (options.*....*Members);
  using T = MemberType<Members...>;
  if constexpr (std::is_same_v<T, bool>)
    return value;
  else if constexpr (std::is_floating_point_v<T>)
    return static_cast<double>(value);
  else
    return static_cast<std::int64_t>(value);  // integers and enumerators
}

template <auto... Members>
void put_member(Options& options, const OptionValue& value) {
  auto& target = (options.*....*Members);
  using T = MemberType<Members...>;
  if constexpr (std::is_same_v<T, bool>)
    target = std::get<bool>(value);
  else if constexpr (std::is_floating_point_v<T>)
    target = static_cast<T>(std::get<double>(value));
  else
    target = static_cast<T>(std::get<std::int64_t>(value));
}

/// What a declaration adds to the key, unit, range and doc.
struct Extra {
  std::span<const std::string_view> choices{};
  std::string_view flag{};
  bool fingerprinted = true;
};

template <auto... Members>
OptionDeclaration declare(std::string_view key, std::string_view unit, OptionRange range,
                          std::string_view doc, Extra extra = {}) {
  using T = MemberType<Members...>;
  OptionType type = OptionType::integer;
  OptionRange storable;
  if constexpr (std::is_integral_v<T> && !std::is_same_v<T, bool>) {
    storable = {static_cast<double>(std::numeric_limits<T>::min()),
                static_cast<double>(std::numeric_limits<T>::max())};
  }
  if constexpr (std::is_same_v<T, bool>)
    type = OptionType::boolean;
  else if constexpr (std::is_floating_point_v<T>)
    type = OptionType::real;
  else if constexpr (std::is_enum_v<T>)
    type = OptionType::choice;
  return OptionDeclaration{key,
                           type,
                           unit,
                           doc,
                           range,
                           storable,
                           extra.choices,
                           extra.flag,
                           extra.fingerprinted,
                           &get_member<Members...>,
                           &put_member<Members...>};
}

constexpr OptionRange any{};
constexpr OptionRange positive{0, inf, true, false};
constexpr OptionRange non_negative{0, inf, false, false};
constexpr OptionRange unit_open{0, 1, true, true};
constexpr OptionRange unit_closed{0, 1, false, false};
constexpr OptionRange above_one{1, inf, true, false};
constexpr OptionRange automatic_or_above_one{1, inf, true, false, true};

using O = Options;
using So = SolverOptions;
using T = TimeStepOptions;
using S = SchemeOptions;
using G = GuardOptions;
using D = DistributedOptions;

const std::array<OptionDeclaration, 44>& table() {
  static const std::array<OptionDeclaration, 44> declarations{
      declare<&O::re_number_density>("re_number_density", "l0", above_one,
                                     "effective radius of number density eq. (4) and gradient "
                                     "eq. (6)"),
      declare<&O::re_laplacian>("re_laplacian", "l0", automatic_or_above_one,
                                "effective radius of the Laplacian eq. (7) (0: automatic, 3.1 in "
                                "2D, 2.4 in 3D)"),
      declare<&O::beta>("beta", "", unit_open, "free surface where n* < beta n0 (seed section 4)"),
      declare<&O::relaxation>("relaxation", "", {0, 1, true, false},
                              "relaxation factor gamma of the number-density source term eq. (13) "
                              "(not used by the mixed source's divergence part)"),
      declare<&O::compressibility>("compressibility", "1/Pa", non_negative,
                                   "artificial compressibility alpha on the diagonal, alpha rho / "
                                   "dt^2"),
      declare<&O::clamp_negative_pressure>("clamp_negative_pressure", "", any,
                                           "negative pressures from the solve are set to zero"),
      declare<&O::collision_distance>("collision_distance", "l0", {0, 1, false, true},
                                      "fluid pairs closer than this undergo the collision step"),
      declare<&O::restitution>("restitution", "", {0, 1, false, false},
                               "coefficient of restitution of the collision step"),
      declare<&O::neighbor_skin>("neighbor_skin", "l0", non_negative,
                                 "Verlet skin: lists are rebuilt once a particle moved half of it",
                                 {.flag = "neighbor-skin"}),
      declare<&O::resort_interval>("resort_interval", "", non_negative,
                                   "re-sort storage into Morton order every this many list "
                                   "builds (0: never)",
                                   {.flag = "resort-interval"}),
      declare<&O::threads>("threads", "", non_negative,
                           "worker threads (0: all available); results do not depend on it",
                           {.flag = "threads", .fingerprinted = false}),
      declare<&O::memory_budget_bytes>("memory_budget_bytes", "B", positive,
                                       "largest estimated particle memory a scene may need",
                                       {.fingerprinted = false}),

      declare<&O::solver, &So::preconditioner>(
          "solver.preconditioner", "", any,
          "preconditioner of the pressure PCG (automatic: aggregation multigrid)",
          {.choices = preconditioner_names, .flag = "preconditioner"}),
      declare<&O::solver, &So::tolerance>(
          "solver.tolerance", "", unit_open,
          "relative residual norm(b - A x) / norm(b) at which CG stops"),
      declare<&O::solver, &So::max_iterations>(
          "solver.max_iterations", "", {1, inf, false, false},
          "iteration cap; a solve that reaches it reports converged = false"),
      declare<&O::solver, &So::warm_start>("solver.warm_start", "", any,
                                           "start CG from the previous step's pressure"),
      declare<&O::solver, &So::cache_weights>(
          "solver.cache_weights", "", any,
          "gather the Laplacian weights once per solve (false: recompute them in every product, "
          "with Jacobi; 2.4-3x less memory)"),
      declare<&O::solver, &So::preconditioner_precision>(
          "solver.preconditioner_precision", "", any,
          "precision of the stored IC(0) factor (incomplete_cholesky only)",
          {.choices = precision_names}),
      declare<&O::solver, &So::operator_precision>(
          "solver.operator_precision", "", any,
          "precision of the cached operator's pair weights (cache_weights only)",
          {.choices = precision_names}),
      declare<&O::solver, &So::preconditioner_blocks>(
          "solver.preconditioner_blocks", "", {0, 4096, false, false},
          "blocks of the parallel IC(0) ordering (0: automatic)"),
      declare<&O::solver, &So::multigrid_cycle>(
          "solver.multigrid_cycle", "", any,
          "multigrid cycle (automatic: V below 131,072 unknowns, W from there)",
          {.choices = multigrid_cycle_names}),
      declare<&O::solver, &So::multigrid_smoothing_radius>(
          "solver.multigrid_smoothing_radius", "l0", non_negative,
          "radius of the pairs the multigrid smooths on: 0 (all) or in [1.5, re_laplacian]"),

      declare<&O::time_step, &T::dt_max>("time_step.dt_max", "s", positive,
                                         "largest time step (the fixed step when cfl = 0)",
                                         {.flag = "dt-max"}),
      declare<&O::time_step, &T::cfl>("time_step.cfl", "", {0, 1, false, false},
                                      "Courant number C in u_max dt / l0 <= C (0: fixed dt)",
                                      {.flag = "cfl"}),
      declare<&O::time_step, &T::viscous_number>("time_step.viscous_number", "", positive,
                                                 "viscous bound dt <= this l0^2 / nu"),

      declare<&O::scheme, &S::source>("scheme.source", "", any,
                                      "source term of the pressure Poisson equation (13)",
                                      {.choices = source_names, .flag = "source"}),
      declare<&O::scheme, &S::mixed_density_weight>(
          "scheme.mixed_density_weight", "", non_negative,
          "weight of the density-deviation part of the mixed source term"),
      declare<&O::scheme, &S::mixed_density_reference_step>(
          "scheme.mixed_density_reference_step", "s", non_negative,
          "the density weight holds up to this step, then grows as (dt / this)^2 (0: fixed)"),
      declare<&O::scheme, &S::laplacian>("scheme.laplacian", "", any,
                                         "Laplacian model of the pressure equation",
                                         {.choices = laplacian_names, .flag = "laplacian"}),
      declare<&O::scheme, &S::gradient>("scheme.gradient", "", any,
                                        "pressure-gradient model of the correction eq. (12)",
                                        {.choices = gradient_names, .flag = "gradient"}),
      declare<&O::scheme, &S::gradient_correction>(
          "scheme.gradient_correction", "", any,
          "multiply the gradient by the corrective matrix (Randles & Libersky 1996)",
          {.flag = "gradient-correction"}),
      declare<&O::scheme, &S::gradient_correction_min_eigenvalue>(
          "scheme.gradient_correction_min_eigenvalue", "", unit_closed,
          "the corrective matrix only where its moment's smallest eigenvalue is at least this"),
      declare<&O::scheme, &S::dummy_pressure>(
          "scheme.dummy_pressure", "", any,
          "dummies take their wall neighbours' pressure, extrapolated hydrostatically",
          {.flag = "dummy-pressure"}),
      declare<&O::scheme, &S::surface>("scheme.surface", "", any, "free-surface detection",
                                       {.choices = surface_names, .flag = "surface"}),
      declare<&O::scheme, &S::wall_model>(
          "scheme.wall_model", "", any,
          "walls as wall and dummy particles, or as distance-field weights (moving walls stay "
          "particles)",
          {.choices = wall_model_names, .flag = "wall-model"}),
      declare<&O::scheme, &S::neighbor_count_ratio>(
          "scheme.neighbor_count_ratio", "", positive,
          "neighbor_count surface: fewer than this times N0 neighbours within re"),
      declare<&O::scheme, &S::asymmetry_ratio>(
          "scheme.asymmetry_ratio", "", non_negative,
          "distribution surface: asymmetry at least this times a flat surface's"),

      declare<&O::guard, &G::policy>("guard.policy", "", any,
                                     "what the stability guard does when a step fails a check",
                                     {.choices = guard_policy_names}),
      declare<&O::guard, &G::max_retries>("guard.max_retries", "", non_negative,
                                          "retries of one step before SimulationError"),
      declare<&O::guard, &G::max_courant>(
          "guard.max_courant", "", positive,
          "a fluid particle may move at most this many l0 per step"),
      declare<&O::guard, &G::check_solver>("guard.check_solver", "", any,
                                           "a pressure solve that did not converge fails the step"),

      declare<&O::distributed, &D::preconditioner>(
          "distributed.preconditioner", "", any,
          "preconditioner of a distributed run's pressure PCG (automatic: multigrid below 512 "
          "ranks, boomeramg from 512)",
          {.choices = distributed_preconditioner_names, .fingerprinted = false}),
      declare<&O::distributed, &D::decomposition>(
          "distributed.decomposition", "", any,
          "the cell order whose balanced ranges are a distributed run's subdomains (automatic: "
          "of the Morton order and the slabs along each axis, the split with the fewest "
          "particles at a boundary)",
          {.choices = distributed_decomposition_names, .fingerprinted = false}),
      declare<&O::distributed, &D::rebalance_threshold>(
          "distributed.rebalance_threshold", "", positive,
          "a distributed run chooses its subdomains anew once the slowest rank's cost exceeds "
          "the mean by this fraction",
          {.fingerprinted = false}),
  };
  return declarations;
}

std::string number_text(double value) {
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, result.ptr);
}

std::string names_text(std::span<const std::string_view> names) {
  std::string text;
  for (std::size_t k = 0; k < names.size(); ++k) {
    text += k == 0 ? "" : (k + 1 == names.size() ? " or " : ", ");
    text += names[k];
  }
  return text;
}

/// The whole of `text` as a T, else InputError(field, text, why).
template <class T>
T parse_number(const std::string& field, std::string_view text, const char* why) {
  T value = 0;
  const char* last = text.data() + text.size();
  const auto [end, error] = std::from_chars(text.data(), last, value);
  if (error != std::errc{} || end != last || text.empty())
    throw InputError(field, std::string(text), why);
  return value;
}

/// "must lie in [0, 1]" or "must be > 0".
std::string range_rule(const OptionRange& range) {
  const bool interval = std::isfinite(range.lo) && std::isfinite(range.hi) && !range.or_zero;
  return (interval ? "must lie in " : "must be ") + range.text();
}

/// InputError if `value` is not a value `option` may take.
void check_range(const OptionDeclaration& option, const OptionValue& value) {
  if (option.type == OptionType::real) {
    const double number = std::get<double>(value);
    if (!std::isfinite(number) || !option.range.contains(number))
      throw InputError(option.field(), number_text(number), range_rule(option.range));
  } else if (option.type == OptionType::integer) {
    const auto whole = std::get<std::int64_t>(value);
    if (!option.storable.contains(static_cast<double>(whole)))
      throw InputError(option.field(), std::to_string(whole), "integer out of range");
    if (!option.range.contains(static_cast<double>(whole)))
      throw InputError(option.field(), std::to_string(whole), range_rule(option.range));
  }
}

}  // namespace

std::string OptionRange::text() const {
  if (or_zero) {
    OptionRange interval = *this;
    interval.or_zero = false;
    return "0 or " + interval.text();
  }
  const bool bounded_below = std::isfinite(lo), bounded_above = std::isfinite(hi);
  if (bounded_below && bounded_above) {
    return std::string(lo_open ? "(" : "[") + number_text(lo) + ", " + number_text(hi) +
           (hi_open ? ")" : "]");
  }
  if (bounded_below)
    return (lo_open ? "> " : ">= ") + number_text(lo);
  if (bounded_above)
    return (hi_open ? "< " : "<= ") + number_text(hi);
  return "any";
}

std::string_view OptionDeclaration::section() const {
  const auto dot = key.rfind('.');
  return dot == std::string_view::npos ? std::string_view{} : key.substr(0, dot);
}

std::string_view OptionDeclaration::name() const {
  const auto dot = key.rfind('.');
  return dot == std::string_view::npos ? key : key.substr(dot + 1);
}

std::span<const OptionDeclaration> option_declarations() {
  return table();
}

const OptionDeclaration* find_option(std::string_view key) {
  for (const OptionDeclaration& option : table()) {
    if (option.key == key)
      return &option;
  }
  return nullptr;
}

OptionValue parse_option_value(const OptionDeclaration& option, std::string_view text) {
  const std::string field = option.field();
  switch (option.type) {
    case OptionType::real:
      return parse_number<double>(field, text, "expected a number");
    case OptionType::integer:
      return parse_number<std::int64_t>(field, text, "expected a whole number");
    case OptionType::boolean:
      if (text == "true" || text == "on")
        return true;
      if (text == "false" || text == "off")
        return false;
      throw InputError(field, std::string(text), "expected true, false, on or off");
    case OptionType::choice:
      for (std::size_t k = 0; k < option.choices.size(); ++k) {
        if (option.choices[k] == text)
          return static_cast<std::int64_t>(k);
      }
      throw InputError(field, std::string(text), "expected " + names_text(option.choices));
  }
  throw InputError(field, std::string(text), "unknown option type");
}

std::string format_option_value(const OptionDeclaration& option, const OptionValue& value) {
  switch (option.type) {
    case OptionType::real:
      return number_text(std::get<double>(value));
    case OptionType::integer:
      return std::to_string(std::get<std::int64_t>(value));
    case OptionType::boolean:
      return std::get<bool>(value) ? "true" : "false";
    case OptionType::choice:
      return std::string(option.choices[static_cast<std::size_t>(std::get<std::int64_t>(value))]);
  }
  return {};
}

void set_option(Options& options, std::string_view key, std::string_view text) {
  const OptionDeclaration* option = find_option(key);
  if (!option) {
    throw InputError("options." + std::string(key), std::string(text),
                     "unknown option (the keys are listed in docs/scene-format.md)");
  }
  const OptionValue value = parse_option_value(*option, text);
  check_range(*option, value);
  option->put(options, value);
}

void check_option_ranges(const Options& options) {
  for (const OptionDeclaration& option : table())
    check_range(option, option.get(options));
}

std::span<const std::string_view> scheme_preset_names() {
  return preset_names;
}

SchemeOptions scheme_preset(std::string_view name, const std::string& field) {
  if (name == preset_names[0])
    return SchemeOptions{};
  if (name == preset_names[1])
    return SchemeOptions::koshizuka_oka_1996();
  throw InputError(field, std::string(name), "expected " + names_text(preset_names));
}

std::string option_reference_markdown() {
  const Options defaults;
  std::string out;
  std::string_view section = "-";
  for (const OptionDeclaration& option : table()) {
    if (option.section() != section) {
      section = option.section();
      out += out.empty() ? "" : "\n";
      out += "`[options";
      out += section.empty() ? "" : ".";
      out += section;
      out += "]`\n\n| key | type | default | unit | range or names | flag | what |\n";
      out += "| --- | --- | --- | --- | --- | --- | --- |\n";
    }
    static constexpr std::array<std::string_view, 4> type_names{"real", "integer", "boolean",
                                                                "choice"};
    std::string range;
    if (option.type == OptionType::choice) {
      for (std::size_t k = 0; k < option.choices.size(); ++k)
        range += (k ? ", `" : "`") + std::string(option.choices[k]) + "`";
    } else if (option.type != OptionType::boolean) {
      range = option.range.text();
    }
    out += "| `" + std::string(option.name()) + "` | " +
           std::string(type_names[static_cast<std::size_t>(option.type)]) + " | `" +
           format_option_value(option, option.get(defaults)) + "` | " + std::string(option.unit) +
           " | " + range + " | " +
           (option.flag.empty() ? std::string() : "`--" + std::string(option.flag) + "`") + " | " +
           std::string(option.doc) + (option.fingerprinted ? "" : " (not in the fingerprint)") +
           " |\n";
  }
  return out;
}

}  // namespace mps
