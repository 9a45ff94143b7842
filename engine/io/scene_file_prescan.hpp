/// @brief A check of a scene file's characters before toml++ sees them.
#pragma once

#include <string_view>

namespace mps::scene_file {

/// Throws InputError for a non-ASCII character outside strings and comments, right after a
/// backslash, or after the whitespace that follows a line-ending backslash in a multi-line
/// string. The first two are not TOML anyway; all three make toml++ 3.3 (Debian 12) reach
/// undefined behaviour (its is_non_ascii_horizontal_whitespace() hits TOML_UNREACHABLE for
/// U+00A1..U+0499 and others: found by the fuzzer, tests/fuzz/regressions/crash-11c68c24...).
void reject_unsafe_characters(std::string_view document, std::string_view source_name);

}  // namespace mps::scene_file
