// vMF sampling on S²: statistics against closed-form moments and CDF, plus input checks.
#include "sampler/von_mises_fisher.hpp"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "common/error.hpp"
#include "sampler/random_draws.hpp"

namespace frogger {
namespace {

// E[w²] for vMF on S²: 1 − 2 E[w] / κ (independent closed form from integrating w² e^{κw}).
double mean_squared_cosine(double kappa) {
  return 1.0 - 2.0 * (1.0 / std::tanh(kappa) - 1.0 / kappa) / kappa;
}

// P(w > c) = (e^{κ} − e^{κc}) / (e^{κ} − e^{−κ}).
double tail_probability(double kappa, double c) {
  return (std::exp(kappa) - std::exp(kappa * c)) / (std::exp(kappa) - std::exp(-kappa));
}

TEST(VonMisesFisher, MeanResultantLengthMatchesAnalyticValueForKappa20) {
  constexpr double kappa = 20.0;
  constexpr int samples = 20000;
  const Eigen::Vector3d mu = Eigen::Vector3d(0.3, -0.5, 0.8).normalized();
  std::mt19937_64 rng(1234);
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  double sum_w = 0.0, sum_w2 = 0.0;
  int above = 0;
  for (int i = 0; i < samples; ++i) {
    const Eigen::Vector3d x = sample_von_mises_fisher(mu, kappa, rng);
    ASSERT_NEAR(x.norm(), 1.0, 1e-12);
    const double w = mu.dot(x);
    sum += x;
    sum_w += w;
    sum_w2 += w * w;
    above += w > 0.9 ? 1 : 0;
  }
  const double analytic = 1.0 / std::tanh(kappa) - 1.0 / kappa;  // 0.95
  EXPECT_NEAR(von_mises_fisher_mean_cosine(kappa), analytic, 1e-15);
  // Five standard errors of the sample means, sd(w) from the closed-form moments; w² is
  // 2-Lipschitz on [−1, 1], so sd(w²) ≤ 2 sd(w).
  const double sd_w = std::sqrt(mean_squared_cosine(kappa) - analytic * analytic);
  const double se_w = 5.0 * sd_w / std::sqrt(static_cast<double>(samples));
  EXPECT_NEAR(sum.norm() / samples, analytic, se_w);
  EXPECT_NEAR(sum_w / samples, analytic, se_w);
  EXPECT_NEAR(sum_w2 / samples, mean_squared_cosine(kappa), 2.0 * se_w);
  // The mean direction is μ: the tangential part averages out.
  EXPECT_GT((sum / sum.norm()).dot(mu), 1.0 - 1e-5);
  EXPECT_NEAR(static_cast<double>(above) / samples, tail_probability(kappa, 0.9), 0.01);
}

TEST(VonMisesFisher, MeanCosineForOtherConcentrations) {
  for (const double kappa : {0.5, 2.0, 100.0}) {
    std::mt19937_64 rng(77);
    const Eigen::Vector3d mu = Eigen::Vector3d::UnitY();
    double sum_w = 0.0;
    constexpr int samples = 20000;
    for (int i = 0; i < samples; ++i) sum_w += mu.dot(sample_von_mises_fisher(mu, kappa, rng));
    // The closed form E[w] = coth κ − 1/κ (not the implementation's own function), within 5
    // standard errors of the sample mean, sd(w) from the closed-form variance E[w²] − E[w]².
    const double mean = 1.0 / std::tanh(kappa) - 1.0 / kappa;
    const double sd = std::sqrt(mean_squared_cosine(kappa) - mean * mean);
    const double tolerance = 5.0 * sd / std::sqrt(static_cast<double>(samples));
    EXPECT_NEAR(sum_w / samples, mean, tolerance) << "kappa " << kappa;
    EXPECT_NEAR(von_mises_fisher_mean_cosine(kappa), mean, 1e-14) << "kappa " << kappa;
  }
}

TEST(VonMisesFisher, ZeroKappaIsUniformOnTheSphere) {
  std::mt19937_64 rng(5);
  constexpr int samples = 20000;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  int upper_cap = 0;
  for (int i = 0; i < samples; ++i) {
    const Eigen::Vector3d x = sample_von_mises_fisher(Eigen::Vector3d::UnitZ(), 0.0, rng);
    sum += x;
    upper_cap += x.z() > 0.5 ? 1 : 0;
  }
  EXPECT_LT((sum / samples).norm(), 0.03);
  // Archimedes: the cap z > 0.5 holds a quarter of the sphere's area.
  EXPECT_NEAR(static_cast<double>(upper_cap) / samples, 0.25, 0.015);
}

TEST(VonMisesFisher, HugeKappaStaysFiniteAndConcentrated) {
  std::mt19937_64 rng(9);
  for (int i = 0; i < 100; ++i) {
    const Eigen::Vector3d x = sample_von_mises_fisher(Eigen::Vector3d(0, 0, -2), 1e6, rng);
    ASSERT_TRUE(x.allFinite());
    EXPECT_GT(-x.z(), 1.0 - 1e-4);
  }
}

TEST(VonMisesFisher, SameSeedSameDraws) {
  std::mt19937_64 a(42), b(42);
  for (int i = 0; i < 10; ++i) {
    EXPECT_EQ(sample_von_mises_fisher(Eigen::Vector3d::UnitX(), 20.0, a),
              sample_von_mises_fisher(Eigen::Vector3d::UnitX(), 20.0, b));
  }
}

TEST(VonMisesFisher, RejectsBadInputs) {
  std::mt19937_64 rng(1);
  EXPECT_THROW(sample_von_mises_fisher(Eigen::Vector3d::Zero(), 20.0, rng), InputError);
  EXPECT_THROW(sample_von_mises_fisher(Eigen::Vector3d(NAN, 0, 1), 20.0, rng), InputError);
  EXPECT_THROW(sample_von_mises_fisher(Eigen::Vector3d::UnitX(), -1.0, rng), InputError);
  EXPECT_THROW(sample_von_mises_fisher(Eigen::Vector3d::UnitX(), INFINITY, rng), InputError);
  EXPECT_THROW(von_mises_fisher_mean_cosine(-2.0), InputError);
}

TEST(RandomDraws, ProportionalIndexFrequencies) {
  std::mt19937_64 rng(3);
  const Eigen::Vector3d weights(1.0, 0.0, 3.0);
  int counts[3] = {0, 0, 0};
  constexpr int samples = 20000;
  for (int i = 0; i < samples; ++i) ++counts[sample_index_proportional(weights, rng)];
  EXPECT_EQ(counts[1], 0);
  EXPECT_NEAR(counts[0] / static_cast<double>(samples), 0.25, 0.015);
  EXPECT_NEAR(counts[2] / static_cast<double>(samples), 0.75, 0.015);
  EXPECT_THROW(sample_index_proportional(Eigen::Vector2d(0.0, 0.0), rng), InputError);
  EXPECT_THROW(sample_index_proportional(Eigen::Vector2d(-1.0, 2.0), rng), InputError);
  EXPECT_THROW(sample_index_proportional(Eigen::VectorXd(), rng), InputError);
}

TEST(RandomDraws, UniformInUnitInterval) {
  std::mt19937_64 rng(8);
  double sum = 0.0;
  for (int i = 0; i < 10000; ++i) {
    const double u = uniform01(rng);
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum += u;
  }
  EXPECT_NEAR(sum / 10000, 0.5, 0.01);
}

}  // namespace
}  // namespace frogger
