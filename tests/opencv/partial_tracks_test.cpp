/*
 * partial_tracks_test.cpp -- the N-view form of optri::triangulatePoints
 * reads a (NaN, NaN) pair as a view the point lacks, as the C API, the CLI
 * and Python do (issue 21, point 3): each point is the answer of the views
 * it has -- the same form on a rig of just those cameras, and the C API's
 * lean batch on the whole rig with the same NaN pairs.  What it refuses (a
 * lone NaN, an Inf, fewer than two views) is in bad_input_test.
 */
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <optri/opencv.hpp>

#include "opencv_test_util.hpp"
#include "optri_calls.h"
#include "random.h"
#include "scenes.h"

#include "check_util.h"

using namespace optri_test;

namespace
{

const double kNaN = std::numeric_limits<double>::quiet_NaN();

} // namespace

START_TEST(nan_pairs_are_missing_views_and_give_the_answer_of_the_views_present)
{
    const int N = OPTRI_MAX_VIEWS < 6 ? OPTRI_MAX_VIEWS : 6, n = 60;
    Rng rng(2103);
    const Config c = random_config(rng, N, Family::generic, 1.0, 1.0);
    std::vector<cv::Mat> P;
    for (const Mat34 &Pk : c.P)
        P.push_back(to_mat(Pk));
    std::vector<cv::Mat_<double>> x(N, cv::Mat_<double>(2, n));
    for (int k = 0; k < N; ++k)
        x[k] = cv::Mat_<double>(2, n);
    std::vector<unsigned> mask(n);
    for (int i = 0; i < n; ++i) {
        const Points2 p = noisy_projections(rng, c.P, rng.in_cube(1.0), 1.0);
        // Every point lacks one to N - 2 views (at least two remain).
        unsigned m = (1u << N) - 1u;
        const int drop = 1 + i % (N - 2);
        for (int d = 0; d < drop; ++d)
            m &= ~(1u << ((i * 7 + d * 3) % N));
        if (__builtin_popcount(m) < 2)
            m |= 3u;
        mask[i] = m;
        for (int k = 0; k < N; ++k) {
            const bool seen = m >> k & 1u;
            x[k](0, i) = seen ? p[k](0) : kNaN;
            x[k](1, i) = seen ? p[k](1) : kNaN;
        }
    }
    std::vector<cv::Mat> xs(x.begin(), x.end());
    cv::Mat X, err, st, its, ang;
    optri::triangulatePoints(xs, P, X, optri::TriangulationOptions(), err, st, its, cv::noArray(),
                             cv::noArray(), ang);
    ck_assert_int_eq(X.rows, 3);
    ck_assert_int_eq(X.cols, n);

    // The C API on the whole rig, the same NaN pairs: the same numbers.
    optri_status_t rst;
    const optri_rig_t rig = make_rig(c.P, OPTRI_DEFAULT_F0, &rst);
    ck_assert_int_eq(rst, OPTRI_OK);
    std::vector<double> xa(static_cast<size_t>(n) * N * 2), Xc(n * 3), Ec(n), Ac(n);
    std::vector<optri_status_t> Sc(n);
    for (int i = 0; i < n; ++i)
        for (int k = 0; k < N; ++k)
            xa[(i * N + k) * 2] = x[k](0, i), xa[(i * N + k) * 2 + 1] = x[k](1, i);
    optri_points_out_t out = {};
    out.X_world = reinterpret_cast<double(*)[3]>(Xc.data());
    out.err_px2 = Ec.data();
    out.status = Sc.data();
    out.angle_deg = Ac.data();
    const optri_options_t opt = optri_options_default();
    ck_assert_int_eq(optri_rig_triangulate_points(&rig, &opt, n,
                                                  reinterpret_cast<const double(*)[2]>(xa.data()),
                                                  nullptr, &out),
                     OPTRI_OK);

    for (int i = 0; i < n; ++i) {
        ck_assert_int_eq(st.at<int>(0, i), OPTRI_OK);
        for (int r = 0; r < 3; ++r)
            ck_assert_msg(X.at<double>(r, i) == Xc[i * 3 + r], "point %d: C API differs", i);
        ck_assert(err.at<double>(0, i) == Ec[i]);
        ck_assert(ang.at<double>(0, i) == Ac[i] && Ac[i] > 0.0); // the angle, as the C API's
        // The same form on a rig of the observed cameras only.
        std::vector<cv::Mat> Ps, xsub;
        for (int k = 0; k < N; ++k)
            if (mask[i] >> k & 1u) {
                Ps.push_back(P[k]);
                xsub.push_back(cv::Mat(x[k].col(i).clone()));
            }
        cv::Mat Xs, es;
        optri::triangulatePoints(xsub, Ps, Xs, optri::TriangulationOptions(), es);
        for (int r = 0; r < 3; ++r)
            ck_assert_msg(std::fabs(X.at<double>(r, i) - Xs.at<double>(r, 0)) <=
                              1e-12 * (1.0 + std::fabs(Xs.at<double>(r, 0))),
                          "point %d (mask %#x): %.17g, sub-rig %.17g", i, mask[i],
                          X.at<double>(r, i), Xs.at<double>(r, 0));
        // err_px2 is over the observed views only: recomputed here.
        double e = 0.0;
        for (int k = 0; k < N; ++k)
            if (mask[i] >> k & 1u)
                e += reprojection_px2(cv::Mat_<double>(P[k]), X.at<double>(0, i),
                                      X.at<double>(1, i), X.at<double>(2, i), x[k](0, i),
                                      x[k](1, i));
        ck_assert_msg(std::fabs(e - err.at<double>(0, i)) <= 1e-9 * (e + 1e-12),
                      "point %d: err %.17g, recomputed %.17g", i, err.at<double>(0, i), e);
    }
}
END_TEST

/* Issue 21, point 4: options.minAngleDeg is the core's opt-in flag; the
 * angles output is each point's triangulation angle, in both forms. */
START_TEST(min_angle_flags_points_below_it_and_angles_are_reported)
{
    Rng rng(2106);
    const Config c = random_config(rng, 3, Family::generic, 1.0, 1.0);
    std::vector<cv::Mat> P, x;
    for (int k = 0; k < 3; ++k) {
        P.push_back(to_mat(c.P[k]));
        x.push_back(cv::Mat(to_mat(Points2{c.x[k]})));
    }
    cv::Mat X, err, st, its, ang;
    optri::TriangulationOptions o;
    optri::triangulatePoints(x, P, X, o, err, st, its, cv::noArray(), cv::noArray(), ang);
    ck_assert_int_eq(st.at<int>(0, 0), OPTRI_OK);
    const double a = ang.at<double>(0, 0);
    o.minAngleDeg = a * 1.01;
    optri::triangulatePoints(x, P, X, o, err, st);
    ck_assert_int_eq(st.at<int>(0, 0), OPTRI_SMALL_ANGLE);
    ck_assert(optri::statusName(st.at<int>(0, 0)) == "small_angle");
    o.minAngleDeg = a * 0.99;
    optri::triangulatePoints(x, P, X, o, err, st);
    ck_assert_int_eq(st.at<int>(0, 0), OPTRI_OK);
    cv::Mat X4, a2;
    optri::triangulatePoints(P[0], P[1], x[0], x[1], X4, optri::TriangulationOptions(),
                             cv::noArray(), cv::noArray(), cv::noArray(), a2);
    ck_assert(a2.cols == 1 && a2.at<double>(0, 0) > 0.0);
    o.minAngleDeg = -1.0;
    bool thrown = false;
    try {
        optri::triangulatePoints(x, P, X, o);
    } catch (const cv::Exception &e) {
        thrown = e.code == cv::Error::StsOutOfRange &&
                 e.err.find("options.minAngleDeg must be from 0 to 180") != std::string::npos;
    }
    ck_assert_msg(thrown, "minAngleDeg -1 was not refused with the core's rule");
}
END_TEST

int main()
{
    Suite *s = suite_create("partial_tracks");
    TCase *tc = make_tcase("partial_tracks");
    tcase_add_test(tc, nan_pairs_are_missing_views_and_give_the_answer_of_the_views_present);
    tcase_add_test(tc, min_angle_flags_points_below_it_and_angles_are_reported);
    suite_add_tcase(s, tc);
    return run_suite(s);
}
