// SPDX-License-Identifier: Apache-2.0
// The ProMP library (runtime/promp/): DOF names, categories and primitives, and its versioned
// JSON file format (docs/promp-library.md). Loading validates everything, so the runtime and the
// inducer can trust a loaded Library.
#pragma once

#include <exception>
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "runtime/promp/categories.hpp"
#include "runtime/promp/expected.hpp"
#include "runtime/promp/promp.hpp"

namespace mpg::promp {

/// The schema version this build reads and writes ("version" in the file).
inline constexpr int kLibrarySchemaVersion = 1;
/// The value of the "format" field.
inline constexpr std::string_view kLibraryFormat = "mpg.promp-library";

/// Every primitive of a task over the same D DOFs, plus the categories of Sec. 5.
struct Library {
  std::vector<std::string> dof_names;  ///< D names, e.g. "arm_1" ... "arm_7", "hand"
  std::vector<Category> categories;    ///< category definitions (name, DOFs, threshold)
  std::vector<ProMP> primitives;       ///< in file order, names unique

  /// The primitive called `name`, or nullptr.
  [[nodiscard]] const ProMP* find(std::string_view name) const;
  /// Index of the primitive called `name`, or -1.
  [[nodiscard]] int index_of(std::string_view name) const;
  /// Primitive names in library order.
  [[nodiscard]] std::vector<std::string> names() const;
};

/// Checks one primitive against D DOFs: basis, duration, sizes, finiteness, symmetry and
/// positive-definiteness of Sigma_w, symmetry and PSD of Sigma_obs. The message names the field.
std::optional<std::string> check_promp(const ProMP& promp, int n_dofs);
/// Checks a whole library (DOF names, categories, every primitive, unique names).
std::optional<std::string> check_library(const Library& library);

/// Parses and validates a library file. Errors read "FILE: primitive 'NAME': field 'F': ..."
/// (JSON syntax errors as "FILE:LINE:COL: ...").
Expected<Library> parse_library(std::string_view json_text, std::string_view filename);
/// Reads `path` and parses it.
Expected<Library> load_library(const std::string& path);
/// Serialises a library (schema version kLibrarySchemaVersion), one matrix row per line, with
/// `significant_digits` digits per number.
std::string library_to_json(const Library& library, int significant_digits = 10);

/// Parses a categories file, {"categories": [{"name", "dofs", "threshold"}...]}, where each DOF
/// is an index or one of `dof_names`. Validated against dof_names.size() DOFs.
Expected<std::vector<Category>> parse_categories(std::string_view json_text,
                                                 std::string_view filename,
                                                 const std::vector<std::string>& dof_names);

/// The reason in a JSON parser's exception, without the parser's id, its position and what it
/// last read: "syntax error while parsing array - unexpected end of input; expected ']'",
/// "number overflow parsing '1e999'". Messages give the position in their own terms.
std::string json_error_reason(const std::exception& e);

/// Parses the JSON text (RFC 8259) of the file `filename`, for every JSON file the ProMP layer
/// reads. Errors: "FILE:LINE:COL: invalid JSON: WHAT" for a syntax error, at its byte, and
/// "FILE: invalid JSON: WHAT" for a number that no double holds (e.g. 1e999).
Expected<nlohmann::json> parse_json_text(std::string_view json_text, std::string_view filename);

/// "LINE:COL" (1-based; a tab is one column) of byte `offset` of `text`, for messages that
/// point into a JSON or CSV file.
std::string line_col(std::string_view text, size_t offset);

}  // namespace mpg::promp
