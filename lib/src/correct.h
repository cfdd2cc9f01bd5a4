/*
 * correct.h (internal) -- optimal correction of image points onto the
 * variety of consistent point sets: the epipolar variety for two views
 * (correct2.c), the trilinear variety for three (correct3.c), and the
 * stacked trilinear constraints of the consecutive triplets for four or
 * more (correctN.c, the PAPER and NORMAL solvers of N views) -- and the
 * stopping rule of the two iterative ones (correct3.c, correctN.c; the
 * two-view correction is exact).
 *
 * All points are f0-normalised inhomogeneous coordinates (x/f0, y/f0); the
 * third homogeneous coordinate is 1 and never moves (the paper's
 * P_k = diag(1, 1, 0)).  A correction's return value says how its run
 * ended (stopped by its rule, at its cap, or unable to start); what that
 * means for the point is point_status.c's.
 */
#ifndef OPTRI_SRC_CORRECT_H
#define OPTRI_SRC_CORRECT_H

#include <float.h>
#include <math.h>

#include "optri/optri.h"
#include "tolerances.h"

#ifdef __cplusplus
extern "C" {
#endif

/*
 * Two views: minimise ||x0 - xh0||^2 + ||x1 - xh1||^2 subject to
 * xh0^T F xh1 = 0 (lib/doc/math.md, "Two views"), exactly: the global minimum at
 * any distance from the epipoles, by the root of a monotone scalar
 * equation (correct2.c).
 *
 * @param[in]  F      normalised fundamental matrix, x0^T F x1 = 0.
 * @param[in]  basis  optri_f_basis() of F, or NULL to compute it here.
 * @param[in]  x      the two observed points.
 * @param[out] xh     the corrected points; x itself where the data satisfy
 *                    the constraint to rounding (a match on its epipole).
 * @param[out] iters  Newton steps used (0 for data on the constraint).
 * @return OPTRI_OK, OPTRI_NOT_CONVERGED (opt->max_iterations reached; xh is
 *         the last iterate), OPTRI_DEGENERATE (non-finite input).
 */
optri_status_t optri_correct2(const double F[3][3], const optri_f_basis_t *basis,
                              const double x[2][2], const optri_options_t *opt, double xh[2][2],
                              int *iters);

/* The basis of F, once per pair (rig.c).  e0, e1: the homogeneous
 * epipoles (e0^T F = 0, F e1 = 0), best the images of the other camera's
 * centre, exact to rounding; NULL: from F's null vectors. */
void optri_f_basis(const double F[3][3], const double e0[3], const double e1[3],
                   optri_f_basis_t *basis);

/*
 * Three views: minimise sum_k ||x_k - xh_k||^2 subject to the nine
 * trilinear constraints F_pq(xh0, xh1, xh2) = 0 (paper, sections 5-8),
 * solving each linearised step with the rank-3 generalised inverse
 * (eq. 33-35), by the paper's 9x9 path or the equivalent 6x6 one
 * (opt->solver).
 *
 * Data that satisfy the constraints to rounding are returned as they are
 * (iters 0), also where J loses rank (two views on their mutual epipoles).
 *
 * @return OPTRI_OK, OPTRI_NOT_CONVERGED, OPTRI_DEGENERATE (J has rank < 3
 *         at data off the variety: the trifocal geometry collapses there).
 */
optri_status_t optri_correct3(const double T[3][3][3], const double x[3][2],
                              const optri_options_t *opt, double xh[3][2], int *iters);

/*
 * n >= 4 views: minimise sum_k ||x_k - xh_k||^2 subject to the trilinear
 * constraints of the consecutive triplets (k, k+1, k+2), stacked, each step
 * solved with the rank-(2n - 3) truncated generalised inverse (lib/doc/math.md,
 * "N views"), by the SVD of the stacked Jacobian (OPTRI_SOLVER_PAPER) or the
 * eigensystem of J^T J (OPTRI_SOLVER_NORMAL).
 *
 * @param[in]  n   views, 4 .. OPTRI_MAX_VIEWS.
 * @param[in]  T   n - 2 normalised trifocal tensors, T[k] of views k, k+1,
 *                 k+2 (eq. 43).
 * @return as optri_correct3().  The stacked constraints can be met on an
 *         extra component of their zero set where the rays do not meet
 *         (lib/doc/math.md, "Safeguards"): the caller must check
 *         the corrected points against the point they define.
 */
optri_status_t optri_correctN(int n, const double T[][3][3][3], const double x[][2],
                              const optri_options_t *opt, double xh[][2], int *iters);

/*
 * The shared stopping rule, fed one E per iteration (lib/doc/math.md,
 * "Stopping"; its constants, with their reasons, are in tolerances.h).  It
 * stops when E has stopped changing:
 *  - |dE| <= tol * E_prev (opt->tol), or
 *  - |dE| is at the rounding floor 2 u eps sqrt(E), u = OPTRI_STOP_ULPS:
 *    far more than tol * E when E is small; or
 *  - |dE| is already tiny (OPTRI_STOP_STAGNATION relative) and no longer
 *    shrinking: rounding noise, whatever its exact size.
 * A genuinely oscillating iteration changes E by far more and runs to the
 * cap.
 */

typedef struct optri_stop {
    double E_prev;  /* < 0: no previous value */
    double dE_prev; /* < 0: no previous change */
} optri_stop_t;

static inline optri_stop_t optri_stop_init(void)
{
    optri_stop_t s = {-1.0, -1.0};
    return s;
}

static inline int optri_converged(optri_stop_t *s, double E, double tol)
{
    if (s->E_prev < 0.0) {
        s->E_prev = E;
        return 0;
    }
    const double dE = fabs(E - s->E_prev);
    const int done =
        dE <= tol * s->E_prev + 2.0 * OPTRI_STOP_ULPS * DBL_EPSILON * sqrt(s->E_prev) ||
        (s->dE_prev >= 0.0 && dE <= OPTRI_STOP_STAGNATION * s->E_prev && dE >= s->dE_prev);
    s->E_prev = E;
    s->dE_prev = dE;
    return done;
}

#ifdef __cplusplus
}
#endif

#endif
