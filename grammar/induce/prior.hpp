// SPDX-License-Identifier: Apache-2.0
// Grammar priors p(G) of Sec. 7.1.2, 7.1.3 and 9 (grammar/, inducer): the Grammar Poisson prior
// of Eq. 13-15, its geometric-mean variant, and the baselines MDL, Poisson + MDL and Avg. Poisson.
// All return ln p(G) in nats over a grammar without duplicate productions and its ρ.
#pragma once

#include <array>
#include <optional>
#include <span>
#include <string_view>

#include "grammar/induce/induce_grammar.hpp"

namespace mpg::induce {

/// The priors. GrammarPoisson is the paper's (Eq. 13); GeometricPoisson replaces the
/// arithmetic mean of γ over the rules by the geometric mean.
enum class PriorKind : std::uint8_t {
  GrammarPoisson,
  GeometricPoisson,
  Mdl,
  PoissonMdl,
  AvgPoisson,
  Marginal,  ///< default: ρ integrated out (Dirichlet), η_R integrated out; docs/induction.md
  /// ρ integrated out and the structure coded symbol by symbol (Eq. D1): no η at all.
  Description,
};
inline constexpr std::size_t kPriorCount = 7;
/// "grammar-poisson", "geometric-poisson", "mdl", "poisson-mdl", "avg-poisson", "marginal",
/// "description".
std::string_view prior_name(PriorKind kind);
std::optional<PriorKind> parse_prior(std::string_view name);

/// Hyper-parameters of Eq. 13-15.
struct PriorParams {
  double eta_R = 5.0;   ///< η_R: expected number of rules |R|
  double eta_RA = 2.0;  ///< η_{R_A}: expected productions per rule |R_A|
  double eta_r = 3.0;   ///< η_r: expected symbols per production |r|
};

/// ln(e^a + e^b), computed without leaving log space (−∞ is the neutral element).
double log_add(double a, double b);

/// ln Pois(k; λ) = k ln λ − λ − ln k!, for real k ≥ 0 (Γ continuation).
double log_poisson(double k, double lambda);

/// ln p(G) under `kind`. `grammar` must have no duplicate productions; `log_probs` holds ln ρ
/// rule-major; `alphabet_size` is |A|.
/// `counts` holds the expected uses c_r of every production in the demonstrations (same order
/// as `log_probs`); only PriorKind::Marginal and Description read it (the Occam factor, Eq. M2).
double log_prior(PriorKind kind, const InductionGrammar& grammar, std::span<const double> log_probs,
                 std::size_t alphabet_size, const PriorParams& params,
                 std::span<const double> counts = {});

/// The Occam factor of ρ (Eq. M2): ln p(D|G_R) − ln p(D|G_R, ρ̂) with ρ_A ~ Dirichlet(α, …, α)
/// integrated out, in the Cheeseman–Stutz form Σ_A [ln Γ(|R_A|α) − ln Γ(|R_A|α + c_A) +
/// Σ_r (ln Γ(α + c_r) − ln Γ(α) − c_r ln ρ̂_r)], c_r the expected uses of r (exact when every
/// demonstration has one parse and ρ̂ = c_r / c_A). ≤ 0 at the EM fixpoint.
double log_occam(const InductionGrammar& grammar, std::span<const double> log_probs,
                 std::span<const double> counts, double alpha);

/// ln p(G) under every prior, indexed by PriorKind.
std::array<double, kPriorCount> log_priors(const InductionGrammar& grammar,
                                           std::span<const double> log_probs,
                                           std::size_t alphabet_size, const PriorParams& params,
                                           std::span<const double> counts = {});

}  // namespace mpg::induce
