// Progress and figures on stderr (stdout carries only results). One verbosity setting for
// the whole process, set once by the command line.
#pragma once

#include <fmt/format.h>

#include <cstdio>

namespace mars {

enum class Verbosity { Quiet, Normal, Verbose };

void set_verbosity(Verbosity verbosity);
Verbosity verbosity();

template <typename... Args>
void progress(fmt::format_string<Args...> format, Args&&... args) {
  if (verbosity() == Verbosity::Quiet) return;
  fmt::print(stderr, "[mars] {}\n", fmt::format(format, std::forward<Args>(args)...));
}

template <typename... Args>
void verbose(fmt::format_string<Args...> format, Args&&... args) {
  if (verbosity() != Verbosity::Verbose) return;
  fmt::print(stderr, "[mars] {}\n", fmt::format(format, std::forward<Args>(args)...));
}

template <typename... Args>
void warning(fmt::format_string<Args...> format, Args&&... args) {
  fmt::print(stderr, "warning: {}\n", fmt::format(format, std::forward<Args>(args)...));
}

}  // namespace mars
