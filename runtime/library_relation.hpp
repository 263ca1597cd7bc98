// SPDX-License-Identifier: Apache-2.0
// The ProMP library as the inducer's connectivity relation (runtime/, Sec. 6 and 7.2.2): the
// adapter between runtime/promp (categories, overlaps) and grammar/induce (which knows no ProMPs).
// Used by `mpgc induce`, and reachable from any other front end; with the check that the
// demonstrations name the library's primitives.
#pragma once

#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "grammar/induce/connectivity_relation.hpp"
#include "ir/demos.hpp"
#include "ir/diagnostics.hpp"
#include "ir/source.hpp"
#include "runtime/promp/library.hpp"

namespace mpg::runtime {

/// The relation over an inducer alphabet, and the terminals the library does not have.
struct LibraryRelation {
  induce::ConnectivityRelation relation;
  /// Alphabet terminals with no primitive in the library: in no category, so not subject to
  /// connectivity (the caller warns about them).
  std::vector<std::string> unmatched;
};

/// The library's connectivity (Eq. 7-8 categories, Con→ by the overlap threshold ε derived from
/// the demonstrated pairs of `sequences`) over `alphabet`: terminal t of the alphabet is
/// connectible to u when their primitives are. `sequences` are over alphabet indices; terminals
/// missing from the library are dropped from them before the threshold is derived.
Expected<LibraryRelation> library_relation(const promp::Library& library,
                                           const std::vector<std::string>& alphabet,
                                           std::span<const ir::Sequence> sequences);

/// Checks that every word of `demos` (read into `symbols` from `sources`) names a primitive of
/// `library` (file `library_name`): an error at the first occurrence of each other word, with a
/// did-you-mean among the primitives and the count of its occurrences; the first error carries
/// a note on how to keep such words. `mpgc induce` and the Python module's induce call it
/// before any search unless told to allow unknown words. True when every word is a primitive.
bool check_demonstration_words(const promp::Library& library, std::string_view library_name,
                               const SourceManager& sources, const ir::Demonstrations& demos,
                               const ir::SymbolTable& symbols, Diagnostics& diagnostics);

}  // namespace mpg::runtime
