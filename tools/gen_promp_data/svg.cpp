// SVG figures for docs/figures/ (tools/gen_promp_data/): overlap matrix and psi_vel bars.
#include "tools/gen_promp_data/svg.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>

namespace mpg::gen {

namespace {

const char* kPalette[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e"};
const char* kShade[] = {"#dbe9f6", "#f8dcdc", "#dff1df", "#ece3f3", "#fde9d6"};

std::string esc(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '<') out += "&lt;";
    else if (c == '>') out += "&gt;";
    else if (c == '&') out += "&amp;";
    else out += c;
  }
  return out;
}

}  // namespace

std::string overlap_svg(const promp::ConnectivityRelation& rel, int category,
                        const std::string& title) {
  std::vector<int> members;
  for (size_t i = 0; i < rel.primitives.size(); ++i) {
    const auto& c = rel.categories[i];
    if (std::find(c.begin(), c.end(), category) != c.end()) members.push_back(static_cast<int>(i));
  }
  const int n = static_cast<int>(members.size());
  const int cell = 64, left = 130, top = 120;
  const int w = left + n * cell + 40, h = top + n * cell + 70;
  std::string s = fmt::format(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{}\" height=\"{}\" "
      "font-family=\"sans-serif\" font-size=\"12\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n",
      w, h);
  s += fmt::format("<text x=\"{}\" y=\"22\" font-size=\"15\" text-anchor=\"middle\">{}</text>\n", w / 2, esc(title));
  s += fmt::format("<text x=\"{}\" y=\"40\" text-anchor=\"middle\">epsilon = {:.2f} (alpha = {}, n = {}); "
                   "row -&gt; column, outlined: connectible</text>\n", w / 2, rel.epsilon, rel.alpha, rel.n_std);
  for (int a = 0; a < n; ++a) {
    const std::string& name = rel.primitives[static_cast<size_t>(members[static_cast<size_t>(a)])];
    s += fmt::format("<text x=\"{}\" y=\"{}\" text-anchor=\"end\" dominant-baseline=\"middle\">{}</text>\n",
                     left - 8, top + a * cell + cell / 2, esc(name));
    s += fmt::format("<text transform=\"translate({},{}) rotate(-45)\">{}</text>\n",
                     left + a * cell + cell / 2 - 4, top - 8, esc(name));
  }
  for (int a = 0; a < n; ++a) {
    for (int b = 0; b < n; ++b) {
      const int i = members[static_cast<size_t>(a)], j = members[static_cast<size_t>(b)];
      const double v = rel.overlap(i, j);
      const int g = static_cast<int>(std::lround(255.0 * (1.0 - std::clamp(v, 0.0, 1.0))));
      const int x = left + b * cell, y = top + a * cell;
      s += fmt::format("<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"rgb({},{},255)\" stroke=\"#888\"/>\n",
                       x, y, cell, cell, g, g);
      if (rel.connectible(i, j)) {
        s += fmt::format("<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"none\" stroke=\"#d62728\" stroke-width=\"3\"/>\n",
                         x + 2, y + 2, cell - 4, cell - 4);
      }
      s += fmt::format("<text x=\"{}\" y=\"{}\" text-anchor=\"middle\" dominant-baseline=\"middle\" fill=\"{}\">{:.2f}</text>\n",
                       x + cell / 2, y + cell / 2, v > 0.55 ? "white" : "black", v);
    }
  }
  s += fmt::format("<text x=\"{}\" y=\"{}\">from (rows) / to (columns)</text>\n", left, top + n * cell + 30);
  s += "</svg>\n";
  return s;
}

std::string psi_vel_svg(const promp::Library& lib, const promp::ConnectivityRelation& rel,
                        const std::string& title) {
  const int D = static_cast<int>(lib.dof_names.size());
  const int P = static_cast<int>(lib.primitives.size());
  const int bar = 9, group = P * bar + 14, left = 60, top = 50, plot_h = 300;
  const int w = left + D * group + 190, h = top + plot_h + 70;
  double vmax = 0.0;
  for (const auto& psi : rel.psi_vel) vmax = std::max(vmax, psi.maxCoeff());
  vmax = std::ceil(vmax * 5.0) / 5.0;
  auto ypos = [&](double v) { return top + plot_h - static_cast<int>(std::lround(plot_h * v / vmax)); };
  std::string s = fmt::format(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{}\" height=\"{}\" "
      "font-family=\"sans-serif\" font-size=\"11\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n",
      w, h);
  s += fmt::format("<text x=\"{}\" y=\"22\" font-size=\"15\" text-anchor=\"middle\">{}</text>\n", (left + D * group) / 2, esc(title));
  for (size_t c = 0; c < lib.categories.size(); ++c) {  // background: the category's DOFs
    for (int d : lib.categories[c].dofs) {
      s += fmt::format("<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"{}\"/>\n", left + d * group, top,
                       group, plot_h, kShade[c % 5]);
      s += fmt::format("<line x1=\"{}\" x2=\"{}\" y1=\"{}\" y2=\"{}\" stroke=\"{}\" stroke-dasharray=\"4 3\"/>\n",
                       left + d * group, left + (d + 1) * group, ypos(lib.categories[c].threshold),
                       ypos(lib.categories[c].threshold), kPalette[c % 5]);
    }
  }
  for (int d = 0; d < D; ++d) {
    for (int p = 0; p < P; ++p) {
      const auto& cats = rel.categories[static_cast<size_t>(p)];
      const char* colour = cats.empty() ? "#999" : kPalette[cats.front() % 5];
      const double v = rel.psi_vel[static_cast<size_t>(p)](d);
      const int x = left + d * group + 7 + p * bar;
      s += fmt::format("<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"{}\"><title>{} {}: {:.3f}</title></rect>\n",
                       x, ypos(v), bar - 1, top + plot_h - ypos(v), colour, esc(lib.primitives[static_cast<size_t>(p)].name),
                       esc(lib.dof_names[static_cast<size_t>(d)]), v);
    }
    s += fmt::format("<text x=\"{}\" y=\"{}\" text-anchor=\"middle\">{}</text>\n", left + d * group + group / 2,
                     top + plot_h + 16, esc(lib.dof_names[static_cast<size_t>(d)]));
  }
  for (int k = 0; k <= 5; ++k) {
    const double v = vmax * k / 5.0;
    s += fmt::format("<text x=\"{}\" y=\"{}\" text-anchor=\"end\">{:.2f}</text>\n", left - 6, ypos(v) + 4, v);
  }
  s += fmt::format("<line x1=\"{}\" x2=\"{}\" y1=\"{}\" y2=\"{}\" stroke=\"black\"/>\n", left, left + D * group,
                   top + plot_h, top + plot_h);
  s += fmt::format("<text transform=\"translate(16,{}) rotate(-90)\" text-anchor=\"middle\">psi_vel (units/s, Eq. 7)</text>\n",
                   top + plot_h / 2);
  // Legend: primitives in bar order, coloured by category.
  for (int p = 0; p < P; ++p) {
    const auto& cats = rel.categories[static_cast<size_t>(p)];
    std::string label = lib.primitives[static_cast<size_t>(p)].name + " (";
    for (size_t k = 0; k < cats.size(); ++k) label += (k ? "," : "") + lib.categories[static_cast<size_t>(cats[k])].name;
    label += ")";
    const int y = top + 10 + p * 16;
    s += fmt::format("<rect x=\"{}\" y=\"{}\" width=\"10\" height=\"10\" fill=\"{}\"/>\n", left + D * group + 14, y,
                     cats.empty() ? "#999" : kPalette[cats.front() % 5]);
    s += fmt::format("<text x=\"{}\" y=\"{}\">{}. {}</text>\n", left + D * group + 30, y + 9, p + 1, esc(label));
  }
  s += fmt::format("<text x=\"{}\" y=\"{}\">bars per DOF in legend order; shading: the category's DOFs; dashed: its threshold</text>\n",
                   left, top + plot_h + 40);
  s += "</svg>\n";
  return s;
}

}  // namespace mpg::gen
