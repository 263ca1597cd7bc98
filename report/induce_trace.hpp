// SPDX-License-Identifier: Apache-2.0
// The inducer's trace for people (report/): the trace of every chain as CSV or JSON (the
// posterior plots of Fig. 8 and 11 are in report/figures.hpp). The report layer sits above the
// libraries and is used by the driver; grammar/ and runtime/ never include it.
#pragma once

#include <string>

#include "grammar/induce/induce.hpp"

namespace mpg::report {

/// The trace of every chain as CSV: chain, iteration, operator, valid, accepted, temperature,
/// log-likelihood, the log-prior under each prior, log-posterior (search prior), current.
std::string trace_csv(const induce::InduceResult& result, induce::PriorKind prior);
/// The same rows as one JSON array of objects.
std::string trace_json(const induce::InduceResult& result, induce::PriorKind prior);

}  // namespace mpg::report
