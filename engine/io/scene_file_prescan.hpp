/// @brief A check of a scene file's characters before toml++ sees them.
#pragma once

#include <string_view>

namespace mps::scene_file {

/// Throws InputError for a non-ASCII character outside strings and comments (not TOML), and
/// for one of U+00A1..U+0499, U+2C5E..U+2FFF, U+3001..U+3057, U+FB26..U+FEFE anywhere but in a
/// comment (in a string, write it as a \uXXXX escape). toml++ 3.3 (Debian 12) reaches undefined
/// behaviour on those: its is_non_ascii_horizontal_whitespace() hits TOML_UNREACHABLE for them,
/// and its parser asks that of characters in malformed tokens, after backslashes and in keys
/// (found by the fuzzer: tests/fuzz/regressions/).
void reject_unsafe_characters(std::string_view document, std::string_view source_name);

}  // namespace mps::scene_file
