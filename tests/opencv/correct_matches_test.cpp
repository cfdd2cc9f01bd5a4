/*
 * correct_matches_test.cpp -- optri::correctMatches against cv::correctMatches
 * (Hartley-Sturm).  On well-conditioned data the two agree to 1e-6 px.
 * Elsewhere OpenCV's polynomial loses precision on raw pixel coordinates
 * (lib/doc/math.md), and where the two differ ours must be the better answer.
 *
 * "Better" is measured by the reprojection error of the 3-D point that the
 * corrected matches define.  The point is triangulated from them with the
 * Eigen DLT of tests/support and reprojected through the true cameras.  A
 * bare distance to the input would favour a pair that is off the epipolar
 * constraint.
 */
#include <cmath>
#include <cstdio>
#include <vector>

#include <optri/opencv.hpp>

#include "opencv_test_util.hpp"
#include "random.h"
#include "scenes.h"

#include "check_util.h"

using namespace optri_test;

namespace
{

/* Matches seen by a random two-view rig, OpenCV's F for it, and the rig. */
struct Matches {
    std::vector<Mat34> P;
    cv::Mat F;      // x2^T F x1 = 0, pixels, unit norm
    cv::Mat p1, p2; // 1 x n CV_64FC2
};

/* centred: shift both images so that the principal point is near (0, 0),
 * the conditioning under which cv::correctMatches is accurate. */
Matches random_matches(Rng &rng, int n, double sigma, bool centred)
{
    Config c = random_config(rng, 2, Family::generic);
    if (centred) {
        Eigen::Matrix3d T;
        T << 1, 0, -500, 0, 1, -500, 0, 0, 1;
        for (Mat34 &P : c.P) {
            P = T * P;
        }
    }
    Matches m;
    m.P = c.P;
    cv::eigen2cv(Eigen::Matrix3d(fundamental_matrix(c.P[0], c.P[1]).transpose()), m.F);
    m.p1.create(1, n, CV_64FC2);
    m.p2.create(1, n, CV_64FC2);
    for (int i = 0; i < n; i++) {
        const Points2 x = noisy_projections(rng, c.P, rng.in_cube(1.0), sigma);
        m.p1.at<cv::Vec2d>(i) = cv::Vec2d(x[0](0), x[0](1));
        m.p2.at<cv::Vec2d>(i) = cv::Vec2d(x[1](0), x[1](1));
    }
    return m;
}

Eigen::Vector2d at(const cv::Mat &p, int i)
{
    const cv::Vec2d v = p.at<cv::Vec2d>(i);
    return Eigen::Vector2d(v[0], v[1]);
}

/* Reprojection error, px^2, of the point the corrected pair (c1, c2) defines. */
double consistent_error(const Matches &m, const cv::Mat &c1, const cv::Mat &c2, int i)
{
    const Eigen::Vector4d X = triangulate_dlt(m.P, {at(c1, i), at(c2, i)});
    return reprojection_error_h(m.P, {at(m.p1, i), at(m.p2, i)}, X);
}

double max_shift(const cv::Mat &a1, const cv::Mat &a2, const cv::Mat &b1, const cv::Mat &b2, int i)
{
    return std::fmax((at(a1, i) - at(b1, i)).norm(), (at(a2, i) - at(b2, i)).norm());
}

} // namespace

START_TEST(agrees_with_cv_correct_matches_to_a_micro_pixel_on_well_conditioned_data)
{
    Rng rng(2009);
    const double f0 = 600.0;
    int compared = 0;
    for (int rig = 0; rig < 20; rig++) {
        // Centred coordinates, sigma <= 1 px: OpenCV's raw-pixel path is exact.
        const Matches m = random_matches(rng, 40, rng.uniform(0.1, 1.0), true);
        cv::Mat o1, o2, c1, c2;
        optri::correctMatches(m.F, m.p1, m.p2, o1, o2);
        cv::correctMatches(m.F, m.p1, m.p2, c1, c2);
        for (int i = 0; i < m.p1.cols; i++) {
            const double d = max_shift(o1, o2, c1, c2, i);
            ck_assert_msg(d <= 1e-6, "rig %d, point %d: %g px from cv::correctMatches", rig, i, d);
            compared++;
        }
        // Image-corner coordinates, with OpenCV fed f0-normalised points and
        // F (where it is exact whatever the origin).
        const Matches r = random_matches(rng, 40, rng.uniform(0.1, 1.0), false);
        const cv::Matx33d D(f0, 0, 0, 0, f0, 0, 0, 0, 1);
        const cv::Mat Fn = cv::Mat(D * cv::Matx33d(r.F) * D);
        optri::correctMatches(r.F, r.p1, r.p2, o1, o2);
        cv::correctMatches(Fn, r.p1 / f0, r.p2 / f0, c1, c2);
        c1 *= f0;
        c2 *= f0;
        for (int i = 0; i < r.p1.cols; i++) {
            const double d = max_shift(o1, o2, c1, c2, i);
            ck_assert_msg(d <= 1e-6, "rig %d, point %d: %g px from normalised cv::correctMatches",
                          rig, i, d);
            compared++;
        }
    }
    ck_assert_int_eq(compared, 20 * 80);
}
END_TEST

START_TEST(where_it_differs_from_cv_correct_matches_its_error_is_lower)
{
    Rng rng(1997);
    int differing = 0, total = 0;
    double largest = 0.0;
    for (int rig = 0; rig < 20; rig++) {
        const Matches m = random_matches(rng, 50, rng.uniform(0.5, 5.0), false);
        cv::Mat o1, o2, c1, c2;
        optri::correctMatches(m.F, m.p1, m.p2, o1, o2);
        cv::correctMatches(m.F, m.p1, m.p2, c1, c2);
        const cv::Matx33d F(m.F);
        for (int i = 0; i < m.p1.cols; i++, total++) {
            // Ours is on the constraint: point 2 within 1e-6 px of the
            // epipolar line of point 1.
            const cv::Vec3d l = F * cv::Vec3d(at(o1, i)(0), at(o1, i)(1), 1.0);
            const double dist = std::fabs(l.dot(cv::Vec3d(at(o2, i)(0), at(o2, i)(1), 1.0))) /
                                std::hypot(l[0], l[1]);
            ck_assert_msg(dist <= 1e-6, "rig %d, point %d: %g px off the epipolar line", rig, i,
                          dist);
            const double shift = max_shift(o1, o2, c1, c2, i);
            largest = std::fmax(largest, shift);
            if (shift <= 1e-6) {
                continue;
            }
            differing++;
            const double eo = consistent_error(m, o1, o2, i), ec = consistent_error(m, c1, c2, i);
            ck_assert_msg(not_above(eo, ec, 1e-9, 1e-12),
                          "rig %d, point %d: optri %.12g px^2, cv::correctMatches %.12g px^2", rig,
                          i, eo, ec);
        }
    }
    std::printf("%d of %d matches differ from cv::correctMatches by more than 1e-6 px (at most "
                "%.3g px); optri's error is the lower at every one\n",
                differing, total, largest);
    // The comparison must have had something to compare.
    ck_assert_int_gt(differing, 0);
}
END_TEST

START_TEST(keeps_the_size_and_type_of_its_inputs)
{
    Rng rng(3);
    const Matches m = random_matches(rng, 9, 1.0, false);
    cv::Mat_<double> x1(2, 9), x2(2, 9);
    for (int i = 0; i < 9; i++) {
        x1(0, i) = at(m.p1, i)(0), x1(1, i) = at(m.p1, i)(1);
        x2(0, i) = at(m.p2, i)(0), x2(1, i) = at(m.p2, i)(1);
    }
    const std::vector<PointArg> a = point_layouts(x1), b = point_layouts(x2);
    for (size_t l = 0; l < a.size(); l++) {
        if (a[l].is_vf || a[l].is_vd) {
            std::vector<cv::Point2f> f1, f2;
            std::vector<cv::Point2d> d1, d2;
            if (a[l].is_vf) {
                optri::correctMatches(m.F, a[l].vf, b[l].vf, f1, f2);
                ck_assert(f1.size() == 9 && f2.size() == 9);
            } else {
                optri::correctMatches(m.F, a[l].vd, b[l].vd, d1, d2);
                ck_assert(d1.size() == 9 && d2.size() == 9);
            }
            continue;
        }
        cv::Mat o1, o2;
        optri::correctMatches(m.F, a[l].mat, b[l].mat, o1, o2);
        ck_assert_msg(o1.size() == a[l].mat.size() && o1.type() == a[l].mat.type() &&
                          o2.size() == b[l].mat.size() && o2.type() == b[l].mat.type(),
                      "%s in, %dx%d %s out", a[l].name.c_str(), o1.rows, o1.cols,
                      cv::typeToString(o1.type()).c_str());
        // OpenCV's own layout (1xN two-channel): the same size and type as it.
        if (a[l].mat.rows == 1 && a[l].mat.channels() == 2) {
            cv::Mat c1, c2;
            cv::correctMatches(m.F, a[l].mat, b[l].mat, c1, c2);
            ck_assert(o1.size() == c1.size() && o1.type() == c1.type());
            ck_assert(o2.size() == c2.size() && o2.type() == c2.type());
        }
    }
}
END_TEST

START_TEST(the_scale_and_sign_of_f_do_not_matter)
{
    Rng rng(4);
    const Matches m = random_matches(rng, 30, 2.0, false);
    cv::Mat a1, a2, b1, b2, c1, c2;
    optri::correctMatches(m.F, m.p1, m.p2, a1, a2);
    optri::correctMatches(m.F * -1e-4, m.p1, m.p2, b1, b2);
    cv::Mat F32;
    cv::Mat(m.F * 1e3).convertTo(F32, CV_32F);
    optri::correctMatches(F32, m.p1, m.p2, c1, c2);
    for (int i = 0; i < 30; i++) {
        // Another scale or sign of F is another camera pair for the core, so
        // the iteration stops at another point within its tolerance.
        ck_assert_msg(max_shift(a1, a2, b1, b2, i) <= 1e-7, "point %d moved %g px with F's scale",
                      i, max_shift(a1, a2, b1, b2, i));
        // A CV_32F F is F rounded to 7 digits: the matches move by about that.
        ck_assert_msg(max_shift(a1, a2, c1, c2, i) <= 1e-3, "point %d: CV_32F F moved it %g px", i,
                      max_shift(a1, a2, c1, c2, i));
    }
}
END_TEST

START_TEST(an_f_of_rank_three_is_used_through_its_nearest_rank_two_matrix)
{
    Rng rng(5);
    const Matches m = random_matches(rng, 30, 1.0, false);
    // Nearest in f0-scaled units (the documented meaning): Fn = D F D.
    const double f0 = OPTRI_DEFAULT_F0;
    const cv::Matx33d D(f0, 0, 0, 0, f0, 0, 0, 0, 1), Di = D.inv();
    cv::Matx33d Fn = D * cv::Matx33d(m.F) * D;
    Fn = Fn * (1.0 / cv::norm(Fn));
    Fn(1, 2) += 1e-2; // a clearly rank-3 perturbation of a unit-norm matrix
    const cv::Matx33d F = Di * Fn * Di;
    // The nearest rank-2 matrix, by OpenCV's SVD.
    cv::Matx33d u, vt;
    cv::Matx31d w;
    cv::SVD::compute(Fn, w, u, vt);
    const cv::Matx33d F2 = Di * (u * cv::Matx33d(w(0), 0, 0, 0, w(1), 0, 0, 0, 0) * vt) * Di;
    ck_assert_msg(w(2) > 1e-4 * w(0), "the perturbed F is not rank 3: %g", w(2) / w(0));
    cv::Mat a1, a2, b1, b2;
    optri::correctMatches(F, m.p1, m.p2, a1, a2);
    optri::correctMatches(F2, m.p1, m.p2, b1, b2);
    for (int i = 0; i < 30; i++) {
        ck_assert_msg(max_shift(a1, a2, b1, b2, i) <= 1e-6, "point %d: %g px apart", i,
                      max_shift(a1, a2, b1, b2, i));
    }
}
END_TEST

/* The epipoles of F (x2^T F x1 = 0) by OpenCV's SVD: e1 in image 1 (F e1 = 0)
 * and e2 in image 2 (e2^T F = 0). */
void epipoles(const cv::Mat &F, cv::Vec2d &e1, cv::Vec2d &e2)
{
    cv::Mat w, u, vt;
    cv::SVD::compute(F, w, u, vt, cv::SVD::FULL_UV);
    const cv::Mat r = vt.row(2), l = u.col(2);
    e1 = cv::Vec2d(r.at<double>(0) / r.at<double>(2), r.at<double>(1) / r.at<double>(2));
    e2 = cv::Vec2d(l.at<double>(0) / l.at<double>(2), l.at<double>(1) / l.at<double>(2));
}

/* A match with a point on its epipole already satisfies x2^T F x1 = 0, so
 * its optimal correction is the match itself (E = 0): what cv::correctMatches
 * returns, and what optri used to miss by up to 50 px (E 2500 px^2 on a
 * forward-motion pair with a feature at the focus of expansion) or answer
 * with NaN (both points on their epipoles).  F from the cameras, and from
 * cv::findFundamentalMat on their exact matches. */
START_TEST(a_match_on_its_epipole_comes_back_unchanged)
{
    Rng rng(6);
    double worst_cv = 0.0;
    for (int rig = 0; rig < 40; rig++) {
        // Forward motion (epipoles in the image) and converging pairs.
        Matches m = random_matches(rng, 30, 0.0, false);
        if (rig % 2 == 0) {
            Intrinsics in;
            const Eigen::Vector3d C0 = rng.in_cube(1.0), w = rng.unit_vector();
            const Eigen::Vector3d C1 = C0 + rng.uniform(0.3, 2.0) * w, up = w.unitOrthogonal();
            m.P = {look_at_camera(in, C0, C0 + 10.0 * w, up),
                   look_at_camera(in, C1, C1 + 10.0 * w, up)};
            cv::eigen2cv(Eigen::Matrix3d(fundamental_matrix(m.P[0], m.P[1]).transpose()), m.F);
        }
        cv::Mat F = m.F;
        if (rig % 4 == 1) {
            // The 8-point estimate from 30 exact matches (of points spread
            // through space: their images are exact whatever the depths).
            std::vector<cv::Point2d> a, b;
            for (int i = 0; i < 30; i++) {
                const Points2 x = project_all(m.P, 10.0 * rng.in_cube(1.0));
                a.emplace_back(x[0](0), x[0](1));
                b.emplace_back(x[1](0), x[1](1));
            }
            F = cv::findFundamentalMat(a, b, cv::FM_8POINT);
            ck_assert_msg(F.rows == 3 && F.cols == 3, "rig %d: no F", rig);
        }
        cv::Vec2d e1, e2;
        epipoles(F, e1, e2);
        for (int which = 0; which < 3; which++) {
            // Point 1 on its epipole, point 2 on its epipole, or both.
            cv::Mat p1(1, 10, CV_64FC2), p2(1, 10, CV_64FC2);
            for (int i = 0; i < 10; i++) {
                const cv::Vec2d r1(rng.uniform(0.0, 1000.0), rng.uniform(0.0, 1000.0));
                const cv::Vec2d r2(rng.uniform(0.0, 1000.0), rng.uniform(0.0, 1000.0));
                p1.at<cv::Vec2d>(i) = which != 1 ? e1 : r1;
                p2.at<cv::Vec2d>(i) = which != 0 ? e2 : r2;
            }
            cv::Mat o1, o2, c1, c2;
            optri::correctMatches(F, p1, p2, o1, o2);
            cv::correctMatches(F, p1, p2, c1, c2);
            for (int i = 0; i < 10; i++) {
                const double d = std::fmax(cv::norm(o1.at<cv::Vec2d>(i) - p1.at<cv::Vec2d>(i)),
                                           cv::norm(o2.at<cv::Vec2d>(i) - p2.at<cv::Vec2d>(i)));
                ck_assert_msg(d <= 1e-9, "rig %d (%s), case %d, match %d: moved %.3g px", rig,
                              rig % 4 == 1 ? "8-point F" : "camera F", which, i, d);
                const double dc = std::fmax(cv::norm(c1.at<cv::Vec2d>(i) - p1.at<cv::Vec2d>(i)),
                                            cv::norm(c2.at<cv::Vec2d>(i) - p2.at<cv::Vec2d>(i)));
                if (std::isfinite(dc))
                    worst_cv = std::fmax(worst_cv, dc);
            }
        }
    }
    std::printf("matches on their epipoles: optri returns them unchanged (<= 1e-9 px); "
                "cv::correctMatches moves them by up to %.3g px where it answers\n",
                worst_cv);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("opencv.correct_matches");
    TCase *tc = make_tcase("correct_matches");
    tcase_add_test(tc, agrees_with_cv_correct_matches_to_a_micro_pixel_on_well_conditioned_data);
    tcase_add_test(tc, where_it_differs_from_cv_correct_matches_its_error_is_lower);
    tcase_add_test(tc, keeps_the_size_and_type_of_its_inputs);
    tcase_add_test(tc, the_scale_and_sign_of_f_do_not_matter);
    tcase_add_test(tc, an_f_of_rank_three_is_used_through_its_nearest_rank_two_matrix);
    tcase_add_test(tc, a_match_on_its_epipole_comes_back_unchanged);
    suite_add_tcase(s, tc);
    return run_suite(s);
}
