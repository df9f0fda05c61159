#include "planner/state_registry.h"

#include <algorithm>
#include <span>

#include "core/hash.h"

namespace mars::planner {

StateRegistry::StateRegistry(const IntPacker& packer)
    : packer_(packer), words_(packer.num_words()), table_(1024, -1), mask_(1023) {}

std::uint64_t StateRegistry::hash(const PackedWord* packed) const {
  Hasher h;
  h.add_all(std::span<const PackedWord>(packed, static_cast<std::size_t>(words_)));
  return h.finish();
}

bool StateRegistry::equal(const PackedWord* a, const PackedWord* b) const {
  return std::equal(a, a + words_, b);
}

void StateRegistry::grow() {
  std::vector<StateId> bigger(table_.size() * 2, -1);
  const std::size_t mask = bigger.size() - 1;
  for (StateId id : table_) {
    if (id < 0) continue;
    std::size_t slot = hash(get(id)) & mask;
    while (bigger[slot] >= 0) slot = (slot + 1) & mask;
    bigger[slot] = id;
  }
  table_.swap(bigger);
  mask_ = mask;
}

std::pair<StateId, bool> StateRegistry::insert(const PackedWord* packed) {
  std::size_t slot = hash(packed) & mask_;
  while (table_[slot] >= 0) {
    if (equal(get(table_[slot]), packed)) return {table_[slot], false};
    slot = (slot + 1) & mask_;
  }
  const StateId id = size_++;
  storage_.insert(storage_.end(), packed, packed + words_);
  table_[slot] = id;
  if (static_cast<std::size_t>(size_) * 10 > table_.size() * 7) grow();
  return {id, true};
}

}  // namespace mars::planner
