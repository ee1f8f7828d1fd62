// Issue 4 hard case: 100 000 bubbles started in one grid cell (every bubble is every
// other's neighbour: 1e10 pairs without the cap). Slow (tens of seconds on 2 cores).
// Same checks as the fast 2000-bubble variant in test_bubble_hard_cases.cpp, whose
// helper this file shares by inclusion.
#define BUBBLES_HARD_CASES_NO_FAST_TESTS
#include "test_bubble_hard_cases.cpp"

namespace bubbles {
namespace {

TEST(BubbleHardCasesSlow, HundredThousandBubblesInOneCellStayFiniteWithBoundedEnergy) {
  const BubbleSystem b = crowd_in_one_cell(100000, 3, all_terms_on());
  EXPECT_GT(b.neighbor_capped_total(), 0u);
}

}  // namespace
}  // namespace bubbles
