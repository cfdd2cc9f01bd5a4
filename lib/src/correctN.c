/*
 * correctN.c -- the paper's optimal correction for n >= 4 views
 * (lib/doc/math.md, "N views"; Kanatani, Sugaya & Niitsuma, "Optimization without search",
 * IEICE 2010): the trilinear constraints of the consecutive triplets
 * (k, k+1, k+2), k = 0 .. n-3, stacked into 9 (n - 2) equations in the 2n
 * image coordinates, each step solved with the rank-(2n - 3) truncated
 * generalised inverse:
 *     x~ = J_{2n-3}^+ F^,   F^ = F(xh) + J x~,   xh = x - x~
 * (the consistent point sets form a 3-dimensional variety, codimension
 * 2n - 3, and J drops to that rank on it, exactly as for three views).
 *
 * Two ways to apply J_r^+, as for three views:
 *   OPTRI_SOLVER_PAPER   the SVD of J.  J is tall (126 x 32 at 16 views), so
 *                        it is first reduced to its 2n x 2n triangular factor
 *                        R by Givens rotations, row by row as the triplets
 *                        produce them (J = Q R, so J_r^+ F^ = R_r^+ Q^T F^:
 *                        the singular values and right vectors are R's), and
 *                        R goes to the Jacobi SVD -- the QR preconditioning
 *                        of LAPACK's dgejsv.  Stack: 2n x 2n, not 9 (n-2) x 2n.
 *   OPTRI_SOLVER_NORMAL  the eigensystem of J^T J (2n x 2n) by Jacobi.
 */
#include <float.h>
#include <math.h>
#include <string.h>

#include "correct.h"
#include "optri/geometry.h"
#include "optri/svd.h"
#include "svd_work.h"

/* Columns of the stacked system, 2n; at least the 8 of four views, so that
 * a build too small for this path still compiles it without out-of-range
 * indices (the guard in optri_correctN() keeps it from ever running). */
#define NC (2 * OPTRI_MAX_VIEWS > 8 ? 2 * OPTRI_MAX_VIEWS : 8)

/* The storage of a step: one 2n x 2n matrix, held where its factorisation
 * happens (svd_work.h), and its right singular vectors or eigenvectors
 * beside it -- the least the step needs, 16 KB at 16 views.  (It was the
 * matrix, a packed copy, U, V and the SVD's own two working matrices, all
 * of OPTRI_MAX_VIEWS's size: 43 KB.)  PAPER builds R there column by
 * column, R_jk at work[k * m + j]; NORMAL builds N = J^T J row by row. */
#define WORK_DOUBLES OPTRI_SVD_WORK(NC, NC)
#define R_AT(q, j, k) ((q)->R[(k) * (q)->m + (j)])

/* The growing triangular factor R (rows [0, m) of width m = 2n) and
 * z = Q^T F^ restricted to them. */
typedef struct qr {
    int m;
    double *R; /* m x m, stored by columns (R_AT) */
    double z[NC];
    int filled[NC];
} qr_t;

/* Rotate one new row (nonzero from column j0 on) into R. */
static void qr_add_row(qr_t *q, double row[NC], double beta, int j0)
{
    const int m = q->m;
    for (int j = j0; j < m; ++j) {
        if (row[j] == 0.0)
            continue;
        if (!q->filled[j]) {
            for (int k = j; k < m; ++k)
                R_AT(q, j, k) = row[k];
            q->z[j] = beta;
            q->filled[j] = 1;
            return;
        }
        const double rjj = R_AT(q, j, j), r = hypot(rjj, row[j]);
        const double c = rjj / r, s = row[j] / r;
        for (int k = j; k < m; ++k) {
            const double t = R_AT(q, j, k);
            R_AT(q, j, k) = c * t + s * row[k];
            row[k] = c * row[k] - s * t;
        }
        const double t = q->z[j];
        q->z[j] = c * t + s * beta;
        beta = c * beta - s * t;
    }
}

/* x~ = R_r^+ z by the Jacobi SVD of R, in place (q->R is the workspace);
 * *sr = s_r / s_1 (r-th singular value relative to the largest, for the
 * rank check). */
static optri_status_t solve_paper(qr_t *q, int r, double xt[NC], double *sr)
{
    const int m = q->m;
    double S[NC];
    int perm[NC];
    optri_status_t st = optri_svd_columns(m, q->R, S, perm);
    if (st < 0)
        return st;
    /* Singular values below m eps s_1 are rounding (optri_pinv_rank's
     * rule): a step through them would amplify noise. */
    const double thr = (double)m * DBL_EPSILON * S[0];
    for (int c = 0; c < m; ++c)
        xt[c] = 0.0;
    for (int i = 0; i < r; ++i) {
        if (!(S[i] > thr))
            break;
        const double *u = q->R + perm[i] * m, *v = q->R + m * m + perm[i] * m;
        double uz = 0.0;
        for (int a = 0; a < m; ++a)
            uz += u[a] * q->z[a];
        uz /= S[i];
        for (int c = 0; c < m; ++c)
            xt[c] += v[c] * uz;
    }
    *sr = S[0] > 0.0 ? S[r - 1] / S[0] : 0.0;
    return st;
}

/* x~ = V_r W_r^-1 V_r^T (J^T F^) by the Jacobi eigensystem of N = J^T J,
 * in place (N is the workspace, row a at N + a m). */
static optri_status_t solve_normal(int m, double *N, const double g[NC], int r, double xt[NC],
                                   double *sr)
{
    double w[NC];
    int perm[NC];
    optri_status_t st = optri_symeig_columns(m, N, w, perm);
    if (st < 0)
        return st;
    for (int c = 0; c < m; ++c)
        xt[c] = 0.0;
    /* As for three views: eigenvalues are squared singular values, and the
     * explicit product J^T J resolves them to 1e-14 of the largest. */
    for (int i = 0; i < r; ++i) {
        if (!(w[i] > 1e-14 * w[0]))
            break;
        const double *v = N + m * m + perm[i] * m;
        double s = 0.0;
        for (int c = 0; c < m; ++c)
            s += v[c] * g[c];
        s /= w[i];
        for (int c = 0; c < m; ++c)
            xt[c] += s * v[c];
    }
    *sr = w[0] > 0.0 && w[r - 1] > 0.0 ? sqrt(w[r - 1] / w[0]) : 0.0;
    return st;
}

optri_status_t optri_correctN(int n, const double T[][3][3][3], const double x[][2],
                              const optri_options_t *opt, double xh[][2], int *iters)
{
    const int m = 2 * n, r = 2 * n - 3;
    double xt[NC];
    if (n < 4 || n > OPTRI_MAX_VIEWS || m > NC) {
        *iters = 0;
        return OPTRI_ERR_SIZE;
    }
    double work[WORK_DOUBLES], g[NC];
    qr_t q;
    q.m = m;
    q.R = work;
    optri_stop_t stop = optri_stop_init();
    for (int c = 0; c < m; ++c)
        xt[c] = 0.0;
    for (int k = 0; k < n; ++k)
        xh[k][0] = x[k][0], xh[k][1] = x[k][1];
    for (int it = 1; it <= opt->max_iterations; ++it) {
        const int paper = opt->solver != OPTRI_SOLVER_NORMAL;
        if (paper) {
            memset(q.filled, 0, sizeof q.filled);
        } else {
            for (int a = 0; a < m; ++a) {
                g[a] = 0.0;
                for (int b = 0; b < m; ++b)
                    work[a * m + b] = 0.0;
            }
        }
        for (int t = 0; t + 2 < n; ++t) {
            const double a[3] = {xh[t][0], xh[t][1], 1.0};
            const double b[3] = {xh[t + 1][0], xh[t + 1][1], 1.0};
            const double c[3] = {xh[t + 2][0], xh[t + 2][1], 1.0};
            double J[9][6], F[3][3];
            optri_trilinear_jacobian(T[t], a, b, c, J);
            optri_trilinear(T[t], a, b, c, F);
            const int j0 = 2 * t;
            for (int e = 0; e < 9; ++e) {
                double Fh = F[e / 3][e % 3];
                for (int s = 0; s < 6; ++s)
                    Fh += J[e][s] * xt[j0 + s];
                if (paper) {
                    double row[NC];
                    for (int s = 0; s < m; ++s)
                        row[s] = 0.0;
                    for (int s = 0; s < 6; ++s)
                        row[j0 + s] = J[e][s];
                    qr_add_row(&q, row, Fh, j0);
                } else {
                    for (int s = 0; s < 6; ++s) {
                        g[j0 + s] += J[e][s] * Fh;
                        for (int u = 0; u <= s; ++u)
                            work[(j0 + s) * m + j0 + u] += J[e][s] * J[e][u];
                    }
                }
            }
        }
        double sr = 0.0;
        optri_status_t st;
        if (paper) {
            for (int j = 0; j < m; ++j)
                if (!q.filled[j]) {
                    for (int k = 0; k < m; ++k)
                        R_AT(&q, j, k) = 0.0;
                    q.z[j] = 0.0;
                }
            for (int j = 0; j < m; ++j)
                for (int k = 0; k < j; ++k)
                    R_AT(&q, j, k) = 0.0;
            st = solve_paper(&q, r, xt, &sr);
        } else {
            for (int a = 0; a < m; ++a)
                for (int b = a + 1; b < m; ++b)
                    work[a * m + b] = work[b * m + a];
            st = solve_normal(m, work, g, r, xt, &sr);
        }
        /* Rank below 2n - 3 at the data: fewer independent constraints than
         * the variety's codimension, so the points sit where it is singular
         * (on epipoles, on the line of centres); the same cut as the
         * three-view rank check (correct.h). */
        if (st < 0 || (it == 1 && !(sr > OPTRI_JACOBIAN_RANK_ULPS * DBL_EPSILON))) {
            *iters = it;
            return OPTRI_DEGENERATE;
        }
        double E = 0.0;
        for (int c = 0; c < m; ++c)
            E += xt[c] * xt[c];
        for (int k = 0; k < n; ++k)
            xh[k][0] = x[k][0] - xt[2 * k], xh[k][1] = x[k][1] - xt[2 * k + 1];
        if (optri_converged(&stop, E, opt->tol)) {
            *iters = it;
            return OPTRI_OK;
        }
    }
    *iters = opt->max_iterations;
    return OPTRI_NOT_CONVERGED;
}
