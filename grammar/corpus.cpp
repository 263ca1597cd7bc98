// SPDX-License-Identifier: Apache-2.0
// Corpus deduplication and parallel scoring of p(D|G) (Eq. 10) for the PCFG engine (grammar/).
// Per-sequence results go into a vector first and are summed in corpus order afterwards, so the
// total is bit-identical for any number of threads.
#include "grammar/corpus.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <limits>

namespace mpg::grammar {

namespace {

/// FNV-1a over the symbol ids of `s`, with a final mix for the table's low bits.
std::uint64_t sequence_hash(const Sequence& s) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (const ir::SymbolId id : s) h = (h ^ id) * 0x100000001b3ULL;
  return h ^ (h >> 32);
}

/// Deduplicates `demos` into `c` in order of first appearance, writing each demonstration's
/// index to `slot(i, index)`; `store(i)` gives the sequence to keep when demonstration i is new.
/// Open addressing on a table of at least twice as many entries as demonstrations.
template <class Store, class Slot>
void deduplicate(std::span<const Sequence> demos, Corpus& c, Store store, Slot slot) {
  constexpr std::uint32_t kEmpty = UINT32_MAX;
  std::size_t capacity = 16;
  while (capacity < 2 * demos.size()) capacity *= 2;
  std::vector<std::uint32_t> table(capacity, kEmpty);  // indices into c.sequences
  std::vector<std::uint64_t> hashes;                   // of c.sequences
  for (std::size_t i = 0; i < demos.size(); ++i) {
    const std::uint64_t h = sequence_hash(demos[i]);
    std::size_t at = h & (capacity - 1);
    while (table[at] != kEmpty && (hashes[table[at]] != h || c.sequences[table[at]] != demos[i]))
      at = (at + 1) & (capacity - 1);
    if (table[at] == kEmpty) {
      table[at] = static_cast<std::uint32_t>(c.sequences.size());
      hashes.push_back(h);
      c.sequences.push_back(store(i));
      c.counts.push_back(0);
    }
    ++c.counts[table[at]];
    slot(i, table[at]);
  }
}

}  // namespace

Corpus Corpus::from(std::span<const Sequence> demonstrations) {
  Corpus c;
  deduplicate(
      demonstrations, c, [&](std::size_t i) { return demonstrations[i]; },
      [](std::size_t, std::uint32_t) {});
  return c;
}

Corpus Corpus::from(std::vector<Sequence>&& demonstrations, std::vector<std::uint32_t>& slots) {
  Corpus c;
  slots.resize(demonstrations.size());
  deduplicate(
      demonstrations, c, [&](std::size_t i) { return std::move(demonstrations[i]); },
      [&](std::size_t i, std::uint32_t index) { slots[i] = index; });
  demonstrations.clear();
  demonstrations.shrink_to_fit();
  return c;
}

void Corpus::add(const Sequence& sequence, std::uint64_t count) {
  for (std::size_t i = 0; i < sequences.size(); ++i)
    if (sequences[i] == sequence) {
      counts[i] += count;
      return;
    }
  sequences.push_back(sequence);
  counts.push_back(count);
}

std::uint64_t Corpus::total() const {
  std::uint64_t t = 0;
  for (std::uint64_t c : counts) t += c;
  return t;
}

CorpusScore score(const CompiledGrammar& grammar, const Corpus& corpus,
                  const ScoreOptions& options) {
  CorpusScore out;
  const std::size_t d = corpus.distinct();
  out.results.resize(d);
  const ParseOptions popts{.tree = options.trees};
  if (options.parallel && d > 1) {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, d, 16),
                      [&](const tbb::blocked_range<std::size_t>& r) {
                        ParseWorkspace& ws = thread_workspace();
                        for (std::size_t i = r.begin(); i < r.end(); ++i)
                          out.results[i] = parse(grammar, corpus.sequences[i], ws, popts);
                      });
  } else {
    ParseWorkspace& ws = thread_workspace();
    for (std::size_t i = 0; i < d; ++i)
      out.results[i] = parse(grammar, corpus.sequences[i], ws, popts);
  }
  for (std::size_t i = 0; i < d; ++i) {
    if (!out.results[i].ok) {
      if (out.first_failure == kNone) out.first_failure = static_cast<std::uint32_t>(i);
      out.log_likelihood = -std::numeric_limits<double>::infinity();
      continue;
    }
    if (out.first_failure == kNone)
      out.log_likelihood += static_cast<double>(corpus.counts[i]) * out.results[i].log_prob;
  }
  return out;
}

}  // namespace mpg::grammar
