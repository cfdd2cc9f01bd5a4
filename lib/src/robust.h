/*
 * robust.h (internal) -- robust tracks: the outlier rule of
 * optri_options_t.robust, and the answer of a point under it, above the
 * per-point policy (robust.c; lib/doc/math.md, "Robust tracks").  It calls
 * optri_point_triangulate() on candidate view sets and never restates how a
 * set is solved; the status it ends with is optri_robust_status()'s.
 */
#ifndef OPTRI_SRC_ROBUST_H
#define OPTRI_SRC_ROBUST_H

#include "optri/optri.h"
#include "result.h"

#ifdef __cplusplus
extern "C" {
#endif

/*
 * The upper tail Q = P(chi^2_dof > x) of the chi-square distribution with
 * dof = 1 .. 2 OPTRI_MAX_VIEWS - 3 degrees of freedom, for x >= 0 (1 for
 * x <= 0, 0 for x = +inf, NaN for NaN).  Computed as a sum of positive
 * terms (no cancellation in the tail the rule reads), 1 + dof / 2 terms.
 */
double optri_chi2_tail(int dof, double x);

/*
 * Whether a point passes the rule opt->robust (not OPTRI_ROBUST_OFF): its
 * views (bit k: view k of the rig), the observations x_pix and corrected
 * points x_corr (rig->n_views pairs each), and its err_px2.  PX: every
 * view's distance from its corrected point is at most opt->robust_px.
 * CHI2: optri_chi2_tail(2n - 3, err_px2 / robust_px^2) >= 1 - confidence
 * for its n views.  NaN fails.
 */
int optri_robust_passes(const optri_options_t *opt, int n_views, const double x_pix[][2],
                        uint32_t views, const double x_corr[][2], double err_px2);

/*
 * One point under the outlier rule: optri_point_triangulate() with the same
 * arguments and contract, when opt->robust is OPTRI_ROBUST_OFF or the point
 * of all its views passes and is not OPTRI_BEHIND_CAMERA (a wrong view in
 * forward motion can pull the optimum behind a camera at an E that passes).
 * Otherwise the views are dropped r = 1 ..
 * min(opt->max_rejected, n - 2) at a time: every set of n - r views is
 * solved by optri_point_triangulate(), and the first r at which a set's
 * point is a candidate (optri_robust_candidate(): OPTRI_OK, or
 * OPTRI_SMALL_ANGLE) and passes answers, with the least err_px2 among them
 * (the first enumerated on an exact tie).  pt->rejected names the views
 * left out, the status is optri_robust_status()'s; when no set passes, a
 * point of all the views that passed keeps its own status.  At most
 * 1 + sum_{r=1..max_rejected} C(n, r) solves.
 */
optri_status_t optri_point_robust(const optri_rig_t *rig, const optri_options_t *opt,
                                  optri_status_t support, const double x_pix[][2],
                                  const uint32_t *mask, optri_point_t *pt, double (*x_corr)[2]);

#ifdef __cplusplus
}
#endif

#endif
