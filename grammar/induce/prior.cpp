// SPDX-License-Identifier: Apache-2.0
// The grammar priors (grammar/): Eq. 13-15 as printed and the baselines of Sec. 9, each formula
// written out in docs/induction.md.
#include "grammar/induce/prior.hpp"

#include <algorithm>
#include <cmath>

namespace mpg::induce {

namespace {

// ln of the uniform Dirichlet density (concentration 1) over a k-dimensional ρ_A: ln (k − 1)!.
double log_dirichlet_uniform(std::size_t k) {
  return std::lgamma(static_cast<double>(k));
}

// MDL(r) = (1 + |r|) log2(|A| + |V|) bits (Sec. 7.1.2).
double mdl_bits(std::size_t length, std::size_t alphabet, std::size_t nonterminals) {
  return (1.0 + static_cast<double>(length)) *
         std::log2(static_cast<double>(alphabet + nonterminals));
}

}  // namespace

double log_add(double a, double b) {
  if (a == -INFINITY) return b;
  if (b == -INFINITY) return a;
  return std::max(a, b) + std::log1p(std::exp(-std::abs(a - b)));
}

std::string_view prior_name(PriorKind kind) {
  switch (kind) {
    case PriorKind::GrammarPoisson:
      return "grammar-poisson";
    case PriorKind::GeometricPoisson:
      return "geometric-poisson";
    case PriorKind::Mdl:
      return "mdl";
    case PriorKind::PoissonMdl:
      return "poisson-mdl";
    case PriorKind::AvgPoisson:
      return "avg-poisson";
    case PriorKind::Marginal:
      return "marginal";
    case PriorKind::Description:
      return "description";
  }
  return "?";
}

std::optional<PriorKind> parse_prior(std::string_view name) {
  for (std::size_t i = 0; i < kPriorCount; ++i) {
    const auto k = static_cast<PriorKind>(i);
    if (prior_name(k) == name) return k;
  }
  return std::nullopt;
}

double log_poisson(double k, double lambda) {
  return k * std::log(lambda) - lambda - std::lgamma(k + 1.0);
}

double log_occam(const InductionGrammar& grammar, std::span<const double> log_probs,
                 std::span<const double> counts, double alpha) {
  double out = 0.0;
  std::size_t flat = 0;
  for (const auto& rule : grammar.rules) {
    const double k = static_cast<double>(rule.size());
    double total = 0.0;
    for (std::size_t i = 0; i < rule.size(); ++i, ++flat) {
      const double c = flat < counts.size() ? counts[flat] : 0.0;
      total += c;
      out += std::lgamma(alpha + c) - std::lgamma(alpha);
      if (c > 0.0) out -= c * log_probs[flat];
    }
    out += std::lgamma(k * alpha) - std::lgamma(k * alpha + total);
  }
  return out;
}

double log_prior(PriorKind kind, const InductionGrammar& grammar, std::span<const double> log_probs,
                 std::size_t alphabet_size, const PriorParams& params,
                 std::span<const double> counts) {
  const std::size_t n_rules = grammar.rules.size();  // |R| = |V|, START included
  const double dn = static_cast<double>(n_rules);
  switch (kind) {
    case PriorKind::Marginal:
      return log_occam(grammar, log_probs, counts, 1.0) +
             log_prior(PriorKind::GeometricPoisson, grammar, log_probs, alphabet_size, params);
    case PriorKind::Description: {
      // Eq. D1: ln p(G_R) = −Σ_A Σ_{r∈R_A} (1 + |r|) ln(|A| + |V|): every production coded as its
      // symbols and an end marker, each uniformly over the |A| + |V| symbols (the MDL of
      // Sec. 7.1.2 in nats), with ρ integrated out as in Eq. M2. Coded after inlining every
      // name: a rule with one production, used once, not START (a name for a sub-sequence that
      // occurs once changes neither the language nor a parse's probability; inlining it saves
      // its reference and its end marker and one symbol of the alphabet).
      const std::vector<bool> is_name = name_rules(grammar);
      const auto names = static_cast<std::size_t>(std::count(is_name.begin(), is_name.end(), true));
      const double log_symbols = std::log(static_cast<double>(alphabet_size + n_rules - names));
      double log_p = log_occam(grammar, log_probs, counts, 1.0);
      double symbols = -2.0 * static_cast<double>(names);
      for (const auto& rule : grammar.rules)
        for (const Rhs& p : rule) symbols += 1.0 + static_cast<double>(p.size());
      return log_p - symbols * log_symbols;
    }
    case PriorKind::GrammarPoisson:
    case PriorKind::GeometricPoisson: {
      // γ(A) = Pois(|R_A|; η_RA) · Σ_r ρ_r Pois(|r|; η_r)   (Eq. 14, 15)
      double log_sum = -INFINITY, sum_log = 0.0;
      std::size_t flat = 0;
      for (const auto& rule : grammar.rules) {
        // ln Σ_r ρ_r Pois(|r|; η_r), summed in log space: Pois(220; 3) ≈ e^-800 underflows.
        double log_mix = -INFINITY;
        for (const Rhs& p : rule)
          log_mix = log_add(log_mix, log_probs[flat++] +
                                         log_poisson(static_cast<double>(p.size()), params.eta_r));
        const double log_gamma =
            log_poisson(static_cast<double>(rule.size()), params.eta_RA) + log_mix;
        sum_log += log_gamma;
        log_sum = log_add(log_sum, log_gamma);
      }
      const double log_pr = params.eta_R > 0 ? log_poisson(dn, params.eta_R) : -std::log(dn);
      if (kind == PriorKind::GrammarPoisson) return log_pr - std::log(dn) + log_sum;  // Eq. 13
      return log_pr + sum_log / dn;  // geometric mean of γ
    }
    case PriorKind::Mdl:
    case PriorKind::PoissonMdl:
    case PriorKind::AvgPoisson: {
      double log_p = 0.0, length_sum = 0.0;
      std::size_t productions = 0;
      for (const auto& rule : grammar.rules) {
        log_p += log_dirichlet_uniform(rule.size());  // Eq. 12 with Dir(1, …, 1)
        for (const Rhs& p : rule) {
          const double bits = mdl_bits(p.size(), alphabet_size, n_rules);
          if (kind == PriorKind::Mdl) log_p -= bits;  // exp(−MDL), MDL as energy
          if (kind == PriorKind::PoissonMdl)
            log_p += log_poisson(static_cast<double>(p.size()), params.eta_r) - bits;
          length_sum += static_cast<double>(p.size());
          ++productions;
        }
      }
      if (kind == PriorKind::AvgPoisson)
        log_p += log_poisson(length_sum / static_cast<double>(productions), params.eta_r);
      return log_p;
    }
  }
  return 0.0;
}

std::array<double, kPriorCount> log_priors(const InductionGrammar& grammar,
                                           std::span<const double> log_probs,
                                           std::size_t alphabet_size, const PriorParams& params,
                                           std::span<const double> counts) {
  std::array<double, kPriorCount> out{};
  for (std::size_t i = 0; i < kPriorCount; ++i)
    out[i] =
        log_prior(static_cast<PriorKind>(i), grammar, log_probs, alphabet_size, params, counts);
  return out;
}

}  // namespace mpg::induce
