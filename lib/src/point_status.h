/*
 * point_status.h (internal) -- a point's status, decided once: the facts
 * the solvers and the finishing of a result measured about one point, and
 * the one function that turns them into OPTRI_OK, OPTRI_NOT_CONVERGED,
 * OPTRI_BEHIND_CAMERA or OPTRI_DEGENERATE (lib/doc/math.md, "A point's
 * status" and "Degenerate").  The solvers report facts; none of them
 * decides a status.
 */
#ifndef OPTRI_SRC_POINT_STATUS_H
#define OPTRI_SRC_POINT_STATUS_H

#include "optri/optri.h"
#include "reconstruct.h"

#ifdef __cplusplus
extern "C" {
#endif

/*
 * What is known about one point.  Zero is "not known" throughout: facts
 * that nobody measured count against the point (found = 0 is degenerate).
 * The per-point policy (triangulate.c) fills the first three groups, and
 * optri_point_finish() (result.c) the last, from the outputs it writes.
 */
typedef struct optri_point_facts {
    /* Whether the views can fix a point at all. */
    int rig_fixes_points; /* optri_rig_supports() did not say OPTRI_DEGENERATE
                             for the method                                 */
    int centres;          /* distinct camera centres among the point's views */

    /* What the method found. */
    int found;         /* a point of finite E (0: the linear point stands in
                          for none)                                          */
    int dlt_line;      /* the linear method: the DLT's null space is a line
                          (optri_dlt() said so: the rays are one line)       */
    int rays_measured; /* rays_cond was measured (the optimal method; the
                          linear method asks its DLT instead)                */
    double rays_cond;  /* the sine of the angle at which the best-conditioned
                          pair of the point's rays meet (optri_intersect2()) */

    /* Whether it settled. */
    int capped;         /* the iteration behind the point stopped at its cap
                           (correction, SVD sweeps), or, for n >= 4 views, the
                           point returned is not stationary                  */
    int primary_failed; /* the primary solution could not start (its
                           Jacobian lost rank), was inconsistent (its points
                           are not the projections of one point), or another
                           candidate beat it (optri_e_beaten())             */
    int confirmed;      /* after primary_failed, a wider search ran and found
                           nothing better than the point returned            */

    /* What the outputs show (optri_point_finish()). */
    int projective;       /* the rig's frame has no metric depth (a rig from F
                             alone): no infinity, no depth signs            */
    double err_px2;       /* the reported reprojection error                */
    int at_infinity;      /* beyond 1 / OPTRI_MIN_PARALLAX baselines, or w = 0 */
    int X_finite;         /* every coordinate of X_world is finite           */
    optri_depths_t depths; /* the depth votes of the point's views           */
    double angle_deg;      /* the triangulation angle (optri_result_t)       */

    /* What the caller asked for. */
    double min_angle_deg; /* opt->min_angle_deg: 0, or the flag's angle      */
} optri_point_facts_t;

/* The facts before anything is measured: zero but for what the rig and the
 * track say of the point's views. */
optri_point_facts_t optri_point_facts_init(int rig_fixes_points, int centres);

/* Whether the point's views can fix a point at all: the rig fixes points
 * for the method, and the views have two distinct centres at least (rays
 * from one centre meet only there).  When they cannot, the linear point
 * stands for the answer (triangulate.c), degenerate. */
int optri_point_views_fix(const optri_point_facts_t *f);

/*
 * Whether the data determine the point: the views can fix one
 * (optri_point_views_fix()), the method found one, and its rays
 * are not one line -- the DLT's null space is not a line (linear method),
 * the best pair of rays meet at an angle above OPTRI_MIN_PARALLAX (optimal
 * method).  The first half of optri_point_status(): a point that is not
 * determined is OPTRI_DEGENERATE, and optri_point_finish() writes the
 * correction's own points for it (any point of a line would do for X).
 */
int optri_point_determined(const optri_point_facts_t *f);

/*
 * The status of a point, from its facts, in this order (lib/doc/math.md,
 * "A point's status"):
 *  1. OPTRI_DEGENERATE when the data do not determine the point
 *     (optri_point_determined());
 *  2. OPTRI_NOT_CONVERGED when the iteration behind it hit its cap, or its
 *     primary solution failed and no wider search confirmed the point;
 *  3. OPTRI_DEGENERATE when err_px2 is not finite; OPTRI_OK in a projective
 *     frame; OPTRI_DEGENERATE at infinity or with X_world not finite;
 *  4. the depth votes: OPTRI_DEGENERATE when a view has the point on its
 *     principal plane (or a non-finite depth), OPTRI_BEHIND_CAMERA when the
 *     signs disagree, else OPTRI_OK (all one sign, or no vote at all);
 *  5. an OPTRI_OK point is OPTRI_SMALL_ANGLE when the caller asked for the
 *     flag (min_angle_deg > 0) and its angle is below it.
 */
optri_status_t optri_point_status(const optri_point_facts_t *f);

/* What the outlier rule (robust.c) found for a point: every view passed
 * together, a smaller set passed, or no set of two or more views did. */
typedef enum optri_inliers {
    OPTRI_INLIERS_ALL = 0,
    OPTRI_INLIERS_SUBSET = 1,
    OPTRI_INLIERS_NONE = 2
} optri_inliers_t;

/*
 * The status of a point under the outlier rule, from the status
 * optri_point_status() gave the point answered with (`solved`) and what the
 * rule found (lib/doc/math.md, "Robust tracks"):
 *  - ALL: `solved`, as without the rule;
 *  - SUBSET: OPTRI_VIEWS_LEFT_OUT (a subset is a candidate only when its
 *    point is OPTRI_OK or OPTRI_SMALL_ANGLE, optri_robust_candidate(), so
 *    the left-out views are all that is wrong), or OPTRI_SMALL_ANGLE when
 *    that is the chosen subset's status (the opt-in flag outranks it;
 *    `rejected` still names the views left out);
 *  - NONE: OPTRI_DEGENERATE stays (the views do not determine the point,
 *    which outranks any disagreement), anything else is OPTRI_NO_INLIERS --
 *    never a silent OPTRI_OK.
 */
optri_status_t optri_robust_status(optri_status_t solved, optri_inliers_t inliers);

/*
 * Whether a subset's point of status st may answer a failing point under
 * the outlier rule: OPTRI_OK, or OPTRI_SMALL_ANGLE (ok but for the opt-in
 * angle flag, which does not make the point wrong).
 */
int optri_robust_candidate(optri_status_t st);

/*
 * Whether a point of status st is one its data determine, and so one that
 * has a covariance: a point was found (st >= 0) and its status is not
 * OPTRI_DEGENERATE -- the verdict of optri_point_status() for a point
 * optri_point_determined() refuses, or at infinity, on a principal plane.
 * Not-converged and behind-camera points are determined: their covariance
 * is that of the point returned.
 */
int optri_status_determined(optri_status_t st);

/*
 * The cheirality verdict of Xh alone: step 4 of optri_point_status() on
 * optri_depth_votes() (lib/doc/math.md, "Cheirality").  Any n.
 */
optri_status_t optri_cheirality(int n, const double P[][3][4], const double sign[],
                                const double Xh[4]);

#ifdef __cplusplus
}
#endif

#endif
