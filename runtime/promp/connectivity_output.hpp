// SPDX-License-Identifier: Apache-2.0
// The connectivity relation (Sec. 6) for people and programs: the table `mpgc promp connect`
// prints (overlaps, ε, categories and Con sets) and its JSON document (docs/promp-library.md).
#pragma once

#include <string>
#include <string_view>

#include "runtime/promp/connectivity.hpp"

namespace mpg::promp {

/// The overlap table (row → column; '-' no shared category, '*' connectible), ε and how it
/// was found, and each primitive's categories and Con sets; lines end in '\n'.
std::string format_connectivity(const Connectivity& relation);

/// The relation as one JSON object (indent 2, then '\n'): library (`library_path`), alpha,
/// n_std, epsilon, primitives, category_names, min_pair, overlap (null where no category is
/// shared), categories, con_forward and con_backward by primitive name.
std::string connectivity_json(const Connectivity& relation, std::string_view library_path);

}  // namespace mpg::promp
