// SPDX-License-Identifier: Apache-2.0
// mpg.promp (python/): ProMP libraries (runtime/promp/): learn from segments held as NumPy
// arrays, load, save, the per-primitive distributions, conditioning and connectivity (Sec. 3-6).
#include <filesystem>
#include <random>

#include "python/src/common.hpp"
#include "runtime/promp/categories.hpp"
#include "runtime/promp/connectivity.hpp"
#include "runtime/promp/demos.hpp"
#include "runtime/promp/segmentation.hpp"
#include "runtime/promp/segments.hpp"
#include "util/files.hpp"

namespace mpg::python {
namespace {

using Lib = std::shared_ptr<LibraryHandle>;

/// One segment from a T x (1 + D) array: time in seconds, then the D DOFs.
promp::Segment segment_of(const std::string& name, const py::handle& values,
                          const std::vector<std::string>& dofs, std::size_t index) {
  const std::string what = "segment " + std::to_string(index) + " of '" + name + "'";
  auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(values);
  const auto cols = static_cast<py::ssize_t>(dofs.size() + 1);
  if (!a || a.ndim() != 2 || a.shape(1) != cols)
    raise_value_error(what + ": expected an array of shape (T, " + std::to_string(cols) +
                      ") (time, then one column per DOF)");
  promp::Segment s;
  s.primitive = name;
  s.dof_names = dofs;
  s.source = what;
  const py::ssize_t T = a.shape(0);
  s.demo.time.resize(T);
  s.demo.positions.resize(T, cols - 1);
  auto r = a.unchecked<2>();
  for (py::ssize_t t = 0; t < T; ++t) {
    s.demo.time[t] = r(t, 0);
    for (py::ssize_t d = 1; d < cols; ++d) s.demo.positions(t, d - 1) = r(t, d);
  }
  return s;
}

/// Categories: a path to a categories file, or a list of {"name", "dofs", "threshold"} dicts,
/// both read by promp::parse_categories; None gives one category with every DOF.
std::vector<promp::Category> categories_of(const py::handle& categories,
                                           const std::vector<std::string>& dofs) {
  if (categories.is_none()) return promp::all_dofs_category(static_cast<int>(dofs.size()));
  std::string text, name;
  if (py::isinstance<py::str>(categories) || py::hasattr(categories, "__fspath__")) {
    name = path_string(categories);
    text = read_input(name);
  } else {
    name = "<categories>";
    py::dict doc;
    doc["categories"] = categories;
    text = py::module_::import("json").attr("dumps")(doc).cast<std::string>();
  }
  auto cats = promp::parse_categories(text, name, dofs);
  if (!cats) raise_error(cats.error());
  return std::move(*cats);
}

Lib learn(const py::dict& segments, const std::vector<std::string>& dofs, int basis,
          const std::string& basis_kind, const CategoriesArg& categories) {
  if (dofs.empty()) raise_value_error("dofs: at least one DOF name");
  if (basis < 1 || basis > 10000) raise_value_error("basis must be in [1, 10000]");
  auto kind = promp::basis_kind_from_name(basis_kind);
  if (!kind) raise_value_error("basis_kind must be rbf or von_mises");
  std::vector<promp::Segment> segs;
  for (const auto& [key, arrays] : segments) {
    const std::string name = py::str(key);
    std::size_t i = 0;
    for (const py::handle a : arrays) segs.push_back(segment_of(name, a, dofs, i++));
  }
  if (segs.empty()) raise_value_error("segments: no segments");
  promp::LearnOptions options;
  options.basis = promp::make_basis(*kind, basis);
  auto cats = categories_of(categories, dofs);
  std::optional<Expected<promp::Library>> lib;
  {
    py::gil_scoped_release release;
    lib.emplace(promp::learn_library(segs, options, std::move(cats)));
  }
  if (!*lib) raise_error(lib->error());
  if (auto bad = promp::check_library(**lib)) raise_error("learned library is invalid: " + *bad);
  auto h = std::make_shared<LibraryHandle>();
  h->library = std::move(**lib);
  return h;
}

/// Recordings: paths of CSV files (read_recording_csv), or (T, 1 + D) arrays with `dofs`.
std::vector<promp::Segment> recordings_of(const py::handle& recordings, const py::handle& dofs) {
  if (!py::isinstance<py::sequence>(recordings) || py::isinstance<py::str>(recordings))
    raise_value_error("recordings: expected a list of CSV paths or arrays");
  std::vector<promp::Segment> out;
  std::size_t i = 0;
  for (const py::handle r : recordings) {
    if (py::isinstance<py::str>(r) || py::hasattr(r, "__fspath__")) {
      auto s = promp::read_recording_csv(path_string(r));
      if (!s) raise_error(s.error());
      out.push_back(std::move(*s));
    } else {
      if (dofs.is_none()) raise_value_error("dofs: needed when recordings are arrays");
      out.push_back(segment_of("recording", r, dofs.cast<std::vector<std::string>>(), i));
      out.back().source = "recording " + std::to_string(i);
    }
    ++i;
  }
  if (out.empty()) raise_value_error("recordings: no recordings");
  return out;
}

py::dict segment(const RecordingsArg& recordings, const NamesArg& dofs,
                 const OptionalPathArg& output, const CategoriesArg& categories,
                 const OptionalPathArg& names, std::uint64_t seed, int basis,
                 const std::string& basis_kind, int k_min, int k_max) {
  const std::vector<promp::Segment> recs = recordings_of(recordings, dofs);
  auto kind = promp::basis_kind_from_name(basis_kind);
  if (!kind) raise_value_error("basis_kind must be rbf or von_mises");
  if (basis < 1 || basis > 10000) raise_value_error("basis must be in [1, 10000]");
  promp::SegmentationOptions options;
  options.learn.basis = promp::make_basis(*kind, basis);
  options.seed = seed;
  options.k_min = k_min;
  options.k_max = k_max;
  if (!categories.is_none()) options.categories = categories_of(categories, recs.front().dof_names);
  if (!names.is_none()) {
    const std::string path = path_string(names);
    const std::string text = read_input(path);
    std::vector<std::string> sources;
    sources.reserve(recs.size());
    for (const auto& r : recs) sources.push_back(r.source);
    auto parsed = promp::parse_segment_names(text, path, sources);
    if (!parsed) raise_error(parsed.error());
    options.names = std::move(*parsed);
  }
  std::optional<Expected<promp::Segmentation>> seg;
  {
    py::gil_scoped_release release;
    seg.emplace(promp::segment_recordings(recs, options));
  }
  if (!*seg) raise_error((*seg).error());
  const promp::Segmentation& result = **seg;
  if (!output.is_none()) {
    std::string error;
    if (!promp::write_segmentation(path_string(output), result, recs, error)) raise_error(error);
  }
  py::list per_recording, demos;
  for (std::size_t r = 0; r < recs.size(); ++r) {
    const promp::RecordingSegmentation& rs = result.recordings[r];
    py::list labels, times;
    for (int l : rs.labels) labels.append(result.library.primitives[static_cast<size_t>(l)].name);
    for (Eigen::Index b : rs.boundaries) times.append(recs[r].demo.time(b));
    demos.append(labels);
    per_recording.append(py::dict(py::arg("source") = recs[r].source,
                                  py::arg("boundaries") = rs.boundaries,
                                  py::arg("boundary_times") = times, py::arg("labels") = labels,
                                  py::arg("log_likelihood") = rs.log_likelihood));
  }
  auto h = std::make_shared<LibraryHandle>();
  h->library = result.library;
  if (!output.is_none()) h->path = path_string(output) + "/library.promp.json";
  return py::dict(py::arg("K") = result.K, py::arg("library") = h, py::arg("demos") = demos,
                  py::arg("recordings") = per_recording);
}

void save(LibraryHandle& h, const PathArg& path, int digits) {
  if (digits < 6 || digits > 17) raise_value_error("digits must be in [6, 17]");
  const std::string p = path_string(path);
  std::string error;
  if (!write_file_atomic(p, promp::library_to_json(h.library, digits), error)) raise_error(error);
  h.path = p;
}

const promp::ProMP& primitive(const LibraryHandle& h, const std::string& name) {
  const promp::ProMP* p = h.library.find(name);
  if (!p) throw py::key_error("no primitive '" + name + "' in the library");
  return *p;
}

Eigen::VectorXd phases_of(const py::handle& phases) {
  Eigen::VectorXd z = to_vector(phases, "phases");
  for (Eigen::Index i = 0; i < z.size(); ++i)
    if (!(z[i] >= 0 && z[i] <= 1)) raise_value_error("phases must lie in [0, 1]");
  return z;
}

py::array_t<double> covariances(const promp::ProMP& p, const ArrayArg& phases) {
  const Eigen::VectorXd z = phases_of(phases);
  py::array_t<double> out(
      {z.size(), static_cast<Eigen::Index>(p.n_dofs), static_cast<Eigen::Index>(p.n_dofs)});
  auto w = out.mutable_unchecked<3>();
  for (Eigen::Index k = 0; k < z.size(); ++k) {
    const promp::Gaussian g = promp::position_distribution(p, z[k]);
    for (Eigen::Index i = 0; i < g.cov.rows(); ++i)
      for (Eigen::Index j = 0; j < g.cov.cols(); ++j) w(k, i, j) = g.cov(i, j);
  }
  return out;
}

py::array_t<double> sample_promp(const promp::ProMP& p, int n, std::uint64_t seed,
                                 const OptionalArrayArg& phases, bool noise) {
  if (n < 1) raise_value_error("n must be at least 1");
  const Eigen::VectorXd z = phases.is_none() ? promp::linspace_phases(101) : phases_of(phases);
  std::mt19937_64 rng(seed);
  py::array_t<double> out(
      {static_cast<Eigen::Index>(n), z.size(), static_cast<Eigen::Index>(p.n_dofs)});
  auto w = out.mutable_unchecked<3>();
  for (int s = 0; s < n; ++s) {
    const Eigen::MatrixXd traj = promp::sample_trajectory(p, z, rng, noise);
    for (Eigen::Index k = 0; k < traj.rows(); ++k)
      for (Eigen::Index d = 0; d < traj.cols(); ++d) w(s, k, d) = traj(k, d);
  }
  return out;
}

promp::ProMP condition_promp(const promp::ProMP& p, double phase, const ArrayArg& point,
                             const OptionalArrayArg& sigma, const IndicesArg& dofs) {
  promp::ViaPoint via;
  via.z = phase;
  via.y = to_vector(point, "point");
  if (!dofs.is_none()) via.dofs = dofs.cast<std::vector<int>>();
  if (!sigma.is_none()) {
    auto s = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(sigma);
    if (!s || s.ndim() != 2 || s.shape(0) != via.y.size() || s.shape(1) != via.y.size())
      raise_value_error("sigma: expected a square covariance matching the point");
    via.Sigma_y.resize(via.y.size(), via.y.size());
    auto r = s.unchecked<2>();
    for (py::ssize_t i = 0; i < s.shape(0); ++i)
      for (py::ssize_t j = 0; j < s.shape(1); ++j) via.Sigma_y(i, j) = r(i, j);
  }
  auto c = promp::condition(p, via);
  if (!c) raise_error(c.error());
  return std::move(*c);
}

py::dict library_connectivity(const LibraryHandle& h, const DemonstrationsArg& seqs, double alpha,
                              double n_std) {
  if (!(alpha > 0) || !(n_std > 0)) raise_value_error("alpha and n_std must be > 0");
  std::string name;
  const std::string text = demonstrations_text(seqs, name);
  auto demos = promp::read_demos(text, h.library.names(), name);
  if (!demos) raise_error(demos.error());
  auto rel = promp::compute_connectivity(h.library, *demos,
                                         {.alpha = alpha, .n_std = n_std, .epsilon = std::nullopt});
  if (!rel) raise_error(rel.error());
  auto names_of = [&](const std::vector<int>& idx) {
    py::list out;
    for (int i : idx) out.append(rel->primitives[static_cast<std::size_t>(i)]);
    return out;
  };
  py::dict d, cats, fwd, bwd;
  d["primitives"] = rel->primitives;
  d["category_names"] = rel->category_names;
  d["overlap"] = to_numpy(rel->overlap);
  d["epsilon"] = rel->epsilon;
  d["alpha"] = rel->alpha;
  d["n_std"] = rel->n_std;
  for (std::size_t i = 0; i < rel->primitives.size(); ++i) {
    const py::str n(rel->primitives[i]);
    py::list c;
    for (int k : rel->categories[i]) c.append(rel->category_names[static_cast<std::size_t>(k)]);
    cats[n] = c;
    fwd[n] = names_of(rel->con_forward[i]);
    bwd[n] = names_of(rel->con_backward[i]);
  }
  d["categories"] = cats;
  d["con_forward"] = fwd;
  d["con_backward"] = bwd;
  return d;
}

void bind_promp_class(py::module_& m) {
  py::class_<promp::ProMP>(m, "ProMP", "One probabilistic movement primitive (Sec. 3.2).")
      .def_readonly("name", &promp::ProMP::name, "The primitive (terminal) name.")
      .def_readonly("duration", &promp::ProMP::duration, "Seconds for phase 0 -> 1.")
      .def_readonly("n_dofs", &promp::ProMP::n_dofs, "D, the number of DOFs.")
      .def_readonly("n_demos", &promp::ProMP::n_demos, "Demonstrations it was learned from.")
      .def_property_readonly(
          "basis_kind",
          [](const promp::ProMP& p) { return std::string(promp::basis_kind_name(p.basis.kind)); },
          "rbf or von_mises.")
      .def_property_readonly(
          "basis_n", [](const promp::ProMP& p) { return p.basis.n; }, "Basis functions per DOF.")
      .def_property_readonly(
          "mu_w", [](const promp::ProMP& p) { return to_numpy(p.mu_w); },
          "Mean weights mu_w, shape (D n,).")
      .def_property_readonly(
          "Sigma_w", [](const promp::ProMP& p) { return to_numpy(p.Sigma_w); },
          "Weight covariance Sigma_w, shape (D n, D n).")
      .def_property_readonly(
          "Sigma_obs", [](const promp::ProMP& p) { return to_numpy(p.Sigma_obs); },
          "Observation noise Sigma_obs, shape (D, D).")
      .def(
          "mean",
          [](const promp::ProMP& p, const ArrayArg& phases) {
            return to_numpy(promp::mean_trajectory(p, phases_of(phases)));
          },
          py::arg("phases"),
          "Mean positions at each phase in [0, 1]: shape (len(phases), D) (Eq. 4).")
      .def("cov", &covariances, py::arg("phases"),
           "Position covariance at each phase: shape (len(phases), D, D) (Eq. 4).")
      .def("sample", &sample_promp, py::arg("n") = 1, py::arg("seed") = 0,
           py::arg("phases") = py::none(), py::arg("noise") = false,
           "n trajectories drawn from the weight distribution: shape (n, len(phases), D); "
           "phases default to 101 evenly spaced.")
      .def("condition", &condition_promp, py::arg("phase"), py::arg("point"),
           py::arg("sigma") = py::none(), py::arg("dofs") = py::none(),
           "A new ProMP conditioned to pass through `point` at `phase` (Gaussian conditioning of "
           "the weights); `dofs` selects the constrained DOFs, `sigma` their covariance.")
      .def("__repr__", [](const promp::ProMP& p) { return "<mpg.promp.ProMP '" + p.name + "'>"; });
}

}  // namespace

std::shared_ptr<LibraryHandle> load_library(const py::handle& path) {
  auto h = std::make_shared<LibraryHandle>();
  h->path = path_string(path);
  std::error_code ec;
  if (!std::filesystem::exists(h->path, ec))
    raise_with(exceptions().file_not_found, h->path + ": cannot open: No such file or directory",
               {});
  auto lib = promp::load_library(h->path);
  if (!lib) raise_error(lib.error());
  h->library = std::move(*lib);
  return h;
}

void bind_segment(py::module_& m) {
  m.def("segment", &segment, py::arg("recordings"), py::arg("dofs") = py::none(),
        py::arg("output") = py::none(), py::arg("categories") = py::none(),
        py::arg("names") = py::none(), py::arg("seed") = 1, py::arg("basis") = 10,
        py::arg("basis_kind") = "rbf", py::arg("k_min") = 1, py::arg("k_max") = 30,
        "Segments continuous recordings (CSV paths, or (T, 1 + D) arrays with `dofs`) into "
        "primitives (`mpgc segment`): a dict {K, library, demos, recordings}; with `output` it "
        "writes the folder mpgc segment -o writes.");
}

void bind_promp(py::module_& m) {
  bind_promp_class(m);
  py::class_<LibraryHandle, Lib>(m, "Library",
                                 "A ProMP library: primitives over the same DOFs, with categories.")
      .def_static(
          "load", [](const PathArg& path) { return load_library(path); }, py::arg("path"),
          "Reads a library file (docs/promp-library.md).")
      .def(py::pickle(
          [](const LibraryHandle& h) {
            // 17 significant digits: every double reads back to itself.
            return py::make_tuple(promp::library_to_json(h.library, 17), h.path);
          },
          [](const py::tuple& t) {
            if (t.size() != 2) raise_value_error("Library: not a pickled Library");
            auto lib = promp::parse_library(t[0].cast<std::string>(), "<pickle>");
            if (!lib) raise_error(lib.error());
            auto h = std::make_shared<LibraryHandle>();
            h->library = std::move(*lib);
            h->path = t[1].cast<std::string>();
            return h;
          }))
      .def("save", &save, py::arg("path"), py::arg("digits") = 10,
           "Writes the library atomically (`mpgc promp learn -o`).")
      .def_property_readonly(
          "path", [](const LibraryHandle& h) { return h.path; },
          "The file it was loaded from or saved to ('' when only in memory).")
      .def_property_readonly(
          "dofs", [](const LibraryHandle& h) { return h.library.dof_names; }, "DOF names.")
      .def_property_readonly(
          "names", [](const LibraryHandle& h) { return h.library.names(); },
          "Primitive names in library order.")
      .def_property_readonly(
          "categories",
          [](const LibraryHandle& h) {
            py::list out;
            for (const promp::Category& c : h.library.categories)
              out.append(py::dict(py::arg("name") = c.name, py::arg("dofs") = c.dofs,
                                  py::arg("threshold") = c.threshold));
            return out;
          },
          "Categories as dicts {name, dofs, threshold}.")
      .def(
          "__len__", [](const LibraryHandle& h) { return h.library.primitives.size(); },
          "The number of primitives.")
      .def(
          "__contains__",
          [](const LibraryHandle& h, const std::string& n) { return h.library.find(n) != nullptr; },
          py::arg("name"), "Whether the library has a primitive called `name`.")
      .def(
          "__getitem__",
          [](const LibraryHandle& h, const std::string& n) { return primitive(h, n); },
          py::arg("name"), "The primitive called `name` (KeyError if none).")
      .def("connectivity", &library_connectivity, py::arg("seqs"), py::arg("alpha") = 0.95,
           py::arg("n_std") = 2.0,
           "Overlap matrix, threshold epsilon and Con sets for demonstrations (Sec. 6; "
           "`mpgc promp connect --json`).")
      .def("__repr__", [](const LibraryHandle& h) {
        return "<mpg.promp.Library of " + std::to_string(h.library.primitives.size()) +
               " primitives>";
      });
  m.def("learn", &learn, py::arg("segments"), py::arg("dofs"), py::arg("basis") = 10,
        py::arg("basis_kind") = "rbf", py::arg("categories") = py::none(),
        "Learns one ProMP per primitive from segments: {name: [array (T, 1 + D): time in "
        "seconds, then the DOFs]} (`mpgc promp learn`). `categories` is a categories file or a "
        "list of {name, dofs, threshold}.");
}

}  // namespace mpg::python
