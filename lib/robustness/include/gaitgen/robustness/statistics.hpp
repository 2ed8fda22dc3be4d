#pragma once
/// \file statistics.hpp
/// The tests `gaitgen robustness compare` uses, written for this project: Fisher's exact test for
/// two proportions and the Mann-Whitney U test for two samples, with their effect sizes.

#include <vector>

namespace gaitgen::robustness::stats {

/// Two-sided p-value of Fisher's exact test on the 2x2 table [[a, b], [c, d]] (rows: the two
/// samples; columns: successes, failures): the probability, with the margins fixed
/// (hypergeometric), of every table at most as likely as the observed one. 1 for an empty table.
double FisherExactTwoSided(int a, int b, int c, int d);

/// The Mann-Whitney U test of `x` against `y`.
struct MannWhitney {
  /// U of y: pairs (x_i, y_j) with y_j > x_i, ties counting one half. In [0, nx * ny].
  double u_y = 0.0;
  /// Two-sided p-value. Exact (the distribution of the rank sum over every way to split the pooled
  /// mid-ranks, so ties are exact too) when nx + ny <= kExactLimit; else the normal approximation
  /// with the tie correction of the variance and a continuity correction of 1/2.
  double p = 1.0;
  bool exact = false;
  /// Cliff's delta, P(y > x) - P(y < x), in [-1, 1] (equals the rank-biserial correlation):
  /// positive when y tends to be larger.
  double cliffs_delta = 0.0;
};

/// Largest pooled sample size for the exact distribution.
inline constexpr int kExactLimit = 60;

/// Tests `y` against `x`. Either sample empty: p = 1, delta = 0.
MannWhitney MannWhitneyU(const std::vector<double>& x, const std::vector<double>& y);

/// The smallest two-sided p-value Fisher's exact test can give for samples of n1 and n2 runs,
/// over every possible outcome (1 when either is empty). When it is not below alpha, no change of
/// that measure can be significant at these sizes.
double FisherSmallestP(int n1, int n2);

/// The smallest two-sided p-value MannWhitneyU can give for samples of nx and ny values: that of
/// two samples without ties that do not overlap (ties only raise it). 1 when either is empty.
double MannWhitneySmallestP(int nx, int ny);

/// Median (NaN for an empty sample).
double Median(std::vector<double> v);

}  // namespace gaitgen::robustness::stats
