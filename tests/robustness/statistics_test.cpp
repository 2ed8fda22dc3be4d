// The tests of `robustness compare` against values worked out by hand (hypergeometric and
// rank-sum counts) and textbook examples.
#include "gaitgen/robustness/statistics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace gaitgen::robustness::stats {
namespace {

TEST(FisherExact, TeaTastingTable) {
  // Fisher's lady tasting tea, [[3, 1], [1, 3]]: with all margins 4 of 8, P(x) = C(4,x)^2 / 70 =
  // 1, 16, 36, 16, 1 (/70). Tables at most as likely as x = 3: x = 0, 1, 3, 4, so p = 34/70.
  EXPECT_NEAR(FisherExactTwoSided(3, 1, 1, 3), 34.0 / 70.0, 1e-12);
  // The most likely table has p = 1 (every table is at most as likely).
  EXPECT_NEAR(FisherExactTwoSided(2, 2, 2, 2), 1.0, 1e-12);
}

TEST(FisherExact, CompleteSeparation) {
  // [[0, 5], [5, 0]]: P(x) = C(5,x)^2 / C(10,5) = C(5,x)^2 / 252; only x = 0 and 5 are as unlikely.
  EXPECT_NEAR(FisherExactTwoSided(0, 5, 5, 0), 2.0 / 252.0, 1e-12);
  EXPECT_NEAR(FisherExactTwoSided(5, 0, 0, 5), 2.0 / 252.0, 1e-12);
}

TEST(FisherExact, TextbookExample) {
  // The 2x2 example of Wikipedia's "Fisher's exact test" article ([[1, 9], [11, 3]]): p = 0.002759.
  EXPECT_NEAR(FisherExactTwoSided(1, 9, 11, 3), 0.002759, 5e-7);
  // The orientation of the table does not matter.
  EXPECT_NEAR(FisherExactTwoSided(9, 1, 3, 11), FisherExactTwoSided(1, 9, 11, 3), 1e-15);
  EXPECT_NEAR(FisherExactTwoSided(11, 3, 1, 9), FisherExactTwoSided(1, 9, 11, 3), 1e-15);
}

TEST(FisherExact, EmptyAndEqualTables) {
  EXPECT_EQ(FisherExactTwoSided(0, 0, 0, 0), 1.0);
  EXPECT_NEAR(FisherExactTwoSided(20, 0, 20, 0), 1.0, 1e-12);  // one column empty: one possible table
  EXPECT_TRUE(std::isnan(FisherExactTwoSided(-1, 0, 0, 0)));
}

TEST(MannWhitney, ExactForSmallSeparatedSamples) {
  // y above every x: U_y = nx * ny and only 1 of the C(n, ny) splits is as extreme on each side.
  MannWhitney r = MannWhitneyU({1, 2, 3}, {4, 5, 6});
  EXPECT_TRUE(r.exact);
  EXPECT_DOUBLE_EQ(r.u_y, 9.0);
  EXPECT_DOUBLE_EQ(r.cliffs_delta, 1.0);
  EXPECT_NEAR(r.p, 2.0 / 20.0, 1e-12);  // C(6, 3) = 20
  r = MannWhitneyU({5, 6, 7, 8, 9}, {1, 2, 3, 4});
  EXPECT_DOUBLE_EQ(r.u_y, 0.0);
  EXPECT_DOUBLE_EQ(r.cliffs_delta, -1.0);
  EXPECT_NEAR(r.p, 2.0 / 126.0, 1e-12);  // C(9, 4) = 126
}

TEST(MannWhitney, ExactSmallSampleTableValue) {
  // nx = ny = 4, U = 1: of the C(8, 4) = 70 splits, U <= 1 in 2 (U = 0 once, U = 1 once), so the
  // two-sided p is 4/70 = 0.0571 (tables of the U distribution give P(U <= 1) = 0.0286).
  const MannWhitney r = MannWhitneyU({1, 2, 3, 5}, {4, 6, 7, 8});
  EXPECT_DOUBLE_EQ(r.u_y, 15.0);  // pairs with y > x: 16 − 1
  EXPECT_NEAR(r.p, 4.0 / 70.0, 1e-12);
  EXPECT_NEAR(r.cliffs_delta, 2.0 * 15.0 / 16.0 - 1.0, 1e-12);
}

TEST(MannWhitney, ExactWithTies) {
  // Pooled {1,1,1,2,2,2}: mid-ranks 2 and 5. The sum of y's ranks is 6 + 3k for k twos in y,
  // with C(3,k) C(3,3−k) = 1, 9, 9, 1 of the 20 splits; y = {2,2,2} is the one extreme split.
  MannWhitney r = MannWhitneyU({1, 1, 1}, {2, 2, 2});
  EXPECT_NEAR(r.p, 2.0 / 20.0, 1e-12);
  EXPECT_DOUBLE_EQ(r.cliffs_delta, 1.0);
  // y = {1,2,2}: sum 12, P(S >= 12) = 10/20, so p = 1; U_y = 12 − 6 = 6 (pairs y > x: 5, ties: 2 halves).
  r = MannWhitneyU({1, 1, 2}, {1, 2, 2});
  EXPECT_DOUBLE_EQ(r.u_y, 6.0);
  EXPECT_NEAR(r.p, 1.0, 1e-12);
  // All tied: no evidence either way.
  r = MannWhitneyU({3, 3}, {3, 3, 3});
  EXPECT_NEAR(r.p, 1.0, 1e-12);
  EXPECT_DOUBLE_EQ(r.cliffs_delta, 0.0);
}

TEST(MannWhitney, NormalApproximationWithTieCorrection) {
  // nx = ny = 40 (n = 80, above the exact limit): x has 30 zeros and 10 ones, y 10 zeros and 30
  // ones. Mid-ranks 20.5 (40 zeros) and 60.5 (40 ones); y's rank sum 10·20.5 + 30·60.5 = 2020, so
  // U_y = 2020 − 40·41/2 = 1200 and delta = 2·1200/1600 − 1 = 0.5. Mean 800; variance
  // 1600/12 · (81 − 2(40³ − 40)/(80·79)) = 8101.27; z = (400 − 0.5)/90.007 = 4.4385;
  // p = erfc(z/√2) = 9.057e-6.
  std::vector<double> x(40, 0.0), y(40, 1.0);
  for (int i = 30; i < 40; ++i) x[static_cast<std::size_t>(i)] = 1.0;
  for (int i = 0; i < 10; ++i) y[static_cast<std::size_t>(i)] = 0.0;
  const MannWhitney r = MannWhitneyU(x, y);
  EXPECT_FALSE(r.exact);
  EXPECT_DOUBLE_EQ(r.u_y, 1200.0);
  EXPECT_DOUBLE_EQ(r.cliffs_delta, 0.5);
  EXPECT_NEAR(r.p, 9.057e-6, 0.002e-6);
}

TEST(MannWhitney, ExactAndNormalAgreeNearTheLimit) {
  // 30 against 30 values without ties, y = x + 4.5: y_j > x_i unless i >= j + 5, so U_y = 900 −
  // (25·26/2) = 575. Away from the far tail the normal approximation (mean 450, variance
  // 30·30·61/12) must agree with the exact distribution within a few percent.
  std::vector<double> x, y;
  for (int i = 0; i < 30; ++i) {
    x.push_back(i);
    y.push_back(i + 4.5);
  }
  const MannWhitney exact = MannWhitneyU(x, y);
  ASSERT_TRUE(exact.exact);
  EXPECT_DOUBLE_EQ(exact.u_y, 575.0);
  const double mean = 450.0, sd = std::sqrt(30.0 * 30.0 * 61.0 / 12.0);
  const double normal = std::erfc((std::abs(exact.u_y - mean) - 0.5) / sd / std::sqrt(2.0));
  EXPECT_NEAR(exact.p, 0.0654, 0.0001);
  EXPECT_NEAR(exact.p / normal, 1.0, 0.03) << exact.p << " vs " << normal;
}

TEST(SmallestP, ThreeRunsAgainstThreeCanNeverReachFivePercent) {
  // 3 against 3: both tests give 2 / C(6, 3) = 0.1 at best (complete separation); 5 against 5:
  // 2 / C(10, 5) = 0.0079. Fisher's best table with unequal sizes has one tail only: 1 / C(13, 3).
  EXPECT_NEAR(FisherSmallestP(3, 3), 0.1, 1e-12);
  EXPECT_NEAR(MannWhitneySmallestP(3, 3), 0.1, 1e-12);
  EXPECT_NEAR(FisherSmallestP(5, 5), 2.0 / 252.0, 1e-12);
  EXPECT_NEAR(MannWhitneySmallestP(5, 5), 2.0 / 252.0, 1e-12);
  EXPECT_NEAR(FisherSmallestP(3, 10), 1.0 / 286.0, 1e-12);
  EXPECT_EQ(FisherSmallestP(0, 4), 1.0);
  EXPECT_EQ(MannWhitneySmallestP(4, 0), 1.0);
  // Beyond the brute-force range, the separated tables (50 against 50: far below any alpha).
  EXPECT_LT(FisherSmallestP(50, 50), 1e-20);
  // No outcome of the brute force beats the separated table (checked here up to 8 against 8).
  for (int n = 1; n <= 8; ++n) EXPECT_NEAR(FisherSmallestP(n, n), FisherExactTwoSided(n, 0, 0, n), 1e-12) << n;
}

TEST(MannWhitney, EmptySampleIsNoEvidence) {
  const MannWhitney r = MannWhitneyU({}, {1, 2});
  EXPECT_EQ(r.p, 1.0);
  EXPECT_EQ(r.cliffs_delta, 0.0);
}

TEST(Median, OddEvenEmpty) {
  EXPECT_EQ(Median({3, 1, 2}), 2.0);
  EXPECT_EQ(Median({4, 1, 2, 3}), 2.5);
  EXPECT_TRUE(std::isnan(Median({})));
}

}  // namespace
}  // namespace gaitgen::robustness::stats
