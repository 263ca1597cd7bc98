// SPDX-License-Identifier: Apache-2.0
// Unit tests of corpus scoring (grammar/corpus.hpp): deduplication, and parallel results that are
// bit-identical to a single-thread run for scoring and for EM.
#include <tbb/global_control.h>
#include <tbb/task_arena.h>

#include <bit>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <map>

#include "grammar/inside_outside.hpp"
#include "grammar/sampler.hpp"
#include "grammar_builder.hpp"

using namespace mpg;
using namespace mpg::grammar;

namespace {

constexpr const char* kAssembly =
    "START -> TURNS : 1.0\n"
    "TURNS -> TURN TURNS : 0.8 | TURN : 0.2\n"
    "TURN -> BOARD : 0.6 | SCREW : 0.4\n"
    "BOARD -> take_board close_board give_board open_board home : 1.0\n"
    "SCREW -> take_screw close_screw give_screw open_screw home : 1.0\n";

bool same_bits(double a, double b) {
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}

}  // namespace

TEST_CASE("corpus deduplication keeps first-appearance order", "[corpus]") {
  const std::vector<Sequence> demos = {{1, 2}, {3}, {1, 2}, {1}, {3}, {1, 2}};
  const Corpus c = Corpus::from(demos);
  CHECK(c.sequences == std::vector<Sequence>{{1, 2}, {3}, {1}});
  CHECK(c.counts == std::vector<std::uint64_t>{3, 2, 1});
  Corpus d;
  for (const Sequence& s : demos) d.add(s);
  CHECK(d.sequences == c.sequences);
  CHECK(d.counts == c.counts);
}

TEST_CASE("corpus deduplication by hashing agrees with a sorted map, slots included", "[corpus]") {
  // Many short sequences over 3 symbols, so that repeats and hash-table probes are common.
  std::vector<Sequence> demos;
  std::uint64_t x = 12345;
  for (int i = 0; i < 5000; ++i) {
    Sequence s;
    x = x * 6364136223846793005ULL + 1442695040888963407ULL;
    for (std::uint64_t len = 1 + (x >> 60) % 6, y = x; len > 0; --len, y /= 3)
      s.push_back(static_cast<ir::SymbolId>(y % 3));
    demos.push_back(std::move(s));
  }
  std::map<Sequence, std::uint32_t> first;  // the second method: a sorted map
  std::vector<Sequence> order;
  std::vector<std::uint32_t> expected_slots;
  for (const Sequence& s : demos) {
    auto [it, added] = first.emplace(s, static_cast<std::uint32_t>(order.size()));
    if (added) order.push_back(s);
    expected_slots.push_back(it->second);
  }
  const Corpus copied = Corpus::from(demos);
  CHECK(copied.sequences == order);
  std::vector<std::uint32_t> slots;
  std::vector<Sequence> taken = demos;
  const Corpus moved = Corpus::from(std::move(taken), slots);
  CHECK(moved.sequences == order);
  CHECK(moved.counts == copied.counts);
  CHECK(slots == expected_slots);
  CHECK(moved.total() == demos.size());
  for (std::size_t i = 0; i < demos.size(); ++i) CHECK(moved.sequences[slots[i]] == demos[i]);
}

TEST_CASE("parallel scoring and EM are bit-identical to serial", "[corpus][parallel]") {
  auto b = test::build(kAssembly);
  auto g = CompiledGrammar::compile(b.symbols, b.grammar);
  REQUIRE(g);
  auto samples = sample(*g, 3000, 2024);
  REQUIRE(samples);
  // Some sequences outside the language, too.
  samples->push_back(test::seq(b.symbols, "take_board close_board home"));
  const Corpus corpus = Corpus::from(*samples);
  REQUIRE(corpus.distinct() > 100);

  const CorpusScore serial = score(*g, corpus, {.parallel = false});
  CHECK(serial.first_failure == corpus.distinct() - 1);
  for (int threads : {1, 2}) {
    tbb::task_arena arena(threads);
    CorpusScore par;
    arena.execute([&] { par = score(*g, corpus, {.parallel = true}); });
    REQUIRE(par.results.size() == serial.results.size());
    for (std::size_t i = 0; i < par.results.size(); ++i) {
      CHECK(par.results[i].ok == serial.results[i].ok);
      CHECK(same_bits(par.results[i].log_prob, serial.results[i].log_prob));
    }
    CHECK(par.first_failure == serial.first_failure);
  }

  // EM on the sequences in the language, starting away from the truth.
  Corpus ok_corpus;
  ok_corpus.sequences.assign(corpus.sequences.begin(), corpus.sequences.end() - 1);
  ok_corpus.counts.assign(corpus.counts.begin(), corpus.counts.end() - 1);
  auto start = test::build(kAssembly);
  for (ir::Rule& r : start.grammar.rules)
    for (ir::Production& p : r.productions) p.log_prob = -std::log(double(r.productions.size()));
  auto g1 = CompiledGrammar::compile(start.symbols, start.grammar);
  auto g2 = CompiledGrammar::compile(start.symbols, start.grammar);
  REQUIRE(g1);
  REQUIRE(g2);
  auto serial_em = reestimate(*g1, ok_corpus, {.parallel = false});
  tbb::task_arena arena(2);
  Expected<EmResult> par_em = Error{"not run"};
  arena.execute([&] { par_em = reestimate(*g2, ok_corpus, {.parallel = true}); });
  REQUIRE(serial_em);
  REQUIRE(par_em);
  CHECK(serial_em->iterations == par_em->iterations);
  CHECK(same_bits(serial_em->log_likelihood, par_em->log_likelihood));
  for (std::size_t p = 0; p < serial_em->log_probs.size(); ++p)
    CHECK(same_bits(serial_em->log_probs[p], par_em->log_probs[p]));
  // The estimate is the relative frequency of turns in the sample (unambiguous grammar).
  double turns = 0, boards = 0;
  for (std::size_t i = 0; i < ok_corpus.distinct(); ++i) {
    const auto n = static_cast<double>(ok_corpus.counts[i]);
    turns += n * static_cast<double>(ok_corpus.sequences[i].size()) / 5;
    for (ir::SymbolId s : ok_corpus.sequences[i])
      if (start.symbols.name(s) == "take_board") boards += n;
  }
  CHECK(std::exp(serial_em->log_probs[3]) == Approx(boards / turns).epsilon(1e-9));
}
