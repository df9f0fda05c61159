#include "planner/state_registry.h"

#include <algorithm>
#include <span>

#include "core/error.h"
#include "core/hash.h"

namespace mars::planner {

StateRegistry::StateRegistry(const IntPacker& packer)
    : packer_(packer), words_(packer.num_words()), table_(1024, -1), mask_(1023) {
  slots_ = table_.data();
}

StateRegistry::StateRegistry(const IntPacker& packer, std::span<const PackedWord> storage,
                             std::span<const StateId> table)
    : packer_(packer),
      words_(packer.num_words()),
      size_(words_ == 0 ? 0 : static_cast<int>(storage.size() / words_)),
      data_(storage.data()),
      slots_(table.data()),
      mask_(table.size() - 1),
      view_(true) {
  if (table.empty() || (table.size() & (table.size() - 1)) != 0)
    throw InternalError("state registry view: the table size is not a power of two");
}

StateRegistry::StateRegistry(StateRegistry&& other) noexcept
    : packer_(other.packer_),
      words_(other.words_),
      size_(other.size_),
      storage_(std::move(other.storage_)),
      table_(std::move(other.table_)),
      data_(other.view_ ? other.data_ : storage_.data()),
      slots_(other.view_ ? other.slots_ : table_.data()),
      mask_(other.mask_),
      view_(other.view_) {}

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
  slots_ = table_.data();
  mask_ = mask;
}

StateId StateRegistry::find(const PackedWord* packed) const {
  std::size_t slot = hash(packed) & mask_;
  for (std::size_t probes = 0; probes <= mask_; ++probes) {
    const StateId id = slots_[slot];
    if (id < 0) return -1;
    if (equal(get(id), packed)) return id;
    slot = (slot + 1) & mask_;
  }
  return -1;  // a full table (only a damaged view can be)
}

std::pair<StateId, bool> StateRegistry::insert(const PackedWord* packed) {
  if (view_) throw InternalError("state registry: insert into a read-only view");
  std::size_t slot = hash(packed) & mask_;
  while (table_[slot] >= 0) {
    if (equal(get(table_[slot]), packed)) return {table_[slot], false};
    slot = (slot + 1) & mask_;
  }
  const StateId id = size_++;
  storage_.insert(storage_.end(), packed, packed + words_);
  data_ = storage_.data();
  table_[slot] = id;
  if (static_cast<std::size_t>(size_) * 10 > table_.size() * 7) grow();
  return {id, true};
}

}  // namespace mars::planner
