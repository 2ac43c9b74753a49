// Gauss-Legendre rules (core/gauss_legendre.hpp): an n-point rule integrates x^k over [-1, 1]
// exactly for k <= 2n - 1 and not for k = 2n.
#include "gauss_legendre.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace sluice {
namespace {

double rule_integral(const GaussRule& g, int k) {
  double s = 0.0;
  for (std::size_t i = 0; i < g.x.size(); ++i) s += g.w[i] * std::pow(g.x[i], k);
  return s;
}

double exact_integral(int k) { return k % 2 == 1 ? 0.0 : 2.0 / (k + 1); }

TEST(GaussLegendre, IsExactUpToDegree2nMinus1) {
  for (const int n : {1, 2, 5, 10, 30}) {
    const GaussRule g = gauss_legendre(n);
    for (int k = 0; k <= 2 * n - 1; ++k)
      EXPECT_NEAR(rule_integral(g, k), exact_integral(k), 1e-13) << "n = " << n << ", x^" << k;
    // the error on x^2n is 2^(2n+1) (n!)^4 / ((2n+1) ((2n)!)^2): 0.67 at n = 1, 2.9e-6 at n = 10
    if (n <= 10) {
      EXPECT_GT(std::abs(rule_integral(g, 2 * n) - exact_integral(2 * n)), 1e-7) << "n = " << n;
    }
  }
}

}  // namespace
}  // namespace sluice
