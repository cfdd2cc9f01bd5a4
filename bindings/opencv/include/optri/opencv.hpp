/*
 * optri/opencv.hpp -- optri as a drop-in for OpenCV's triangulation.
 *
 * Replace `cv::triangulatePoints` by `optri::triangulatePoints` (and
 * `cv::correctMatches` by `optri::correctMatches`) and link `optri::opencv`:
 * the arguments, the output shape and the output depth stay the same, and
 * the answer becomes the maximum-likelihood one (optimal correction,
 * Sugaya-Niitsuma-Kanatani) instead of OpenCV's linear DLT.
 *
 * This layer converts types, checks shapes and maps optri's status codes to
 * cv::Exception; all the mathematics is in the C core (<optri/optri.h>).
 *
 * Where the two differ:
 *  - Points must be CV_32F or CV_64F.  OpenCV 4.6 reads integer and
 *    half-float points as if they were float or double, returns garbage and
 *    writes doubles past the end of its output; we throw.
 *  - Points are 2xN single-channel, 1xN or Nx1 two-channel, or a
 *    std::vector<cv::Point2f / cv::Point2d>.  Nx2 and 3xN (homogeneous)
 *    matrices are refused with a message, never silently reinterpreted.
 *  - NaN or Inf in a point or a matrix, matrices that are not 3x4 or not of
 *    rank 3, and a different number of points per view all throw
 *    cv::Exception naming the argument (and the point index).  In the
 *    N-view form a (NaN, NaN) pair is a view the point lacks, not an error
 *    (as in the C API, the CLI and Python).
 *  - Empty input gives empty output (OpenCV throws).
 *  - The homogeneous output is of unit norm with w >= 0 (OpenCV's is of unit
 *    norm too, with either sign; its contract leaves the scale free, and code
 *    that divides by w works either way).  A point at infinity (parallel
 *    rays) comes out as one: w = 0 exactly and the unit direction of the
 *    rays, the one in front of the first camera.  The options overload
 *    reports such a point, which the geometry does not determine, as
 *    "degenerate".  optri.triangulatePoints in Python follows the same
 *    convention.
 *
 * Every function is re-entrant: nothing is cached between calls.
 */
#ifndef OPTRI_OPENCV_HPP
#define OPTRI_OPENCV_HPP

#include <string>

#include <opencv2/core.hpp>

#include "optri/optri.h"

/* The layer is compiled with hidden visibility: a shared liboptri_opencv
 * exports what this header declares and nothing of its internals. */
#if defined(__GNUC__) || defined(__clang__)
#define OPTRI_OPENCV_API __attribute__((visibility("default")))
#else
#define OPTRI_OPENCV_API
#endif

namespace optri
{

/* Which estimate to compute. */
enum class Method {
    /* Maximum likelihood: optimal correction of the image points, then the
     * 3-D point they define.  Minimises the reprojection error in px^2. */
    Optimal = OPTRI_METHOD_OPTIMAL,
    /* Homogeneous DLT on the pixel rows, the matrices exactly as given: the
     * same estimate as cv::triangulatePoints. */
    Linear = OPTRI_METHOD_LINEAR
};

/* How the correction step of three or more views is solved (all reach the
 * same optimum; see optri_solver_t). */
enum class Solver {
    Paper = OPTRI_SOLVER_PAPER,   /* 3 views: 9x9 C = J J^T, rank-3 pseudo-inverse
                                     (eq. 29-35); N: stacked consecutive triplets,
                                     rank-(2N-3) SVD of J                           */
    Normal = OPTRI_SOLVER_NORMAL, /* the eigensystem of J^T J (6x6; 2N x 2N)        */
    Fast = OPTRI_SOLVER_FAST      /* 3 views: four of the nine equations, closed-form
                                     4x4; N: Newton on the 3-D point                */
};

/* Options of the options overloads.  The defaults are the core's
 * (optri_options_default(), OPTRI_DEFAULT_F0), and so is the range check
 * (optri_options_check(), optri_f0_check()): a value out of range throws
 * StsOutOfRange naming the field and the core's rule. */
/* The outlier rule of robust tracks (optri_robust_t; lib/doc/math.md,
 * "Robust tracks"). */
enum class Robust {
    Off = OPTRI_ROBUST_OFF, /* every view is used (the default)                */
    Px = OPTRI_ROBUST_PX,   /* a view is an inlier when its own reprojection
                               error is at most robustPx pixels               */
    Chi2 = OPTRI_ROBUST_CHI2 /* a set of n views passes when err / robustPx^2
                                is at most the `confidence` quantile of chi^2
                                with 2n - 3 degrees of freedom                */
};

struct OPTRI_OPENCV_API TriangulationOptions {
    Method method;
    Solver solver;
    int maxIterations; /* correction iterations, 1 .. OPTRI_MAX_ITERATIONS */
    double tol;        /* relative change of E that ends the iteration    */
    double f0;         /* scale constant in pixels (> 0); results do not
                          depend on it, it only conditions the arithmetic */
    int threads;       /* worker threads, 0 .. OPTRI_MAX_THREADS; 0 means one
                          per CPU; the results do not depend on it        */
    /* A point that fails the rule is answered from the largest set of its
     * views that passes (least error among equals): status
     * OPTRI_VIEWS_LEFT_OUT, or OPTRI_NO_INLIERS when no two views pass. */
    Robust robust;     /* default Robust::Off                             */
    double robustPx;   /* the threshold (Px) or sigma (Chi2), pixels, > 0  */
    double confidence; /* Chi2: in (0, 1), default 0.999                  */
    int maxRejected;   /* the most views a point may lose, default 2       */
    double minAngleDeg; /* opt-in flag, degrees (0: off, the default; to
                           180): a point that would be ok and whose rays
                           meet below this angle gets status small_angle
                           (OPTRI_SMALL_ANGLE), as COLMAP's min_tri_angle */

    TriangulationOptions();
};

/*
 * Two-view triangulation with the contract of cv::triangulatePoints.
 *
 * @param[in]  projMatr1, projMatr2      3x4 CV_32F or CV_64F pixel projection
 *                                       matrices (cv::Mat, cv::Matx34d, ...).
 * @param[in]  projPoints1, projPoints2  the N observed pixel points of each
 *                                       view: 2xN single-channel, 1xN or Nx1
 *                                       two-channel, or std::vector<Point2f/
 *                                       Point2d>; CV_32F or CV_64F.  The two
 *                                       may differ in layout and depth.
 * @param[out] points4D                  4xN single-channel homogeneous points
 *                                       in the world frame of the matrices, unit
 *                                       norm, w >= 0, in the depth of projPoints1.
 *
 * Computes the two-view optimum: the 3-D point whose projections are closest,
 * in summed squared pixel distance, to the observed points.
 *
 * @throws cv::Exception (StsUnsupportedFormat, StsBadSize, StsUnmatchedSizes,
 *         StsBadArg) on bad input, with a message naming the argument.
 */
OPTRI_OPENCV_API void triangulatePoints(cv::InputArray projMatr1, cv::InputArray projMatr2,
                                        cv::InputArray projPoints1, cv::InputArray projPoints2,
                                        cv::OutputArray points4D);

/*
 * The same, with options and per-point reports.
 *
 * @param[in]  options     method (Method::Linear reproduces cv::triangulatePoints),
 *                         solver, iteration cap, tolerance, f0.
 * @param[out] errors      1xN CV_64F: sum over both views of the squared
 *                         distance between observed and corrected point, px^2.
 * @param[out] statuses    1xN CV_32S: optri_status_t of each point (0 ok,
 *                         1 not converged, 2 behind a camera, 3 degenerate,
 *                         4 small angle: only with options.minAngleDeg);
 *                         see statusName().
 * @param[out] iterations  1xN CV_32S: correction iterations (0 for Linear).
 * @param[out] angles      1xN CV_64F: the triangulation angle of each point,
 *                         the largest angle between its rays, degrees (0 at
 *                         infinity); optri_result_t.angle_deg.
 * Any of the four may be cv::noArray().
 */
OPTRI_OPENCV_API void triangulatePoints(cv::InputArray projMatr1, cv::InputArray projMatr2,
                                        cv::InputArray projPoints1, cv::InputArray projPoints2,
                                        cv::OutputArray points4D,
                                        const TriangulationOptions &options,
                                        cv::OutputArray errors = cv::noArray(),
                                        cv::OutputArray statuses = cv::noArray(),
                                        cv::OutputArray iterations = cv::noArray(),
                                        cv::OutputArray angles = cv::noArray());

/*
 * Triangulation from two or more views, with the signature and the 3xN CV_64F
 * output of cv::sfm::triangulatePoints (opencv_contrib).
 *
 * @param[in]  points2d             one point array per view (std::vector<cv::Mat>,
 *                                  std::vector<std::vector<cv::Point2d>>, ...), each
 *                                  holding the same N points in any layout accepted
 *                                  by the two-view form.  A (NaN, NaN) pair marks a
 *                                  view the point lacks (partial tracks, as in the
 *                                  C API, the CLI and Python): the point is
 *                                  triangulated from the views it has, at least two.
 *                                  One NaN of a pair, or an Inf, throws StsBadArg;
 *                                  fewer than two observed views StsBadSize, naming
 *                                  the point.
 * @param[in]  projection_matrices  one 3x4 CV_32F/CV_64F matrix per view
 *                                  (std::vector<cv::Mat> or std::vector<cv::Matx34d>).
 * @param[out] points3d             3xN CV_64F Euclidean points.
 *
 * Every view count gives the optimum: two views the two-view one, three the
 * three-view method's (trifocal tensor, rank-3 correction), four to
 * OPTRI_MAX_VIEWS the N-view optimum, proved or checked to be the global
 * minimum of the reprojection error (the core's optri_rig_triangulate();
 * optri_method_max_views(OPTRI_METHOD_OPTIMAL) views at most).  Where the
 * core could not settle a point its status, in the options overload, says
 * so.
 *
 * @throws cv::Exception on bad input, including fewer than 2 or more than
 *         OPTRI_MAX_VIEWS views, a different count of matrices and views, and
 *         camera centres from which the method determines no point (for the
 *         optimum, two that coincide in a two- or three-view rig; all of
 *         them otherwise, and for Method::Linear).
 */
OPTRI_OPENCV_API void triangulatePoints(cv::InputArrayOfArrays points2d,
                                        cv::InputArrayOfArrays projection_matrices,
                                        cv::OutputArray points3d);

/*
 * The N-view form with options and the per-point reports of the two-view
 * options overload (errors summed over all views).  Method::Optimal on a view
 * count the core does not serve (a build with a smaller OPTRI_MAX_VIEWS than
 * the optimal method's, optri_method_max_views()) falls back to
 * Method::Linear; the iteration count 0 then shows it.  views and rejected
 * (1 x N CV_32S) are the bit masks (bit k: view k) of the views each point
 * used and of those options.robust left out (0 without a rule); angles
 * (1 x N CV_64F) their triangulation angles, as in the two-view options
 * overload.
 */
OPTRI_OPENCV_API void
triangulatePoints(cv::InputArrayOfArrays points2d, cv::InputArrayOfArrays projection_matrices,
                  cv::OutputArray points3d, const TriangulationOptions &options,
                  cv::OutputArray errors = cv::noArray(), cv::OutputArray statuses = cv::noArray(),
                  cv::OutputArray iterations = cv::noArray(), cv::OutputArray views = cv::noArray(),
                  cv::OutputArray rejected = cv::noArray(),
                  cv::OutputArray angles = cv::noArray());

/*
 * Optimal correction of matches for a fundamental matrix, with the contract
 * of cv::correctMatches: the corrected points minimise the summed squared
 * pixel distance to the input subject to newPoints2^T F newPoints1 = 0.
 *
 * @param[in]  F           3x3 CV_32F/CV_64F fundamental matrix in OpenCV's
 *                         convention (points2^T F points1 = 0), as returned by
 *                         cv::findFundamentalMat.  It is used through its
 *                         nearest rank-2 matrix in f0-scaled units
 *                         (diag(f0, f0, 1) F diag(f0, f0, 1), f0 =
 *                         OPTRI_DEFAULT_F0), which F already is to rounding
 *                         when it comes from findFundamentalMat.
 * @param[in]  points1, points2  N pixel points each: 1xN or Nx1 two-channel
 *                         (cv::correctMatches takes 1xN), std::vector<Point2f/
 *                         Point2d>, or 2xN single-channel; CV_32F or CV_64F.
 * @param[out] newPoints1, newPoints2  corrected points, in the size and type
 *                         of points1 and points2 respectively.
 *
 * Unlike OpenCV's Hartley-Sturm polynomial, which loses precision on raw
 * pixel coordinates, the correction runs in f0-scaled coordinates.
 *
 * @throws cv::Exception on bad input (as the two-view triangulatePoints), on a
 *         zero or non-finite F, and on an F of rank < 2.
 */
OPTRI_OPENCV_API void correctMatches(cv::InputArray F, cv::InputArray points1,
                                     cv::InputArray points2, cv::OutputArray newPoints1,
                                     cv::OutputArray newPoints2);

/* A short name for a status code of the options overloads, e.g.
 * "not_converged" (optri_status_str). */
OPTRI_OPENCV_API std::string statusName(int status);

} // namespace optri

#endif /* OPTRI_OPENCV_HPP */
