/*
 * optimalN.h (internal) -- the maximum-likelihood point of n >= 4 views:
 * the primary solution (optimal correction, OPTRI_SOLVER_FAST: in the
 * variety's own coordinates, point_lm.h; PAPER / NORMAL: the paper's
 * stacked trilinear constraints, correctN.c), the proof that it is the
 * global minimum (certify.h), and, where the proof fails, the rescue: other
 * starts, each polished, the best kept.
 */
#ifndef OPTRI_SRC_OPTIMALN_H
#define OPTRI_SRC_OPTIMALN_H

#include "optri/optri.h"

#ifdef __cplusplus
extern "C" {
#endif

/* What happened to one point. */
typedef struct optri_nview_report {
    int iterations; /* of the primary solution: correction iterations, or
                       Levenberg-Marquardt steps for OPTRI_SOLVER_FAST   */
    int certified;  /* the returned point is proved the global minimum  */
    int rescued;    /* the proof failed on the primary: candidates ran  */
    int beaten;     /* the primary was not the best point (or, for the
                       projection solvers, not consistent or not settled) */
    int unsettled;  /* even the widest candidate set improved on the
                       first rescue: the answer is the best found, not
                       known to be the best there is                     */
    int stationary; /* the returned point is stationary to opt->tol     */
    int candidates; /* candidate points polished in the rescue          */
} optri_nview_report_t;

/*
 * The point minimising E = sum_k ||x_k - pi(P_k X)||^2 over n >= 2 views
 * (the rig's normalised units).
 *
 * @param[in]  n    views, 2 .. OPTRI_MAX_VIEWS.
 * @param[in]  P    n normalised matrices (the rig's P, in track order).
 * @param[in]  C    their centres (the rig's C, unit homogeneous).
 * @param[in]  T    n - 2 trifocal tensors of the consecutive triplets, for
 *                  the PAPER and NORMAL solvers (NULL for FAST).
 * @param[in]  x    n observed points, f0-normalised.
 * @param[in]  opt  valid options.
 * @param[out] Xh   the point (unit norm, Xh[3] >= 0).
 * @param[out] rep  what happened.
 * @return E of Xh (normalised), +inf when no point was found.
 */
double optri_optimal_n(int n, const double P[][3][4], const double C[][4],
                       const double (*T)[3][3][3], const double x[][2], const optri_options_t *opt,
                       double Xh[4], optri_nview_report_t *rep);

#ifdef __cplusplus
}
#endif

#endif
