/*
 * optri/optri.h -- optimal (maximum-likelihood) triangulation from two or
 * three calibrated views.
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
 * corrected points (paper, eq. 40).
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
 * correction can be added without changing a signature; today the optimal
 * method serves 2 and 3 views and the linear method any count.
 */
#ifndef OPTRI_OPTRI_H
#define OPTRI_OPTRI_H

#include <stddef.h>

#include "optri/status.h"

#ifdef __cplusplus
extern "C" {
#endif

#define OPTRI_VERSION_MAJOR 0
#define OPTRI_VERSION_MINOR 1
#define OPTRI_VERSION_PATCH 0

/* Compile-time capacity of a rig. */
#define OPTRI_MAX_VIEWS 8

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

/* Options in.  Get the defaults from optri_options_default(), then change
 * what you need. */
typedef struct optri_options {
    optri_method_t method; /* default OPTRI_METHOD_OPTIMAL                  */
    optri_solver_t solver; /* default OPTRI_SOLVER_FAST                     */
    int max_iterations;    /* correction iterations, default 50, >= 1      */
    /* Stop when |E - E_prev| <= tol * E_prev (E in any unit).  The default
     * 1e-12 is four orders above rounding: the iteration converges
     * quadratically, so one step past the paper's absolute 1e-10 already
     * lands here, and E is then exact to about 12 digits. */
    double tol;
    /* Batch calls only: worker threads, default 1; 0 means one per online
     * CPU.  Each thread takes a contiguous share of the points.  Ignored
     * (one thread) when optri is built without threads
     * (OPTRI_WITH_THREADS=OFF), e.g. for bare-metal targets. */
    int n_threads;
} optri_options_t;

/* The defaults described above. */
optri_options_t optri_options_default(void);

/* The per-camera-set work, computed once by optri_rig_init().  Treat the
 * fields as read-only; they are public only so that a rig can live on the
 * stack or inside another struct. */
typedef struct optri_rig {
    int n_views;
    double f0;
    /* The matrices exactly as given, for the linear method. */
    double P_pix[OPTRI_MAX_VIEWS][3][4];
    /* diag(1/f0, 1/f0, 1) * P_pix, scaled to unit Frobenius norm. */
    double P[OPTRI_MAX_VIEWS][3][4];
    /* sign(det M) of the normalised P = [M | p4]; the depth of X in view k
     * is depth_sign[k] * (P[k] row 3 . (X, 1)).  0 for an affine camera. */
    double depth_sign[OPTRI_MAX_VIEWS];
    /* Normalised fundamental matrix of views 0 and 1: x0^T F x1 = 0 for
     * f0-scaled points (unit Frobenius norm).  Set when n_views == 2. */
    double F[3][3];
    /* Normalised trifocal tensor T[i][j][k] = T_i^{jk} of views 0, 1, 2
     * (eq. 43), unit Frobenius norm.  Set when n_views == 3. */
    double T[3][3][3];
    /* Camera centres: unit null vectors of P, in the world frame
     * (C[k][3] = 0 for a camera at infinity). */
    double C[OPTRI_MAX_VIEWS][4];
    /* Largest distance between two finite camera centres (world units). */
    double baseline;
    /* Non-zero when some camera centres coincide: no point is determined. */
    int degenerate;
    /* Index of the camera that made optri_rig_init() fail, or -1. */
    int bad_camera;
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
 * @param[in]  f0       scale constant (> 0, finite), e.g. OPTRI_DEFAULT_F0.
 *
 * @return OPTRI_OK;
 *         OPTRI_ERR_NULL, OPTRI_ERR_SIZE (n_views out of range),
 *         OPTRI_ERR_OPTION (bad f0), OPTRI_ERR_NONFINITE (a matrix holds
 *         NaN/Inf), OPTRI_ERR_CAMERA (a matrix has rank < 3; the rig is
 *         unusable);
 *         OPTRI_DEGENERATE (two camera centres coincide: the rig is usable
 *         but every optimal triangulation will report OPTRI_DEGENERATE).
 * On OPTRI_ERR_NONFINITE and OPTRI_ERR_CAMERA, rig->bad_camera is the index
 * of the offending matrix; otherwise it is -1.
 */
optri_status_t optri_rig_init(optri_rig_t *rig, int n_views, const double P_pix[][3][4], double f0);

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
optri_status_t optri_rig_init_fundamental(optri_rig_t *rig, const double F_pix[3][3], double f0);

/* Per-point result out. */
typedef struct optri_result {
    double X_world[3]; /* the 3-D point, in the frame of the P matrices   */
    /* The same point, homogeneous and of unit norm, w >= 0: finite even
     * where X_world is not (a point at infinity has w = 0). */
    double X_h[4];
    /* Corrected pixel points: the projections of X_world, one per view.   */
    double x_corr_pix[OPTRI_MAX_VIEWS][2];
    double err_px2; /* sum_k ||x_k - x_corr_k||^2, pixels^2           */
    int iterations; /* correction iterations (0 for linear)            */
    optri_status_t status;
} optri_result_t;

/*
 * Triangulate one point seen in every view of the rig.
 *
 * @param[in]  rig    from optri_rig_init().
 * @param[in]  opt    options, or NULL for the defaults.
 * @param[in]  x_pix  rig->n_views observed pixel points, in rig order.
 * @param[out] res    always written (NaN on caller errors).
 *
 * @return (also stored in res->status)
 *   OPTRI_OK;
 *   OPTRI_NOT_CONVERGED  correction hit max_iterations or oscillated; res
 *                        holds the best consistent point found;
 *   OPTRI_BEHIND_CAMERA  depth signs disagree across views;
 *   OPTRI_DEGENERATE     coincident centres, parallel rays, or the point is
 *                        at infinity (X_world not finite);
 *   OPTRI_ERR_NULL, OPTRI_ERR_NONFINITE (a point is NaN/Inf),
 *   OPTRI_ERR_OPTION, OPTRI_ERR_UNSUPPORTED (optimal with > 3 views).
 */
optri_status_t optri_rig_triangulate(const optri_rig_t *rig, const optri_options_t *opt,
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
 *         its res[i].status), else the caller error (nothing written).
 */
optri_status_t optri_rig_triangulate_batch(const optri_rig_t *rig, const optri_options_t *opt,
                                           size_t n, const double x_pix[][2], optri_result_t *res);

/*
 * One-shot convenience: optri_rig_init() followed by optri_rig_triangulate().
 * Prefer the rig for more than a few points.  A rig error is returned (and
 * stored in res->status) as is.
 */
optri_status_t optri_triangulate(int n_views, const double P_pix[][3][4], const double x_pix[][2],
                                 const optri_options_t *opt, optri_result_t *res);

#ifdef __cplusplus
}
#endif

#endif /* OPTRI_OPTRI_H */
