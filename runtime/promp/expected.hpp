// A minimal Expected-style result for the ProMP library (runtime/promp/): user-input failures
// (malformed JSON, CSV, sizes) come back as a message, never as an abort or a stray exception.
#pragma once

#include <string>
#include <utility>
#include <variant>

namespace mpg::promp {

/// A failure with a human-readable message that names the file, primitive and field.
struct Error {
  std::string message;
};

/// Either a value or an Error. Accessing the wrong alternative is a programming error.
template <class T>
class Expected {
 public:
  Expected(T value) : data_(std::move(value)) {}          // NOLINT: implicit by design
  Expected(Error error) : data_(std::move(error)) {}      // NOLINT: implicit by design

  [[nodiscard]] bool ok() const { return data_.index() == 0; }
  explicit operator bool() const { return ok(); }

  [[nodiscard]] T& value() & { return std::get<0>(data_); }
  [[nodiscard]] const T& value() const& { return std::get<0>(data_); }
  [[nodiscard]] T&& value() && { return std::get<0>(std::move(data_)); }
  T& operator*() & { return value(); }
  const T& operator*() const& { return value(); }
  T* operator->() { return &value(); }
  const T* operator->() const { return &value(); }

  /// The failure message; only valid when !ok().
  [[nodiscard]] const std::string& error() const { return std::get<1>(data_).message; }

 private:
  std::variant<T, Error> data_;
};

/// Builds an Error from a fmt-style message (the caller formats).
inline Error make_error(std::string message) { return Error{std::move(message)}; }

}  // namespace mpg::promp
