// Properties of the proof of docs/lmi-placement.md §3.5 (analysis/placement) on a damped
// two-mass chain with seeded random small gains and delays: a proof is attempted only where the
// floating-point certificate passes, so at every analysis "proved" implies "certified", the
// proved decay rate never exceeds the numerically verified one, and the search that decides on
// the proof never reports more than the one that decides on the check.
#include <algorithm>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include <analysis/placement/bessel_legendre_analysis.hpp>

namespace delaylmi {
namespace {

namespace pl = analysis::placement;
namespace rc = analysis::receptance;
using Eigen::MatrixXd;
using Eigen::VectorXd;

rc::SecondOrderSystem chain() {
  rc::SecondOrderSystem s;
  s.M = MatrixXd::Identity(2, 2);
  s.K.resize(2, 2);
  s.K << 2, -1, -1, 1;
  s.C = 0.05 * s.K + 0.1 * MatrixXd::Identity(2, 2);
  s.B.resize(2);
  s.B << 0, 1;
  return s;
}

TEST(PlacementProofProperty, ProvedImpliesCertifiedAndNeverAboveTheNumericRate) {
  std::mt19937 rng(33);
  std::uniform_real_distribution<double> gain(-0.3, 0.1);
  std::uniform_real_distribution<double> delay(0.05, 0.3);
  pl::DecayRateOptions proved;
  proved.tolerance = 0.05;
  pl::DecayRateOptions numeric = proved;
  numeric.decide_on = pl::Evidence::kNumeric;
  int with_alpha = 0;
  for (int trial = 0; trial < 6; ++trial) {
    const rc::Delays d{delay(rng), delay(rng)};
    const pl::ScaledModel model = pl::ScaledModel::build(chain(), d);
    VectorXd k(4);
    for (Eigen::Index i = 0; i < 4; ++i) k(i) = gain(rng);
    pl::AnalysisOptions o;
    o.orders = {1, 1};
    const pl::DecayRateReport p = pl::max_certified_decay_rate(model, k, o, proved);
    const pl::DecayRateReport n = pl::max_certified_decay_rate(model, k, o, numeric);
    SCOPED_TRACE(testing::Message() << "trial " << trial << ", k = " << k.transpose());
    EXPECT_EQ(p.decided_on, pl::Evidence::kProved);
    EXPECT_EQ(n.decided_on, pl::Evidence::kNumeric);
    EXPECT_EQ(p.alpha, p.alpha_proved);
    EXPECT_EQ(n.alpha, n.alpha_numeric);
    for (const pl::DecayRateReport* r : {&p, &n}) {
      if (r->alpha_proved) {
        ASSERT_TRUE(r->alpha_numeric.has_value());
        EXPECT_LE(*r->alpha_proved, *r->alpha_numeric);
      }
      if (r->alpha) {
        EXPECT_TRUE(r->at_alpha.certified());
        if (r->at_alpha.proved()) {
          ASSERT_TRUE(r->at_alpha.proof.margin.has_value());
          EXPECT_GT(*r->at_alpha.proof.margin, 0.0);
          // A rigorous lower bound of min(λmin(−Φ), λmin(Ppos)) is at most the computed one.
          const double computed = std::min(-r->at_alpha.certificate.max_eig_phi,
                                           r->at_alpha.certificate.min_eig_ppos);
          EXPECT_LE(*r->at_alpha.proof.margin, computed * (1 + 1e-9) + 1e-300);
        } else {
          EXPECT_FALSE(r->at_alpha.proof.margin.has_value());
        }
      }
    }
    if (p.alpha) {
      ++with_alpha;
      ASSERT_TRUE(n.alpha.has_value());
      EXPECT_LE(*p.alpha, *n.alpha + 1e-12);
    }
    // An analysis whose certificate fails has no proof.
    o.alpha = p.upper.value_or(64.0);
    const pl::AnalysisReport above = pl::analyse(model, k, o);
    if (!above.certified()) {
      EXPECT_FALSE(above.proved());
      EXPECT_NE(above.proof.reason.find("not attempted"), std::string::npos) << above.proof.reason;
    }
  }
  EXPECT_GE(with_alpha, 4);  // the property was exercised (6 of 6 with this seed)
}

TEST(PlacementProofProperty, EvidenceNames) {
  EXPECT_STREQ(pl::to_string(pl::Evidence::kProved), "proved");
  EXPECT_STREQ(pl::to_string(pl::Evidence::kNumeric), "numeric");
}

}  // namespace
}  // namespace delaylmi
