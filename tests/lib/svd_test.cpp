// Tests of optri/svd.h: the Jacobi SVD, the rank-k pseudo-inverse and the
// symmetric eigen-decomposition.  The oracle throughout is Eigen
// (JacobiSVD, SelfAdjointEigenSolver, CompleteOrthogonalDecomposition),
// never the code under test.  Fixed seeds; every tolerance states its
// margin over the worst error measured when the test was written.

#include <Eigen/Dense>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

// After the C++ headers: check.h defines a macro `fail` that breaks
// std::basic_ios::fail() in <ios> if it comes first.
#include <check.h>

#include "optri/status.h"
#include "optri/svd.h"
#include "svd_work.h"

namespace
{

using RowMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using Eigen::MatrixXd;
using Eigen::VectorXd;

// Measured worst errors (all cases below) were 4.6e-15 for singular values
// relative to s_1, 4.3e-15 for reconstruction, 1.4e-14 for orthogonality at
// 16x16: the bounds leave a margin of 20x or more.
const double kSvTol = 1e-13;   // |s_i - s_i(Eigen)| / s_1
const double kRecTol = 1e-12;  // ||A - U S V^T||_F / ||A||_F
const double kOrthTol = 1e-12; // ||Q^T Q - I||_F

RowMat randn(std::mt19937_64 &rng, int m, int n)
{
    std::normal_distribution<double> dist(0.0, 1.0);
    RowMat a(m, n);
    for (int i = 0; i < m; ++i) {
        for (int j = 0; j < n; ++j) {
            a(i, j) = dist(rng);
        }
    }
    return a;
}

// Haar-ish random orthogonal matrix: Q of the QR of a Gaussian matrix.
MatrixXd random_orthogonal(std::mt19937_64 &rng, int n)
{
    MatrixXd g = randn(rng, n, n);
    Eigen::HouseholderQR<MatrixXd> qr(g);
    return qr.householderQ();
}

// m x n matrix with the given singular values (length min(m, n)).
RowMat with_singular_values(std::mt19937_64 &rng, int m, int n, const VectorXd &s)
{
    const int k = static_cast<int>(s.size());
    MatrixXd u = random_orthogonal(rng, m).leftCols(k);
    MatrixXd v = random_orthogonal(rng, n).leftCols(k);
    return u * s.asDiagonal() * v.transpose();
}

// Singular values logarithmically spaced from 1 down to 1/cond.
VectorXd log_spaced(int k, double cond)
{
    VectorXd s(k);
    for (int i = 0; i < k; ++i) {
        s(i) = k == 1 ? 1.0 : std::pow(cond, -static_cast<double>(i) / (k - 1));
    }
    return s;
}

struct Svd {
    RowMat U, V;
    VectorXd S;
    optri_status_t status;
};

Svd run_svd(const RowMat &a)
{
    const int m = static_cast<int>(a.rows()), n = static_cast<int>(a.cols());
    const int k = m < n ? m : n;
    Svd r;
    r.U = RowMat::Constant(m, k, 12345.0);
    r.V = RowMat::Constant(n, k, 12345.0);
    r.S = VectorXd::Constant(k, 12345.0);
    r.status = optri_svd(m, n, a.data(), r.U.data(), r.S.data(), r.V.data());
    return r;
}

double orth_error(const RowMat &q)
{
    const auto k = q.cols();
    return (q.transpose() * q - MatrixXd::Identity(k, k)).norm();
}

VectorXd eigen_singular_values(const RowMat &a)
{
    Eigen::JacobiSVD<MatrixXd> svd(a);
    return svd.singularValues();
}

// The full contract of one SVD call against Eigen: status, order and sign
// of S, the singular values themselves, the factorisation, orthonormality.
void check_svd_against_eigen(const RowMat &a, const char *what)
{
    Svd r = run_svd(a);
    ck_assert_msg(r.status == OPTRI_OK, "%s: status %s", what, optri_status_str(r.status));
    const VectorXd ref = eigen_singular_values(a);
    const double s1 = ref(0) > 0.0 ? ref(0) : 1.0;
    for (int i = 0; i < r.S.size(); ++i) {
        ck_assert_msg(r.S(i) >= 0.0, "%s: S[%d] = %g is negative", what, i, r.S(i));
        if (i > 0) {
            ck_assert_msg(r.S(i) <= r.S(i - 1), "%s: S[%d] = %.17g > S[%d] = %.17g", what, i,
                          r.S(i), i - 1, r.S(i - 1));
        }
        const double err = std::fabs(r.S(i) - ref(i)) / s1;
        ck_assert_msg(err <= kSvTol, "%s: S[%d] = %.17g, Eigen %.17g (rel. err %.3g)", what, i,
                      r.S(i), ref(i), err);
    }
    const double na = a.norm() > 0.0 ? a.norm() : 1.0;
    const double rec = (a - r.U * r.S.asDiagonal() * r.V.transpose()).norm() / na;
    ck_assert_msg(rec <= kRecTol, "%s: ||A - U S V^T|| / ||A|| = %.3g", what, rec);
    const double ou = orth_error(r.U), ov = orth_error(r.V);
    ck_assert_msg(ou <= kOrthTol, "%s: ||U^T U - I|| = %.3g", what, ou);
    ck_assert_msg(ov <= kOrthTol, "%s: ||V^T V - I|| = %.3g", what, ov);
}

bool all_nan(const double *x, int count)
{
    for (int i = 0; i < count; ++i) {
        if (!std::isnan(x[i])) {
            return false;
        }
    }
    return true;
}

} // namespace

// ---- optri_svd: agreement with Eigen ------------------------------------

START_TEST(svd_matches_eigen_on_random_9x9)
{
    std::mt19937_64 rng(20240101);
    for (int t = 0; t < 300; ++t) {
        check_svd_against_eigen(randn(rng, 9, 9), "random 9x9");
    }
}
END_TEST

START_TEST(svd_reconstructs_rank_deficient_9x9)
{
    std::mt19937_64 rng(777);
    const int ranks[] = {3, 6};
    for (int rank : ranks) {
        for (int t = 0; t < 200; ++t) {
            RowMat a = randn(rng, 9, rank) * randn(rng, rank, 9);
            check_svd_against_eigen(a, rank == 3 ? "rank-3 9x9" : "rank-6 9x9");
            // The trailing singular values are rounding noise, and must be
            // reported as such rather than as anything of the size of s_1.
            Svd r = run_svd(a);
            for (int i = rank; i < 9; ++i) {
                ck_assert_msg(r.S(i) <= 1e-14 * r.S(0), "rank %d: S[%d]/S[0] = %.3g", rank, i,
                              r.S(i) / r.S(0));
            }
            ck_assert_msg(r.S(rank - 1) > 1e-6 * r.S(0), "rank %d: S[%d] lost", rank, rank - 1);
        }
    }
    // The paper's matrix: C = J J^T with J 9x6 has rank 6.
    for (int t = 0; t < 200; ++t) {
        RowMat j = randn(rng, 9, 6);
        check_svd_against_eigen(j * j.transpose(), "J J^T");
    }
}
END_TEST

START_TEST(svd_handles_ill_conditioned_9x9)
{
    std::mt19937_64 rng(4242);
    const double conds[] = {1e10, 1e12, 1e14, 1e16, 1e20};
    for (double cond : conds) {
        for (int t = 0; t < 100; ++t) {
            const VectorXd s = log_spaced(9, cond);
            RowMat a = with_singular_values(rng, 9, 9, s);
            check_svd_against_eigen(a, "ill-conditioned 9x9");
            // Second oracle: the values the matrix was built from, which
            // rounding in the construction perturbs by ~eps * s_1.
            Svd r = run_svd(a);
            for (int i = 0; i < 9; ++i) {
                ck_assert_msg(std::fabs(r.S(i) - s(i)) <= kSvTol,
                              "cond %g: S[%d] = %.17g, built %.17g", cond, i, r.S(i), s(i));
            }
        }
    }
    // Graded columns: B D with B well conditioned and D spanning 1e-15.
    for (int t = 0; t < 100; ++t) {
        RowMat a = randn(rng, 9, 9);
        for (int j = 0; j < 9; ++j) {
            a.col(j) *= std::pow(10.0, -15.0 * j / 8.0);
        }
        check_svd_against_eigen(a, "graded 9x9");
    }
}
END_TEST

START_TEST(svd_matches_eigen_on_non_square_sizes)
{
    std::mt19937_64 rng(99);
    const int sizes[][2] = {{9, 6},  {6, 9},  {6, 4},  {4, 3}, {3, 4}, {16, 16}, {16, 9},
                            {9, 16}, {16, 1}, {1, 16}, {1, 1}, {2, 2}, {2, 1},   {5, 5}};
    for (const auto &mn : sizes) {
        for (int t = 0; t < 50; ++t) {
            check_svd_against_eigen(randn(rng, mn[0], mn[1]), "random non-square");
            const int k = mn[0] < mn[1] ? mn[0] : mn[1];
            if (k >= 3) {
                RowMat low = randn(rng, mn[0], 2) * randn(rng, 2, mn[1]);
                check_svd_against_eigen(low, "rank-2 non-square");
                RowMat ill = with_singular_values(rng, mn[0], mn[1], log_spaced(k, 1e12));
                check_svd_against_eigen(ill, "ill-conditioned non-square");
            }
        }
    }
}
END_TEST

/* The sizes the n-view paths use at full capacity: the DLT of
 * OPTRI_MAX_VIEWS views (2n x 4) and the 2n x 2n triangular factor of the
 * stacked trilinear Jacobian, of rank 2n - 3 near the variety. */
START_TEST(svd_matches_eigen_at_the_largest_sizes)
{
    std::mt19937_64 rng(2718);
    const int M = OPTRI_SVD_MAX;
    const int sizes[][2] = {{M, M}, {M, 4}, {4, M}, {M, M - 3}};
    for (const auto &mn : sizes) {
        for (int t = 0; t < 20; ++t) {
            check_svd_against_eigen(randn(rng, mn[0], mn[1]), "random, largest size");
            const int k = mn[0] < mn[1] ? mn[0] : mn[1];
            if (k > 3) {
                RowMat low = randn(rng, mn[0], k - 3) * randn(rng, k - 3, mn[1]);
                check_svd_against_eigen(low, "rank k - 3, largest size");
                RowMat ill = with_singular_values(rng, mn[0], mn[1], log_spaced(k, 1e12));
                check_svd_against_eigen(ill, "ill-conditioned, largest size");
            }
        }
    }
}
END_TEST

START_TEST(svd9_factors_9x9_like_eigen)
{
    std::mt19937_64 rng(9);
    for (int t = 0; t < 50; ++t) {
        RowMat a = randn(rng, 9, 9);
        double A[9][9], U[9][9], S[9], V[9][9];
        std::memcpy(A, a.data(), sizeof A);
        ck_assert_int_eq(optri_svd9(A, U, S, V), OPTRI_OK);
        Eigen::Map<RowMat> u(&U[0][0], 9, 9), v(&V[0][0], 9, 9);
        Eigen::Map<VectorXd> s(S, 9);
        const VectorXd ref = eigen_singular_values(a);
        ck_assert_msg((s - ref).cwiseAbs().maxCoeff() <= kSvTol * ref(0), "svd9 S differs");
        ck_assert_msg((a - u * s.asDiagonal() * v.transpose()).norm() <= kRecTol * a.norm(),
                      "svd9 does not reconstruct A");
        ck_assert_msg(orth_error(u) <= kOrthTol && orth_error(v) <= kOrthTol,
                      "svd9 vectors not orthonormal");
    }
}
END_TEST

START_TEST(svd_vectors_match_eigen_for_distinct_singular_values)
{
    // With singular values 1 apart the singular vectors are determined to
    // ~eps (up to sign), so they can be compared one by one.
    std::mt19937_64 rng(31337);
    const int sizes[][2] = {{9, 9}, {9, 6}, {4, 7}};
    for (const auto &mn : sizes) {
        const int m = mn[0], n = mn[1], k = m < n ? m : n;
        VectorXd s(k);
        for (int i = 0; i < k; ++i) {
            s(i) = k - i;
        }
        for (int t = 0; t < 20; ++t) {
            RowMat a = with_singular_values(rng, m, n, s);
            Svd r = run_svd(a);
            Eigen::JacobiSVD<MatrixXd> ref(a, Eigen::ComputeThinU | Eigen::ComputeThinV);
            for (int i = 0; i < k; ++i) {
                const double cu = std::fabs(r.U.col(i).dot(ref.matrixU().col(i)));
                const double cv = std::fabs(r.V.col(i).dot(ref.matrixV().col(i)));
                ck_assert_msg(std::fabs(cu - 1.0) <= 1e-12, "%dx%d: |u_%d . u_eigen| = %.17g", m, n,
                              i, cu);
                ck_assert_msg(std::fabs(cv - 1.0) <= 1e-12, "%dx%d: |v_%d . v_eigen| = %.17g", m, n,
                              i, cv);
            }
        }
    }
}
END_TEST

START_TEST(svd_gives_small_singular_values_of_graded_matrix_to_relative_accuracy)
{
    // A = B D with B well conditioned and D = diag(2^-6j) (exact powers of
    // two down to 2^-48): the smallest singular value, ~1e-15 * s_1, is
    // determined to relative accuracy ~cond(B) eps by the data, and one-sided
    // Jacobi with a relative stopping test delivers that (Demmel & Veselic).
    // An absolute test like Eigen's gets it only to ~eps * s_1, i.e. with
    // 10% error.  Oracle: s_min(A) = 1 / s_max(A^-1), A^-1 = D^-1 B^-1, whose
    // largest singular value Eigen does get to relative accuracy.
    std::mt19937_64 rng(48);
    VectorXd sb(9);
    sb << 3.0, 2.8, 2.5, 2.2, 2.0, 1.7, 1.4, 1.2, 1.0;
    for (int t = 0; t < 50; ++t) {
        RowMat b = with_singular_values(rng, 9, 9, sb);
        RowMat a = b, dinv_binv = b.inverse();
        for (int j = 0; j < 9; ++j) {
            a.col(j) *= std::ldexp(1.0, -6 * j);
            dinv_binv.row(j) *= std::ldexp(1.0, 6 * j);
        }
        const double smin = 1.0 / eigen_singular_values(dinv_binv)(0);
        Svd r = run_svd(a);
        ck_assert_int_eq(r.status, OPTRI_OK);
        const double err = std::fabs(r.S(8) - smin) / smin;
        ck_assert_msg(err <= 1e-11, "s_min = %.17g, oracle %.17g (rel. err %.3g)", r.S(8), smin,
                      err);
        ck_assert_msg(orth_error(r.U) <= kOrthTol, "U not orthonormal: %.3g", orth_error(r.U));
    }
}
END_TEST

// ---- optri_svd: order, zeros, scale --------------------------------------

START_TEST(svd_sorts_orthogonal_columns_descending)
{
    // Orthogonal columns need no rotation at all, so only the final sort
    // can put diag(1, -2, ..., +-9) in order; signs go into U or V.
    RowMat a = RowMat::Zero(9, 9);
    for (int i = 0; i < 9; ++i) {
        a(i, i) = (i % 2 ? -1.0 : 1.0) * (i + 1);
    }
    Svd r = run_svd(a);
    ck_assert_int_eq(r.status, OPTRI_OK);
    for (int i = 0; i < 9; ++i) {
        ck_assert_msg(r.S(i) == 9.0 - i, "S[%d] = %.17g, want %d", i, r.S(i), 9 - i);
    }
    check_svd_against_eigen(a, "signed diagonal");
    // A permuted, scaled identity pattern in a wide matrix.
    RowMat w = RowMat::Zero(3, 5);
    w(0, 4) = 0.5;
    w(1, 0) = -7.0;
    w(2, 2) = 3.0;
    check_svd_against_eigen(w, "wide sparse");
}
END_TEST

START_TEST(svd_of_zero_matrix_is_zero_with_orthonormal_vectors)
{
    const int sizes[][2] = {{9, 9}, {4, 3}, {3, 4}, {1, 1}, {16, 16}};
    for (const auto &mn : sizes) {
        RowMat a = RowMat::Zero(mn[0], mn[1]);
        Svd r = run_svd(a);
        ck_assert_int_eq(r.status, OPTRI_OK);
        ck_assert_msg(r.S.cwiseAbs().maxCoeff() == 0.0, "zero %dx%d: S not zero", mn[0], mn[1]);
        ck_assert_msg(orth_error(r.U) <= kOrthTol, "zero %dx%d: U not orthonormal", mn[0], mn[1]);
        ck_assert_msg(orth_error(r.V) <= kOrthTol, "zero %dx%d: V not orthonormal", mn[0], mn[1]);
    }
}
END_TEST

START_TEST(svd_completes_u_for_exactly_zero_singular_values)
{
    // Exactly zero columns (and rows) give exactly zero singular values,
    // whose left vectors the rotations never produce: they must be completed
    // to an orthonormal set.
    std::mt19937_64 rng(5);
    for (int t = 0; t < 50; ++t) {
        RowMat a = randn(rng, 9, 9);
        for (int j = 0; j < 9; ++j) {
            if (j % 3 != 0) {
                a.col(j).setZero();
            }
        }
        check_svd_against_eigen(a, "zero columns");
        Svd r = run_svd(a);
        for (int i = 3; i < 9; ++i) {
            ck_assert_msg(r.S(i) == 0.0, "S[%d] = %g should be exactly zero", i, r.S(i));
        }
        RowMat b = randn(rng, 6, 4);
        b.row(1).setZero();
        b.row(4).setZero();
        b.col(2) = b.col(0); // rank 3 with two zero rows
        check_svd_against_eigen(b, "zero rows, repeated column");
        RowMat c = a.transpose();
        check_svd_against_eigen(c, "zero rows");
    }
    // A single nonzero entry: rank one, the rest completed.
    RowMat e = RowMat::Zero(5, 5);
    e(3, 1) = -2.5;
    check_svd_against_eigen(e, "single entry");
}
END_TEST

START_TEST(svd_is_exact_under_extreme_scaling)
{
    // Scaling by a power of two is exact, so S(2^e A) = 2^e S(A) to the
    // same accuracy as at unit scale, for e from near underflow (2^-1020:
    // the smaller entries are subnormal, S itself is still normal) to near
    // overflow.
    std::mt19937_64 rng(1234);
    const int exps[] = {-1020, -1000, -500, 500, 1000};
    for (int e : exps) {
        RowMat a = randn(rng, 9, 9);
        RowMat b = a.unaryExpr([e](double x) { return std::ldexp(x, e); });
        // Subnormal entries lost bits: the oracle is taken from them exactly.
        RowMat a_exact = b.unaryExpr([e](double x) { return std::ldexp(x, -e); });
        Svd r = run_svd(b);
        ck_assert_msg(r.status == OPTRI_OK, "2^%d: status %s", e, optri_status_str(r.status));
        const VectorXd ref = eigen_singular_values(a_exact);
        for (int i = 0; i < 9; ++i) {
            const double si = std::ldexp(r.S(i), -e);
            ck_assert_msg(std::fabs(si - ref(i)) <= kSvTol * ref(0),
                          "2^%d: S[%d] = %.17g, want %.17g", e, i, si, ref(i));
        }
        ck_assert_msg(orth_error(r.U) <= kOrthTol && orth_error(r.V) <= kOrthTol,
                      "2^%d: vectors not orthonormal", e);
        RowMat rec = r.U *
                     (r.S.unaryExpr([e](double x) { return std::ldexp(x, -e); })).asDiagonal() *
                     r.V.transpose();
        ck_assert_msg((a_exact - rec).norm() <= kRecTol * a_exact.norm(), "2^%d: no reconstruction",
                      e);
    }
}
END_TEST

// ---- optri_svd: bad input -------------------------------------------------

START_TEST(svd_rejects_nan_and_inf_with_nan_outputs)
{
    const double bad[] = {std::numeric_limits<double>::quiet_NaN(),
                          std::numeric_limits<double>::infinity(),
                          -std::numeric_limits<double>::infinity()};
    std::mt19937_64 rng(8);
    for (double x : bad) {
        for (int pos = 0; pos < 81; pos += 10) {
            RowMat a = randn(rng, 9, 9);
            a.data()[pos] = x;
            Svd r = run_svd(a); // returning at all is half the test: no endless loop
            ck_assert_int_eq(r.status, OPTRI_ERR_NONFINITE);
            ck_assert_msg(all_nan(r.S.data(), 9), "S not NaN after non-finite input");
            ck_assert_msg(all_nan(r.U.data(), 81), "U not NaN after non-finite input");
            ck_assert_msg(all_nan(r.V.data(), 81), "V not NaN after non-finite input");
        }
        RowMat w = randn(rng, 3, 7);
        w(2, 6) = x;
        ck_assert_int_eq(run_svd(w).status, OPTRI_ERR_NONFINITE);
    }
}
END_TEST

START_TEST(svd_rejects_null_arguments_but_allows_null_vectors)
{
    std::mt19937_64 rng(3);
    RowMat a = randn(rng, 6, 4);
    double U[24], S[4], V[16];
    ck_assert_int_eq(optri_svd(6, 4, nullptr, U, S, V), OPTRI_ERR_NULL);
    ck_assert_msg(all_nan(S, 4) && all_nan(U, 24) && all_nan(V, 16), "outputs not NaN");
    ck_assert_int_eq(optri_svd(6, 4, a.data(), U, nullptr, V), OPTRI_ERR_NULL);
    ck_assert_int_eq(optri_svd9(nullptr, nullptr, nullptr, nullptr), OPTRI_ERR_NULL);

    // U and V are optional; S does not depend on whether they are wanted.
    double S_none[4], S_u[4], S_v[4];
    ck_assert_int_eq(optri_svd(6, 4, a.data(), nullptr, S_none, nullptr), OPTRI_OK);
    ck_assert_int_eq(optri_svd(6, 4, a.data(), U, S_u, nullptr), OPTRI_OK);
    ck_assert_int_eq(optri_svd(6, 4, a.data(), nullptr, S_v, V), OPTRI_OK);
    const VectorXd ref = eigen_singular_values(a);
    for (int i = 0; i < 4; ++i) {
        ck_assert_msg(std::fabs(S_none[i] - ref(i)) <= kSvTol * ref(0), "S without U, V wrong");
        ck_assert_msg(S_none[i] == S_u[i] && S_none[i] == S_v[i], "S depends on U/V requests");
    }
    Eigen::Map<RowMat> u_only(U, 6, 4);
    ck_assert_msg(orth_error(u_only) <= kOrthTol, "U without V not orthonormal");

    // Wide input is factored through its transpose, where U and V swap roles.
    RowMat w = randn(rng, 3, 7);
    double Uw[9], Sw[3], Sw_u[3], Sw_v[3], Vw[21];
    ck_assert_int_eq(optri_svd(3, 7, w.data(), Uw, Sw, Vw), OPTRI_OK);
    ck_assert_int_eq(optri_svd(3, 7, w.data(), Uw, Sw_u, nullptr), OPTRI_OK);
    Eigen::Map<RowMat> uw(Uw, 3, 3);
    ck_assert_msg(orth_error(uw) <= kOrthTol, "wide: U without V not orthonormal");
    ck_assert_int_eq(optri_svd(3, 7, w.data(), nullptr, Sw_v, Vw), OPTRI_OK);
    Eigen::Map<RowMat> vw(Vw, 7, 3);
    ck_assert_msg(orth_error(vw) <= kOrthTol, "wide: V without U not orthonormal");
    for (int i = 0; i < 3; ++i) {
        ck_assert_msg(Sw[i] == Sw_u[i] && Sw[i] == Sw_v[i], "wide: S depends on U/V requests");
    }
}
END_TEST

START_TEST(svd_rejects_bad_sizes)
{
    // One past the capacity (OPTRI_SVD_MAX follows OPTRI_MAX_VIEWS).
    const int M = OPTRI_SVD_MAX, B = OPTRI_SVD_MAX + 1;
    std::vector<double> A(B * B, 0.0), U(B * B), S(B), V(B * B);
    const int bad[][2] = {{0, 3}, {3, 0}, {-1, 3}, {3, -5}, {B, 3}, {3, B}, {B, B}};
    for (const auto &mn : bad) {
        ck_assert_int_eq(optri_svd(mn[0], mn[1], A.data(), U.data(), S.data(), V.data()),
                         OPTRI_ERR_SIZE);
        ck_assert_int_eq(optri_pinv_rank(mn[0], mn[1], A.data(), 0, U.data()), OPTRI_ERR_SIZE);
    }
    ck_assert_int_eq(optri_svd(M, M, A.data(), U.data(), S.data(), V.data()), OPTRI_OK);
}
END_TEST

// ---- optri_pinv_rank ---------------------------------------------------

namespace
{

// Eigen-side truncated pseudo-inverse V_k S_k^-1 U_k^T.
MatrixXd eigen_pinv_rank(const RowMat &a, int k)
{
    Eigen::JacobiSVD<MatrixXd> svd(a, Eigen::ComputeThinU | Eigen::ComputeThinV);
    MatrixXd p = MatrixXd::Zero(a.cols(), a.rows());
    for (int i = 0; i < k; ++i) {
        p += svd.matrixV().col(i) * svd.matrixU().col(i).transpose() / svd.singularValues()(i);
    }
    return p;
}

RowMat run_pinv(const RowMat &a, int k, optri_status_t *st)
{
    RowMat p = RowMat::Constant(a.cols(), a.rows(), 12345.0);
    *st = optri_pinv_rank(static_cast<int>(a.rows()), static_cast<int>(a.cols()), a.data(), k,
                          p.data());
    return p;
}

} // namespace

START_TEST(pinv_rank_matches_eigen_truncated_pseudo_inverse)
{
    // Separated singular values (gap >= 1 against s_1 <= 16) make the
    // truncated inverse well defined for every k; measured error 2e-15.
    std::mt19937_64 rng(2718);
    const int sizes[][2] = {{9, 9}, {9, 6}, {6, 9}, {4, 3}, {16, 16}};
    for (const auto &mn : sizes) {
        const int m = mn[0], n = mn[1], kk = m < n ? m : n;
        VectorXd s(kk);
        for (int i = 0; i < kk; ++i) {
            s(i) = 0.25 * (kk - i) + 0.75 * (kk - i) * (kk - i) / kk;
        }
        for (int t = 0; t < 10; ++t) {
            RowMat a = with_singular_values(rng, m, n, s);
            for (int k = 0; k <= kk; ++k) {
                optri_status_t st;
                RowMat p = run_pinv(a, k, &st);
                ck_assert_int_eq(st, OPTRI_OK);
                MatrixXd ref = eigen_pinv_rank(a, k);
                const double scale = k == 0 ? 1.0 : ref.norm();
                const double err = (p - ref).norm() / scale;
                ck_assert_msg(err <= 1e-12, "%dx%d k=%d: rel. err %.3g", m, n, k, err);
            }
        }
    }
}
END_TEST

START_TEST(pinv_rank_of_paper_matrix_matches_eigen)
{
    // The paper's use (eq. 35): C = J J^T (9x9, rank 6), truncated to rank
    // 3, with J made so that s_3 and s_4 are well separated.
    std::mt19937_64 rng(35);
    VectorXd sj(6);
    sj << 5.0, 3.0, 2.0, 0.5, 0.3, 0.1;
    for (int t = 0; t < 50; ++t) {
        RowMat j = with_singular_values(rng, 9, 6, sj);
        RowMat c = j * j.transpose();
        optri_status_t st;
        RowMat p = run_pinv(c, 3, &st);
        ck_assert_int_eq(st, OPTRI_OK);
        MatrixXd ref = eigen_pinv_rank(c, 3);
        const double err = (p - ref).norm() / ref.norm();
        ck_assert_msg(err <= 1e-12, "C_3^+ rel. err %.3g", err);
    }
}
END_TEST

START_TEST(pinv_rank_ignores_noise_singular_values_inside_k)
{
    // A rank-3 matrix asked for rank 6 or 9: the noise singular values must
    // not be inverted, so the answer is the Moore-Penrose pseudo-inverse,
    // here from Eigen's complete orthogonal decomposition (a second, QR-based
    // oracle).
    std::mt19937_64 rng(606);
    VectorXd s3(3);
    s3 << 3.0, 2.0, 1.0;
    for (int t = 0; t < 50; ++t) {
        RowMat b = with_singular_values(rng, 9, 3, s3);
        RowMat c = with_singular_values(rng, 3, 9, s3);
        RowMat a = b * c;
        Eigen::CompleteOrthogonalDecomposition<MatrixXd> cod(a);
        cod.setThreshold(1e-10);
        MatrixXd ref = cod.pseudoInverse();
        const int ks[] = {3, 6, 9};
        for (int k : ks) {
            optri_status_t st;
            RowMat p = run_pinv(a, k, &st);
            ck_assert_int_eq(st, OPTRI_OK);
            const double err = (p - ref).norm() / ref.norm();
            ck_assert_msg(err <= 1e-12, "rank-3 A, k=%d: rel. err %.3g (max |p| %.3g)", k, err,
                          p.cwiseAbs().maxCoeff());
        }
    }
}
END_TEST

START_TEST(pinv_rank_zero_gives_zero_matrix)
{
    std::mt19937_64 rng(0);
    RowMat a = randn(rng, 9, 6);
    optri_status_t st;
    RowMat p = run_pinv(a, 0, &st);
    ck_assert_int_eq(st, OPTRI_OK);
    ck_assert_msg(p.cwiseAbs().maxCoeff() == 0.0, "k = 0 must give the zero matrix");
    RowMat z = RowMat::Zero(5, 7);
    p = run_pinv(z, 5, &st);
    ck_assert_int_eq(st, OPTRI_OK);
    ck_assert_msg(p.cwiseAbs().maxCoeff() == 0.0, "pinv of zero must be zero");
}
END_TEST

START_TEST(pinv_rank_rejects_bad_input)
{
    std::mt19937_64 rng(1);
    RowMat a = randn(rng, 4, 3);
    optri_status_t st;
    RowMat p = run_pinv(a, 4, &st);
    ck_assert_int_eq(st, OPTRI_ERR_SIZE);
    ck_assert_msg(all_nan(p.data(), 12), "k > min(m,n): output not NaN");
    p = run_pinv(a, -1, &st);
    ck_assert_int_eq(st, OPTRI_ERR_SIZE);
    a(2, 1) = std::numeric_limits<double>::quiet_NaN();
    p = run_pinv(a, 2, &st);
    ck_assert_int_eq(st, OPTRI_ERR_NONFINITE);
    ck_assert_msg(all_nan(p.data(), 12), "NaN input: output not NaN");
    double out[12];
    ck_assert_int_eq(optri_pinv_rank(4, 3, nullptr, 2, out), OPTRI_ERR_NULL);
    ck_assert_msg(all_nan(out, 12), "NULL A: output not NaN");
    ck_assert_int_eq(optri_pinv_rank(4, 3, a.data(), 2, nullptr), OPTRI_ERR_NULL);
}
END_TEST

// ---- optri_symeig -------------------------------------------------------

namespace
{

struct Eig {
    VectorXd w;
    RowMat V;
    optri_status_t status;
};

Eig run_symeig(const RowMat &a)
{
    const int n = static_cast<int>(a.rows());
    Eig r;
    r.w = VectorXd::Constant(n, 12345.0);
    r.V = RowMat::Constant(n, n, 12345.0);
    r.status = optri_symeig(n, a.data(), r.w.data(), r.V.data());
    return r;
}

// a must be symmetric; the call is given a copy whose strict lower triangle
// is poisoned with NaN, since only the upper one may be read.
void check_symeig_against_eigen(const RowMat &a, const char *what)
{
    const int n = static_cast<int>(a.rows());
    RowMat upper = a;
    for (int i = 0; i < n; ++i) {
        for (int j = 0; j < i; ++j) {
            upper(i, j) = std::numeric_limits<double>::quiet_NaN();
        }
    }
    Eig r = run_symeig(upper);
    ck_assert_msg(r.status == OPTRI_OK, "%s: status %s", what, optri_status_str(r.status));
    Eigen::SelfAdjointEigenSolver<MatrixXd> es(a);
    const VectorXd ref = es.eigenvalues().reverse(); // Eigen's are ascending
    const double na = a.norm() > 0.0 ? a.norm() : 1.0;
    for (int i = 0; i < n; ++i) {
        if (i > 0) {
            ck_assert_msg(r.w(i) <= r.w(i - 1), "%s: w[%d] > w[%d]", what, i, i - 1);
        }
        const double err = std::fabs(r.w(i) - ref(i)) / na;
        ck_assert_msg(err <= kSvTol, "%s: w[%d] = %.17g, Eigen %.17g (err %.3g)", what, i, r.w(i),
                      ref(i), err);
    }
    const double rec = (a - r.V * r.w.asDiagonal() * r.V.transpose()).norm() / na;
    ck_assert_msg(rec <= kRecTol, "%s: ||A - V W V^T|| / ||A|| = %.3g", what, rec);
    const double ov = orth_error(r.V);
    ck_assert_msg(ov <= kOrthTol, "%s: ||V^T V - I|| = %.3g", what, ov);
}

} // namespace

START_TEST(symeig_matches_eigen_selfadjoint_solver)
{
    std::mt19937_64 rng(161803);
    for (int n = 1; n <= OPTRI_SVD_MAX; ++n) {
        for (int t = 0; t < (n <= 16 ? 30 : 5); ++t) {
            RowMat b = randn(rng, n, n);
            check_symeig_against_eigen(b + b.transpose(), "random symmetric");
            RowMat j = randn(rng, 9, n);
            check_symeig_against_eigen(j.transpose() * j, "J^T J");
            if (n >= 4) {
                RowMat jl = randn(rng, 9, 3) * randn(rng, 3, n);
                check_symeig_against_eigen(jl.transpose() * jl, "rank-3 J^T J");
                // Indefinite, eigenvalues of both signs spanning 1e-12.
                VectorXd d(n);
                for (int i = 0; i < n; ++i) {
                    d(i) = (i % 2 ? -1.0 : 1.0) * std::pow(10.0, -12.0 * i / (n - 1));
                }
                MatrixXd q = random_orthogonal(rng, n);
                RowMat g = q * d.asDiagonal() * q.transpose();
                check_symeig_against_eigen(0.5 * (g + g.transpose()), "graded indefinite");
                // Two repeated eigenvalues (2 and -1): eigenvectors are not
                // unique, the invariant subspaces are.
                for (int i = 0; i < n; ++i) {
                    d(i) = i < n / 2 ? 2.0 : -1.0;
                }
                RowMat rep = q * d.asDiagonal() * q.transpose();
                check_symeig_against_eigen(0.5 * (rep + rep.transpose()), "repeated");
            }
        }
    }
}
END_TEST

START_TEST(symeig_vectors_match_eigen_for_distinct_eigenvalues)
{
    std::mt19937_64 rng(6);
    const int n = 6;
    VectorXd d(n);
    d << 4.0, 3.0, 1.5, 0.0, -1.0, -2.5;
    for (int t = 0; t < 30; ++t) {
        MatrixXd q = random_orthogonal(rng, n);
        RowMat a = q * d.asDiagonal() * q.transpose();
        a = 0.5 * (a + a.transpose()).eval();
        Eig r = run_symeig(a);
        ck_assert_int_eq(r.status, OPTRI_OK);
        Eigen::SelfAdjointEigenSolver<MatrixXd> es(a);
        for (int i = 0; i < n; ++i) {
            const double c = std::fabs(r.V.col(i).dot(es.eigenvectors().col(n - 1 - i)));
            ck_assert_msg(std::fabs(c - 1.0) <= 1e-12, "|v_%d . v_eigen| = %.17g", i, c);
        }
    }
}
END_TEST

START_TEST(symeig_gives_small_eigenvalues_of_graded_pd_matrix_to_relative_accuracy)
{
    // A = D B D with B positive definite, eigenvalues in [1, 3], and
    // D = diag(2^-6j): the smallest eigenvalue, ~1e-29 * ||A||, is fixed to
    // relative accuracy by the data, and Jacobi with the relative test
    // delivers it (Demmel & Veselic) where tridiagonal QR cannot.  Oracle:
    // w_min(A) = 1 / w_max(A^-1), A^-1 = D^-1 B^-1 D^-1.
    std::mt19937_64 rng(29);
    VectorXd db(6);
    db << 3.0, 2.5, 2.0, 1.6, 1.3, 1.0;
    for (int t = 0; t < 50; ++t) {
        MatrixXd q = random_orthogonal(rng, 6);
        RowMat b = q * db.asDiagonal() * q.transpose();
        b = 0.5 * (b + b.transpose()).eval();
        RowMat a = b, ainv = b.inverse();
        for (int j = 0; j < 6; ++j) {
            a.row(j) *= std::ldexp(1.0, -6 * j);
            a.col(j) *= std::ldexp(1.0, -6 * j);
            ainv.row(j) *= std::ldexp(1.0, 6 * j);
            ainv.col(j) *= std::ldexp(1.0, 6 * j);
        }
        Eigen::SelfAdjointEigenSolver<MatrixXd> es(0.5 * (ainv + ainv.transpose()));
        const double wmin = 1.0 / es.eigenvalues()(5);
        Eig r = run_symeig(a);
        ck_assert_int_eq(r.status, OPTRI_OK);
        const double err = std::fabs(r.w(5) - wmin) / wmin;
        ck_assert_msg(err <= 1e-11, "w_min = %.17g, oracle %.17g (rel. err %.3g)", r.w(5), wmin,
                      err);
    }
}
END_TEST

START_TEST(symeig_sorts_diagonal_matrix_descending)
{
    RowMat a = RowMat::Zero(5, 5);
    const double diag[] = {1.0, -5.0, 3.0, 0.0, 2.0};
    const double want[] = {3.0, 2.0, 1.0, 0.0, -5.0};
    for (int i = 0; i < 5; ++i) {
        a(i, i) = diag[i];
    }
    Eig r = run_symeig(a);
    ck_assert_int_eq(r.status, OPTRI_OK);
    for (int i = 0; i < 5; ++i) {
        ck_assert_msg(r.w(i) == want[i], "w[%d] = %g, want %g", i, r.w(i), want[i]);
    }
    check_symeig_against_eigen(a, "diagonal");
    check_symeig_against_eigen(RowMat::Zero(7, 7), "zero");
}
END_TEST

START_TEST(symeig_reads_only_upper_triangle)
{
    // Different lower triangles, same upper: same answer, bit for bit.
    std::mt19937_64 rng(11);
    RowMat b = randn(rng, 9, 9);
    RowMat a = b + b.transpose();
    RowMat junk = a;
    for (int i = 0; i < 9; ++i) {
        for (int j = 0; j < i; ++j) {
            junk(i, j) = (i + j) % 2 ? std::numeric_limits<double>::infinity() : 1e300;
        }
    }
    Eig r1 = run_symeig(a), r2 = run_symeig(junk);
    ck_assert_int_eq(r1.status, OPTRI_OK);
    ck_assert_int_eq(r2.status, OPTRI_OK);
    ck_assert_msg(r1.w == r2.w && r1.V == r2.V, "the lower triangle changed the result");
    VectorXd w_only(9);
    ck_assert_int_eq(optri_symeig(9, junk.data(), w_only.data(), nullptr), OPTRI_OK);
    ck_assert_msg(w_only == r1.w, "eigenvalues depend on whether V is wanted");
    check_symeig_against_eigen(a, "upper only");
}
END_TEST

START_TEST(symeig_is_exact_under_extreme_scaling)
{
    std::mt19937_64 rng(77);
    const int exps[] = {-1020, -600, 600, 1000}; // see svd_is_exact_under_extreme_scaling
    for (int e : exps) {
        RowMat b = randn(rng, 6, 6);
        RowMat a = b + b.transpose();
        RowMat big = a.unaryExpr([e](double x) { return std::ldexp(x, e); });
        RowMat a_exact = big.unaryExpr([e](double x) { return std::ldexp(x, -e); });
        Eig r = run_symeig(big);
        ck_assert_int_eq(r.status, OPTRI_OK);
        Eigen::SelfAdjointEigenSolver<MatrixXd> es(a_exact);
        const VectorXd ref = es.eigenvalues().reverse();
        for (int i = 0; i < 6; ++i) {
            const double wi = std::ldexp(r.w(i), -e);
            ck_assert_msg(std::fabs(wi - ref(i)) <= kSvTol * a_exact.norm(),
                          "2^%d: w[%d] = %.17g, want %.17g", e, i, wi, ref(i));
        }
        ck_assert_msg(orth_error(r.V) <= kOrthTol, "2^%d: V not orthonormal", e);
    }
}
END_TEST

START_TEST(symeig_rejects_bad_input)
{
    const int B = OPTRI_SVD_MAX + 1;
    std::vector<double> Ab(B * B, 0.0), wb(B), Vb(B * B);
    double *A = Ab.data(), *w = wb.data(), *V = Vb.data();
    ck_assert_int_eq(optri_symeig(0, A, w, V), OPTRI_ERR_SIZE);
    ck_assert_int_eq(optri_symeig(B, A, w, V), OPTRI_ERR_SIZE);
    ck_assert_int_eq(optri_symeig(-2, A, w, V), OPTRI_ERR_SIZE);
    ck_assert_int_eq(optri_symeig(3, nullptr, w, V), OPTRI_ERR_NULL);
    ck_assert_msg(all_nan(w, 3) && all_nan(V, 9), "NULL A: outputs not NaN");
    ck_assert_int_eq(optri_symeig(3, A, nullptr, V), OPTRI_ERR_NULL);
    ck_assert_int_eq(optri_symeig(3, A, w, nullptr), OPTRI_OK); // V is optional
    const double bad[] = {std::numeric_limits<double>::quiet_NaN(),
                          std::numeric_limits<double>::infinity()};
    for (double x : bad) {
        std::mt19937_64 rng(2);
        RowMat b = randn(rng, 6, 6);
        RowMat a = b + b.transpose();
        a(1, 4) = x; // upper triangle
        Eig r = run_symeig(a);
        ck_assert_int_eq(r.status, OPTRI_ERR_NONFINITE);
        ck_assert_msg(all_nan(r.w.data(), 6) && all_nan(r.V.data(), 36), "outputs not NaN");
    }
}
END_TEST

// ---- the workspace forms (svd_work.h): the public answers, to the bit ----
//
// The core calls these with a workspace of its call's size; they must be
// the public functions exactly (the public ones are tested against Eigen
// above), and must write nothing past OPTRI_SVD_WORK / OPTRI_SYMEIG_WORK.

namespace
{

const double kSentinel = -7.25e301;

// Sizes from 1 x 1 to the largest, tall, wide and square, and the core's
// own: 3 x 4, 9 x 6, 9 x 9, 2n x 4, 2n x 2n.
std::vector<std::pair<int, int>> work_sizes()
{
    std::vector<std::pair<int, int>> sizes = {{1, 1}, {3, 4}, {4, 3}, {9, 6}, {6, 9},
                                              {9, 9}, {3, 3}, {4, 4}, {6, 6}};
    for (int m = 2; m <= OPTRI_SVD_MAX; m += 5) {
        sizes.push_back({m, 4});
        sizes.push_back({m, m});
        sizes.push_back({m, OPTRI_SVD_MAX});
    }
    sizes.push_back({OPTRI_SVD_MAX, OPTRI_SVD_MAX});
    return sizes;
}

bool same_bits(const double *a, const double *b, int count)
{
    return std::memcmp(a, b, sizeof(double) * static_cast<size_t>(count)) == 0;
}

// A workspace with room to spare, the spare filled with a sentinel.
std::vector<double> workspace(int used)
{
    return std::vector<double>(static_cast<size_t>(used) + 64, kSentinel);
}

bool spare_untouched(const std::vector<double> &w, int used)
{
    for (size_t i = static_cast<size_t>(used); i < w.size(); ++i) {
        if (!(w[i] == kSentinel)) {
            return false;
        }
    }
    return true;
}

} // namespace

START_TEST(svd_work_gives_svd_to_the_bit_in_a_workspace_of_its_size)
{
    std::mt19937_64 rng(2026);
    for (auto [m, n] : work_sizes()) {
        for (int rank_deficient = 0; rank_deficient < 2; ++rank_deficient) {
            RowMat a = randn(rng, m, n);
            if (rank_deficient && n > 1) {
                a.col(0) = a.col(1);
            }
            const int k = m < n ? m : n, used = OPTRI_SVD_WORK(m, n);
            Svd r = run_svd(a);
            RowMat U(m, k), V(n, k);
            VectorXd S(k);
            std::vector<double> w = workspace(used);
            const optri_status_t st =
                optri_svd_work(m, n, a.data(), U.data(), S.data(), V.data(), w.data());
            ck_assert_msg(st == r.status, "%dx%d: status %d, public %d", m, n, st, r.status);
            ck_assert_msg(same_bits(S.data(), r.S.data(), k) &&
                              same_bits(U.data(), r.U.data(), m * k) &&
                              same_bits(V.data(), r.V.data(), n * k),
                          "%dx%d: not the public SVD to the bit", m, n);
            ck_assert_msg(spare_untouched(w, used), "%dx%d: wrote past OPTRI_SVD_WORK", m, n);
        }
    }
}
END_TEST

START_TEST(svd_columns_leaves_the_public_factorisation_in_place)
{
    std::mt19937_64 rng(2027);
    for (int n = 1; n <= OPTRI_SVD_MAX; ++n) {
        // Upper triangular, as the n-view correction's R is.
        RowMat a = randn(rng, n, n);
        for (int i = 0; i < n; ++i) {
            for (int j = 0; j < i; ++j) {
                a(i, j) = 0.0;
            }
        }
        Svd r = run_svd(a);
        const int used = OPTRI_SVD_WORK(n, n);
        std::vector<double> w = workspace(used);
        for (int i = 0; i < n; ++i) {
            for (int j = 0; j < n; ++j) {
                w[static_cast<size_t>(j * n + i)] = a(i, j);
            }
        }
        VectorXd S(n);
        std::vector<int> perm(static_cast<size_t>(n));
        ck_assert_int_eq(optri_svd_columns(n, w.data(), S.data(), perm.data()), r.status);
        ck_assert_msg(same_bits(S.data(), r.S.data(), n), "n = %d: S differs", n);
        bool same = true;
        for (int j = 0; j < n; ++j) {
            const double *u = w.data() + perm[static_cast<size_t>(j)] * n;
            const double *v = w.data() + n * n + perm[static_cast<size_t>(j)] * n;
            for (int i = 0; i < n; ++i) {
                same = same && u[i] == r.U(i, j) && v[i] == r.V(i, j);
            }
        }
        ck_assert_msg(same, "n = %d: the vectors differ from optri_svd()'s", n);
        ck_assert_msg(spare_untouched(w, used), "n = %d: wrote past OPTRI_SVD_WORK", n);
    }
}
END_TEST

START_TEST(pinv_rank_work_gives_pinv_rank_to_the_bit)
{
    std::mt19937_64 rng(2028);
    for (auto [m, n] : work_sizes()) {
        const RowMat a = randn(rng, m, n);
        const int k = (m < n ? m : n) / 2, used = OPTRI_SVD_WORK(m, n);
        RowMat p(n, m), q(n, m);
        std::vector<double> w = workspace(used);
        const optri_status_t st = optri_pinv_rank(m, n, a.data(), k, p.data());
        ck_assert_int_eq(optri_pinv_rank_work(m, n, a.data(), k, q.data(), w.data()), st);
        ck_assert_msg(same_bits(p.data(), q.data(), m * n), "%dx%d: not the public pinv", m, n);
        ck_assert_msg(spare_untouched(w, used), "%dx%d: wrote past OPTRI_SVD_WORK", m, n);
    }
}
END_TEST

START_TEST(symeig_work_and_columns_give_symeig_to_the_bit)
{
    std::mt19937_64 rng(2029);
    for (int n = 1; n <= OPTRI_SVD_MAX; ++n) {
        const RowMat b = randn(rng, n, n);
        const RowMat a = b + b.transpose();
        const int used = OPTRI_SYMEIG_WORK(n);
        VectorXd w1(n), w2(n), w3(n);
        RowMat V1(n, n), V2(n, n);
        const optri_status_t st = optri_symeig(n, a.data(), w1.data(), V1.data());
        std::vector<double> ws = workspace(used);
        ck_assert_int_eq(optri_symeig_work(n, a.data(), w2.data(), V2.data(), ws.data()), st);
        ck_assert_msg(same_bits(w1.data(), w2.data(), n) && same_bits(V1.data(), V2.data(), n * n),
                      "n = %d: symeig_work differs", n);
        ck_assert_msg(spare_untouched(ws, used), "n = %d: wrote past OPTRI_SYMEIG_WORK", n);
        // In place: the upper triangle only, the lower one garbage.
        std::vector<double> wc = workspace(used);
        for (int i = 0; i < n; ++i) {
            for (int j = 0; j < n; ++j) {
                wc[static_cast<size_t>(i * n + j)] =
                    j >= i ? a(i, j) : std::numeric_limits<double>::quiet_NaN();
            }
        }
        std::vector<int> perm(static_cast<size_t>(n));
        ck_assert_int_eq(optri_symeig_columns(n, wc.data(), w3.data(), perm.data()), st);
        bool same = same_bits(w1.data(), w3.data(), n);
        for (int j = 0; j < n; ++j) {
            const double *v = wc.data() + n * n + perm[static_cast<size_t>(j)] * n;
            for (int i = 0; i < n; ++i) {
                same = same && v[i] == V1(i, j);
            }
        }
        ck_assert_msg(same, "n = %d: symeig_columns differs from optri_symeig()", n);
        ck_assert_msg(spare_untouched(wc, used), "n = %d: wrote past OPTRI_SYMEIG_WORK", n);
    }
}
END_TEST

int main(void)
{
    Suite *s = suite_create("svd");
    TCase *svd = tcase_create("svd");
    tcase_set_timeout(svd, 120);
    tcase_add_test(svd, svd_matches_eigen_on_random_9x9);
    tcase_add_test(svd, svd_reconstructs_rank_deficient_9x9);
    tcase_add_test(svd, svd_handles_ill_conditioned_9x9);
    tcase_add_test(svd, svd_matches_eigen_on_non_square_sizes);
    tcase_add_test(svd, svd_matches_eigen_at_the_largest_sizes);
    tcase_add_test(svd, svd9_factors_9x9_like_eigen);
    tcase_add_test(svd, svd_vectors_match_eigen_for_distinct_singular_values);
    tcase_add_test(svd, svd_gives_small_singular_values_of_graded_matrix_to_relative_accuracy);
    tcase_add_test(svd, svd_sorts_orthogonal_columns_descending);
    tcase_add_test(svd, svd_of_zero_matrix_is_zero_with_orthonormal_vectors);
    tcase_add_test(svd, svd_completes_u_for_exactly_zero_singular_values);
    tcase_add_test(svd, svd_is_exact_under_extreme_scaling);
    tcase_add_test(svd, svd_rejects_nan_and_inf_with_nan_outputs);
    tcase_add_test(svd, svd_rejects_null_arguments_but_allows_null_vectors);
    tcase_add_test(svd, svd_rejects_bad_sizes);
    suite_add_tcase(s, svd);

    TCase *pinv = tcase_create("pinv_rank");
    tcase_set_timeout(pinv, 120);
    tcase_add_test(pinv, pinv_rank_matches_eigen_truncated_pseudo_inverse);
    tcase_add_test(pinv, pinv_rank_of_paper_matrix_matches_eigen);
    tcase_add_test(pinv, pinv_rank_ignores_noise_singular_values_inside_k);
    tcase_add_test(pinv, pinv_rank_zero_gives_zero_matrix);
    tcase_add_test(pinv, pinv_rank_rejects_bad_input);
    suite_add_tcase(s, pinv);

    TCase *eig = tcase_create("symeig");
    tcase_set_timeout(eig, 120);
    tcase_add_test(eig, symeig_matches_eigen_selfadjoint_solver);
    tcase_add_test(eig, symeig_vectors_match_eigen_for_distinct_eigenvalues);
    tcase_add_test(eig, symeig_gives_small_eigenvalues_of_graded_pd_matrix_to_relative_accuracy);
    tcase_add_test(eig, symeig_sorts_diagonal_matrix_descending);
    tcase_add_test(eig, symeig_reads_only_upper_triangle);
    tcase_add_test(eig, symeig_is_exact_under_extreme_scaling);
    tcase_add_test(eig, symeig_rejects_bad_input);
    suite_add_tcase(s, eig);

    TCase *work = tcase_create("workspace");
    tcase_set_timeout(work, 120);
    tcase_add_test(work, svd_work_gives_svd_to_the_bit_in_a_workspace_of_its_size);
    tcase_add_test(work, svd_columns_leaves_the_public_factorisation_in_place);
    tcase_add_test(work, pinv_rank_work_gives_pinv_rank_to_the_bit);
    tcase_add_test(work, symeig_work_and_columns_give_symeig_to_the_bit);
    suite_add_tcase(s, work);

    SRunner *sr = srunner_create(s);
    srunner_run_all(sr, CK_NORMAL);
    const int failed = srunner_ntests_failed(sr);
    srunner_free(sr);
    return failed == 0 ? EXIT_SUCCESS : EXIT_FAILURE;
}
