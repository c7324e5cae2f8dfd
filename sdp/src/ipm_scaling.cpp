// Cholesky factors of X and Z, the scaling of the direction and the corrector's second-order
// term (ipm.hpp; the equations: ipm.cpp).
#include <algorithm>
#include <cmath>

#include "ipm.hpp"

namespace delaylmi::sdp::detail {

bool Ipm::factor_cones() {
  const Stopwatch timer(info_.cone_seconds);
  const bool reuse = scaling_.factored;  // the same matrices, factored by the same code
  scaling_.factored = false;
  for (std::size_t k = 0; k < data_.p.blocks.size(); ++k) {
    if (data_.is_diag(k)) {
      if (!(it_.X.blocks[k].minCoeff() > 0) || !(it_.Z.blocks[k].minCoeff() > 0)) return false;
      scaling_.Zinv.blocks[k] = it_.Z.blocks[k].cwiseInverse();
      if (scaling_.nt) scaling_.nts.W.blocks[k] = it_.X.blocks[k].cwiseProduct(scaling_.Zinv.blocks[k]).cwiseSqrt();
      continue;
    }
    if (!reuse) {
      scaling_.chol_X[k].compute(it_.X.blocks[k]);
      scaling_.chol_Z[k].compute(it_.Z.blocks[k]);
    }
    if (scaling_.chol_X[k].info() != Eigen::Success || scaling_.chol_Z[k].info() != Eigen::Success) return false;
    if (!inverse_from_factor(scaling_.chol_Z[k], scaling_.Zinv.blocks[k])) return false;
    if (scaling_.nt && !nt_scaling(k)) return false;
  }
  return true;
}

bool Ipm::nt_scaling(std::size_t k) {
  Eigen::MatrixXd& Lx = scaling_.nts.ws1[k];
  Eigen::MatrixXd& B = scaling_.nts.ws2[k];
  Lx = scaling_.chol_X[k].matrixL();
  B.noalias() = scaling_.chol_Z[k].matrixU() * Lx;  // Lzᵀ Lx
  Eigen::MatrixXd& T = scaling_.nts.G[k];            // Lxᵀ Z Lx = Bᵀ B, exactly symmetric
  T.setZero(B.cols(), B.cols());
  T.selfadjointView<Eigen::Lower>().rankUpdate(B.transpose());
  auto& eig = scaling_.nts.eig[k];
  eig.compute(T.selfadjointView<Eigen::Lower>());
  if (eig.info() != Eigen::Success) return false;
  const Eigen::VectorXd& lambda = eig.eigenvalues();
  if (!(lambda.minCoeff() > 0) || !std::isfinite(lambda.maxCoeff())) return false;
  Eigen::VectorXd& d = scaling_.nts.d[k];
  d = lambda.cwiseSqrt();
  const Eigen::VectorXd root_d = d.cwiseSqrt();
  const Eigen::MatrixXd& Q = eig.eigenvectors();
  Eigen::MatrixXd& G = scaling_.nts.G[k];
  G.noalias() = scaling_.chol_X[k].matrixL() * Q;
  G = G * root_d.cwiseInverse().asDiagonal();  // G = Lx Q D^(−1/2)
  B = Q;
  scaling_.chol_X[k].matrixU().solveInPlace(B);       // Lx⁻ᵀ Q
  scaling_.nts.Ginv[k].noalias() = root_d.asDiagonal() * B.transpose();  // G⁻¹ = D^(1/2) Qᵀ Lx⁻¹
  Eigen::MatrixXd& W = scaling_.nts.W.blocks[k];
  W.setZero(G.rows(), G.rows());
  W.selfadjointView<Eigen::Lower>().rankUpdate(G);  // W = G Gᵀ
  W.triangularView<Eigen::StrictlyUpper>() = W.transpose();
  return W.allFinite() && scaling_.nts.Ginv[k].allFinite();
}

void Ipm::second_order_term(std::size_t k, const NewtonDirection& pred, Eigen::MatrixXd& out) {
  const auto& dX = pred.dX.blocks[k];
  const auto& dZ = pred.dZ.blocks[k];
  if (!scaling_.nt) {
    sym_product(dX, dZ, scaling_.Zinv.blocks[k], ws_.TW[k], ws_.XTW[k], out, &ws_.sparse);
    return;
  }
  const auto& G = scaling_.nts.G[k];
  const auto& Gi = scaling_.nts.Ginv[k];
  const auto& d = scaling_.nts.d[k];
  Eigen::MatrixXd& A = scaling_.nts.ws1[k];
  Eigen::MatrixXd& B = scaling_.nts.ws2[k];
  Eigen::MatrixXd& Xs = ws_.TW[k];
  Eigen::MatrixXd& Zs = ws_.XTW[k];
  A.noalias() = Gi * dX;
  Xs.noalias() = A * Gi.transpose();  // G⁻¹ dXp G⁻ᵀ
  A.noalias() = G.transpose() * dZ;
  Zs.noalias() = A * G;               // Gᵀ dZp G
  B.noalias() = Xs * Zs;
  const Index n = B.rows();
  for (Index j = 0; j < n; ++j) {     // K = L_D⁻¹(sym(B)), K_ij = (B_ij + B_ji)/(d_i + d_j)
    for (Index i = j; i < n; ++i) {
      const double v = (B(i, j) + B(j, i)) / (d[i] + d[j]);
      Xs(i, j) = v;
      Xs(j, i) = v;
    }
  }
  A.noalias() = G * Xs;
  B.noalias() = A * G.transpose();    // G K Gᵀ
  out = sym(B);
}

}  // namespace delaylmi::sdp::detail
