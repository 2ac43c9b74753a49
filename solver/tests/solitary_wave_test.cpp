// The solitary-wave inlet of eqs (32)-(33): the closed forms against their definitions.
#include "solitary_wave.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace sluice {
namespace {

const SolitaryWave kWave{0.2, 0.5, 9.81};

TEST(SolitaryWave, CrestReachesTheInletAtFourOverKC) {
  const double k = std::sqrt(3.0 * 0.2 / (4.0 * 0.125)), c = std::sqrt(9.81 * 0.7);
  EXPECT_DOUBLE_EQ(kWave.k(), k);
  EXPECT_DOUBLE_EQ(kWave.celerity(), c);
  EXPECT_NEAR(kWave.eta(4.0 / (k * c)), 0.2, 1e-15);
  EXPECT_NEAR(kWave.eta(0.0), 0.2 / std::pow(std::cosh(4.0), 2), 1e-15);  // 1.3e-3 A at the start
  EXPECT_LT(kWave.eta(0.0), 2e-3 * 0.2);
}

TEST(SolitaryWave, RateIsTheDerivativeOfEta) {
  for (const double t : {0.3, 1.0, 1.39, 2.0}) {
    const double step = 1e-6;
    const double central = (kWave.eta(t + step) - kWave.eta(t - step)) / (2.0 * step);
    EXPECT_NEAR(kWave.eta_rate(t), central, 1e-7 * std::abs(kWave.k() * kWave.celerity() * 0.2));  // O(step^2)
  }
}

TEST(SolitaryWave, VelocityCarriesCEtaAndVanishesAboveTheSurface) {
  const double t = 1.2, d_t = kWave.total_depth(t);
  // u_x uniform over the depth, so that d_t u_x = C eta (the wave's volume flux, eq. 33)
  EXPECT_NEAR(kWave.velocity(0.1, t).x() * d_t, kWave.celerity() * kWave.eta(t), 1e-14);
  EXPECT_DOUBLE_EQ(kWave.velocity(0.1, t).x(), kWave.velocity(0.6, t).x());
  // u_z linear in z, from 0 at the bed to d eta / dt at the surface
  EXPECT_DOUBLE_EQ(kWave.velocity(0.0, t).y(), 0.0);
  EXPECT_NEAR(kWave.velocity(d_t, t).y(), kWave.eta_rate(t), 1e-14);
  EXPECT_TRUE(kWave.velocity(d_t + 1e-9, t).isZero());
}

}  // namespace
}  // namespace sluice
