/// @brief The character check of scene_file_prescan.hpp: a small lexer of TOML's comments and
/// four kinds of strings.
#include "io/scene_file_prescan.hpp"

#include <cstdio>
#include <string>
#include <utility>

#include "mps/error.hpp"

namespace mps::scene_file {
namespace {

/// The code point of the UTF-8 sequence at text[i] and its length (1 and the byte itself for
/// ASCII or a malformed sequence, which toml++ reports on its own).
std::pair<char32_t, std::size_t> decode(std::string_view text, std::size_t i) {
  const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(text[k]); };
  const unsigned char lead = byte(i);
  const std::size_t length = lead >= 0xF0 ? 4 : lead >= 0xE0 ? 3 : lead >= 0xC0 ? 2 : 1;
  if (length == 1 || i + length > text.size())
    return {lead, 1};
  char32_t code = lead & (0x7F >> length);
  for (std::size_t k = 1; k < length; ++k) {
    if ((byte(i + k) & 0xC0) != 0x80)
      return {lead, 1};
    code = (code << 6) | (byte(i + k) & 0x3F);
  }
  return {code, length};
}

/// The code points for which toml++ 3.3's is_non_ascii_horizontal_whitespace() is undefined.
bool unsafe_for_toml(char32_t c) {
  return (c >= 0xA1 && c <= 0x499) || (c >= 0x2C5E && c <= 0x2FFF) ||
         (c >= 0x3001 && c <= 0x3057) || (c >= 0xFB26 && c <= 0xFEFE);
}

/// A quote opens a string only where TOML allows a key or a value: first on its line or after
/// one of these. Anywhere else it is inside a malformed token.
bool opens_string_after(char previous) {
  return previous == '\n' || previous == '=' || previous == '[' || previous == ',' ||
         previous == '{' || previous == '.';
}

bool blank(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\n';
}

}  // namespace

void reject_unsafe_characters(std::string_view text, std::string_view source_name) {
  enum class State { normal, comment, basic, literal, multi_line_basic, multi_line_literal };
  State state = State::normal;
  std::size_t line = 1, line_start = 0;
  char previous = '\n';  // the last character outside strings and comments, blanks aside
  auto refuse = [&](std::size_t at, const std::string& why) {
    std::size_t column = 1;  // in characters, as toml++ counts them
    for (std::size_t k = line_start; k < at; ++k)
      column += (static_cast<unsigned char>(text[k]) & 0xC0) != 0x80 ? 1 : 0;
    throw InputError("scene file", std::string(source_name),
                     "TOML syntax error: " + why + " (" + std::string(source_name) + ", line " +
                         std::to_string(line) + ", column " + std::to_string(column) + ")");
  };
  // Number of consecutive `quote` characters from `at`.
  auto run = [&](std::size_t at, char quote) {
    std::size_t n = 0;
    while (at + n < text.size() && text[at + n] == quote)
      ++n;
    return n;
  };
  const std::size_t start = text.substr(0, 3) == "\xEF\xBB\xBF" ? 3 : 0;  // a UTF-8 BOM
  for (std::size_t i = start; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '\n') {
      ++line;
      line_start = i + 1;
    }
    if (static_cast<unsigned char>(c) >= 0x80 && state != State::comment) {
      const auto [code, length] = decode(text, i);
      if (state == State::normal)
        refuse(i, "a non-ASCII character outside a string or comment");
      if (unsafe_for_toml(code)) {
        char escape[16];
        std::snprintf(escape, sizeof escape, "\\u%04X", static_cast<unsigned>(code));
        refuse(i, std::string("write this character as ") + escape +
                      " (toml++ 3.3 cannot read it safely outside comments)");
      }
      i += length - 1;
      continue;
    }
    switch (state) {
      case State::normal:
        if (c == '#') {
          state = State::comment;
        } else if ((c == '"' || c == '\'') && opens_string_after(previous)) {
          const bool multi_line = run(i, c) >= 3;
          state = c == '"' ? (multi_line ? State::multi_line_basic : State::basic)
                           : (multi_line ? State::multi_line_literal : State::literal);
          i += multi_line ? 2 : 0;
        }
        previous = c == '\n' || !blank(c) ? c : previous;
        break;
      case State::comment:
        state = c == '\n' ? State::normal : state;
        previous = c == '\n' ? c : previous;
        break;
      case State::literal:
      case State::basic:
        if (c == '\n' || (state == State::literal && c == '\'') ||
            (state == State::basic && c == '"')) {
          state = State::normal;
          previous = c;
        } else if (state == State::basic && c == '\\' && i + 1 < text.size() &&
                   text[i + 1] != '\n' && static_cast<unsigned char>(text[i + 1]) < 0x80) {
          ++i;  // an escaped character (a quote does not end the string)
        }
        break;
      case State::multi_line_basic:
      case State::multi_line_literal: {
        const char quote = state == State::multi_line_basic ? '"' : '\'';
        if (c == quote) {
          const std::size_t n = run(i, quote);
          if (n >= 3) {  // up to two more quotes belong to the string
            state = State::normal;
            previous = quote;
          }
          i += n - 1;
        } else if (state == State::multi_line_basic && c == '\\' && i + 1 < text.size() &&
                   (text[i + 1] == quote || text[i + 1] == '\\')) {
          ++i;  // an escaped quote or backslash
        }
        break;
      }
    }
  }
}

}  // namespace mps::scene_file
