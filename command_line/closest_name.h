// command_line/closest_name.h — "did you mean": the known name nearest a misspelt one.
#pragma once
#include <string>
#include <string_view>
#include <vector>

namespace tileshade::command_line {

/// The candidate nearest `word` by edit distance (insertions, deletions, substitutions and
/// swaps of two neighbours, case ignored) if it is near enough to be a typo of it: at most 1 edit
/// for words up to 4 characters, 2 up to 8, 3 beyond; the first such candidate on a tie; "" if
/// none is, or if `word` is itself a candidate.
std::string closestName(std::string_view word, const std::vector<std::string>& candidates);

/// " (did you mean 'X'?)" with X = closestName(word, candidates) between `prefix` and `suffix`
/// ("--" and "" for an option), or "" when there is none.
std::string didYouMean(std::string_view word, const std::vector<std::string>& candidates,
                       std::string_view prefix = "'", std::string_view suffix = "'");

}  // namespace tileshade::command_line
