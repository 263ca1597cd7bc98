// SPDX-License-Identifier: Apache-2.0
// Graph figures through libgvc (report/): parse the dot text with agmemread, lay it out with the
// dot engine, render into memory with gvRenderData and write that atomically. Graphviz keeps
// global state (its error handler, the plugin registry, font caches), so one context serves the
// process and one mutex serialises every call.
#include "report/graph.hpp"

#include <fmt/format.h>
#include <graphviz/cgraph.h>
#include <graphviz/gvc.h>
#include <memory>
#include <mutex>

#include "ir/files.hpp"

namespace mpg::report {

namespace {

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
  static GVC_t* const kContext = gvContext();
  return kContext;
}

/// One graph of one call: laid out and closed again when it ends.
struct GraphvizCall {
  GVC_t* gvc = nullptr;
  Agraph_t* graph = nullptr;
  bool laid_out = false;
  ~GraphvizCall() {
    if (laid_out) gvFreeLayout(gvc, graph);
    if (graph) agclose(graph);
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
  graphviz_messages().clear();
  agseterrf(collect_message);
  GraphvizCall call;
  call.gvc = graphviz_context();
  call.graph = agmemread(dot.c_str());
  if (!call.graph) {
    error = "Graphviz cannot read the graph: " + trimmed(graphviz_messages());
    return std::nullopt;
  }
  if (format == ImageFormat::png) {
    char dpi[] = "dpi", value[] = "144", none[] = "";
    agsafeset(call.graph, dpi, value, none);
  }
  if (gvLayout(call.gvc, call.graph, "dot") != 0) {
    error = "Graphviz's dot layout failed: " + trimmed(graphviz_messages());
    return std::nullopt;
  }
  call.laid_out = true;
  char* data = nullptr;
  unsigned int length = 0;
  const char* name = format == ImageFormat::svg ? "svg" : "png";
  if (gvRenderData(call.gvc, call.graph, name, &data, &length) != 0 || !data) {
    error = fmt::format("Graphviz cannot render {} (is its {} plugin installed?): {}", name, name,
                        trimmed(graphviz_messages()));
    if (data) gvFreeRenderData(data);
    return std::nullopt;
  }
  std::string out(data, length);
  gvFreeRenderData(data);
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
