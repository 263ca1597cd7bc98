// SVG figures of the example libraries (tools/gen_promp_data/, written to docs/figures/): the
// transition-overlap matrix (paper Fig. 6) and psi_vel per DOF (Fig. 5b). Hand-written SVG.
#pragma once

#include <string>

#include "runtime/promp/connectivity.hpp"
#include "runtime/promp/library.hpp"

namespace mpg::gen {

/// The overlap matrix of the primitives of category `category` (rows: from, columns: to), with
/// cells at or above epsilon outlined.
std::string overlap_svg(const promp::ConnectivityRelation& rel, int category,
                        const std::string& title);

/// psi_vel per DOF for every primitive, one bar group per DOF, coloured by assigned category,
/// with each category's DOFs shaded and its threshold drawn.
std::string psi_vel_svg(const promp::Library& lib, const promp::ConnectivityRelation& rel,
                        const std::string& title);

}  // namespace mpg::gen
