// command_line/closest_name.cpp — edit distance (optimal string alignment) for "did you mean".
#include "command_line/closest_name.h"

#include <algorithm>
#include <cctype>

namespace tileshade::command_line {
namespace {

char lower(char c) { return char(std::tolower(static_cast<unsigned char>(c))); }

/// Optimal string alignment distance, case-insensitive: each character inserted, deleted or
/// substituted, or two neighbours swapped, costs 1.
size_t editDistance(std::string_view a, std::string_view b) {
  std::vector<std::vector<size_t>> d(a.size() + 1, std::vector<size_t>(b.size() + 1));
  for (size_t i = 0; i <= a.size(); ++i) d[i][0] = i;
  for (size_t j = 0; j <= b.size(); ++j) d[0][j] = j;
  for (size_t i = 1; i <= a.size(); ++i)
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t cost = lower(a[i - 1]) == lower(b[j - 1]) ? 0 : 1;
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
      if (i > 1 && j > 1 && lower(a[i - 1]) == lower(b[j - 2]) && lower(a[i - 2]) == lower(b[j - 1]))
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
    }
  return d[a.size()][b.size()];
}

}  // namespace

std::string closestName(std::string_view word, const std::vector<std::string>& candidates) {
  if (word.empty() || word.size() > 64) return "";
  const size_t limit = word.size() <= 4 ? 1 : word.size() <= 8 ? 2 : 3;
  std::string best;
  size_t best_d = limit + 1;
  for (const std::string& c : candidates) {
    if (c == word) return "";
    const size_t len_gap = c.size() > word.size() ? c.size() - word.size() : word.size() - c.size();
    if (len_gap > limit) continue;
    const size_t dist = editDistance(word, c);
    if (dist < best_d) best_d = dist, best = c;
  }
  return best;
}

std::string didYouMean(std::string_view word, const std::vector<std::string>& candidates, std::string_view prefix,
                       std::string_view suffix) {
  const std::string c = closestName(word, candidates);
  return c.empty() ? "" : " (did you mean " + std::string(prefix) + c + std::string(suffix) + "?)";
}

}  // namespace tileshade::command_line
