// SPDX-License-Identifier: Apache-2.0
// Start parameters from outside (runtime/): the one place that turns what `mpgc run --param`,
// `--start`, `--target`, `--viapoint` and Python's `params=` give into checked Values of the
// parameters' declared types. The command line and the Python module both call it.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "runtime/runtime.hpp"
#include "runtime/value.hpp"

namespace mpg::runtime {

/// A value that does not fit its parameter; `message` is complete ("--param k: 'x' is not a
/// int"). mpgc prints it as a usage error (exit 2), Python raises it as a ValueError.
struct ParamError {
  std::string message;
};

/// A value as JSON (or Python) has it, before it is checked against a parameter's type.
struct ParamInput {
  enum class Kind : std::uint8_t { Null, Bool, Int, Number, String, List, Map };
  Kind kind = Kind::Null;
  bool boolean = false;
  std::int64_t integer = 0;
  double number = 0.0;
  std::string text;
  std::vector<ParamInput> list;   ///< List: the elements; Map: the values, in the order given
  std::vector<std::string> keys;  ///< Map: the key of each value of `list`
};

/// A point: `x1,…,xD` (commas or white space), or `PRIMITIVE[@PHASE]`, the mean of a library
/// primitive at PHASE (default 1, its end). With a library, D must be its DOF count.
Eigen::VectorXd parse_point(const std::string& text, const std::string& what,
                            const Executable& exe);

/// Reads JSON text (RFC 8259); a syntax error names the column ("{what}: invalid JSON at
/// column C: …").
ParamInput parse_json(std::string_view text, const std::string& what);

/// Checks `in` against `type` and converts it: an int for int, a number (or int) for number, a
/// bool, a string, an array of numbers for a point, an array for a list and an object for a
/// map, elements checked in turn. A mismatch names the element: "{what}[2]: not an int".
Value param_value(const ParamInput& in, ir::TypeId type, const Executable& exe,
                  const std::string& what);

/// `--param NAME=TEXT`: an int, number, bool or string as written, a point as parse_point
/// reads it, a list or a map as JSON (`[1,2,3]`, `{"a":1}`) checked by param_value.
Value parse_param(const std::string& text, ir::TypeId type, const std::string& name,
                  const Executable& exe);

/// The index of start parameter `name`, or ParamError "the start symbol has no parameter
/// 'NAME' (it has: a, b)".
std::size_t param_slot(const Executable& exe, std::string_view name);

/// The first start parameter that `params` leaves unset and that has no default, or nullopt.
std::optional<std::size_t> missing_param(const Executable& exe,
                                         const std::vector<std::optional<Value>>& params);

/// Where the start inputs come from; it decides only how an error names them (`--target k`
/// on the command line, `targets['k']` in Python).
enum class InputSurface : std::uint8_t { CommandLine, Python };

/// A run's start parameters as a user gives them, before they are checked: the flags of `mpgc
/// run` (texts) or the keywords of Python's Program.run (values). Every point may be numbers
/// (D of them, the library's DOFs) or a primitive's name, `PRIMITIVE[@PHASE]` (its mean there).
struct StartInputs {
  InputSurface surface = InputSurface::CommandLine;
  /// The initial state, the parameter `initial` of `use sequencing`: one point.
  std::optional<ParamInput> start;
  /// Targets by keyword, appended in order: each entry one point, or (Python) a list of them.
  std::vector<std::pair<std::string, ParamInput>> targets;
  /// Via points, appended in order: each entry one point, or (Python) a list of them.
  std::vector<ParamInput> viapoints;
  /// Other start parameters by name: command line texts (read as `--param` reads them) or
  /// values (Python), checked against the parameter's type.
  std::vector<std::pair<std::string, ParamInput>> params;
};

/// The start parameters of `exe` bound from `in` (unset where not given, for their defaults):
/// the one binder of `mpgc run`, `mpgc report` and Python. Throws ParamError for a malformed
/// point, an unknown parameter or keyword, or a parameter without a default left unset; the
/// message names the input as its surface spells it.
std::vector<std::optional<Value>> bind_start(const Executable& exe, const StartInputs& in);

}  // namespace mpg::runtime
