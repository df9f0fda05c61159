// Open lists. Ties are broken first-in-first-out everywhere: among entries with equal
// keys the one inserted first comes out first, so runs are deterministic and
// breadth-like on plateaus.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace mars::planner {

// Keyed by (primary, secondary), both ascending, then FIFO: a binary heap.
template <typename Entry>
class HeapOpenList {
 public:
  bool empty() const { return heap_.empty(); }
  std::size_t size() const { return heap_.size(); }
  void push(long long primary, int secondary, const Entry& entry) {
    heap_.push_back(Item{primary, secondary, counter_++, entry});
    std::push_heap(heap_.begin(), heap_.end(), later);
  }
  const Entry& top() const { return heap_.front().entry; }
  Entry pop() {
    std::pop_heap(heap_.begin(), heap_.end(), later);
    Entry entry = heap_.back().entry;
    heap_.pop_back();
    return entry;
  }
  std::size_t memory_bytes() const { return heap_.capacity() * sizeof(Item); }

 private:
  struct Item {  // 24 bytes with an 8-byte entry: this is most of eager search's memory
    long long primary;
    int secondary;
    std::uint32_t order;  // wraps only after 4e9 pushes, far past any memory limit
    Entry entry;
  };
  static bool later(const Item& a, const Item& b) {
    if (a.primary != b.primary) return a.primary > b.primary;
    if (a.secondary != b.secondary) return a.secondary > b.secondary;
    return a.order > b.order;
  }
  std::vector<Item> heap_;
  std::uint32_t counter_ = 0;
};

// Keyed by one non-negative integer (an h value): a bucket per key below kBucketKeys,
// FIFO within; the rare larger keys (h with large action costs) go to a heap, FIFO too.
template <typename Entry>
class BucketOpenList {
 public:
  static constexpr int kBucketKeys = 1 << 16;

  bool empty() const { return size_ == 0; }
  std::size_t size() const { return size_; }
  void push(int key, const Entry& entry) {
    ++size_;
    if (key >= kBucketKeys) {
      large_.push(key, 0, entry);
      return;
    }
    if (key >= static_cast<int>(buckets_.size())) buckets_.resize(key + 1);
    buckets_[key].items.push_back(entry);
    if (key < min_key_) min_key_ = key;
    ++in_buckets_;
  }
  // Precondition: !empty().
  Entry pop() {
    --size_;
    if (in_buckets_ == 0) return large_.pop();
    while (buckets_[min_key_].head == buckets_[min_key_].items.size()) ++min_key_;
    Bucket& b = buckets_[min_key_];
    Entry entry = b.items[b.head++];
    if (b.head == b.items.size()) {
      b.items.clear();
      b.head = 0;
    }
    --in_buckets_;
    return entry;
  }

 private:
  struct Bucket {
    std::vector<Entry> items;
    std::size_t head = 0;
  };
  std::vector<Bucket> buckets_;
  HeapOpenList<Entry> large_;
  int min_key_ = 0;
  std::size_t size_ = 0;
  std::size_t in_buckets_ = 0;
};

}  // namespace mars::planner
