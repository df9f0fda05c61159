// What the process writes on stderr (fd 2: the network threads write there too) while the
// capture lives, for tests that check what a transport said.
#pragma once

#include <fcntl.h>
#include <unistd.h>

#include <cstdio>
#include <string>

#include "tests/support/test_support.h"

namespace mars::test {

class StderrCapture {
 public:
  StderrCapture() : saved_(dup(STDERR_FILENO)) {
    std::fflush(stderr);
    const int fd = ::open((dir_ / "stderr").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(fd, STDERR_FILENO);
    ::close(fd);
  }
  ~StderrCapture() { restore(); }
  StderrCapture(const StderrCapture&) = delete;
  StderrCapture& operator=(const StderrCapture&) = delete;
  std::string text() {
    restore();
    return read_text(dir_ / "stderr");
  }

 private:
  void restore() {
    if (saved_ < 0) return;
    std::fflush(stderr);
    dup2(saved_, STDERR_FILENO);
    ::close(saved_);
    saved_ = -1;
  }
  TempDir dir_;
  int saved_;
};

}  // namespace mars::test
