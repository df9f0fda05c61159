// The priority queue of the relaxed explorations (h^max, h^add, FF, LM-cut). They are
// Dijkstra-like and never push below the last popped key, so small keys go into buckets
// (O(1) push and pop) and only keys past the bucket range into a binary heap.
#pragma once

#include <algorithm>
#include <cstdint>
#include <functional>
#include <vector>

namespace mars::planner {

class MonotoneQueue {
 public:
  static constexpr int kBuckets = 1 << 14;

  bool empty() const { return size_ == 0; }
  void clear() {
    for (int key : used_) buckets_[key].clear();
    used_.clear();
    heap_.clear();
    current_ = 0;
    size_ = 0;
  }
  // Precondition: `key` >= the key last popped.
  void push(int key, int value) {
    ++size_;
    if (key < kBuckets) {
      if (buckets_.empty()) buckets_.resize(kBuckets);
      if (buckets_[key].empty()) used_.push_back(key);
      buckets_[key].push_back(value);
    } else {
      heap_.push_back((static_cast<std::uint64_t>(key) << 32) | static_cast<std::uint32_t>(value));
      std::push_heap(heap_.begin(), heap_.end(), std::greater<>());
    }
  }
  // Precondition: !empty(). Returns (key, value).
  std::pair<int, int> pop() {
    --size_;
    while (current_ < kBuckets && !buckets_.empty()) {
      std::vector<int>& bucket = buckets_[current_];
      if (!bucket.empty()) {
        const int value = bucket.back();
        bucket.pop_back();
        return {current_, value};
      }
      ++current_;
    }
    std::pop_heap(heap_.begin(), heap_.end(), std::greater<>());
    const std::uint64_t top = heap_.back();
    heap_.pop_back();
    return {static_cast<int>(top >> 32), static_cast<int>(top & 0xffffffffu)};
  }

 private:
  std::vector<std::vector<int>> buckets_;
  std::vector<int> used_;  // keys whose bucket was filled since clear()
  std::vector<std::uint64_t> heap_;
  int current_ = 0;
  std::size_t size_ = 0;
};

}  // namespace mars::planner
