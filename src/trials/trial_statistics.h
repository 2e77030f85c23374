// The statistics of tank trials: Student t quantiles, confidence intervals, Spearman's rank
// correlation and the power of a two-sample t test, from first principles. Boost.Math (Debian 12) has
// these distributions too; the README ("Dependencies, and why each") says why they are still written here.
#pragma once

#include <vector>

namespace finforge {

// P(T > t) for a noncentral t with `df` degrees of freedom and noncentrality `ncp` (0: Student's t).
// T = (Z + ncp) / sqrt(V / df), V ~ chi^2(df): integrated over V, accurate to ~1e-8.
double t_upper_tail(double t, double df, double ncp = 0.0);

// The q-quantile of Student's t (0 < q < 1).
double t_quantile(double q, double df);

struct Summary {
  int n = 0;
  double mean = 0.0;
  double sd = 0.0;         // sample standard deviation (n - 1); 0 when n < 2
  double ci95_half = 0.0;  // t(0.975, n - 1) sd / sqrt(n); 0 when n < 2
};

Summary summarize(const std::vector<double>& values);

// Ranks 1..n, ties given their average rank.
std::vector<double> ranks(const std::vector<double>& values);

// Spearman's rho: Pearson's correlation of the ranks. NaN when fewer than 2 values or no spread.
double spearman(const std::vector<double>& a, const std::vector<double>& b);

// Power of a two-sided two-sample t test with n per group (equal variances).
double two_sample_power(double difference, double sd, int n_per_group, double alpha = 0.05);

// Smallest n per group whose power reaches `power` (capped at 10000).
int replicates_for_power(double difference, double sd, double alpha = 0.05, double power = 0.8);

}  // namespace finforge
