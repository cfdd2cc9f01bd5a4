/*
 * edge_geometry_test.cpp -- legal inputs at the edges of the geometry get
 * the right answer and a true status (issue 11): matches on or next to
 * their epipoles, affine cameras alone and among perspective ones, and
 * points on the line of two camera centres that a third view fixes.
 *
 * The references are computed without optri: the input itself where it
 * already satisfies the epipolar constraint, the true point of noise-free
 * data, the epipolar-pencil search (tests/support/pencil_oracle.h) and the
 * multi-start Levenberg-Marquardt minimiser for noisy data, and depth
 * signs and centres from Eigen (tests/support/camera.h).
 */
#include <cmath>
#include <cstdio>
#include <vector>

#include <Eigen/Dense>

#include "camera.h"
#include "lm_oracle.h"
#include "optri/optri.h"
#include "optri_calls.h"
#include "pencil_oracle.h"
#include "random.h"
#include "scenes.h"

// Last: check.h defines macros that clash with the C++ library.
#include "check_util.h"

using namespace optri_test;

namespace
{

const double kF0 = OPTRI_DEFAULT_F0;

Eigen::Vector3d perpendicular_to(const Eigen::Vector3d &v)
{
    return v.unitOrthogonal();
}

/* Two perspective cameras: forward motion (camera 1 ahead of camera 0,
 * both looking down the line of centres), or a converging pair whose
 * baseline is 20..60 degrees off camera 0's image plane, so that its
 * epipoles are finite (1 .. 3 focal lengths from the image centre). */
std::vector<Mat34> pair_rig(Rng &rng, bool forward)
{
    Intrinsics in;
    in.focal = rng.uniform(500.0, 1200.0);
    const Eigen::Vector3d C0 = rng.in_cube(1.0), w = rng.unit_vector();
    const Eigen::Vector3d up = perpendicular_to(w);
    if (forward) {
        const Eigen::Vector3d C1 = C0 + rng.uniform(0.3, 2.0) * w;
        return {look_at_camera(in, C0, C0 + 10.0 * w, up),
                look_at_camera(in, C1, C1 + 10.0 * w, up)};
    }
    const Eigen::Vector3d target = C0 + 6.0 * w, side = up.cross(w);
    const double tilt = rng.uniform(20.0, 60.0) * M_PI / 180.0;
    const Eigen::Vector3d C1 =
        C0 + rng.uniform(1.0, 3.0) * (std::cos(tilt) * side + std::sin(tilt) * w);
    return {look_at_camera(in, C0, target, up), look_at_camera(in, C1, target, up)};
}

/* The image of camera j's centre in view k: the epipole. */
Eigen::Vector2d epipole(const std::vector<Mat34> &P, int k, int j)
{
    return project_h(P[k], camera_centre_h(P[j]));
}

/* Distance from X to the line through a and b. */
double distance_to_line(const Eigen::Vector3d &X, const Eigen::Vector3d &a,
                        const Eigen::Vector3d &b)
{
    const Eigen::Vector3d d = (b - a).normalized();
    return ((X - a) - (X - a).dot(d) * d).norm();
}

/* x0 is a random point of image 0; x1 is exactly on its epipole: the pair
 * satisfies x0^T F x1 = 0 whatever x0, so the optimal correction is the
 * input itself (E = 0), and the point is camera 0's centre, where the ray
 * of x0 meets the baseline. */
void check_match_on_epipole(const optri_rig_t &rig, const std::vector<Mat34> &P, int on,
                            const Points2 &x, const char *what)
{
    const optri_result_t r = triangulate(rig, optri_options_default(), x);
    for (int k = 0; k < 2; ++k) {
        const double d = (corrected_point(r, k) - x[k]).norm();
        ck_assert_msg(d <= 1e-9, "%s: corrected point %d moved %.3g px (status %s)", what, k, d,
                      optri_status_str(r.status));
    }
    ck_assert_msg(r.err_px2 <= 1e-18, "%s: E %.3g px^2, expected 0", what, r.err_px2);
    ck_assert_msg(r.status == OPTRI_OK, "%s: status %s", what, optri_status_str(r.status));
    if (!rig.projective) {
        // The point is the centre of the camera whose epipole the other
        // view's match is on.
        const Eigen::Vector3d C = camera_centre(P[1 - on]);
        const double e = (result_point(r) - C).norm();
        ck_assert_msg(e <= 1e-9 * (1.0 + C.norm()), "%s: X %.3g from camera %d's centre", what, e,
                      1 - on);
    }
}

} // namespace

START_TEST(match_on_its_epipole_is_its_own_correction)
{
    Rng rng(1101);
    for (int i = 0; i < 200; ++i) {
        const bool forward = i % 2 == 0;
        const std::vector<Mat34> P = pair_rig(rng, forward);
        const int on = (i / 2) % 2; // which view's match is on its epipole
        Points2 x(2);
        x[on] = epipole(P, on, 1 - on);
        x[1 - on] = Eigen::Vector2d(rng.uniform(0.0, 1000.0), rng.uniform(0.0, 1000.0));
        char what[96];
        snprintf(what, sizeof what, "case %d (%s, view %d on its epipole)", i,
                 forward ? "forward motion" : "converging pair", on);
        optri_status_t st;
        const optri_rig_t rig = make_rig(P, kF0, &st);
        ck_assert_int_eq(st, OPTRI_OK);
        check_match_on_epipole(rig, P, on, x, what);
        // The same through a rig described by F alone (what correctMatches
        // uses), where the cameras are a canonical projective pair.
        double F[3][3];
        const Eigen::Matrix3d Fe = fundamental_matrix(P[0], P[1]);
        for (int r = 0; r < 3; ++r)
            for (int c = 0; c < 3; ++c)
                F[r][c] = Fe(r, c);
        optri_rig_t frig;
        ck_assert_int_eq(optri_rig_init_fundamental(&frig, F, kF0), OPTRI_OK);
        snprintf(what, sizeof what, "case %d (F alone, view %d on its epipole)", i, on);
        check_match_on_epipole(frig, P, on, x, what);
    }
}
END_TEST

START_TEST(match_next_to_its_epipole_is_corrected_optimally_at_any_distance)
{
    Rng rng(1102);
    int n = 0;
    for (double d = 1e-12; d <= 1.5e-3; d *= 10.0)
        for (int i = 0; i < 40; ++i, ++n) {
            const std::vector<Mat34> P = pair_rig(rng, i % 2 == 0);
            const double a = rng.uniform(0.0, 2.0 * M_PI);
            const Points2 x = {Eigen::Vector2d(rng.uniform(0.0, 1000.0), rng.uniform(0.0, 1000.0)),
                               epipole(P, 1, 0) + d * Eigen::Vector2d(std::cos(a), std::sin(a))};
            optri_status_t st;
            const optri_rig_t rig = make_rig(P, kF0, &st);
            const optri_result_t r = triangulate(rig, optri_options_default(), x);
            const PencilResult ref = pencil_oracle(P[0], P[1], x[0], x[1]);
            // Moving x1 onto the epipolar line of x0 costs at most d^2; the
            // optimum is the pencil's.  Both to ~15 ulps of the coordinates
            // (3e-12 px at 1000 px; epipoles can be 10^4 px out).
            const double ulp = 3e-15 * std::fmax(1000.0, x[1].cwiseAbs().maxCoeff());
            const double tol = 2.0 * std::sqrt(ref.E) * ulp + ulp * ulp;
            ck_assert_msg(r.err_px2 <= (d + ulp) * (d + ulp),
                          "d %.0e px, case %d: E %.3g px^2 above d^2 (status %s)", d, i, r.err_px2,
                          optri_status_str(r.status));
            ck_assert_msg(std::fabs(r.err_px2 - ref.E) <= tol + 1e-9 * ref.E,
                          "d %.0e px, case %d: E %.17g, pencil %.17g", d, i, r.err_px2, ref.E);
            ck_assert_msg(r.status == OPTRI_OK || r.status == OPTRI_BEHIND_CAMERA,
                          "d %.0e px, case %d: status %s", d, i, optri_status_str(r.status));
            // The other point stays put to second order in d: it moves by
            // about d^2 / |x0 - e0| (it used to jump by pixels within 1e-9 px
            // of the epipole).
            const double moved = (corrected_point(r, 0) - x[0]).norm();
            const double u = (x[0] - epipole(P, 0, 1)).norm();
            ck_assert_msg(moved <= 10.0 * d * d / u + ulp, "d %.0e px, case %d: x0 moved %.3g px",
                          d, i, moved);
        }
    ck_assert_int_eq(n, 10 * 40);
}
END_TEST

START_TEST(matches_on_both_epipoles_keep_their_positions_and_report_degenerate)
{
    Rng rng(1103);
    for (int i = 0; i < 100; ++i) {
        const std::vector<Mat34> P = pair_rig(rng, i % 2 == 0);
        const Points2 x = {epipole(P, 0, 1), epipole(P, 1, 0)};
        optri_status_t st;
        const optri_rig_t rig = make_rig(P, kF0, &st);
        for (optri_method_t m : {OPTRI_METHOD_OPTIMAL, OPTRI_METHOD_LINEAR}) {
            const optri_result_t r = triangulate(rig, options(m), x);
            // Both rays are the baseline: every point of it explains the data.
            ck_assert_msg(r.status == OPTRI_DEGENERATE, "case %d, method %d: status %s", i, m,
                          optri_status_str(r.status));
            if (m == OPTRI_METHOD_LINEAR)
                continue;
            for (int k = 0; k < 2; ++k)
                ck_assert_msg((corrected_point(r, k) - x[k]).norm() <= 1e-9,
                              "case %d: corrected point %d moved", i, k);
            ck_assert_msg(r.err_px2 <= 1e-18, "case %d: E %.3g", i, r.err_px2);
            const Eigen::Vector3d X = result_point(r);
            ck_assert_msg(X.allFinite() &&
                              distance_to_line(X, camera_centre(P[0]), camera_centre(P[1])) <= 1e-6,
                          "case %d: X (%g %g %g) is not on the baseline", i, X(0), X(1), X(2));
        }
    }
}
END_TEST

/* The forward-motion pair with a feature at the focus of
 * expansion: both points within the noise of their epipoles, where the
 * paper's iteration used to crawl for 50 steps (and cv::correctMatches'
 * polynomial loses the optimum). */
START_TEST(feature_at_the_focus_of_expansion_reaches_the_optimum)
{
    Rng rng(1104);
    double worst = 0.0;
    int max_iter = 0;
    for (int i = 0; i < 400; ++i) {
        const std::vector<Mat34> P = pair_rig(rng, true);
        const double sigma = rng.log_uniform(1e-3, 5.0);
        Points2 x = {epipole(P, 0, 1), epipole(P, 1, 0)};
        for (Eigen::Vector2d &p : x)
            p += sigma * Eigen::Vector2d(rng.normal(), rng.normal());
        optri_status_t st;
        const optri_rig_t rig = make_rig(P, kF0, &st);
        const optri_result_t r = triangulate(rig, optri_options_default(), x);
        const PencilResult ref = pencil_oracle(P[0], P[1], x[0], x[1]);
        const double tol = 2.0 * std::sqrt(ref.E) * 3e-12 + 9e-24 + 1e-9 * ref.E;
        ck_assert_msg(r.err_px2 <= ref.E + tol, "case %d (sigma %.3g): E %.12g > pencil %.12g", i,
                      sigma, r.err_px2, ref.E);
        ck_assert_msg(r.status != OPTRI_NOT_CONVERGED && r.status >= 0, "case %d: status %s", i,
                      optri_status_str(r.status));
        worst = std::fmax(worst, (r.err_px2 - ref.E) / ref.E);
        max_iter = std::max(max_iter, r.iterations);
    }
    printf("EDGE focus of expansion: 400 pairs, worst (E - E_pencil)/E_pencil %+.2e, iterations "
           "max %d\n",
           worst, max_iter);
}
END_TEST

namespace
{

/* n cameras around the origin; camera k is affine when affine[k]. */
std::vector<Mat34> rig_of(Rng &rng, const std::vector<bool> &affine)
{
    std::vector<Mat34> P;
    const Eigen::Vector3d base = rng.unit_vector();
    for (bool a : affine) {
        Eigen::Vector3d u;
        do
            u = rng.unit_vector();
        while (u.dot(base) < 0.5);
        Intrinsics in;
        in.focal = rng.uniform(500.0, 1200.0);
        const Eigen::Vector3d C = rng.uniform(4.0, 8.0) * u, up = perpendicular_to(u);
        P.push_back(a ? affine_look_at_camera(in, C, Eigen::Vector3d::Zero(), up)
                      : look_at_camera(in, C, Eigen::Vector3d::Zero(), up));
    }
    return P;
}

void check_exact_point(const std::vector<Mat34> &P, const char *what, int seed)
{
    Rng rng(seed);
    optri_status_t st;
    const optri_rig_t rig = make_rig(P, kF0, &st);
    ck_assert_msg(st == OPTRI_OK, "%s: rig %s", what, optri_status_str(st));
    for (int i = 0; i < 50; ++i) {
        const Eigen::Vector3d X = rng.in_cube(1.0);
        const Points2 x = project_all(P, X);
        for (optri_method_t m : {OPTRI_METHOD_OPTIMAL, OPTRI_METHOD_LINEAR}) {
            const optri_result_t r = triangulate(rig, options(m), x);
            ck_assert_msg(r.status == OPTRI_OK, "%s, point %d, method %d: status %s", what, i, m,
                          optri_status_str(r.status));
            ck_assert_msg((result_point(r) - X).norm() <= 1e-9, "%s, point %d: X off by %.3g", what,
                          i, (result_point(r) - X).norm());
            ck_assert_msg(r.err_px2 <= 1e-16, "%s, point %d: E %.3g", what, i, r.err_px2);
        }
    }
}

} // namespace

START_TEST(affine_cameras_give_the_exact_point_and_status_ok)
{
    Rng rng(1105);
    check_exact_point(rig_of(rng, {true, true}), "two affine views", 11);
    check_exact_point(rig_of(rng, {true, true, true}), "three affine views", 12);
}
END_TEST

START_TEST(mixed_affine_and_perspective_rigs_give_the_exact_point_and_status_ok)
{
    Rng rng(1106);
    check_exact_point(rig_of(rng, {true, false}), "affine + perspective", 13);
    check_exact_point(rig_of(rng, {false, true}), "perspective + affine", 14);
    check_exact_point(rig_of(rng, {true, false, false}), "affine + 2 perspective", 15);
    check_exact_point(rig_of(rng, {false, true, true}), "perspective + 2 affine", 16);
    check_exact_point(rig_of(rng, {false, true, false}), "perspective, affine, perspective", 17);
}
END_TEST

/* An affine camera casts no cheirality vote, but the perspective cameras
 * of the rig still do: a point in front of one and behind the other is
 * flagged, as Eigen's depth signs say. */
START_TEST(in_a_mixed_rig_a_point_behind_a_perspective_camera_is_still_flagged)
{
    Intrinsics in;
    const Eigen::Vector3d up(0.0, -1.0, 0.0), O = Eigen::Vector3d::Zero();
    // Cameras 0 and 2 face each other across the origin; camera 1 is affine.
    const std::vector<Mat34> P = {look_at_camera(in, Eigen::Vector3d(0.0, 0.0, -5.0), O, up),
                                  affine_look_at_camera(in, Eigen::Vector3d(4.0, 0.0, -3.0), O, up),
                                  look_at_camera(in, Eigen::Vector3d(0.5, 0.0, 5.0), O, up)};
    optri_status_t st;
    const optri_rig_t rig = make_rig(P, kF0, &st);
    ck_assert_int_eq(st, OPTRI_OK);
    for (const Eigen::Vector3d &X :
         {Eigen::Vector3d(0.2, 0.1, 0.3), Eigen::Vector3d(0.1, -0.2, 6.0),
          Eigen::Vector3d(-0.1, 0.2, -6.0)}) {
        const bool split = (depth(P[0], X) > 0.0) != (depth(P[2], X) > 0.0);
        const optri_result_t r = triangulate(rig, optri_options_default(), project_all(P, X));
        ck_assert_msg(r.status == (split ? OPTRI_BEHIND_CAMERA : OPTRI_OK),
                      "X (%g %g %g): status %s, depth signs %s", X(0), X(1), X(2),
                      optri_status_str(r.status), split ? "disagree" : "agree");
    }
}
END_TEST

/* A noise-free point on the line through the centres of views 0 and 1 --
 * it images on both epipoles -- seen from the side by view 2: the data
 * determine it, and optri returns it, exactly and with its true
 * cheirality (it used to say degenerate). */
START_TEST(point_on_a_baseline_that_a_third_view_fixes_is_ok_and_exact)
{
    Rng rng(1107);
    for (int i = 0; i < 100; ++i) {
        const std::vector<Mat34> two = pair_rig(rng, i % 2 == 0);
        const Eigen::Vector3d C0 = camera_centre(two[0]), C1 = camera_centre(two[1]);
        const Eigen::Vector3d w = (C1 - C0).normalized();
        const Eigen::Vector3d X = C1 + rng.uniform(2.0, 10.0) * w;
        Intrinsics in;
        const Eigen::Vector3d C2 = C0 + rng.uniform(0.0, 5.0) * w + 4.0 * perpendicular_to(w);
        std::vector<Mat34> P = two;
        P.push_back(look_at_camera(in, C2, X, w));
        optri_status_t st;
        const optri_rig_t rig = make_rig(P, kF0, &st);
        const Points2 x = project_all(P, X);
        // The point is in front of every camera, or behind some: which, Eigen
        // says; determined it is either way.
        int pos = 0;
        for (const Mat34 &Pk : P)
            pos += depth(Pk, X) > 0.0;
        const optri_status_t want = pos == 0 || pos == 3 ? OPTRI_OK : OPTRI_BEHIND_CAMERA;
        for (optri_method_t m : {OPTRI_METHOD_OPTIMAL, OPTRI_METHOD_LINEAR})
            for (optri_solver_t s : kSolvers) {
                const optri_result_t r = triangulate(rig, options(m, s), x);
                ck_assert_msg(r.status == want, "case %d, method %d, solver %s: status %s, not %s",
                              i, m, solver_name(s), optri_status_str(r.status),
                              optri_status_str(want));
                ck_assert_msg((result_point(r) - X).norm() <= 1e-8 * (1.0 + X.norm()),
                              "case %d: X off by %.3g", i, (result_point(r) - X).norm());
                ck_assert_msg(r.err_px2 <= 1e-16, "case %d: E %.3g", i, r.err_px2);
            }
        // With noise in the side view the point is still determined: never
        // degenerate, and the optimum (the oracle's E).
        Points2 xn = x;
        xn[2] += 0.5 * Eigen::Vector2d(rng.normal(), rng.normal());
        const OracleResult o = lm_oracle(P, xn);
        for (optri_solver_t s : kSolvers) {
            const optri_result_t r = triangulate(rig, options(OPTRI_METHOD_OPTIMAL, s), xn);
            ck_assert_msg(r.status != OPTRI_DEGENERATE && r.status >= 0, "case %d noisy: status %s",
                          i, optri_status_str(r.status));
            ck_assert_msg(not_above(r.err_px2, o.E, 1e-9, 1e-20), "case %d noisy: E %.12g > %.12g",
                          i, r.err_px2, o.E);
        }
    }
}
END_TEST

/* Views whose centres all lie on one line, and a point on that line: every
 * ray is that line, nothing fixes the point, and both methods say so. */
START_TEST(point_on_the_line_of_every_centre_is_degenerate)
{
    Rng rng(1108);
    for (int i = 0; i < 50; ++i) {
        const Eigen::Vector3d C0 = rng.in_cube(1.0), w = rng.unit_vector();
        std::vector<Mat34> P;
        Intrinsics in;
        for (int k = 0; k < 3; ++k) {
            const Eigen::Vector3d C = C0 + (0.7 * k) * w;
            P.push_back(
                look_at_camera(in, C, C + 10.0 * w + 0.3 * rng.in_cube(1.0), perpendicular_to(w)));
        }
        const Eigen::Vector3d X = C0 + rng.uniform(4.0, 12.0) * w;
        optri_status_t st;
        const optri_rig_t rig = make_rig(P, kF0, &st);
        for (optri_method_t m : {OPTRI_METHOD_OPTIMAL, OPTRI_METHOD_LINEAR}) {
            const optri_result_t r = triangulate(rig, options(m), project_all(P, X));
            ck_assert_msg(r.status == OPTRI_DEGENERATE, "case %d, method %d: status %s", i, m,
                          optri_status_str(r.status));
        }
    }
}
END_TEST

int main(void)
{
    Suite *s = suite_create("edge_geometry");
    TCase *tc = make_tcase("edge_geometry");
    tcase_add_test(tc, match_on_its_epipole_is_its_own_correction);
    tcase_add_test(tc, match_next_to_its_epipole_is_corrected_optimally_at_any_distance);
    tcase_add_test(tc, matches_on_both_epipoles_keep_their_positions_and_report_degenerate);
    tcase_add_test(tc, feature_at_the_focus_of_expansion_reaches_the_optimum);
    tcase_add_test(tc, affine_cameras_give_the_exact_point_and_status_ok);
    tcase_add_test(tc, mixed_affine_and_perspective_rigs_give_the_exact_point_and_status_ok);
    tcase_add_test(tc, in_a_mixed_rig_a_point_behind_a_perspective_camera_is_still_flagged);
    tcase_add_test(tc, point_on_a_baseline_that_a_third_view_fixes_is_ok_and_exact);
    tcase_add_test(tc, point_on_the_line_of_every_centre_is_degenerate);
    suite_add_tcase(s, tc);
    return run_suite(s);
}
