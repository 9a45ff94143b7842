/// @brief Every numerical option of mps::Options declared once: its dotted key, type, unit,
/// range or names, one line of doc, its short command-line flag and whether it changes the
/// dynamics. The scene-file reader and writer, the checkpoint fingerprint, the range checks,
/// the command lines' `--set key=value` and the option reference of docs/scene-format.md are
/// all derived from this one table (SPlisHSPlasH's GenericParameters are the model).
#pragma once

#include <cstdint>
#include <limits>
#include <span>
#include <string>
#include <string_view>
#include <variant>

#include "mps/options.hpp"

namespace mps {

enum class OptionType {
  real,     ///< a finite double
  integer,  ///< a whole number (int or std::size_t member)
  boolean,  ///< true / false (on / off on a command line)
  choice    ///< one of the declaration's names (an enum member)
};

/// A value of one option: double (real), std::int64_t (integer; a choice's index into its
/// names), bool (boolean).
using OptionValue = std::variant<double, std::int64_t, bool>;

/// The values a number may take: an interval with open or closed ends, and 0 besides where 0
/// means "automatic".
struct OptionRange {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false;
  bool hi_open = false;
  bool or_zero = false;  ///< 0 is allowed outside the interval

  bool contains(double value) const noexcept {
    return (or_zero && value == 0) ||
           ((lo_open ? value > lo : value >= lo) && (hi_open ? value < hi : value <= hi));
  }
  /// "(0, 1]", "> 1", ">= 0", "any", "0 or > 1".
  std::string text() const;
};

/// One option. `key` is its dotted path below [options] ("solver.tolerance"); errors name it as
/// field() ("options.solver.tolerance").
struct OptionDeclaration {
  std::string_view key;
  OptionType type = OptionType::real;
  std::string_view unit;  ///< "l0" (a multiple of the particle spacing), "s", "1/Pa", "" (none)
  std::string_view doc;   ///< one line
  OptionRange range;      ///< numbers only
  OptionRange storable;   ///< integers: what the member's type holds
  std::span<const std::string_view> choices;  ///< choice only: the names, in enumerator order
  std::string_view flag;      ///< short command-line flag without "--" ("cfl"), empty if none
  bool fingerprinted = true;  ///< changes the results (so a checkpoint records it)
  OptionValue (*get)(const Options&) = nullptr;
  void (*put)(Options&, const OptionValue&) = nullptr;  ///< stores, unchecked

  std::string field() const { return "options." + std::string(key); }
  /// The section of a scene file it lives in: "options" or "options.solver" ...
  std::string_view section() const;
  /// The key within its section: "tolerance".
  std::string_view name() const;
};

/// Every option, grouped by section in the order of the scene-file writer.
std::span<const OptionDeclaration> option_declarations();

/// The declaration of `key` ("solver.tolerance"), or null.
const OptionDeclaration* find_option(std::string_view key);

/// `text` as a value of `option` ("1e-6", "true" / "on", "mixed"); InputError naming the field
/// and the text if it is not one.
OptionValue parse_option_value(const OptionDeclaration& option, std::string_view text);

/// The value as text that parse_option_value reads back to the same value (shortest round-trip
/// form for reals, the name for a choice).
std::string format_option_value(const OptionDeclaration& option, const OptionValue& value);

/// Parses `text`, checks it against the range and stores it: `--set key=value`.
void set_option(Options& options, std::string_view key, std::string_view text);

/// InputError for the first option (in table order) whose value lies outside its range or is not
/// finite.
void check_option_ranges(const Options& options);

/// The schemes an [options.scheme] table or `--scheme` starts from: "default" (SchemeOptions{})
/// and "koshizuka_oka_1996" (SchemeOptions::koshizuka_oka_1996()).
std::span<const std::string_view> scheme_preset_names();
/// The preset named `name`; InputError naming `field` if there is none.
SchemeOptions scheme_preset(std::string_view name, const std::string& field);

/// The option reference as Markdown tables, one per section (docs/scene-format.md holds it).
std::string option_reference_markdown();

}  // namespace mps
