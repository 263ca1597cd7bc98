// SPDX-License-Identifier: Apache-2.0
// Unit tests of the bounded posterior cache (grammar/induce/induce.cpp, InduceOptions::
// cache_bytes): the cache memoises a pure function, so a chain whose cache keeps nothing but the
// newest entry, one with the default budget and one with an unbounded cache walk the same
// states with bit-identical scores.
#include <bit>
#include <catch2/catch.hpp>
#include <cstdint>
#include <limits>

#include "induce_test_util.hpp"

using namespace mpg;
using namespace mpg::grammar;
using namespace mpg::induce;

namespace {

bool same_bits(double a, double b) {
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}

ChainResult chain_with_cache(std::size_t bytes) {
  const auto problem = induce_test::problem(
      {"pick_far", "pick_near", "close", "place_right", "place_left", "open", "home"},
      "pick_far close place_right open home x5 ; pick_near close place_right open home x3 ;"
      "pick_far close place_left open home x4 ; pick_near close place_left open home x3 ;"
      "pick_far close place_left open home pick_near close place_right open home x2");
  InduceOptions o;
  o.iterations = 300;
  o.seed = 7;
  o.cache_bytes = bytes;
  return run_chain(problem, o, 1);
}

}  // namespace

TEST_CASE("eviction from the posterior cache never changes the chain", "[mcmc][cache]") {
  const ChainResult tiny = chain_with_cache(0);
  const ChainResult standard = chain_with_cache(InduceOptions{}.cache_bytes);
  const ChainResult unbounded = chain_with_cache(std::numeric_limits<std::size_t>::max());
  for (const ChainResult* r : {&standard, &unbounded}) {
    REQUIRE(r->trace.size() == tiny.trace.size());
    CHECK(r->accepted == tiny.accepted);
    CHECK(r->best.hash == tiny.best.hash);
    CHECK(same_bits(r->best_score.log_likelihood, tiny.best_score.log_likelihood));
    CHECK(same_bits(r->chain_log_posterior, tiny.chain_log_posterior));
    std::size_t differing = 0;
    for (std::size_t i = 0; i < tiny.trace.size(); ++i) {
      const TraceRow &a = r->trace[i], &b = tiny.trace[i];
      const bool same = a.current_hash == b.current_hash && a.accepted == b.accepted &&
                        a.op == b.op &&
                        same_bits(a.current_log_posterior, b.current_log_posterior) &&
                        (std::isnan(a.log_posterior) ? std::isnan(b.log_posterior)
                                                     : same_bits(a.log_posterior, b.log_posterior));
      differing += same ? 0 : 1;
    }
    CHECK(differing == 0);
  }
  // The chain moved, so the comparison compared something.
  CHECK(tiny.accepted > 5);
}
