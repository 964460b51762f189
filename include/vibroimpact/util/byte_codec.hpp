// SPDX-License-Identifier: MIT
#pragma once
// Exact binary encoding of values for sending them between the processes of one job: numbers
// as their bytes (doubles bit for bit, NaN included), strings and vectors with their length.
// Only for processes of one build on one architecture (the ranks of an MPI job); files use
// text formats.
#include <cstdint>
#include <cstring>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

namespace vibroimpact {

class ByteWriter {
 public:
  template <class T>
  requires std::is_arithmetic_v<T> || std::is_enum_v<T>
  void put(T v) {
    const std::size_t at = bytes_.size();
    bytes_.resize(at + sizeof v);
    std::memcpy(bytes_.data() + at, &v, sizeof v);
  }
  void put(const std::string& s) {
    put<std::uint64_t>(s.size());
    bytes_ += s;
  }
  template <class T>
  void put(const std::optional<T>& v) {
    put<bool>(v.has_value());
    if (v) put(*v);
  }
  /// Elements of other types are written by encode(ByteWriter&, const T&), found by ADL.
  template <class T>
  void put(const std::vector<T>& v) {
    put<std::uint64_t>(v.size());
    for (const auto& x : v) {
      if constexpr (std::is_arithmetic_v<T> || std::is_enum_v<T> || std::is_same_v<T, std::string>) put(x);
      else encode(*this, x);
    }
  }
  const std::string& bytes() const { return bytes_; }

 private:
  std::string bytes_;
};

class ByteReader {
 public:
  explicit ByteReader(std::string_view bytes) : bytes_(bytes) {}

  template <class T>
  requires std::is_arithmetic_v<T> || std::is_enum_v<T>
  void get(T& v) {
    need(sizeof v);
    std::memcpy(&v, bytes_.data() + pos_, sizeof v);
    pos_ += sizeof v;
  }
  void get(std::string& s) {
    const std::size_t n = length();
    need(n);
    s.assign(bytes_.substr(pos_, n));
    pos_ += n;
  }
  template <class T>
  void get(std::optional<T>& v) {
    bool has = false;
    get(has);
    v.reset();
    if (has) get(v.emplace());
  }
  /// Elements of other types are read by decode(ByteReader&, T&), found by ADL.
  template <class T>
  void get(std::vector<T>& v) {
    v.resize(length());
    for (auto& x : v) {
      if constexpr (std::is_arithmetic_v<T> || std::is_enum_v<T> || std::is_same_v<T, std::string>) get(x);
      else decode(*this, x);
    }
  }
  bool at_end() const { return pos_ == bytes_.size(); }

 private:
  std::size_t length() {
    std::uint64_t n = 0;
    get(n);
    if (n > bytes_.size() - pos_) throw std::runtime_error("byte codec: length beyond the data");
    return static_cast<std::size_t>(n);
  }
  void need(std::size_t n) const {
    if (n > bytes_.size() - pos_) throw std::runtime_error("byte codec: data ends early");
  }
  std::string_view bytes_;
  std::size_t pos_ = 0;
};

}  // namespace vibroimpact
