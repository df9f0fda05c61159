// The state registry: every packed state the search meets is stored once, in one flat
// array of words, addressed by a dense integer id and found again by hash (open
// addressing over ids, so registering a state allocates nothing per state).
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

#include "planner/int_packer.h"

namespace mars::planner {

using StateId = int;

class StateRegistry {
 public:
  explicit StateRegistry(const IntPacker& packer);

  // Returns the id of `packed` and whether it was new.
  std::pair<StateId, bool> insert(const PackedWord* packed);
  const PackedWord* get(StateId id) const {
    return storage_.data() + static_cast<std::size_t>(id) * words_;
  }
  void unpack(StateId id, std::vector<int>& values) const { packer_.unpack(get(id), values); }
  int size() const { return size_; }
  int words_per_state() const { return words_; }
  std::size_t memory_bytes() const {
    return storage_.capacity() * sizeof(PackedWord) + table_.capacity() * sizeof(StateId);
  }

 private:
  std::uint64_t hash(const PackedWord* packed) const;
  bool equal(const PackedWord* a, const PackedWord* b) const;
  void grow();

  const IntPacker& packer_;
  int words_;
  int size_ = 0;
  std::vector<PackedWord> storage_;
  std::vector<StateId> table_;  // -1: empty slot
  std::size_t mask_ = 0;
};

}  // namespace mars::planner
