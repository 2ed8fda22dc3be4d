#include "gaitgen/robustness/statistics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace gaitgen::robustness::stats {

namespace {

double LogChoose(int n, int k) { return std::lgamma(n + 1.0) - std::lgamma(k + 1.0) - std::lgamma(n - k + 1.0); }

}  // namespace

double FisherExactTwoSided(int a, int b, int c, int d) {
  if (a < 0 || b < 0 || c < 0 || d < 0) return std::numeric_limits<double>::quiet_NaN();
  const int row1 = a + b, row2 = c + d, col1 = a + c, n = a + b + c + d;
  if (n == 0) return 1.0;
  // P(X = x): x successes in row 1, given the margins.
  auto log_p = [&](int x) { return LogChoose(row1, x) + LogChoose(row2, col1 - x) - LogChoose(n, col1); };
  const double observed = log_p(a);
  double p = 0.0;
  // Tables "at most as likely" up to rounding: a relative slack keeps equally likely tables in.
  const double slack = 1e-7;
  for (int x = std::max(0, col1 - row2); x <= std::min(row1, col1); ++x) {
    const double lp = log_p(x);
    if (lp <= observed + slack) p += std::exp(lp);
  }
  return std::min(1.0, p);
}

double Median(std::vector<double> v) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

MannWhitney MannWhitneyU(const std::vector<double>& x, const std::vector<double>& y) {
  MannWhitney r;
  const std::size_t nx = x.size(), ny = y.size(), n = nx + ny;
  if (nx == 0 || ny == 0) return r;
  // Pool, sort, and give tied values their mean rank; doubled ranks keep mid-ranks integral.
  std::vector<std::pair<double, bool>> pooled;  // (value, is y)
  pooled.reserve(n);
  for (double v : x) pooled.emplace_back(v, false);
  for (double v : y) pooled.emplace_back(v, true);
  std::sort(pooled.begin(), pooled.end(), [](const auto& l, const auto& rr) { return l.first < rr.first; });
  std::vector<long> rank2(n);  // 2 × mid-rank
  double tie_term = 0.0;       // Σ (t³ − t) over groups of ties
  for (std::size_t i = 0; i < n;) {
    std::size_t j = i;
    while (j < n && pooled[j].first == pooled[i].first) ++j;
    const long first = static_cast<long>(i) + 1, last = static_cast<long>(j);
    for (std::size_t k = i; k < j; ++k) rank2[k] = first + last;
    const double t = static_cast<double>(j - i);
    tie_term += t * t * t - t;
    i = j;
  }
  long sum2_y = 0;
  for (std::size_t k = 0; k < n; ++k)
    if (pooled[k].second) sum2_y += rank2[k];
  const double dnx = static_cast<double>(nx), dny = static_cast<double>(ny), dn = static_cast<double>(n);
  r.u_y = 0.5 * static_cast<double>(sum2_y) - dny * (dny + 1.0) / 2.0;
  r.cliffs_delta = 2.0 * r.u_y / (dnx * dny) - 1.0;

  if (static_cast<int>(n) <= kExactLimit) {
    // Under H0 every choice of ny of the n pooled (doubled) ranks is equally likely: count the
    // choices by their sum, ways[k][s] = number of k-subsets with sum s.
    r.exact = true;
    const long max_sum = std::accumulate(rank2.begin(), rank2.end(), 0L);
    std::vector<std::vector<double>> ways(ny + 1, std::vector<double>(static_cast<std::size_t>(max_sum) + 1, 0.0));
    ways[0][0] = 1.0;
    long reach = 0;
    for (std::size_t i = 0; i < n; ++i) {
      reach += rank2[i];
      for (std::size_t k = std::min(ny, i + 1); k >= 1; --k)
        for (long s = reach; s >= rank2[i]; --s)
          ways[k][static_cast<std::size_t>(s)] += ways[k - 1][static_cast<std::size_t>(s - rank2[i])];
    }
    double total = 0.0, le = 0.0, ge = 0.0;
    for (long s = 0; s <= max_sum; ++s) {
      const double w = ways[ny][static_cast<std::size_t>(s)];
      total += w;
      if (s <= sum2_y) le += w;
      if (s >= sum2_y) ge += w;
    }
    r.p = std::min(1.0, 2.0 * std::min(le, ge) / total);
    return r;
  }
  const double mean = dnx * dny / 2.0;
  const double variance = dnx * dny / 12.0 * ((dn + 1.0) - tie_term / (dn * (dn - 1.0)));
  if (!(variance > 0.0)) {
    r.p = 1.0;  // every value tied
    return r;
  }
  const double deviation = std::max(0.0, std::abs(r.u_y - mean) - 0.5);
  r.p = std::min(1.0, std::erfc(deviation / std::sqrt(variance) / std::sqrt(2.0)));
  return r;
}

double FisherSmallestP(int n1, int n2) {
  if (n1 <= 0 || n2 <= 0) return 1.0;
  // Every outcome: a of n1 and c of n2 succeed. Beyond 40 runs in all the separated tables are
  // far below any alpha a suite would use, and the count of outcomes grows quadratically.
  if (n1 + n2 > 40) return std::min(FisherExactTwoSided(n1, 0, 0, n2), FisherExactTwoSided(0, n1, n2, 0));
  double smallest = 1.0;
  for (int a = 0; a <= n1; ++a)
    for (int c = 0; c <= n2; ++c) smallest = std::min(smallest, FisherExactTwoSided(a, n1 - a, c, n2 - c));
  return smallest;
}

double MannWhitneySmallestP(int nx, int ny) {
  if (nx <= 0 || ny <= 0) return 1.0;
  std::vector<double> x(static_cast<std::size_t>(nx)), y(static_cast<std::size_t>(ny));
  std::iota(x.begin(), x.end(), 0.0);
  std::iota(y.begin(), y.end(), static_cast<double>(nx));
  return MannWhitneyU(x, y).p;
}

}  // namespace gaitgen::robustness::stats
