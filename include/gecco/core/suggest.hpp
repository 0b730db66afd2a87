#pragma once
// "Did you mean ...?" for a name the user typed that is not one of the known names (config keys,
// terrains, policies): a typo should cost one glance, not a trip through the docs.
#include <string>
#include <vector>

namespace gecco {

/// Edit distance (insertions, deletions, substitutions and swaps of two neighbouring characters,
/// each 1: the optimal string alignment distance), case-sensitive.
std::size_t editDistance(const std::string& a, const std::string& b);

/// The known name closest to `typed` when it is close enough to be a typo: at most 1 edit for
/// names up to 4 characters, else at most a third of the longer name's length; a name that starts
/// with `typed` (an abbreviation, at least 3 characters) also counts. Ties go to the first in
/// `known`. Empty when nothing is close.
std::string closestName(const std::string& typed, const std::vector<std::string>& known);

/// " (did you mean 'x'?)" for closestName(), or "" when there is none: ready to append to a message.
std::string didYouMean(const std::string& typed, const std::vector<std::string>& known);

}  // namespace gecco
