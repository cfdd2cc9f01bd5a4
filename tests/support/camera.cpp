#include "camera.h"

#include <cmath>

namespace optri_test
{

Eigen::Matrix3d intrinsic_matrix(const Intrinsics &in)
{
    Eigen::Matrix3d K;
    K << in.focal, in.skew, in.cx, 0.0, in.focal * in.aspect, in.cy, 0.0, 0.0, 1.0;
    return K;
}

Eigen::Matrix3d look_at_rotation(const Eigen::Vector3d &centre, const Eigen::Vector3d &target,
                                 const Eigen::Vector3d &up)
{
    Eigen::Vector3d fwd = (target - centre).normalized();
    // Image x (right) is fwd x up; image y (down) completes a right-handed
    // frame, which then points away from `up`.
    Eigen::Vector3d right = fwd.cross(up).normalized();
    Eigen::Vector3d down = fwd.cross(right);
    Eigen::Matrix3d R;
    R.row(0) = right.transpose();
    R.row(1) = down.transpose();
    R.row(2) = fwd.transpose();
    return R;
}

Mat34 camera_matrix(const Eigen::Matrix3d &K, const Eigen::Matrix3d &R,
                    const Eigen::Vector3d &centre)
{
    Mat34 Rt;
    Rt.leftCols<3>() = R;
    Rt.col(3) = -R * centre;
    return K * Rt;
}

Mat34 look_at_camera(const Intrinsics &in, const Eigen::Vector3d &centre,
                     const Eigen::Vector3d &target, const Eigen::Vector3d &up)
{
    return camera_matrix(intrinsic_matrix(in), look_at_rotation(centre, target, up), centre);
}

Mat34 affine_look_at_camera(const Intrinsics &in, const Eigen::Vector3d &centre,
                            const Eigen::Vector3d &target, const Eigen::Vector3d &up)
{
    const Eigen::Matrix3d R = look_at_rotation(centre, target, up);
    Mat34 A = Mat34::Zero();
    A.block<2, 3>(0, 0) = R.topRows<2>();
    A.block<2, 1>(0, 3) = -R.topRows<2>() * centre;
    A(2, 3) = (target - centre).norm();
    return intrinsic_matrix(in) * A;
}

bool is_affine(const Mat34 &P)
{
    return P.block<1, 3>(2, 0).isZero(0.0);
}

Eigen::Vector4d camera_centre_h(const Mat34 &P)
{
    Eigen::JacobiSVD<Eigen::Matrix<double, 3, 4>> svd(P, Eigen::ComputeFullV);
    return svd.matrixV().col(3);
}

Eigen::Vector2d project(const Mat34 &P, const Eigen::Vector3d &X)
{
    Eigen::Vector3d y = P.leftCols<3>() * X + P.col(3);
    return y.head<2>() / y(2);
}

Eigen::Vector2d project_h(const Mat34 &P, const Eigen::Vector4d &Xh)
{
    Eigen::Vector3d y = P * Xh;
    return y.head<2>() / y(2);
}

Eigen::Vector3d camera_centre(const Mat34 &P)
{
    return -P.leftCols<3>().partialPivLu().solve(P.col(3));
}

double depth(const Mat34 &P, const Eigen::Vector3d &X)
{
    double s = P.leftCols<3>().determinant() < 0.0 ? -1.0 : 1.0;
    return s * (P.row(2).head<3>().dot(X) + P(2, 3));
}

double reprojection_error(const std::vector<Mat34> &P, const Points2 &x, const Eigen::Vector3d &X)
{
    double E = 0.0;
    for (size_t k = 0; k < P.size(); ++k)
        E += (x[k] - project(P[k], X)).squaredNorm();
    return E;
}

double reprojection_error_h(const std::vector<Mat34> &P, const Points2 &x,
                            const Eigen::Vector4d &Xh)
{
    double E = 0.0;
    for (size_t k = 0; k < P.size(); ++k)
        E += (x[k] - project_h(P[k], Xh)).squaredNorm();
    return E;
}

Eigen::Vector4d triangulate_dlt(const std::vector<Mat34> &P, const Points2 &x)
{
    Eigen::MatrixXd A(2 * P.size(), 4);
    for (size_t k = 0; k < P.size(); ++k) {
        Eigen::RowVector4d a = x[k](0) * P[k].row(2) - P[k].row(0);
        Eigen::RowVector4d b = x[k](1) * P[k].row(2) - P[k].row(1);
        A.row(2 * k) = a / a.norm();
        A.row(2 * k + 1) = b / b.norm();
    }
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(A, Eigen::ComputeFullV);
    Eigen::Vector4d Xh = svd.matrixV().col(3);
    return Xh / Xh.norm();
}

Eigen::Matrix3d cross_matrix(const Eigen::Vector3d &v)
{
    Eigen::Matrix3d S;
    S << 0.0, -v(2), v(1), v(2), 0.0, -v(0), -v(1), v(0), 0.0;
    return S;
}

Eigen::Matrix3d fundamental_matrix(const Mat34 &P0, const Mat34 &P1)
{
    // Centre of P0 as the null vector of P0 (works for any rank-3 P0).
    Eigen::JacobiSVD<Eigen::Matrix<double, 3, 4>> svd(P0, Eigen::ComputeFullV);
    Eigen::Vector4d C0 = svd.matrixV().col(3);
    Eigen::Matrix<double, 4, 3> P0pinv = P0.transpose() * (P0 * P0.transpose()).inverse();
    Eigen::Vector3d e1 = P1 * C0;
    // x1^T G x0 = 0 with G = [e1]_x P1 P0^+; optri's F is G^T.
    Eigen::Matrix3d G = cross_matrix(e1) * P1 * P0pinv;
    Eigen::Matrix3d F = G.transpose();
    return F / F.norm();
}

Mat34 normalised_camera(const Mat34 &P, double f0)
{
    Mat34 Q = P;
    Q.row(0) /= f0;
    Q.row(1) /= f0;
    return Q;
}

void to_array(const Mat34 &P, double out[3][4])
{
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 4; ++c)
            out[r][c] = P(r, c);
}

void to_array(const std::vector<Mat34> &P, double out[][3][4])
{
    for (size_t k = 0; k < P.size(); ++k)
        to_array(P[k], out[k]);
}

void to_array(const Points2 &x, double out[][2])
{
    for (size_t k = 0; k < x.size(); ++k) {
        out[k][0] = x[k](0);
        out[k][1] = x[k](1);
    }
}

} // namespace optri_test
