/*
 * rig.c -- building a rig from projection matrices: f0 scaling, the rank
 * test, depth signs, camera centres and their coincidences, the baseline,
 * and the relations every triangulation reuses (each pair's fundamental
 * matrix, the trifocal tensor of views 0, 1, 2).  lib/doc/math.md,
 * "Coordinates and scale" and "The rig".
 */
#include <math.h>
#include <string.h>

#include "correct.h"
#include "dense.h"
#include "optri/geometry.h"
#include "optri/optri.h"
#include "optri/svd.h"
#include "svd_work.h"

/* Camera centre: the unit null vector of P (rank 3 checked by the caller).
 * The null vector of a 3x4 matrix is the fourth right singular vector,
 * which a thin SVD does not return; for a rank-3 P it is the generalised
 * cross product of the rows. */
static void camera_centre(const double P[3][4], double C[4])
{
    optri_null4(P[0], P[1], P[2], C);
    const double s = sqrt(C[0] * C[0] + C[1] * C[1] + C[2] * C[2] + C[3] * C[3]);
    for (int c = 0; c < 4; ++c)
        C[c] /= s;
}

/* Coincident centres: the unit homogeneous centres agree up to sign.
 * min |C_i -+ C_j| = 2 sin(angle / 2) is accurate for small angles
 * (1 - (C_i . C_j)^2 is not); below 1e-10 the baseline is ~1e-10 of the
 * scene scale, which no measurement can resolve. */
static int centres_coincide(const double Ci[4], const double Cj[4])
{
    double dm = 0.0, dp = 0.0;
    for (int c = 0; c < 4; ++c) {
        dm += (Ci[c] - Cj[c]) * (Ci[c] - Cj[c]);
        dp += (Ci[c] + Cj[c]) * (Ci[c] + Cj[c]);
    }
    return (dm < dp ? dm : dp) < 1e-20;
}

/* Rank 3, judged on the rows scaled to unit length: a rank-2 matrix maps
 * all of space onto a line.  Scaling a row changes neither the rank nor the
 * camera's meaning for that row, so the test depends neither on the scale
 * of P nor on f0 (both once made valid cameras "rank-deficient").  The
 * threshold is far above rounding and far below any real camera (the rows
 * of K [R | t] are at angles of order one). */
static int camera_has_rank_3(const double P[3][4])
{
    double R[3][4], S[3], work[OPTRI_SVD_WORK(3, 4)];
    for (int r = 0; r < 3; ++r) {
        double n = 0.0;
        for (int c = 0; c < 4; ++c)
            n += P[r][c] * P[r][c];
        n = sqrt(n);
        if (!(n > 0.0))
            return 0;
        for (int c = 0; c < 4; ++c)
            R[r][c] = P[r][c] / n;
    }
    const optri_status_t st = optri_svd_work(3, 4, &R[0][0], NULL, S, NULL, work);
    return st >= 0 && S[0] > 0.0 && S[2] > 1e-12 * S[0];
}

static optri_status_t rig_init(optri_rig_t *rig, int n_views, const double P_pix[][3][4], double f0)
{
    if (!rig || !P_pix)
        return OPTRI_ERR_NULL;
    memset(rig, 0, sizeof *rig);
    rig->bad_camera = -1;
    if (n_views < 2 || n_views > OPTRI_MAX_VIEWS)
        return OPTRI_ERR_SIZE;
    if (optri_f0_check(f0) != OPTRI_OPTION_NONE)
        return OPTRI_ERR_OPTION;
    rig->n_views = n_views;
    rig->f0 = f0;
    double(*C)[4] = rig->C;
    for (int k = 0; k < n_views; ++k) {
        double big = 0.0;
        for (int r = 0; r < 3; ++r)
            for (int c = 0; c < 4; ++c) {
                if (!isfinite(P_pix[k][r][c])) {
                    rig->bad_camera = k;
                    return OPTRI_ERR_NONFINITE;
                }
                big = fmax(big, fabs(P_pix[k][r][c]));
            }
        /* A projective matrix's scale carries no meaning: P * 1e155 and
         * P * 1e-200 are P.  Scaling by a power of two (exact) to a largest
         * entry in [0.5, 1) keeps every square and product below of order
         * one, where 1e155 overflowed them and 1e-200 underflowed them. */
        int e = 0;
        frexp(big, &e);
        rig->P_exp[k] = e;
        for (int r = 0; r < 3; ++r)
            for (int c = 0; c < 4; ++c) {
                rig->P_pix[k][r][c] = ldexp(P_pix[k][r][c], -e);
                rig->P[k][r][c] = r < 2 ? rig->P_pix[k][r][c] / f0 : rig->P_pix[k][r][c];
            }
        if (!camera_has_rank_3(rig->P_pix[k])) {
            rig->bad_camera = k;
            return OPTRI_ERR_CAMERA;
        }
        /* Unit Frobenius norm (the root sum of the squared singular values,
         * as it always was here: a rounding-level change of it moves the
         * answers of ill-conditioned points). */
        double S[3], work[OPTRI_SVD_WORK(3, 4)];
        if (optri_svd_work(3, 4, &rig->P[k][0][0], NULL, S, NULL, work) < 0) {
            rig->bad_camera = k;
            return OPTRI_ERR_CAMERA;
        }
        const double fro = sqrt(S[0] * S[0] + S[1] * S[1] + S[2] * S[2]);
        for (int r = 0; r < 3; ++r)
            for (int c = 0; c < 4; ++c)
                rig->P[k][r][c] /= fro;
        const double detM = optri_det3(rig->P[k]);
        rig->depth_sign[k] = detM > 0.0 ? 1.0 : (detM < 0.0 ? -1.0 : 0.0);
        camera_centre(rig->P[k], C[k]);
    }
    for (int j = 0; j < n_views; ++j) {
        int new_centre = 1;
        rig->centre_of[j] = j;
        for (int i = 0; i < j; ++i) {
            const int same = centres_coincide(C[i], C[j]);
            if (same) {
                rig->degenerate = 1;
                if (new_centre)
                    rig->centre_of[j] = rig->centre_of[i];
                new_centre = 0;
            }
            /* The distance between coincident centres is rounding, not a
             * baseline: left out, it cannot make every point look infinitely
             * far (result.c). */
            if (!same && C[i][3] != 0.0 && C[j][3] != 0.0) {
                double b = 0.0;
                for (int c = 0; c < 3; ++c) {
                    const double d = C[i][c] / C[i][3] - C[j][c] / C[j][3];
                    b += d * d;
                }
                if (sqrt(b) > rig->baseline)
                    rig->baseline = sqrt(b);
            }
            /* Every pair's F once here, rather than for each point that needs
             * a pair candidate (triangulate.c) or a two-view correction. */
            const int pair = optri_pair_index(i, j);
            if (optri_fundamental(rig->P[i], rig->P[j], rig->F[pair]) != OPTRI_OK)
                rig->degenerate = 1;
            /* The epipoles as the images of the other centre: exact to
             * rounding, where F's null vectors are exact only to its
             * conditioning. */
            double ei[3], ej[3];
            for (int r = 0; r < 3; ++r) {
                ei[r] = ej[r] = 0.0;
                for (int c = 0; c < 4; ++c)
                    ei[r] += rig->P[i][r][c] * C[j][c], ej[r] += rig->P[j][r][c] * C[i][c];
            }
            optri_f_basis(rig->F[pair], ei, ej, &rig->F_basis[pair]);
        }
        rig->n_centres += new_centre;
    }
    /* The tensor of every consecutive triplet, for the three-view
     * correction (T[0]) and the paper's n-view one.  A zero tensor (centres
     * that coincide) has already made the rig degenerate. */
    for (int t = 0; t + 2 < n_views; ++t)
        if (optri_trifocal(rig->P[t], rig->P[t + 1], rig->P[t + 2], rig->T[t]) != OPTRI_OK)
            rig->degenerate = 1;
    return rig->degenerate ? OPTRI_DEGENERATE : OPTRI_OK;
}

optri_status_t optri_rig_init(optri_rig_t *rig, int n_views, const double P_pix[][3][4], double f0)
{
    const optri_status_t st = rig_init(rig, n_views, P_pix, f0);
    /* A refused rig keeps its error, and every call on it returns that
     * (optri_rig_supports()). */
    if (st < 0 && rig)
        rig->failed = st;
    return st;
}
