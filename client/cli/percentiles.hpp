#pragma once
// Order statistics for reports: percentiles by linear interpolation between closest ranks
// (the definition of NumPy's default and of R's type 7).

#include <vector>

namespace frogger::cli {

/// The p-th quantile (p in [0, 1]) of `values` (any order, NaN entries ignored): sort the n
/// finite values x_0 ≤ … ≤ x_{n−1}, h = (n − 1)·p, and interpolate linearly between x_⌊h⌋
/// and x_⌈h⌉. NaN when no value is left. Throws InputError for p outside [0, 1].
double percentile(std::vector<double> values, double p);

/// Median with the interquartile range, as the paper's Table I reports a column.
struct Quartiles {
  double median = 0.0;
  double q1 = 0.0;  ///< 25th percentile
  double q3 = 0.0;  ///< 75th percentile
  int count = 0;    ///< how many values the statistics are over (NaN entries excluded)
};

/// percentile() at 0.5, 0.25 and 0.75; all three NaN (count 0) for no values.
Quartiles quartiles(const std::vector<double>& values);

}  // namespace frogger::cli
