#pragma once
// Internal to analysis/placement: the selectors, derived rows and block formulas of
// docs/lmi-placement.md §3.1–§3.3 (direct form) and §4.1 (Finsler form), shared by the
// analysis LMI and the synthesis. Not installed; include only from analysis/placement/src.

#include <vector>

#include <Eigen/Dense>

#include <analysis/delay/bessel_legendre_functional.hpp>
#include <analysis/placement/bessel_legendre_analysis.hpp>
#include <lmi/expression.hpp>
#include <lmi/problem.hpp>
#include <lmi/solve.hpp>

namespace delaylmi::analysis::placement::detail {

using Eigen::MatrixXd;
using Eigen::VectorXd;
using lmi::Expr;

// The selectors and the derived rows of §3.1–§3.2 for one (model, k, orders, α): the segmented
// Bessel–Legendre functional of analysis/delay (z = [x; w_{j,i}], FunctionalState::kMeans) with
// the closed-loop row Ā = A E_x + b r(k).
struct Layout : delay::SegmentedLayout {
  // The closed-loop data behind Ā (§2, §3.2): Ā = A E_x + b r(k).
  MatrixXd A;             // A0 + αT I
  Index slot_f = 0;       // block of x(t − hf) in ξ (0: x(t))
  Index slot_g = 0;       // block of x(t − hg) in ξ
  double weight_f = 1;    // e^{α τf}
  double weight_g = 1;    // e^{α τg}
  bool finsler = false;   // ξ_d = [ẋ; ξ] (§4.1): every block shifted by n, Ā = E_ẋ
};

/// n × dim selector of block `block` (blocks of size n).
MatrixXd selector(Index n, Index block, Index dim);

/// The direct-form layout of §3.1–§3.2 for gain k at decay rate α.
Layout make_layout(const ScaledModel& model,
                   const VectorXd& k,
                   const LegendreOrders& orders,
                   double alpha);

/// r(k) of §3.2 (1 × dim of the direct layout L): e^{ατf} kᵀWf E_slot(f) + e^{ατg} kᵀWg E_slot(g).
/// Linear in k.
MatrixXd velocity_row(const ScaledModel& model, const Layout& L, const VectorXd& k);

/// dim × (dim + n): ξ = pad · ξ_d for ξ_d = [ẋ; ξ].
MatrixXd finsler_pad(const Layout& L);

/// §4.1: the layout over ξ_d = [ẋ; ξ], in which Φ_d (assemble_phi) is Φ with Ā replaced by the
/// selector E_ẋ; independent of k.
Layout finsler_layout(const Layout& L);

/// Ad = [−I, Ā] = Ā·pad − E_ẋ (n × dim_d): Ad ξ_d = 0 is ẋ = Ā ξ.
MatrixXd finsler_constraint(const Layout& L);

// Φ of §3.3 and Ppos, for M = lmi::Expr (the SDP) or MatrixXd (the a-posteriori check): the
// functional's (analysis/delay/bessel_legendre_functional.hpp).
using delay::assemble_phi;
using delay::assemble_ppos;

/// The variables of the normalised margin SDP of §3.4.
struct MarginVariables {
  lmi::Variable P, t;
  std::vector<lmi::Variable> S, R;
};
MarginVariables add_margin_variables(lmi::Problem& p, const Layout& L);

/// The indices (in Problem::constraints()) of the conditions of the theorem among the
/// constraints of §3.4: "phi" (t I − Φ ⪰ 0), "ppos" (Ppos + t I ⪰ 0) and S_j, R_j ⪰ 0.
struct MarginConstraints {
  std::size_t phi = 0;
  std::size_t ppos = 0;
  std::vector<std::size_t> psd;
};

/// §3.4 on layout L: t I − (Φ + slack) ⪰ 0, Ppos + t I ⪰ 0, tr(Ppos) = dim(Ppos), S_j, R_j ⪰ 0,
/// trace caps, t ≥ t_lower_bound, minimise t. `slack` (may be null) is He(Y Ad) in the Finsler
/// form.
MarginConstraints add_margin_constraints(lmi::Problem& p,
                                         const Layout& L,
                                         const MarginVariables& v,
                                         const Expr* slack,
                                         const AnalysisOptions& o);

/// The proof of §3.5 (Proof) at the point y (all scalars of p) with t = y_t: λmin(tI − Φ) > t,
/// λmin(Ppos + tI) > t and S_j, R_j ⪰ 0 for the exact matrices of p's constraints `c` at y.
Proof prove(const lmi::Problem& p,
            const MarginConstraints& c,
            const Eigen::VectorXd& y,
            const lmi::Variable& t,
            const sdp::ProofOptions& options);

/// The report of a solved margin SDP on layout L: status, message, size, μ = −t, P, S_j, R_j
/// (no certificate: the caller rebuilds it for its form).
AnalysisReport margin_report(const lmi::Result& r,
                             const Layout& L,
                             const MarginVariables& v,
                             const AnalysisOptions& o);

void validate(const ScaledModel& model, const VectorXd& k, const AnalysisOptions& o);

/// The PSD projection of the symmetric part of X; `clipped` becomes min(clipped, λmin(X)).
MatrixXd psd_projection(const MatrixXd& X, double& clipped);

/// §3.5 from assembled matrices: λmax(phi) < −rel·s and λmin(ppos) > rel·s.
Certificate certify_matrices(MatrixXd phi, MatrixXd ppos, double clipped, double rel_tol);

/// §3.5: rebuild Φ and Ppos of layout L (direct or Finsler) from P and the PSD projections of
/// S_j, R_j; for the Finsler layout `slack` = He(Y Ad) is added to Φ_d.
Certificate certify(const Layout& L,
                    const MatrixXd& P,
                    const std::vector<MatrixXd>& S,
                    const std::vector<MatrixXd>& R,
                    double rel_tol,
                    const MatrixXd* slack = nullptr);

}  // namespace delaylmi::analysis::placement::detail
