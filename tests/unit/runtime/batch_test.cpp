// SPDX-License-Identifier: Apache-2.0
// Unit tests of the batch runner of `mpgc run -n` and Program.run_many: results are delivered
// in the order of their index on any thread count, and at most kBatchSlots are held at once.
#include <atomic>
#include <catch2/catch.hpp>
#include <chrono>
#include <thread>
#include <vector>

#include "runtime/batch.hpp"

using namespace mpg;

namespace {

// Evaluates k ↦ k² with uneven work, so that later runs often end first, and records the
// deliveries and the most results in flight.
struct Recorder {
  std::atomic<int> in_flight{0};
  std::atomic<int> most{0};
  std::vector<std::size_t> delivered;

  bool run(std::size_t count, int threads) {
    std::string error;
    return runtime::run_batch<std::size_t>(
        count, 64, threads,
        [&](std::size_t k) {
          const int now = ++in_flight;
          int seen = most.load();
          while (now > seen && !most.compare_exchange_weak(seen, now)) {
          }
          std::this_thread::sleep_for(std::chrono::microseconds((k * 7919) % 300));
          return k * k;
        },
        [&](std::size_t square) {
          --in_flight;
          delivered.push_back(square);
        },
        error);
  }
};

}  // namespace

TEST_CASE("a batch delivers in index order on any thread count, holding at most its slots") {
  for (int threads : {1, 2, 4}) {
    Recorder r;
    REQUIRE(r.run(200, threads));
    REQUIRE(r.delivered.size() == 200);
    for (std::size_t k = 0; k < 200; ++k) CHECK(r.delivered[k] == k * k);
    CHECK(r.most.load() <= static_cast<int>(runtime::kBatchSlots));
    CHECK(r.in_flight.load() == 0);
  }
}

TEST_CASE("an empty batch evaluates nothing") {
  Recorder r;
  REQUIRE(r.run(0, 2));
  CHECK(r.delivered.empty());
  CHECK(r.most.load() == 0);
}
