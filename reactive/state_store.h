// States stored once, flattened into one int array, and found again by hashing: the one
// graph all recovery searches share. A state is addressed by its id (insertion order).
#pragma once

#include <cstddef>
#include <span>
#include <unordered_set>
#include <utility>
#include <vector>

namespace mars::reactive {

class StateStore {
 public:
  explicit StateStore(int num_variables = 0);
  StateStore(const StateStore&) = delete;
  StateStore& operator=(const StateStore&) = delete;
  StateStore(StateStore&& other) noexcept;
  StateStore& operator=(StateStore&& other) noexcept;

  int num_variables() const { return num_variables_; }
  int size() const { return size_; }
  // Valid until the next insert.
  std::span<const int> get(int id) const {
    return {data_.data() + static_cast<std::size_t>(id) * num_variables_,
            static_cast<std::size_t>(num_variables_)};
  }
  std::vector<int> copy(int id) const {
    auto s = get(id);
    return {s.begin(), s.end()};
  }
  int find(std::span<const int> state) const;  // -1 when absent
  // (id, true) when the state is new.
  std::pair<int, bool> insert(std::span<const int> state);
  // Replaces the whole content (used when loading ts.json); duplicates are an error
  // reported by returning the first duplicated id, -1 when all are distinct.
  int assign(int num_variables, std::vector<int> flat);
  const std::vector<int>& flat() const { return data_; }

 private:
  struct Hash {
    const StateStore* store;
    std::size_t operator()(int id) const;
  };
  struct Equal {
    const StateStore* store;
    bool operator()(int a, int b) const;
  };
  std::size_t hash_span(std::span<const int> state) const;
  void rebuild_index();

  int num_variables_ = 0;
  int size_ = 0;
  std::vector<int> data_;
  // id == kProbe stands for `probe_`, the state being looked up, so lookups need no copy.
  static constexpr int kProbe = -2;
  mutable std::span<const int> probe_;
  std::unordered_set<int, Hash, Equal> index_;
};

}  // namespace mars::reactive
