#pragma once

// "Did you mean ...?" for misspelt keys, type names and references. Internal to the engine.

#include <string>
#include <string_view>
#include <vector>

namespace engine {

// Optimal-string-alignment distance: insertions, deletions, substitutions and swaps of
// neighbouring characters each cost 1.
std::size_t editDistance(std::string_view a, std::string_view b);

// The candidate closest to `wrong` if it is within edit distance 2 (and the distance is less
// than the length of the shorter word, so "x" does not suggest "y"); empty otherwise.
std::string closestMatch(std::string_view wrong, const std::vector<std::string>& candidates);

// " (did you mean 'radius'?)" or "" when nothing is close.
std::string didYouMean(std::string_view wrong, const std::vector<std::string>& candidates);

// "a, b, c", or `none` when the list is empty.
std::string joinNames(const std::vector<std::string>& names, std::string_view none = "none");

}  // namespace engine
