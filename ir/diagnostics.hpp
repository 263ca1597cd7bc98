// SPDX-License-Identifier: Apache-2.0
// The diagnostics sink and its clang-style printer, shared by every stage (ir/). Stages report
// into a Diagnostics; the driver prints them once, sorted by position.
#pragma once

#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

#include "ir/source.hpp"

namespace mpg {

enum class Severity : std::uint8_t { Error, Warning, Note };

/// Warnings that can be switched off one by one (`-Wno-NAME`) or all at once (`-w`).
enum class Warning : std::uint8_t {
  Unreachable,   ///< a non-terminal that START never derives
  Renormalized,  ///< probabilities of a rule were rescaled by --renormalize
  UnusedAttribute,
  LeftRecursion,    ///< a cycle the runtime evaluates before anything can fail (never terminates)
  Library,          ///< `mpgc check`: the grammar's ProMP library is missing
  DeadAssignment,   ///< a value overwritten before anything reads it
  SchemeOverwrite,  ///< a scheme's statement overwrites the grammar's (or another scheme's)
  Count
};
/// The flag name of a warning, as in `-Wno-unreachable`.
const char* warning_name(Warning w);
/// Parses a flag name; returns Warning::Count when unknown.
Warning warning_from_name(std::string_view name);

/// An attached explanation, printed after its diagnostic.
struct DiagnosticNote {
  SourceRange range;  ///< may be invalid: the note then has no position
  std::string message;
};

struct Diagnostic {
  Severity severity = Severity::Error;
  SourceRange range;  ///< may be invalid for whole-run errors
  std::string message;
  std::vector<DiagnosticNote> notes;
  Warning warning = Warning::Count;  ///< which warning, for Severity::Warning
};

/// Collects diagnostics of one run. Never throws; printing sorts them by file and offset.
class Diagnostics {
 public:
  Diagnostic& error(SourceRange range, std::string message);
  /// Records a warning unless it is disabled; returns a scratch diagnostic when it is.
  Diagnostic& warning(Warning kind, SourceRange range, std::string message);

  void disable(Warning w) { disabled_[static_cast<int>(w)] = true; }
  void disable_all_warnings();
  void set_warnings_as_errors(bool on) { warnings_as_errors_ = on; }
  /// Keeps at most `n` errors and `n` warnings (0: no limit; default kDefaultMaxErrors); later
  /// ones are only counted. print shows every kept error and warnings up to `n` diagnostics in
  /// all, and closes the list with what it hid ("... and N more errors and M more warnings").
  /// Bounds the memory and the output of a run on a file full of errors.
  void set_max_errors(std::size_t n) { max_errors_ = n; }
  static constexpr std::size_t kDefaultMaxErrors = 50;
  /// What print writes before a diagnostic without a position ("mpgc run: error: …"): the
  /// driver sets its command once, before any output; "" (the default) writes nothing.
  static void set_origin(std::string name);
  /// The limit every Diagnostics created afterwards starts with (the driver's --max-errors).
  static void set_default_max_errors(std::size_t n);
  /// Errors counted but not kept because of the limit.
  [[nodiscard]] std::size_t dropped_errors() const { return dropped_errors_; }
  /// Warnings counted but not kept because of the limit.
  [[nodiscard]] std::size_t dropped_warnings() const { return dropped_warnings_; }

  [[nodiscard]] bool has_errors() const;
  [[nodiscard]] std::size_t error_count() const;
  [[nodiscard]] const std::vector<Diagnostic>& all() const { return items_; }
  /// The stored diagnostic at `index` of all(), to add notes to; null when there is none.
  Diagnostic* stored(std::size_t index) { return index < items_.size() ? &items_[index] : nullptr; }
  void clear() {
    items_.clear();
    stored_errors_ = dropped_errors_ = stored_warnings_ = dropped_warnings_ = 0;
  }

  /// Prints `file:line:col: error: message`, the source line and a caret, then the notes.
  /// Diagnostics are sorted by (file, offset); stable for equal positions.
  void print(std::ostream& out, const SourceManager& sources, bool color = false) const;

 private:
  std::vector<Diagnostic> items_;
  Diagnostic scratch_;
  bool disabled_[static_cast<int>(Warning::Count)] = {};
  bool warnings_as_errors_ = false;
  std::size_t max_errors_ = default_max_errors();
  std::size_t stored_errors_ = 0;
  std::size_t dropped_errors_ = 0;
  std::size_t stored_warnings_ = 0;
  std::size_t dropped_warnings_ = 0;
  /// True (and counted) when one more error would exceed the limit.
  bool drop_error();
  /// True (and counted) when one more warning would exceed the limit.
  bool drop_warning();
  static std::size_t default_max_errors();
};

/// `n` with a comma every three digits: 4999950 -> "4,999,950".
std::string with_thousands(std::size_t n);

/// Formats one position as `file:line:col` (or the file name alone for an invalid range).
std::string format_position(const SourceManager& sources, SourceRange range);

}  // namespace mpg
