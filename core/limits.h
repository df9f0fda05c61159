// Time and memory limits shared by every long-running stage (translation, search,
// extension). Work loops call `ResourceLimits::check()` often; it is cheap (the clock and
// the resident set are read only every few thousand calls) and tells why to stop.
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

namespace mars {

enum class LimitHit { None, Time, Memory };

// "300", "300s", "5m", "1.5h" -> seconds. Throws UsageError on anything else.
double parse_duration_seconds(const std::string& text);
// "8G", "512M", "64K", "1000000B"; a plain number is MiB (as Fast Downward's driver).
std::size_t parse_memory_bytes(const std::string& text);

// Resident set size and its peak (VmHWM) of this process, in bytes; 0 where unknown.
std::size_t current_rss_bytes();
std::size_t peak_rss_bytes();

class ResourceLimits {
 public:
  ResourceLimits();
  ResourceLimits(std::optional<double> time_limit_s, std::optional<std::size_t> memory_bytes);

  // Also caps the address space at a little over the memory limit, so an allocation
  // that would overshoot throws std::bad_alloc (mapped to exit 22 in main) instead of
  // the kernel killing the process.
  void install_address_space_cap() const;

  // Also stop once the calling thread has used `seconds` of CPU time from now: a budget a
  // loaded machine does not shrink (plan improvement's). Only the thread that set it may check.
  void limit_thread_cpu(double seconds);
  // CPU seconds left of that budget (none when there is none).
  std::optional<double> thread_cpu_left() const;
  // CPU time the calling thread has used since these limits were made (the run's start).
  double thread_cpu_used() const;

  LimitHit check();      // amortised: real reads every `kCheckEvery` calls
  LimitHit check_now();  // reads the clock and memory at once
  double elapsed_seconds() const;
  std::optional<double> time_limit_seconds() const { return time_limit_s_; }
  std::optional<std::size_t> memory_limit_bytes() const { return memory_bytes_; }

 private:
  static constexpr std::uint32_t kCheckEvery = 1024;
  // Under a CPU budget (a fraction of a second) more often, so it is kept to a millisecond;
  // the thread's CPU clock is cheap to read.
  static constexpr std::uint32_t kCheckEveryUnderCpuBudget = 32;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  std::optional<double> time_limit_s_;
  std::optional<std::size_t> memory_bytes_;
  double cpu_start_s_;                 // the thread's CPU clock when made
  std::optional<double> cpu_limit_s_;  // of CPU time since then
  std::uint32_t calls_ = 0;
  LimitHit last_ = LimitHit::None;
};

// CPU time of the calling thread, in seconds: what a computation cost, without the time
// the scheduler gave other processes (a loaded machine inflates wall clocks, not this).
double thread_cpu_seconds();

class Timer {
 public:
  double seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }
  void reset() { start_ = std::chrono::steady_clock::now(); }

 private:
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

}  // namespace mars
