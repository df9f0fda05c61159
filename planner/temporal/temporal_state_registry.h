// The temporal search's states, each stored once: the packed SAS+ state and the sorted
// list of the actions that run (usually a handful, so a list rather than a bit per
// action), in one flat array, found again by hash (open addressing over ids).
#pragma once

#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "planner/int_packer.h"

namespace mars::planner::temporal {

class TemporalStateRegistry {
 public:
  explicit TemporalStateRegistry(const IntPacker& packer);

  // The id of the state (`packed`, `running` sorted) and whether it was new; find() does
  // not insert and gives -1 for a state never met.
  std::pair<int, bool> insert(const PackedWord* packed, std::span<const int> running);
  int find(const PackedWord* packed, std::span<const int> running) const;

  void unpack(int id, std::vector<int>& values, std::vector<int>& running) const;
  int size() const { return static_cast<int>(offsets_.size()); }
  std::size_t memory_bytes() const {
    return words_.capacity() * sizeof(std::uint32_t) + offsets_.capacity() * sizeof(std::size_t) +
           table_.capacity() * sizeof(int);
  }

 private:
  std::uint64_t hash(const PackedWord* packed, std::span<const int> running) const;
  bool equal(int id, const PackedWord* packed, std::span<const int> running) const;
  std::size_t slot_of(std::uint64_t h, const PackedWord* packed,
                      std::span<const int> running) const;
  void grow();

  const IntPacker& packer_;
  int state_words_;
  // Per state: its packed words, the number of running actions, their indices.
  std::vector<std::uint32_t> words_;
  std::vector<std::size_t> offsets_;
  std::vector<std::uint64_t> hashes_;
  std::vector<int> table_;  // -1: empty
};

}  // namespace mars::planner::temporal
