// Flat atoms written as text outside a PDDL file: the steps of an IPC plan
// ("(navigate rover-a w2 w1)") and the atoms of an observed state ("(at rover-a w3)"). One
// tokenizer for all of them, so they agree on what a name is (anything but blanks, control
// bytes, parentheses and ';'), on case (PDDL's: none) and on the messages. PDDL files
// themselves go through the lexer (parser/lexer.h).
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace mars::pddl {

struct AtomText {
  std::string name;               // lower-cased
  std::vector<std::string> args;  // lower-cased
  int column = 0;                 // 1-based column of its '(' in the text
};

// A malformed atom; column() is 1-based in the text given to read_atom.
class AtomSyntaxError : public std::runtime_error {
 public:
  AtomSyntaxError(int column, const std::string& message)
      : std::runtime_error(message), column_(column) {}
  int column() const { return column_; }

 private:
  int column_;
};

// Reads one atom "(name arg ...)" at `pos` (blanks before it are skipped); `pos` ends just
// after its ')'. `what` names it in messages ("plan step", "atom"). Throws AtomSyntaxError.
AtomText read_atom(std::string_view text, std::size_t& pos, std::string_view what = "atom");

// "(at rover-a w3)"
std::string atom_text(const AtomText& atom);

// The canonical text of `text` when it is exactly one flat atom ("(At  rover-A w3 )" ->
// "(at rover-a w3)"); empty otherwise.
std::string normalize_atom(std::string_view text);

// "text 'x'", "byte 0x01" or "end of line": what stands at `pos`, for messages.
std::string describe_char_at(std::string_view text, std::size_t pos);

}  // namespace mars::pddl
