// The proof of docs/lmi-placement.md §3.5 on the two-link flexible arm (problems/flexarm): the
// LMIs of the theorem (Φ ≺ 0, Ppos ≻ 0, S_j, R_j ⪰ 0) for the exact matrices at the solver's
// point (sdp/definiteness.hpp). A clearly certified α is proved; the decay-rate search's bound is
// proved and never above the numerically verified one; a point where S_1 is exactly indefinite
// by far less than the check tolerance of the LMI layer is not proved.
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "support/flexarm_placement.hpp"
#include "analysis/placement/bessel_legendre_analysis.hpp"
#include "lmi/solve.hpp"
#include "problems/flexarm/flexarm.hpp"

namespace delaylmi {
namespace {

namespace pl = analysis::placement;
using Eigen::Index;
using Eigen::MatrixXd;
using Eigen::VectorXd;

const pl::ScaledModel& arm() { return test::flexarm_model(); }
VectorXd published_gain(int test_case) { return test::flexarm_gain(test_case); }

const lmi::Constraint& constraint(const lmi::Problem& p, const std::string& name) {
  for (const lmi::Constraint& c : p.constraints()) {
    if (c.name == name) return c;
  }
  throw std::runtime_error("no constraint " + name);
}

const lmi::Variable& variable(const lmi::Problem& p, const std::string& name) {
  for (const lmi::Variable& v : p.variables()) {
    if (v.name == name) return v;
  }
  throw std::runtime_error("no variable " + name);
}

// E(y) = constant + Σ_k y_k F_k in double precision.
MatrixXd value(const lmi::Expr& e, const VectorXd& y) {
  const VectorXd v = e.coefficients() * y.head(e.coefficients().cols());
  return e.constant() + v.reshaped(e.constant().rows(), e.constant().cols());
}

// Sets the scalars of the symmetric variable `var` in y to the entries of X.
void set_symmetric(const lmi::Variable& var, const MatrixXd& X, VectorXd& y) {
  const Eigen::SparseMatrix<double>& F = var.expr.coefficients();
  for (Index k = var.offset; k < var.offset + var.count; ++k) {
    ASSERT_GT(F.col(k).nonZeros(), 0);
    const Index r = Eigen::SparseMatrix<double>::InnerIterator(F, k).row();
    y(k) = X(r % var.rows, r / var.rows);
  }
}

TEST(PlacementProof, ClearlyCertifiedDecayRateIsProved) {
  // The published TC2 gain at α = 2 1/s, well inside its certified α (3.836 at (2,1), §6).
  pl::AnalysisOptions o;
  o.alpha = 2;
  const pl::AnalysisReport r = pl::analyse(arm(), published_gain(2), o);
  ASSERT_TRUE(r.certified()) << r.message;
  EXPECT_TRUE(r.proved()) << r.proof.reason;
  ASSERT_TRUE(r.proof.margin.has_value());
  // The proved margin bounds λmin(−Φ) and λmin(Ppos) from below: at most the computed ones.
  EXPECT_GT(*r.proof.margin, 0.0);
  EXPECT_LE(*r.proof.margin, -r.certificate.max_eig_phi * (1 + 1e-9));
  EXPECT_LE(*r.proof.margin, r.certificate.min_eig_ppos * (1 + 1e-9));
  EXPECT_GT(*r.proof.margin, 0.5 * *r.margin);  // the margin μ is not lost in the proof
}

TEST(PlacementProof, NotAttemptedWhereTheCertificateFails) {
  pl::AnalysisOptions o;
  o.alpha = 6;  // above the true decay rate 3.930 of the published TC2 gain
  const pl::AnalysisReport r = pl::analyse(arm(), published_gain(2), o);
  EXPECT_FALSE(r.certified());
  EXPECT_FALSE(r.proved());
  EXPECT_FALSE(r.proof.margin.has_value());
}

TEST(PlacementProof, SearchBoundIsProvedAndNotAboveTheNumericOne) {
  for (const int tc : {1, 2}) {
    const pl::DecayRateReport proved = pl::max_certified_decay_rate(arm(), published_gain(tc));
    ASSERT_TRUE(proved.alpha.has_value()) << "TC" << tc;
    EXPECT_EQ(proved.decided_on, pl::Evidence::kProved);
    EXPECT_TRUE(proved.at_alpha.proved()) << proved.at_alpha.proof.reason;
    EXPECT_TRUE(proved.at_alpha.proof.margin.has_value());
    EXPECT_EQ(proved.alpha_proved, proved.alpha);
    ASSERT_TRUE(proved.alpha_numeric.has_value());
    EXPECT_LE(*proved.alpha_proved, *proved.alpha_numeric);
    ASSERT_TRUE(proved.upper.has_value());
    EXPECT_GT(*proved.upper, *proved.alpha);

    pl::DecayRateOptions numeric;
    numeric.decide_on = pl::Evidence::kNumeric;
    const pl::DecayRateReport n = pl::max_certified_decay_rate(arm(), published_gain(tc), {}, numeric);
    ASSERT_TRUE(n.alpha.has_value());
    EXPECT_EQ(n.alpha, n.alpha_numeric);
    EXPECT_LE(*proved.alpha, *n.alpha + 1e-12) << "TC" << tc;
    if (n.alpha_proved) {
      EXPECT_LE(*n.alpha_proved, *n.alpha);
    }
  }
}

// The solver's point of the TC2 analysis at α = 0 has S_1 nearly singular (λmin ≈ 4e-9, the
// complementarity of the interior-point method). Move S_1 by −c·u uᵀ, u the eigenvector of
// λmin(S_1) and c = λmin(S_1) + δ: S_1 is then exactly indefinite (its Rayleigh quotient at u is
// about −δ = −10⁻¹⁰), while Φ ≺ 0 and Ppos ≻ 0 keep their margin μ ≈ 0.13. The check of the LMI
// layer (tolerance 1e-7 relative) passes S_1 ⪰ 0, and so would the floating-point certificate,
// which projects S_j onto the PSD cone; the proof must not say "proved".
TEST(PlacementProof, TinyNegativeEigenvalueBelowTheCheckToleranceIsNotProved) {
  const VectorXd k = published_gain(2);
  const pl::AnalysisOptions o;
  const lmi::Problem p = pl::analysis_problem(arm(), k, o);
  const lmi::Result r = lmi::solve(p, o.solve);
  ASSERT_TRUE(r.ok()) << r.message;
  VectorXd y = *r.y;
  const pl::Proof at_solution = pl::prove_certificate(arm(), k, o, y);
  ASSERT_TRUE(at_solution.proved()) << at_solution.reason;

  const lmi::Variable& S1 = variable(p, "S1");
  const Eigen::SelfAdjointEigenSolver<MatrixXd> es(r.value(S1));
  ASSERT_LT(es.eigenvalues()(0), 1e-6);  // nearly singular
  const VectorXd u = es.eigenvectors().col(0);
  const double delta = 1e-10;
  set_symmetric(S1, r.value(S1) - (es.eigenvalues()(0) + delta) * u * u.transpose(), y);

  const MatrixXd moved = value(constraint(p, "S1_psd").expr, y);  // S_1 ⪰ 0
  const double rayleigh = u.dot(moved * u) / u.squaredNorm();
  EXPECT_LT(rayleigh, -0.5 * delta);  // its rounding error is ~1e-16: S_1 is indefinite
  EXPECT_GT(rayleigh, -2 * delta);
  for (const lmi::ConstraintCheck& c : lmi::check_constraints(p, y, 1e-7)) {
    if (c.relation == lmi::Relation::kPsd) {
      EXPECT_TRUE(c.satisfied) << c.name << ": the tolerance check passes every LMI";
    }
  }

  const pl::Proof proof = pl::prove_certificate(arm(), k, o, y);
  EXPECT_FALSE(proof.proved()) << proof.reason;
  EXPECT_EQ(proof.verdict, sdp::Verdict::kRefuted) << proof.reason;
  EXPECT_FALSE(proof.margin.has_value());
  EXPECT_NE(proof.reason.find("S1_psd"), std::string::npos) << proof.reason;
}

TEST(PlacementProof, PointOfTheWrongSizeIsUndecided) {
  const pl::Proof proof = pl::prove_certificate(arm(), published_gain(2), {}, VectorXd::Zero(3));
  EXPECT_EQ(proof.verdict, sdp::Verdict::kUndecided);
  EXPECT_NE(proof.reason.find("scalars"), std::string::npos) << proof.reason;
}

}  // namespace
}  // namespace delaylmi
