// Strings by number: one block of characters and the offset of each string in it. The
// binary T' keeps every name it holds (variables, values, operators, atoms, the PDDL text)
// in one such table, so reading a name is a view into the mapped file, not a parse; the
// blocks of a mapped table are checked when a name in them is first read.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <unordered_map>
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
    const std::span<const char> chars = chars_.range(begin, end);
    return {chars.data(), chars.size()};
  }
  std::string text(int id) const { return std::string((*this)[id]); }

  std::span<const std::uint64_t> offsets() const { return at_.span(); }
  std::span<const char> chars() const { return chars_.span(); }
  // Reads a stored table in place: `offsets` starts at 0, never decreases and ends at
  // chars.size(), each checked block by block by `offsets_check` and `chars_check` before
  // its first read (null: checked already).
  void view(std::span<const std::uint64_t> offsets, std::span<const char> chars,
            const BlockCheck* offsets_check = nullptr, const BlockCheck* chars_check = nullptr) {
    at_.view(offsets, offsets_check);
    chars_.view(chars, chars_check);
  }
  // Another table over the same stored strings (and their checks).
  void view_of(const StringTable& other) {
    at_.view(other.at_.span_unchecked(), other.at_.check());
    chars_.view(other.chars_.span_unchecked(), other.chars_.check());
  }

 private:
  Column<std::uint64_t> at_;  // string i is chars [at_[i], at_[i + 1])
  Column<char> chars_;
};

// Numbers strings into a table, each text once: how a writer gives every name its number.
class StringIds {
 public:
  std::int32_t id(std::string_view text) {
    auto it = ids_.find(std::string(text));
    if (it != ids_.end()) return it->second;
    const std::int32_t id = table_.add(text);
    ids_.emplace(std::string(text), id);
    return id;
  }
  const StringTable& table() const { return table_; }
  StringTable take() {
    ids_.clear();
    return std::move(table_);
  }

 private:
  StringTable table_;
  std::unordered_map<std::string, std::int32_t> ids_;
};

}  // namespace mars::reactive
