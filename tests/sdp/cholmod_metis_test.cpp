// CHOLMOD's METIS ordering. With the static CHOLMOD, METIS is not linked but opened on first
// use by external/metis_on_demand.cpp; this test is the one place that forces that path (the
// solver's own CHOLMOD analyses take AMD unless its fill is high), so a broken forwarding or a
// library that cannot be opened fails here: cholmod_analyze with METIS as the only method
// returns no factor.
#include <cmath>

#include <gtest/gtest.h>

#include <cholmod.h>

namespace delaylmi {
namespace {

TEST(CholmodMetis, NestedDissectionOrderingFactorsAGridLaplacian) {
  cholmod_common c;
  cholmod_start(&c);
  c.nmethods = 1;
  c.method[0].ordering = CHOLMOD_METIS;
  c.print = 0;

  // 5-point Laplacian on a k×k grid plus the identity (lower triangle): SPD.
  const int k = 40;
  const int n = k * k;
  cholmod_triplet* t = cholmod_allocate_triplet(n, n, 3 * static_cast<std::size_t>(n), -1,
                                                CHOLMOD_REAL, &c);
  ASSERT_NE(t, nullptr);
  auto* ti = static_cast<int*>(t->i);
  auto* tj = static_cast<int*>(t->j);
  auto* tx = static_cast<double*>(t->x);
  std::size_t nz = 0;
  auto add = [&](int i, int j, double v) {
    ti[nz] = i;
    tj[nz] = j;
    tx[nz] = v;
    ++nz;
  };
  for (int r = 0; r < k; ++r) {
    for (int s = 0; s < k; ++s) {
      const int v = r * k + s;
      add(v, v, 5.0);
      if (s + 1 < k) add(v + 1, v, -1.0);
      if (r + 1 < k) add(v + k, v, -1.0);
    }
  }
  t->nnz = nz;
  cholmod_sparse* a = cholmod_triplet_to_sparse(t, 0, &c);
  ASSERT_NE(a, nullptr);

  cholmod_factor* l = cholmod_analyze(a, &c);
  ASSERT_NE(l, nullptr) << "cholmod_analyze with METIS failed, status " << c.status;
  EXPECT_EQ(c.status, CHOLMOD_OK);
  EXPECT_EQ(l->ordering, CHOLMOD_METIS);
  // Nested dissection on a 40×40 grid: far less fill than the banded natural order (k·n).
  EXPECT_LT(c.lnz, 0.5 * static_cast<double>(k) * n);

  ASSERT_TRUE(cholmod_factorize(a, l, &c));
  EXPECT_EQ(c.status, CHOLMOD_OK);
  cholmod_dense* b = cholmod_ones(n, 1, CHOLMOD_REAL, &c);
  cholmod_dense* x = cholmod_solve(CHOLMOD_A, l, b, &c);
  ASSERT_NE(x, nullptr);
  // r = b − A x
  double alpha[2] = {-1.0, 0.0};
  double beta[2] = {1.0, 0.0};
  cholmod_dense* r = cholmod_copy_dense(b, &c);
  cholmod_sdmult(a, 0, alpha, beta, x, r, &c);
  EXPECT_LT(cholmod_norm_dense(r, 0, &c), 1e-12);

  cholmod_free_dense(&r, &c);
  cholmod_free_dense(&x, &c);
  cholmod_free_dense(&b, &c);
  cholmod_free_factor(&l, &c);
  cholmod_free_sparse(&a, &c);
  cholmod_free_triplet(&t, &c);
  cholmod_finish(&c);
}

}  // namespace
}  // namespace delaylmi
