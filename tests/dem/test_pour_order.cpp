// The order a pour takes its clumps in (dem/src/experiments/lab.h: pour_order): shuffled decks,
// so that a reduced sample carries the library's proportions.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>

#include "experiments/lab.h"

TEST(PourOrder, EveryDeckHoldsEachTemplateOnceSoAnySampleCarriesTheLibrarysProportions) {
  const std::vector<int> templates = {3, 4, 7, 9, 10, 15, 20};  // library indices, n = 7
  const int n = static_cast<int>(templates.size());
  for (uint64_t seed = 1; seed <= 20; ++seed) {
    const std::vector<int> order = dem::lab::pour_order(templates, 52, seed);
    ASSERT_EQ(order.size(), 52u);
    // Each full deck is a permutation of the templates.
    for (int d = 0; d + n <= 52; d += n) {
      std::vector<int> deck(order.begin() + d, order.begin() + d + n);
      std::sort(deck.begin(), deck.end());
      EXPECT_EQ(deck, templates) << "seed " << seed << ", deck at " << d;
    }
    // Any run of w clumps holds each template at most ceil(w / n) + 1 times (it spans at most
    // that many decks), and the whole order 52 / 7 rounded down or up times.
    for (int w : {10, 25, 40}) {
      for (int start = 0; start + w <= 52; ++start) {
        std::map<int, int> count;
        for (int i = start; i < start + w; ++i) ++count[order[i]];
        for (const auto& [t, c] : count) EXPECT_LE(c, (w + n - 1) / n + 1) << t;
      }
    }
    std::map<int, int> all;
    for (int t : order) ++all[t];
    for (int t : templates) {
      EXPECT_GE(all[t], 52 / n);
      EXPECT_LE(all[t], 52 / n + 1);
    }
  }
}

TEST(PourOrder, TheOrderIsTheSeedsAlone) {
  const std::vector<int> templates = {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11};
  EXPECT_EQ(dem::lab::pour_order(templates, 40, 5), dem::lab::pour_order(templates, 40, 5));
  EXPECT_NE(dem::lab::pour_order(templates, 40, 5), dem::lab::pour_order(templates, 40, 6));
  EXPECT_TRUE(dem::lab::pour_order({}, 40, 5).empty());
  EXPECT_TRUE(dem::lab::pour_order(templates, 0, 5).empty());
  EXPECT_EQ(dem::lab::pour_order({4}, 3, 5), std::vector<int>({4, 4, 4}));
}
