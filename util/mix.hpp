// SPDX-License-Identifier: Apache-2.0
// The portable 64-bit mixer (util/): splitmix64's output function (Steele, Lea & Flood 2014).
// Used wherever a stage hashes structure or derives seeds, so results never depend on the
// standard library.
#pragma once

#include <cstdint>

namespace mpg {

/// splitmix64 applied to `x`: a bijective, well-spread hash of a 64-bit value.
constexpr std::uint64_t mix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

}  // namespace mpg
