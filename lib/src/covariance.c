/*
 * covariance.c -- the first-order covariance of a triangulated point: the
 * KCR (Kanatani-Cramer-Rao) bound at the optimum (lib/doc/math.md,
 * "Covariance"),
 *     V[X] = sigma^2 (sum_k A_k^T A_k)^-1,
 * where A_k is the 2 x 3 Jacobian of view k's pixel projection at X and
 * sigma the pixel noise (each coordinate, independent, isotropic).  The
 * maximum-likelihood point attains the bound to first order, so this is its
 * covariance, not only a lower bound for it.
 *
 * sigma is the caller's, or estimated from the point's own residual:
 * f0^2 E / sigma^2 is chi-squared with d = 2n - 3 degrees of freedom for n
 * views, so sigma^2 = E / d is unbiased.  (X - X_true)^T V^-1 (X - X_true)
 * is then 3 F(3, d) rather than chi-squared(3): its mean is 3 d / (d - 2),
 * larger than 3, and infinite for n < 4 -- an estimate from one point's
 * residual is a noisy one.
 */
#include "covariance.h"

#include <math.h>

#include "dense.h"
#include "point_status.h"

optri_status_t optri_covariance(int n, const double P_pix[][3][4], const int idx[],
                                const double X[3], double sigma2, double V[3][3])
{
    double H[3][3] = {{0.0}};
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            V[i][j] = NAN;
    if (!(sigma2 >= 0.0) || !isfinite(sigma2) || !isfinite(X[0] + X[1] + X[2]))
        return OPTRI_DEGENERATE;
    for (int m = 0; m < n; ++m) {
        const double(*P)[4] = P_pix[idx ? idx[m] : m];
        double p[3];
        for (int r = 0; r < 3; ++r)
            p[r] = P[r][0] * X[0] + P[r][1] * X[1] + P[r][2] * X[2] + P[r][3];
        if (!(p[2] != 0.0))
            return OPTRI_DEGENERATE;
        const double iw = 1.0 / p[2], u = p[0] * iw, v = p[1] * iw;
        double a[3], b[3];
        for (int c = 0; c < 3; ++c) {
            a[c] = (P[0][c] - u * P[2][c]) * iw;
            b[c] = (P[1][c] - v * P[2][c]) * iw;
        }
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j <= i; ++j)
                H[i][j] += a[i] * a[j] + b[i] * b[j];
    }
    /* H^-1 by Cholesky.  A pivot below 1e-13 of the largest diagonal entry
     * means the rays are parallel to working precision: the point has no
     * finite covariance along them. */
    double A[OPTRI_CHOLESKY_MAX][OPTRI_CHOLESKY_MAX], L[OPTRI_CHOLESKY_MAX][OPTRI_CHOLESKY_MAX];
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j <= i; ++j)
            A[i][j] = A[j][i] = H[i][j];
    const double dmax = fmax(H[0][0], fmax(H[1][1], H[2][2]));
    if (!optri_cholesky_factor(3, (const double(*)[OPTRI_CHOLESKY_MAX])A, 0.0, 1e-13 * dmax, L))
        return OPTRI_DEGENERATE;
    for (int c = 0; c < 3; ++c) {
        const double e[3] = {c == 0, c == 1, c == 2};
        double col[3];
        optri_cholesky_substitute(3, (const double(*)[OPTRI_CHOLESKY_MAX])L, e, col);
        for (int r = 0; r < 3; ++r)
            V[r][c] = sigma2 * col[r];
    }
    /* Exactly symmetric. */
    for (int r = 0; r < 3; ++r)
        for (int c = r + 1; c < 3; ++c)
            V[r][c] = V[c][r] = 0.5 * (V[r][c] + V[c][r]);
    return OPTRI_OK;
}

static void fill_nan(double V[3][3])
{
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            V[i][j] = NAN;
}

optri_status_t optri_point_covariance(const optri_rig_t *rig, const double X_world[3],
                                      uint32_t views, double err_px2, optri_status_t status,
                                      double sigma_px, double V[3][3], double *sigma_used)
{
    int idx[OPTRI_MAX_VIEWS], n = 0;
    for (int k = 0; k < rig->n_views; ++k)
        if (views >> k & 1u)
            idx[n++] = k;
    if (sigma_used)
        *sigma_used = NAN;
    fill_nan(V);
    /* No point, or one the data do not determine (point_status.c decides
     * which): its X is one point of a line or the camera centre, and the
     * Jacobian there can be well conditioned -- a tiny covariance would
     * claim a certainty the data do not give. */
    if (status < 0)
        return status;
    if (!optri_status_determined(status))
        return OPTRI_DEGENERATE;
    if (n < 2)
        return OPTRI_ERR_SIZE;
    /* The caller's sigma, or the point's own: err_px2 / (2n - 3) is
     * unbiased for chi-squared residuals with 2n - 3 degrees of freedom. */
    const double s2 = sigma_px > 0.0 ? sigma_px * sigma_px : err_px2 / (double)(2 * n - 3);
    const optri_status_t st = optri_covariance(n, rig->P_pix, idx, X_world, s2, V);
    if (sigma_used && st == OPTRI_OK)
        *sigma_used = sqrt(s2);
    return st;
}

optri_status_t optri_rig_covariance(const optri_rig_t *rig, const optri_result_t *res,
                                    double sigma_px, double V[3][3], double *sigma_used)
{
    if (!rig || !res || !V)
        return OPTRI_ERR_NULL;
    if (sigma_used)
        *sigma_used = NAN;
    fill_nan(V);
    if (rig->failed < 0)
        return rig->failed;
    /* The one rule for sigma: the option's. */
    optri_options_t o = optri_options_default();
    o.sigma_px = sigma_px;
    if (optri_options_check(&o) != OPTRI_OPTION_NONE)
        return OPTRI_ERR_OPTION;
    if (rig->n_views < 2 || rig->n_views > OPTRI_MAX_VIEWS ||
        (rig->n_views < 32 && (res->views >> rig->n_views)))
        return OPTRI_ERR_SIZE;
    return optri_point_covariance(rig, res->X_world, res->views, res->err_px2, res->status,
                                  sigma_px, V, sigma_used);
}
