// SPDX-License-Identifier: Apache-2.0
// The ProMP library file (runtime/promp/): validation, versioned JSON parsing and writing.
// nlohmann::json stays inside this file; its exceptions never cross the library boundary.
#include "runtime/promp/library.hpp"

#include <fmt/format.h>
#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <set>

#include "util/files.hpp"

namespace mpg::promp {

using nlohmann::json;

const ProMP* Library::find(std::string_view name) const {
  const int i = index_of(name);
  return i < 0 ? nullptr : &primitives[static_cast<size_t>(i)];
}

int Library::index_of(std::string_view name) const {
  for (size_t i = 0; i < primitives.size(); ++i)
    if (primitives[i].name == name) return static_cast<int>(i);
  return -1;
}

std::vector<std::string> Library::names() const {
  std::vector<std::string> out;
  out.reserve(primitives.size());
  for (const ProMP& p : primitives) out.push_back(p.name);
  return out;
}

namespace {

bool is_symmetric(const Eigen::MatrixXd& A) {
  const double scale = std::max(1.0, A.cwiseAbs().maxCoeff());
  return (A - A.transpose()).cwiseAbs().maxCoeff() <= 1e-9 * scale;
}

}  // namespace

std::optional<std::string> check_promp(const ProMP& p, int n_dofs) {
  const std::string who = fmt::format("primitive '{}'", p.name);
  if (p.name.empty()) return "primitive with an empty name";
  if (auto bad = check_basis(p.basis)) return fmt::format("{}: field 'basis': {}", who, *bad);
  if (p.n_dofs != n_dofs) {
    return fmt::format("{}: has {} DOFs, the library has {}", who, p.n_dofs, n_dofs);
  }
  if (!std::isfinite(p.duration) || p.duration <= 0.0) {
    return fmt::format("{}: field 'duration' must be finite and > 0 seconds, got {}", who,
                       p.duration);
  }
  const Eigen::Index K = p.n_weights();
  if (p.mu_w.size() != K) {
    return fmt::format("{}: field 'mu_w': expected {} values (D={} x n={}), got {}", who, K, n_dofs,
                       p.basis.n, p.mu_w.size());
  }
  if (!p.mu_w.allFinite()) return fmt::format("{}: field 'mu_w': value is not finite", who);
  if (p.Sigma_w.rows() != K || p.Sigma_w.cols() != K) {
    return fmt::format("{}: field 'Sigma_w': expected {}x{}, got {}x{}", who, K, K,
                       p.Sigma_w.rows(), p.Sigma_w.cols());
  }
  if (!p.Sigma_w.allFinite()) return fmt::format("{}: field 'Sigma_w': value is not finite", who);
  if (!is_symmetric(p.Sigma_w)) return fmt::format("{}: field 'Sigma_w': not symmetric", who);
  if (Eigen::LLT<Eigen::MatrixXd>(p.Sigma_w).info() != Eigen::Success) {
    return fmt::format("{}: field 'Sigma_w': not positive definite", who);
  }
  if (p.Sigma_obs.rows() != n_dofs || p.Sigma_obs.cols() != n_dofs) {
    return fmt::format("{}: field 'Sigma_obs': expected {}x{}, got {}x{}", who, n_dofs, n_dofs,
                       p.Sigma_obs.rows(), p.Sigma_obs.cols());
  }
  if (!p.Sigma_obs.allFinite()) {
    return fmt::format("{}: field 'Sigma_obs': value is not finite", who);
  }
  if (!is_symmetric(p.Sigma_obs)) return fmt::format("{}: field 'Sigma_obs': not symmetric", who);
  const double min_eig =
      Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(p.Sigma_obs, Eigen::EigenvaluesOnly)
          .eigenvalues()
          .minCoeff();
  if (min_eig < -1e-12 * std::max(1.0, p.Sigma_obs.cwiseAbs().maxCoeff())) {
    return fmt::format("{}: field 'Sigma_obs': not positive semi-definite (eigenvalue {})", who,
                       min_eig);
  }
  if (p.n_demos < 0) return fmt::format("{}: field 'n_demos' must be >= 0", who);
  return std::nullopt;
}

std::optional<std::string> check_library(const Library& lib) {
  if (lib.dof_names.empty()) return "field 'dofs': the library has zero DOFs";
  std::set<std::string> dof_seen;
  for (const std::string& d : lib.dof_names) {
    if (d.empty()) return "field 'dofs': empty DOF name";
    if (!dof_seen.insert(d).second) return fmt::format("field 'dofs': duplicate DOF '{}'", d);
  }
  const int D = static_cast<int>(lib.dof_names.size());
  if (auto bad = check_categories(lib.categories, D))
    return fmt::format("field 'categories': {}", *bad);
  std::set<std::string> names;
  for (const ProMP& p : lib.primitives) {
    if (auto bad = check_promp(p, D)) return bad;
    if (!names.insert(p.name).second) return fmt::format("primitive '{}': duplicate name", p.name);
  }
  return std::nullopt;
}

std::string json_error_reason(const std::exception& e) {
  // "[json.exception.parse_error.101] parse error at line 1, column 4: REASON; last read: …"
  std::string reason = e.what();
  if (auto id = reason.find("] ");
      reason.starts_with("[json.exception.") && id != std::string::npos)
    reason = reason.substr(id + 2);
  if (reason.starts_with("parse error"))
    if (auto column = reason.find("column "); column != std::string::npos)
      if (auto colon = reason.find(": ", column); colon != std::string::npos)
        reason = reason.substr(colon + 2);
  if (auto last = reason.find("; last read"); last != std::string::npos) reason.resize(last);
  return reason;
}

Expected<json> parse_json_text(std::string_view json_text, std::string_view filename) {
  try {
    return json::parse(json_text.begin(), json_text.end());
  } catch (const json::parse_error& e) {
    const size_t at = std::min(e.byte > 0 ? e.byte - 1 : 0, json_text.size());
    return make_error(fmt::format("{}:{}: invalid JSON: {}", filename, line_col(json_text, at),
                                  json_error_reason(e)));
  } catch (const json::exception& e) {  // e.g. out_of_range.406: number overflow
    return make_error(fmt::format("{}: invalid JSON: {}", filename, json_error_reason(e)));
  }
}

std::string line_col(std::string_view text, size_t offset) {
  size_t line = 1, col = 1;
  for (size_t i = 0; i < offset && i < text.size(); ++i) {
    if (text[i] == '\n') {
      ++line;
      col = 1;
    } else {
      ++col;
    }
  }
  return fmt::format("{}:{}", line, col);
}

namespace {

// Each parser reports "<where>: field '<f>': <what>" through this context.
struct Ctx {
  std::string where;  // "lib.json: primitive 'pick_near'"
  std::optional<std::string> error;

  bool fail(std::string_view field, std::string_view what) {
    if (!error) error = fmt::format("{}: field '{}': {}", where, field, what);
    return false;
  }
};

const char* type_name(const json& j) {
  return j.type_name();
}

const json* get(Ctx& ctx, const json& obj, const char* key) {
  auto it = obj.find(key);
  if (it == obj.end()) {
    ctx.fail(key, "missing");
    return nullptr;
  }
  return &*it;
}

bool read_number(Ctx& ctx, const json& j, const char* field, double& out) {
  if (!j.is_number())
    return ctx.fail(field, fmt::format("expected a number, got {}", type_name(j)));
  out = j.get<double>();
  if (!std::isfinite(out)) return ctx.fail(field, "value is not finite");
  return true;
}

bool read_int(Ctx& ctx, const json& j, const char* field, long long lo, long long hi, int& out) {
  if (!j.is_number_integer()) {
    return ctx.fail(field, fmt::format("expected an integer, got {}", type_name(j)));
  }
  const long long v = j.get<long long>();
  if (v < lo || v > hi)
    return ctx.fail(field, fmt::format("{} is out of range [{}, {}]", v, lo, hi));
  out = static_cast<int>(v);
  return true;
}

bool read_string(Ctx& ctx, const json& j, const char* field, std::string& out) {
  if (!j.is_string())
    return ctx.fail(field, fmt::format("expected a string, got {}", type_name(j)));
  out = j.get<std::string>();
  return true;
}

bool read_vector(Ctx& ctx, const json& j, const char* field, Eigen::Index size,
                 Eigen::VectorXd& out) {
  if (!j.is_array()) return ctx.fail(field, fmt::format("expected an array, got {}", type_name(j)));
  if (static_cast<Eigen::Index>(j.size()) != size) {
    return ctx.fail(field, fmt::format("expected {} values, got {}", size, j.size()));
  }
  out.resize(size);
  for (Eigen::Index i = 0; i < size; ++i) {
    const json& v = j[static_cast<size_t>(i)];
    if (!v.is_number()) {
      return ctx.fail(field, fmt::format("element {} is {}, expected a number", i, type_name(v)));
    }
    out(i) = v.get<double>();
    if (!std::isfinite(out(i))) return ctx.fail(field, fmt::format("element {} is not finite", i));
  }
  return true;
}

bool read_matrix(Ctx& ctx, const json& j, const char* field, Eigen::Index rows, Eigen::Index cols,
                 Eigen::MatrixXd& out) {
  if (!j.is_array()) {
    return ctx.fail(field, fmt::format("expected an array of rows, got {}", type_name(j)));
  }
  if (static_cast<Eigen::Index>(j.size()) != rows) {
    return ctx.fail(field, fmt::format("expected {}x{}, got {} rows", rows, cols, j.size()));
  }
  out.resize(rows, cols);
  for (Eigen::Index r = 0; r < rows; ++r) {
    const json& row = j[static_cast<size_t>(r)];
    if (!row.is_array()) {
      return ctx.fail(field, fmt::format("row {} is {}, expected an array", r, type_name(row)));
    }
    if (static_cast<Eigen::Index>(row.size()) != cols) {
      return ctx.fail(
          field, fmt::format("expected {}x{}, row {} has {} values", rows, cols, r, row.size()));
    }
    for (Eigen::Index c = 0; c < cols; ++c) {
      const json& v = row[static_cast<size_t>(c)];
      if (!v.is_number()) {
        return ctx.fail(
            field, fmt::format("element ({}, {}) is {}, expected a number", r, c, type_name(v)));
      }
      out(r, c) = v.get<double>();
      if (!std::isfinite(out(r, c))) {
        return ctx.fail(field, fmt::format("element ({}, {}) is not finite", r, c));
      }
    }
  }
  return true;
}

bool read_categories(Ctx& ctx, const json& j, const std::vector<std::string>& dof_names,
                     std::vector<Category>& out) {
  if (!j.is_array())
    return ctx.fail("categories", fmt::format("expected an array, got {}", type_name(j)));
  const std::string outer = ctx.where;
  for (size_t i = 0; i < j.size(); ++i) {
    const json& c = j[i];
    ctx.where = fmt::format("{}: category #{}", outer, i + 1);
    if (!c.is_object())
      return ctx.fail("categories", fmt::format("expected an object, got {}", type_name(c)));
    Category cat;
    const json* name = get(ctx, c, "name");
    if (!name || !read_string(ctx, *name, "name", cat.name)) return false;
    ctx.where = fmt::format("{}: category '{}'", outer, cat.name);
    const json* dofs = get(ctx, c, "dofs");
    if (!dofs) return false;
    if (!dofs->is_array())
      return ctx.fail("dofs", fmt::format("expected an array, got {}", type_name(*dofs)));
    for (const json& d : *dofs) {
      if (d.is_string()) {
        const auto s = d.get<std::string>();
        auto it = std::find(dof_names.begin(), dof_names.end(), s);
        if (it == dof_names.end()) return ctx.fail("dofs", fmt::format("unknown DOF '{}'", s));
        cat.dofs.push_back(static_cast<int>(it - dof_names.begin()));
      } else {
        int v = 0;
        if (!read_int(ctx, d, "dofs", 0, static_cast<long long>(dof_names.size()) - 1, v))
          return false;
        cat.dofs.push_back(v);
      }
    }
    const json* thr = get(ctx, c, "threshold");
    if (!thr || !read_number(ctx, *thr, "threshold", cat.threshold)) return false;
    out.push_back(std::move(cat));
  }
  ctx.where = outer;
  if (auto bad = check_categories(out, static_cast<int>(dof_names.size()))) {
    if (!ctx.error) ctx.error = fmt::format("{}: {}", outer, *bad);
    return false;
  }
  return true;
}

bool read_primitive(Ctx& ctx, const json& j, size_t index, int D, ProMP& p) {
  const std::string outer = ctx.where;
  ctx.where = fmt::format("{}: primitive #{}", outer, index + 1);
  if (!j.is_object())
    return ctx.fail("primitives", fmt::format("expected an object, got {}", type_name(j)));
  const json* name = get(ctx, j, "name");
  if (!name || !read_string(ctx, *name, "name", p.name)) return false;
  if (p.name.empty()) return ctx.fail("name", "empty");
  ctx.where = fmt::format("{}: primitive '{}'", outer, p.name);
  p.n_dofs = D;
  const json* basis = get(ctx, j, "basis");
  if (!basis) return false;
  if (!basis->is_object())
    return ctx.fail("basis", fmt::format("expected an object, got {}", type_name(*basis)));
  {
    const json* kind = get(ctx, *basis, "kind");
    std::string kind_name;
    if (!kind || !read_string(ctx, *kind, "basis.kind", kind_name)) return false;
    auto k = basis_kind_from_name(kind_name);
    if (!k)
      return ctx.fail("basis.kind",
                      fmt::format("unknown kind '{}' (expected rbf or von_mises)", kind_name));
    p.basis.kind = *k;
    const json* n = get(ctx, *basis, "n");
    if (!n || !read_int(ctx, *n, "basis.n", 1, 10000, p.basis.n)) return false;
    const json* width = get(ctx, *basis, "width");
    if (!width || !read_number(ctx, *width, "basis.width", p.basis.width)) return false;
    if (p.basis.width <= 0) return ctx.fail("basis.width", "must be > 0");
  }
  const json* duration = get(ctx, j, "duration");
  if (!duration || !read_number(ctx, *duration, "duration", p.duration)) return false;
  const Eigen::Index K = p.n_weights();
  const json* mu = get(ctx, j, "mu_w");
  if (!mu || !read_vector(ctx, *mu, "mu_w", K, p.mu_w)) return false;
  const json* sw = get(ctx, j, "Sigma_w");
  if (!sw || !read_matrix(ctx, *sw, "Sigma_w", K, K, p.Sigma_w)) return false;
  const json* so = get(ctx, j, "Sigma_obs");
  if (!so || !read_matrix(ctx, *so, "Sigma_obs", D, D, p.Sigma_obs)) return false;
  if (auto it = j.find("n_demos"); it != j.end()) {
    if (!read_int(ctx, *it, "n_demos", 0, 1'000'000'000, p.n_demos)) return false;
  }
  if (auto bad = check_promp(p, D)) {
    if (!ctx.error) ctx.error = fmt::format("{}: {}", outer, *bad);
    return false;
  }
  ctx.where = outer;
  return true;
}

}  // namespace

Expected<Library> parse_library(std::string_view text, std::string_view filename) {
  Expected<json> parsed = parse_json_text(text, filename);
  if (!parsed) return make_error(parsed.error());
  json root = std::move(*parsed);
  Ctx ctx{std::string(filename), std::nullopt};
  auto failed = [&]() {
    return make_error(ctx.error.value_or(std::string(filename) + ": invalid library"));
  };
  if (!root.is_object()) {
    ctx.fail("(root)", fmt::format("expected an object, got {}", type_name(root)));
    return failed();
  }
  // Every key the writer writes is required except n_demos: the format is versioned, so a
  // file without its format or version is not a library of this version (docs/promp-library.md).
  {
    const json* it = get(ctx, root, "format");
    if (!it) return failed();
    std::string format;
    if (!read_string(ctx, *it, "format", format)) return failed();
    if (format != kLibraryFormat) {
      ctx.fail("format",
               fmt::format("'{}' is not a ProMP library (expected '{}')", format, kLibraryFormat));
      return failed();
    }
  }
  const json* version = get(ctx, root, "version");
  if (!version) return failed();
  if (!version->is_number_integer()) {
    ctx.fail("version", fmt::format("expected an integer, got {}", type_name(*version)));
    return failed();
  }
  if (version->get<long long>() != kLibrarySchemaVersion) {
    ctx.fail("version", fmt::format("unknown schema version {} (this build reads version {})",
                                    version->get<long long>(), kLibrarySchemaVersion));
    return failed();
  }
  Library lib;
  const json* dofs = get(ctx, root, "dofs");
  if (!dofs) return failed();
  if (!dofs->is_array()) {
    ctx.fail("dofs", fmt::format("expected an array of names, got {}", type_name(*dofs)));
    return failed();
  }
  for (const json& d : *dofs) {
    std::string name;
    if (!read_string(ctx, d, "dofs", name)) return failed();
    lib.dof_names.push_back(std::move(name));
  }
  if (lib.dof_names.empty()) {
    ctx.fail("dofs", "the library has zero DOFs");
    return failed();
  }
  const int D = static_cast<int>(lib.dof_names.size());
  const json* categories = get(ctx, root, "categories");
  if (!categories || !read_categories(ctx, *categories, lib.dof_names, lib.categories))
    return failed();
  const json* prims = get(ctx, root, "primitives");
  if (!prims) return failed();
  if (!prims->is_array()) {
    ctx.fail("primitives", fmt::format("expected an array, got {}", type_name(*prims)));
    return failed();
  }
  for (size_t i = 0; i < prims->size(); ++i) {
    ProMP p;
    if (!read_primitive(ctx, (*prims)[i], i, D, p)) return failed();
    lib.primitives.push_back(std::move(p));
  }
  if (auto bad = check_library(lib)) return make_error(fmt::format("{}: {}", filename, *bad));
  return lib;
}

Expected<Library> load_library(const std::string& path) {
  std::string error;
  auto text = read_file(path, error);
  if (!text) return make_error(error);
  return parse_library(*text, path);
}

namespace {

std::string num(double x, int digits) {
  if (x == 0.0) return "0";
  return fmt::format("{:.{}g}", x, digits);
}

void append_vector(std::string& out, const Eigen::VectorXd& v, int digits) {
  out += '[';
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    if (i) out += ", ";
    out += num(v(i), digits);
  }
  out += ']';
}

void append_matrix(std::string& out, const Eigen::MatrixXd& A, int digits, const char* indent) {
  out += "[\n";
  for (Eigen::Index r = 0; r < A.rows(); ++r) {
    out += indent;
    append_vector(out, A.row(r).transpose(), digits);
    out += r + 1 < A.rows() ? ",\n" : "\n";
  }
  out += indent + 2;  // closing bracket one level out
  out += ']';
}

std::string quoted(const std::string& s) {
  return json(s).dump();
}

}  // namespace

std::string library_to_json(const Library& lib, int digits) {
  std::string out;
  out += "{\n";
  out += fmt::format("  \"format\": {},\n", quoted(std::string(kLibraryFormat)));
  out += fmt::format("  \"version\": {},\n", kLibrarySchemaVersion);
  out += "  \"dofs\": [";
  for (size_t i = 0; i < lib.dof_names.size(); ++i) {
    out += (i ? ", " : "") + quoted(lib.dof_names[i]);
  }
  out += "],\n  \"categories\": [";
  for (size_t i = 0; i < lib.categories.size(); ++i) {
    const Category& c = lib.categories[i];
    out += i ? ",\n    " : "\n    ";
    out += fmt::format("{{\"name\": {}, \"dofs\": [", quoted(c.name));
    for (size_t k = 0; k < c.dofs.size(); ++k) out += fmt::format("{}{}", k ? ", " : "", c.dofs[k]);
    out += fmt::format("], \"threshold\": {}}}", num(c.threshold, digits));
  }
  out += lib.categories.empty() ? "],\n" : "\n  ],\n";
  out += "  \"primitives\": [";
  for (size_t i = 0; i < lib.primitives.size(); ++i) {
    const ProMP& p = lib.primitives[i];
    out += i ? ",\n    {\n" : "\n    {\n";
    out += fmt::format("      \"name\": {},\n", quoted(p.name));
    out += fmt::format("      \"basis\": {{\"kind\": \"{}\", \"n\": {}, \"width\": {}}},\n",
                       basis_kind_name(p.basis.kind), p.basis.n, num(p.basis.width, 17));
    out += fmt::format("      \"duration\": {},\n", num(p.duration, digits));
    out += fmt::format("      \"n_demos\": {},\n", p.n_demos);
    out += "      \"mu_w\": ";
    append_vector(out, p.mu_w, digits);
    out += ",\n      \"Sigma_w\": ";
    append_matrix(out, p.Sigma_w, digits, "        ");
    out += ",\n      \"Sigma_obs\": ";
    append_matrix(out, p.Sigma_obs, digits, "        ");
    out += "\n    }";
  }
  out += lib.primitives.empty() ? "]\n" : "\n  ]\n";
  out += "}\n";
  return out;
}

Expected<std::vector<Category>> parse_categories(std::string_view text, std::string_view filename,
                                                 const std::vector<std::string>& dof_names) {
  Expected<json> parsed = parse_json_text(text, filename);
  if (!parsed) return make_error(parsed.error());
  json root = std::move(*parsed);
  Ctx ctx{std::string(filename), std::nullopt};
  std::vector<Category> out;
  if (!root.is_object()) {
    ctx.fail("(root)", fmt::format("expected an object, got {}", type_name(root)));
    return make_error(*ctx.error);
  }
  const json* cats = get(ctx, root, "categories");
  if (!cats || !read_categories(ctx, *cats, dof_names, out)) return make_error(*ctx.error);
  return out;
}

}  // namespace mpg::promp
