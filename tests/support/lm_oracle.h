/*
 * lm_oracle.h -- an independent global minimiser of the reprojection error
 *     E(X) = sum_k || x_k - pi(P_k X) ||^2        (pixels^2)
 * over the 3-D point X, for checking optri's optimal method.  It uses only
 * Eigen: nothing here calls optri.
 *
 * Method: Levenberg-Marquardt from many starts, keeping the best.  The
 * point is homogeneous (projective 3-space), so that a minimiser can walk
 * "through infinity" to the far side, where the optimum of noisy far points
 * can lie; each step works in the affine chart of the largest coordinate,
 * which is re-chosen after every step.  The starts are, for every view, the
 * points of its back-projected ray at depths +-0.03 * 3^j (j = 0..10, in
 * units of the spread of the camera centres) and the ray's point at
 * infinity, plus the DLT solution.  Since each view's residual is constant
 * along its own ray, these starts sample the whole valley floor of the
 * other views' errors.
 */
#ifndef OPTRI_TEST_LM_ORACLE_H
#define OPTRI_TEST_LM_ORACLE_H

#include <vector>

#include "camera.h"

namespace optri_test
{

/* One local minimum the starts reached. */
struct LocalMinimum {
    double E;           // pixels^2
    Eigen::Vector4d Xh; // homogeneous, unit norm, Xh(3) >= 0, world frame
};

struct OracleResult {
    double E;            // smallest reprojection error found, pixels^2
    Eigen::Vector4d Xh;  // its point, homogeneous, unit norm, world frame
    Eigen::Vector3d X;   // Xh dehomogenised (huge when Xh is near infinity)
    int starts;          // number of LM runs
    int distinct_minima; // local minima found whose E differ by > 1e-6 relative
    std::vector<LocalMinimum> minima; // one of each of those, E ascending
                                      // (minima[0] is the best)
};

/* The multi-start minimisation described above, for any number (>= 2) of
 * cameras, perspective or affine (an affine camera's starts are points
 * along its ray, which has no centre to start from). */
OracleResult lm_oracle(const std::vector<Mat34> &P, const Points2 &x);

/* One LM run from Xh (in the frame of P); returns the local minimum it reaches
 * and overwrites Xh with its point. */
double lm_local(const std::vector<Mat34> &P, const Points2 &x, Eigen::Vector4d &Xh);

} // namespace optri_test

#endif
