/*
 * point_lm.h (internal) -- the reprojection error minimised over the 3-D
 * point itself: Levenberg-Marquardt on X for any number of views.
 *
 * This is the optimal correction of the paper written in the variety's own
 * coordinates.  The consistent point sets of n views form a 3-dimensional
 * variety in the 2n-dimensional space of image coordinates, parametrised by
 * the 3-D point: xbar = pi(X).  Its tangent space at pi(X) is spanned by
 * the three columns of the 2n x 3 Jacobian A of the projections, so
 * projecting the data onto the tangent space -- one step of the paper's
 * iteration, which uses the constraints' normal space instead -- is the
 * 3 x 3 least-squares solve (A^T A) dX = A^T (x - pi(X)): a Gauss-Newton
 * step on X.  The fixed points are the same (the critical points of the
 * distance from the data to the variety); the cost is a 3 x 3 system for any
 * n instead of a rank-(2n - 3) generalised inverse, and every iterate is an
 * exact projection, so the claimed E is always the reprojection error of X.
 */
#ifndef OPTRI_SRC_POINT_LM_H
#define OPTRI_SRC_POINT_LM_H

#include "optri/optri.h"

#ifdef __cplusplus
extern "C" {
#endif

/*
 * Minimise E(X) = sum_k ||x_k - pi(P_k X)||^2 over the homogeneous point
 * Xh, started at Xh, by Newton steps (the full Hessian where it is positive
 * definite, its Gauss-Newton part elsewhere), damped (Levenberg-Marquardt)
 * only when a step fails to lower E.  Each step works in the affine chart of
 * Xh's largest coordinate, so the point may walk out to infinity and beyond
 * (where the optimum of a far, noisy point can lie) without a singular
 * parametrisation.  A step is kept only if it lowers E, so the result is
 * never worse than the start.
 *
 * @param[in]     n       views, >= 2.
 * @param[in]     P       n matrices, in the units of x.
 * @param[in]     x       n observed points.
 * @param[in,out] Xh      start in, the best point found out (unit norm,
 *                        Xh[3] >= 0).
 * @param[in]     max_it  iteration cap (>= 1).
 * @param[in]     tol     stop when the Newton model predicts a gain below
 *                        tol * E.
 * @param[out]    iters   steps taken (may be NULL).
 * @return E at the returned Xh (units of x squared); +inf when the start
 *         lies on a camera's principal plane in some view (no projection).
 *         *stationary (may be NULL) is 1 when the predicted gain fell below
 *         tol * E, i.e. Xh is a stationary point to that precision, and 0
 *         when the cap was hit or no step could lower E any more.
 */
double optri_lm_point(int n, const double P[][3][4], const double x[][2], double Xh[4], int max_it,
                      double tol, int *iters, int *stationary);

#ifdef __cplusplus
}
#endif

#endif
