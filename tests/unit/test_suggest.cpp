#include "util/suggest.hpp"

#include <doctest/doctest.h>

using namespace softservo::host;

TEST_CASE("edit distance counts insertions, deletions, substitutions and swaps") {
  CHECK(edit_distance("gain", "gain") == 0);
  CHECK(edit_distance("gian", "gain") == 1);  // adjacent swap
  CHECK(edit_distance("gan", "gain") == 1);
  CHECK(edit_distance("damping", "dumping") == 1);
  CHECK(edit_distance("", "abc") == 3);
}

TEST_CASE("did_you_mean proposes the closest names only") {
  const std::vector<std::string> names{"gain", "initial", "min_step", "filter_cutoff"};
  CHECK(did_you_mean("gian", names) == "; did you mean 'gain'?");
  CHECK(did_you_mean("filter_cuttoff", names) == "; did you mean 'filter_cutoff'?");
  CHECK(did_you_mean("completely_unrelated", names).empty());
}
