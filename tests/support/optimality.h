/*
 * optimality.h -- what the global-minimum tests (tests/lib/*global_minimum*)
 * demand of a result, in one place: how close to the oracle's error counts
 * as the optimum, and what each geometry's status must be.  Free of
 * check.h, so that it can be included before the C++ headers.
 */
#ifndef OPTRI_TEST_OPTIMALITY_H
#define OPTRI_TEST_OPTIMALITY_H

#include <cmath>
#include <vector>

#include "camera.h"

namespace optri_test
{

// The claim: never above the oracle by more than 1e-9 relative.  When E is
// tiny (two views, noise along the epipolar line) relative precision is not
// available: a corrected point exact to kPixExact moves E by up to
// 2 sqrt(E) kPixExact (+ kPixExact^2).  1e-12 px is about ten ulps of a
// 1000 px coordinate.
const double kRelGap = 1e-9;
const double kPixExact = 1e-12;

// pix: how far (px) the reference's own corrected points may be from
// exactly consistent ones; 0 for an E that a 3-D point achieves.
inline bool within_gap(double E, double E_ref, double pix = 0.0)
{
    // (sqrt(E_ref) + d)^2 - E_ref: the d^2 term matters only for a point
    // that is on its epipole, where E_ref is itself ~0.  Written so that NaN
    // fails.
    const double d = kPixExact + pix;
    return E <= E_ref * (1.0 + kRelGap) + 2.0 * std::sqrt(std::fabs(E_ref)) * d + d * d;
}

// The pencil oracle's corrected points lie on lines that pass through an
// epipole to rounding; next to the epipole that leaves them off the exact
// constraint by ~1e-12 px (measured with a long-double F: 9e-13 px), as
// optri's own are.  Its E is then not quite achievable, by up to this.
const double kPixPencil = 2e-12;

// A returned point must reproduce the returned E and corrected points.
// These are looser than kRelGap because X_world of a point far away (short
// baselines) is ill-conditioned along the ray, while its projections and E
// are not; they still catch any answer whose X does not match its claim.
const double kRelConsistency = 1e-7;
const double kPixConsistency = 1e-6;

enum class Demand {
    ok_and_optimal,         // generic geometry: status OK and the optimum
    optimal,                // near-degenerate: the optimum, OK or behind_camera
    optimal_or_degenerate,  // both rays the baseline to within 1e-12 .. 1e-3 px:
                            // the optimum, and degenerate allowed
    optimal_and_determined, // a point another view fixes: the optimum, whatever
                            // the flag, and never degenerate
    optimal_unless_flagged  // forward motion: the optimum, or a non-OK status
};

// The depth signs of X: how many views see it in front, behind, and how
// many too close to their principal plane (within 1e-6, relative: at the
// centre, where a match on its epipole puts it) for a test to trust the
// sign it computes.  An affine camera has no depth sign at all.
struct Depths {
    int pos = 0, neg = 0, unclear = 0;
};

inline Depths depth_signs(const std::vector<Mat34> &P, const Eigen::Vector3d &X)
{
    Depths d;
    for (const Mat34 &Pk : P) {
        if (is_affine(Pk))
            continue;
        const double z = depth(Pk, X);
        if (!(std::fabs(z) > 1e-6 * Pk.row(2).norm() * (X.norm() + 1.0)))
            ++d.unclear;
        else
            (z > 0.0 ? d.pos : d.neg)++;
    }
    return d;
}

/* Do the depth signs of X agree in every view of P? */
inline bool depths_agree(const std::vector<Mat34> &P, const Eigen::Vector3d &X)
{
    const double d0 = depth(P[0], X);
    for (size_t k = 1; k < P.size(); ++k)
        if ((depth(P[k], X) > 0.0) != (d0 > 0.0))
            return false;
    return true;
}

} // namespace optri_test

#endif
