#include "planner/temporal/temporal_state_registry.h"

#include "core/hash.h"

namespace mars::planner::temporal {

TemporalStateRegistry::TemporalStateRegistry(const IntPacker& packer)
    : packer_(packer), state_words_(packer.num_words()), table_(1024, -1) {}

std::uint64_t TemporalStateRegistry::hash(const PackedWord* packed,
                                          std::span<const int> running) const {
  Hasher h(running.size());
  h.add_all(std::span<const PackedWord>(packed, state_words_));
  h.add_all(running);
  return h.finish();
}

bool TemporalStateRegistry::equal(int id, const PackedWord* packed,
                                  std::span<const int> running) const {
  const std::uint32_t* w = words_.data() + offsets_[id];
  for (int i = 0; i < state_words_; ++i)
    if (w[i] != packed[i]) return false;
  w += state_words_;
  if (w[0] != running.size()) return false;
  for (std::size_t i = 0; i < running.size(); ++i)
    if (w[1 + i] != static_cast<std::uint32_t>(running[i])) return false;
  return true;
}

std::size_t TemporalStateRegistry::slot_of(std::uint64_t h, const PackedWord* packed,
                                           std::span<const int> running) const {
  const std::size_t mask = table_.size() - 1;
  std::size_t slot = h & mask;
  while (table_[slot] >= 0 && !(hashes_[table_[slot]] == h && equal(table_[slot], packed, running)))
    slot = (slot + 1) & mask;
  return slot;
}

int TemporalStateRegistry::find(const PackedWord* packed, std::span<const int> running) const {
  return table_[slot_of(hash(packed, running), packed, running)];
}

std::pair<int, bool> TemporalStateRegistry::insert(const PackedWord* packed,
                                                   std::span<const int> running) {
  const std::uint64_t h = hash(packed, running);
  const std::size_t slot = slot_of(h, packed, running);
  if (table_[slot] >= 0) return {table_[slot], false};
  const int id = size();
  offsets_.push_back(words_.size());
  hashes_.push_back(h);
  words_.insert(words_.end(), packed, packed + state_words_);
  words_.push_back(static_cast<std::uint32_t>(running.size()));
  for (const int a : running) words_.push_back(static_cast<std::uint32_t>(a));
  table_[slot] = id;
  if (2 * static_cast<std::size_t>(size()) > table_.size()) grow();
  return {id, true};
}

void TemporalStateRegistry::grow() {
  std::vector<int> old(table_.size() * 2, -1);
  table_.swap(old);
  const std::size_t mask = table_.size() - 1;
  for (int id = 0; id < size(); ++id) {
    std::size_t slot = hashes_[id] & mask;
    while (table_[slot] >= 0) slot = (slot + 1) & mask;
    table_[slot] = id;
  }
}

void TemporalStateRegistry::unpack(int id, std::vector<int>& values,
                                   std::vector<int>& running) const {
  const std::uint32_t* w = words_.data() + offsets_[id];
  packer_.unpack(w, values);
  w += state_words_;
  running.assign(w + 1, w + 1 + w[0]);
}

}  // namespace mars::planner::temporal
