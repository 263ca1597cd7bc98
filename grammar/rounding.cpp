// SPDX-License-Identifier: Apache-2.0
// A fit rounded as written and scored again (grammar/rounding.hpp).
#include "grammar/rounding.hpp"

#include "ir/printer_sugar.hpp"

namespace mpg::grammar {

Expected<RoundedFit> round_fit(CompiledGrammar& compiled, const Corpus& corpus,
                               ir::Program& program, int digits) {
  ir::round_probabilities(program, digits);
  RoundedFit out;
  out.log_probs.resize(compiled.production_count());
  for (std::uint32_t p = 0; p < compiled.production_count(); ++p) {
    const ProductionRef r = compiled.ref(p);
    out.log_probs[p] = program.grammar.rules[r.rule].productions[r.alternative].log_prob;
  }
  if (auto set = compiled.set_log_probs(out.log_probs); !set) return make_error(set.error());
  out.log_likelihood = score(compiled, corpus).log_likelihood;
  return out;
}

}  // namespace mpg::grammar
