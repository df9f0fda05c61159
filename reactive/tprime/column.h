// One array of T' (a per-state field, the CSR of its transitions): owned while T' is built
// or read from ts.json, or a read-only view into a mapped binary T' (reactive/ts_binary.h),
// so that opening a large T' copies nothing.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

namespace mars::reactive {

template <typename T>
class Column {
 public:
  using value_type = T;
  Column() = default;
  explicit Column(std::vector<T> values) : own_(std::move(values)) {}

  std::size_t size() const { return view_ ? span_.size() : own_.size(); }
  bool empty() const { return size() == 0; }
  const T& operator[](std::size_t i) const { return view_ ? span_[i] : own_[i]; }
  std::span<const T> span() const { return view_ ? span_ : std::span<const T>(own_); }

  // The owned values, to build or change (a view is copied first).
  std::vector<T>& owned() {
    if (view_) {
      own_.assign(span_.begin(), span_.end());
      view_ = false;
    }
    return own_;
  }
  void assign(std::vector<T> values) {
    own_ = std::move(values);
    view_ = false;
  }
  // Reads `values` where they lie; they must outlive the column.
  void view(std::span<const T> values) {
    own_.clear();
    span_ = values;
    view_ = true;
  }

 private:
  std::vector<T> own_;
  std::span<const T> span_;
  bool view_ = false;
};

}  // namespace mars::reactive
