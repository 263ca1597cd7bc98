// SPDX-License-Identifier: Apache-2.0
// The Python module `mpg` (python/): its exceptions, version, and the conversions shared by the
// bindings (common.hpp). The surface is documented in docs/python.md and mpg/__init__.pyi.
#include <filesystem>
#include <sstream>

#include "python/src/common.hpp"
#include "util/files.hpp"

namespace mpg::python {

Exceptions& exceptions() {
  static Exceptions e;
  return e;
}

void raise_with(const py::handle& type, const std::string& message, const py::dict& attrs) {
  py::object e = type(message);
  for (auto item : attrs) py::setattr(e, item.first, item.second);
  PyErr_SetObject(type.ptr(), e.ptr());
  throw py::error_already_set();
}

void raise_error(const std::string& message) {
  raise_with(exceptions().error, message, {});
}

void raise_read_error(const std::string& path, const std::string& error) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) raise_with(exceptions().file_not_found, error, {});
  raise_error(error);
}

std::string read_input(const std::string& path) {
  std::string error;
  auto text = read_file(path, error);
  if (text) return std::move(*text);
  raise_read_error(path, error);
}

py::object to_python(const nlohmann::json& value) {
  switch (value.type()) {
    case nlohmann::json::value_t::object: {
      py::dict d;
      for (const auto& [key, v] : value.items()) d[py::str(key)] = to_python(v);
      return d;
    }
    case nlohmann::json::value_t::array: {
      py::list l;
      for (const auto& v : value) l.append(to_python(v));
      return l;
    }
    case nlohmann::json::value_t::string:
      return py::str(value.get<std::string>());
    case nlohmann::json::value_t::boolean:
      return py::bool_(value.get<bool>());
    case nlohmann::json::value_t::number_integer:
      return py::int_(value.get<std::int64_t>());
    case nlohmann::json::value_t::number_unsigned:
      return py::int_(value.get<std::uint64_t>());
    case nlohmann::json::value_t::number_float:
      return py::float_(value.get<double>());
    default:
      return py::none();
  }
}

void raise_value_error(const std::string& message) {
  throw py::value_error(message);
}

py::list diagnostic_tuples(const Diagnostics& diagnostics, const SourceManager& sources) {
  py::list out;
  for (const Diagnostic& d : diagnostics.all()) {
    std::string file;
    std::uint32_t line = 0, col = 0;
    if (d.range.valid() && d.range.file < sources.size()) {
      const SourceFile& f = sources.file(d.range.file);
      const LineColumn lc = f.line_column(d.range.begin);
      file = f.name();
      line = lc.line;
      col = lc.column;
    }
    const char* severity = d.severity == Severity::Error     ? "error"
                           : d.severity == Severity::Warning ? "warning"
                                                             : "note";
    out.append(py::make_tuple(file, line, col, severity, d.message));
  }
  return out;
}

void raise_compile_error(const Diagnostics& diagnostics, const SourceManager& sources) {
  std::ostringstream text;
  diagnostics.print(text, sources, false);
  std::string message = text.str();
  while (!message.empty() && message.back() == '\n') message.pop_back();
  py::dict attrs;
  attrs["diagnostics"] = diagnostic_tuples(diagnostics, sources);
  raise_with(exceptions().compile_error, message, attrs);
}

std::string path_string(const py::handle& path) {
  return py::str(py::module_::import("os").attr("fspath")(path));
}

namespace {

std::string demonstration_line(const py::handle& item, std::size_t index) {
  if (py::isinstance<py::str>(item)) return item.cast<std::string>();
  if (!py::isinstance<py::sequence>(item) && !py::isinstance<py::iterable>(item))
    raise_value_error("demonstration " + std::to_string(index) +
                      ": expected a str of space-separated terminals or a list of str, got " +
                      std::string(py::str(item.get_type().attr("__name__"))));
  std::string line;
  for (const py::handle word : item) {
    if (!py::isinstance<py::str>(word))
      raise_value_error("demonstration " + std::to_string(index) + ": terminals must be str");
    const std::string w = word.cast<std::string>();
    if (w.empty() || w.find_first_of(" \t\r\n#") != std::string::npos)
      raise_value_error("demonstration " + std::to_string(index) + ": '" + w +
                        "' is not a terminal name");
    line += (line.empty() ? "" : " ") + w;
  }
  return line;
}

}  // namespace

std::optional<std::string> demonstrations_path(const py::handle& seqs) {
  if (!py::isinstance<py::str>(seqs) && !py::hasattr(seqs, "__fspath__")) return std::nullopt;
  std::string name = path_string(seqs);
  std::error_code ec;
  // A string is a path; one that names no file but reads like terminals was meant as text.
  if (py::isinstance<py::str>(seqs) && name.find_first_of(" \t\n") != std::string::npos &&
      !std::filesystem::exists(name, ec))
    raise_value_error("demonstrations: the string '" + name +
                      "' is read as a path, and no such file exists; for demonstrations as "
                      "text, pass a list of them: ['" +
                      name + "']");
  return name;
}

std::string demonstrations_list_text(const py::handle& seqs) {
  if (!py::isinstance<py::sequence>(seqs))
    raise_value_error("demonstrations: expected a path or a list of sequences");
  std::string text;
  std::size_t i = 0;
  for (const py::handle item : seqs) {
    std::string line = demonstration_line(item, i++);
    if (line.find_first_not_of(" \t\r") == std::string::npos)
      raise_value_error("demonstration " + std::to_string(i - 1) +
                        " is empty: every demonstration needs a terminal (results are one per "
                        "demonstration, in order)");
    if (line.find_first_of("\n#") != std::string::npos)
      raise_value_error("demonstration " + std::to_string(i - 1) + ": one line, no '#'");
    text += line + "\n";
  }
  return text;
}

std::string demonstrations_text(const py::handle& seqs, std::string& name) {
  if (auto path = demonstrations_path(seqs)) {
    name = *path;
    return read_input(name);
  }
  name = kListName;
  return demonstrations_list_text(seqs);
}

ir::Demonstrations read_demos(const py::handle& seqs, SourceManager& sources,
                              ir::SymbolTable& symbols, ir::UnknownWords unknown) {
  std::string name;
  std::string text = demonstrations_text(seqs, name);
  const FileId f = sources.add(name, std::move(text));
  Diagnostics diags;
  auto d = ir::read_demonstrations(sources, f, symbols, diags, unknown);
  if (!d) raise_compile_error(diags, sources);
  return std::move(*d);
}

ir::Demonstrations read_demos(const py::handle& seqs, SourceManager& sources,
                              const ir::SymbolTable& symbols) {
  std::string name;
  std::string text = demonstrations_text(seqs, name);
  const FileId f = sources.add(name, std::move(text));
  Diagnostics diags;
  auto d = ir::read_demonstrations(sources, f, symbols, diags);
  if (!d) raise_compile_error(diags, sources);
  return std::move(*d);
}

Eigen::VectorXd to_vector(const py::handle& values, const std::string& what) {
  auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(values);
  if (!a || a.ndim() != 1) raise_value_error(what + ": expected a 1-D array of numbers");
  Eigen::VectorXd v(a.shape(0));
  for (py::ssize_t i = 0; i < a.shape(0); ++i) v[i] = a.at(i);
  return v;
}

py::array_t<double> to_numpy(const Eigen::MatrixXd& m) {
  py::array_t<double> a({m.rows(), m.cols()});
  auto r = a.mutable_unchecked<2>();
  for (Eigen::Index i = 0; i < m.rows(); ++i)
    for (Eigen::Index j = 0; j < m.cols(); ++j) r(i, j) = m(i, j);
  return a;
}

py::array_t<double> to_numpy(const Eigen::VectorXd& v) {
  py::array_t<double> a(v.size());
  auto r = a.mutable_unchecked<1>();
  for (Eigen::Index i = 0; i < v.size(); ++i) r(i) = v[i];
  return a;
}

}  // namespace mpg::python

PYBIND11_MODULE(_mpg, m) {
  namespace py = pybind11;
  using namespace mpg::python;
  m.doc() = "mpg: compile, parse, induce and run movement primitive grammars (docs/python.md).";
  m.attr("__version__") = MPG_VERSION;
  Exceptions& e = exceptions();
  e.error = py::exception<struct ErrorTag>(m, "Error", PyExc_RuntimeError).release();
  e.error.attr("__doc__") = "Base class of every mpg error: bad input, a file that cannot be read.";
  e.compile_error =
      py::exception<struct CompileErrorTag>(m, "CompileError", e.error.ptr()).release();
  e.compile_error.attr("__doc__") =
      "Diagnostics of a grammar or demonstrations; .diagnostics is a list of "
      "(file, line, col, severity, message).";
  e.unsatisfiable =
      py::exception<struct UnsatisfiableTag>(m, "Unsatisfiable", e.error.ptr()).release();
  e.unsatisfiable.attr("__doc__") =
      "No sequence satisfies the targets; .explanation says why every alternative failed.";
  e.run_error = py::exception<struct RunErrorTag>(m, "RunError", e.error.ptr()).release();
  // Both an mpg.Error and the built-in FileNotFoundError (an OSError), so either except catches it.
  py::dict file_not_found_attrs;
  file_not_found_attrs["__module__"] = "mpg";
  file_not_found_attrs["__doc__"] =
      "A file given by path does not exist (mpg.Error, FileNotFoundError).";
  e.file_not_found = py::module_::import("builtins")
                         .attr("type")("FileNotFoundError",
                                       py::make_tuple(e.error, py::handle(PyExc_FileNotFoundError)),
                                       file_not_found_attrs)
                         .release();
  m.attr("FileNotFoundError") = e.file_not_found;
  e.run_error.attr("__doc__") = "A run stopped by an error (a failed builtin, a budget).";
  bind_program(m);
  bind_induce(m);
  auto promp = m.def_submodule("promp", "ProMP libraries: learn, load, save, condition, connect.");
  bind_promp(promp);
  bind_segment(m);
  bind_run(m);
  // Show the public names where users import them from (mpg.Program, mpg.promp.Library).
  for (const char* name :
       {"Error", "CompileError", "Unsatisfiable", "RunError", "Program", "Result"})
    m.attr(name).attr("__module__") = "mpg";
  for (const char* name : {"ProMP", "Library"}) promp.attr(name).attr("__module__") = "mpg.promp";
}
