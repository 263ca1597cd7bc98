// SPDX-License-Identifier: Apache-2.0
// Recorded segments (runtime/promp/): CSV reading/writing with positioned errors, and learning
// a library from a set of segments.
#include "runtime/promp/segments.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <map>
#include <optional>
#include <set>

#include "util/files.hpp"

namespace mpg::promp {

std::string primitive_name_from_path(std::string_view path) {
  if (auto slash = path.find_last_of("/\\"); slash != std::string_view::npos) {
    path = path.substr(slash + 1);
  }
  if (auto dot = path.rfind('.'); dot != std::string_view::npos && dot > 0)
    path = path.substr(0, dot);
  size_t k = path.size();
  while (k > 0 && path[k - 1] >= '0' && path[k - 1] <= '9') --k;
  if (k < path.size() && k > 1 && (path[k - 1] == '_' || path[k - 1] == '-'))
    path = path.substr(0, k - 1);
  return std::string(path);
}

namespace {

std::string_view trim(std::string_view s) {
  auto is_space = [](char c) { return c == ' ' || c == '\t' || c == '\r'; };
  while (!s.empty() && is_space(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_space(s.back())) s.remove_suffix(1);
  return s;
}

struct Field {
  std::string_view text;  // trimmed
  int column;             // 1-based byte column of the field start
};

std::vector<Field> split_fields(std::string_view line) {
  std::vector<Field> out;
  size_t start = 0;
  while (true) {
    const size_t comma = line.find(',', start);
    const size_t end = comma == std::string_view::npos ? line.size() : comma;
    std::string_view raw = line.substr(start, end - start);
    size_t lead = 0;
    while (lead < raw.size() && (raw[lead] == ' ' || raw[lead] == '\t')) ++lead;
    out.push_back(Field{trim(raw), static_cast<int>(start + lead) + 1});
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return out;
}

}  // namespace

namespace {

/// The state of one CSV's parse: the header's columns, then the rows' samples.
class SegmentCsvParser {
 public:
  /// `recording`: the rows may change primitive (a whole demonstration), else one per file.
  SegmentCsvParser(std::string_view filename, bool recording)
      : filename_(filename), recording_(recording) {
    seg_.source = std::string(filename);
  }

  /// One non-blank, non-comment line (`line_no` 1-based); the error at its position.
  std::optional<Error> line(std::string_view line, int line_no) {
    const std::vector<Field> fields = split_fields(line);
    if (!have_header_) return header(fields, line_no);
    if (fields.size() != n_fields_) {
      const int col =
          fields.size() > n_fields_ ? fields[n_fields_].column : static_cast<int>(line.size()) + 1;
      return make_error(fmt::format("{}:{}:{}: ragged row: {} fields, the header has {}", filename_,
                                    line_no, col, fields.size(), n_fields_));
    }
    last_line_ = line_no;
    for (size_t i = 0; i < fields.size(); ++i)
      if (auto e = field(fields[i], static_cast<int>(i), line_no)) return e;
    for (int c : dof_cols_) {
      double v = 0.0;
      const Field& f = fields[static_cast<size_t>(c)];
      const char* first = f.text.data();
      if (*first == '+') ++first;
      std::from_chars(first, f.text.data() + f.text.size(), v);
      values_.push_back(v);
    }
    return std::nullopt;
  }

  /// The segment, once every line is read.
  Expected<Segment> finish() {
    if (!have_header_) return make_error(fmt::format("{}: empty file (no header)", filename_));
    if (times_.size() < 2) {
      return make_error(fmt::format("{}:{}:1: {} sample(s); a segment needs at least 2", filename_,
                                    std::max(last_line_, 1), times_.size()));
    }
    const auto T = static_cast<Eigen::Index>(times_.size());
    const auto D = static_cast<Eigen::Index>(dof_cols_.size());
    seg_.demo.time = Eigen::Map<const Eigen::VectorXd>(times_.data(), T);
    seg_.demo.positions =
        Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
            values_.data(), T, D);
    seg_.last_line = last_line_;
    if (recording_) return std::move(seg_);  // its primitives are what segmentation finds
    seg_.primitive = primitive_.empty() ? primitive_name_from_path(filename_) : primitive_;
    if (seg_.primitive.empty())
      return make_error(fmt::format("{}: cannot tell the primitive from the file name", filename_));
    return std::move(seg_);
  }

 private:
  // The header: `time` (or `t`), an optional `primitive`, and one column per DOF; or the
  // header of `mpgc run --trajectory`, whose positions are the DOFs.
  std::optional<Error> header(const std::vector<Field>& fields, int line_no) {
    have_header_ = true;
    n_fields_ = fields.size();
    if (const std::size_t dofs = trajectory_dofs(fields); dofs > 0) {
      time_col_ = 0;
      prim_col_ = 2;
      for (std::size_t d = 0; d < dofs; ++d) {
        dof_cols_.push_back(static_cast<int>(3 + d));
        seg_.dof_names.emplace_back(fields[3 + d].text);
      }
      return std::nullopt;
    }
    std::set<std::string_view> seen;
    for (size_t i = 0; i < fields.size(); ++i) {
      const Field& f = fields[i];
      if (f.text.empty()) {
        return make_error(
            fmt::format("{}:{}:{}: empty column name in the header", filename_, line_no, f.column));
      }
      if (!seen.insert(f.text).second) {
        return make_error(
            fmt::format("{}:{}:{}: duplicate column '{}'", filename_, line_no, f.column, f.text));
      }
      if (f.text == "time" || f.text == "t") {
        time_col_ = static_cast<int>(i);
      } else if (f.text == "primitive") {
        prim_col_ = static_cast<int>(i);
      } else {
        dof_cols_.push_back(static_cast<int>(i));
        seg_.dof_names.emplace_back(f.text);
      }
    }
    if (time_col_ < 0)
      return make_error(
          fmt::format("{}:{}:1: the header has no 'time' column", filename_, line_no));
    if (dof_cols_.empty()) {
      return make_error(
          fmt::format("{}:{}:1: the header has no DOF columns (zero DOFs)", filename_, line_no));
    }
    return std::nullopt;
  }

  // One field of a row: the primitive's name (the same in every row), else a finite number,
  // the time increasing.
  std::optional<Error> field(const Field& f, int column, int line_no) {
    if (column == prim_col_) {
      if (primitive_.empty()) {
        primitive_ = std::string(f.text);
        if (primitive_.empty()) {
          return make_error(
              fmt::format("{}:{}:{}: empty primitive name", filename_, line_no, f.column));
        }
      } else if (f.text != primitive_ && !recording_) {
        return make_error(
            fmt::format("{}:{}:{}: primitive '{}' differs from '{}' in earlier rows "
                        "(one segment per file; a whole demonstration is a recording for "
                        "`mpgc segment`)",
                        filename_, line_no, f.column, f.text, primitive_));
      }
      return std::nullopt;
    }
    double v = 0.0;
    const char* first = f.text.data();
    const char* last = first + f.text.size();
    if (!f.text.empty() && *first == '+') ++first;
    auto [ptr, ec] = std::from_chars(first, last, v);
    if (f.text.empty() || ec != std::errc() || ptr != last) {
      return make_error(
          fmt::format("{}:{}:{}: '{}' is not a number", filename_, line_no, f.column, f.text));
    }
    if (!std::isfinite(v)) {
      return make_error(fmt::format("{}:{}:{}: '{}' is not a finite number", filename_, line_no,
                                    f.column, f.text));
    }
    if (column == time_col_) {
      if (!times_.empty() && !(v > times_.back())) {
        return make_error(fmt::format("{}:{}:{}: time {} does not increase (previous {})",
                                      filename_, line_no, f.column, v, times_.back()));
      }
      times_.push_back(v);
    }
    return std::nullopt;
  }

  // D when `fields` are the header trajectory_csv writes (runtime/output.cpp): t, segment,
  // primitive, D DOF names, then the same names with _lo, _hi, _vel and _acc; else 0.
  static std::size_t trajectory_dofs(const std::vector<Field>& fields) {
    if (fields.size() < 8 || (fields.size() - 3) % 5 != 0 || fields[0].text != "t" ||
        fields[1].text != "segment" || fields[2].text != "primitive")
      return 0;
    const std::size_t dofs = (fields.size() - 3) / 5;
    const std::array<std::string_view, 4> suffixes{"_lo", "_hi", "_vel", "_acc"};
    std::set<std::string_view> names;
    for (std::size_t d = 0; d < dofs; ++d) {
      const std::string_view name = fields[3 + d].text;
      if (name.empty() || !names.insert(name).second) return 0;
      for (std::size_t k = 0; k < suffixes.size(); ++k)
        if (fields[3 + (k + 1) * dofs + d].text != fmt::format("{}{}", name, suffixes[k])) return 0;
    }
    return dofs;
  }

  std::string_view filename_;
  bool recording_;
  Segment seg_;
  int time_col_ = -1, prim_col_ = -1;
  std::vector<int> dof_cols_;
  size_t n_fields_ = 0;
  bool have_header_ = false;
  std::vector<double> times_;
  std::vector<double> values_;  ///< row-major T x D
  std::string primitive_;
  int last_line_ = 0;
};

}  // namespace

namespace {

Expected<Segment> parse_csv(std::string_view text, std::string_view filename, bool recording) {
  SegmentCsvParser parser(filename, recording);
  int line_no = 0;
  size_t pos = 0;
  while (pos < text.size()) {
    size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(pos, end - pos);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    pos = end + 1;
    ++line_no;
    if (trim(line).empty() || trim(line).front() == '#') continue;
    if (auto e = parser.line(line, line_no)) return std::move(*e);
  }
  return parser.finish();
}

Expected<Segment> read_csv(const std::string& path, bool recording) {
  std::string error;
  auto text = read_file(path, error);
  if (!text) return make_error(error);
  return parse_csv(*text, path, recording);
}

}  // namespace

Expected<Segment> parse_segment_csv(std::string_view text, std::string_view filename) {
  return parse_csv(text, filename, false);
}

Expected<Segment> read_segment_csv(const std::string& path) {
  return read_csv(path, false);
}

Expected<Segment> parse_recording_csv(std::string_view text, std::string_view filename) {
  return parse_csv(text, filename, true);
}

Expected<Segment> read_recording_csv(const std::string& path) {
  return read_csv(path, true);
}

std::string segment_to_csv(const Segment& segment, int digits) {
  std::string out = "time";
  for (const std::string& d : segment.dof_names) out += "," + d;
  out += '\n';
  const Demonstration& demo = segment.demo;
  for (Eigen::Index t = 0; t < demo.time.size(); ++t) {
    out += fmt::format("{:.{}g}", demo.time(t), digits);
    for (Eigen::Index d = 0; d < demo.positions.cols(); ++d) {
      const double v = demo.positions(t, d);
      out += fmt::format(",{:.{}g}", v == 0.0 ? 0.0 : v, digits);
    }
    out += '\n';
  }
  return out;
}

Expected<Library> learn_library(const std::vector<Segment>& segments, const LearnOptions& options,
                                std::vector<Category> categories) {
  if (segments.empty()) return make_error("no segments to learn from");
  Library lib;
  lib.dof_names = segments.front().dof_names;
  std::vector<std::string> order;
  std::map<std::string, std::vector<Demonstration>> by_name;
  for (const Segment& s : segments) {
    if (s.dof_names != lib.dof_names) {
      return make_error(fmt::format("{}: DOF columns [{}] differ from [{}] in {}", s.source,
                                    fmt::join(s.dof_names, ","), fmt::join(lib.dof_names, ","),
                                    segments.front().source));
    }
    auto [it, inserted] = by_name.try_emplace(s.primitive);
    if (inserted) order.push_back(s.primitive);
    it->second.push_back(s.demo);
  }
  if (auto bad = check_categories(categories, static_cast<int>(lib.dof_names.size()))) {
    return make_error(fmt::format("categories: {}", *bad));
  }
  lib.categories = std::move(categories);
  for (const std::string& name : order) {
    auto p = learn_promp(name, by_name[name], options);
    if (!p) return make_error(p.error());
    lib.primitives.push_back(std::move(p).value());
  }
  return lib;
}

}  // namespace mpg::promp
