// SPDX-License-Identifier: Apache-2.0
// Clang-style diagnostic printing (ir/): position, severity, message, source line, caret, notes.
#include "ir/diagnostics.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <atomic>
#include <ostream>

namespace mpg {

namespace {
constexpr const char* kWarningNames[] = {"unreachable",       "renormalized", "unused-attribute",
                                         "endless-recursion", "library",      "dead-assignment",
                                         "scheme-overwrite"};
constexpr std::size_t kMaxShownLine = 160;

// Replaces bytes that would garble a terminal (control bytes, invalid UTF-8) with '?', and
// clips long lines to a window around the caret column. Returns the caret's new column.
std::uint32_t sanitized_line(std::string_view line, std::uint32_t caret, std::string& out) {
  std::size_t from = 0;
  if (line.size() > kMaxShownLine && caret > kMaxShownLine / 2) from = caret - kMaxShownLine / 2;
  std::size_t to = std::min(line.size(), from + kMaxShownLine);
  out.clear();
  for (std::size_t i = from; i < to; ++i) {
    auto c = static_cast<unsigned char>(line[i]);
    out.push_back(c == '\t' ? ' ' : (c < 0x20 || c >= 0x7f) ? '?' : static_cast<char>(c));
  }
  return caret - static_cast<std::uint32_t>(from);
}

/// What an error without a position starts with (the command), or "".
std::string& origin() {
  static std::string name;
  return name;
}

void print_one(std::ostream& out, const SourceManager& sources, SourceRange range,
               const char* label, const std::string& message, bool color) {
  const char* tint = "";
  const char* reset = color ? "\033[0m" : "";
  if (color) tint = label[0] == 'e' ? "\033[1;31m" : label[0] == 'w' ? "\033[1;35m" : "\033[1;36m";
  if (!range.valid()) {
    // A note belongs to the diagnostic above it; anything else says which command it is from.
    if (label[0] != 'n' && !origin().empty()) out << origin() << ": ";
    out << tint << label << ":" << reset << " " << message << "\n";
    return;
  }
  const SourceFile& file = sources.file(range.file);
  LineColumn at = file.line_column(range.begin);
  out << file.name() << ":" << at.line << ":" << at.column << ": " << tint << label << ":" << reset
      << " " << message << "\n";
  std::string shown;
  std::string_view line = file.line_text(at.line);
  std::uint32_t caret = sanitized_line(line, at.column - 1, shown);
  if (shown.empty() && line.empty() && file.text().empty()) return;
  out << shown << "\n" << std::string(caret, ' ') << "^";
  // Underline the rest of the range on the same line.
  LineColumn end = file.line_column(range.end > range.begin ? range.end : range.begin);
  if (end.line == at.line && end.column > at.column + 1) {
    std::size_t len = std::min<std::size_t>(end.column - at.column - 1, shown.size() - caret);
    out << std::string(len, '~');
  }
  out << "\n";
}
}  // namespace

const char* warning_name(Warning w) {
  return kWarningNames[static_cast<int>(w)];
}

Warning warning_from_name(std::string_view name) {
  for (int i = 0; i < static_cast<int>(Warning::Count); ++i)
    if (name == kWarningNames[i]) return static_cast<Warning>(i);
  return Warning::Count;
}

namespace {
std::atomic<std::size_t> g_default_max_errors{Diagnostics::kDefaultMaxErrors};
}  // namespace

void Diagnostics::set_origin(std::string name) {
  origin() = std::move(name);
}

void Diagnostics::set_default_max_errors(std::size_t n) {
  g_default_max_errors.store(n);
}
std::size_t Diagnostics::default_max_errors() {
  return g_default_max_errors.load();
}

namespace {
/// Counts one more diagnostic of a kind as stored, or (beyond `limit`, 0: none) as dropped.
bool over_limit(std::size_t limit, std::size_t& stored, std::size_t& dropped) {
  if (limit == 0 || stored < limit) {
    ++stored;
    return false;
  }
  ++dropped;
  return true;
}
}  // namespace

bool Diagnostics::drop_error() {
  return over_limit(max_errors_, stored_errors_, dropped_errors_);
}

bool Diagnostics::drop_warning() {
  return over_limit(max_errors_, stored_warnings_, dropped_warnings_);
}

Diagnostic& Diagnostics::error(SourceRange range, std::string message) {
  if (drop_error()) {
    scratch_ = {};
    return scratch_;
  }
  items_.push_back({Severity::Error, range, std::move(message), {}, Warning::Count});
  return items_.back();
}

Diagnostic& Diagnostics::warning(Warning kind, SourceRange range, std::string message) {
  if (disabled_[static_cast<int>(kind)]) {
    scratch_ = {};
    return scratch_;
  }
  Severity severity = warnings_as_errors_ ? Severity::Error : Severity::Warning;
  if (severity == Severity::Error ? drop_error() : drop_warning()) {
    scratch_ = {};
    return scratch_;
  }
  items_.push_back({severity, range, std::move(message), {}, kind});
  return items_.back();
}

void Diagnostics::disable_all_warnings() {
  for (bool& d : disabled_) d = true;
}

bool Diagnostics::has_errors() const {
  return error_count() > 0;
}

std::size_t Diagnostics::error_count() const {
  return stored_errors_ + dropped_errors_;
}

void Diagnostics::print(std::ostream& out, const SourceManager& sources, bool color) const {
  std::vector<const Diagnostic*> sorted;
  sorted.reserve(items_.size());
  for (const Diagnostic& d : items_) sorted.push_back(&d);
  std::stable_sort(sorted.begin(), sorted.end(), [](const Diagnostic* a, const Diagnostic* b) {
    if (a->range.file != b->range.file) return a->range.file < b->range.file;
    return a->range.begin < b->range.begin;
  });
  // Every kept error, and warnings while the total stays within the limit.
  std::size_t warnings_left = max_errors_ == 0               ? items_.size()
                              : stored_errors_ < max_errors_ ? max_errors_ - stored_errors_
                                                             : 0;
  std::size_t hidden_warnings = dropped_warnings_;
  for (const Diagnostic* d : sorted) {
    if (d->severity == Severity::Warning) {
      if (warnings_left == 0) {
        ++hidden_warnings;
        continue;
      }
      --warnings_left;
    }
    print_one(out, sources, d->range, d->severity == Severity::Error ? "error" : "warning",
              d->severity == Severity::Warning
                  ? fmt::format("{} [-W{}]", d->message, warning_name(d->warning))
                  : d->message,
              color);
    for (const DiagnosticNote& n : d->notes)
      print_one(out, sources, n.range, "note", n.message, color);
  }
  if (dropped_errors_ == 0 && hidden_warnings == 0) return;
  auto count = [](std::size_t n, const char* what) {
    return fmt::format("{} more {}{}", with_thousands(n), what, n == 1 ? "" : "s");
  };
  std::string hidden =
      dropped_errors_ > 0 && hidden_warnings > 0
          ? count(dropped_errors_, "error") + " and " + count(hidden_warnings, "warning")
      : dropped_errors_ > 0 ? count(dropped_errors_, "error")
                            : count(hidden_warnings, "warning");
  out << fmt::format("... and {} (--max-errors 0 shows every diagnostic)\n", hidden);
}

std::string with_thousands(std::size_t n) {
  std::string digits = std::to_string(n);
  std::string out;
  for (std::size_t i = 0; i < digits.size(); ++i) {
    if (i > 0 && (digits.size() - i) % 3 == 0) out += ',';
    out += digits[i];
  }
  return out;
}

std::string format_position(const SourceManager& sources, SourceRange range) {
  if (!range.valid()) return "<unknown>";
  const SourceFile& file = sources.file(range.file);
  LineColumn at = file.line_column(range.begin);
  return fmt::format("{}:{}:{}", file.name(), at.line, at.column);
}

}  // namespace mpg
