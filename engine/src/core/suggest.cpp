#include "core/suggest.h"

#include <algorithm>
#include <numeric>

namespace engine {

std::size_t editDistance(std::string_view a, std::string_view b) {
    const std::size_t n = a.size(), m = b.size();
    // Three rows suffice for the swap rule, which looks two characters back.
    std::vector<std::size_t> prev2(m + 1), prev(m + 1), row(m + 1);
    std::iota(prev.begin(), prev.end(), std::size_t{0});
    for (std::size_t i = 1; i <= n; ++i) {
        row[0] = i;
        for (std::size_t j = 1; j <= m; ++j) {
            const std::size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
            row[j] = std::min({prev[j] + 1, row[j - 1] + 1, prev[j - 1] + cost});
            if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
                row[j] = std::min(row[j], prev2[j - 2] + 1);
        }
        std::swap(prev2, prev);
        std::swap(prev, row);
    }
    return prev[m];
}

std::string closestMatch(std::string_view wrong, const std::vector<std::string>& candidates) {
    std::string best;
    std::size_t bestDistance = 3;
    for (const std::string& candidate : candidates) {
        const std::size_t d = editDistance(wrong, candidate);
        if (d < bestDistance && d < std::min(wrong.size(), candidate.size())) {
            best = candidate;
            bestDistance = d;
        }
    }
    return best;
}

std::string didYouMean(std::string_view wrong, const std::vector<std::string>& candidates) {
    std::string match = closestMatch(wrong, candidates);
    return match.empty() ? std::string() : " (did you mean '" + match + "'?)";
}

std::string joinNames(const std::vector<std::string>& names, std::string_view none) {
    if (names.empty()) return std::string(none);
    std::string text;
    for (const std::string& name : names) text += (text.empty() ? "" : ", ") + name;
    return text;
}

}  // namespace engine
