/*
 * bad_input_test.cpp -- every kind of bad input gets its documented status
 * (optri/status.h, optri.h, geometry.h) and nothing crashes (this suite
 * also runs under ASan and UBSan): NULL pointers, bad counts and options,
 * NaN/Inf points and matrices, zero and rank-deficient matrices, coincident
 * cameras, points behind cameras, parallel rays, points at the epipoles,
 * and batches with bad points among good ones.
 */
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <set>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "camera.h"
#include "optri/geometry.h"
#include "optri/optri.h"
#include "optri_calls.h"
#include "scenes.h"

// Last: check.h defines macros that clash with the C++ library.
#include "check_util.h"

using namespace optri_test;

namespace
{

const double kNaN = std::numeric_limits<double>::quiet_NaN();
const double kInf = std::numeric_limits<double>::infinity();

const Eigen::Vector3d kUp(0.0, -1.0, 0.0);

// Three ordinary cameras around the origin, and a fourth.
std::vector<Mat34> good_cameras(int n)
{
    Intrinsics in;
    const Eigen::Vector3d C[4] = {
        {0.0, 0.0, -5.0}, {3.0, 0.5, -4.0}, {-3.0, -0.5, -4.0}, {0.5, 3.0, -4.5}};
    std::vector<Mat34> P;
    for (int k = 0; k < n; ++k)
        P.push_back(look_at_camera(in, C[k], Eigen::Vector3d::Zero(), kUp));
    return P;
}

const Eigen::Vector3d kX(0.3, -0.2, 0.4);

bool is_nan_result(const optri_result_t &r, int n_views)
{
    bool all = std::isnan(r.X_world[0]) && std::isnan(r.X_world[1]) && std::isnan(r.X_world[2]) &&
               std::isnan(r.err_px2);
    for (int k = 0; k < n_views; ++k)
        all = all && std::isnan(r.x_corr_pix[k][0]) && std::isnan(r.x_corr_pix[k][1]);
    return all;
}

optri_result_t sentinel_result()
{
    optri_result_t r;
    std::memset(&r, 0, sizeof r);
    r.X_world[0] = r.X_world[1] = r.X_world[2] = 12345.0;
    r.err_px2 = 12345.0;
    // Not a code, yet inside the enum's range (C++ makes out-of-range
    // enum values undefined, and UBSan checks).
    r.status = static_cast<optri_status_t>(7);
    return r;
}

optri_rig_t rig_or_fail(const std::vector<Mat34> &P, optri_status_t expected = OPTRI_OK)
{
    optri_status_t st;
    optri_rig_t rig = make_rig(P, OPTRI_DEFAULT_F0, &st);
    ck_assert_msg(st == expected, "optri_rig_init: %s, expected %s", optri_status_str(st),
                  optri_status_str(expected));
    return rig;
}

// Calls the rig API with both methods and checks the status of each.
void expect_status(const optri_rig_t &rig, const Points2 &x, optri_status_t want_optimal,
                   optri_status_t want_linear, const char *what)
{
    optri_result_t a = triangulate(rig, options(OPTRI_METHOD_OPTIMAL), x);
    optri_result_t b = triangulate(rig, options(OPTRI_METHOD_LINEAR), x);
    ck_assert_msg(a.status == want_optimal, "%s, optimal: status %s, expected %s", what,
                  optri_status_str(a.status), optri_status_str(want_optimal));
    ck_assert_msg(b.status == want_linear, "%s, linear: status %s, expected %s", what,
                  optri_status_str(b.status), optri_status_str(want_linear));
}

} // namespace

START_TEST(rig_init_rejects_null_arguments)
{
    double P[3][3][4];
    to_array(good_cameras(3), P);
    optri_rig_t rig;
    ck_assert_int_eq(optri_rig_init(NULL, 3, P, 600.0), OPTRI_ERR_NULL);
    ck_assert_int_eq(optri_rig_init(&rig, 3, NULL, 600.0), OPTRI_ERR_NULL);
}
END_TEST

START_TEST(rig_init_rejects_view_counts_outside_two_to_max)
{
    double P[OPTRI_MAX_VIEWS + 1][3][4];
    std::vector<Mat34> cams = good_cameras(4);
    for (int k = 0; k <= OPTRI_MAX_VIEWS; ++k)
        to_array(cams[k % 4], P[k]);
    optri_rig_t rig;
    for (int n : {-1, 0, 1, OPTRI_MAX_VIEWS + 1})
        ck_assert_msg(optri_rig_init(&rig, n, P, 600.0) == OPTRI_ERR_SIZE, "n_views = %d", n);
}
END_TEST

START_TEST(rig_init_rejects_bad_f0)
{
    double P[2][3][4];
    to_array(good_cameras(2), P);
    optri_rig_t rig;
    for (double f0 : {0.0, -600.0, kNaN, kInf, -kInf})
        ck_assert_msg(optri_rig_init(&rig, 2, P, f0) == OPTRI_ERR_OPTION, "f0 = %g", f0);
}
END_TEST

START_TEST(rig_init_names_the_camera_with_nan_or_inf)
{
    for (double bad : {kNaN, kInf, -kInf})
        for (int k = 0; k < 3; ++k) {
            double P[3][3][4];
            to_array(good_cameras(3), P);
            P[k][1][2] = bad;
            optri_rig_t rig;
            ck_assert_int_eq(optri_rig_init(&rig, 3, P, 600.0), OPTRI_ERR_NONFINITE);
            ck_assert_msg(rig.bad_camera == k, "bad_camera %d, expected %d", rig.bad_camera, k);
        }
    optri_rig_t rig = rig_or_fail(good_cameras(3));
    ck_assert_int_eq(rig.bad_camera, -1);
    ck_assert_int_eq(rig.degenerate, 0);
}
END_TEST

START_TEST(rig_init_rejects_zero_and_rank_deficient_cameras)
{
    std::vector<Mat34> good = good_cameras(3);
    Mat34 zero = Mat34::Zero();
    Mat34 rank2 = good[1];
    rank2.row(2) = 2.0 * rank2.row(0) - 0.5 * rank2.row(1);
    Mat34 rank1 = good[1];
    rank1.row(1) = 3.0 * rank1.row(0);
    rank1.row(2) = -rank1.row(0);
    // [0 | p4]: non-zero, but of rank 1.
    Mat34 no_M = Mat34::Zero();
    no_M.col(3) = Eigen::Vector3d(1.0, 2.0, 3.0);
    const Mat34 *bad[] = {&zero, &rank2, &rank1, &no_M};
    const char *names[] = {"zero", "rank 2", "rank 1", "[0 | p4]"};
    for (int b = 0; b < 4; ++b)
        for (int k = 0; k < 3; ++k) {
            std::vector<Mat34> P = good;
            P[k] = *bad[b];
            optri_status_t st;
            optri_rig_t rig = make_rig(P, OPTRI_DEFAULT_F0, &st);
            ck_assert_msg(st == OPTRI_ERR_CAMERA, "%s camera %d: %s", names[b], k,
                          optri_status_str(st));
            ck_assert_msg(rig.bad_camera == k, "%s camera %d: bad_camera %d", names[b], k,
                          rig.bad_camera);
        }
}
END_TEST

START_TEST(identical_cameras_make_a_degenerate_rig_and_degenerate_results)
{
    std::vector<Mat34> good = good_cameras(3);
    // Same matrix twice; and the same centre with another orientation.
    Mat34 turned =
        look_at_camera(Intrinsics(), camera_centre(good[0]), Eigen::Vector3d(0.5, 0.2, 0.0), kUp);
    for (int variant = 0; variant < 2; ++variant) {
        const Mat34 &twin = variant == 0 ? good[0] : turned;
        for (int n : {2, 3}) {
            std::vector<Mat34> P = {good[0], twin};
            if (n == 3)
                P.push_back(good[2]);
            optri_rig_t rig = rig_or_fail(P, OPTRI_DEGENERATE);
            ck_assert_msg(rig.degenerate != 0, "rig.degenerate not set");
            ck_assert_int_eq(rig.bad_camera, -1);
            const char *what = variant == 0 ? "identical cameras" : "coincident centres";
            Points2 x = project_all(P, kX);
            optri_result_t a = triangulate(rig, options(OPTRI_METHOD_OPTIMAL), x);
            ck_assert_msg(a.status == OPTRI_DEGENERATE, "%d views, %s, optimal: status %s", n, what,
                          optri_status_str(a.status));
            // Linear: with two views nothing fixes the point; with a third,
            // distinct centre the point is fixed, so OK is allowed -- if
            // the point is right.
            optri_result_t b = triangulate(rig, options(OPTRI_METHOD_LINEAR), x);
            if (n == 2 || b.status != OPTRI_OK)
                ck_assert_msg(b.status == OPTRI_DEGENERATE, "%d views, %s, linear: status %s", n,
                              what, optri_status_str(b.status));
            else
                ck_assert_msg((result_point(b) - kX).norm() < 1e-9,
                              "%d views, %s, linear ok but X off by %g", n, what,
                              (result_point(b) - kX).norm());
        }
    }
}
END_TEST

START_TEST(triangulate_rejects_null_arguments_and_fills_nan)
{
    optri_rig_t rig = rig_or_fail(good_cameras(3));
    double x[3][2];
    to_array(project_all(good_cameras(3), kX), x);
    optri_options_t opt = optri_options_default();

    optri_result_t r = sentinel_result();
    ck_assert_int_eq(optri_rig_triangulate(NULL, &opt, x, &r), OPTRI_ERR_NULL);
    ck_assert_int_eq(r.status, OPTRI_ERR_NULL);
    ck_assert_msg(std::isnan(r.X_world[0]) && std::isnan(r.err_px2), "result not NaN");

    r = sentinel_result();
    ck_assert_int_eq(optri_rig_triangulate(&rig, &opt, NULL, &r), OPTRI_ERR_NULL);
    ck_assert_int_eq(r.status, OPTRI_ERR_NULL);
    ck_assert_msg(is_nan_result(r, 3), "result not NaN");

    ck_assert_int_eq(optri_rig_triangulate(&rig, &opt, x, NULL), OPTRI_ERR_NULL);

    // NULL options mean the defaults.
    r = sentinel_result();
    ck_assert_int_eq(optri_rig_triangulate(&rig, NULL, x, &r), OPTRI_OK);
    ck_assert_msg((result_point(r) - kX).norm() < 1e-9, "NULL options: X off by %g",
                  (result_point(r) - kX).norm());
}
END_TEST

START_TEST(triangulate_rejects_nan_and_inf_points)
{
    std::vector<Mat34> P = good_cameras(3);
    for (int n : {2, 3}) {
        std::vector<Mat34> Pn(P.begin(), P.begin() + n);
        optri_rig_t rig = rig_or_fail(Pn);
        for (double bad : {kNaN, kInf, -kInf})
            for (int k = 0; k < n; ++k)
                for (int c = 0; c < 2; ++c)
                    for (optri_method_t m : {OPTRI_METHOD_OPTIMAL, OPTRI_METHOD_LINEAR}) {
                        double x[3][2];
                        to_array(project_all(Pn, kX), x);
                        x[k][c] = bad;
                        optri_options_t opt = options(m);
                        optri_result_t r = sentinel_result();
                        optri_status_t st = optri_rig_triangulate(&rig, &opt, x, &r);
                        ck_assert_msg(st == OPTRI_ERR_NONFINITE && r.status == st,
                                      "%d views, x[%d][%d] = %g, method %d: %s", n, k, c, bad, m,
                                      optri_status_str(st));
                        ck_assert_msg(is_nan_result(r, n), "result not NaN");
                    }
    }
}
END_TEST

START_TEST(triangulate_rejects_out_of_range_options)
{
    optri_rig_t rig = rig_or_fail(good_cameras(3));
    double x[3][2];
    to_array(project_all(good_cameras(3), kX), x);
    std::vector<optri_options_t> bad;
    optri_options_t o = optri_options_default();
    o.max_iterations = 0;
    bad.push_back(o);
    o = optri_options_default();
    o.max_iterations = -3;
    bad.push_back(o);
    o = optri_options_default();
    o.tol = -1e-12;
    bad.push_back(o);
    o = optri_options_default();
    o.tol = kNaN;
    bad.push_back(o);
    o = optri_options_default();
    o.method = static_cast<optri_method_t>(7);
    bad.push_back(o);
    o = optri_options_default();
    o.solver = static_cast<optri_solver_t>(-1);
    bad.push_back(o);
    for (size_t i = 0; i < bad.size(); ++i) {
        optri_result_t r = sentinel_result();
        optri_status_t st = optri_rig_triangulate(&rig, &bad[i], x, &r);
        ck_assert_msg(st == OPTRI_ERR_OPTION && r.status == st, "bad option set %zu: %s", i,
                      optri_status_str(st));
        ck_assert_msg(is_nan_result(r, 3), "bad option set %zu: result not NaN", i);
    }
    // The defaults are what optri.h says they are.
    o = optri_options_default();
    ck_assert_int_eq(o.method, OPTRI_METHOD_OPTIMAL);
    ck_assert_int_eq(o.solver, OPTRI_SOLVER_FAST);
    ck_assert_int_eq(o.max_iterations, 50);
    ck_assert(o.tol == 1e-12);
    ck_assert_int_eq(o.n_threads, 1);
}
END_TEST

START_TEST(point_in_front_of_some_cameras_and_behind_others_reports_behind_camera)
{
    Intrinsics in;
    // Camera 1 sits beside the point and looks away from it.
    std::vector<Mat34> P = {
        look_at_camera(in, Eigen::Vector3d(0.0, 0.0, -5.0), Eigen::Vector3d::Zero(), kUp),
        look_at_camera(in, Eigen::Vector3d(4.0, 0.0, 0.0), Eigen::Vector3d(10.0, 0.0, 0.0), kUp),
        look_at_camera(in, Eigen::Vector3d(-4.0, 0.0, -4.0), Eigen::Vector3d::Zero(), kUp)};
    const Eigen::Vector3d X(0.0, 0.5, 0.3);
    ck_assert(depth(P[0], X) > 0.0 && depth(P[1], X) < 0.0 && depth(P[2], X) > 0.0);
    for (int n : {2, 3}) {
        std::vector<Mat34> Pn(P.begin(), P.begin() + n);
        optri_rig_t rig = rig_or_fail(Pn);
        Points2 x = project_all(Pn, X);
        x[0] += Eigen::Vector2d(0.3, -0.2); // a little noise
        for (optri_method_t m : {OPTRI_METHOD_OPTIMAL, OPTRI_METHOD_LINEAR}) {
            optri_result_t r = triangulate(rig, options(m), x);
            ck_assert_msg(r.status == OPTRI_BEHIND_CAMERA, "%d views, method %d: status %s", n, m,
                          optri_status_str(r.status));
            // The outputs are still filled in.
            ck_assert_msg((result_point(r) - X).norm() < 0.05, "%d views, method %d: X off by %g",
                          n, m, (result_point(r) - X).norm());
        }
    }
}
END_TEST

START_TEST(point_behind_every_camera_is_consistent_and_ok)
{
    // lib/doc/math.md, "Cheirality": negative depth in every view is consistent (mirrored frames,
    // or noise pushing a far point through infinity).
    std::vector<Mat34> P = good_cameras(3);
    const Eigen::Vector3d X(0.2, 0.1, -12.0);
    for (const Mat34 &Pk : P)
        ck_assert(depth(Pk, X) < 0.0);
    for (int n : {2, 3}) {
        std::vector<Mat34> Pn(P.begin(), P.begin() + n);
        optri_rig_t rig = rig_or_fail(Pn);
        Points2 x = project_all(Pn, X);
        for (optri_method_t m : {OPTRI_METHOD_OPTIMAL, OPTRI_METHOD_LINEAR}) {
            optri_result_t r = triangulate(rig, options(m), x);
            ck_assert_msg(r.status == OPTRI_OK, "%d views, method %d: status %s", n, m,
                          optri_status_str(r.status));
            ck_assert_msg((result_point(r) - X).norm() < 1e-6, "%d views, method %d: X off by %g",
                          n, m, (result_point(r) - X).norm());
        }
    }
}
END_TEST

START_TEST(parallel_rays_report_degenerate)
{
    // The images of a point at infinity: every ray has the same direction.
    std::vector<Mat34> P = good_cameras(3);
    const Eigen::Vector4d Xinf(0.1, -0.05, 1.0, 0.0);
    for (int n : {2, 3}) {
        std::vector<Mat34> Pn(P.begin(), P.begin() + n);
        optri_rig_t rig = rig_or_fail(Pn);
        Points2 x;
        for (const Mat34 &Pk : Pn)
            x.push_back(project_h(Pk, Xinf));
        char what[32];
        snprintf(what, sizeof what, "%d views, parallel rays", n);
        expect_status(rig, x, OPTRI_DEGENERATE, OPTRI_DEGENERATE, what);
    }
}
END_TEST

START_TEST(both_points_at_their_epipoles_report_degenerate)
{
    // Both rays are the baseline itself: nothing fixes the point on it.
    std::vector<Mat34> P = good_cameras(2);
    Points2 x = {project(P[0], camera_centre(P[1])), project(P[1], camera_centre(P[0]))};
    optri_rig_t rig = rig_or_fail(P);
    expect_status(rig, x, OPTRI_DEGENERATE, OPTRI_DEGENERATE, "2 views at the epipoles");
}
END_TEST

START_TEST(one_shot_triangulate_returns_rig_errors_in_the_result)
{
    std::vector<Mat34> cams = good_cameras(3);
    double P[3][3][4], x[3][2];
    to_array(cams, P);
    to_array(project_all(cams, kX), x);

    optri_result_t r = sentinel_result();
    ck_assert_int_eq(optri_triangulate(1, P, x, NULL, &r), OPTRI_ERR_SIZE);
    ck_assert_int_eq(r.status, OPTRI_ERR_SIZE);
    ck_assert_msg(std::isnan(r.X_world[0]), "X not NaN");

    ck_assert_int_eq(optri_triangulate(3, NULL, x, NULL, &r), OPTRI_ERR_NULL);
    ck_assert_int_eq(optri_triangulate(3, P, x, NULL, NULL), OPTRI_ERR_NULL);

    P[1][0][0] = kNaN;
    ck_assert_int_eq(optri_triangulate(3, P, x, NULL, &r), OPTRI_ERR_NONFINITE);
    ck_assert_int_eq(r.status, OPTRI_ERR_NONFINITE);

    to_array(cams, P);
    to_array(cams[0], P[1]); // identical cameras
    ck_assert_int_eq(optri_triangulate(3, P, x, NULL, &r), OPTRI_DEGENERATE);
    ck_assert_int_eq(r.status, OPTRI_DEGENERATE);

    // And a good call gives what the rig gives.
    to_array(cams, P);
    ck_assert_int_eq(optri_triangulate(3, P, x, NULL, &r), OPTRI_OK);
    optri_rig_t rig = rig_or_fail(cams);
    optri_result_t q = triangulate(rig, optri_options_default(), project_all(cams, kX));
    ck_assert_msg((result_point(r) - result_point(q)).norm() < 1e-12,
                  "one-shot and rig results differ");
}
END_TEST

/* Issue 11, point 4.  A rig optri_rig_init() or optri_rig_init_fundamental()
 * refused used to answer: optri_rig_triangulate() said `degenerate` with a
 * finite X (E 592120 px^2 for a rank-2 camera) and the batch said OK.  Now
 * every call on it returns the refusal and NaN. */
START_TEST(every_call_on_a_refused_rig_returns_its_error_and_nan)
{
    const std::vector<Mat34> good = good_cameras(3);
    double P[3][3][4];
    struct Refused {
        const char *what;
        optri_status_t st;
        optri_rig_t rig;
    };
    std::vector<Refused> refused;
    Mat34 rank2 = good[1];
    rank2.row(2) = 2.0 * rank2.row(0) - 0.5 * rank2.row(1);
    {
        std::vector<Mat34> cams = good;
        cams[1] = rank2;
        to_array(cams, P);
        Refused r{"rank-2 camera", OPTRI_ERR_CAMERA, {}};
        ck_assert_int_eq(optri_rig_init(&r.rig, 3, P, 600.0), r.st);
        refused.push_back(r);
    }
    {
        to_array(good, P);
        P[2][1][3] = kNaN;
        Refused r{"NaN in a camera", OPTRI_ERR_NONFINITE, {}};
        ck_assert_int_eq(optri_rig_init(&r.rig, 3, P, 600.0), r.st);
        refused.push_back(r);
    }
    {
        to_array(good, P);
        Refused r{"f0 out of range", OPTRI_ERR_OPTION, {}};
        ck_assert_int_eq(optri_rig_init(&r.rig, 3, P, -1.0), r.st);
        refused.push_back(r);
    }
    {
        to_array(good, P);
        Refused r{"one view", OPTRI_ERR_SIZE, {}};
        ck_assert_int_eq(optri_rig_init(&r.rig, 1, P, 600.0), r.st);
        refused.push_back(r);
    }
    {
        const double F[3][3] = {{1e-6, 2e-6, 1e-3}, {2e-6, 4e-6, 2e-3}, {1e-3, 2e-3, 1.0}};
        Refused r{"rank-1 F", OPTRI_ERR_CAMERA, {}};
        ck_assert_int_eq(optri_rig_init_fundamental(&r.rig, F, 600.0), r.st);
        refused.push_back(r);
    }
    {
        const double F[3][3] = {{0.0, -1e-6, 1e-3}, {1e-6, kInf, -2e-3}, {-1e-3, 2e-3, 0.0}};
        Refused r{"F with Inf", OPTRI_ERR_NONFINITE, {}};
        ck_assert_int_eq(optri_rig_init_fundamental(&r.rig, F, 600.0), r.st);
        refused.push_back(r);
    }
    // A good result, for the covariance call.
    optri_rig_t good_rig = rig_or_fail(good);
    const Points2 xs = project_all(good, kX);
    const optri_result_t ok = triangulate(good_rig, optri_options_default(), xs);
    ck_assert_int_eq(ok.status, OPTRI_OK);
    double x[OPTRI_MAX_VIEWS][2];
    for (int k = 0; k < OPTRI_MAX_VIEWS; ++k)
        x[k][0] = xs[k % 3](0), x[k][1] = xs[k % 3](1);

    for (const Refused &c : refused) {
        const optri_rig_t &rig = c.rig;
        ck_assert_msg(rig.failed == c.st, "%s: rig.failed %d", c.what, rig.failed);
        for (optri_method_t m : {OPTRI_METHOD_OPTIMAL, OPTRI_METHOD_LINEAR}) {
            const optri_options_t opt = options(m);
            ck_assert_msg(optri_rig_supports(&rig, m) == c.st, "%s: supports %s", c.what,
                          optri_status_str(optri_rig_supports(&rig, m)));
            optri_result_t r = sentinel_result();
            ck_assert_msg(optri_rig_triangulate(&rig, &opt, x, &r) == c.st, "%s: single", c.what);
            ck_assert_msg(r.status == c.st && is_nan_result(r, OPTRI_MAX_VIEWS),
                          "%s: single result not NaN (status %s, E %g)", c.what,
                          optri_status_str(r.status), r.err_px2);
            // The classic batch, three points.
            double xb[3 * OPTRI_MAX_VIEWS][2];
            for (int i = 0; i < 3 * OPTRI_MAX_VIEWS; ++i)
                xb[i][0] = x[i % OPTRI_MAX_VIEWS][0], xb[i][1] = x[i % OPTRI_MAX_VIEWS][1];
            optri_result_t rb[3] = {sentinel_result(), sentinel_result(), sentinel_result()};
            ck_assert_msg(optri_rig_triangulate_batch(&rig, &opt, 3, xb, rb) == c.st, "%s: batch",
                          c.what);
            for (const optri_result_t &q : rb)
                ck_assert_msg(q.status == c.st && is_nan_result(q, OPTRI_MAX_VIEWS),
                              "%s: batch result not NaN", c.what);
            // The lean batch, every output asked for.
            double X[3][3], E[3], Xh[3][4], xc[3 * OPTRI_MAX_VIEWS][2], V[3][3][3], sg[3];
            optri_status_t sts[3];
            int its[3];
            uint32_t views[3];
            for (int i = 0; i < 3; ++i) {
                E[i] = sg[i] = X[i][0] = Xh[i][3] = V[i][1][1] = 12345.0;
                its[i] = 7, views[i] = 7u, sts[i] = OPTRI_OK;
            }
            for (int i = 0; i < 3 * OPTRI_MAX_VIEWS; ++i)
                xc[i][0] = xc[i][1] = 12345.0;
            const optri_points_out_t out = {X, E, sts, its, Xh, xc, views, V, sg};
            ck_assert_msg(optri_rig_triangulate_points(&rig, &opt, 3, xb, NULL, &out) == c.st,
                          "%s: lean batch", c.what);
            const int nv = rig.n_views;
            for (int i = 0; i < 3; ++i) {
                ck_assert_msg(sts[i] == c.st && std::isnan(X[i][0]) && std::isnan(E[i]) &&
                                  std::isnan(Xh[i][3]) && std::isnan(V[i][1][1]) &&
                                  std::isnan(sg[i]) && its[i] == 0 && views[i] == 0u,
                              "%s: lean output %d not NaN", c.what, i);
                for (int k = 0; k < nv; ++k)
                    ck_assert_msg(std::isnan(xc[i * nv + k][0]) && std::isnan(xc[i * nv + k][1]),
                                  "%s: lean corrected point %d/%d not NaN", c.what, i, k);
            }
        }
        double V[3][3], sigma = 0.0;
        ck_assert_msg(optri_rig_covariance(&rig, &ok, 0.0, V, &sigma) == c.st, "%s: covariance",
                      c.what);
        ck_assert_msg(std::isnan(V[0][0]) && std::isnan(sigma), "%s: covariance not NaN", c.what);
    }
}
END_TEST

/* Issue 11, point 5.  A projective matrix's scale carries no meaning; P *
 * 1e155 overflowed the rank test's squares (the centres then "coincided")
 * and P * 1e-200 underflowed them.  The reference is the unscaled rig's
 * answer, for every mix of scaled cameras, both methods and 2 to 4 views. */
START_TEST(cameras_scaled_by_1e155_or_1e_minus_200_are_the_same_cameras)
{
    const Eigen::Vector3d Xn(0.31, -0.18, 0.42); // the data are noisy: E > 0
    for (int n = 2; n <= 4 && n <= OPTRI_MAX_VIEWS; ++n) {
        const std::vector<Mat34> cams = good_cameras(n);
        Points2 x = project_all(cams, Xn);
        for (int k = 0; k < n; ++k)
            x[k] += Eigen::Vector2d(0.7 * (k + 1), -0.4 * k);
        const optri_rig_t ref_rig = rig_or_fail(cams);
        const double scales[3][4] = {{1e155, 1e155, 1e155, 1e155},
                                     {1e-200, 1e-200, 1e-200, 1e-200},
                                     {1e155, 1e-200, 1.0, 1e155}};
        for (const double *sc : scales)
            for (optri_method_t m : {OPTRI_METHOD_OPTIMAL, OPTRI_METHOD_LINEAR}) {
                // The DLT's rows weigh each view by its matrix's scale (as
                // cv::triangulatePoints does): only a common scale leaves
                // the linear answer alone.
                if (m == OPTRI_METHOD_LINEAR && sc[0] != sc[1])
                    continue;
                std::vector<Mat34> P = cams;
                for (int k = 0; k < n; ++k)
                    P[k] *= sc[k];
                optri_status_t st;
                const optri_rig_t rig = make_rig(P, OPTRI_DEFAULT_F0, &st);
                ck_assert_msg(st == OPTRI_OK, "%d views, P0 * %g: rig %s", n, sc[0],
                              optri_status_str(st));
                const optri_result_t a = triangulate(ref_rig, options(m), x);
                const optri_result_t b = triangulate(rig, options(m), x);
                ck_assert_msg(a.status == OPTRI_OK && b.status == a.status,
                              "%d views, P0 * %g: status %s, unscaled %s", n, sc[0],
                              optri_status_str(b.status), optri_status_str(a.status));
                const double dX = (result_point(a) - result_point(b)).norm();
                ck_assert_msg(dX <= 1e-12 * (1.0 + result_point(a).norm()),
                              "%d views, P0 * %g, method %d: X off by %g", n, sc[0], m, dX);
                ck_assert_msg(std::fabs(a.err_px2 - b.err_px2) <= 1e-12 * a.err_px2,
                              "%d views, P0 * %g, method %d: E %.17g, unscaled %.17g", n, sc[0], m,
                              b.err_px2, a.err_px2);
                for (int k = 0; k < n; ++k)
                    ck_assert_msg((corrected_point(a, k) - corrected_point(b, k)).norm() <= 1e-9,
                                  "%d views, P0 * %g: corrected point %d moved", n, sc[0], k);
            }
    }
    // A fundamental matrix's scale carries no meaning either.  F * 1e155 is
    // itself rounded (1e155 is no power of two), and the optimum moves with
    // F's rounding: measured 1.1e-12 relative in E, held to 1e-10.
    const Eigen::Matrix3d Fe = fundamental_matrix(good_cameras(2)[0], good_cameras(2)[1]);
    const Points2 x = {project_all(good_cameras(2), Xn)[0] + Eigen::Vector2d(0.5, -0.3),
                       project_all(good_cameras(2), Xn)[1] + Eigen::Vector2d(-0.2, 0.6)};
    optri_result_t ref{};
    for (double scale : {1.0, 1e155, 1e-200}) {
        double F[3][3];
        for (int r = 0; r < 3; ++r)
            for (int c = 0; c < 3; ++c)
                F[r][c] = Fe(r, c) * scale;
        optri_rig_t rig;
        ck_assert_msg(optri_rig_init_fundamental(&rig, F, 600.0) == OPTRI_OK, "F * %g refused",
                      scale);
        const optri_result_t r = triangulate(rig, optri_options_default(), x);
        if (scale == 1.0) {
            ref = r;
            continue;
        }
        ck_assert_msg(r.status == ref.status &&
                          std::fabs(r.err_px2 - ref.err_px2) <= 1e-10 * ref.err_px2,
                      "F * %g: E %.17g (%s), unscaled %.17g", scale, r.err_px2,
                      optri_status_str(r.status), ref.err_px2);
        for (int k = 0; k < 2; ++k)
            ck_assert_msg((corrected_point(r, k) - corrected_point(ref, k)).norm() <= 1e-9,
                          "F * %g: corrected point %d moved", scale, k);
    }
}
END_TEST

START_TEST(geometry_functions_reject_null_nonfinite_and_degenerate_cameras)
{
    std::vector<Mat34> cams = good_cameras(3);
    double P0[3][4], P1[3][4], P2[3][4], F[3][3], T[3][3][3];
    to_array(cams[0], P0);
    to_array(cams[1], P1);
    to_array(cams[2], P2);
    ck_assert_int_eq(optri_fundamental(NULL, P1, F), OPTRI_ERR_NULL);
    ck_assert_int_eq(optri_fundamental(P0, NULL, F), OPTRI_ERR_NULL);
    ck_assert_int_eq(optri_fundamental(P0, P1, NULL), OPTRI_ERR_NULL);
    ck_assert_int_eq(optri_trifocal(NULL, P1, P2, T), OPTRI_ERR_NULL);
    ck_assert_int_eq(optri_trifocal(P0, P1, NULL, T), OPTRI_ERR_NULL);
    ck_assert_int_eq(optri_trifocal(P0, P1, P2, NULL), OPTRI_ERR_NULL);

    double Pn[3][4];
    to_array(cams[1], Pn);
    Pn[2][3] = kNaN;
    ck_assert_int_eq(optri_fundamental(P0, Pn, F), OPTRI_ERR_NONFINITE);
    ck_assert_int_eq(optri_trifocal(P0, P1, Pn, T), OPTRI_ERR_NONFINITE);
    Pn[2][3] = kInf;
    ck_assert_int_eq(optri_fundamental(Pn, P1, F), OPTRI_ERR_NONFINITE);

    // Coincident centres: F = 0 exactly.
    ck_assert_int_eq(optri_fundamental(P0, P0, F), OPTRI_DEGENERATE);
    for (int i = 0; i < 9; ++i)
        ck_assert_msg(F[i / 3][i % 3] == 0.0, "F(P, P) not zero");
    // Three identical cameras: every determinant of eq. 43 repeats a row.
    ck_assert_int_eq(optri_trifocal(P0, P0, P0, T), OPTRI_DEGENERATE);
    for (int i = 0; i < 27; ++i)
        ck_assert_msg(T[i / 9][(i / 3) % 3][i % 3] == 0.0, "T(P, P, P) not zero");
    // A zero camera.
    double Z[3][4] = {{0}};
    ck_assert_int_eq(optri_fundamental(P0, Z, F), OPTRI_DEGENERATE);
    ck_assert_int_eq(optri_trifocal(P0, P1, Z, T), OPTRI_DEGENERATE);
}
END_TEST

START_TEST(extreme_but_finite_inputs_give_a_status_and_no_crash)
{
    // Nothing is documented for absurd magnitudes; what is required is a
    // defined status, and that an OK carries finite numbers.
    std::vector<Mat34> cams = good_cameras(3);
    const std::set<int> defined = {OPTRI_OK,
                                   OPTRI_ERR_NULL,
                                   OPTRI_ERR_SIZE,
                                   OPTRI_ERR_NONFINITE,
                                   OPTRI_ERR_CAMERA,
                                   OPTRI_ERR_OPTION,
                                   OPTRI_ERR_UNSUPPORTED,
                                   OPTRI_NOT_CONVERGED,
                                   OPTRI_BEHIND_CAMERA,
                                   OPTRI_DEGENERATE};
    for (double scale : {1e-300, 1e-150, 1e150, 1e300})
        for (int what = 0; what < 2; ++what)
            for (optri_method_t m : {OPTRI_METHOD_OPTIMAL, OPTRI_METHOD_LINEAR}) {
                std::vector<Mat34> P = cams;
                if (what == 0)
                    for (Mat34 &Pk : P)
                        Pk *= scale;
                double Pa[3][3][4], x[3][2];
                to_array(P, Pa);
                to_array(project_all(cams, kX), x);
                if (what == 1)
                    for (int k = 0; k < 3; ++k) {
                        x[k][0] *= scale;
                        x[k][1] *= scale;
                    }
                optri_options_t opt = options(m);
                optri_result_t r;
                optri_status_t st = optri_triangulate(3, Pa, x, &opt, &r);
                ck_assert_msg(defined.count(st) == 1 && r.status == st,
                              "scale %g (%s), method %d: undefined status %d", scale,
                              what == 0 ? "matrices" : "points", m, st);
                if (st == OPTRI_OK)
                    ck_assert_msg(std::isfinite(r.err_px2) && result_point(r).allFinite(),
                                  "scale %g (%s), method %d: ok but not finite", scale,
                                  what == 0 ? "matrices" : "points", m);
                // Scaling P changes nothing: it is defined up to scale.
                if (what == 0 && st == OPTRI_OK)
                    ck_assert_msg((result_point(r) - kX).norm() < 1e-6,
                                  "P scaled by %g, method %d: X off by %g", scale, m,
                                  (result_point(r) - kX).norm());
            }
}
END_TEST

int main(void)
{
    Suite *s = suite_create("bad_input");
    TCase *tc = make_tcase("bad_input");
    tcase_add_test(tc, rig_init_rejects_null_arguments);
    tcase_add_test(tc, rig_init_rejects_view_counts_outside_two_to_max);
    tcase_add_test(tc, rig_init_rejects_bad_f0);
    tcase_add_test(tc, rig_init_names_the_camera_with_nan_or_inf);
    tcase_add_test(tc, rig_init_rejects_zero_and_rank_deficient_cameras);
    tcase_add_test(tc, identical_cameras_make_a_degenerate_rig_and_degenerate_results);
    tcase_add_test(tc, triangulate_rejects_null_arguments_and_fills_nan);
    tcase_add_test(tc, triangulate_rejects_nan_and_inf_points);
    tcase_add_test(tc, triangulate_rejects_out_of_range_options);
    tcase_add_test(tc, point_in_front_of_some_cameras_and_behind_others_reports_behind_camera);
    tcase_add_test(tc, point_behind_every_camera_is_consistent_and_ok);
    tcase_add_test(tc, parallel_rays_report_degenerate);
    tcase_add_test(tc, both_points_at_their_epipoles_report_degenerate);
    tcase_add_test(tc, one_shot_triangulate_returns_rig_errors_in_the_result);
    tcase_add_test(tc, every_call_on_a_refused_rig_returns_its_error_and_nan);
    tcase_add_test(tc, cameras_scaled_by_1e155_or_1e_minus_200_are_the_same_cameras);
    tcase_add_test(tc, geometry_functions_reject_null_nonfinite_and_degenerate_cameras);
    tcase_add_test(tc, extreme_but_finite_inputs_give_a_status_and_no_crash);
    suite_add_tcase(s, tc);
    return run_suite(s);
}
