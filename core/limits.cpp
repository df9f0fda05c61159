#include "core/limits.h"

#include <fmt/format.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <ctime>
#include <fstream>

#include "core/error.h"

namespace mars {
namespace {

// Splits "12.5m" into 12.5 and "m"; throws when the number part is missing or malformed.
std::pair<double, std::string> split_number(const std::string& text, const char* what) {
  std::size_t pos = 0;
  double value = 0;
  try {
    value = std::stod(text, &pos);
  } catch (const std::exception&) {
    throw UsageError(fmt::format("invalid {} '{}'", what, text));
  }
  std::string unit = text.substr(pos);
  for (char& c : unit) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (!std::isfinite(value) || value < 0)
    throw UsageError(fmt::format("invalid {} '{}': must be a non-negative number", what, text));
  return {value, unit};
}

std::size_t read_status_kib(const char* field) {
  std::ifstream in("/proc/self/status");
  std::string line;
  const std::string prefix = std::string(field) + ":";
  while (std::getline(in, line)) {
    if (line.rfind(prefix, 0) == 0) return std::stoull(line.substr(prefix.size())) * 1024;
  }
  return 0;
}

}  // namespace

double parse_duration_seconds(const std::string& text) {
  auto [value, unit] = split_number(text, "duration");
  if (unit.empty() || unit == "s") return value;
  if (unit == "ms") return value / 1000.0;
  if (unit == "m" || unit == "min") return value * 60.0;
  if (unit == "h") return value * 3600.0;
  throw UsageError(fmt::format("invalid duration '{}': use a number with s, m or h", text));
}

std::size_t parse_memory_bytes(const std::string& text) {
  auto [value, unit] = split_number(text, "memory size");
  double factor = 0;
  if (unit == "b")
    factor = 1;
  else if (unit == "k" || unit == "kb" || unit == "kib")
    factor = 1024.0;
  else if (unit.empty() || unit == "m" || unit == "mb" || unit == "mib")
    factor = 1024.0 * 1024;
  else if (unit == "g" || unit == "gb" || unit == "gib")
    factor = 1024.0 * 1024 * 1024;
  else
    throw UsageError(fmt::format("invalid memory size '{}': use K, M or G", text));
  return static_cast<std::size_t>(value * factor);
}

std::size_t current_rss_bytes() {
  std::ifstream in("/proc/self/statm");
  std::size_t size = 0, resident = 0;
  if (!(in >> size >> resident)) return 0;
  return resident * static_cast<std::size_t>(sysconf(_SC_PAGESIZE));
}

std::size_t peak_rss_bytes() { return read_status_kib("VmHWM"); }

ResourceLimits::ResourceLimits() : cpu_start_s_(thread_cpu_seconds()) {}

ResourceLimits::ResourceLimits(std::optional<double> time_limit_s,
                               std::optional<std::size_t> memory_bytes)
    : time_limit_s_(time_limit_s),
      memory_bytes_(memory_bytes),
      cpu_start_s_(thread_cpu_seconds()) {}

#if defined(__SANITIZE_ADDRESS__)
constexpr bool kAddressSanitizer = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr bool kAddressSanitizer = true;
#else
constexpr bool kAddressSanitizer = false;
#endif
#else
constexpr bool kAddressSanitizer = false;
#endif

void ResourceLimits::install_address_space_cap() const {
  // AddressSanitizer maps terabytes of shadow memory: under a cap it cannot start. The soft
  // check in check() still stops the search (the sanitizer build of the tests).
  if (!memory_bytes_ || kAddressSanitizer) return;
  // Headroom for code, stacks and allocator slack: the soft check in check() stops the
  // search cleanly first; the cap is only a backstop.
  const rlim_t cap = static_cast<rlim_t>(*memory_bytes_) + (256u << 20);
  rlimit limit{cap, cap};
  rlimit current{};
  if (getrlimit(RLIMIT_AS, &current) == 0 && current.rlim_max != RLIM_INFINITY &&
      current.rlim_max < cap)
    limit = {current.rlim_max, current.rlim_max};
  setrlimit(RLIMIT_AS, &limit);
}

double ResourceLimits::elapsed_seconds() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

double thread_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + static_cast<double>(t.tv_nsec) * 1e-9;
}

double ResourceLimits::thread_cpu_used() const { return thread_cpu_seconds() - cpu_start_s_; }

void ResourceLimits::limit_thread_cpu(double seconds) {
  cpu_limit_s_ = thread_cpu_used() + seconds;
}

std::optional<double> ResourceLimits::thread_cpu_left() const {
  if (!cpu_limit_s_) return std::nullopt;
  return std::max(0.0, *cpu_limit_s_ - thread_cpu_used());
}

LimitHit ResourceLimits::check() {
  if (last_ != LimitHit::None) return last_;
  if (++calls_ < (cpu_limit_s_ ? kCheckEveryUnderCpuBudget : kCheckEvery)) return LimitHit::None;
  calls_ = 0;
  return check_now();
}

LimitHit ResourceLimits::check_now() {
  if (time_limit_s_ && elapsed_seconds() >= *time_limit_s_) return last_ = LimitHit::Time;
  if (cpu_limit_s_ && thread_cpu_used() >= *cpu_limit_s_) return last_ = LimitHit::Time;
  if (memory_bytes_ && current_rss_bytes() >= *memory_bytes_) return last_ = LimitHit::Memory;
  return LimitHit::None;
}

}  // namespace mars
