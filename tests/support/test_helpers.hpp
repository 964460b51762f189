// SPDX-License-Identifier: MIT
#pragma once
// Shared test helpers: expect-throw-with-message, temporary directories, file writing.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <string_view>

namespace vibroimpact::testing {

/// Runs `statement`, expects it to throw `Exception`, and checks that what() contains every
/// one of `fragments`. Reports the actual message on failure.
#define VIBROIMPACT_EXPECT_THROW_WITH(statement, Exception, ...)                                        \
  do {                                                                                                  \
    bool vibroimpact_thrown_ = false;                                                                   \
    try {                                                                                               \
      statement;                                                                                        \
    } catch (const Exception& vibroimpact_e_) {                                                         \
      vibroimpact_thrown_ = true;                                                                       \
      const std::string vibroimpact_msg_ = vibroimpact_e_.what();                                       \
      for (const std::string_view vibroimpact_fragment_ : {__VA_ARGS__})                                \
        EXPECT_NE(vibroimpact_msg_.find(vibroimpact_fragment_), std::string::npos)                      \
            << "message does not contain \"" << vibroimpact_fragment_ << "\":\n  " << vibroimpact_msg_; \
    } catch (const std::exception& vibroimpact_other_) {                                                \
      ADD_FAILURE() << #statement " threw the wrong exception type: " << vibroimpact_other_.what();     \
      vibroimpact_thrown_ = true;                                                                       \
    }                                                                                                   \
    if (!vibroimpact_thrown_) ADD_FAILURE() << #statement " did not throw " #Exception;                 \
  } while (false)

/// Relative + absolute closeness: |a - b| <= abs_tol + rel_tol * max(|a|, |b|).
inline ::testing::AssertionResult near_relative(double a, double b, double rel_tol, double abs_tol = 0.0) {
  if (std::abs(a - b) <= abs_tol + rel_tol * std::max(std::abs(a), std::abs(b))) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << a << " vs " << b << " (rel tol " << rel_tol << ", abs tol " << abs_tol << ")";
}

/// A fresh directory under the system temp dir, removed (recursively) on destruction.
class TempDir {
 public:
  TempDir() {
    std::random_device rd;
    const auto stamp = std::chrono::steady_clock::now().time_since_epoch().count();
    path_ = std::filesystem::temp_directory_path() /
            ("vibroimpact_test_" + std::to_string(stamp) + "_" + std::to_string(rd()));
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  const std::filesystem::path& path() const { return path_; }
  /// Writes `text` to path()/name and returns the full path.
  std::filesystem::path write(const std::string& name, std::string_view text) const {
    const auto p = path_ / name;
    std::filesystem::create_directories(p.parent_path());
    std::ofstream out(p, std::ios::binary);
    out << text;
    return p;
  }

 private:
  std::filesystem::path path_;
};

inline std::string read_text_file(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

}  // namespace vibroimpact::testing
