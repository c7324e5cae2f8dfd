// The Schur complement system of the Newton direction (ipm.hpp; the equations: ipm.cpp):
// its factorisation with the diagonal-shift recovery, the direction from it, the operator
// form of M and the iterative refinement against it, and the switch to the double-double end
// game (extended_newton.hpp).
#include <algorithm>
#include <cmath>
#include <utility>

#include "ipm.hpp"

namespace delaylmi::sdp::detail {

void GramSystem::solve(Eigen::VectorXd& d) const {
  if (dense) {
    dense->solve(d);
  } else {
    solver->solve(d);
  }
}

bool Ipm::start_end_game(int k) {
  // Typically the stall is the defect of the double-precision Newton system (see
  // extended_newton.hpp). If the double-double system is affordable the iteration goes on
  // from the best iterate with it; else the stall rules decide as before.
  ExtendedNewton ext(data_.p);
  info_.extended_work = ext.estimated_work();
  if (!(ext.estimated_work() <= s_.extended_max_work)) return false;
  schur_.extended.emplace(std::move(ext));
  // And with the NT direction: HKM's iterates on qap8 keep stalling there with steps of
  // 0.1–0.6 even with the exact system; NT's symmetric scaling converges.
  enable_nt();
  record(k, 0, 0, 0);
  restore_best();
  progress_.restart();
  return true;
}

std::optional<std::string> Ipm::factor_newton_system() {
  if (schur_.extended) {
    // The Newton system in double-double (the end game); the double M only if M is not
    // positive definite in double-double.
    const Stopwatch timer(info_.factor_seconds);
    schur_.extended_factored = schur_.extended->factor(scaling_.left(it_), scaling_.right());
  }
  if (schur_.extended_factored) return std::nullopt;  // it forms its own right-hand side
  assemble_schur_complement();
  const FactorReport fr = factor_schur_complement();
  if (fr.status != FactorStatus::kOk) {
    return "Schur complement factorisation failed: " + fr.message;
  }
  form_rhs_constants();
  return std::nullopt;
}

void Ipm::assemble_schur_complement() {
  const Stopwatch timer(info_.schur_seconds);
  schur_.assembler.assemble(scaling_.left(it_), scaling_.right(), schur_.M);
}

FactorReport Ipm::factor_schur_complement() {
  // In place (dense M: no m×m copy) until M first needs a shift; a failed in-place attempt
  // has overwritten M, so that retry assembles M again, and from then on M is factored from a
  // copy (a near-singular M tends to stay so: qap8/qap10 need 16 shifts). Only the
  // destructive path reads max M_ii beforehand; otherwise M is intact when a shift is due.
  SchurMatrix& M = schur_.M;
  SchurSolver& solver = *schur_.solver;
  const bool in_place = !schur_.shifted_before && solver.storage() == SchurStorage::kDense;
  double max_diagonal = in_place ? M.max_diagonal() : 0.0;
  FactorReport fr;
  {
    const Stopwatch timer(info_.factor_seconds);
    fr = in_place ? solver.factorize_in_place(M) : solver.factorize(M);
  }
  if (fr.status == FactorStatus::kNotPositiveDefinite && !in_place) {
    max_diagonal = M.max_diagonal();
  }
  double shift = 0;
  for (int attempt = 0; fr.status == FactorStatus::kNotPositiveDefinite && attempt < 3;
       ++attempt) {
    // Near-singular M: a documented diagonal shift, grown by 1e-14·10^(2·attempt)·max M_ii.
    const double increment =
        1e-14 * std::pow(100.0, attempt) * std::max(max_diagonal + shift, 1e-300);
    shift += increment;
    ++info_.schur_shifts;
    if (in_place && attempt == 0) {
      assemble_schur_complement();
      M.add_to_diagonal(shift);
    } else {
      M.add_to_diagonal(increment);
    }
    schur_.shifted_before = true;
    const Stopwatch timer(info_.factor_seconds);
    fr = solver.factorize(M);
  }
  return fr;
}

void Ipm::form_rhs_constants() {
  // A(X Rd Z⁻¹) (HKM) or A(W Rd W) (NT), and A(Z⁻¹): the parts of the right-hand side that
  // predictor and corrector share.
  BlockMatrix& XRdW = ws_.At;
  const BlockMatrix& left = scaling_.left(it_);
  const BlockMatrix& right = scaling_.right();
  for (std::size_t b = 0; b < data_.p.blocks.size(); ++b) {
    if (data_.is_diag(b)) {
      XRdW.blocks[b] = left.blocks[b].cwiseProduct(r_.Rd.blocks[b]).cwiseProduct(right.blocks[b]);
    } else if (schur_.pattern[b].sparse && data_.p.blocks[b].size > kSparseProductMinSize) {
      // Only A(·) of it is used: its entries on the A_i's pattern suffice.
      pattern_sym_product(left.blocks[b], r_.Rd.blocks[b], right.blocks[b], schur_.pattern[b],
                          ws_.TW[b], XRdW.blocks[b], &ws_.sparse);
    } else {
      sym_product(left.blocks[b], r_.Rd.blocks[b], right.blocks[b], ws_.TW[b], ws_.XTW[b],
                  XRdW.blocks[b], &ws_.sparse);
    }
  }
  op_.apply(XRdW, schur_.AXRdW);
  op_.apply(scaling_.Zinv, schur_.AW);
}

void Ipm::direction(double target, const NewtonDirection* pred, NewtonDirection& d) {
  const Stopwatch timer(info_.direction_seconds);
  // Right-hand side of M dy = b − target·A(W) + A(X Rd W) + A(dXp dZp W) with W = Z⁻¹ (HKM;
  // NT: A(W Rd W) and A(G K Gᵀ) with the NT scaling W, see the file comment).
  BlockMatrix& second = ws_.second;  // sym(dXp dZp W) or G K Gᵀ, corrector only
  if (pred != nullptr) {
    for (std::size_t k = 0; k < data_.p.blocks.size(); ++k) {
      if (data_.is_diag(k)) {
        second.blocks[k] = pred->dX.blocks[k].cwiseProduct(pred->dZ.blocks[k])
                               .cwiseProduct(scaling_.Zinv.blocks[k]);
      } else {
        second_order_term(k, *pred, second.blocks[k]);
      }
    }
  }
  if (schur_.extended_factored) {  // the whole system in double-double (extended_newton.hpp)
    schur_.extended->solve(scaling_.left(it_), scaling_.right(), scaling_.Zinv, it_.X, r_.Rd,
                     pred != nullptr ? &second : nullptr, target, d.dy, d.dX, d.dZ);
    return;
  }
  Eigen::VectorXd rhs = data_.p.b - target * schur_.AW + schur_.AXRdW;
  if (pred != nullptr) rhs += op_.apply(second);
  d.dy = rhs;
  schur_.solver->solve(d.dy);
  refine(rhs, d.dy);
  BlockMatrix& Atdy = ws_.At;
  op_.adjoint(d.dy, Atdy);
  d.dZ = r_.Rd;
  if (d.dX.blocks.size() != data_.p.blocks.size()) d.dX = zeros(data_.p.blocks);
  const BlockMatrix& left = scaling_.left(it_);
  const BlockMatrix& right = scaling_.right();
  for (std::size_t k = 0; k < data_.p.blocks.size(); ++k) {
    d.dZ.blocks[k] -= Atdy.blocks[k];
    const auto& X = it_.X.blocks[k];
    const auto& W = scaling_.Zinv.blocks[k];
    const auto& L = left.blocks[k];
    const auto& R = right.blocks[k];
    if (data_.is_diag(k)) {
      d.dX.blocks[k] = target * W - X - L.cwiseProduct(d.dZ.blocks[k]).cwiseProduct(R);
    } else {
      sym_product(L, d.dZ.blocks[k], R, ws_.TW[k], ws_.XTW[k], ws_.sym[k], &ws_.sparse);
      d.dX.blocks[k] = target * W - X - ws_.sym[k];
    }
    if (pred != nullptr) d.dX.blocks[k] -= second.blocks[k];
  }
}


Eigen::VectorXd Ipm::schur_operator(const Eigen::VectorXd& v) {
  BlockMatrix& T = ws_.At;
  op_.adjoint(v, T);
  const BlockMatrix& left = scaling_.left(it_);
  const BlockMatrix& right = scaling_.right();
  for (std::size_t k = 0; k < data_.p.blocks.size(); ++k) {
    const auto& L = left.blocks[k];
    const auto& R = right.blocks[k];
    if (data_.is_diag(k)) {
      T.blocks[k] = L.cwiseProduct(T.blocks[k]).cwiseProduct(R);
    } else if (schur_.pattern[k].sparse) {
      sparse_sym_product(L, T.blocks[k], R, schur_.pattern[k], ws_.TW[k], ws_.sym[k]);
      T.blocks[k].swap(ws_.sym[k]);
    } else {
      sym_product(L, T.blocks[k], R, ws_.TW[k], ws_.XTW[k], ws_.sym[k]);
      T.blocks[k].swap(ws_.sym[k]);
    }
  }
  return op_.apply(T);
}

void Ipm::refine(const Eigen::VectorXd& rhs, Eigen::VectorXd& dy) {
  // Each pass costs one operator application. The residual r = rhs − M_op dy is exactly the
  // primal residual a full step would leave. Far from the optimum a thousandth of the
  // primal tolerance is enough; near it, refine until three passes bring no improvement.
  // Far from the optimum (all residuals above 1e-3·tolerance⁻¹... i.e. measure > 1e5) the
  // rounding errors are irrelevant next to the residuals themselves: no refinement.
  if (best_.measure > 1e5) return;
  const double scale = 1 + rhs.norm();
  const double goal = best_.measure > 1e3 ? 1e-3 * s_.tol_feas_rel * (1 + data_.norm_b) : 0.0;
  Eigen::VectorXd r = rhs - schur_operator(dy);
  double best = r.norm();
  Eigen::VectorXd best_dy = dy;
  int last_improvement = 0;
  for (int it = 1; it <= 10 && it - last_improvement < 3 && best > goal &&
                   best > 1e-15 * scale;
       ++it) {
    schur_.solver->solve(r);
    dy += r;
    r = rhs - schur_operator(dy);
    const double err = r.norm();
    if (err < best) {
      best = err;
      best_dy = dy;
      last_improvement = it;
    }
  }
  dy = best_dy;
}

}  // namespace delaylmi::sdp::detail
