/// @brief The command line that mps_run, mps_viewer and mps_scene_bench share: CLI11 flags derived
/// from the option table (mps/option_table.hpp): `--set key=value` for every option, the short
/// flags the table declares (`--cfl 0.3`), `--scheme PRESET` and `--list-options`.
#pragma once

#include <exception>
#include <initializer_list>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "mps/error.hpp"
#include "mps/option_table.hpp"
#include "mps/options.hpp"

namespace CLI {
class App;
class Option;
}  // namespace CLI

namespace mps::cli {

/// The numerical options given on a command line.
class OptionFlags {
 public:
  /// Declares the flags on `app`, less the short flags the program defines itself
  /// (`own_flags`, without "--": mps_scene_bench's --threads takes a list).
  explicit OptionFlags(CLI::App& app, std::initializer_list<std::string_view> own_flags = {});
  OptionFlags(const OptionFlags&) = delete;
  OptionFlags& operator=(const OptionFlags&) = delete;

  /// Puts what was given on top of `options` (the defaults or a scene file's): the --scheme
  /// preset first, then the short flags, then each --set in the order given. Throws
  /// mps::InputError whose field names the flag ("--cfl", "--set time_step.cfl") and whose value
  /// is the text given.
  void apply(Options& options) const;

 private:
  friend std::optional<int> parse(CLI::App&, const OptionFlags&, int, char**);
  struct ShortFlag {
    const OptionDeclaration* option = nullptr;
    std::string text;
    CLI::Option* given = nullptr;
  };
  std::string scheme_;
  std::vector<std::string> assignments_;
  std::vector<ShortFlag> short_flags_;
  bool list_ = false;
};

/// A command line named `name`: a flag given twice takes its last value (a later flag overrides).
std::unique_ptr<CLI::App> make_app(const std::string& description, const std::string& name);

/// Parses the command line. Returns the exit code when the program should stop now (0 after
/// --help, or after --list-options has printed the option reference; 2 after a flag CLI11
/// refuses, with the message on stderr naming the flag), nothing when it should go on.
std::optional<int> parse(CLI::App& app, const OptionFlags& flags, int argc, char** argv);

/// The exit code of a program's work `body` (an int): an InputError is 2, with "PROGRAM: input
/// error: ..." on stderr; any other exception 1, with "PROGRAM: ...".
template <class Body>
int exit_code_of(std::string_view program, const Body& body) {
  try {
    return body();
  } catch (const InputError& error) {
    std::cerr << program << ": input error: " << error.what() << "\n";
    return 2;
  } catch (const std::exception& error) {
    std::cerr << program << ": " << error.what() << "\n";
    return 1;
  }
}

}  // namespace mps::cli
