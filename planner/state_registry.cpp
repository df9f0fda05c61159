#include "planner/state_registry.h"

#include <algorithm>

namespace mars::planner {

StateRegistry::StateRegistry(const IntPacker& packer)
    : packer_(packer), words_(packer.num_words()), table_(1024, -1), mask_(1023) {}

std::uint64_t StateRegistry::hash(const PackedWord* packed) const {
  // 64-bit mix per word (splitmix-style finaliser): cheap and spreads small values.
  std::uint64_t h = 0x9e3779b97f4a7c15ULL;
  for (int i = 0; i < words_; ++i) {
    h ^= packed[i];
    h *= 0xbf58476d1ce4e5b9ULL;
    h ^= h >> 29;
  }
  h *= 0x94d049bb133111ebULL;
  h ^= h >> 32;
  return h;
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
