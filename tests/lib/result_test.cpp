/*
 * result_test.cpp -- lib/src/result.c: the outputs of a point, whatever the
 * scale and sign of the homogeneous vector it comes as: unit norm with
 * w >= 0, a point at infinity as (d, 0) with d in front of the cameras,
 * projections and error computed here with Eigen, and the status checks
 * every method shares (what the outputs show, added to what the method
 * reported: point_status.c).
 */
#include <algorithm>
#include <cmath>
#include <vector>

#include <Eigen/Dense>

#include "camera.h"
#include "optri/optri.h"
#include "optri_calls.h"
#include "random.h"
#include "result.h"
#include "scenes.h"

#include "check_util.h"

using namespace optri_test;

namespace
{

const Eigen::Vector3d kUp(0.0, -1.0, 0.0);

std::vector<Mat34> cameras()
{
    return {look_at_camera(Intrinsics(), {0.0, 0.0, -5.0}, Eigen::Vector3d::Zero(), kUp),
            look_at_camera(Intrinsics(), {3.0, 0.5, -4.0}, Eigen::Vector3d::Zero(), kUp)};
}

optri_rig_t rig_of(const std::vector<Mat34> &P)
{
    optri_status_t st;
    optri_rig_t rig = make_rig(P, OPTRI_DEFAULT_F0, &st);
    ck_assert_int_eq(st, OPTRI_OK);
    return rig;
}

// What a method reports of a point it would call st: OPTRI_OK (settled,
// its rays fix the point), OPTRI_NOT_CONVERGED (its iteration hit the
// cap), OPTRI_DEGENERATE (its rays are one line).
optri_point_facts_t facts_of(optri_status_t st, const optri_rig_t &rig, const optri_track_t &trk)
{
    optri_point_facts_t f = optri_point_facts_init(1, optri_track_centres(&rig, &trk));
    f.found = 1;
    f.rays_measured = 1;
    f.rays_cond = st == OPTRI_DEGENERATE ? 0.0 : 1.0;
    f.capped = st == OPTRI_NOT_CONVERGED;
    return f;
}

// The track of every view, the point finished into the per-point struct,
// as the batch does it.
optri_result_t finish(const optri_rig_t &rig, const Points2 &x, const Eigen::Vector4d &Xh,
                      optri_status_t st)
{
    double xa[OPTRI_MAX_VIEWS][2];
    to_array(x, xa);
    const double Xa[4] = {Xh(0), Xh(1), Xh(2), Xh(3)};
    optri_track_t trk;
    ck_assert_int_eq(optri_track_gather(&rig, xa, NULL, &trk), OPTRI_OK);
    optri_result_t r;
    optri_result_fill_nan(&r, OPTRI_OK, rig.n_views);
    optri_point_t pt;
    const optri_point_facts_t f = facts_of(st, rig, trk);
    optri_point_finish(&rig, &trk, Xa, NULL, &f, &pt, r.x_corr_pix);
    optri_result_from_point(&pt, &r);
    return r;
}

Eigen::Vector4d h_of(const optri_result_t &r)
{
    return Eigen::Vector4d(r.X_h[0], r.X_h[1], r.X_h[2], r.X_h[3]);
}

} // namespace

START_TEST(any_scale_and_sign_gives_the_same_unit_point_with_w_nonnegative)
{
    const std::vector<Mat34> P = cameras();
    const optri_rig_t rig = rig_of(P);
    const Eigen::Vector3d X(0.3, -0.2, 0.4);
    Points2 x = project_all(P, X);
    x[1] += Eigen::Vector2d(0.7, -0.4);
    const Eigen::Vector4d Xh(X.x(), X.y(), X.z(), 1.0);
    const optri_result_t ref = finish(rig, x, Xh, OPTRI_OK);
    for (double s : {1e-150, -1e-150, 1e-3, -1.0, 7.0, -2e150}) {
        const optri_result_t r = finish(rig, x, s * Xh, OPTRI_OK);
        ck_assert_msg(std::fabs(h_of(r).norm() - 1.0) < 1e-15 && r.X_h[3] > 0.0,
                      "scale %g: |X_h| = %.17g, w = %g", s, h_of(r).norm(), r.X_h[3]);
        ck_assert_msg((h_of(r) - h_of(ref)).norm() < 1e-15, "scale %g: another X_h", s);
        ck_assert_msg((result_point(r) - X).norm() < 1e-14, "scale %g: X_world off", s);
        ck_assert_int_eq(r.status, OPTRI_OK);
    }
    // err_px2 and the corrected points, recomputed with Eigen.
    ck_assert(close(ref.err_px2, reprojection_error(P, x, X), 1e-12));
    for (int k = 0; k < 2; ++k)
        ck_assert((corrected_point(ref, k) - project(P[k], X)).norm() < 1e-9);
    // Views past n_views stay NaN.
    ck_assert(std::isnan(ref.x_corr_pix[2][0]) &&
              std::isnan(ref.x_corr_pix[OPTRI_MAX_VIEWS - 1][1]));
}
END_TEST

START_TEST(a_point_at_infinity_is_w_zero_in_front_of_the_cameras_and_degenerate)
{
    const std::vector<Mat34> P = cameras();
    const optri_rig_t rig = rig_of(P);
    // The direction from the rig towards the scene, as an exact point at
    // infinity, as a point 1e13 baselines away, and as either sign of it.
    const Eigen::Vector3d d = Eigen::Vector3d(0.1, 0.05, 1.0).normalized();
    const Points2 x = {project_h(P[0], Eigen::Vector4d(d.x(), d.y(), d.z(), 0.0)),
                       project_h(P[1], Eigen::Vector4d(d.x(), d.y(), d.z(), 0.0))};
    for (const Eigen::Vector4d &Xh :
         {Eigen::Vector4d(d.x(), d.y(), d.z(), 0.0), Eigen::Vector4d(-d.x(), -d.y(), -d.z(), 0.0),
          Eigen::Vector4d(d.x(), d.y(), d.z(), 1e-13),
          Eigen::Vector4d(-d.x(), -d.y(), -d.z(), 1e-13)}) {
        const optri_result_t r = finish(rig, x, Xh, OPTRI_OK);
        ck_assert_msg(r.X_h[3] == 0.0, "w = %g", r.X_h[3]);
        ck_assert_msg((h_of(r).head<3>() - d).norm() < 1e-12, "direction (%g, %g, %g)", r.X_h[0],
                      r.X_h[1], r.X_h[2]);
        ck_assert(depth(P[0], 1e6 * d) > 0.0); // d is in front, as the test assumes
        ck_assert_int_eq(r.status, OPTRI_DEGENERATE);
        ck_assert(!std::isfinite(r.X_world[0]) || !std::isfinite(r.X_world[1]) ||
                  !std::isfinite(r.X_world[2]));
        ck_assert_msg(r.err_px2 < 1e-12, "the vanishing points are the data: err %g", r.err_px2);
    }
    // A far point that is not at infinity (1e6 baselines) keeps its w.
    const Eigen::Vector4d far(1e6 * d.x(), 1e6 * d.y(), 1e6 * d.z(), 1.0);
    const optri_result_t r = finish(rig, x, far, OPTRI_OK);
    ck_assert(r.X_h[3] > 0.0 && std::isfinite(r.X_world[2]));
}
END_TEST

START_TEST(status_checks_apply_to_ok_only_and_cheirality_sees_mixed_depths)
{
    const std::vector<Mat34> P = cameras();
    const optri_rig_t rig = rig_of(P);
    const Eigen::Vector3d X(0.3, -0.2, 0.4);
    const Points2 x = project_all(P, X);
    const Eigen::Vector4d Xh(X.x(), X.y(), X.z(), 1.0);
    ck_assert_int_eq(finish(rig, x, Xh, OPTRI_NOT_CONVERGED).status, OPTRI_NOT_CONVERGED);
    ck_assert_int_eq(finish(rig, x, Xh, OPTRI_DEGENERATE).status, OPTRI_DEGENERATE);
    // Behind every camera: consistent (a mirrored frame), so OK.
    const Eigen::Vector3d C0 = camera_centre(P[0]);
    const Eigen::Vector3d behind = C0 - 3.0 * (X - C0);
    ck_assert_int_eq(finish(rig, project_all(P, behind),
                            Eigen::Vector4d(behind.x(), behind.y(), behind.z(), 1.0), OPTRI_OK)
                         .status,
                     OPTRI_OK);
    // In front of camera 0, behind camera 1 (beside and behind it).
    const Eigen::Vector3d mixed(6.0, 1.0, -3.0);
    if (depth(P[0], mixed) > 0 && depth(P[1], mixed) < 0)
        ck_assert_int_eq(finish(rig, project_all(P, mixed),
                                Eigen::Vector4d(mixed.x(), mixed.y(), mixed.z(), 1.0), OPTRI_OK)
                             .status,
                         OPTRI_BEHIND_CAMERA);
    else
        ck_abort_msg("the mixed-depth point is not what the test needs");
}
END_TEST

START_TEST(fill_nan_clears_from_the_given_view_on)
{
    optri_result_t r;
    for (int k = 0; k < OPTRI_MAX_VIEWS; ++k)
        r.x_corr_pix[k][0] = r.x_corr_pix[k][1] = 1.0;
    r.iterations = 9;
    optri_result_fill_nan(&r, OPTRI_ERR_NONFINITE, 2);
    ck_assert(r.x_corr_pix[1][1] == 1.0 && std::isnan(r.x_corr_pix[2][0]));
    ck_assert(std::isnan(r.X_world[0]) && std::isnan(r.X_h[3]) && std::isnan(r.err_px2));
    ck_assert_int_eq(r.iterations, 0);
    ck_assert_int_eq(r.status, OPTRI_ERR_NONFINITE);
}
END_TEST

/* Issue 21, point 4: each point reports its triangulation angle, the
 * largest angle between two of its rays, here from Eigen's centres (the
 * SVD null vector of each P) and the angle of each pair of rays at the
 * returned X; the lean batch reports the same; at infinity it is 0. */
START_TEST(triangulation_angle_is_the_largest_angle_between_the_rays)
{
    const int N = OPTRI_MAX_VIEWS < 6 ? OPTRI_MAX_VIEWS : 6;
    Rng rng(2105);
    for (int trial = 0; trial < 50; ++trial) {
        const Family fam = trial % 2 ? Family::generic : Family::short_baseline;
        const Config c = random_config(rng, N, fam);
        optri_status_t st;
        const optri_rig_t rig = make_rig(c.P, OPTRI_DEFAULT_F0, &st);
        Points2 x = c.x;
        if (trial % 3 == 0)
            x[trial % N] = Eigen::Vector2d(NAN, NAN); // a partial track
        const optri_result_t r = triangulate(rig, optri_options_default(), x);
        ck_assert_int_eq(r.status, OPTRI_OK);
        const Eigen::Vector3d X = result_point(r);
        double want = 0.0;
        for (int i = 0; i < N; ++i)
            for (int j = i + 1; j < N; ++j) {
                if (!(r.views >> i & 1u) || !(r.views >> j & 1u))
                    continue;
                const Eigen::Vector3d a = X - camera_centre(c.P[i]), b = X - camera_centre(c.P[j]);
                want = std::max(want, std::atan2(a.cross(b).norm(), a.dot(b)) * 180.0 / M_PI);
            }
        ck_assert_msg(std::fabs(r.angle_deg - want) <= 1e-9 * want + 1e-12,
                      "trial %d: angle %.17g, want %.17g", trial, r.angle_deg, want);
        double Xo[3], ang;
        optri_points_out_t out = {};
        out.X_world = &Xo;
        out.angle_deg = &ang;
        double xa[OPTRI_MAX_VIEWS][2];
        to_array(x, xa);
        ck_assert_int_eq(optri_rig_triangulate_points(&rig, nullptr, 1, xa, nullptr, &out),
                         OPTRI_OK);
        ck_assert_msg(ang == r.angle_deg, "trial %d: lean %.17g, result %.17g", trial, ang,
                      r.angle_deg);
    }
    // Two views 0.02 apart at range 5: 2 atan(0.01 / 5) = 0.2292 degrees.
    const Intrinsics in;
    const std::vector<Mat34> P = {
        look_at_camera(in, {-0.01, 0.0, -5.0}, Eigen::Vector3d::Zero(), kUp),
        look_at_camera(in, {0.01, 0.0, -5.0}, Eigen::Vector3d::Zero(), kUp)};
    const optri_rig_t rig = rig_of(P);
    const optri_result_t r = triangulate(rig, optri_options_default(), project_all(P, {0, 0, 0}));
    ck_assert_msg(std::fabs(r.angle_deg - 2.0 * std::atan(0.01 / 5.0) * 180.0 / M_PI) <= 1e-9,
                  "angle %.17g", r.angle_deg);
    // Parallel rays: the point at infinity, angle 0.
    const Points2 far = {project_h(P[0], Eigen::Vector4d(0, 0, 1, 0)),
                         project_h(P[1], Eigen::Vector4d(0, 0, 1, 0))};
    const optri_result_t inf = triangulate(rig, optri_options_default(), far);
    ck_assert_int_eq(inf.status, OPTRI_DEGENERATE);
    ck_assert_msg(inf.angle_deg == 0.0, "angle at infinity %.17g", inf.angle_deg);

    // The opt-in flag (COLMAP's min_tri_angle): an ok point below the angle
    // is small_angle, the same point and outputs otherwise; off by default.
    const Points2 x = project_all(P, {0.0, 0.0, 0.0});
    optri_options_t opt = optri_options_default();
    ck_assert_int_eq(triangulate(rig, opt, x).status, OPTRI_OK);
    opt.min_angle_deg = 1.0;
    const optri_result_t flagged = triangulate(rig, opt, x);
    ck_assert_int_eq(flagged.status, OPTRI_SMALL_ANGLE);
    ck_assert_str_eq(optri_status_str(flagged.status), "small_angle");
    ck_assert(flagged.X_world[2] == r.X_world[2] && flagged.err_px2 == r.err_px2);
    opt.min_angle_deg = 0.2;
    ck_assert_int_eq(triangulate(rig, opt, x).status, OPTRI_OK);
    // A point flagged otherwise keeps its status.
    opt.min_angle_deg = 180.0;
    ck_assert_int_eq(triangulate(rig, opt, far).status, OPTRI_DEGENERATE);
    // Its covariance is still given: the point is determined.
    double V[3][3];
    ck_assert_int_eq(optri_rig_covariance(&rig, &flagged, 1.0, V, nullptr), OPTRI_OK);
}
END_TEST

int main()
{
    Suite *s = suite_create("result");
    TCase *tc = make_tcase("result");
    tcase_add_test(tc, any_scale_and_sign_gives_the_same_unit_point_with_w_nonnegative);
    tcase_add_test(tc, a_point_at_infinity_is_w_zero_in_front_of_the_cameras_and_degenerate);
    tcase_add_test(tc, status_checks_apply_to_ok_only_and_cheirality_sees_mixed_depths);
    tcase_add_test(tc, fill_nan_clears_from_the_given_view_on);
    tcase_add_test(tc, triangulation_angle_is_the_largest_angle_between_the_rays);
    suite_add_tcase(s, tc);
    return run_suite(s);
}
