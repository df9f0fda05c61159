// The state registry: every packed state the search meets is stored once, in one flat
// array of words, addressed by a dense integer id and found again by hash (open
// addressing over ids, so registering a state allocates nothing per state). The reactive
// planner keeps T''s states in one too, and maps a stored T' back as a read-only view
// over the same two arrays (no rebuilding: loading does not grow with the states).
#pragma once

#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "planner/int_packer.h"

namespace mars::planner {

using StateId = int;

class StateRegistry {
 public:
  explicit StateRegistry(const IntPacker& packer);
  // A read-only view over arrays laid out as storage() and table() return them: `table`'s
  // size is a power of two, its entries -1 or ids below storage.size() / words. The arrays
  // must outlive the view; insert() throws InternalError on it.
  StateRegistry(const IntPacker& packer, std::span<const PackedWord> storage,
                std::span<const StateId> table);
  StateRegistry(StateRegistry&& other) noexcept;
  StateRegistry& operator=(StateRegistry&&) = delete;
  StateRegistry(const StateRegistry&) = delete;

  // Returns the id of `packed` and whether it was new.
  std::pair<StateId, bool> insert(const PackedWord* packed);
  // The id of `packed`, or -1 when it is not registered.
  StateId find(const PackedWord* packed) const;
  const PackedWord* get(StateId id) const { return data_ + static_cast<std::size_t>(id) * words_; }
  std::span<const PackedWord> storage() const {
    return {data_, static_cast<std::size_t>(size_) * words_};
  }
  std::span<const StateId> table() const { return {slots_, mask_ + 1}; }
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
  std::vector<PackedWord> storage_;   // empty for a view
  std::vector<StateId> table_;        // -1: empty slot; empty for a view
  const PackedWord* data_ = nullptr;  // storage_.data() or the viewed array
  const StateId* slots_ = nullptr;    // table_.data() or the viewed array
  std::size_t mask_ = 0;
  bool view_ = false;
};

}  // namespace mars::planner
