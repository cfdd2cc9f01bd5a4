/*
 * camera.h -- pinhole cameras P = K [R | -R C] and the small pieces of
 * multi-view geometry the tests need, built with Eigen and independent of
 * optri.
 *
 * Conventions: pixels, x to the right, y down; the camera looks along its
 * +z axis.  R maps world directions to camera directions (rows are the
 * camera axes in world coordinates).
 */
#ifndef OPTRI_TEST_CAMERA_H
#define OPTRI_TEST_CAMERA_H

#include <vector>

#include <Eigen/Dense>

namespace optri_test
{

using Mat34 = Eigen::Matrix<double, 3, 4>;
using Points2 = std::vector<Eigen::Vector2d>;

/* Intrinsics: fx = focal, fy = focal * aspect, skew in pixels. */
struct Intrinsics {
    double focal = 600.0;
    double aspect = 1.0;
    double skew = 0.0;
    double cx = 500.0;
    double cy = 500.0;
};

Eigen::Matrix3d intrinsic_matrix(const Intrinsics &in);

/* Rotation of a camera at centre looking at target; `up` is the world
 * direction that should appear up (towards -y) in the image. */
Eigen::Matrix3d look_at_rotation(const Eigen::Vector3d &centre, const Eigen::Vector3d &target,
                                 const Eigen::Vector3d &up);

/* K [R | -R C]. */
Mat34 camera_matrix(const Eigen::Matrix3d &K, const Eigen::Matrix3d &R,
                    const Eigen::Vector3d &centre);

/* camera_matrix(K, look_at_rotation(...), centre). */
Mat34 look_at_camera(const Intrinsics &in, const Eigen::Vector3d &centre,
                     const Eigen::Vector3d &target, const Eigen::Vector3d &up);

/* The affine (weak-perspective) counterpart of look_at_camera:
 * K [r1 -r1.C; r2 -r2.C; 0 0 0 d] with d = |target - centre|, so that points
 * near the target image where the perspective camera puts them.  Its last
 * row is 0 0 0 d: it has no finite centre and no depth sign. */
Mat34 affine_look_at_camera(const Intrinsics &in, const Eigen::Vector3d &centre,
                            const Eigen::Vector3d &target, const Eigen::Vector3d &up);

/* An affine camera: the left 3x3 block's last row is zero. */
bool is_affine(const Mat34 &P);

/* The homogeneous centre: the unit null vector of P (w = 0 for an affine
 * camera), by Eigen's SVD. */
Eigen::Vector4d camera_centre_h(const Mat34 &P);

/* Pixel projection of a finite point / of a homogeneous point. */
Eigen::Vector2d project(const Mat34 &P, const Eigen::Vector3d &X);
Eigen::Vector2d project_h(const Mat34 &P, const Eigen::Vector4d &Xh);

/* Centre of a finite (not affine) camera: -M^{-1} p4. */
Eigen::Vector3d camera_centre(const Mat34 &P);

/* sign(det M) * (P^3 . (X, 1)): positive in front of the camera.  An affine
 * camera has no depth sign (det M = 0); for it this is P^3 . (X, 1). */
double depth(const Mat34 &P, const Eigen::Vector3d &X);

/* Sum over views of ||x_k - pi(P_k X)||^2, pixels^2. */
double reprojection_error(const std::vector<Mat34> &P, const Points2 &x, const Eigen::Vector3d &X);
double reprojection_error_h(const std::vector<Mat34> &P, const Points2 &x,
                            const Eigen::Vector4d &Xh);

/* Homogeneous DLT on the rows x P^3 - P^1, y P^3 - P^2 (each row scaled to
 * unit norm), by Eigen's JacobiSVD.  Returns a unit 4-vector. */
Eigen::Vector4d triangulate_dlt(const std::vector<Mat34> &P, const Points2 &x);

/* Fundamental matrix in optri's convention x0^T F x1 = 0, built as
 * ([e1]_x P1 P0^+)^T from the pseudo-inverse (Hartley & Zisserman, eq. 9.1),
 * unit Frobenius norm. */
Eigen::Matrix3d fundamental_matrix(const Mat34 &P0, const Mat34 &P1);

/* [v]_x, so that [v]_x w = v x w. */
Eigen::Matrix3d cross_matrix(const Eigen::Vector3d &v);

/* diag(1/f0, 1/f0, 1) P: the matrix that maps to (x/f0, y/f0, 1). */
Mat34 normalised_camera(const Mat34 &P, double f0);

/* Copies into the C layout optri takes. */
void to_array(const Mat34 &P, double out[3][4]);
void to_array(const std::vector<Mat34> &P, double out[][3][4]);
void to_array(const Points2 &x, double out[][2]);

} // namespace optri_test

#endif
