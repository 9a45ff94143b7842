/// @brief OptionFlags and parse() over CLI11.
#include "command_line.hpp"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <iostream>

#include "mps/error.hpp"

namespace mps::cli {
namespace {

/// What a short flag takes, for --help: "REAL", "INT", "on|off" or the choice's names.
std::string value_kind(const OptionDeclaration& option) {
  switch (option.type) {
    case OptionType::real:
      return "REAL";
    case OptionType::integer:
      return "INT";
    case OptionType::boolean:
      return "on|off";
    case OptionType::choice:
      break;
  }
  std::string names;
  for (const auto name : option.choices)
    names += (names.empty() ? "" : "|") + std::string(name);
  return names;
}

}  // namespace

OptionFlags::OptionFlags(CLI::App& app, std::initializer_list<std::string_view> own_flags) {
  const auto declared_here = [&](const OptionDeclaration& option) {
    return !option.flag.empty() &&
           std::find(own_flags.begin(), own_flags.end(), option.flag) == own_flags.end();
  };
  std::string presets;
  for (const auto name : scheme_preset_names())
    presets += (presets.empty() ? "" : " or ") + std::string(name);
  app.add_option("--scheme", scheme_,
                 "scheme the options start from: " + presets + " (replaces a scene file's)")
      ->type_name("PRESET");
  app.add_option("--set", assignments_,
                 "KEY=VALUE: any option of the table (--list-options), e.g. solver.tolerance=1e-6; "
                 "repeatable, applied after the short flags")
      ->type_name("KEY=VALUE")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  app.add_flag("--list-options", list_, "print every option with its default, range and doc");
  std::size_t count = 0;
  for (const OptionDeclaration& option : option_declarations())
    count += declared_here(option) ? 1 : 0;
  short_flags_.reserve(count);  // CLI11 keeps pointers to the texts
  for (const OptionDeclaration& option : option_declarations()) {
    if (!declared_here(option))
      continue;
    ShortFlag& flag = short_flags_.emplace_back();
    flag.option = &option;
    std::string help = std::string(option.doc) + " (" + std::string(option.key);
    if (!option.unit.empty())
      help += ", " + std::string(option.unit);
    help += ")";
    flag.given = app.add_option("--" + std::string(option.flag), flag.text, help)
                     ->type_name(value_kind(option));
  }
}

void OptionFlags::apply(Options& options) const {
  if (!scheme_.empty())
    options.scheme = scheme_preset(scheme_, "--scheme");
  // The error names the flag and what was given: "--cfl = 1.5: ..." or "--set = cfl=1.5: ...".
  const auto set = [&](const std::string& flag, const std::string& given, std::string_view key,
                       const std::string& text) {
    try {
      set_option(options, key, text);
    } catch (const InputError& error) {
      throw InputError(flag, given, error.what());
    }
  };
  for (const ShortFlag& flag : short_flags_) {
    if (flag.given->count() > 0)
      set("--" + std::string(flag.option->flag), flag.text, flag.option->key, flag.text);
  }
  for (const std::string& assignment : assignments_) {
    const auto equals = assignment.find('=');
    if (equals == std::string::npos)
      throw InputError("--set", assignment, "expected KEY=VALUE (keys: --list-options)");
    set("--set", assignment, assignment.substr(0, equals), assignment.substr(equals + 1));
  }
}

std::unique_ptr<CLI::App> make_app(const std::string& description, const std::string& name) {
  auto app = std::make_unique<CLI::App>(description, name);
  app->option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
  return app;
}

std::optional<int> parse(CLI::App& app, const OptionFlags& flags, int argc, char** argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& help) {
    return app.exit(help);
  } catch (const CLI::ParseError& error) {
    std::cerr << app.get_name() << ": input error: " << error.what() << " (see --help)\n";
    return 2;
  }
  if (flags.list_) {
    std::cout << option_reference_markdown();
    return 0;
  }
  return std::nullopt;
}

}  // namespace mps::cli
