// Work items 0, 1, 2, ... computed by a few threads ahead of their turn and taken in order:
// T''s seed searches read only the task and the kernels, never T' itself, so a seed can be
// searched while the seeds before it are still entering T', and T' comes out the same
// whatever the number of threads. With one thread nothing runs ahead: take(k) computes item
// k itself, as a plain loop would.
#pragma once

#include <condition_variable>
#include <cstddef>
#include <exception>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

namespace mars::reactive {

template <typename Result>
class OrderedPool {
 public:
  // work(k, worker): item k, computed by worker `worker` in [0, threads) (its own scratch).
  using Work = std::function<Result(std::size_t item, int worker)>;

  OrderedPool(int threads, std::size_t items, Work work, std::size_t ahead_per_thread = 32)
      : items_(items), work_(std::move(work)), ahead_(ahead_per_thread * threads) {
    if (threads <= 1) return;
    for (int w = 0; w < threads; ++w) workers_.emplace_back([this, w] { loop(w); });
  }
  ~OrderedPool() {
    {
      std::lock_guard lock(mutex_);
      stop_ = true;
    }
    wanted_.notify_all();
    for (std::thread& t : workers_) t.join();
  }
  OrderedPool(const OrderedPool&) = delete;
  OrderedPool& operator=(const OrderedPool&) = delete;

  // Item k (each taken once, in increasing order); rethrows what computing it threw.
  Result take(std::size_t k) {
    if (workers_.empty()) return work_(k, 0);
    std::unique_lock lock(mutex_);
    next_taken_ = k + 1;
    wanted_.notify_all();
    done_.wait(lock, [&] { return results_.count(k) > 0; });
    Slot slot = std::move(results_.at(k));
    results_.erase(k);
    lock.unlock();
    if (slot.error) std::rethrow_exception(slot.error);
    return std::move(*slot.result);
  }

 private:
  struct Slot {
    std::optional<Result> result;
    std::exception_ptr error;
  };

  void loop(int worker) {
    for (;;) {
      std::size_t k;
      {
        std::unique_lock lock(mutex_);
        wanted_.wait(lock,
                     [&] { return stop_ || (next_ < items_ && next_ < next_taken_ + ahead_); });
        if (stop_) return;
        k = next_++;
      }
      Slot slot;
      try {
        slot.result.emplace(work_(k, worker));
      } catch (...) {
        slot.error = std::current_exception();
      }
      {
        std::lock_guard lock(mutex_);
        results_.emplace(k, std::move(slot));
      }
      done_.notify_all();
    }
  }

  std::size_t items_;
  Work work_;
  std::size_t ahead_;  // items computed beyond the last one taken, at most
  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable wanted_, done_;
  std::map<std::size_t, Slot> results_;
  std::size_t next_ = 0;        // the next item a worker takes up
  std::size_t next_taken_ = 0;  // items below it were taken (or are being waited for)
  bool stop_ = false;
};

}  // namespace mars::reactive
