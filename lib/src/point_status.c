/*
 * point_status.c -- the one answer to "what is this point's status"
 * (point_status.h; lib/doc/math.md, "A point's status" and "Degenerate").
 * Every method's point comes here once, from optri_point_finish(), with
 * what was measured about it; the thresholds are those of tolerances.h.
 */
#include "point_status.h"

#include <math.h>

#include "tolerances.h"

optri_point_facts_t optri_point_facts_init(int rig_fixes_points, int centres)
{
    optri_point_facts_t f = {0};
    f.rig_fixes_points = rig_fixes_points;
    f.centres = centres;
    return f;
}

int optri_point_views_fix(const optri_point_facts_t *f)
{
    /* Rays from one centre meet only there, wherever the point is; a rig
     * whose centres coincide fixes nothing by the two- and three-view
     * constraints (support.c). */
    return f->rig_fixes_points && f->centres >= 2;
}

int optri_point_determined(const optri_point_facts_t *f)
{
    /* The ray test is written so that NaN fails. */
    return optri_point_views_fix(f) && f->found && !f->dlt_line &&
           (!f->rays_measured || f->rays_cond > OPTRI_MIN_PARALLAX);
}

/* Step 4: agreement of the depth signs across views.  All behind is a
 * mirrored world frame, or a far point that noise pushed through infinity:
 * consistent, so OK. */
static optri_status_t depth_verdict(const optri_depths_t *d)
{
    if (d->flat)
        return OPTRI_DEGENERATE; /* at infinity in that image */
    return d->front && d->behind ? OPTRI_BEHIND_CAMERA : OPTRI_OK;
}

optri_status_t optri_point_status(const optri_point_facts_t *f)
{
    if (!optri_point_determined(f))
        return OPTRI_DEGENERATE;
    /* The best point found, but not known to be settled: the primary did
     * not finish, or failed and nothing wider vouched for what replaced
     * it (three views have no wider search: a candidate that beats the
     * projection is the answer, flagged). */
    if (f->capped || (f->primary_failed && !f->confirmed))
        return OPTRI_NOT_CONVERGED;
    if (!isfinite(f->err_px2))
        return OPTRI_DEGENERATE;
    if (f->projective)
        return OPTRI_OK; /* no metric depth, no infinity to check */
    if (f->at_infinity || !f->X_finite)
        return OPTRI_DEGENERATE;
    const optri_status_t st = depth_verdict(&f->depths);
    /* The opt-in flag, on points otherwise ok only: the others are flagged
     * already.  An angle of NaN (no two rays) is not below it. */
    if (st == OPTRI_OK && f->min_angle_deg > 0.0 && f->angle_deg < f->min_angle_deg)
        return OPTRI_SMALL_ANGLE;
    return st;
}

optri_status_t optri_robust_status(optri_status_t solved, optri_inliers_t inliers)
{
    switch (inliers) {
    case OPTRI_INLIERS_ALL:
        return solved;
    case OPTRI_INLIERS_SUBSET:
        /* The opt-in angle flag outranks the left-out views, which
         * `rejected` still names: the caller asked to hear of it. */
        return solved == OPTRI_SMALL_ANGLE ? OPTRI_SMALL_ANGLE : OPTRI_VIEWS_LEFT_OUT;
    case OPTRI_INLIERS_NONE:
        break;
    }
    return solved == OPTRI_DEGENERATE ? OPTRI_DEGENERATE : OPTRI_NO_INLIERS;
}

int optri_robust_candidate(optri_status_t st)
{
    return st == OPTRI_OK || st == OPTRI_SMALL_ANGLE;
}

int optri_status_determined(optri_status_t st)
{
    return st >= 0 && st != OPTRI_DEGENERATE;
}

optri_status_t optri_cheirality(int n, const double P[][3][4], const double sign[],
                                const double Xh[4])
{
    optri_depths_t d;
    optri_depth_votes(n, P, sign, Xh, &d);
    return depth_verdict(&d);
}
