// SPDX-License-Identifier: Apache-2.0
// Sampling from a PCFG with a portable RNG and a depth limit (grammar/). The derivation is
// expanded leftmost-first with an explicit stack, so deep grammars never exhaust the call stack.
#include "grammar/sampler.hpp"

#include <algorithm>
#include <string>

namespace mpg::grammar {

std::uint64_t splitmix64(std::uint64_t& state) {
  std::uint64_t z = (state += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

Rng::Rng(std::uint64_t seed) {
  for (std::uint64_t& s : s_) s = splitmix64(seed);
}

std::uint64_t Rng::next() {
  auto rotl = [](std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); };
  const std::uint64_t result = rotl(s_[1] * 5, 7) * 9;
  const std::uint64_t t = s_[1] << 17;
  s_[2] ^= s_[0];
  s_[3] ^= s_[1];
  s_[1] ^= s_[2];
  s_[0] ^= s_[3];
  s_[2] ^= t;
  s_[3] = rotl(s_[3], 45);
  return result;
}

Expected<Sequence> sample(const CompiledGrammar& grammar, Rng& rng, const SampleOptions& options) {
  Sequence out;
  struct Frame {
    std::uint32_t code, depth;
  };
  std::vector<Frame> stack{{grammar.start(), 0}};
  while (!stack.empty()) {
    const Frame f = stack.back();
    stack.pop_back();
    if (!grammar.is_nonterminal(f.code)) {
      if (out.size() >= options.max_length)
        return Error{"sampling produced more than " + std::to_string(options.max_length) +
                     " terminals: the grammar's derivations may not end with probability 1"};
      out.push_back(grammar.symbol_of(f.code));
      continue;
    }
    if (f.depth >= options.max_depth)
      return Error{"sampling exceeded the depth limit of " + std::to_string(options.max_depth) +
                   " nested non-terminals (at '" +
                   grammar.symbols().name(grammar.symbol_of(f.code)) +
                   "'): the grammar's derivations may not end with probability 1"};
    const auto prods = grammar.productions_of(f.code);
    if (prods.empty())
      return Error{"non-terminal '" + grammar.symbols().name(grammar.symbol_of(f.code)) +
                   "' has no production with probability > 0"};
    double total = 0.0;
    for (std::uint32_t p : prods) total += grammar.prob(p);
    const double u = rng.uniform() * total;
    std::uint32_t chosen = prods.back();  // rounding: u may reach the total
    double acc = 0.0;
    for (std::uint32_t p : prods) {
      acc += grammar.prob(p);
      if (u < acc) {
        chosen = p;
        break;
      }
    }
    const auto rhs = grammar.rhs(chosen);
    for (std::size_t k = rhs.size(); k-- > 0;) stack.push_back({rhs[k], f.depth + 1});
  }
  return out;
}

Expected<std::vector<Sequence>> sample(const CompiledGrammar& grammar, std::size_t n,
                                       std::uint64_t seed, const SampleOptions& options) {
  Rng rng(seed);
  std::vector<Sequence> out;
  out.reserve(std::min<std::size_t>(n, 4096));  // n may exceed what memory holds
  for (std::size_t i = 0; i < n; ++i) {
    auto s = sample(grammar, rng, options);
    if (!s) return Error{"sample " + std::to_string(i + 1) + ": " + s.error()};
    out.push_back(std::move(*s));
  }
  return out;
}

}  // namespace mpg::grammar
