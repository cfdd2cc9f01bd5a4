/*
 * reconstruct.h (internal) -- the 3-D point from image points (paper,
 * section 9), its refinement, and cheirality.
 */
#ifndef OPTRI_SRC_RECONSTRUCT_H
#define OPTRI_SRC_RECONSTRUCT_H

#include "optri/optri.h"

#ifdef __cplusplus
extern "C" {
#endif

/*
 * Homogeneous least squares on the rows of eq. 40,
 *   x_k P_k^3 - P_k^1,   y_k P_k^3 - P_k^2,
 * for n views: Xh is the right singular vector of the smallest singular
 * value, unit norm, sign chosen so that Xh[3] >= 0.  With normalize_rows the
 * rows are scaled to unit length first (better conditioned; used on
 * corrected points), without it the rows are exactly OpenCV's (the linear
 * baseline).  Points are in the units of P.
 * Returns OPTRI_OK, OPTRI_NOT_CONVERGED (SVD sweep cap) or OPTRI_DEGENERATE
 * (the two smallest singular values tie, so the point is not fixed).
 */
optri_status_t optri_dlt(int n, const double P[][3][4], const double x[][2], int normalize_rows,
                         double Xh[4]);

/*
 * The meeting point of the rays of two consistent image points (x0 and x1
 * satisfy the epipolar constraint of P0, P1), in closed form: the point of
 * ray 0 -- its anchor (C0, the unit centre of P0, or for an affine P0 a
 * finite point of the ray) moved along its direction -- on the plane of
 * ray 1 (of its two) that ray 0 crosses at the larger angle.  X is on ray 0
 * to rounding however narrow the angle, so its projections into view 0
 * stay exact; only its place along the ray inherits 1 / angle.  About 70
 * flops against the ~2000 of a 4x4 Jacobi SVD.  Xh is unit norm with
 * Xh[3] >= 0.
 * Returns the sine of that angle, in [0, 1]: how well the rays fix the
 * point; 0 (Xh untouched) when ray 0 lies in both planes (the rays are one
 * line) or is parallel to ray 1, to rounding (a sine below 1e-14).
 */
double optri_intersect2(const double P0[3][4], const double C0[4], const double P1[3][4],
                        const double x0[2], const double x1[2], double Xh[4]);

/* Project Xh through P; returns the third coordinate (the projective depth
 * up to the sign of det M). */
double optri_project(const double P[3][4], const double Xh[4], double x[2]);

/*
 * Whether Xh sits at the centre of camera P to working precision: |P Xh|
 * within OPTRI_AT_CENTRE of |P| |Xh| (Frobenius norm), i.e. Xh in the null
 * space of P to that precision.  A match on its epipole puts the optimal
 * point there (the ray of the other view is the baseline).  The projection
 * of such a point is rounding divided by rounding, while every ray of the
 * camera passes through it: the view's observation is its own corrected
 * point, it adds nothing to E, and its depth has no sign.  1e-12 of the
 * scale of a unit-norm Xh is far below any resolvable distance to a camera,
 * and far above the rounding of P Xh (~1e-16).  Affine cameras have their
 * centre at infinity: a finite point is never at it.
 */
#define OPTRI_AT_CENTRE 1e-12
int optri_at_centre(const double P[3][4], const double Xh[4]);

/*
 * Whether Xh is near the centre of camera P: |P Xh| within
 * OPTRI_NEAR_CENTRE of |P| |Xh|.  Projecting through P multiplies the
 * rounding of Xh by about |P| |Xh| / |P Xh|: beyond 100 that is ~1e-11 px
 * and more, worse than a two-view correction's own points (exact to the
 * rounding of F, 1e-13 .. 1e-12 px), which then serve as the corrected
 * points (result.c).  Ordinary points have ratios of 2 .. 20; matches next
 * to an epipole put the point next to a centre, where the ratio grows
 * without bound.
 */
#define OPTRI_NEAR_CENTRE 1e-2
int optri_near_centre(const double P[3][4], const double Xh[4]);

/* Both questions of one view at the cost of one: OPTRI_AT_CENTRE_OF if
 * optri_at_centre(), else OPTRI_NEAR_CENTRE_OF if optri_near_centre(), else
 * 0 (the two thresholds nest). */
enum {
    OPTRI_NEAR_CENTRE_OF = 1,
    OPTRI_AT_CENTRE_OF = 2
};
int optri_centre_class(const double P[3][4], const double Xh[4]);

/* Sum over n views of ||x_k - pi(P_k Xh)||^2, units of P; a view whose
 * centre Xh is at (optri_at_centre()) adds nothing. */
double optri_reprojection_error(int n, const double P[][3][4], const double x[][2],
                                const double Xh[4]);

/*
 * Gauss-Newton on the reprojection error (as optri_reprojection_error())
 * over the inhomogeneous point X = Xh[0..2] / Xh[3], started at Xh.  A step
 * is kept only if it lowers the error, so the result is never worse than
 * the start; *E is updated.  Skipped (no change) when the point is at or
 * near infinity.
 */
void optri_refine_point(int n, const double P[][3][4], const double x[][2], double Xh[4],
                        double *E);

/*
 * The depth votes of Xh over n views (lib/doc/math.md, "Cheirality"): the
 * depth of view k is sign_k * (P_k^3 . Xh), for Xh and -Xh alike.  Counts
 * the views in front (depth > 0) and behind (< 0); flat is 1 when a view
 * has a depth of exactly zero away from its centre (the point is at
 * infinity in that image) or a non-finite one, and the count stops there.
 * Views without a depth sign do not vote: affine cameras (sign_k = 0), and
 * views whose centre the point sits at (optri_at_centre()).  Any n.  What
 * the votes mean is point_status.c's.
 */
typedef struct optri_depths {
    int front, behind, flat;
} optri_depths_t;
void optri_depth_votes(int n, const double P[][3][4], const double sign[], const double Xh[4],
                       optri_depths_t *d);

/*
 * The 3-D point that corrected points xh (n views, consistent: their rays
 * meet) define: the intersection of their best-conditioned pair of rays
 * (optri_intersect2()), in closed form rather than an SVD of all 2n rows.
 * Unless E_claimed is NULL, *E_claimed is the correction's own error
 * sum_k ||x_k - xh_k||^2 (x may be NULL then).  Returns the sine of that
 * pair's angle; 0, with Xh untouched, when no pair fixes a point.
 */
double optri_point_of_corrected(int n, const double P[][3][4], const double C[][4],
                                const double x[][2], const double xh[][2], double Xh[4],
                                double *E_claimed);

#ifdef __cplusplus
}
#endif

#endif
