#include "parser/atom_text.h"

#include <fmt/format.h>

#include <cctype>

namespace mars::pddl {
namespace {

bool is_blank(char c) { return std::isspace(static_cast<unsigned char>(c)) != 0; }

bool is_control(char c) {
  const auto byte = static_cast<unsigned char>(c);
  return (byte < 0x20 && !is_blank(c)) || byte == 0x7f;
}

bool is_name_char(char c) {
  return !is_blank(c) && !is_control(c) && c != '(' && c != ')' && c != ';';
}

}  // namespace

std::string describe_char_at(std::string_view text, std::size_t pos) {
  if (pos >= text.size()) return "end of line";
  const auto byte = static_cast<unsigned char>(text[pos]);
  if (std::isprint(byte)) return fmt::format("text '{}'", text[pos]);
  return fmt::format("byte 0x{:02x}", byte);
}

AtomText read_atom(std::string_view text, std::size_t& pos, std::string_view what) {
  auto column = [](std::size_t p) { return static_cast<int>(p) + 1; };
  while (pos < text.size() && is_blank(text[pos])) ++pos;
  AtomText atom;
  atom.column = column(pos);
  if (pos >= text.size() || text[pos] != '(')
    throw AtomSyntaxError(
        column(pos),
        fmt::format("expected '(' to open a {} like '({} arg ...)', found {}", what,
                    what == "plan step" ? "action" : "predicate", describe_char_at(text, pos)));
  ++pos;
  std::vector<std::string> words;
  for (;;) {
    while (pos < text.size() && is_blank(text[pos])) ++pos;
    if (pos < text.size() && text[pos] == ')') {
      ++pos;
      break;
    }
    if (pos >= text.size() || text[pos] == ';')
      throw AtomSyntaxError(atom.column,
                            fmt::format("missing ')' to close the {} opened here", what));
    if (text[pos] == '(')
      throw AtomSyntaxError(column(pos),
                            fmt::format("unexpected '(' inside a {} (atoms are not nested)", what));
    if (is_control(text[pos]))
      throw AtomSyntaxError(
          column(pos), fmt::format("unexpected {} in a {}", describe_char_at(text, pos), what));
    std::string word;
    for (; pos < text.size() && is_name_char(text[pos]); ++pos)
      word += static_cast<char>(std::tolower(static_cast<unsigned char>(text[pos])));
    words.push_back(std::move(word));
  }
  if (words.empty())
    throw AtomSyntaxError(atom.column, fmt::format("empty {} '()': the name is missing", what));
  atom.name = std::move(words.front());
  atom.args.assign(std::make_move_iterator(words.begin() + 1),
                   std::make_move_iterator(words.end()));
  return atom;
}

std::string atom_text(const AtomText& atom) {
  std::string out = "(" + atom.name;
  for (const std::string& arg : atom.args) out += " " + arg;
  return out + ")";
}

std::string normalize_atom(std::string_view text) {
  try {
    std::size_t pos = 0;
    const AtomText atom = read_atom(text, pos);
    while (pos < text.size() && is_blank(text[pos])) ++pos;
    return pos == text.size() ? atom_text(atom) : std::string();
  } catch (const AtomSyntaxError&) {
    return {};
  }
}

}  // namespace mars::pddl
