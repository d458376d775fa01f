// The nearest valid word to a misspelt one, for the usage errors of both tools: an unknown
// subcommand, option, study name or spec key is named with the word meant ("duraton: unknown
// key; did you mean duration?"). Nearest by edit distance (insertions, deletions,
// substitutions and swaps of neighbours), and only within about a third of the word's length,
// so that a word far from all of them gets no guess.
#pragma once

#include <algorithm>
#include <string>
#include <string_view>
#include <vector>

namespace wetcontract {

// Optimal string alignment distance: Levenshtein plus the transposition of two neighbours.
inline std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::vector<std::size_t>> d(a.size() + 1, std::vector<std::size_t>(b.size() + 1));
  for (std::size_t i = 0; i <= a.size(); ++i) d[i][0] = i;
  for (std::size_t j = 0; j <= b.size(); ++j) d[0][j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
    }
  }
  return d[a.size()][b.size()];
}

// The candidate nearest `word`, or "" when none is near enough to be what was meant.
inline std::string nearest_word(std::string_view word, const std::vector<std::string>& candidates) {
  std::string best;
  std::size_t best_distance = std::max<std::size_t>(1, (word.size() + 2) / 3) + 1;
  for (const std::string& c : candidates) {
    const std::size_t dist = edit_distance(word, c);
    if (dist < best_distance) {
      best_distance = dist;
      best = c;
    }
  }
  return best;
}

// "; did you mean X?" or "".
inline std::string did_you_mean(std::string_view word, const std::vector<std::string>& candidates) {
  const std::string n = nearest_word(word, candidates);
  return n.empty() ? "" : "; did you mean " + n + "?";
}

}  // namespace wetcontract
