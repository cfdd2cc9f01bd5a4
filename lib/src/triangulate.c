/*
 * triangulate.c -- the per-point policy: which views the point has, which
 * correction serves them, the 3-D point from the corrected points, and the
 * safeguards the paper does not describe -- verify the projection, rescue a
 * doubtful one from other candidates, and gather the facts that decide the
 * point's status (lib/doc/math.md, "Safeguards"; the status itself is
 * point_status.c's).  The maths is elsewhere: correct2.c and correct3.c
 * (corrections), optimalN.c (four views and more), reconstruct.c (points
 * from rays, polish, depth signs), result.c (tracks and outputs).
 */
#include <math.h>
#include <string.h>

#include "correct.h"
#include "optimalN.h"
#include "optri/geometry.h"
#include "optri/optri.h"
#include "point_status.h"
#include "reconstruct.h"
#include "result.h"
#include "robust.h"
#include "tolerances.h"
#include "triangulate.h"

/* A correction that stopped within this many iterations is at its fixed
 * point: it converges quadratically and, for noise of a pixel or so, takes
 * 2-4 steps.  One that needed more came from far away (a gross outlier) or
 * crawled towards a flat optimum, and its last step leaves E less exact
 * than the 1e-9 promised, so its point is polished (point_from_corrected). */
#define SETTLED_ITERATIONS 6

/* Best 3-D point for the corrected points xh (normalised): their
 * best-conditioned pair of rays (optri_point_of_corrected()), or eq. 40 on
 * them if no pair fixes X, then a Gauss-Newton polish of X.  Returns E
 * (normalised) of the point, whether the corrected points were consistent,
 * i.e. the reprojections of X -- the trilinear iteration can converge onto
 * a spurious component of the variety where all nine F_pq vanish but the
 * rays do not meet (lib/doc/math.md, "Safeguards") -- and in *cond how well
 * the best pair of rays fixes X (OPTRI_MIN_PARALLAX). */
static double point_from_corrected(const optri_track_t *trk, const double xh[][2], int settled,
                                   double Xh[4], int *consistent, double *cond)
{
    const int n = trk->n;
    const double(*xn)[2] = (const double(*)[2])trk->xn;
    double E_corr;
    const double best = optri_point_of_corrected(n, trk->P, trk->C, xn, xh, Xh, &E_corr);
    if (!(best > 0.0))
        optri_dlt(n, trk->P, xh, 1, Xh);
    *cond = best;
    /* Two views, a settled correction and its intersection: X is on both
     * rays (below), E is the correction's, and the caller needs it only to
     * be finite -- optri_point_finish() measures the point's own, in
     * pixels.  Saves two projections and two centre tests a point. */
    if (n == 2 && settled && best > 0.0) {
        *consistent = 1;
        return E_corr;
    }
    double E = optri_reprojection_error(n, trk->P, xn, Xh);
    /* Consistency (optri_e_consistent()).  Two views need no check: the
     * epipolar constraint is exactly the condition that the two rays meet
     * (and where X sits at a camera centre, E of X is that camera's
     * rounding, while the corrected points are exact). */
    *consistent = n == 2 || optri_e_consistent(E_corr, E);
    /* Two views need no polish once their correction has converged: the
     * intersection puts X on ray 0 and on a plane of ray 1 exactly
     * (optri_intersect2()), and the epipolar constraint puts the rest of
     * x^1 on it too, however narrow the angle of the rays.  With three
     * views the third ray meets only to the precision of the trilinear
     * fit; and a correction that ran long or hit the cap (gross outliers
     * converge slowly) is not at its fixed point.  Gauss-Newton on X
     * restores both. */
    if (n > 2 || !*consistent || !settled)
        optri_refine_point(n, trk->P, xn, Xh, &E);
    return E;
}

/* How well the rays of the point Xh's corrected points fix it, for the one
 * question asked of it, cond > OPTRI_MIN_PARALLAX: the conditioning of the
 * first pair of rays above that (so that a point the first pair fixes
 * costs two projections and one intersection, not the n (n - 1) / 2 of
 * every pair), else the best pair's.  A view whose centre Xh is at
 * contributes the ray of its observation; two views from one centre fix
 * nothing (their rays meet at the centre, wherever X is). */
static double rays_cond(const optri_rig_t *rig, const optri_track_t *trk, const double Xh[4])
{
    /* (n <= OPTRI_MAX_VIEWS always holds: it is said for the compiler of
     * a build with few views, which cannot see it.) */
    const int n = trk->n < OPTRI_MAX_VIEWS ? trk->n : OPTRI_MAX_VIEWS;
    double u[OPTRI_MAX_VIEWS][2], Xc[4], best = 0.0;
    int have[OPTRI_MAX_VIEWS] = {0};
    for (int i = 0; i < n; ++i)
        for (int j = i + 1; j < n; ++j) {
            if (rig->centre_of[trk->idx[i]] == rig->centre_of[trk->idx[j]])
                continue;
            for (int m = 0; m < 2; ++m) {
                const int k = m == 0 ? i : j;
                if (have[k])
                    continue;
                if (optri_at_centre(trk->P[k], Xh))
                    u[k][0] = trk->xn[k][0], u[k][1] = trk->xn[k][1];
                else
                    optri_project(trk->P[k], Xh, u[k]);
                have[k] = 1;
            }
            const double c = optri_intersect2(trk->P[i], trk->C[i], trk->P[j], u[i], u[j], Xc);
            if (c > best)
                best = c;
            if (best > OPTRI_MIN_PARALLAX)
                return best;
        }
    return best;
}

/* Another candidate, for doubtful three-view cases: optimal correction of
 * the track's view pair (i, j), i < j, with the rig's cached F, the point
 * from those two, polished over all the track's views. */
static double candidate_pair(const optri_rig_t *rig, const optri_track_t *trk,
                             const optri_options_t *opt, int i, int j, double Xh[4])
{
    const double(*xn)[2] = (const double(*)[2])trk->xn;
    double xp[2][2], xhp[2][2];
    int it;
    xp[0][0] = xn[i][0], xp[0][1] = xn[i][1], xp[1][0] = xn[j][0], xp[1][1] = xn[j][1];
    const int pair = optri_pair_index(trk->idx[i], trk->idx[j]);
    if (optri_correct2(rig->F[pair], &rig->F_basis[pair], (const double(*)[2])xp, opt, xhp, &it) <
            0 ||
        !(optri_intersect2(trk->P[i], trk->C[i], trk->P[j], xhp[0], xhp[1], Xh) > 0.0))
        return INFINITY;
    double E = optri_reprojection_error(trk->n, trk->P, xn, Xh);
    optri_refine_point(trk->n, trk->P, xn, Xh, &E);
    return E;
}

/* Near forward motion -- the point within a few degrees of the line through
 * two camera centres, so that it images close to an epipole -- the
 * trilinear projection can oscillate or settle in a local minimum
 * (lib/doc/math.md, "Safeguards").  5 degrees is generous: the failures
 * seen lie within about 1 degree, and the check costs a few dot products. */
static int near_baseline(const optri_track_t *trk, const double Xh[4])
{
    const double sin2_max = 0.0076; /* sin^2(5 deg) */
    for (int i = 0; i < trk->n; ++i)
        for (int j = i + 1; j < trk->n; ++j) {
            const double *Ci = trk->C[i], *Cj = trk->C[j];
            if (Ci[3] == 0.0 || Cj[3] == 0.0)
                continue;
            double v[3], b[3];
            for (int c = 0; c < 3; ++c) {
                v[c] = Xh[c] * Ci[3] - Ci[c] * Xh[3]; /* X - C_i, up to scale */
                b[c] = Cj[c] / Cj[3] - Ci[c] / Ci[3];
            }
            const double cx = v[1] * b[2] - v[2] * b[1], cy = v[2] * b[0] - v[0] * b[2],
                         cz = v[0] * b[1] - v[1] * b[0];
            const double vv = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
            const double bb = b[0] * b[0] + b[1] * b[1] + b[2] * b[2];
            if (cx * cx + cy * cy + cz * cz < sin2_max * vv * bb)
                return 1;
        }
    return 0;
}

/* The rescue of a doubtful three-view projection (lib/doc/math.md,
 * "Safeguards"): the linear solution and the optimum of every view pair,
 * each polished on all the views.  The best of them replaces Xh and *E
 * when it is lower; returns whether one was. */
static int rescue_3(const optri_rig_t *rig, const optri_track_t *trk, const optri_options_t *opt,
                    double Xh[4], double *E)
{
    const int n = trk->n;
    const double(*xn)[2] = (const double(*)[2])trk->xn;
    int replaced = 0;
    double Xc[4];
    optri_dlt(n, trk->P, xn, 1, Xc);
    double Ec = optri_reprojection_error(n, trk->P, xn, Xc);
    optri_refine_point(n, trk->P, xn, Xc, &Ec);
    if (Ec < *E)
        *E = Ec, memcpy(Xh, Xc, sizeof Xc), replaced = 1;
    for (int j = 1; j < n; ++j)
        for (int i = 0; i < j; ++i) {
            Ec = candidate_pair(rig, trk, opt, i, j, Xc);
            if (Ec < *E)
                *E = Ec, memcpy(Xh, Xc, sizeof Xc), replaced = 1;
        }
    return replaced;
}

/* Two or three views with distinct centres: the paper's correction.  *f
 * holds what the rig and the track say; the rest of the facts are
 * gathered here. */
static optri_status_t triangulate_23(const optri_rig_t *rig, const optri_track_t *trk,
                                     const optri_options_t *opt, optri_point_facts_t *f,
                                     optri_point_t *pt, double (*x_corr)[2])
{
    const int n = trk->n;
    const double(*xn)[2] = (const double(*)[2])trk->xn;
    double xh[3][2], Xh[4], T[3][3][3];
    optri_status_t st;
    int iters = 0;
    if (n == 2) {
        const int pair = optri_pair_index(trk->idx[0], trk->idx[1]);
        st = optri_correct2(rig->F[pair], &rig->F_basis[pair], xn, opt, xh, &iters);
    } else {
        /* The rig's tensor when the track is views 0, 1, 2; another triplet
         * of a larger rig costs its 27 determinants here. */
        const double(*Tt)[3][3] = (const double(*)[3][3])rig->T[0];
        if (!(trk->idx[0] == 0 && trk->idx[1] == 1 && trk->idx[2] == 2)) {
            if (optri_trifocal(trk->P[0], trk->P[1], trk->P[2], T) != OPTRI_OK)
                T[0][0][0] = NAN; /* cannot happen with distinct centres */
            Tt = (const double(*)[3][3])T;
        }
        st = optri_correct3(Tt, xn, opt, xh, &iters);
    }
    /* st is what the correction says of its own run: OPTRI_OK (stopped by
     * its rule), OPTRI_NOT_CONVERGED (its cap), OPTRI_DEGENERATE (it could
     * not start: the data sit where the variety is singular, off it). */
    int consistent = 0, beaten = 0;
    double E = INFINITY, cond = 0.0;
    if (st != OPTRI_DEGENERATE)
        E = point_from_corrected(trk, (const double(*)[2])xh,
                                 st == OPTRI_OK && iters <= SETTLED_ITERATIONS, Xh, &consistent,
                                 &cond);
    /* A two-view correction that converged is the answer, X the point its
     * points image.  Next to a camera centre -- where a match on its epipole
     * puts X -- the projection of X divides rounding by a tiny depth and
     * would move the other point; the correction's own points are exact
     * there (result.c).  (A three-view correction is exact only to its
     * tolerance, and its X is polished: the projections are the answer.) */
    int answer_is_correction = n == 2 && st == OPTRI_OK;
    if (n == 3 && (st != OPTRI_OK || !consistent || near_baseline(trk, Xh))) {
        /* The projection did not settle, or may have settled in a local
         * minimum: keep the best of it and the other candidates, and say
         * whether one of them beat it. */
        const double E_proj = E;
        if (rescue_3(rig, trk, opt, Xh, &E)) {
            cond = rays_cond(rig, trk, Xh);
            answer_is_correction = 0;
        }
        beaten = optri_e_beaten(E_proj, E);
    }
    f->found = isfinite(E);
    if (!f->found)
        optri_dlt(n, trk->P, xn, 1, Xh); /* the linear point, for what it is */
    f->rays_measured = 1;
    f->rays_cond = cond;
    f->capped = st == OPTRI_NOT_CONVERGED;
    f->primary_failed = st == OPTRI_DEGENERATE || !consistent || beaten;
    pt->iterations = iters;
    return optri_point_finish(rig, trk, Xh, answer_is_correction ? (const double(*)[2])xh : NULL,
                              f, pt, x_corr);
}

/* Four views or more, or three with two centres in common: the n-view
 * optimum (optimalN.c), whose report holds the facts of its search. */
static optri_status_t triangulate_n(const optri_rig_t *rig, const optri_track_t *trk,
                                    const optri_options_t *opt, optri_point_facts_t *f,
                                    optri_point_t *pt, double (*x_corr)[2])
{
    const int n = trk->n;
    const double(*xn)[2] = (const double(*)[2])trk->xn;
    double Xh[4], T[OPTRI_MAX_TRIPLETS][3][3][3];
    const double(*Tn)[3][3][3] = NULL;
    /* The projection solvers need the tensors of the track's consecutive
     * triplets: the rig's for a full track, else made here (a partial track
     * can be any of the rig's C(n, 3) triplets). */
    if (opt->solver != OPTRI_SOLVER_FAST && n >= 4) {
        Tn = (const double(*)[3][3][3])rig->T;
        if (!trk->full) {
            /* (t < OPTRI_MAX_TRIPLETS always holds: it is said for the
             * compiler of a build too small to have n >= 4.) */
            for (int t = 0; t + 2 < n && t < OPTRI_MAX_TRIPLETS; ++t)
                if (optri_trifocal(trk->P[t], trk->P[t + 1], trk->P[t + 2], T[t]) != OPTRI_OK)
                    T[t][0][0][0] = NAN;
            Tn = (const double(*)[3][3][3])T;
        }
    }
    optri_nview_report_t rep;
    const double E = optri_optimal_n(n, trk->P, trk->C, Tn, xn, opt, Xh, &rep);
    f->found = isfinite(E);
    if (!f->found)
        optri_dlt(n, trk->P, xn, 1, Xh); /* the linear point, for what it is */
    f->rays_measured = 1;
    f->rays_cond = f->found ? rays_cond(rig, trk, Xh) : 0.0;
    f->capped = !rep.stationary;
    f->primary_failed = rep.beaten;
    /* The wider candidate set runs whenever the primary was beaten. */
    f->confirmed = rep.beaten && !rep.unsettled;
    pt->iterations = rep.iterations;
    return optri_point_finish(rig, trk, Xh, NULL, f, pt, x_corr);
}

/* The DLT on the pixels, with the matrices as given up to one common power
 * of two (the rows weigh each view by its matrix's scale: this is
 * cv::triangulatePoints); on a degenerate rig or track, also the answer of
 * the optimal method, reported for what it is. */
static optri_status_t triangulate_linear(const optri_rig_t *rig, const optri_track_t *trk,
                                         optri_point_facts_t *f, optri_point_t *pt,
                                         double (*x_corr)[2])
{
    double Xh[4], Pp[OPTRI_MAX_VIEWS][3][4];
    const int nv = trk->n < OPTRI_MAX_VIEWS ? trk->n : OPTRI_MAX_VIEWS; /* (as in rays_cond()) */
    int e_max = rig->P_exp[trk->idx[0]];
    for (int m = 1; m < nv; ++m)
        if (rig->P_exp[trk->idx[m]] > e_max)
            e_max = rig->P_exp[trk->idx[m]];
    int rescale = 0;
    for (int m = 0; m < nv; ++m)
        rescale = rescale || rig->P_exp[trk->idx[m]] != e_max;
    const double(*P_lin)[3][4] = (const double(*)[3][4])rig->P_pix;
    if (!trk->full || rescale) {
        for (int m = 0; m < nv; ++m) {
            const int d = rig->P_exp[trk->idx[m]] - e_max;
            if (d == 0)
                memcpy(Pp[m], rig->P_pix[trk->idx[m]], sizeof Pp[m]);
            else
                for (int r = 0; r < 3; ++r)
                    for (int c = 0; c < 4; ++c)
                        Pp[m][r][c] = ldexp(rig->P_pix[trk->idx[m]][r][c], d);
        }
        P_lin = (const double(*)[3][4])Pp;
    }
    /* What the DLT says of its run: OPTRI_NOT_CONVERGED (the SVD's sweep
     * cap), OPTRI_DEGENERATE (its null space is a line), an error (no
     * point). */
    const optri_status_t lin = optri_dlt(trk->n, P_lin, (const double(*)[2])trk->x_pix, 0, Xh);
    f->found = lin >= 0;
    f->dlt_line = lin == OPTRI_DEGENERATE;
    f->capped = lin == OPTRI_NOT_CONVERGED;
    pt->iterations = 0;
    return optri_point_finish(rig, trk, Xh, NULL, f, pt, x_corr);
}

optri_status_t optri_point_triangulate(const optri_rig_t *rig, const optri_options_t *opt,
                                       optri_status_t support, const double x_pix[][2],
                                       const uint32_t *mask, optri_point_t *pt, double (*x_corr)[2])
{
    optri_track_t trk;
    optri_status_t st = optri_track_gather(rig, x_pix, mask, &trk);
    if (st < 0) {
        optri_point_fill_nan(pt, st, rig->n_views, x_corr);
        return st;
    }
    /* A point seen from one centre only is not determined, whatever the
     * method (its rays meet only there): the linear point stands for it. */
    const int centres = optri_track_centres(rig, &trk);
    optri_point_facts_t f = optri_point_facts_init(support != OPTRI_DEGENERATE, centres);
    f.min_angle_deg = opt->min_angle_deg;
    if (opt->method == OPTRI_METHOD_LINEAR || !optri_point_views_fix(&f))
        return triangulate_linear(rig, &trk, &f, pt, x_corr);
    if (trk.n <= 3 && centres == trk.n)
        return triangulate_23(rig, &trk, opt, &f, pt, x_corr);
    return triangulate_n(rig, &trk, opt, &f, pt, x_corr);
}

optri_status_t optri_rig_triangulate(const optri_rig_t *rig, const optri_options_t *opt,
                                     const double x_pix[][2], optri_result_t *res)
{
    if (!res)
        return OPTRI_ERR_NULL;
    const optri_options_t def = optri_options_default();
    if (!opt)
        opt = &def;
    optri_status_t st;
    if (!rig || !x_pix)
        st = OPTRI_ERR_NULL;
    else if (optri_options_check(opt) != OPTRI_OPTION_NONE)
        st = OPTRI_ERR_OPTION;
    else
        st = optri_rig_supports(rig, opt->method);
    if (st < 0) {
        optri_result_fill_nan(res, st, 0);
        return st;
    }
    /* Views past n_views are NaN in every result; the rest is written by
     * optri_point_finish(). */
    optri_result_fill_nan(res, OPTRI_OK, rig->n_views);
    optri_point_t pt;
    /* Through the outlier rule, which is the policy itself when it is off. */
    st = optri_point_robust(rig, opt, st, x_pix, NULL, &pt, res->x_corr_pix);
    optri_result_from_point(&pt, res);
    return st;
}

optri_status_t optri_triangulate(int n_views, const double P_pix[][3][4], const double x_pix[][2],
                                 const optri_options_t *opt, optri_result_t *res)
{
    if (!res)
        return OPTRI_ERR_NULL;
    optri_rig_t rig;
    optri_status_t st = optri_rig_init(&rig, n_views, P_pix, OPTRI_DEFAULT_F0);
    if (st < 0) {
        optri_result_fill_nan(res, st, 0);
        return st;
    }
    return optri_rig_triangulate(&rig, opt, x_pix, res);
}
