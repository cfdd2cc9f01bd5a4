/*
 * correct3.c -- optimal correction for three views (Sugaya, Niitsuma &
 * Kanatani, "Optimal Triangulation from Three Views", sections 5-8, with the
 * OCR corrections of lib/doc/math.md, "Three views").
 *
 * Each iteration linearises the nine trilinear constraints at the current
 * corrected points xh and solves for the total correction x~ = x - xh:
 *     J x~ = F^,   F^ = F(xh) + J x~_prev          (eq. 29-30, corrected)
 * in the least-norm sense.  Only 3 of the 9 equations are independent near
 * the variety (it has codimension 3 in the 6-D space of coordinates), and J
 * drops from rank 6 to rank 3 as xh reaches it, so the system is solved with
 * the rank-3 truncated generalised inverse (eq. 33-35): x~ = J_3^+ F^.
 *
 * Two equivalent ways to apply J_3^+ (lib/doc/math.md, "Three views"):
 *   OPTRI_SOLVER_PAPER   the paper's: lambda = (J J^T)_3^+ F^, x~ = J^T lambda,
 *                        a 9x9 SVD;
 *   OPTRI_SOLVER_NORMAL  J_3^+ = V_3 W_3^-1 V_3^T J^T from the eigensystem
 *                        J^T J = V W V^T, a 6x6 Jacobi.
 * They agree to rounding: J^T (J J^T)_3^+ = J_3^+.
 *   OPTRI_SOLVER_FAST    the four equations F_pq, p, q in {1, 2} (0-based
 *                        {0, 1}), solved by the rank-3 inverse of their 4x4
 *                        system, see step_fast().
 */
#include <float.h>
#include <math.h>

#include "correct.h"
#include "dense.h"
#include "optri/geometry.h"
#include "optri/svd.h"
#include "svd_work.h"
#include "trilinear.h"

/* x~ = J_3^+ F^ through the 9x9 system C = J J^T (eq. 33-35). */
static optri_status_t step_paper(const double J[9][6], const double Fh[9], double xt[6])
{
    double C[9][9], Cp[9][9], lam[9], work[OPTRI_SVD_WORK(9, 9)];
    for (int a = 0; a < 9; ++a)
        for (int b = a; b < 9; ++b) {
            double s = 0.0;
            for (int c = 0; c < 6; ++c)
                s += J[a][c] * J[b][c];
            C[a][b] = C[b][a] = s;
        }
    optri_status_t st = optri_pinv_rank_work(9, 9, &C[0][0], 3, &Cp[0][0], work);
    if (st < 0)
        return st;
    for (int a = 0; a < 9; ++a) {
        double s = 0.0;
        for (int b = 0; b < 9; ++b)
            s += Cp[a][b] * Fh[b];
        lam[a] = s;
    }
    for (int c = 0; c < 6; ++c) {
        double s = 0.0;
        for (int a = 0; a < 9; ++a)
            s += J[a][c] * lam[a];
        xt[c] = s;
    }
    return st;
}

/* x~ = V_3 W_3^-1 V_3^T (J^T F^) through the 6x6 eigensystem of J^T J. */
static optri_status_t step_normal(const double J[9][6], const double Fh[9], double xt[6])
{
    double N[6][6], V[6][6], w[6], g[6], work[OPTRI_SYMEIG_WORK(6)];
    for (int a = 0; a < 6; ++a) {
        double s = 0.0;
        for (int r = 0; r < 9; ++r)
            s += J[r][a] * Fh[r];
        g[a] = s;
        for (int b = a; b < 6; ++b) {
            double t = 0.0;
            for (int r = 0; r < 9; ++r)
                t += J[r][a] * J[r][b];
            N[a][b] = N[b][a] = t;
        }
    }
    optri_status_t st = optri_symeig_work(6, &N[0][0], w, &V[0][0], work);
    if (st < 0)
        return st;
    for (int c = 0; c < 6; ++c)
        xt[c] = 0.0;
    /* Eigenvalues are squared singular values: a relative cut at 1e-14
     * corresponds to a singular value ratio of 1e-7, the precision that the
     * explicit product J^T J still resolves. */
    for (int k = 0; k < 3; ++k) {
        if (!(w[k] > 1e-14 * w[0]))
            break;
        double s = 0.0;
        for (int c = 0; c < 6; ++c)
            s += V[c][k] * g[c];
        s /= w[k];
        for (int c = 0; c < 6; ++c)
            xt[c] += s * V[c][k];
    }
    return st;
}

/* The four-equation system (OPTRI_SOLVER_FAST).
 *
 * Why four suffice: with third coordinates 1, rows 1, 2 of [x1]_x span its
 * row space and columns 1, 2 of [x2]_x its column space, so every F_pq is a
 * combination of F_11, F_12, F_21, F_22 (the point-point-point incidence has
 * exactly four independent trilinearities, HZ 15.2).  Their zero set is the
 * same variety, and on it their Jacobian J4 has the same rank-3 row space as
 * the full J, so the converged projection is the same.
 *
 * The step is x~ = J4^T (M)_3^+ F^4 with M = J4 J4^T.  Removing the one
 * smallest eigenpair (w4, u4) of M needs no iterative eigensolver:
 *  - adj(M) = det(M) M^-1 has u4 as dominant eigenvector with eigenvalue
 *    ratio w4/w3 -- of order (noise/scale)^2 -- so its largest column,
 *    refined by two power steps, gives u4 to working precision, and it stays
 *    well defined when M is exactly singular (noise-free data), where an
 *    inverse would not;
 *  - lifting w4 by c = trace(M) makes M + c u4 u4^T well conditioned, and
 *    solving it against the right-hand side with its u4 part removed gives
 *    exactly sum_{k<=3} u_k u_k^T F^ / w_k = (M)_3^+ F^.
 */
static optri_status_t step_fast(const double J[4][6], const double Fh[4], double zero2,
                                double xt[6])
{
    double M[4][4], u[4];
    for (int a = 0; a < 4; ++a)
        for (int b = a; b < 4; ++b) {
            double s = 0.0;
            for (int c = 0; c < 6; ++c)
                s += J[a][c] * J[b][c];
            M[a][b] = M[b][a] = s;
        }
    /* adj(M) = 0 means rank(M) <= 2: fewer than three independent equations,
     * so the step is not determined.  adj(M)_ii ~ w1 w2 w3 <= trace^3; the
     * cut is a geometric-mean eigenvalue ratio of 1e-10, rounding level for
     * the explicit product J4 J4^T. */
    const double adj = optri_smallest_eigvec4(M, u);
    const double c = M[0][0] + M[1][1] + M[2][2] + M[3][3];
    /* trace(M) = |J4|^2: below zero2 J4 is rounding, not a Jacobian, and its
     * eigenvalue ratios (the test next) would be those of noise. */
    if (!(c > zero2) || !(adj > 1e-30 * c * c * c))
        return OPTRI_DEGENERATE;
    const double uF = u[0] * Fh[0] + u[1] * Fh[1] + u[2] * Fh[2] + u[3] * Fh[3];
    double K[4][4], rhs[4], lam[4];
    for (int i = 0; i < 4; ++i) {
        rhs[i] = Fh[i] - uF * u[i];
        for (int j = 0; j < 4; ++j)
            K[i][j] = M[i][j] + c * u[i] * u[j];
    }
    if (!optri_cholesky_solve(4, (const double(*)[OPTRI_CHOLESKY_MAX])K, rhs, lam))
        return OPTRI_DEGENERATE;
    const double ul = u[0] * lam[0] + u[1] * lam[1] + u[2] * lam[2] + u[3] * lam[3];
    for (int i = 0; i < 4; ++i)
        lam[i] -= ul * u[i];
    for (int q = 0; q < 6; ++q)
        xt[q] = J[0][q] * lam[0] + J[1][q] * lam[1] + J[2][q] * lam[2] + J[3][q] * lam[3];
    return OPTRI_OK;
}

/* F_pq and dF_pq/d(x0, y0, x1, y1, x2, y2) for p, q in {0, 1}: the four
 * rows of the full residual and Jacobian that OPTRI_SOLVER_FAST uses,
 * computed without the other five.  Column layout as in
 * optri_trilinear_jacobian(). */
static void residual4(const double T[3][3][3], const double a[3], const double b[3],
                      const double c[3], double J[4][6], double F[4])
{
    static const double e[2][3] = {{1.0, 0.0, 0.0}, {0.0, 1.0, 0.0}};
    double A[3][3];
    optri_contract_first(T, a, A);
    for (int r = 0; r < 4; ++r) {
        const int p = r / 2, q = r % 2;
        F[r] = optri_trilinear_pq(A, b, c, p, q);
        for (int s = 0; s < 2; ++s) {
            J[r][s] = optri_trilinear_pq(T[s], b, c, p, q);
            J[r][2 + s] = optri_trilinear_pq(A, e[s], c, p, q);
            J[r][4 + s] = optri_trilinear_pq(A, b, e[s], p, q);
        }
    }
}

/* A bound of |F_pq(M, y, z)| term by term, for M >= 0 entrywise (the
 * absolute values of the contracted tensor). */
static double pq_bound(const double M[3][3], const double y[3], const double z[3], int p, int q)
{
    const int p1 = (p + 1) % 3, p2 = (p + 2) % 3, q1 = (q + 1) % 3, q2 = (q + 2) % 3;
    return M[p1][q1] * fabs(y[p2] * z[q2]) + M[p2][q1] * fabs(y[p1] * z[q2]) +
           M[p1][q2] * fabs(y[p2] * z[q1]) + M[p2][q2] * fabs(y[p1] * z[q1]);
}

/* |T| contracted with |a| over the first index. */
static void contract_abs(const double T[3][3][3], const double a[3], double Aabs[3][3])
{
    for (int j = 0; j < 3; ++j)
        for (int k = 0; k < 3; ++k)
            Aabs[j][k] =
                fabs(a[0] * T[0][j][k]) + fabs(a[1] * T[1][j][k]) + fabs(a[2] * T[2][j][k]);
}

/* The scale of J at the points a, b, c (its first `rows` rows, in the order
 * of residual4() and optri_trilinear_jacobian()): the root sum of squares of
 * each entry's terms taken in absolute value.  Against it, and not only
 * against sigma_1, a J that is all rounding -- every point on its epipoles,
 * on the line of three collinear centres, where the trilinear constraints
 * vanish identically -- is seen for what it is: its singular values are
 * noise of any ratio.  Term by term, because a bound from the norms of T and
 * the points (|a| |b| |c|, as this once was) is loose by the ratio of the
 * image size to f0, and at f0 = 0.5 it called valid Jacobians rank-deficient
 * (tests/lib/invariance_test.cpp). */
static double jacobian_scale(const double T[3][3][3], const double a[3], const double b[3],
                             const double c[3], int rows)
{
    static const double e[2][3] = {{1.0, 0.0, 0.0}, {0.0, 1.0, 0.0}};
    double Aabs[3][3], Tabs[2][3][3];
    contract_abs(T, a, Aabs);
    for (int s = 0; s < 2; ++s)
        contract_abs(T, e[s], Tabs[s]);
    double sum = 0.0;
    for (int r = 0; r < rows; ++r) {
        const int p = rows == 4 ? r / 2 : r / 3, q = rows == 4 ? r % 2 : r % 3;
        for (int s = 0; s < 2; ++s) {
            const double v0 = pq_bound(Tabs[s], b, c, p, q), v1 = pq_bound(Aabs, e[s], c, p, q),
                         v2 = pq_bound(Aabs, b, e[s], p, q);
            sum += v0 * v0 + v1 * v1 + v2 * v2;
        }
    }
    return sqrt(sum);
}

/* sigma_3(J) > 0: the three independent constraints really are there.  A
 * Jacobian of rank < 3 means the points sit where the trilinear variety is
 * singular (on epipoles, or on the line of camera centres). */
static int jacobian_has_rank3(const double J[9][6], double scale)
{
    double S[6], work[OPTRI_SVD_WORK(9, 6)];
    if (optri_svd_work(9, 6, &J[0][0], NULL, S, NULL, work) < 0)
        return 0;
    return S[2] > OPTRI_JACOBIAN_RANK_ULPS * DBL_EPSILON * (S[0] > scale ? S[0] : scale);
}

/* Whether the data satisfy the constraints (the first `rows` of the
 * residual, in the order of residual4() and optri_trilinear()) to the
 * rounding of their evaluation: each F_pq within 64 ulps of the sum of the
 * absolute values of its terms.  Such data are their own optimum; this is
 * also what keeps exact data on the singular locus of the variety -- two
 * views on their mutual epipoles, where J loses rank -- from looking
 * degenerate.  The bound is formed term by term, as F_pq is: a bound from
 * the norms of T and the points (as this once was) is loose by the ratio
 * of f0 to the image size, and at f0 = 0.5 or 1e7 it called noisy data "on
 * the variety" (tests/lib/invariance_test.cpp). */
#define ON_VARIETY_ULPS 64.0
static int on_variety(const double T[3][3][3], const double a[3], const double b[3],
                      const double c[3], int rows)
{
    double A[3][3], Aabs[3][3];
    optri_contract_first(T, a, A);
    contract_abs(T, a, Aabs);
    for (int r = 0; r < rows; ++r) {
        const int p = rows == 4 ? r / 2 : r / 3, q = rows == 4 ? r % 2 : r % 3;
        if (!(fabs(optri_trilinear_pq(A, b, c, p, q)) <=
              ON_VARIETY_ULPS * DBL_EPSILON * pq_bound(Aabs, b, c, p, q)))
            return 0;
    }
    return 1;
}

optri_status_t optri_correct3(const double T[3][3][3], const double x[3][2],
                              const optri_options_t *opt, double xh[3][2], int *iters)
{
    double xt[6] = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
    optri_stop_t stop = optri_stop_init();
    for (int k = 0; k < 3; ++k)
        xh[k][0] = x[k][0], xh[k][1] = x[k][1];
    /* J's scale at the data: the corrections move it by far less than its
     * own size. */
    double jscale;
    {
        const double a[3] = {x[0][0], x[0][1], 1.0}, b[3] = {x[1][0], x[1][1], 1.0},
                     c[3] = {x[2][0], x[2][1], 1.0};
        jscale = jacobian_scale(T, a, b, c, opt->solver == OPTRI_SOLVER_FAST ? 4 : 9);
    }
    for (int it = 1; it <= opt->max_iterations; ++it) {
        const double a[3] = {xh[0][0], xh[0][1], 1.0};
        const double b[3] = {xh[1][0], xh[1][1], 1.0};
        const double c[3] = {xh[2][0], xh[2][1], 1.0};
        const double zero = OPTRI_JACOBIAN_RANK_ULPS * DBL_EPSILON * jscale;
        optri_status_t st;
        /* Data on the variety are their own optimum (on_variety()). */
        if (it == 1 && on_variety(T, a, b, c, opt->solver == OPTRI_SOLVER_FAST ? 4 : 9)) {
            *iters = 0;
            return OPTRI_OK;
        }
        if (opt->solver == OPTRI_SOLVER_FAST) {
            double J4[4][6], Fh4[4];
            residual4(T, a, b, c, J4, Fh4);
            for (int r = 0; r < 4; ++r)
                for (int q = 0; q < 6; ++q)
                    Fh4[r] += J4[r][q] * xt[q];
            st = step_fast(J4, Fh4, zero * zero, xt);
        } else {
            double J[9][6], F[3][3], Fh[9];
            optri_trilinear_jacobian(T, a, b, c, J);
            optri_trilinear(T, a, b, c, F);
            if (it == 1 && !jacobian_has_rank3(J, jscale)) {
                *iters = it;
                return OPTRI_DEGENERATE;
            }
            for (int r = 0; r < 9; ++r) {
                double s = F[r / 3][r % 3];
                for (int q = 0; q < 6; ++q)
                    s += J[r][q] * xt[q];
                Fh[r] = s;
            }
            st =
                opt->solver == OPTRI_SOLVER_NORMAL ? step_normal(J, Fh, xt) : step_paper(J, Fh, xt);
        }
        if (st != OPTRI_OK && st != OPTRI_NOT_CONVERGED) {
            *iters = it;
            return OPTRI_DEGENERATE;
        }
        double E = 0.0;
        for (int q = 0; q < 6; ++q)
            E += xt[q] * xt[q];
        for (int k = 0; k < 3; ++k)
            xh[k][0] = x[k][0] - xt[2 * k], xh[k][1] = x[k][1] - xt[2 * k + 1];
        if (optri_converged(&stop, E, opt->tol)) {
            *iters = it;
            return OPTRI_OK;
        }
    }
    *iters = opt->max_iterations;
    return OPTRI_NOT_CONVERGED;
}
