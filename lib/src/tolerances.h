/*
 * tolerances.h (internal) -- the tolerances that more than one file of the
 * core applies, or that decide a point's status, each with the reason for
 * its value (lib/doc/math.md, "Stopping", "Safeguards", "Degenerate").  A
 * threshold used once stays beside its use, named there.
 *
 * All E here are in the rig's normalised units (pixels / f0, squared).
 */
#ifndef OPTRI_SRC_TOLERANCES_H
#define OPTRI_SRC_TOLERANCES_H

#ifdef __cplusplus
extern "C" {
#endif

/* ---- Stopping (correct.h, optri_converged()) -------------------------- */

/* The rounding floor of a change of E: a correction x~ of size sqrt(E)
 * whose coordinates (O(1) after f0 scaling) move by rounding of u ulps
 * changes E by about 2 u eps sqrt(E).  Each iterate is recomputed from J
 * and F, whose evaluation leaves a few ulps in each of up to six
 * coordinates: u = 8, so the floor is 16 eps sqrt(E). */
#define OPTRI_STOP_ULPS 8.0

/* A change of E already this small (relative) that no longer shrinks is
 * rounding noise: the iteration converges at least linearly, and the J of
 * a weakly curved constraint amplifies rounding beyond the floor above.  A
 * genuinely oscillating iteration changes E by far more. */
#define OPTRI_STOP_STAGNATION 1e-8

/* sigma_3 of the trilinear Jacobian J, relative to the larger of sigma_1
 * and the scale J would have (correct3.c, jacobian_scale()), below which J
 * has rank < 3 to working precision.
 * The entries of J are sums of products of a unit-norm T and the points'
 * coordinates, each good to a few ulps of that scale, and the SVD adds a
 * few more relative to sigma_1: a rank-2 J shows a sigma_3 of some tens of
 * ulps.  1000 ulps (2.2e-13) is above that noise with margin, and far below
 * the sigma_3 of any point that the constraints fix.  correct3.c cuts its
 * 9x6 Jacobian here, correctN.c the stacked constraints of n views. */
#define OPTRI_JACOBIAN_RANK_ULPS 1e3

/* ---- Comparing errors E ------------------------------------------------ */

/* E at which a noise-free point stops: 1e-20 is 1e-14 px^2 at f0 = 600,
 * the rounding floor of a corrected point.  Every comparison of two E
 * allows it, so that exact data neither look inconsistent nor "beaten" by
 * rounding. */
#define OPTRI_E_ROUNDING_FLOOR 1e-20

/* The claimed E of corrected points and the E of the 3-D point they define
 * agree to this (relative): the projections of a consistent set are the
 * set itself, up to the polish of X, which moves E by far less; the
 * spurious components of the stacked trilinear constraints (where the rays
 * do not meet) miss by orders of magnitude more. */
#define OPTRI_E_CONSISTENCY 1e-6

/* One point beats another when its E is lower by more than this (relative):
 * the threshold of the global-minimum tests (tests/support/optimality.h),
 * far above the 1e-12 to which a converged point's E is exact. */
#define OPTRI_E_BEATEN 1e-9

/* Whether the 3-D point of corrected points, of error E_point, reproduces
 * the error E_claimed they claim (NaN: no). */
static inline int optri_e_consistent(double E_claimed, double E_point)
{
    return E_point <= E_claimed * (1.0 + OPTRI_E_CONSISTENCY) + OPTRI_E_ROUNDING_FLOOR;
}

/* Whether a point of error E_best beats one of error E_other: E_other is
 * not within OPTRI_E_BEATEN (and the rounding floor) of E_best.  An
 * E_other of +inf or NaN (no point) is beaten by any finite E_best. */
static inline int optri_e_beaten(double E_other, double E_best)
{
    return !(E_other <= E_best * (1.0 + OPTRI_E_BEATEN) + OPTRI_E_ROUNDING_FLOOR);
}

/* ---- Whether the data determine a point (point_status.c) -------------- */

/* The parallax (rad) below which the rays of a point fix no depth to
 * working precision: that of a point beyond 1e10 baselines.  Far points
 * that noise pushes towards infinity stay well inside it (their parallax is
 * of the order of the noise, ~1e-3 rad).  Two rules use it: rays that meet
 * at an angle below it (optri_intersect2()'s sine; both matches on their
 * epipoles is the extreme case) and a point farther than 1 / it baselines
 * from camera 0 (result.c, at infinity). */
#define OPTRI_MIN_PARALLAX 1e-10

/* The DLT's null space is a line, not a point, when its third singular
 * value is within this many ulps of the first (reconstruct.c, optri_dlt()):
 * the rays are one line.  Rounding of the 2n x 4 rows leaves a few ulps;
 * a determined point has sigma_3 of the order of its rays' angles. */
#define OPTRI_DLT_TIE_ULPS 64.0

#ifdef __cplusplus
}
#endif

#endif
