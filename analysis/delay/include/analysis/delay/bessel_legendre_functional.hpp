#pragma once
/// \file
/// The segmented Bessel–Legendre Lyapunov–Krasovskii functional for discrete delays
/// 0 < η_1 < … < η_m, the one implementation behind the hierarchy of one or several delays
/// (bessel_legendre_hierarchy.hpp) and the flexible arm's analysis and synthesis
/// (analysis/placement, docs/lmi-placement.md §3). With η_0 = 0, δ_j = η_j − η_{j−1} and the
/// order N_j of segment j, the state of the LMI is
///   ξ = [x(t); x(t−η_1); …; x(t−η_m); w_{1,0}; …; w_{1,N_1−1}; …; w_{m,0}; …; w_{m,N_m−1}],
///   w_{j,i} = (1/δ_j) ∫_{t−η_j}^{t−η_{j−1}} ℒ_i((s − t + η_j)/δ_j) x(s) ds
/// (ℒ_i the shifted Legendre polynomials on [0, 1]), and the functional
///   V = zᵀ P z + Σ_j ∫_{t−η_j}^{t−η_{j−1}} xᵀ S_j x ds + Σ_j δ_j ∫_{−η_j}^{−η_{j−1}} ∫_{t+θ}^t ẋᵀ R_j ẋ ds dθ,
/// z = [x; Ω_{j,i}] with Ω_{j,i} = δ_j w_{j,i} (FunctionalState::kIntegrals, Seuret & Gouaisbaut
/// 2015, Theorem 1) or z = [x; w_{j,i}] (kMeans, docs/lmi-placement.md). With ẋ = Ā ξ its
/// derivative is bounded by ξᵀ Φ ξ with (Bessel–Legendre inequality on each segment)
///   Φ = He(Hᵀ P G) + Σ_j (E_{j−1}ᵀ S_j E_{j−1} − E_jᵀ S_j E_j)
///       + Σ_j δ_j² Āᵀ R_j Ā − Σ_j Σ_{i=0}^{N_j} (2i+1) F_{j,i}ᵀ R_j F_{j,i},            (Φ)
///   F_{j,i} = E_{j−1} − (−1)^i E_j − Σ_{p<i} (2p+1)(1 − (−1)^{i+p}) W_{j,p},                (F)
/// z = H ξ, ż = G ξ: H = [E_0; s_j W_{j,i}], G = [Ā; (s_j/δ_j) F_{j,i}], s_j = δ_j (kIntegrals)
/// or 1 (kMeans), since δ_j ẇ_{j,i} = F_{j,i} ξ. For one segment and kIntegrals these are the
/// paper's G_N(h) (= H), H_N (= G), Γ_N(i) (= F_{1,i}) and F_0 (= Ā). The positivity of V follows
/// from P ≻ 0 and S_j, R_j ≻ 0, or (the weaker condition used by the placement analysis) from
///   Ppos = P + blkdiag(0_n, ⊕_j ⊕_{i<N_j} (2i+1) (δ_j/s_j²) S_j) ≻ 0 and S_j, R_j ⪰ 0.     (Ppos)

#include <vector>

#include <Eigen/Core>

namespace delaylmi::analysis::delay {

/// The integral state z of the functional.
enum class FunctionalState {
  kIntegrals,  // z = [x; Ω_{j,i}]: Seuret & Gouaisbaut's x_N
  kMeans,      // z = [x; w_{j,i}] = [x; Ω_{j,i}/δ_j]
};

/// The selectors and rows of the functional for n states, segments and orders.
struct SegmentedLayout {
  using Index = Eigen::Index;
  using MatrixXd = Eigen::MatrixXd;
  FunctionalState state = FunctionalState::kIntegrals;
  Index n = 0;                           // states
  Index m = 0;                           // segments
  Index dim = 0;                         // dim ξ = n(1 + m + Σ N_j)
  Index pdim = 0;                        // dim z = dim P = n(1 + Σ N_j)
  std::vector<double> ends;              // η_1 < … < η_m
  std::vector<double> delta;             // δ_j
  std::vector<int> order;                // N_j
  std::vector<MatrixXd> E;               // E[0] = x(t), E[j] = x(t − η_j): n × dim
  std::vector<std::vector<MatrixXd>> W;  // W[j][i] = w_{j+1,i}: n × dim
  std::vector<std::vector<MatrixXd>> U;  // U[j][i]: the block of w_{j+1,i} (or Ω) in z, n × pdim
  MatrixXd Ux;                           // the block of x in z, n × pdim
  std::vector<std::vector<MatrixXd>> F;  // F[j][i] = F_{j+1,i} of (F), i = 0..N_j
  MatrixXd H;                            // z = H ξ
  MatrixXd Abar;                         // ẋ = Ā ξ (set by with_dynamics)
  MatrixXd G;                            // ż = G ξ (set by with_dynamics)

  /// The block of x(t − h) in ξ: 0 for h ≤ 0, j for h = η_j (relative 1e-12); −1 otherwise.
  [[nodiscard]] Index slot(double h) const;
  /// s_j of the file comment: the scale of segment j's integrals in z.
  [[nodiscard]] double state_scale(Index j) const;
};

/// The sorted distinct positive values of `delays` (values within 1e-12 relative merged, values
/// ≤ 0 dropped): the segment ends η_j.
[[nodiscard]] std::vector<double> segment_ends(std::vector<double> delays);

/// The layout of segments ending at `ends` (strictly increasing, > 0) with orders `orders`
/// (one per segment, 0..8) for n states; Ā and G are left empty (with_dynamics sets them).
/// Throws std::invalid_argument for sizes or values out of range.
[[nodiscard]] SegmentedLayout segmented_layout(Eigen::Index n, const std::vector<double>& ends,
                                               const std::vector<int>& orders,
                                               FunctionalState state);

/// Sets Ā (n × dim) and G = [Ā; (s_j/δ_j) F_{j,i}].
void with_dynamics(SegmentedLayout& L, const Eigen::MatrixXd& Abar);

/// Φ of (Φ) for M = lmi::Expr (the SDP) or Eigen::MatrixXd (an a-posteriori check); `He` is
/// found by argument-dependent lookup for lmi::Expr and given below for matrices.
inline Eigen::MatrixXd He(const Eigen::MatrixXd& X) { return X + X.transpose(); }

/// The block diagonal of matrices (lmi::block_diagonal is the one for lmi::Expr).
[[nodiscard]] Eigen::MatrixXd block_diagonal(const std::vector<Eigen::MatrixXd>& blocks);

/// Γ_jᵀ R_{N,j} Γ_j with Γ_j = [F_{j,0}; …; F_{j,N_j}] and R_{N,j} = diag(R_j, 3R_j, …,
/// (2N_j+1)R_j): the Bessel–Legendre inequality of segment j.
template <class M>
M bessel_legendre_term(const SegmentedLayout& L, Eigen::Index j, const M& Rj) {
  const auto ju = static_cast<std::size_t>(j);
  const Eigen::Index k = L.order[ju] + 1;
  Eigen::MatrixXd Gamma(k * L.n, L.dim);
  std::vector<M> rn;
  for (Eigen::Index i = 0; i < k; ++i) {
    Gamma.middleRows(i * L.n, L.n) = L.F[ju][static_cast<std::size_t>(i)];
    rn.push_back((2.0 * static_cast<double>(i) + 1) * Rj);
  }
  return M(Eigen::MatrixXd(Gamma.transpose()) * block_diagonal(rn) * Gamma);
}

template <class M>
M assemble_phi(const SegmentedLayout& L, const M& P, const std::vector<M>& S,
               const std::vector<M>& R) {
  using Eigen::MatrixXd;
  // (Φ) term by term in the paper's grouping: He(Hᵀ P G), the S_j, the R_j, the inequality.
  M phi = He(M(MatrixXd(L.H.transpose()) * P * L.G));
  for (Eigen::Index j = 0; j < L.m; ++j) {
    const auto ju = static_cast<std::size_t>(j);
    const MatrixXd& Ea = L.E[ju];
    const MatrixXd& Eb = L.E[ju + 1];
    phi = phi + (M(MatrixXd(Ea.transpose()) * S[ju] * Ea) - M(MatrixXd(Eb.transpose()) * S[ju] * Eb));
  }
  for (Eigen::Index j = 0; j < L.m; ++j) {
    const double d = L.delta[static_cast<std::size_t>(j)];
    phi = phi + (d * d) * M(MatrixXd(L.Abar.transpose()) * R[static_cast<std::size_t>(j)] * L.Abar);
  }
  for (Eigen::Index j = 0; j < L.m; ++j) {
    phi = phi - bessel_legendre_term(L, j, R[static_cast<std::size_t>(j)]);
  }
  return phi;
}

/// Ppos of (Ppos).
template <class M>
M assemble_ppos(const SegmentedLayout& L, const M& P, const std::vector<M>& S) {
  using Eigen::MatrixXd;
  M ppos = P;
  for (Eigen::Index j = 0; j < L.m; ++j) {
    const auto ju = static_cast<std::size_t>(j);
    const double s = L.state_scale(j);
    for (int i = 0; i < L.order[ju]; ++i) {
      const MatrixXd& Ui = L.U[ju][static_cast<std::size_t>(i)];
      const MatrixXd UiT = Ui.transpose();
      ppos += M(UiT * (((2.0 * i + 1.0) * L.delta[ju] / (s * s)) * S[ju]) * Ui);
    }
  }
  return ppos;
}

}  // namespace delaylmi::analysis::delay
