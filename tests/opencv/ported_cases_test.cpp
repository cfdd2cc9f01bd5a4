/*
 * ported_cases_test.cpp -- OpenCV's own triangulation tests, ported to
 * optri::triangulatePoints / optri::correctMatches (OpenCV 4.6.0 and
 * opencv_contrib 4.6.0; the cases and tolerances are theirs, the code is not):
 *
 *  - calib3d Calib3d_Triangulate.accuracy: the cameras of OpenCV issues 4334
 *    and 3461, run here through every accepted point layout and depth and
 *    every matrix depth;
 *  - calib3d CV_StereoCalibrationTest, the triangulation sub-check: 500
 *    random rectified matches triangulated and compared with
 *    cv::perspectiveTransform through the Q of cv::stereoRectify, and the
 *    correctMatches sub-check (epipolar residual <= 1e-5).  OpenCV's test
 *    calibrates from images in opencv_extra, which we do not have; the
 *    calibration used here is the one of OpenCV's test
 *    Calib3d_StereoCalibrate.regression_11131;
 *  - contrib sfm Sfm_triangulate.TriangulateDLT (two views, 30 points) and
 *    NViewTriangulate_FiveViews (five views, 6 points): squared reprojection
 *    error <= 1e-7 px^2 and squared 3-D error <= 1e-9, on sfm's generated
 *    scene (same generator, same cv::RNG seeds).
 */
#include <cmath>
#include <string>
#include <vector>

#include <optri/opencv.hpp>

#include "opencv_test_util.hpp"

#include "check_util.h"

using namespace optri_test;

namespace
{

struct MatrixArg {
    std::string name;
    cv::Mat mat;
    cv::Matx34d matx;
    bool is_matx = false;
    cv::_InputArray arg() const { return is_matx ? cv::_InputArray(matx) : cv::_InputArray(mat); }
};

/* P as CV_64F, as CV_32F and as cv::Matx34d. */
std::vector<MatrixArg> matrix_forms(const cv::Matx34d &P)
{
    std::vector<MatrixArg> out(3);
    out[0].name = "Mat CV_64F";
    out[0].mat = cv::Mat(P).clone();
    out[1].name = "Mat CV_32F";
    cv::Mat(P).convertTo(out[1].mat, CV_32F);
    out[2].name = "Matx34d";
    out[2].matx = P;
    out[2].is_matx = true;
    return out;
}

/* Calib3d_Triangulate.accuracy, one case: x1, x2 through every layout pair
 * and matrix form must triangulate within tol (infinity norm) of X0. */
void check_accuracy_case(const cv::Matx34d &P1, const cv::Matx34d &P2, const cv::Vec2f &x1,
                         const cv::Vec2f &x2, const cv::Vec3f &X0, double tol, const char *label)
{
    cv::Mat_<double> a(2, 1), b(2, 1);
    a << x1[0], x1[1];
    b << x2[0], x2[1];
    const std::vector<PointArg> la = point_layouts(a), lb = point_layouts(b);
    const std::vector<MatrixArg> m1 = matrix_forms(P1), m2 = matrix_forms(P2);
    int runs = 0;
    for (size_t f = 0; f < m1.size(); f++) {
        for (size_t l = 0; l < la.size(); l++) {
            cv::Mat res;
            optri::triangulatePoints(m1[f].arg(), m2[f].arg(), la[l].arg(), lb[l].arg(), res);
            ck_assert_msg(
                res.rows == 4 && res.cols == 1 && res.channels() == 1 && res.depth() == la[l].depth,
                "%s, %s, %s: output is %dx%d %s", label, m1[f].name.c_str(), la[l].name.c_str(),
                res.rows, res.cols, cv::typeToString(res.type()).c_str());
            const cv::Mat_<double> X = euclidean(res);
            const double err =
                std::fmax(std::fabs(X(0) - X0[0]),
                          std::fmax(std::fabs(X(1) - X0[1]), std::fabs(X(2) - X0[2])));
            ck_assert_msg(err <= tol, "%s, %s, %s: |X - X0|_inf = %g > %g", label,
                          m1[f].name.c_str(), la[l].name.c_str(), err, tol);
            runs++;
        }
    }
    ck_assert_int_eq(runs, 24);
}

} // namespace

START_TEST(issue_4334_cameras_triangulate_within_opencv_tolerance_for_every_input_form)
{
    const cv::Matx34d P1(250, 0, 200, 0, 0, 250, 150, 0, 0, 0, 1, 0);
    const cv::Matx34d P2(250, 0, 200, -250, 0, 250, 150, 0, 0, 0, 1, 0);
    check_accuracy_case(P1, P2, cv::Vec2f(200.f, 0.f), cv::Vec2f(170.f, 1.f),
                        cv::Vec3f(0.f, -5.f, 25 / 3.f), 1e-1, "issue 4334");
}
END_TEST

START_TEST(issue_3461_cameras_triangulate_within_opencv_tolerance_for_every_input_form)
{
    const cv::Matx33d K1(6137.147949, 0.000000, 644.974609, 0.000000, 6137.147949, 573.442749,
                         0.000000, 0.000000, 1.000000);
    const cv::Matx33d K2(6137.147949, 0.000000, 644.674438, 0.000000, 6137.147949, 573.079834,
                         0.000000, 0.000000, 1.000000);
    const cv::Matx34d RT1(1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0);
    const cv::Matx34d RT2(0.998297, 0.0064108, -0.0579766, 143.614334, -0.0065818, 0.999975,
                          -0.00275888, -5.160085, 0.0579574, 0.00313577, 0.998314, 96.066109);
    check_accuracy_case(K1 * RT1, K2 * RT2, cv::Vec2f(438.f, 19.f),
                        cv::Vec2f(452.363600f, 16.452225f),
                        cv::Vec3f(-81.049530f, -215.702804f, 2401.645449f), 2.0, "issue 3461");
}
END_TEST

namespace
{

/* The rectified pair of OpenCV's regression_11131 calibration. */
struct Rectified {
    cv::Mat P1, P2, Q, F;
};

Rectified rectified_pair()
{
    const cv::Matx33d M1(1457.572438721727, 0, 1212.945694211622, 0, 1457.522226502963,
                         1007.32058848921, 0, 0, 1);
    const cv::Matx33d M2(1460.868570835972, 0, 1215.024068023046, 0, 1460.791367088,
                         1011.107202932225, 0, 0, 1);
    const cv::Matx<double, 5, 1> D(0, 0, 0, 0, 0);
    const cv::Matx33d R(0.9985404059825475, 0.02963547172078553, -0.04515303352041626,
                        -0.03103795276460111, 0.9990471552537432, -0.03068268351343364,
                        0.04420071389006859, 0.03203935697372317, 0.9985087763742083);
    const cv::Matx31d T(0.9995500167379527, 0.0116311595111068, 0.02764923448462666);
    const cv::Size size(2456, 2058);
    Rectified r;
    cv::Mat R1, R2;
    cv::stereoRectify(M1, D, M2, D, size, R, T, R1, R2, r.P1, r.P2, r.Q, cv::CALIB_ZERO_DISPARITY,
                      1, size);
    // F as cv::stereoCalibrate returns it: K2^-T [T]x R K1^-1, F(2,2) = 1.
    const cv::Matx33d Tx(0, -T(2), T(1), T(2), 0, -T(0), -T(1), T(0), 0);
    cv::Matx33d F = M2.inv().t() * Tx * R * M1.inv();
    F = F * (1.0 / F(2, 2));
    r.F = cv::Mat(F).clone();
    return r;
}

/* The sub-check's random matches: x in [-300, 300]^2, disparity in
 * [0.1, 60], same y in both images. */
void rectified_matches(cv::RNG &rng, int n, cv::Mat &x1, cv::Mat &x2, cv::Mat &disparity)
{
    x1.create(2, n, CV_32F);
    x2.create(2, n, CV_32F);
    disparity.create(1, n, CV_32F);
    rng.fill(x1, cv::RNG::UNIFORM, -300.0f, 300.0f);
    rng.fill(disparity, cv::RNG::UNIFORM, 0.1f, 60.0f);
    cv::Mat(x1.row(0) - disparity).copyTo(x2.row(0));
    x1.row(1).copyTo(x2.row(1));
}

/* perspectiveTransform of (x, y, d) through Q: the reference 3-D points. */
cv::Mat reference_points(const cv::Mat &x1, const cv::Mat &disparity, const cv::Mat &Q)
{
    cv::Mat sparse;
    sparse.push_back(x1);
    sparse.push_back(disparity);
    sparse = cv::Mat(sparse.t()).reshape(3);
    cv::Mat out;
    cv::perspectiveTransform(sparse, out, Q);
    return out.reshape(1); // N x 3
}

} // namespace

START_TEST(rectified_matches_triangulate_to_the_points_q_reprojects)
{
    const Rectified r = rectified_pair();
    cv::RNG rng(0x5eed);
    const int n = 500;
    cv::Mat x1, x2, d;
    rectified_matches(rng, n, x1, x2, d);

    // OpenCV's criterion, on its CV_32F data: fewer than 20 % of the points
    // may have a coordinate more than 1e-3 from Q's.
    cv::Mat h;
    optri::triangulatePoints(r.P1, r.P2, x1, x2, h);
    ck_assert_int_eq(h.type(), CV_32F);
    const cv::Mat_<double> X = euclidean(h);
    const cv::Mat ref = reference_points(x1, d, r.Q);
    int failed = 0;
    for (int i = 0; i < n; i++) {
        for (int c = 0; c < 3; c++) {
            if (!(std::fabs(X(c, i) - ref.at<float>(i, c)) <= 1e-3)) {
                failed++;
                break;
            }
        }
    }
    ck_assert_msg(failed < 0.2 * n, "%d of %d points differ from Q's by more than 1e-3", failed, n);

    // The same matches in double: the data are noise-free, so every point
    // must agree with Q's (computed in double too) to rounding.  The
    // disparity is taken from the points, since x1 - d was rounded to float.
    cv::Mat x1d, x2d;
    x1.convertTo(x1d, CV_64F);
    x2.convertTo(x2d, CV_64F);
    const cv::Mat dd = x1d.row(0) - x2d.row(0);
    optri::triangulatePoints(r.P1, r.P2, x1d, x2d, h);
    ck_assert_int_eq(h.type(), CV_64F);
    const cv::Mat_<double> Xd = euclidean(h);
    const cv::Mat_<double> refd = reference_points(x1d, dd, r.Q);
    const double rel = max_relative_difference(Xd, cv::Mat_<double>(refd.t()));
    ck_assert_msg(rel <= 1e-9, "double matches: max relative difference %g from Q's", rel);
}
END_TEST

START_TEST(corrected_rectified_matches_satisfy_the_epipolar_constraint)
{
    const Rectified r = rectified_pair();
    cv::RNG rng(0x5eed);
    const int n = 500;
    cv::Mat x1, x2, d;
    rectified_matches(rng, n, x1, x2, d);
    // The sub-check's own layout: 1xN CV_32FC2.
    const cv::Mat p1 = cv::Mat(x1.t()).reshape(2, 1), p2 = cv::Mat(x2.t()).reshape(2, 1);
    cv::Mat n1, n2;
    optri::correctMatches(r.F, p1, p2, n1, n2);
    ck_assert(n1.size() == p1.size() && n1.type() == CV_32FC2);
    ck_assert(n2.size() == p2.size() && n2.type() == CV_32FC2);
    const cv::Matx33d F(r.F);
    for (int i = 0; i < n; i++) {
        const cv::Vec2f a = n1.at<cv::Vec2f>(0, i), b = n2.at<cv::Vec2f>(0, i);
        const cv::Vec3d ha(a[0], a[1], 1.0), hb(b[0], b[1], 1.0);
        const double residual = hb.dot(F * ha);
        ck_assert_msg(std::fabs(residual) <= 1e-5, "point %d: x2^T F x1 = %g", i, residual);
    }
}
END_TEST

namespace
{

/* contrib sfm's scene generator (modules/sfm/test/scene.cpp), same RNGs. */
struct SfmScene {
    std::vector<cv::Matx34d> P;
    cv::Mat_<double> X;              // 3 x n
    std::vector<cv::Mat_<double>> x; // per view, 2 x n
};

SfmScene sfm_scene(int n_views, int n_points)
{
    cv::RNG krng; // sfm's randomK has its own default-seeded generator
    cv::Matx33d K = cv::Matx33d::zeros();
    K(0, 0) = krng.uniform(100, 1000);
    K(1, 1) = krng.uniform(100, 1000);
    K(0, 2) = krng.uniform(-100, 100); // projective: off-centre principal point
    K(1, 2) = krng.uniform(-100, 100);
    K(2, 2) = 1.0;

    cv::RNG rng;
    SfmScene s;
    s.X.create(3, n_points);
    rng.fill(s.X, cv::RNG::UNIFORM, 0, 1);
    for (int v = 0; v < n_views; v++) {
        cv::Vec3d axis;
        rng.fill(axis, cv::RNG::UNIFORM, 0, 1);
        axis = axis / cv::norm(axis) * rng.uniform(0.0f, float(2 * CV_PI));
        cv::Matx33d R;
        cv::Rodrigues(axis, R);
        cv::Vec3d t(rng.uniform(-0.5f, 0.5f), rng.uniform(-0.5f, 0.5f), rng.uniform(1.0f, 2.0f));
        const cv::Mat_<double> Xc =
            cv::Mat(R) * s.X + cv::Mat(t) * cv::Mat_<double>::ones(1, n_points);
        double lo, hi;
        cv::minMaxIdx(Xc.row(2), &lo, &hi);
        if (lo < 0) {
            t[2] = t[2] - lo + 1.0; // in front of the camera
        }
        cv::Matx34d Rt;
        for (int i = 0; i < 3; i++) {
            for (int j = 0; j < 3; j++) {
                Rt(i, j) = R(i, j);
            }
            Rt(i, 3) = t[i];
        }
        s.P.push_back(K * Rt);
    }
    cv::Mat_<double> Xh(4, n_points);
    s.X.copyTo(Xh.rowRange(0, 3));
    Xh.row(3).setTo(1.0);
    for (int v = 0; v < n_views; v++) {
        const cv::Mat_<double> h = cv::Mat(s.P[v]) * Xh;
        cv::Mat_<double> x(2, n_points);
        for (int i = 0; i < n_points; i++) {
            x(0, i) = h(0, i) / h(2, i);
            x(1, i) = h(1, i) / h(2, i);
        }
        s.x.push_back(x);
    }
    return s;
}

/* sfm's checkTriangulation: per view and point, squared reprojection error
 * <= err2d; per point, squared 3-D error <= err3d. */
void check_sfm_result(const SfmScene &s, const cv::Mat &X, double err2d, double err3d,
                      const std::string &label)
{
    ck_assert_msg(X.rows == 3 && X.cols == s.X.cols && X.type() == CV_64F, "%s: output is %dx%d %s",
                  label.c_str(), X.rows, X.cols, cv::typeToString(X.type()).c_str());
    const cv::Mat_<double> Xd(X);
    for (int i = 0; i < s.X.cols; i++) {
        for (size_t v = 0; v < s.P.size(); v++) {
            const double e = reprojection_px2(cv::Mat_<double>(cv::Mat(s.P[v])), Xd(0, i), Xd(1, i),
                                              Xd(2, i), s.x[v](0, i), s.x[v](1, i));
            ck_assert_msg(e <= err2d, "%s: point %d, view %zu: squared reprojection error %g",
                          label.c_str(), i, v, e);
        }
        const double e3 = cv::norm(Xd.col(i) - s.X.col(i));
        ck_assert_msg(e3 * e3 <= err3d, "%s: point %d: squared 3-D error %g", label.c_str(), i,
                      e3 * e3);
    }
}

/* The sfm check through the list types users pass: vectors of 2xN Mat_
 * (sfm's own), of CV_32F Mats, of 1xN two-channel Mats and of point
 * vectors, with the matrices as std::vector<Mat> and std::vector<Matx34d>. */
void check_sfm_case(int n_views, int n_points)
{
    const SfmScene s = sfm_scene(n_views, n_points);
    std::vector<cv::Mat> Pm;
    for (const cv::Matx34d &P : s.P) {
        Pm.push_back(cv::Mat(P).clone());
    }
    std::vector<cv::Mat> x32, xc2;
    std::vector<std::vector<cv::Point2d>> xv;
    for (const cv::Mat_<double> &x : s.x) {
        cv::Mat f;
        x.convertTo(f, CV_32F);
        x32.push_back(f);
        xc2.push_back(cv::Mat(x.t()).reshape(2, 1).clone());
        std::vector<cv::Point2d> pts;
        for (int i = 0; i < x.cols; i++) {
            pts.emplace_back(x(0, i), x(1, i));
        }
        xv.push_back(pts);
    }
    cv::Mat X;
    optri::triangulatePoints(s.x, Pm, X);
    check_sfm_result(s, X, 1e-7, 1e-9, "vector<Mat_<double>> 2xN");
    optri::triangulatePoints(s.x, s.P, X);
    check_sfm_result(s, X, 1e-7, 1e-9, "vector<Matx34d> matrices");
    optri::triangulatePoints(x32, Pm, X);
    check_sfm_result(s, X, 1e-7, 1e-9, "vector<Mat> 2xN CV_32F");
    optri::triangulatePoints(xc2, Pm, X);
    check_sfm_result(s, X, 1e-7, 1e-9, "vector<Mat> 1xN CV_64FC2");
    optri::triangulatePoints(xv, Pm, X);
    check_sfm_result(s, X, 1e-7, 1e-9, "vector<vector<Point2d>>");
}

} // namespace

START_TEST(sfm_two_views_thirty_points_reproject_within_sfm_tolerance)
{
    check_sfm_case(2, 30);
}
END_TEST

START_TEST(sfm_five_views_six_points_reproject_within_sfm_tolerance)
{
    check_sfm_case(5, 6);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("opencv.ported_cases");
    TCase *tc = make_tcase("ported");
    tcase_add_test(tc, issue_4334_cameras_triangulate_within_opencv_tolerance_for_every_input_form);
    tcase_add_test(tc, issue_3461_cameras_triangulate_within_opencv_tolerance_for_every_input_form);
    tcase_add_test(tc, rectified_matches_triangulate_to_the_points_q_reprojects);
    tcase_add_test(tc, corrected_rectified_matches_satisfy_the_epipolar_constraint);
    tcase_add_test(tc, sfm_two_views_thirty_points_reproject_within_sfm_tolerance);
    tcase_add_test(tc, sfm_five_views_six_points_reproject_within_sfm_tolerance);
    suite_add_tcase(s, tc);
    return run_suite(s);
}
