/*
 * certify.h (internal) -- a proof, for one point, that a local minimum of
 * the reprojection error is the global one.
 *
 * The idea is Hartley & Seo's ("Verifying global minima for L2
 * minimization problems", CVPR 2008): find a convex region that holds every
 * point at least as good as the candidate, and show that the error is
 * convex on it.  A stationary point of a convex function is its minimum on
 * a convex set, so nothing anywhere beats the candidate.  The test is
 * sufficient, not necessary: it fails where the error really is not convex
 * near its minimum (forward motion, very short baselines, gross noise), and
 * there the caller looks further.  The derivation, in the notation of the
 * code, is in certify.c.
 */
#ifndef OPTRI_SRC_CERTIFY_H
#define OPTRI_SRC_CERTIFY_H

#include "optri/optri.h"

#ifdef __cplusplus
extern "C" {
#endif

/*
 * Is Xh the global minimum over all of projective 3-space (points behind
 * cameras and at infinity included) of E(X) = sum_k ||x_k - pi(P_k X)||^2?
 *
 * @param[in] n   views, >= 2.
 * @param[in] P   n matrices, in the units of x (f0-normalised, unit norm:
 *                the rig's).
 * @param[in] x   n observed points.
 * @param[in] Xh  the candidate, a stationary point of E (homogeneous).
 * @return 1 when proved, 0 when the test cannot tell (never 1 for a point
 *         some other point beats by more than rounding).
 */
int optri_certify_global_min(int n, const double P[][3][4], const double x[][2],
                             const double Xh[4]);

#ifdef __cplusplus
}
#endif

#endif
