/*
 * undistort.hpp -- raw detector pixels back into pixels of K, to
 * convergence, with OpenCV's lens model.
 *
 * cv::undistortPoints inverts the distortion by fixed-point iteration.  Its
 * default of 5 iterations leaves 0.039 px at the corner of a lens with
 * k1 = -0.21 (optrid.undistort_test): as large as what the optimal method
 * gains over the linear one; 1e-8 px there takes it about 15 iterations,
 * each checked by distorting again (measured 1.5 to 3 times the time of
 * what follows).  Here each
 * keypoint is undistorted by Newton's method on the same model (analytic
 * Jacobian; quadratic convergence, 3 to 5 steps), to a forward error below
 * kUndistortEpsPx (the undistorted point, distorted again, lands that close
 * to the keypoint), which is far below the resolution of a float keypoint
 * (about 3e-5 px at 500 px), so the undistortion adds nothing to the
 * input's own rounding.  A keypoint Newton does not finish goes to
 * cv::undistortPoints with TermCriteria(COUNT | EPS, kUndistortMaxIterations,
 * kUndistortEpsPx), the behaviour before Newton.
 *
 * Where the lens model cannot be inverted (beyond the radius where strong
 * barrel distortion folds over, or a keypoint far outside the image), both
 * stop without a root, or at one on the far side of the fold.  Every result
 * is therefore checked by distorting it again through the whole model (the
 * model is cv::projectPoints's; optrid.undistort_test compares the two); a
 * keypoint that misses by more than kUndistortCheckPx is reported as failed
 * rather than triangulated from a wrong position.
 */
#ifndef OPTRID_UNDISTORT_HPP
#define OPTRID_UNDISTORT_HPP

#include <cstddef>
#include <cstdint>

#include "calibration.hpp"

namespace optrid
{

constexpr int kUndistortMaxIterations = 1000;
constexpr int kUndistortNewtonSteps = 20;
constexpr int kUndistortHalvings = 10;
constexpr double kUndistortEpsPx = 1e-8;
constexpr double kUndistortCheckPx = 1e-6;

/*
 * Undistort n keypoints of one camera in place: pts[i * stride] for
 * i < n (stride in points, so a view of interleaved tracks can be passed).
 * A camera without distortion (cam.D empty) leaves them unchanged.
 *
 * @param[out] failed  set to 1 for a finite keypoint whose undistortion did
 *                     not converge (its point becomes NaN); left alone
 *                     otherwise.  Non-finite keypoints stay non-finite, for
 *                     the core to report.
 * Throws cv::Exception only on a malformed camera (make_camera() prevents
 * that) and std::bad_alloc.
 */
void undistort_in_place(const Camera &cam, double (*pts)[2], size_t n, size_t stride,
                        uint8_t *failed);

} // namespace optrid

#endif
