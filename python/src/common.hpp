// SPDX-License-Identifier: Apache-2.0
// Shared pieces of the Python module (python/): the handles Python objects hold, the module's
// exceptions, and the conversions every binding uses (demonstrations, diagnostics, threads).
// Bindings only: every computation is a call into the mpg:: libraries.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <atomic>
#include <chrono>
#include <future>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "ir/demos.hpp"
#include "ir/diagnostics.hpp"
#include "ir/program.hpp"
#include "ir/source.hpp"
#include "runtime/promp/library.hpp"

namespace mpg::python {

namespace py = pybind11;

/// Whatever Python passes (the binding checks it): the check function of Typed.
inline int any_object(PyObject* /*object*/) {
  return 1;
}

/// An argument of any Python type, shown in signatures and help() as `Spelling::kText`, the type
/// the stubs (mpg/__init__.pyi) give it, where pybind11 would show `handle`.
template <class Spelling>
class Typed : public py::object {
 public:
  PYBIND11_OBJECT_DEFAULT(Typed, py::object, any_object)
};

// The spellings of the arguments' types (typing's names, as pybind11 writes its own types).
struct DemonstrationsSpelling {
  static constexpr char kText[] = "Union[str, os.PathLike, Sequence[Union[str, Sequence[str]]]]";
};
struct PathSpelling {
  static constexpr char kText[] = "Union[str, os.PathLike]";
};
struct OptionalPathSpelling {
  static constexpr char kText[] = "Optional[Union[str, os.PathLike]]";
};
struct LibrarySpelling {
  static constexpr char kText[] = "Union[mpg.promp.Library, str, os.PathLike, None]";
};
struct ArraySpelling {
  static constexpr char kText[] = "numpy.typing.ArrayLike";
};
struct OptionalArraySpelling {
  static constexpr char kText[] = "Optional[numpy.typing.ArrayLike]";
};
struct PointSpelling {
  static constexpr char kText[] = "Union[numpy.typing.ArrayLike, str, None]";
};
struct TargetsSpelling {
  static constexpr char kText[] =
      "Optional[Mapping[str, Union[numpy.typing.ArrayLike, str, "
      "Sequence[Union[numpy.typing.ArrayLike, str]]]]]";
};
struct ViapointsSpelling {
  static constexpr char kText[] = "Optional[Sequence[Union[numpy.typing.ArrayLike, str]]]";
};
struct ParamsSpelling {
  static constexpr char kText[] = "Optional[Mapping[str, Any]]";
};
struct NamesSpelling {
  static constexpr char kText[] = "Optional[Sequence[str]]";
};
struct CategoriesSpelling {
  static constexpr char kText[] = "Union[str, os.PathLike, Sequence[Mapping[str, Any]], None]";
};
struct RecordingsSpelling {
  static constexpr char kText[] = "Sequence[Union[str, os.PathLike, numpy.typing.ArrayLike]]";
};
struct IndicesSpelling {
  static constexpr char kText[] = "Optional[Sequence[int]]";
};
struct RateSpelling {
  static constexpr char kText[] = "Optional[float]";
};
struct OpWeightsSpelling {
  static constexpr char kText[] = "Union[str, Mapping[str, float]]";
};
using DemonstrationsArg = Typed<DemonstrationsSpelling>;
using PathArg = Typed<PathSpelling>;
using OptionalPathArg = Typed<OptionalPathSpelling>;
using LibraryArg = Typed<LibrarySpelling>;
using ArrayArg = Typed<ArraySpelling>;
using OptionalArrayArg = Typed<OptionalArraySpelling>;
using PointArg = Typed<PointSpelling>;
using TargetsArg = Typed<TargetsSpelling>;
using ViapointsArg = Typed<ViapointsSpelling>;
using ParamsArg = Typed<ParamsSpelling>;
using NamesArg = Typed<NamesSpelling>;
using CategoriesArg = Typed<CategoriesSpelling>;
using RecordingsArg = Typed<RecordingsSpelling>;
using OpWeightsArg = Typed<OpWeightsSpelling>;
using IndicesArg = Typed<IndicesSpelling>;
using RateArg = Typed<RateSpelling>;

/// A ProMP library and the file it came from (empty when learned in memory).
struct LibraryHandle {
  promp::Library library;
  std::string path;
};

/// A compiled program with the sources its ranges point into. `path` is the file it was read
/// from (empty for text); `library` is the library it was induced with, if any.
struct ProgramHandle {
  SourceManager sources;
  ir::Program program;
  std::string path;
  py::list warnings;  ///< (file, line, col, severity, message) of the compile's warnings
  std::shared_ptr<LibraryHandle> library;
  bool renormalized = false;  ///< compiled with renormalize=True (so a pickle compiles alike)
};

/// The module's exception types (set once in module.cpp; the module keeps them alive).
struct Exceptions {
  py::handle error, compile_error, unsatisfiable, run_error;
  py::handle file_not_found;  ///< mpg.FileNotFoundError: mpg.Error and FileNotFoundError
};
Exceptions& exceptions();

/// Raises mpg.Error(message).
[[noreturn]] void raise_error(const std::string& message);
/// Raises `type(message)` with the attributes `attrs` set on the exception object.
[[noreturn]] void raise_with(const py::handle& type, const std::string& message,
                             const py::dict& attrs);
/// Runs `work`, which must not touch Python objects, on a thread of its own with the GIL
/// released, while the calling thread checks for signals every 50 ms (PyErr_CheckSignals). On
/// Ctrl-C (or any signal handler that raises) it sets `cancel`, which `work` polls, waits for
/// `work` to stop and raises the handler's exception (KeyboardInterrupt); otherwise it returns
/// what `work` returns, or rethrows what it threw.
template <class Work>
auto run_interruptible(std::atomic<bool>& cancel, Work&& work) -> decltype(work()) {
  std::packaged_task<decltype(work())()> task(std::forward<Work>(work));
  auto result = task.get_future();
  bool interrupted = false;
  {
    py::gil_scoped_release release;
    std::thread worker(std::move(task));
    while (result.wait_for(std::chrono::milliseconds(50)) != std::future_status::ready) {
      if (interrupted) continue;
      py::gil_scoped_acquire gil;
      if (PyErr_CheckSignals() != 0) {
        interrupted = true;
        cancel = true;
      }
    }
    worker.join();
  }
  if (interrupted) throw py::error_already_set();
  return result.get();
}

/// The text of the file at `path` (util/files.hpp's reader); raises mpg.FileNotFoundError when
/// nothing is there, mpg.Error when it cannot be read.
std::string read_input(const std::string& path);
/// Raises what read_input raises for `path`, whose read failed with `error`.
[[noreturn]] void raise_read_error(const std::string& path, const std::string& error);

/// Raises ValueError(message) (bad arguments from Python).
[[noreturn]] void raise_value_error(const std::string& message);

/// Every diagnostic as (file, line, col, severity, message); line and col are 0 without a range.
py::list diagnostic_tuples(const Diagnostics& diagnostics, const SourceManager& sources);
/// Raises mpg.CompileError with the printed diagnostics and their tuples.
[[noreturn]] void raise_compile_error(const Diagnostics& diagnostics, const SourceManager& sources);

/// The file name that positions in demonstrations given as a list are reported in.
inline constexpr const char* kListName = "<demonstrations>";
/// The path of demonstrations given as a str or os.PathLike, nullopt for anything else (a list).
/// A str that names no file but reads like terminals ("a b c") raises ValueError.
std::optional<std::string> demonstrations_path(const py::handle& seqs);
/// Demonstrations given as a list, one line each (see demonstrations_text); ValueError with the
/// index of a bad one.
std::string demonstrations_list_text(const py::handle& seqs);
/// Text of a demonstrations file from Python: a path (str or os.PathLike) is read; a list of
/// demonstrations (each a str of space-separated terminals or a list of str) becomes one line
/// each. `name` is set to the file name the reader reports positions in.
std::string demonstrations_text(const py::handle& seqs, std::string& name);
/// Reads demonstrations with ir::read_demonstrations (the reader mpgc uses) into `sources`;
/// raises mpg.CompileError at the offending word.
ir::Demonstrations read_demos(const py::handle& seqs, SourceManager& sources,
                              ir::SymbolTable& symbols, ir::UnknownWords unknown);
/// The same against a table that must not change.
ir::Demonstrations read_demos(const py::handle& seqs, SourceManager& sources,
                              const ir::SymbolTable& symbols);

/// Loads the library file `path` (str or os.PathLike); raises mpg.Error naming what is wrong.
std::shared_ptr<LibraryHandle> load_library(const py::handle& path);

/// A JSON value as Python objects: dicts, lists, str, int, float, bool and None (a non-finite
/// double stays a float: the summaries keep −inf, which JSON text writes as null).
py::object to_python(const nlohmann::json& value);

/// A str or os.PathLike as a path string.
std::string path_string(const py::handle& path);

/// A NumPy vector (or any sequence of numbers) of doubles.
Eigen::VectorXd to_vector(const py::handle& values, const std::string& what);
/// An Eigen matrix as a NumPy array (copied).
py::array_t<double> to_numpy(const Eigen::MatrixXd& m);
py::array_t<double> to_numpy(const Eigen::VectorXd& v);

/// The names of the symbols of `s`.
py::list symbol_names(const ir::SymbolTable& symbols, const ir::Sequence& s);

// One registrar per part of the surface.
void bind_program(py::module_& m);
/// Program.parse, Program.parse_many and mpg.ParseResults (parse.cpp).
void bind_parse(py::module_& m, py::class_<ProgramHandle, std::shared_ptr<ProgramHandle>>& program);
void bind_induce(py::module_& m);
void bind_promp(py::module_& m);
void bind_segment(py::module_& m);  ///< mpg.segment (promp.cpp)
void bind_run(py::module_& m);

}  // namespace mpg::python

namespace pybind11::detail {
/// The name of a Typed argument in signatures.
template <class Spelling>
struct handle_type_name<mpg::python::Typed<Spelling>> {
  // NOLINTNEXTLINE(readability-identifier-naming): the member pybind11 reads
  static constexpr auto name = const_name(Spelling::kText);
};
}  // namespace pybind11::detail
