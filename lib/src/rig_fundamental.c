/*
 * rig_fundamental.c -- a two-view rig described by a fundamental matrix
 * alone: the canonical camera pair of F, so that the rig's corrected points
 * are those of cv::correctMatches (lib/doc/math.md, "A rig from F alone").
 */
#include <math.h>
#include <string.h>

#include "optri/optri.h"
#include "optri/svd.h"
#include "svd_work.h"

static optri_status_t rig_init_fundamental(optri_rig_t *rig, const double F_pix[3][3], double f0)
{
    if (!rig || !F_pix)
        return OPTRI_ERR_NULL;
    memset(rig, 0, sizeof *rig);
    rig->bad_camera = -1;
    if (optri_f0_check(f0) != OPTRI_OPTION_NONE)
        return OPTRI_ERR_OPTION;
    /* F in f0-scaled units, D F D with D = diag(f0, f0, 1), where its entries
     * are of one order and the rank-2 projection is meaningful. */
    double Fn[3][3], U[3][3], S[3], V[3][3], work[OPTRI_SVD_WORK(3, 3)], big = 0.0;
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) {
            if (!isfinite(F_pix[i][j]))
                return OPTRI_ERR_NONFINITE;
            big = fmax(big, fabs(F_pix[i][j]));
        }
    /* F's scale carries no meaning: a power of two (exact) first, as
     * optri_rig_init() does for P. */
    int pow2 = 0;
    frexp(big, &pow2);
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            Fn[i][j] = ldexp(F_pix[i][j], -pow2) * (i < 2 ? f0 : 1.0) * (j < 2 ? f0 : 1.0);
    if (optri_svd_work(3, 3, &Fn[0][0], &U[0][0], S, &V[0][0], work) < 0 || !(S[1] > 1e-12 * S[0]))
        return OPTRI_ERR_CAMERA;
    /* Closest rank-2 matrix (scaled to s1 = 1), and its left null vector e0:
     * the epipole of view 0. */
    double F2[3][3], e[3] = {U[0][2], U[1][2], U[2][2]};
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            F2[i][j] = (U[i][0] * V[j][0] + U[i][1] * V[j][1] * (S[1] / S[0]));
    const double ex[3][3] = {{0.0, -e[2], e[1]}, {e[2], 0.0, -e[0]}, {-e[1], e[0], 0.0}};
    double P_pix[2][3][4];
    for (int i = 0; i < 3; ++i) {
        const double d = i < 2 ? f0 : 1.0; /* back to pixels: diag(f0, f0, 1) P */
        for (int j = 0; j < 3; ++j) {
            double m = e[i] * e[j];
            for (int k = 0; k < 3; ++k)
                m += ex[i][k] * F2[k][j];
            P_pix[0][i][j] = d * m;
            P_pix[1][i][j] = d * (i == j ? 1.0 : 0.0);
        }
        P_pix[0][i][3] = d * e[i];
        P_pix[1][i][3] = 0.0;
    }
    optri_status_t st = optri_rig_init(rig, 2, (const double(*)[3][4])P_pix, f0);
    rig->projective = 1;
    return st == OPTRI_OK ? OPTRI_OK : OPTRI_ERR_CAMERA;
}

optri_status_t optri_rig_init_fundamental(optri_rig_t *rig, const double F_pix[3][3], double f0)
{
    const optri_status_t st = rig_init_fundamental(rig, F_pix, f0);
    /* As optri_rig_init(): a refused rig answers every call with its error. */
    if (st < 0 && rig)
        rig->failed = st;
    return st;
}
