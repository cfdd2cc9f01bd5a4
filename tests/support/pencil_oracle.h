/*
 * pencil_oracle.h -- an independent, exact solver of the two-view problem
 *     min ||x0 - xh0||^2 + ||x1 - xh1||^2  over corrected points whose rays meet,
 * for checking optri's two-view correction where the multi-start oracle on
 * X is weakest: next to the epipoles, where the optimal point sits at a
 * camera centre or on the line of the two centres.  It uses only Eigen.
 *
 * Method (the parametrisation of Hartley and Sturm, searched instead of
 * solved): two rays meet exactly when they lie in one plane through both
 * camera centres, an epipolar plane.  Such a plane images as a line in
 * each view, and for a given plane the best points are the feet of the
 * perpendiculars from x0 and x1 onto its two lines.  So E is a function of
 * the plane's angle in the pencil about the baseline, smooth and periodic
 * on [0, pi): it is sampled at 4000 angles and every sampled local minimum
 * refined by golden-section search to 1e-16 rad.  The planes are unit
 * 4-vectors orthogonal to both homogeneous centres, so affine cameras
 * (centres at infinity) and points on an epipole need no special case, and
 * no fundamental matrix is formed: the corrected points are feasible to
 * rounding, which an F rounded to 1e-13 would not make them.
 */
#ifndef OPTRI_TEST_PENCIL_ORACLE_H
#define OPTRI_TEST_PENCIL_ORACLE_H

#include "camera.h"

namespace optri_test
{

struct PencilResult {
    double E;            // the smallest correction, pixels^2
    Eigen::Vector2d xh0; // its corrected points, pixels
    Eigen::Vector2d xh1;
};

/* The optimum for the cameras P0, P1 and the observed pixels x0, x1; the
 * arithmetic is done on the cameras scaled by diag(1/f0, 1/f0, 1). */
PencilResult pencil_oracle(const Mat34 &P0, const Mat34 &P1, const Eigen::Vector2d &x0,
                           const Eigen::Vector2d &x1, double f0 = 600.0);

} // namespace optri_test

#endif
