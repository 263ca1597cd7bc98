// SPDX-License-Identifier: Apache-2.0
// The inducer's trace as CSV or JSON (report/): what `mpgc induce --trace` writes (the plots of
// `--plot` are report/figures.hpp's). Above the inducer, so grammar/induce/ stays free of file
// formats for people.
#include "report/induce_trace.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace mpg::report {

using induce::ChainResult;
using induce::InduceResult;
using induce::kPriorCount;
using induce::op_name;
using induce::prior_name;
using induce::PriorKind;
using induce::TraceRow;

namespace {

// A number with enough digits for a trace, "nan" for NaN.
std::string num(double x) {
  if (std::isnan(x)) return "nan";
  if (std::isinf(x)) return x < 0 ? "-inf" : "inf";
  std::ostringstream o;
  o.precision(10);
  o << x;
  return o.str();
}

std::string json_num(double x) {
  return std::isfinite(x) ? num(x) : "null";
}

// The operator column: "initial" for row 0, "-" for the rows after the MCMC (TracePhase).
std::string_view operator_name(const TraceRow& r) {
  if (r.phase != induce::TracePhase::Mcmc) return "-";
  return r.iteration == 0 ? "initial" : op_name(r.op);
}

}  // namespace

std::string trace_csv(const InduceResult& result, PriorKind prior) {
  std::ostringstream o;
  o << "chain,iteration,operator,valid,accepted,temperature,log_likelihood";
  for (std::size_t i = 0; i < kPriorCount; ++i)
    o << ",log_prior_" << prior_name(static_cast<PriorKind>(i));
  o << ",log_posterior,current_log_posterior,phase\n";
  for (const ChainResult& c : result.chains)
    for (const TraceRow& r : c.trace) {
      o << r.chain << ',' << r.iteration << ',' << operator_name(r) << ',' << int(r.valid) << ','
        << int(r.accepted) << ',' << num(r.temperature) << ',' << num(r.log_likelihood);
      for (double p : r.log_priors) o << ',' << num(p);
      o << ',' << num(r.log_posterior) << ',' << num(r.current_log_posterior) << ','
        << induce::phase_name(r.phase) << '\n';
    }
  (void)prior;
  return o.str();
}

std::string trace_json(const InduceResult& result, PriorKind prior) {
  std::ostringstream o;
  o << "[";
  bool first = true;
  for (const ChainResult& c : result.chains)
    for (const TraceRow& r : c.trace) {
      o << (first ? "\n" : ",\n") << "  {\"chain\": " << r.chain
        << ", \"iteration\": " << r.iteration << ", \"operator\": \"" << operator_name(r)
        << "\", \"valid\": " << (r.valid ? "true" : "false")
        << ", \"accepted\": " << (r.accepted ? "true" : "false")
        << ", \"temperature\": " << json_num(r.temperature)
        << ", \"log_likelihood\": " << json_num(r.log_likelihood) << ", \"log_prior\": {";
      for (std::size_t i = 0; i < kPriorCount; ++i)
        o << (i ? ", " : "") << '"' << prior_name(static_cast<PriorKind>(i))
          << "\": " << json_num(r.log_priors[i]);
      o << "}, \"log_posterior\": " << json_num(r.log_posterior)
        << ", \"current_log_posterior\": " << json_num(r.current_log_posterior) << ", \"phase\": \""
        << induce::phase_name(r.phase) << "\"}";
      first = false;
    }
  o << "\n]\n";
  (void)prior;
  return o.str();
}

}  // namespace mpg::report
