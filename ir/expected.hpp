// SPDX-License-Identifier: Apache-2.0
// The one Expected-style result of the project (ir/, below every stage): a value or an error
// message. Bad user input (an inconsistent grammar, a malformed library) comes back this way,
// never as an abort or a stray exception.
#pragma once

#include <cassert>
#include <string>
#include <utility>
#include <variant>

namespace mpg {

/// The error half of an Expected: a human-readable message that names the file, symbol,
/// primitive or field (no trailing period or newline).
struct Error {
  std::string message;
};

/// An Error from an already formatted message.
inline Error make_error(std::string message) {
  return Error{std::move(message)};
}

/// Either a T or an Error: `if (auto r = f()) use(*r); else report(r.error());`
template <class T>
class Expected {
 public:
  Expected(T value) : data_(std::move(value)) {}      // NOLINT(google-explicit-constructor)
  Expected(Error error) : data_(std::move(error)) {}  // NOLINT(google-explicit-constructor)

  [[nodiscard]] bool has_value() const { return data_.index() == 0; }
  [[nodiscard]] bool ok() const { return has_value(); }
  explicit operator bool() const { return has_value(); }

  [[nodiscard]] T& value() & {
    assert(has_value());
    return std::get<0>(data_);
  }
  [[nodiscard]] const T& value() const& {
    assert(has_value());
    return std::get<0>(data_);
  }
  [[nodiscard]] T&& value() && {
    assert(has_value());
    return std::get<0>(std::move(data_));
  }
  T& operator*() & { return value(); }
  const T& operator*() const& { return value(); }
  T* operator->() { return &value(); }
  const T* operator->() const { return &value(); }

  /// The message; only valid when !has_value().
  [[nodiscard]] const std::string& error() const {
    assert(!has_value());
    return std::get<1>(data_).message;
  }

 private:
  std::variant<T, Error> data_;
};

/// Expected<void>: success or an Error.
template <>
class Expected<void> {
 public:
  Expected() = default;
  Expected(Error error) : error_(std::move(error.message)), ok_(false) {}  // NOLINT

  [[nodiscard]] bool has_value() const { return ok_; }
  [[nodiscard]] bool ok() const { return ok_; }
  explicit operator bool() const { return ok_; }
  [[nodiscard]] const std::string& error() const { return error_; }

 private:
  std::string error_;
  bool ok_ = true;
};

}  // namespace mpg
