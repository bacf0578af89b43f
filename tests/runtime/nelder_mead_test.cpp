#include "mien/runtime/nelder_mead.h"

#include <cmath>

#include <gtest/gtest.h>

namespace mien::runtime {
namespace {

double Rosenbrock(const Eigen::VectorXd& x) {
  double f = 0;
  for (Eigen::Index i = 0; i + 1 < x.size(); ++i)
    f += 100 * std::pow(x(i + 1) - x(i) * x(i), 2) + std::pow(1 - x(i), 2);
  return f;
}

TEST(NelderMead, Rosenbrock2D) {
  Eigen::VectorXd x0(2);
  x0 << -1.2, 1.0;
  NelderMeadResult r = MinimizeNelderMead(Rosenbrock, x0);
  EXPECT_TRUE(r.converged);
  EXPECT_NEAR(r.x(0), 1.0, 1e-6);
  EXPECT_NEAR(r.x(1), 1.0, 1e-6);
  EXPECT_LT(r.value, 1e-12);
}

TEST(NelderMead, Rosenbrock5DNeedsTheAdaptiveCoefficients) {
  // scipy's documented example: x0 = [1.3, 0.7, 0.8, 1.9, 1.2]; the minimum is all ones.
  Eigen::VectorXd x0(5);
  x0 << 1.3, 0.7, 0.8, 1.9, 1.2;
  NelderMeadResult r = MinimizeNelderMead(Rosenbrock, x0);
  EXPECT_TRUE(r.converged);
  EXPECT_TRUE(r.x.isApprox(Eigen::VectorXd::Ones(5), 1e-5)) << r.x.transpose();
  EXPECT_LT(r.value, 1e-10);
}

TEST(NelderMead, StopsAtTheEvaluationCap) {
  NelderMeadOptions options;
  options.max_evaluations = 50;
  Eigen::VectorXd x0(2);
  x0 << -1.2, 1.0;
  NelderMeadResult r = MinimizeNelderMead(Rosenbrock, x0, options);
  EXPECT_FALSE(r.converged);
  EXPECT_LE(r.evaluations, 52);  // The cap is checked once per iteration (at most n + 1 extra calls).
}

TEST(NelderMead, NanIsTreatedAsWorst) {
  auto f = [](const Eigen::VectorXd& x) { return x(0) < 0 ? std::nan("") : (x(0) - 2) * (x(0) - 2); };
  Eigen::VectorXd x0(1);
  x0 << 0.5;
  NelderMeadResult r = MinimizeNelderMead(f, x0);
  EXPECT_NEAR(r.x(0), 2.0, 1e-6);
}

}  // namespace
}  // namespace mien::runtime
