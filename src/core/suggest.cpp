#include "gecco/core/suggest.hpp"

#include <algorithm>
#include <limits>

namespace gecco {

std::size_t editDistance(const std::string& a, const std::string& b) {
  // The optimal-string-alignment table, three rows at a time: a swap of two neighbours ("rnu" for
  // "run") is the commonest typo and counts as one edit, not two.
  std::vector<std::size_t> before(b.size() + 1), prev(b.size() + 1), row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      row[j] = std::min({prev[j] + 1, row[j - 1] + 1, prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) row[j] = std::min(row[j], before[j - 2] + 1);
    }
    std::swap(before, prev);
    std::swap(prev, row);
  }
  return prev[b.size()];
}

std::string closestName(const std::string& typed, const std::vector<std::string>& known) {
  if (typed.empty()) return {};
  std::string best;
  std::size_t best_d = std::numeric_limits<std::size_t>::max();
  for (const std::string& k : known) {
    if (k == typed) continue;
    const std::size_t longer = std::max(k.size(), typed.size());
    const std::size_t limit = longer <= 4 ? 1 : longer / 3;
    std::size_t d = editDistance(typed, k);
    // An abbreviation ("stairs" for "stairs_up") is as good as the closest typo.
    if (typed.size() >= 3 && k.compare(0, typed.size(), typed) == 0) d = std::min(d, limit);
    if (d <= limit && d < best_d) {
      best = k;
      best_d = d;
    }
  }
  return best;
}

std::string didYouMean(const std::string& typed, const std::vector<std::string>& known) {
  const std::string c = closestName(typed, known);
  return c.empty() ? std::string() : " (did you mean '" + c + "'?)";
}

}  // namespace gecco
