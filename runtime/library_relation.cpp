// SPDX-License-Identifier: Apache-2.0
// The ProMP library as the inducer's connectivity relation (runtime/).
#include "runtime/library_relation.hpp"

#include <fmt/format.h>

#include "ir/names.hpp"
#include "runtime/promp/connectivity.hpp"

namespace mpg::runtime {

Expected<LibraryRelation> library_relation(const promp::Library& library,
                                           const std::vector<std::string>& alphabet,
                                           std::span<const ir::Sequence> sequences) {
  LibraryRelation out;
  std::vector<int> index(alphabet.size());
  for (std::size_t t = 0; t < alphabet.size(); ++t) {
    index[t] = library.index_of(alphabet[t]);
    if (index[t] < 0) out.unmatched.push_back(alphabet[t]);
  }
  std::vector<std::vector<int>> demos;
  for (const ir::Sequence& s : sequences) {
    std::vector<int> d;
    for (ir::SymbolId t : s)
      if (t < index.size() && index[t] >= 0) d.push_back(index[t]);
    demos.push_back(std::move(d));
  }
  auto con = promp::compute_connectivity(library, demos);
  if (!con) return Error{con.error()};
  induce::ConnectivityRelation& rel = out.relation;
  rel.alphabet_size = alphabet.size();
  rel.category_names = con->category_names;
  rel.categories.resize(alphabet.size());
  rel.connectible.assign(alphabet.size(), std::vector<char>(alphabet.size(), 0));
  for (std::size_t t = 0; t < alphabet.size(); ++t) {
    if (index[t] < 0) continue;
    for (int c : con->categories[static_cast<std::size_t>(index[t])])
      rel.categories[t].push_back(static_cast<std::uint32_t>(c));
    for (std::size_t u = 0; u < alphabet.size(); ++u)
      if (index[u] >= 0) rel.connectible[t][u] = con->connectible(index[t], index[u]) ? 1 : 0;
  }
  return out;
}

bool check_demonstration_words(const promp::Library& library, std::string_view library_name,
                               const SourceManager& sources, const ir::Demonstrations& demos,
                               const ir::SymbolTable& symbols, Diagnostics& diagnostics) {
  // Per symbol: whether it was looked up, whether the library has it, where it first occurs
  // and how often (unknown words only).
  struct Word {
    bool seen = false, known = false;
    SourceRange first;
    std::size_t count = 0;
  };
  std::vector<Word> words(symbols.size());
  std::vector<ir::SymbolId> order;  // the unknown words, in order of first appearance
  for (std::size_t i = 0; i < demos.sequences.size(); ++i)
    for (std::size_t k = 0; k < demos.sequences[i].size(); ++k) {
      const ir::SymbolId t = demos.sequences[i][k];
      Word& w = words[t];
      if (!w.seen) {
        w.seen = true;
        w.known = library.index_of(symbols.name(t)) >= 0;
        if (!w.known) {
          w.first = ir::word_range(sources, demos.ranges[i], k);
          order.push_back(t);
        }
      }
      if (!w.known) ++w.count;
    }
  const std::vector<std::string> primitives = library.names();
  for (const ir::SymbolId t : order) {
    const Word& u = words[t];
    const std::string& word = symbols.name(t);
    std::string more = u.count > 1 ? fmt::format(" ({} occurrences)", u.count) : "";
    Diagnostic& d = diagnostics.error(
        u.first, fmt::format("unknown primitive '{}'{}: {} has no such primitive{}", word, more,
                             library_name, ir::did_you_mean(word, primitives)));
    if (t == order.front())
      d.notes.push_back({{},
                         "a grammar induced with a library names its primitives; to keep other "
                         "words as terminals outside connectivity, allow unknown words "
                         "(mpgc induce --allow-unknown, allow_unknown=True in Python)"});
  }
  return order.empty();
}

}  // namespace mpg::runtime
