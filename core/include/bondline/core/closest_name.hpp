#pragma once
// "Did you mean ...?" for unknown keys and fields: the known name nearest to a
// misspelt one, for the YAML loaders and the API's request bodies alike.
#include <cstddef>
#include <string>
#include <string_view>

namespace bondline {

// Levenshtein distance: single-character insertions, deletions and substitutions.
std::size_t editDistance(std::string_view a, std::string_view b);

// The candidate nearest to `name` within `max_distance` edits (the first of
// equally near ones), or "" when none is that near.
template <typename Names>
std::string closestName(std::string_view name, const Names& candidates, std::size_t max_distance = 2) {
  std::string best;
  std::size_t best_distance = max_distance + 1;
  for (const auto& candidate : candidates) {
    const std::size_t distance = editDistance(name, candidate);
    if (distance < best_distance) {
      best_distance = distance;
      best = candidate;
    }
  }
  return best;
}

}  // namespace bondline
