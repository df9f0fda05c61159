// One array of T' (a per-state field, the CSR of its transitions): owned while T' is built
// or read from ts.json, or a read-only view into a mapped binary T' (reactive/tprime/ts_binary.h),
// so that opening a large T' copies nothing. A view of a large array carries a BlockCheck:
// each block is checked (checksum, value ranges) the first time one of its values is read,
// so a query reads the pages it uses and no others, and a damaged block is still refused
// before anything is taken from it.
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <vector>

namespace mars::reactive {

// Blocks of 2^shift records of one mapped array, each verified once, on first use.
class BlockCheck {
 public:
  // Checks records [first, end) and throws (InputError) when they do not fit.
  using Verify = std::function<void(std::size_t first, std::size_t end)>;

  BlockCheck(std::size_t records, int shift, Verify verify)
      : records_(records),
        shift_(shift),
        blocks_(records == 0 ? 0 : ((records - 1) >> shift) + 1),
        done_(std::make_unique<std::atomic<std::uint8_t>[]>(blocks_)),
        verify_(std::move(verify)) {}

  void touch(std::size_t record) const {
    const std::size_t block = record >> shift_;
    if (block < blocks_ && done_[block].load(std::memory_order_acquire) != 0) return;
    verify_block(block);
  }
  // The blocks holding records [first, end).
  void touch_range(std::size_t first, std::size_t end) const {
    if (first >= end) return;
    for (std::size_t b = first >> shift_, last = (end - 1) >> shift_; b <= last; ++b)
      if (b >= blocks_ || done_[b].load(std::memory_order_acquire) == 0) verify_block(b);
  }
  // Every block (a writer or a whole-graph pass).
  void touch_all() const {
    for (std::size_t b = 0; b < blocks_; ++b)
      if (done_[b].load(std::memory_order_acquire) == 0) verify_block(b);
  }
  std::size_t blocks() const { return blocks_; }
  std::size_t blocks_checked() const {
    std::size_t n = 0;
    for (std::size_t b = 0; b < blocks_; ++b) n += done_[b].load(std::memory_order_relaxed);
    return n;
  }

 private:
  void verify_block(std::size_t block) const {
    if (block >= blocks_) return;  // past the end: nothing stored there to check
    const std::size_t first = block << shift_;
    const std::size_t end = first + (std::size_t{1} << shift_);
    verify_(first, end < records_ ? end : records_);
    done_[block].store(1, std::memory_order_release);  // a race only verifies twice
  }

  std::size_t records_;
  int shift_;
  std::size_t blocks_;
  std::unique_ptr<std::atomic<std::uint8_t>[]> done_;
  Verify verify_;
};

template <typename T>
class Column {
 public:
  using value_type = T;
  Column() = default;
  explicit Column(std::vector<T> values) : own_(std::move(values)) {}

  std::size_t size() const { return view_ ? span_.size() : own_.size(); }
  bool empty() const { return size() == 0; }
  const T& operator[](std::size_t i) const {
    if (!view_) return own_[i];
    if (check_ != nullptr) check_->touch(i);
    return span_[i];
  }
  // All values (checked first when they are a checked view).
  std::span<const T> span() const {
    if (!view_) return std::span<const T>(own_);
    if (check_ != nullptr) check_->touch_all();
    return span_;
  }

  // Values [first, end) (their blocks checked first when they are a checked view).
  std::span<const T> range(std::size_t first, std::size_t end) const {
    if (!view_) return std::span<const T>(own_).subspan(first, end - first);
    if (check_ != nullptr) check_->touch_range(first, end);
    return span_.subspan(first, end - first);
  }
  const BlockCheck* check() const { return check_; }
  // All values without checking them: only to view them elsewhere with check().
  std::span<const T> span_unchecked() const { return view_ ? span_ : std::span<const T>(own_); }

  // The owned values, to build or change (a view is copied first).
  std::vector<T>& owned() {
    if (view_) {
      const std::span<const T> values = span();
      own_.assign(values.begin(), values.end());
      view_ = false;
      check_ = nullptr;
    }
    return own_;
  }
  void assign(std::vector<T> values) {
    own_ = std::move(values);
    view_ = false;
    check_ = nullptr;
  }
  // Reads `values` where they lie; they (and `check`, which verifies a block before its
  // first read; null when they were checked already) must outlive the column.
  void view(std::span<const T> values, const BlockCheck* check = nullptr) {
    own_.clear();
    span_ = values;
    view_ = true;
    check_ = check;
  }

 private:
  std::vector<T> own_;
  std::span<const T> span_;
  const BlockCheck* check_ = nullptr;
  bool view_ = false;
};

}  // namespace mars::reactive
