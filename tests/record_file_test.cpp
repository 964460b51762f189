// SPDX-License-Identifier: MIT
// The durable record file under every study store (output/record_file.hpp): the lines of
// every append() are in the file when it returns, and the sync thread's failure reaches the
// caller. Reference: the file's own bytes, and fdatasync's documented EINVAL for a descriptor
// that cannot be synced (a pipe).
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <fcntl.h>
#include <string>
#include <thread>

#include "support/test_helpers.hpp"
#include "vibroimpact/errors.hpp"
#include "vibroimpact/output/record_file.hpp"

namespace vibroimpact {
namespace {

using testing::read_text_file;
using testing::TempDir;

TEST(RecordFile, EveryAppendIsInTheFileWhenItReturnsFromManyThreads) {
  TempDir dir;
  const auto file = dir.path() / "records.txt";
  const int fd = ::open(file.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  ASSERT_GE(fd, 0);
  {
    RecordFile records(file, fd, -1, StoreDurability::SyncEveryRecord, "test store");
    std::thread other([&] {
      for (int i = 0; i < 200; ++i) records.append("b\n");
    });
    for (int i = 0; i < 200; ++i) {
      records.append("a\n");
      ASSERT_GE(read_text_file(file).size(), 2u * (i + 1));  // this thread's lines at least
    }
    other.join();
    EXPECT_EQ(read_text_file(file).size(), 800u);
  }  // the sync thread ends with the file
  EXPECT_EQ(read_text_file(file).size(), 800u);
}

TEST(RecordFile, AFailedSyncIsReportedByALaterAppend) {
  int pipe_fds[2];
  ASSERT_EQ(::pipe(pipe_fds), 0);
  ASSERT_EQ(::fcntl(pipe_fds[0], F_SETFL, O_NONBLOCK), 0);
  RecordFile records("pipe", pipe_fds[1], -1, StoreDurability::SyncEveryRecord, "test store");
  bool reported = false;
  char drain[64];
  for (int i = 0; i < 500 && !reported; ++i) {  // the sync runs on its own thread: at most 5 s
    try {
      records.append("x\n");
    } catch (const OutputError& e) {
      EXPECT_NE(std::string(e.what()).find("cannot sync the test store pipe: Invalid argument"), std::string::npos)
          << e.what();
      reported = true;
    }
    while (::read(pipe_fds[0], drain, sizeof drain) > 0) {
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  EXPECT_TRUE(reported);
  ::close(pipe_fds[0]);
}

}  // namespace
}  // namespace vibroimpact
