// SPDX-License-Identifier: MIT
#pragma once
// User errors: bad input (a case, a file, an option value) or an output that cannot be
// written. Every one is a UserError, which carries its parts apart (key, file, line, why), so
// that no caller has to take a message apart again. Expected numerical outcomes (divergence,
// step underflow) are not exceptions: they are statuses in results.
//
// The library names fields, never command-line flags: `key` is a dotted case-file key
// ("support.stiffness"), an options field ("regime.max_multiplicity"), or a study field
// ("sweep.axes[0]"). A front end that spells fields differently (the CLI's flags) rewrites
// the key when it reports the error (with_key()).
#include <stdexcept>
#include <string>

namespace vibroimpact {

class UserError : public std::runtime_error {
 public:
  /// what() is "FILE:LINE: key 'KEY': WHY" with a file, "KEY: WHY" without one, or "WHY"
  /// when no key is concerned; `line` is 1-based, 0 when unknown.
  UserError(std::string key, std::string why, std::string file = {}, long line = 0)
      : UserError(std::move(key), {}, std::move(why), std::move(file), line) {}

  const std::string& key() const { return key_; }      // may be empty
  const std::string& why() const { return why_; }      // the reason alone, without the key
  const std::string& given() const { return given_; }  // the text given for the field, may be empty
  const std::string& file() const { return file_; }    // may be empty
  long line() const { return line_; }                  // 0: unknown

  /// The message composed with another name for the key (e.g. the CLI's flag for a field).
  std::string message_with_key(const std::string& key) const { return compose(key, given_, why_, file_, line_); }

 protected:
  UserError(std::string key, std::string given, std::string why, std::string file, long line)
      : std::runtime_error(compose(key, given, why, file, line)),
        key_(std::move(key)),
        given_(std::move(given)),
        why_(std::move(why)),
        file_(std::move(file)),
        line_(line) {}

 private:
  static std::string compose(const std::string& key, const std::string& given, const std::string& why,
                             const std::string& file, long line) {
    std::string where;
    if (!file.empty()) where = file + ":" + std::to_string(line) + ": ";
    if (key.empty()) return where + why;
    const std::string named = given.empty() ? key : key + " '" + given + "'";
    return file.empty() ? named + ": " + why : where + "key '" + named + "': " + why;
  }

  std::string key_;
  std::string given_;
  std::string why_;
  std::string file_;
  long line_ = 0;
};

/// A case (or a value inside it) is not physical or not consistent. `key` is the dotted
/// case-file key (e.g. "support.stiffness"); the message says why.
class InvalidCase : public UserError {
 public:
  InvalidCase(std::string key, std::string why) : UserError(std::move(key), std::move(why)) {}
};

/// Bad input: an option value, a file that cannot be read, a bad line in a CSV. With only a
/// message, key and file are empty and why() is the message.
class InputError : public UserError {
 public:
  explicit InputError(std::string why) : UserError({}, std::move(why)) {}
  InputError(std::string key, std::string why, std::string file = {}, long line = 0)
      : UserError(std::move(key), std::move(why), std::move(file), line) {}
  /// The error of a text given for a field (a sweep axis "support.offset=20mm:45mm:26", a
  /// case override "frame.mass=3 t"): what() is "KEY 'GIVEN': WHY".
  static InputError about_text(std::string key, std::string given, std::string why) {
    return InputError(GivenText{}, std::move(key), std::move(given), std::move(why));
  }

 private:
  struct GivenText {};
  InputError(GivenText, std::string key, std::string given, std::string why)
      : UserError(std::move(key), std::move(given), std::move(why), {}, 0) {}
};

/// An options value is out of its bounds or inconsistent with another: `key` is the field
/// name ("regime.max_multiplicity", formats/option_fields.hpp).
class InvalidOption : public InputError {
 public:
  InvalidOption(std::string key, std::string why) : InputError(std::move(key), std::move(why)) {}
};

/// An output file or folder could not be written (permissions, disk full, ...), or the
/// output folder's state forbids the write (a sweep store that belongs to another study).
class OutputError : public UserError {
 public:
  explicit OutputError(std::string why) : UserError({}, std::move(why)) {}
  OutputError(std::string key, std::string why) : UserError(std::move(key), std::move(why)) {}
};

}  // namespace vibroimpact
