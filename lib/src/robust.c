/*
 * robust.c -- robust tracks (robust.h; lib/doc/math.md, "Robust tracks"):
 * find the views that disagree with the rest, leave them out, say which.
 * A point that passes the rule costs the test only; one that fails is
 * answered from the largest passing set of its views, each set solved to
 * its global minimum by the per-point policy (triangulate.c).
 */
#include "robust.h"

#include <math.h>
#include <string.h>

#include "point_status.h"
#include "triangulate.h"

double optri_chi2_tail(int dof, double x)
{
    if (isnan(x))
        return NAN;
    if (!(x > 0.0))
        return 1.0;
    if (isinf(x))
        return 0.0; /* (0 * inf in the first term) */
    const double y = 0.5 * x;
    /* Q(a, y), a = dof / 2, upward from a = 1 (e^-y) or a = 1/2
     * (erfc(sqrt y)) by Q(a + 1, y) = Q(a, y) + y^a e^-y / Gamma(a + 1):
     * every term is positive, so the small tail the rule compares with
     * 1 - confidence keeps its digits. */
    double a = (dof % 2 == 0) ? 1.0 : 0.5;
    double term = (dof % 2 == 0) ? y * exp(-y) : exp(-y) * sqrt(y) / 0.88622692545275801365;
    double q = (dof % 2 == 0) ? exp(-y) : erfc(sqrt(y));
    /* term is y^a e^-y / Gamma(a + 1); sqrt(pi) / 2 = Gamma(3/2). */
    for (; a + 1.0 <= 0.5 * dof; a += 1.0) {
        q += term;
        term *= y / (a + 1.0);
    }
    return q;
}

static int popcount32(uint32_t v)
{
    int c = 0;
    for (; v; v &= v - 1)
        ++c;
    return c;
}

int optri_robust_passes(const optri_options_t *opt, int n_views, const double x_pix[][2],
                        uint32_t views, const double x_corr[][2], double err_px2)
{
    if (opt->robust == OPTRI_ROBUST_CHI2) {
        const double s = opt->robust_px, x = err_px2 / (s * s);
        const int dof = 2 * popcount32(views) - 3;
        /* Most inliers pass without the tail: P(chi^2_k <= k) is at most
         * 0.683 (k = 1, falling towards 1/2), so at or below its mean k a
         * point passes any confidence >= 0.7.  Exact, and it spares the
         * exp and erfc of about two points in three. */
        if (x <= dof && opt->confidence >= 0.7)
            return 1;
        /* Written so that NaN fails. */
        return optri_chi2_tail(dof, x) >= 1.0 - opt->confidence;
    }
    const double t2 = opt->robust_px * opt->robust_px;
    for (int k = 0; k < n_views; ++k) {
        if (!(views >> k & 1u))
            continue;
        const double du = x_pix[k][0] - x_corr[k][0], dv = x_pix[k][1] - x_corr[k][1];
        if (!(du * du + dv * dv <= t2))
            return 0;
    }
    return 1;
}

/* The views of `all` whose positions among its set bits are the set bits
 * of `pick` (pick < 2^popcount(all)). */
static uint32_t views_at(uint32_t all, uint64_t pick)
{
    uint32_t out = 0;
    for (int k = 0; all && pick; ++k, all >>= 1)
        if (all & 1u) {
            if (pick & 1u)
                out |= 1u << k;
            pick >>= 1;
        }
    return out;
}

/* The next integer with as many set bits as c (Gosper's hack): the next
 * r-subset of n positions in increasing order. */
static uint64_t next_subset(uint64_t c)
{
    const uint64_t u = c & (~c + 1), v = c + u;
    return v + (((v ^ c) / u) >> 2);
}

/* The least-E passing set of |all| - r views, written to *best and
 * best_corr; returns whether one was found. */
static int search_level(const optri_rig_t *rig, const optri_options_t *opt,
                        optri_status_t support, const double x_pix[][2], uint32_t all, int n,
                        int r, optri_point_t *best, double (*best_corr)[2])
{
    const int nv = rig->n_views;
    double corr[OPTRI_MAX_VIEWS][2];
    int found = 0;
    for (uint64_t drop = ((uint64_t)1 << r) - 1; drop < ((uint64_t)1 << n);
         drop = next_subset(drop)) {
        const uint32_t mask = all & ~views_at(all, drop);
        optri_point_t cand;
        if (!optri_robust_candidate(
                optri_point_triangulate(rig, opt, support, x_pix, &mask, &cand, corr)) ||
            !optri_robust_passes(opt, nv, x_pix, mask, (const double(*)[2])corr, cand.err_px2))
            continue;
        if (found && !(cand.err_px2 < best->err_px2))
            continue;
        *best = cand;
        memcpy(best_corr, corr, sizeof corr);
        found = 1;
    }
    return found;
}

optri_status_t optri_point_robust(const optri_rig_t *rig, const optri_options_t *opt,
                                  optri_status_t support, const double x_pix[][2],
                                  const uint32_t *mask, optri_point_t *pt, double (*x_corr)[2])
{
    if (opt->robust == OPTRI_ROBUST_OFF)
        return optri_point_triangulate(rig, opt, support, x_pix, mask, pt, x_corr);
    const int nv = rig->n_views;
    double own[OPTRI_MAX_VIEWS][2];
    /* The rule reads the corrected points even when the caller does not. */
    double(*corr)[2] = x_corr ? x_corr : own;
    const optri_status_t st = optri_point_triangulate(rig, opt, support, x_pix, mask, pt, corr);
    if (st < 0)
        return st;
    /* A point behind some cameras passes only if no subset does better: in
     * forward motion a wrong view can drag the optimum through a camera's
     * principal plane at an E that noise could explain. */
    const int passes =
        optri_robust_passes(opt, nv, x_pix, pt->views, (const double(*)[2])corr, pt->err_px2);
    if (passes && st != OPTRI_BEHIND_CAMERA) {
        pt->status = optri_robust_status(st, OPTRI_INLIERS_ALL);
        return pt->status;
    }
    const uint32_t all = pt->views;
    const int n = popcount32(all);
    const int r_max = opt->max_rejected < n - 2 ? opt->max_rejected : n - 2;
    optri_point_t best;
    double best_corr[OPTRI_MAX_VIEWS][2];
    for (int r = 1; r <= r_max; ++r)
        if (search_level(rig, opt, support, x_pix, all, n, r, &best, best_corr)) {
            *pt = best;
            pt->rejected = all & ~best.views;
            pt->status = optri_robust_status(best.status, OPTRI_INLIERS_SUBSET);
            if (x_corr)
                memcpy(x_corr, best_corr, (size_t)nv * sizeof best_corr[0]);
            return pt->status;
        }
    pt->status = optri_robust_status(st, passes ? OPTRI_INLIERS_ALL : OPTRI_INLIERS_NONE);
    return pt->status;
}
