// SPDX-License-Identifier: Apache-2.0
// Graph figures through libgvc (report/): parse the dot text with agmemread, lay it out with the
// dot engine, render into memory with gvRenderData and write that atomically. Graphviz keeps
// global state (its error handler, the plugin registry, font caches), so one context serves the
// process and one mutex serialises every call. libgvc and libcgraph are opened at the first
// graph (report/shared_library.hpp) and called through graphviz().
#include "report/graph.hpp"

#include <fmt/format.h>
#include <graphviz/cgraph.h>
#include <graphviz/gvc.h>
#include <memory>
#include <mutex>

#include "report/shared_library.hpp"
#include "util/files.hpp"

namespace mpg::report {

namespace {

// The Graphviz functions graph.cpp calls: libcgraph's, then libgvc's.
#define MPG_CGRAPH_FUNCTIONS(X) X(agclose) X(agmemread) X(agsafeset) X(agseterrf)
#define MPG_GVC_FUNCTIONS(X) \
  X(gvContext) X(gvFreeLayout) X(gvFreeRenderData) X(gvLayout) X(gvRenderData)

/// Graphviz's functions, as pointers of the types its headers declare.
struct Graphviz {
// The argument is a name, which parentheses would not leave one.
#define MPG_GRAPHVIZ_MEMBER(name) \
  decltype(&::name) name = nullptr;  // NOLINT(bugprone-macro-parentheses)
  MPG_CGRAPH_FUNCTIONS(MPG_GRAPHVIZ_MEMBER)
  MPG_GVC_FUNCTIONS(MPG_GRAPHVIZ_MEMBER)
#undef MPG_GRAPHVIZ_MEMBER
};

/// libcgraph and libgvc (MPG_CGRAPH_SONAME, MPG_GVC_SONAME, found by CMake), opened at the
/// first call; throws MissingLibrary if they cannot be, and a later call tries again.
const Graphviz& graphviz() {
  static const Graphviz kApi = [] {
    Graphviz g;
    void* library = open_shared_library(MPG_CGRAPH_SONAME, "drawing a graph");
#define MPG_GRAPHVIZ_LOAD(name) \
  g.name = shared_library_function<decltype(g.name)>(library, soname, #name);
    const char* soname = MPG_CGRAPH_SONAME;
    MPG_CGRAPH_FUNCTIONS(MPG_GRAPHVIZ_LOAD)
    library = open_shared_library(MPG_GVC_SONAME, "drawing a graph");
    soname = MPG_GVC_SONAME;
    MPG_GVC_FUNCTIONS(MPG_GRAPHVIZ_LOAD)
#undef MPG_GRAPHVIZ_LOAD
    return g;
  }();
  return kApi;
}
#undef MPG_CGRAPH_FUNCTIONS
#undef MPG_GVC_FUNCTIONS

std::mutex& graphviz_mutex() {
  static std::mutex m;
  return m;
}

/// Graphviz's messages of the current call (under graphviz_mutex()).
std::string& graphviz_messages() {
  static std::string messages;
  return messages;
}

int collect_message(char* text) {
  graphviz_messages() += text;
  return 0;
}

/// The one Graphviz context of the process, made on first use and never freed: the pango
/// plugin caches the last font name it measured, which points into the context's font table,
/// so a second context after gvFreeContext reads freed memory (found by ASan, Graphviz 2.42).
GVC_t* graphviz_context() {
  static GVC_t* const kContext = graphviz().gvContext();
  return kContext;
}

/// One graph of one call: laid out and closed again when it ends.
struct GraphvizCall {
  GVC_t* gvc = nullptr;
  Agraph_t* graph = nullptr;
  bool laid_out = false;
  ~GraphvizCall() {
    if (laid_out) graphviz().gvFreeLayout(gvc, graph);
    if (graph) graphviz().agclose(graph);
  }
};

std::string trimmed(std::string s) {
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
  return s;
}

}  // namespace

std::optional<std::string> render_dot(const std::string& dot, ImageFormat format,
                                      std::string& error) {
  std::lock_guard lock(graphviz_mutex());
  const Graphviz* loaded = nullptr;
  try {
    loaded = &graphviz();
  } catch (const MissingLibrary& e) {
    error = e.what();
    return std::nullopt;
  }
  const Graphviz& gv = *loaded;
  graphviz_messages().clear();
  gv.agseterrf(collect_message);
  GraphvizCall call;
  call.gvc = graphviz_context();
  call.graph = gv.agmemread(dot.c_str());
  if (!call.graph) {
    error = "Graphviz cannot read the graph: " + trimmed(graphviz_messages());
    return std::nullopt;
  }
  if (format == ImageFormat::png) {
    char dpi[] = "dpi", value[] = "144", none[] = "";
    gv.agsafeset(call.graph, dpi, value, none);
  }
  if (gv.gvLayout(call.gvc, call.graph, "dot") != 0) {
    error = "Graphviz's dot layout failed: " + trimmed(graphviz_messages());
    return std::nullopt;
  }
  call.laid_out = true;
  char* data = nullptr;
  unsigned int length = 0;
  const char* name = format == ImageFormat::svg ? "svg" : "png";
  if (gv.gvRenderData(call.gvc, call.graph, name, &data, &length) != 0 || !data) {
    error = fmt::format("Graphviz cannot render {} (is its {} plugin installed?): {}", name, name,
                        trimmed(graphviz_messages()));
    if (data) gv.gvFreeRenderData(data);
    return std::nullopt;
  }
  std::string out(data, length);
  gv.gvFreeRenderData(data);
  return out;
}

bool write_graph(const ir::DotGraph& graph, const std::string& path, std::string& error) {
  const auto format = format_for_path(path);
  if (!format) {
    error = path + ": unknown figure format, use .svg or .png";
    return false;
  }
  if (graph.nodes.size() > kMaxGraphNodes) {
    error = fmt::format(
        "{}: the graph has {} nodes, more than the {} a figure is drawn for "
        "(write it as dot text instead)",
        path, graph.nodes.size(), kMaxGraphNodes);
    return false;
  }
  auto bytes = render_dot(ir::print_dot(graph), *format, error);
  if (!bytes) {
    error = path + ": " + error;
    return false;
  }
  return write_file_atomic(path, *bytes, error);
}

}  // namespace mpg::report
