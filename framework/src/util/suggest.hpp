// "Did you mean": the closest names to a misspelt one.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace softservo::host {

// Edit distance (insertions, deletions, substitutions, adjacent swaps).
std::size_t edit_distance(std::string_view a, std::string_view b);

// The candidates close enough to `word` to be a likely misspelling, best
// first (at most `max`).
std::vector<std::string> closest(std::string_view word, const std::vector<std::string>& candidates,
                                 std::size_t max = 3);

// "; did you mean 'gain'?" / "; did you mean one of: 'a', 'b'?" / "".
std::string did_you_mean(std::string_view word, const std::vector<std::string>& candidates);

// The noun with its indefinite article: "a feature", "an estimator", "an observer".
std::string with_article(std::string_view noun);

}  // namespace softservo::host
