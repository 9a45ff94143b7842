/// @brief The character check of scene_file_prescan.hpp: a small lexer of TOML's comments and
/// four kinds of strings.
#include "io/scene_file_prescan.hpp"

#include <string>

#include "mps/error.hpp"

namespace mps::scene_file {
namespace {

bool non_ascii(char c) {
  return static_cast<unsigned char>(c) >= 0x80;
}
bool blank(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\n';
}

/// A quote opens a string only where TOML allows a key or a value: first on its line or after
/// one of these. Anywhere else it is inside a malformed token, which toml++ scans character by
/// character, non-ASCII included (tests/fuzz/regressions/crash-a0af2963...).
bool opens_string_after(char previous) {
  return previous == '\n' || previous == '=' || previous == '[' || previous == ',' ||
         previous == '{' || previous == '.';
}

}  // namespace

void reject_unsafe_characters(std::string_view text, std::string_view source_name) {
  enum class State { normal, comment, basic, literal, multi_line_basic, multi_line_literal };
  State state = State::normal;
  std::size_t line = 1, line_start = 0;
  char previous = '\n';  // the last character outside strings and comments, blanks aside
  auto refuse = [&](std::size_t at, const char* why) {
    std::size_t column = 1;  // in characters, as toml++ counts them
    for (std::size_t k = line_start; k < at; ++k)
      column += (static_cast<unsigned char>(text[k]) & 0xC0) != 0x80 ? 1 : 0;
    throw InputError("scene file", std::string(source_name),
                     std::string("TOML syntax error: ") + why + " (" + std::string(source_name) +
                         ", line " + std::to_string(line) + ", column " + std::to_string(column) +
                         ")");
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
    switch (state) {
      case State::normal:
        if (c == '#') {
          state = State::comment;
        } else if ((c == '"' || c == '\'') && opens_string_after(previous)) {
          const bool multi_line = run(i, c) >= 3;
          state = c == '"' ? (multi_line ? State::multi_line_basic : State::basic)
                           : (multi_line ? State::multi_line_literal : State::literal);
          i += multi_line ? 2 : 0;
        } else if (non_ascii(c)) {
          refuse(i, "a non-ASCII character outside a string or comment");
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
        } else if (state == State::basic && c == '\\') {
          if (i + 1 < text.size() && non_ascii(text[i + 1]))
            refuse(i + 1, "a non-ASCII character after a backslash");
          ++i;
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
        } else if (state == State::multi_line_basic && c == '\\' && i + 1 < text.size()) {
          std::size_t next = i + 1;
          while (next < text.size() && blank(text[next])) {
            if (text[next] == '\n') {
              ++line;
              line_start = next + 1;
            }
            ++next;
          }
          if (next < text.size() && non_ascii(text[next]))
            refuse(next, next == i + 1 ? "a non-ASCII character after a backslash"
                                       : "a non-ASCII character after a line-ending backslash");
          i = next == i + 1 ? i + 1 : next - 1;
        }
        break;
      }
    }
  }
}

}  // namespace mps::scene_file
