#pragma once
// Makes the writes of a scope fail as a full disk would, for any user (root included): a file size limit
// (RLIMIT_FSIZE), with SIGXFSZ ignored so that the write returns EFBIG instead of ending the process.
#include <gtest/gtest.h>
#include <sys/resource.h>

#include <csignal>

namespace semiactive::testing {

class FileSizeLimit {
 public:
  /// Files cannot grow beyond `bytes` until the object is destroyed.
  explicit FileSizeLimit(rlim_t bytes) {
    EXPECT_EQ(::getrlimit(RLIMIT_FSIZE, &saved_), 0);
    previous_ = std::signal(SIGXFSZ, SIG_IGN);
    rlimit small = saved_;
    small.rlim_cur = bytes;
    EXPECT_EQ(::setrlimit(RLIMIT_FSIZE, &small), 0);
  }
  ~FileSizeLimit() {
    ::setrlimit(RLIMIT_FSIZE, &saved_);
    std::signal(SIGXFSZ, previous_);
  }
  FileSizeLimit(const FileSizeLimit&) = delete;
  FileSizeLimit& operator=(const FileSizeLimit&) = delete;

 private:
  rlimit saved_{};
  void (*previous_)(int) = nullptr;
};

}  // namespace semiactive::testing
