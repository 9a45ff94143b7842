/// @brief The option table (mps/option_table.hpp): every option reads, writes, fingerprints and
/// checks through its one declaration, and the places derived from it (the scene-file reader
/// and writer, docs/scene-format.md, the fuzz dictionary, the all-keys sample) agree with it.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <variant>

#include "mps/checkpoint.hpp"
#include "mps/error.hpp"
#include "mps/option_table.hpp"
#include "mps/scene.hpp"
#include "mps/scene_file.hpp"
#include "mps/simulation.hpp"
#include "operators/lattice_constants.hpp"

namespace {

/// `text` between `before` and `after` (built by appending: GCC 12 warns falsely (-Wrestrict) on
/// literal + string).
std::string quoted(std::string_view before, std::string_view text, std::string_view after) {
  std::string out(before);
  out += text;
  out += after;
  return out;
}

std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path);
  REQUIRE(in);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

/// A legal value other than the default: the other end of a choice or a boolean, a number
/// moved inside its range.
mps::OptionValue other_value(const mps::OptionDeclaration& option, const mps::Options& options) {
  const mps::OptionValue value = option.get(options);
  switch (option.type) {
    case mps::OptionType::boolean:
      return !std::get<bool>(value);
    case mps::OptionType::choice: {
      const auto index = std::get<std::int64_t>(value);
      return static_cast<std::int64_t>((index + 1) % std::int64_t(option.choices.size()));
    }
    case mps::OptionType::integer: {
      const auto whole = std::get<std::int64_t>(value);
      return option.range.contains(double(whole + 1)) ? whole + 1 : whole - 1;
    }
    case mps::OptionType::real: {
      const double number = std::get<double>(value);
      for (const double candidate : {number * 0.9, number * 1.1, number + 0.5, 0.5, number + 2.0}) {
        if (candidate != number && option.range.contains(candidate))
          return candidate;
      }
      FAIL("no other value for " << option.key);
    }
  }
  return value;
}

}  // namespace

TEST_CASE("Option table: keys are unique, ranges hold the defaults, names are distinct",
          "[unit][options]") {
  const mps::Options defaults;
  std::set<std::string_view> keys, flags;
  for (const auto& option : mps::option_declarations()) {
    INFO(option.key);
    CHECK(keys.insert(option.key).second);
    if (!option.flag.empty())
      CHECK(flags.insert(option.flag).second);
    CHECK(!option.doc.empty());
    CHECK((option.type == mps::OptionType::choice) == !option.choices.empty());
    CHECK(mps::find_option(option.key) == &option);
  }
  CHECK_NOTHROW(mps::check_option_ranges(defaults));
  CHECK(mps::find_option("solver.tolerence") == nullptr);
  CHECK(mps::find_option("solver.tolerance")->field() == "options.solver.tolerance");
  CHECK(mps::find_option("solver.tolerance")->section() == "solver");
  CHECK(mps::find_option("solver.tolerance")->name() == "tolerance");
}

TEST_CASE("Option table: each value formats, parses back and sets exactly its member",
          "[unit][options]") {
  const mps::Options defaults;
  const std::uint64_t default_fingerprint = mps::options_fingerprint(defaults);
  for (const auto& option : mps::option_declarations()) {
    INFO(option.key);
    const mps::OptionValue value = other_value(option, defaults);
    const std::string text = mps::format_option_value(option, value);
    CHECK(mps::parse_option_value(option, text) == value);
    mps::Options changed = defaults;
    mps::set_option(changed, option.key, text);
    CHECK(option.get(changed) == value);
    // Every other option keeps its default.
    for (const auto& other : mps::option_declarations()) {
      if (&other != &option)
        CHECK(other.get(changed) == other.get(defaults));
    }
    // The fingerprint sees what changes the results and nothing else.
    CHECK((mps::options_fingerprint(changed) != default_fingerprint) == option.fingerprinted);
  }
}

TEST_CASE("Option table: every option survives a scene-file round trip", "[unit][options]") {
  mps::SceneFile<2> file;
  file.scene.tank.hi = {1.0, 1.0};
  file.scene.fluid_blocks.push_back(mps::Box<2>{{0, 0}, {0.5, 0.5}});
  for (const auto& option : mps::option_declarations())
    option.put(file.options, other_value(option, file.options));
  const auto back =
      std::get<mps::SceneFile<2>>(mps::parse_scene_file(mps::write_scene_file(file), "trip"));
  for (const auto& option : mps::option_declarations()) {
    INFO(option.key);
    CHECK(option.get(back.options) == option.get(file.options));
  }
}

TEST_CASE("Option table: bad values name the field and the text", "[unit][options]") {
  mps::Options options;
  const auto refusal = [&](std::string_view key, std::string_view text) {
    try {
      mps::set_option(options, key, text);
    } catch (const mps::InputError& error) {
      return error.field() + " | " + error.value() + " | " + error.what();
    }
    return std::string("accepted");
  };
  using Catch::Matchers::Contains;
  CHECK_THAT(refusal("time_step.cfl", "1.5"),
             Contains("options.time_step.cfl | 1.5") && Contains("[0, 1]"));
  CHECK_THAT(refusal("time_step.cfl", "fast"),
             Contains("options.time_step.cfl | fast") && Contains("expected a number"));
  CHECK_THAT(refusal("time_step.dt_max", "nan"), Contains("options.time_step.dt_max"));
  CHECK_THAT(refusal("solver.max_iterations", "2.5"), Contains("expected a whole number"));
  CHECK_THAT(refusal("threads", "99999999999"), Contains("integer out of range"));
  CHECK_THAT(refusal("scheme.source", "hs"),
             Contains("options.scheme.source | hs") && Contains("number_density, mixed or "
                                                                "higher_order"));
  CHECK_THAT(refusal("scheme.gradient_correction", "yes"), Contains("expected true, false"));
  CHECK_THAT(refusal("solver.tolerence", "1e-6"),
             Contains("options.solver.tolerence") && Contains("unknown option"));
  CHECK(options.time_step.cfl == mps::Options{}.time_step.cfl);  // nothing stored on refusal
  CHECK(refusal("scheme.gradient_correction", "off") == "accepted");
  CHECK_FALSE(options.scheme.gradient_correction);
  CHECK_THROWS_AS(mps::scheme_preset("seed", "--scheme"), mps::InputError);
  CHECK(mps::scheme_preset("koshizuka_oka_1996", "--scheme").source ==
        mps::SourceTerm::number_density);
}

TEST_CASE("docs/scene-format.md lists every option as the table declares it", "[unit][options]") {
  // Regenerate with: bash scripts/update_option_reference.sh
  const std::string doc = read_text(std::filesystem::path(MPS_DOCS_DIR) / "scene-format.md");
  const std::string begin =
      "<!-- option reference: generated by scripts/update_option_reference.sh -->\n";
  const std::string end = "<!-- end of option reference -->\n";
  const auto first = doc.find(begin);
  const auto last = doc.find(end);
  REQUIRE(first != std::string::npos);
  REQUIRE(last != std::string::npos);
  const std::string generated = doc.substr(first + begin.size(), last - first - begin.size());
  CHECK(generated == quoted("\n", mps::option_reference_markdown(), "\n"));
}

TEST_CASE("The fuzz dictionary and the all-keys sample name every option", "[unit][options]") {
  const std::string dictionary =
      read_text(std::filesystem::path(MPS_FUZZ_REGRESSIONS_DIR).parent_path() / "scene_file.dict");
  const std::string sample =
      read_text(std::filesystem::path(MPS_SCENES_DIR) / "wave_flume_all_keys.toml");
  for (const auto& option : mps::option_declarations()) {
    INFO(option.key);
    CHECK(dictionary.find(quoted("\"", option.name(), "\"")) != std::string::npos);
    CHECK(sample.find(quoted("\n", option.name(), " = ")) != std::string::npos);
    for (const auto name : option.choices)
      CHECK(dictionary.find(quoted("\\\"", name, "\\\"")) != std::string::npos);
  }
}

TEST_CASE("re_laplacian = 0 takes the dimension's radius, an explicit radius wins",
          "[unit][options]") {
  mps::Options options;
  CHECK(options.re_laplacian == 0);
  CHECK(mps::laplacian_radius(options, 2) == 3.1);
  CHECK(mps::laplacian_radius(options, 3) == 2.4);
  // The simulations' lattice constants are those of the resolved radius.
  mps::DamBreakParameters parameters;
  parameters.resolution = 6;
  const mps::Simulation<2> planar(mps::dam_break_scene<2>(parameters), options);
  const mps::Simulation<3> spatial(mps::dam_break_scene<3>(parameters), options);
  const double l0_2d = planar.scene().l0, l0_3d = spatial.scene().l0;
  CHECK(planar.constants().lambda ==
        mps::lattice_constants<2>(l0_2d, 2.1 * l0_2d, 3.1 * l0_2d).lambda);
  CHECK(spatial.constants().lambda ==
        mps::lattice_constants<3>(l0_3d, 2.1 * l0_3d, 2.4 * l0_3d).lambda);
  options.re_laplacian = 3.1;
  CHECK(mps::laplacian_radius(options, 3) == 3.1);
  const mps::Simulation<3> explicit_radius(mps::dam_break_scene<3>(parameters), options);
  CHECK(explicit_radius.constants().lambda ==
        mps::lattice_constants<3>(l0_3d, 2.1 * l0_3d, 3.1 * l0_3d).lambda);
  // Below or at one spacing (other than 0) is refused, naming the field.
  options.re_laplacian = 0.5;
  CHECK_THROWS_WITH(mps::check_option_ranges(options),
                    Catch::Contains("options.re_laplacian") && Catch::Contains("0 or > 1"));
}
