// Strings by number: one block of characters and the offset of each string in it. The
// binary T' keeps every name it holds (variables, values, operators, atoms, the PDDL text)
// in one such table, so reading a name is a view into the mapped file, not a parse.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "reactive/tprime/column.h"

namespace mars::reactive {

class StringTable {
 public:
  StringTable() { at_.assign({0}); }

  // Appends `text` (owned tables only); returns its number.
  int add(std::string_view text) {
    chars_.owned().insert(chars_.owned().end(), text.begin(), text.end());
    at_.owned().push_back(chars_.size());
    return size() - 1;
  }
  int size() const { return static_cast<int>(at_.size()) - 1; }
  std::string_view operator[](int id) const {
    const std::uint64_t begin = at_[static_cast<std::size_t>(id)];
    const std::uint64_t end = at_[static_cast<std::size_t>(id) + 1];
    return {chars_.span().data() + begin, static_cast<std::size_t>(end - begin)};
  }
  std::string text(int id) const { return std::string((*this)[id]); }

  std::span<const std::uint64_t> offsets() const { return at_.span(); }
  std::span<const char> chars() const { return chars_.span(); }
  // Reads a stored table in place: `offsets` starts at 0, never decreases and ends at
  // chars.size() (the caller has checked it).
  void view(std::span<const std::uint64_t> offsets, std::span<const char> chars) {
    at_.view(offsets);
    chars_.view(chars);
  }

 private:
  Column<std::uint64_t> at_;  // string i is chars [at_[i], at_[i + 1])
  Column<char> chars_;
};

}  // namespace mars::reactive
