/*
 * result_test.cpp -- lib/src/result.c: the outputs of a point, whatever the
 * scale and sign of the homogeneous vector it comes as: unit norm with
 * w >= 0, a point at infinity as (d, 0) with d in front of the cameras,
 * projections and error computed here with Eigen, and the status checks
 * every method shares (what the outputs show, added to what the method
 * reported: point_status.c).
 */
#include <cmath>
#include <vector>

#include <Eigen/Dense>

#include "camera.h"
#include "optri/optri.h"
#include "optri_calls.h"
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

int main()
{
    Suite *s = suite_create("result");
    TCase *tc = make_tcase("result");
    tcase_add_test(tc, any_scale_and_sign_gives_the_same_unit_point_with_w_nonnegative);
    tcase_add_test(tc, a_point_at_infinity_is_w_zero_in_front_of_the_cameras_and_degenerate);
    tcase_add_test(tc, status_checks_apply_to_ok_only_and_cheirality_sees_mixed_depths);
    tcase_add_test(tc, fill_nan_clears_from_the_given_view_on);
    suite_add_tcase(s, tc);
    return run_suite(s);
}
