/*
 * undistort_test.cpp -- optrid's undistortion (Newton on OpenCV's lens
 * model, OpenCV's fixed point where Newton stops) against OpenCV itself:
 *   - rays projected by cv::projectPoints come back as the ray's pixel of K;
 *   - every keypoint of the image equals cv::undistortPoints run to
 *     convergence far beyond optrid's criteria (1e-13 px);
 *   - every answer it gives lands back on its keypoint through
 *     cv::projectPoints, and what has no preimage (beyond the fold of a
 *     strong barrel lens) is reported failed, not moved;
 * for every length of OpenCV's coefficient vector (4, 5, 8, 12, 14).
 */
#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

#include <opencv2/calib3d.hpp>

#include "calibration.hpp"
#include "messages.hpp"
#include "random.h"
#include "undistort.hpp"

#include "check_util.h"

using namespace optrid_test;

namespace
{

/* The fixture's lenses (barrel, strong barrel, rational, thin prism), and
 * three more: 4 coefficients, pincushion, and a tilted sensor (14). */
std::vector<TestCamera> lenses()
{
    std::vector<TestCamera> out;
    for (const TestCamera &c : test_cameras())
        if (!c.D.empty())
            out.push_back(c);
    TestCamera base = out[0];
    base.name = "four";
    base.D = {-0.12, 0.03, 4e-4, -3e-4};
    out.push_back(base);
    base.name = "pincushion";
    base.D = {0.15, 0.02, -5e-4, 2e-4, 0.005};
    out.push_back(base);
    base.name = "tilt";
    base.D = {-0.2, 0.05, 1e-3, -5e-4, 0.01, 0, 0, 0, 5e-4, -1e-4, 2e-4, 1e-4, 0.01, -0.02};
    out.push_back(base);
    return out;
}

optrid::Camera daemon_camera(const TestCamera &tc)
{
    optrid::CameraSpec spec;
    spec.name = tc.name;
    spec.has_K = spec.has_R = spec.has_t = true;
    for (int r = 0; r < 3; ++r) {
        for (int k = 0; k < 3; ++k) {
            spec.K[r][k] = tc.K(r, k);
            spec.R[r][k] = tc.R(r, k);
        }
        spec.t[r] = tc.t(r);
    }
    spec.D = tc.D;
    optrid::Camera cam;
    optrid::CameraProblem why;
    ck_assert_msg(optrid::make_camera(spec, &cam, &why), "%s: %s", tc.name.c_str(),
                  why.problem.c_str());
    return cam;
}

/* optrid's undistortion of raw pixels; failed flags in *failed. */
std::vector<Eigen::Vector2d> undistort(const optrid::Camera &cam,
                                       const std::vector<Eigen::Vector2d> &raw,
                                       std::vector<uint8_t> *failed)
{
    std::vector<double> pts;
    for (const auto &p : raw) {
        pts.push_back(p(0));
        pts.push_back(p(1));
    }
    failed->assign(raw.size(), 0);
    optrid::undistort_in_place(cam, reinterpret_cast<double(*)[2]>(pts.data()), raw.size(), 1,
                               failed->data());
    std::vector<Eigen::Vector2d> out;
    for (size_t i = 0; i < raw.size(); ++i)
        out.emplace_back(pts[2 * i], pts[2 * i + 1]);
    return out;
}

/* cv::projectPoints of undistorted pixels of K: where the lens puts them. */
std::vector<Eigen::Vector2d> distort_by_opencv(const TestCamera &tc,
                                               const std::vector<Eigen::Vector2d> &und)
{
    const cv::Matx33d K = to_cv(tc.K);
    std::vector<cv::Point3d> rays;
    for (const auto &p : und)
        rays.emplace_back((p(0) - K(0, 2)) / K(0, 0), (p(1) - K(1, 2)) / K(1, 1), 1.0);
    std::vector<cv::Point2d> back;
    cv::projectPoints(rays, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), K, cv::Mat(tc.D).reshape(1, 1),
                      back);
    std::vector<Eigen::Vector2d> out;
    for (const auto &p : back)
        out.emplace_back(p.x, p.y);
    return out;
}

/* A grid over the image (1000 x 800), its corners and edges included. */
std::vector<Eigen::Vector2d> image_grid(double step)
{
    std::vector<Eigen::Vector2d> g;
    for (double y = 0; y <= 800; y += step)
        for (double x = 0; x <= 1000; x += step)
            g.emplace_back(x, y);
    return g;
}

} // namespace

START_TEST(projected_rays_come_back_as_their_pixels_of_K)
{
    optri_test::Rng rng(20261215);
    for (const TestCamera &tc : lenses()) {
        const optrid::Camera cam = daemon_camera(tc);
        /* Rays over the field of view, slightly past it. */
        std::vector<Eigen::Vector2d> truth;
        for (int i = 0; i < 3000; ++i)
            truth.emplace_back(rng.uniform(-50.0, 1050.0), rng.uniform(-40.0, 840.0));
        const std::vector<Eigen::Vector2d> raw = distort_by_opencv(tc, truth);
        std::vector<uint8_t> failed;
        const std::vector<Eigen::Vector2d> und = undistort(cam, raw, &failed);
        double worst = 0.0;
        for (size_t i = 0; i < raw.size(); ++i) {
            ck_assert_msg(!failed[i], "%s: the projection of (%g, %g) reported failed",
                          tc.name.c_str(), truth[i](0), truth[i](1));
            worst = std::fmax(worst, (und[i] - truth[i]).norm());
        }
        std::printf("lens %-10s: projected rays back within %.3g px (3000 rays)\n", tc.name.c_str(),
                    worst);
        /* A forward error of 1e-8 px, stretched by the inverse slope of the
         * lens (at most ~4 at the corners of the strong one). */
        ck_assert_msg(worst <= 1e-7, "%s: %g px from the ray's pixel", tc.name.c_str(), worst);
    }
}
END_TEST

START_TEST(every_pixel_equals_opencv_undistortion_run_to_convergence)
{
    for (const TestCamera &tc : lenses()) {
        const optrid::Camera cam = daemon_camera(tc);
        const std::vector<Eigen::Vector2d> raw = image_grid(20.0);
        std::vector<uint8_t> failed;
        const std::vector<Eigen::Vector2d> und = undistort(cam, raw, &failed);
        const std::vector<Eigen::Vector2d> ref = undistort_to_convergence(tc, raw);
        const std::vector<Eigen::Vector2d> ref_back = distort_by_opencv(tc, ref);
        double worst = 0.0;
        size_t compared = 0;
        for (size_t i = 0; i < raw.size(); ++i) {
            ck_assert_msg(!failed[i], "%s: (%g, %g) reported failed", tc.name.c_str(), raw[i](0),
                          raw[i](1));
            /* Only where OpenCV itself converged (its answer lands back). */
            if ((ref_back[i] - raw[i]).norm() > 1e-9)
                continue;
            ++compared;
            worst = std::fmax(worst, (und[i] - ref[i]).norm());
        }
        std::printf("lens %-10s: %zu of %zu pixels compared, worst %.3g px from OpenCV\n",
                    tc.name.c_str(), compared, raw.size(), worst);
        ck_assert_msg(compared >= raw.size() * 99 / 100, "%s: OpenCV converged on %zu of %zu",
                      tc.name.c_str(), compared, raw.size());
        ck_assert_msg(worst <= 1e-7, "%s: %g px from OpenCV", tc.name.c_str(), worst);
    }
}
END_TEST

START_TEST(answers_land_back_and_what_has_no_preimage_is_failed)
{
    /* A wide grid, three times the image: beyond the fold of the strong
     * barrel lens there is no ray, and the answer must be 'failed'. */
    for (const TestCamera &tc : lenses()) {
        const optrid::Camera cam = daemon_camera(tc);
        std::vector<Eigen::Vector2d> raw;
        for (double y = -800; y <= 1600; y += 40)
            for (double x = -1000; x <= 2000; x += 40)
                raw.emplace_back(x, y);
        std::vector<uint8_t> failed;
        const std::vector<Eigen::Vector2d> und = undistort(cam, raw, &failed);
        std::vector<Eigen::Vector2d> ok_raw, ok_und;
        size_t n_failed = 0;
        for (size_t i = 0; i < raw.size(); ++i) {
            if (failed[i]) {
                ++n_failed;
                /* Left as it was, for the handler to flag. */
                ck_assert(und[i] == raw[i]);
                continue;
            }
            ok_raw.push_back(raw[i]);
            ok_und.push_back(und[i]);
        }
        const std::vector<Eigen::Vector2d> back = distort_by_opencv(tc, ok_und);
        double worst = 0.0;
        for (size_t i = 0; i < back.size(); ++i)
            worst = std::fmax(worst, (back[i] - ok_raw[i]).norm());
        std::printf("lens %-10s: %zu of %zu wide-grid keypoints failed, the rest land back "
                    "within %.3g px\n",
                    tc.name.c_str(), n_failed, raw.size(), worst);
        ck_assert_msg(worst <= optrid::kUndistortCheckPx, "%s: an answer lands %g px away",
                      tc.name.c_str(), worst);
        if (tc.name == "strong")
            ck_assert_msg(n_failed > 0, "the strong lens folds over inside the wide grid");
    }
}
END_TEST

START_TEST(non_finite_keypoints_stay_non_finite_and_are_not_failed)
{
    const TestCamera tc = lenses()[0];
    const optrid::Camera cam = daemon_camera(tc);
    const double nan = std::numeric_limits<double>::quiet_NaN(),
                 inf = std::numeric_limits<double>::infinity();
    const std::vector<Eigen::Vector2d> raw = {
        {nan, 10.0}, {10.0, inf}, {-inf, nan}, {500.0, 400.0}};
    std::vector<uint8_t> failed;
    const std::vector<Eigen::Vector2d> und = undistort(cam, raw, &failed);
    for (size_t i = 0; i < 3; ++i) {
        ck_assert(!failed[i]);
        ck_assert(!std::isfinite(und[i](0)) || !std::isfinite(und[i](1)));
    }
    ck_assert(!failed[3] && und[3].allFinite());
}
END_TEST

START_TEST(undistortion_converges_at_the_corners_where_five_iterations_do_not)
{
    /* What OpenCV's default (5 iterations) leaves at the corner of the
     * moderate lens (k1 = -0.21) -- the reason for running to convergence. */
    const TestCamera tc = lenses()[0];
    const cv::Matx33d K = to_cv(tc.K);
    std::vector<cv::Point2d> corner{{0.0, 0.0}}, und5;
    cv::undistortPoints(corner, und5, K, cv::Mat(tc.D).reshape(1, 1), cv::noArray(), K);
    const auto ref = undistort_to_convergence(tc, {Eigen::Vector2d(0.0, 0.0)});
    std::vector<uint8_t> failed;
    const auto ours = undistort(daemon_camera(tc), {Eigen::Vector2d(0.0, 0.0)}, &failed);
    const double off5 = std::hypot(und5[0].x - ref[0](0), und5[0].y - ref[0](1));
    const double off = (ours[0] - ref[0]).norm();
    std::printf("corner of lens %s: OpenCV's default 5 iterations leave %.3g px, optrid %.3g px\n",
                tc.name.c_str(), off5, off);
    ck_assert_msg(off5 > 0.01, "5 iterations leave only %g px", off5);
    ck_assert_msg(!failed[0] && off <= 1e-7, "optrid: %g px", off);
}
END_TEST

int main()
{
    Suite *s = suite_create("optrid undistort");
    TCase *tc = optri_test::make_tcase("undistort");
    tcase_add_test(tc, projected_rays_come_back_as_their_pixels_of_K);
    tcase_add_test(tc, every_pixel_equals_opencv_undistortion_run_to_convergence);
    tcase_add_test(tc, answers_land_back_and_what_has_no_preimage_is_failed);
    tcase_add_test(tc, non_finite_keypoints_stay_non_finite_and_are_not_failed);
    tcase_add_test(tc, undistortion_converges_at_the_corners_where_five_iterations_do_not);
    suite_add_tcase(s, tc);
    return optri_test::run_suite(s);
}
