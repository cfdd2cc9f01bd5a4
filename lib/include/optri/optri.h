/*
 * optri/optri.h -- optimal (maximum-likelihood) triangulation from two,
 * three or N calibrated views.
 *
 * What is minimised: the reprojection error
 *     E = sum_k || x_k - xbar_k ||^2            (pixels^2)
 * over corrected image points xbar_k that are exact projections of one 3-D
 * point.  For independent, isotropic Gaussian pixel noise this is the
 * maximum-likelihood estimate.  The method is "optimal correction"
 * (Sugaya, Niitsuma & Kanatani, "Optimal Triangulation from Three Views"):
 * the data are projected onto the variety of consistent point sets, defined
 * by the epipolar constraint (two views) or the trilinear constraint of the
 * trifocal tensor (three views), and the 3-D point is then read off the
 * corrected points (paper, eq. 40).  Four or more views: the same
 * projection, written in the variety's own coordinates (Gauss-Newton on the
 * 3-D point), or as the paper's stacked trilinear constraints
 * (OPTRI_SOLVER_PAPER); a result is OPTRI_OK only when it is proved, or
 * checked against other candidates, to be the global minimum
 * (lib/doc/math.md, "N views").
 *
 * Partial tracks.  A point needs to be seen in only two of the rig's views:
 * a view it lacks is marked by a NaN pair (x, y both NaN) in x_pix, or by a
 * visibility mask (optri_rig_triangulate_points()).
 *
 * Units and frames.  Image points are pixels, x to the right, y down, as the
 * projection matrices produce them: x_pix ~ P_pix * (X_world, 1).  Internally
 * every point is scaled by 1/f0 (paper, eq. 1) for conditioning; results do
 * not depend on f0.
 *
 * Usage: describe the cameras once with optri_rig_init(), which does the
 * per-camera-set work (f0 scaling, fundamental matrix, trifocal tensor),
 * then triangulate any number of points against it.  Nothing allocates,
 * nothing is global, nothing prints: every function is re-entrant and a
 * const rig may be shared by any number of threads.
 *
 * C callers: before C23, passing a `double P[3][3][4]` to a parameter
 * declared `const double P_pix[][3][4]` draws a -Wpedantic warning
 * (qualifiers of pointers to arrays); it is harmless, and a cast
 * `(const double(*)[3][4])P` silences it.  C++ has no such issue.
 *
 * Room to grow.  The rig holds up to OPTRI_MAX_VIEWS cameras so that N-view
 * correction can be added without changing a signature.  Which view counts
 * a method serves is answered by optri_method_max_views() and, for a rig,
 * optri_rig_supports(): ask them rather than assume a number.
 *
 * The derivations behind the code are in lib/doc/math.md, cited by section.
 */
#ifndef OPTRI_OPTRI_H
#define OPTRI_OPTRI_H

#include <stddef.h>
#include <stdint.h>

#include "optri/status.h"

#ifdef __cplusplus
extern "C" {
#endif

#define OPTRI_VERSION_MAJOR 0
#define OPTRI_VERSION_MINOR 1
#define OPTRI_VERSION_PATCH 0

/* OPTRI_MAX_VIEWS, the compile-time capacity of a rig (16 unless the build
 * chose otherwise). */
#include "optri/config.h"

/* View pairs of a full rig: the rig caches the fundamental matrix of each. */
#define OPTRI_MAX_PAIRS (OPTRI_MAX_VIEWS * (OPTRI_MAX_VIEWS - 1) / 2)

/* Consecutive view triplets (k, k+1, k+2) of a full rig: the rig caches the
 * trifocal tensor of each (at least one slot, so that a two-view build
 * still compiles). */
#define OPTRI_MAX_TRIPLETS (OPTRI_MAX_VIEWS > 2 ? OPTRI_MAX_VIEWS - 2 : 1)

/* Upper limits of the options (optri_options_check()).  Threads: more than
 * this gains nothing for a CPU-bound loop on any machine optri targets, and
 * the cap keeps the batch's bookkeeping on the stack.  Iterations: the
 * correction converges in 2-10 steps and a run that has not settled in a
 * few dozen is oscillating; the limit only keeps a typo from turning one
 * point into minutes of work. */
#define OPTRI_MAX_THREADS 64
#define OPTRI_MAX_ITERATIONS 100000

/* The paper's scale constant: about the image size in pixels. */
#define OPTRI_DEFAULT_F0 600.0

typedef enum optri_method {
    /* Maximum-likelihood: optimal correction, then eq. 40. */
    OPTRI_METHOD_OPTIMAL = 0,
    /* The baseline: homogeneous least squares (DLT) on the raw pixel data,
     * the rows of eq. 40, with the projection matrices exactly as given.
     * This is what cv::triangulatePoints computes. */
    OPTRI_METHOD_LINEAR = 1
} optri_method_t;

typedef enum optri_solver {
    /* The paper's path for three views: the 9x9 matrix C = J J^T and its
     * rank-3 generalised inverse by SVD (eq. 29, 33-35). */
    OPTRI_SOLVER_PAPER = 0,
    /* The same step, x~ = J_3^+ F^, through the 6x6 eigensystem of J^T J;
     * Jacobi on 6x6 instead of 9x9.  Equal to the paper's path to rounding. */
    OPTRI_SOLVER_NORMAL = 1,
    /* Four of the nine equations, F_pq for p, q in {1, 2}: the rows of
     * [x1]_x and columns of [x2]_x they use span the others, so they define
     * the same variety and have the same optimum, and their 4x4 system needs
     * only its one smallest eigenvector removed (closed form, no Jacobi).
     * The iterates differ from the paper's; the fixed point does not. */
    OPTRI_SOLVER_FAST = 2
} optri_solver_t;

/* The outlier rule of robust tracks (lib/doc/math.md, "Robust tracks"): when
 * the point of all a track's views fails it, the point is answered from the
 * largest set of the views that passes (least E among sets of one size). */
typedef enum optri_robust {
    /* No rule (the default): every view is used, as before. */
    OPTRI_ROBUST_OFF = 0,
    /* A set passes when every view's own reprojection error at its point is
     * at most robust_px pixels (COLMAP's max_error). */
    OPTRI_ROBUST_PX = 1,
    /* A set of n views passes when f0^2 E / sigma^2, sigma = robust_px, is
     * at most the `confidence` quantile of chi^2 with 2n - 3 degrees of
     * freedom: the distribution of the optimum's E under Gaussian noise of
     * sigma pixels per coordinate. */
    OPTRI_ROBUST_CHI2 = 2
} optri_robust_t;

/* Options in.  Get the defaults from optri_options_default(), then change
 * what you need. */
typedef struct optri_options {
    optri_method_t method; /* default OPTRI_METHOD_OPTIMAL                  */
    optri_solver_t solver; /* default OPTRI_SOLVER_FAST                     */
    int max_iterations;    /* correction iterations, default 50,
                              1 .. OPTRI_MAX_ITERATIONS                     */
    /* Stop when |E - E_prev| <= tol * E_prev (E in any unit).  The default
     * 1e-12 is four orders above rounding: the iteration converges
     * quadratically, so one step past the paper's absolute 1e-10 already
     * lands here, and E is then exact to about 12 digits. */
    double tol;
    /* Batch calls only: worker threads, default 1, 0 .. OPTRI_MAX_THREADS;
     * 0 means one per online CPU (at most OPTRI_MAX_THREADS).  Threads take
     * blocks of points from a shared counter, so a slow thread delays no
     * other.  Ignored (one thread) when optri is built without threads
     * (OPTRI_WITH_THREADS=OFF), e.g. for bare-metal targets. */
    int n_threads;
    /* The pixel noise for the covariance of a point (optri_rig_covariance(),
     * optri_points_out_t.covariance): the standard deviation of each image
     * coordinate, in pixels, 0 or from OPTRI_SIGMA_MIN to OPTRI_SIGMA_MAX.
     * 0 (the default): estimated for each point from its own residual,
     * sigma^2 = err_px2 / (2n - 3) for n views -- a noisy estimate: with
     * two views (X - X_true)^T V^-1 (X - X_true) has an infinite mean, with
     * three a mean of 9 (README, "Measured results"). */
    double sigma_px;
    /* Robust tracks (optri_robust_t): the rule, default OPTRI_ROBUST_OFF. */
    optri_robust_t robust;
    /* The rule's pixels: the per-view threshold (OPTRI_ROBUST_PX) or the
     * noise sigma (OPTRI_ROBUST_CHI2); finite and > 0 when a rule is on. */
    double robust_px;
    /* OPTRI_ROBUST_CHI2: the probability that a point with no outlier
     * passes, in (0, 1); default 0.999. */
    double confidence;
    /* The most views a point may lose, 0 .. OPTRI_MAX_VIEWS - 2, default 2
     * (0: flag a failing point, search nothing).  It bounds the work of a
     * failing n-view point to sum_{r=1..max_rejected} C(n, r) solves of
     * view subsets (136 at n = 16 with the default). */
    int max_rejected;
    /* Opt-in flag of points whose rays meet at a small angle, degrees, 0 to
     * 180: a point that would be OPTRI_OK (or OPTRI_VIEWS_LEFT_OUT, its
     * `rejected` kept) and whose triangulation angle
     * (optri_result_t.angle_deg) is below it is OPTRI_SMALL_ANGLE instead,
     * as COLMAP's min_tri_angle.  0 (the default): no flag.  Its first-order
     * covariance underestimates the spread by more than 2x below about 1
     * degree at sigma = 1 px and range 5 (lib/doc/math.md, "Covariance"). */
    double min_angle_deg;
} optri_options_t;

/* The defaults described above. */
OPTRI_API optri_options_t optri_options_default(void);

/* The fields a caller can get wrong, for optri_options_check() and
 * optri_f0_check(). */
typedef enum optri_option {
    OPTRI_OPTION_NONE = 0, /* every option is in range */
    OPTRI_OPTION_METHOD,
    OPTRI_OPTION_SOLVER,
    OPTRI_OPTION_MAX_ITERATIONS,
    OPTRI_OPTION_TOL,
    OPTRI_OPTION_N_THREADS,
    OPTRI_OPTION_SIGMA_PX,
    OPTRI_OPTION_F0, /* the rig's scale constant (optri_rig_init()) */
    OPTRI_OPTION_ROBUST,
    OPTRI_OPTION_ROBUST_PX,
    OPTRI_OPTION_CONFIDENCE,
    OPTRI_OPTION_MAX_REJECTED,
    OPTRI_OPTION_MIN_ANGLE_DEG
} optri_option_t;

/*
 * The one check of the options: every entry point that takes options
 * returns OPTRI_ERR_OPTION exactly when this names a field.
 *
 * @param[in] opt  the options (NULL: the defaults, which pass).
 * @return OPTRI_OPTION_NONE, or the first field out of range, in the order
 *         of the enum.  optri_option_name() and optri_option_rule() make the
 *         message: "max_iterations must be a whole number from 1 to 100000".
 */
OPTRI_API optri_option_t optri_options_check(const optri_options_t *opt);

/* The range of f0 (pixels), ends included.  f0 only conditions the
 * arithmetic (about the image size is best): across this range the answers
 * are those of f0 = 600 to the tolerance of invariance_test, and far
 * outside it the f0-scaled coordinates lose the digits f0 is there to keep
 * (lib/doc/math.md, "Coordinates and scale"). */
#define OPTRI_F0_MIN 1e-6
#define OPTRI_F0_MAX 1e9

/* The range of a given sigma_px (pixels), ends included; 0 is the other
 * valid value (estimate it).  The covariance is sigma^2 times the inverse
 * of the rays' information matrix: across this range sigma^2 (1e-12 to
 * 1e12 px^2) neither underflows to a covariance of 0, a claim of certainty
 * (sigma = 1e-300), nor overflows to Inf or NaN (sigma = 1e300), for any
 * point whose covariance is finite at all.  Keypoint noise below a
 * micro-pixel or above a million pixels is no measurement. */
#define OPTRI_SIGMA_MIN 1e-6
#define OPTRI_SIGMA_MAX 1e6

/* OPTRI_OPTION_NONE when f0 is a valid scale constant (finite, from
 * OPTRI_F0_MIN to OPTRI_F0_MAX), else OPTRI_OPTION_F0 (the rule
 * optri_rig_init() applies). */
OPTRI_API optri_option_t optri_f0_check(double f0);

/* The C name of a field, e.g. "max_iterations", "f0"; "" for NONE. */
OPTRI_API const char *optri_option_name(optri_option_t field);

/* What a valid value of the field is, as the rest of a sentence that starts
 * with its name, e.g. "must be finite and >= 0"; "" for NONE. */
OPTRI_API const char *optri_option_rule(optri_option_t field);

/* What the two-view correction needs of a pair's F beyond F itself: the
 * singular basis of its top-left 2x2 block A = U diag(s1, r s1) V^T, and
 * the epipoles, around which the constraint is (x0 - e0)^T A (x1 - e1)
 * (lib/src/correct2.c).  Part of the rig; read-only. */
typedef struct optri_f_basis {
    double U[2][2], V[2][2];
    double s1, r;
    double kappa;        /* condition s1 / s2 of F itself (>= 1)        */
    double e0[2], e1[2]; /* f0-scaled epipoles of the two views ...      */
    int finite;          /* ... valid when non-zero (not at infinity)     */
} optri_f_basis_t;

/* The per-camera-set work, computed once by optri_rig_init().  Treat the
 * fields as read-only; they are public only so that a rig can live on the
 * stack or inside another struct. */
typedef struct optri_rig {
    int n_views;
    double f0;
    /* The matrices as given, each scaled by 2^-P_exp[k] (exact) to a
     * largest entry in [0.5, 1): the same cameras, whatever their scale.
     * The linear method undoes the relative scaling (its rows weigh the
     * views by their matrices' scales, as cv::triangulatePoints does). */
    double P_pix[OPTRI_MAX_VIEWS][3][4];
    int P_exp[OPTRI_MAX_VIEWS];
    /* diag(1/f0, 1/f0, 1) * P_pix, scaled to unit Frobenius norm. */
    double P[OPTRI_MAX_VIEWS][3][4];
    /* sign(det M) of the normalised P = [M | p4]; the depth of X in view k
     * is depth_sign[k] * (P[k] row 3 . (X, 1)).  0 for an affine camera. */
    double depth_sign[OPTRI_MAX_VIEWS];
    /* Normalised fundamental matrix of every view pair (i, j), i < j, at
     * F[optri_pair_index(i, j)]: x_i^T F x_j = 0 for f0-scaled points, unit
     * Frobenius norm; zero for a pair whose centres coincide. */
    double F[OPTRI_MAX_PAIRS][3][3];
    /* The singular basis of each F, for its two-view correction. */
    optri_f_basis_t F_basis[OPTRI_MAX_PAIRS];
    /* Normalised trifocal tensors T[t][i][j][k] = T_i^{jk} of the
     * consecutive views t, t+1, t+2 (eq. 43), unit Frobenius norm: the
     * three-view correction uses T[0], the paper's n-view one all n - 2.
     * Set when n_views >= 3. */
    double T[OPTRI_MAX_TRIPLETS][3][3][3];
    /* Camera centres: unit null vectors of P, in the world frame
     * (C[k][3] = 0 for a camera at infinity). */
    double C[OPTRI_MAX_VIEWS][4];
    /* Largest distance between two finite camera centres (world units). */
    double baseline;
    /* Non-zero when some camera centres coincide (the optimal method then
     * determines no point; see optri_rig_supports()). */
    int degenerate;
    /* How many distinct camera centres the rig has: n_views when none
     * coincide, 1 when all do. */
    int n_centres;
    /* centre_of[k]: the first view whose centre is view k's (k itself when
     * no earlier view shares it), so that the distinct centres of any set
     * of views can be counted. */
    int centre_of[OPTRI_MAX_VIEWS];
    /* Index of the camera that made optri_rig_init() fail, or -1. */
    int bad_camera;
    /* The caller error optri_rig_init() or optri_rig_init_fundamental()
     * returned for this rig, else 0 (OPTRI_OK).  A refused rig answers every
     * call with this error and NaN outputs (optri_rig_supports() returns
     * it), rather than whatever its half-filled fields would give. */
    optri_status_t failed;
    /* Non-zero for a rig made by optri_rig_init_fundamental(): the cameras
     * are a canonical projective pair, so X_world has no metric meaning and
     * depth signs (cheirality) are not checked; the corrected points are
     * exact. */
    int projective;
} optri_rig_t;

/*
 * Describe a camera set.
 *
 * @param[out] rig      filled in.
 * @param[in]  n_views  2 .. OPTRI_MAX_VIEWS.
 * @param[in]  P_pix    n_views pixel projection matrices.
 * @param[in]  f0       scale constant (optri_f0_check()), e.g. OPTRI_DEFAULT_F0.
 *
 * @return OPTRI_OK;
 *         OPTRI_ERR_NULL, OPTRI_ERR_SIZE (n_views out of range),
 *         OPTRI_ERR_OPTION (bad f0), OPTRI_ERR_NONFINITE (a matrix holds
 *         NaN/Inf), OPTRI_ERR_CAMERA (a matrix has rank < 3; the rig is
 *         unusable);
 *         OPTRI_DEGENERATE (two camera centres coincide: the rig is
 *         filled in, and optri_rig_supports() says which methods can still
 *         determine a point with it).
 * On OPTRI_ERR_NONFINITE and OPTRI_ERR_CAMERA, rig->bad_camera is the index
 * of the offending matrix; otherwise it is -1.
 */
OPTRI_API optri_status_t optri_rig_init(optri_rig_t *rig, int n_views, const double P_pix[][3][4],
                                        double f0);

/*
 * Describe a camera pair by its fundamental matrix alone, for optimal
 * correction of matches (what cv::correctMatches does): the corrected points
 * of optri_rig_triangulate() on this rig minimise the summed squared pixel
 * distance to the observed ones subject to x0^T F x1 = 0.
 *
 * @param[out] rig    a two-view rig with rig->projective set.
 * @param[in]  F_pix  pixel fundamental matrix in optri's convention
 *                    x0^T F x1 = 0 (the transpose of OpenCV's
 *                    x2^T F x1 = 0).  A rank-3 F (an estimate) is replaced by
 *                    its closest rank-2 matrix in f0-scaled units.
 * @param[in]  f0     scale constant (> 0, finite).
 *
 * The cameras are the canonical pair of the f0-scaled F (HZ, 9.14):
 * view 1 is [I | 0] and view 0 is [[e0]_x F + e0 e0^T | e0], e0^T F = 0;
 * the e0 e0^T term makes its left 3x3 block invertible.
 *
 * @return OPTRI_OK; OPTRI_ERR_NULL; OPTRI_ERR_OPTION (bad f0);
 *         OPTRI_ERR_NONFINITE; OPTRI_ERR_CAMERA (F is zero or of rank < 2).
 */
OPTRI_API optri_status_t optri_rig_init_fundamental(optri_rig_t *rig, const double F_pix[3][3],
                                                    double f0);

/* Index of the view pair (i, j), i < j, in optri_rig_t.F: j (j - 1) / 2 + i,
 * so (0, 1) is 0, (0, 2) is 1, (1, 2) is 2, (0, 3) is 3, ...; the index of
 * a pair does not depend on the number of views. */
static inline int optri_pair_index(int i, int j)
{
    return j * (j - 1) / 2 + i;
}

/* The largest view count `method` serves (the smallest is always 2); 0 for
 * a value that is not an optri_method_t.  This is the one statement of
 * which views each method serves: every layer asks it, or asks
 * optri_rig_supports(), instead of restating a number. */
OPTRI_API int optri_method_max_views(optri_method_t method);

/*
 * Whether a rig can serve a method: the question every layer asks before it
 * triangulates, and the answer the triangulation calls themselves act on.
 *
 * @return OPTRI_OK: points are triangulated as the method says;
 *         OPTRI_DEGENERATE: the camera centres determine no point by this
 *           method (for the optimal method, any two coincide; for the
 *           linear one, all do): every point would come back
 *           OPTRI_DEGENERATE, so a layer should refuse the rig;
 *         OPTRI_ERR_UNSUPPORTED: the method does not serve rig->n_views
 *           views in this version (optri_method_max_views());
 *         OPTRI_ERR_NULL; OPTRI_ERR_SIZE (rig->n_views out of range: not a
 *           rig optri_rig_init() accepted); OPTRI_ERR_OPTION (not a method);
 *         for a rig that optri_rig_init() or optri_rig_init_fundamental()
 *           refused, the error it returned then (rig->failed), whatever
 *           the method: every triangulation call on it returns that error
 *           with NaN outputs.
 */
OPTRI_API optri_status_t optri_rig_supports(const optri_rig_t *rig, optri_method_t method);

/* Per-point result out. */
typedef struct optri_result {
    double X_world[3]; /* the 3-D point, in the frame of the P matrices   */
    /* The same point, homogeneous and of unit norm, w >= 0: finite even
     * where X_world is not.  A point at infinity (parallel rays, or a point
     * beyond 1e10 baselines: lib/doc/math.md, "Finishing a result") has
     * w = 0 exactly and the direction that lies in front of camera 0;
     * X_world is then not finite. */
    double X_h[4];
    /* Corrected pixel points, one per view: the projections of X_world --
     * where X_world sits at a camera's centre (a match on an epipole puts
     * it there), the limit of the projections, which is the exact
     * correction; where it is not determined, the exact correction. */
    double x_corr_pix[OPTRI_MAX_VIEWS][2];
    double err_px2; /* sum_k ||x_k - x_corr_k||^2, pixels^2           */
    int iterations; /* correction iterations (0 for linear)            */
    optri_status_t status;
    /* The views the point was triangulated from (bit k: view k); their
     * count is 2 .. n_views.  x_corr_pix of the others is NaN. */
    uint32_t views;
    /* The views the outlier rule left out (opt->robust): observed, but not
     * in `views`; 0 without a rule, or when every view passed. */
    uint32_t rejected;
    /* The triangulation angle: the largest angle between two of the point's
     * rays (centre to X_world) over its views, degrees (COLMAP's
     * triangulation angle); 0 at infinity, NaN with no point, in a rig
     * from F alone (no metric frame), or with fewer than two rays (X at a
     * centre).  Below a few degrees the first-order covariance
     * underestimates the spread of X (lib/doc/math.md, "Covariance"). */
    double angle_deg;
} optri_result_t;

/*
 * Triangulate one point seen in two or more views of the rig.
 *
 * @param[in]  rig    from optri_rig_init().
 * @param[in]  opt    options, or NULL for the defaults.
 * @param[in]  x_pix  rig->n_views pixel points, in rig order; a view the
 *                    point was not seen in is the pair (NaN, NaN).
 * @param[out] res    always written (NaN on caller errors).
 *
 * Two observed views give the two-view optimum, three the three-view one,
 * four or more the n-view one (lib/doc/math.md, "N views"): whatever the
 * rig's size, the answer depends only on the views the point has.
 *
 * @return (also stored in res->status)
 *   OPTRI_OK             the point is the global minimum: proved, or (where
 *                        the proof cannot decide) no other candidate beats
 *                        it;
 *   OPTRI_NOT_CONVERGED  correction hit max_iterations or oscillated, or a
 *                        candidate beat the correction's answer: res holds
 *                        the best consistent point found;
 *   OPTRI_BEHIND_CAMERA  depth signs disagree across the observed views
 *                        (affine cameras, and a camera at whose centre the
 *                        point sits, have none);
 *   OPTRI_DEGENERATE     the data do not determine the point: coincident
 *                        centres, parallel rays or a point at infinity
 *                        (X_world not finite), every ray on one line (both
 *                        matches on their epipoles; a point on the line of
 *                        all the centres) -- X_world is then one point of
 *                        that line, the corrected points still optimal;
 *   with an outlier rule (opt->robust) also
 *   OPTRI_VIEWS_LEFT_OUT the views of res->rejected failed the rule: the
 *                        point is the OPTRI_OK global minimum of the
 *                        largest passing set, res->views;
 *   OPTRI_NO_INLIERS     no set of two or more views passes (two views
 *                        that disagree: which one is wrong cannot be
 *                        told): res is the point of all the views;
 *   with opt->min_angle_deg > 0 also
 *   OPTRI_SMALL_ANGLE    a point that would be OPTRI_OK (or, with a
 *                        rule, OPTRI_VIEWS_LEFT_OUT: res->rejected still
 *                        names the views left out) whose res->angle_deg is
 *                        below it (the same point and outputs);
 *   OPTRI_ERR_NULL, OPTRI_ERR_NONFINITE (a coordinate is Inf, or one of a
 *   pair is NaN), OPTRI_ERR_SIZE (fewer than two views observed),
 *   OPTRI_ERR_OPTION (optri_options_check() names the field),
 *   OPTRI_ERR_UNSUPPORTED (optri_rig_supports() says why).
 * A degenerate rig (optri_rig_supports() == OPTRI_DEGENERATE) gives the
 * linear point, flagged OPTRI_DEGENERATE.
 */
OPTRI_API optri_status_t optri_rig_triangulate(const optri_rig_t *rig, const optri_options_t *opt,
                                               const double x_pix[][2], optri_result_t *res);

/*
 * Triangulate n points for one rig.
 *
 * @param[in]  x_pix  n * rig->n_views points: point i, view k is
 *                    x_pix[i * n_views + k].
 * @param[out] res    n results.
 * Threads (opt->n_threads) are started and joined inside the call; the
 * results do not depend on their number.  No memory is allocated per point.
 * @return OPTRI_OK when the arguments are valid (each point's outcome is in
 *         its res[i].status), else the caller error (nothing written):
 *         OPTRI_ERR_NULL, OPTRI_ERR_OPTION, and the caller errors of
 *         optri_rig_supports() -- except that on a rig optri_rig_init()
 *         refused every result is NaN with that error as its status.
 */
OPTRI_API optri_status_t optri_rig_triangulate_batch(const optri_rig_t *rig,
                                                     const optri_options_t *opt, size_t n,
                                                     const double x_pix[][2], optri_result_t *res);

/* Where optri_rig_triangulate_points() writes: caller-owned arrays of n
 * entries each (x_corr_pix: n * rig->n_views), any of them NULL when not
 * wanted.  Nothing here grows with OPTRI_MAX_VIEWS: a batch that asks for
 * X, E and the status writes 44 bytes a point, whatever the capacity. */
typedef struct optri_points_out {
    double (*X_world)[3];   /* the 3-D points                               */
    double *err_px2;        /* reprojection error, pixels^2                 */
    optri_status_t *status; /* as optri_rig_triangulate() returns           */
    int *iterations;        /* correction iterations                        */
    double (*X_h)[4];       /* homogeneous points, as optri_result_t.X_h    */
    /* Corrected points: point i, view k at [i * rig->n_views + k]; NaN for
     * a view the point lacks. */
    double (*x_corr_pix)[2];
    uint32_t *views; /* the views each point was triangulated from          */
    /* First-order covariance of X_world (world units^2): the KCR bound,
     * sigma^2 (sum_k A_k^T A_k)^-1 over the observed views, A_k the 2 x 3
     * Jacobian of view k's pixel projection at the point; NaN where the
     * point has none: status OPTRI_DEGENERATE (the data do not determine
     * it), caller errors, a point the Jacobian cannot invert. */
    double (*covariance)[3][3];
    /* The sigma each covariance used, pixels: opt->sigma_px when that is
     * > 0, else the point's own estimate sqrt(err_px2 / (2n - 3)); NaN
     * where the covariance is. */
    double *sigma_px;
    /* The views the outlier rule left out of each point (opt->robust; last,
     * so that initialisers written before it still fill the fields above). */
    uint32_t *rejected;
    double *angle_deg; /* the triangulation angle, as optri_result_t.angle_deg */
} optri_points_out_t;

/*
 * Triangulate n points for one rig into the caller's arrays: the lean form
 * of optri_rig_triangulate_batch(), with an optional visibility mask.
 *
 * @param[in]  x_pix  n * rig->n_views pixel points (point i, view k at
 *                    x_pix[i * n_views + k]).
 * @param[in]  mask   NULL: the views of a point are those whose pair is not
 *                    (NaN, NaN); else mask[i] has bit k set when point i was
 *                    seen in view k, and the coordinates of the other views
 *                    are not read (a bit at or above n_views is
 *                    OPTRI_ERR_SIZE for that point).
 * @param[out] out    the arrays to fill (see optri_points_out_t).
 * Same threading and per-point statuses as optri_rig_triangulate_batch(),
 * and the same answers as optri_rig_triangulate() point by point.
 * @return OPTRI_OK when the arguments are valid, else the caller error
 *         (nothing written): OPTRI_ERR_NULL (rig, out, or x_pix with n > 0),
 *         OPTRI_ERR_OPTION, and the caller errors of optri_rig_supports() --
 *         except that on a rig optri_rig_init() refused every output is NaN
 *         (statuses: that error; views and iterations: 0).
 */
OPTRI_API optri_status_t optri_rig_triangulate_points(const optri_rig_t *rig,
                                                      const optri_options_t *opt, size_t n,
                                                      const double x_pix[][2], const uint32_t *mask,
                                                      const optri_points_out_t *out);

/*
 * The first-order covariance of a triangulated point (see
 * optri_points_out_t.covariance), for a result of optri_rig_triangulate().
 *
 * @param[in]  sigma_px    pixel noise (OPTRI_SIGMA_MIN .. OPTRI_SIGMA_MAX),
 *                         or 0 to estimate it from the point's residual:
 *                         sqrt(err_px2 / (2n - 3)).
 * @param[out] V           3 x 3, world units^2 (NaN unless OPTRI_OK).
 * @param[out] sigma_used  the sigma used, pixels (may be NULL).
 * @return OPTRI_OK; OPTRI_ERR_NULL; OPTRI_ERR_OPTION (sigma_px is what
 *         optri_options_check() refuses as the option sigma_px);
 *         OPTRI_ERR_SIZE (res->views is not a set of two or more of the
 *         rig's views); res->status when it is a caller error (no point);
 *         OPTRI_DEGENERATE when res->status is OPTRI_DEGENERATE (the data
 *         do not determine the point: a covariance would claim a
 *         certainty it lacks), or the point is not finite or its rays are
 *         parallel (no finite covariance); on a rig optri_rig_init()
 *         refused, its error (rig->failed).
 */
OPTRI_API optri_status_t optri_rig_covariance(const optri_rig_t *rig, const optri_result_t *res,
                                              double sigma_px, double V[3][3], double *sigma_used);

/*
 * One-shot convenience: optri_rig_init() followed by optri_rig_triangulate().
 * Prefer the rig for more than a few points.  A rig error is returned (and
 * stored in res->status) as is.  The rig is on this call's stack
 * (sizeof(optri_rig_t): 31 KB at OPTRI_MAX_VIEWS = 16, lib/README.md "Stack
 * budget"); where stack is short, keep a rig and call optri_rig_triangulate().
 */
OPTRI_API optri_status_t optri_triangulate(int n_views, const double P_pix[][3][4],
                                           const double x_pix[][2], const optri_options_t *opt,
                                           optri_result_t *res);

#ifdef __cplusplus
}
#endif

#endif /* OPTRI_OPTRI_H */
