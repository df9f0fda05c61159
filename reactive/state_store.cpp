#include "reactive/state_store.h"

#include <algorithm>

#include "core/hash.h"

namespace mars::reactive {

StateStore::StateStore(int num_variables)
    : num_variables_(num_variables), index_(16, Hash{this}, Equal{this}) {}

StateStore::StateStore(StateStore&& other) noexcept
    : num_variables_(other.num_variables_),
      size_(other.size_),
      data_(std::move(other.data_)),
      index_(16, Hash{this}, Equal{this}) {
  rebuild_index();
}

StateStore& StateStore::operator=(StateStore&& other) noexcept {
  num_variables_ = other.num_variables_;
  size_ = other.size_;
  data_ = std::move(other.data_);
  index_ = std::unordered_set<int, Hash, Equal>(16, Hash{this}, Equal{this});
  rebuild_index();
  return *this;
}

std::size_t StateStore::hash_span(std::span<const int> state) const {
  return static_cast<std::size_t>(hash_values(state));
}

std::size_t StateStore::Hash::operator()(int id) const {
  return store->hash_span(id == kProbe ? store->probe_ : store->get(id));
}

bool StateStore::Equal::operator()(int a, int b) const {
  auto sa = a == kProbe ? store->probe_ : store->get(a);
  auto sb = b == kProbe ? store->probe_ : store->get(b);
  return std::equal(sa.begin(), sa.end(), sb.begin(), sb.end());
}

int StateStore::find(std::span<const int> state) const {
  if (static_cast<int>(state.size()) != num_variables_) return -1;
  probe_ = state;
  auto it = index_.find(kProbe);
  return it == index_.end() ? -1 : *it;
}

std::pair<int, bool> StateStore::insert(std::span<const int> state) {
  const int found = find(state);
  if (found >= 0) return {found, false};
  // `state` may point into data_ (a stored state): copy before growing.
  std::vector<int> copy(state.begin(), state.end());
  data_.insert(data_.end(), copy.begin(), copy.end());
  const int id = size_++;
  index_.insert(id);
  return {id, true};
}

int StateStore::assign(int num_variables, std::vector<int> flat) {
  num_variables_ = num_variables;
  data_ = std::move(flat);
  size_ = num_variables_ == 0 ? 0 : static_cast<int>(data_.size() / num_variables_);
  index_ = std::unordered_set<int, Hash, Equal>(static_cast<std::size_t>(size_) * 2 + 16,
                                                Hash{this}, Equal{this});
  for (int id = 0; id < size_; ++id)
    if (!index_.insert(id).second) return id;
  return -1;
}

void StateStore::rebuild_index() {
  index_.reserve(static_cast<std::size_t>(size_) * 2 + 16);
  for (int id = 0; id < size_; ++id) index_.insert(id);
}

}  // namespace mars::reactive
