/*
 * result.c -- finishing a per-point result (result.h): the homogeneous
 * convention, the projections and the error, and what they show of the
 * point, for its status (point_status.c; lib/doc/math.md, "Finishing a
 * result").
 */
#include "result.h"

#include <math.h>

#include "reconstruct.h"
#include "tolerances.h"

optri_status_t optri_track_gather(const optri_rig_t *rig, const double x_pix[][2],
                                  const uint32_t *mask, optri_track_t *trk)
{
    const int nv = rig->n_views;
    int n = 0;
    if (mask && nv < 32 && (*mask >> nv))
        return OPTRI_ERR_SIZE; /* a view the rig does not have */
    for (int k = 0; k < nv; ++k) {
        const double u = x_pix[k][0], v = x_pix[k][1];
        if (mask ? !(*mask >> k & 1u) : (isnan(u) && isnan(v)))
            continue;
        if (!isfinite(u) || !isfinite(v))
            return OPTRI_ERR_NONFINITE;
        trk->idx[n] = k;
        trk->x_pix[n][0] = u, trk->x_pix[n][1] = v;
        trk->xn[n][0] = u / rig->f0, trk->xn[n][1] = v / rig->f0;
        ++n;
    }
    if (n < 2)
        return OPTRI_ERR_SIZE;
    trk->n = n;
    trk->full = n == nv;
    trk->views = 0;
    for (int m = 0; m < n; ++m)
        trk->views |= 1u << trk->idx[m];
    if (trk->full) {
        trk->P = (const double(*)[3][4])rig->P;
        trk->C = (const double(*)[4])rig->C;
        trk->depth_sign = rig->depth_sign;
        return OPTRI_OK;
    }
    for (int m = 0; m < n; ++m) {
        const int k = trk->idx[m];
        for (int r = 0; r < 3; ++r)
            for (int c = 0; c < 4; ++c)
                trk->P_own[m][r][c] = rig->P[k][r][c];
        for (int c = 0; c < 4; ++c)
            trk->C_own[m][c] = rig->C[k][c];
        trk->sign_own[m] = rig->depth_sign[k];
    }
    trk->P = (const double(*)[3][4])trk->P_own;
    trk->C = (const double(*)[4])trk->C_own;
    trk->depth_sign = trk->sign_own;
    return OPTRI_OK;
}

int optri_track_centres(const optri_rig_t *rig, const optri_track_t *trk)
{
    uint32_t seen = 0;
    int count = 0;
    for (int m = 0; m < trk->n; ++m) {
        const uint32_t bit = 1u << rig->centre_of[trk->idx[m]];
        count += !(seen & bit);
        seen |= bit;
    }
    return count;
}

void optri_point_fill_nan(optri_point_t *pt, optri_status_t st, int n_views, double (*x_corr)[2])
{
    pt->X_world[0] = pt->X_world[1] = pt->X_world[2] = NAN;
    pt->X_h[0] = pt->X_h[1] = pt->X_h[2] = pt->X_h[3] = NAN;
    pt->err_px2 = NAN;
    pt->iterations = 0;
    pt->status = st;
    pt->views = 0;
    pt->rejected = 0;
    pt->angle_deg = NAN;
    if (x_corr)
        for (int k = 0; k < n_views; ++k)
            x_corr[k][0] = x_corr[k][1] = NAN;
}

void optri_result_fill_nan(optri_result_t *res, optri_status_t st, int from)
{
    res->X_world[0] = res->X_world[1] = res->X_world[2] = NAN;
    res->X_h[0] = res->X_h[1] = res->X_h[2] = res->X_h[3] = NAN;
    for (int k = from; k < OPTRI_MAX_VIEWS; ++k)
        res->x_corr_pix[k][0] = res->x_corr_pix[k][1] = NAN;
    res->err_px2 = NAN;
    res->iterations = 0;
    res->status = st;
    res->views = 0;
    res->rejected = 0;
    res->angle_deg = NAN;
}

void optri_result_from_point(const optri_point_t *pt, optri_result_t *res)
{
    for (int c = 0; c < 3; ++c)
        res->X_world[c] = pt->X_world[c];
    for (int c = 0; c < 4; ++c)
        res->X_h[c] = pt->X_h[c];
    res->err_px2 = pt->err_px2;
    res->iterations = pt->iterations;
    res->status = pt->status;
    res->views = pt->views;
    res->rejected = pt->rejected;
    res->angle_deg = pt->angle_deg;
}

/* The largest angle (degrees) between two of the track's rays at Xh (unit
 * norm, w >= 0), COLMAP's triangulation angle.  A view's ray runs from its
 * centre C to the point: C_w X_xyz - X_w C_xyz up to the sign of C_w (for
 * an affine camera, C_w = 0, the ray is the line of C_xyz, of either
 * sense, and the angle with it is taken between lines).  A point at
 * infinity (X_w = 0) gets 0: every ray is parallel to X_xyz.  A view whose
 * centre is the point has no ray and is skipped; fewer than two rays give
 * NaN.  The pair is chosen by the smallest cosine, and its angle computed
 * by atan2 of sine and cosine, which keeps the digits of small angles. */
static double ray_angle_deg(const optri_track_t *trk, const double Xh[4])
{
    double d[OPTRI_TRACK_VIEWS][3];
    int affine[OPTRI_TRACK_VIEWS], m = 0;
    for (int k = 0; k < trk->n; ++k) {
        const double *C = trk->C[k];
        const double s = C[3] < 0.0 ? -1.0 : 1.0;
        double v[3], n2 = 0.0;
        for (int c = 0; c < 3; ++c) {
            v[c] = s * (C[3] * Xh[c] - Xh[3] * C[c]);
            n2 += v[c] * v[c];
        }
        if (!(n2 > 0.0))
            continue;
        const double inv = 1.0 / sqrt(n2);
        for (int c = 0; c < 3; ++c)
            d[m][c] = v[c] * inv;
        affine[m++] = C[3] == 0.0;
    }
    if (m < 2)
        return NAN;
    double best = 2.0;
    int bi = 0, bj = 1;
    for (int i = 0; i < m; ++i)
        for (int j = i + 1; j < m; ++j) {
            double c = d[i][0] * d[j][0] + d[i][1] * d[j][1] + d[i][2] * d[j][2];
            if (affine[i] || affine[j])
                c = fabs(c);
            if (c < best)
                best = c, bi = i, bj = j;
        }
    const double *a = d[bi], *b = d[bj];
    const double x[3] = {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2],
                         a[0] * b[1] - a[1] * b[0]};
    const double sine = sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
    return atan2(sine, best) * (180.0 / 3.14159265358979323846);
}

/* A point whose distance from camera 0 exceeds 1 / OPTRI_MIN_PARALLAX
 * (1e10) baselines subtends a parallax below OPTRI_MIN_PARALLAX: at
 * infinity to working precision, the rays are parallel and the depth is
 * not determined (tolerances.h).  Xh is unit norm. */
static int at_infinity(const optri_rig_t *rig, const double Xh[4])
{
    if (Xh[3] == 0.0)
        return 1;
    const double *C0 = rig->C[0];
    if (C0[3] == 0.0 || !(rig->baseline > 0.0))
        return 0;
    double d2 = 0.0;
    for (int c = 0; c < 3; ++c) {
        const double d = Xh[c] * C0[3] - C0[c] * Xh[3];
        d2 += d * d;
    }
    /* |X - C0| = sqrt(d2) / |w C0[3]|, compared without dividing. */
    return fabs(Xh[3] * C0[3]) * (1.0 / OPTRI_MIN_PARALLAX) * rig->baseline < sqrt(d2);
}

/* Scale Xh to unit norm (a zero vector is left alone). */
static void unit(double Xh[4])
{
    const double s = sqrt(Xh[0] * Xh[0] + Xh[1] * Xh[1] + Xh[2] * Xh[2] + Xh[3] * Xh[3]);
    if (s > 0.0)
        for (int c = 0; c < 4; ++c)
            Xh[c] /= s;
}

/* A point at infinity is the direction (d, 0); d and -d are the same
 * projective point, and only the depth sign of a camera tells them apart.
 * Keep the one in front (positive depth, HZ 6.2.3) of the first camera for
 * which the direction has a depth at all.  In a mirrored world frame, where
 * every finite point has negative depth (lib/doc/math.md, "Cheirality"),
 * that is the direction behind the scene; nothing in P tells the two
 * frames apart. */
static void orient_direction(const optri_rig_t *rig, double Xh[4])
{
    for (int k = 0; k < rig->n_views; ++k) {
        const double *r = rig->P[k][2];
        const double depth = rig->depth_sign[k] * (r[0] * Xh[0] + r[1] * Xh[1] + r[2] * Xh[2]);
        if (depth != 0.0) {
            if (depth < 0.0)
                Xh[0] = -Xh[0], Xh[1] = -Xh[1], Xh[2] = -Xh[2];
            return;
        }
    }
}

optri_status_t optri_point_finish(const optri_rig_t *rig, const optri_track_t *trk,
                                  const double Xh_in[4], const double xh[][2],
                                  const optri_point_facts_t *facts, optri_point_t *pt,
                                  double (*x_corr)[2])
{
    const int n = trk->n;
    double Xh[4] = {Xh_in[0], Xh_in[1], Xh_in[2], Xh_in[3]};
    unit(Xh);
    if (Xh[3] < 0.0)
        Xh[0] = -Xh[0], Xh[1] = -Xh[1], Xh[2] = -Xh[2], Xh[3] = -Xh[3];
    /* A projective frame (a rig from F alone) has no metric infinity: its
     * points are left as they are. */
    const int infinite = !rig->projective && at_infinity(rig, Xh);
    if (infinite) {
        Xh[3] = 0.0;
        unit(Xh);
        orient_direction(rig, Xh);
    }
    for (int c = 0; c < 4; ++c)
        pt->X_h[c] = Xh[c];
    for (int c = 0; c < 3; ++c)
        pt->X_world[c] = Xh[c] / Xh[3];
    pt->err_px2 = 0.0;
    if (x_corr && !trk->full)
        for (int k = 0; k < rig->n_views; ++k)
            x_corr[k][0] = x_corr[k][1] = NAN; /* the views the track lacks */
    /* Next to a camera centre the point's own rounding, divided by a tiny
     * depth, spoils its projections -- in that view, and through the
     * intersection that put it there, in the others -- and a point the
     * rays do not determine is any point of a line: the correction's
     * points are then the answer in every view. */
    int from_xh = xh && !optri_point_determined(facts);
    int centre[OPTRI_TRACK_VIEWS];
    for (int m = 0; m < n; ++m) {
        centre[m] = optri_centre_class(trk->P[m], Xh);
        from_xh = from_xh || (xh && centre[m] != 0);
    }
    for (int m = 0; m < n; ++m) {
        double u[2];
        if (from_xh) {
            u[0] = xh[m][0] * rig->f0, u[1] = xh[m][1] * rig->f0;
        } else if (centre[m] == OPTRI_AT_CENTRE_OF) {
            /* Every ray of the camera passes through its centre: the view
             * is at its observation (reconstruct.h, optri_at_centre()). */
            u[0] = trk->x_pix[m][0], u[1] = trk->x_pix[m][1];
        } else {
            optri_project(rig->P_pix[trk->idx[m]], Xh, u);
        }
        const double du = trk->x_pix[m][0] - u[0], dv = trk->x_pix[m][1] - u[1];
        pt->err_px2 += du * du + dv * dv;
        if (x_corr)
            x_corr[trk->idx[m]][0] = u[0], x_corr[trk->idx[m]][1] = u[1];
    }
    /* What the outputs show, for the one decision (point_status.c).  A
     * projective frame has neither depth signs nor infinity. */
    optri_point_facts_t f = *facts;
    f.projective = rig->projective;
    f.err_px2 = pt->err_px2;
    f.at_infinity = infinite;
    f.X_finite =
        isfinite(pt->X_world[0]) && isfinite(pt->X_world[1]) && isfinite(pt->X_world[2]);
    if (!rig->projective)
        optri_depth_votes(n, trk->P, trk->depth_sign, Xh, &f.depths);
    pt->angle_deg = rig->projective ? NAN : ray_angle_deg(trk, Xh);
    f.angle_deg = pt->angle_deg;
    pt->status = optri_point_status(&f);
    pt->views = trk->views;
    pt->rejected = 0;
    return pt->status;
}
