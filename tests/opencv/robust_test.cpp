/*
 * robust_test.cpp -- the outlier rule through the N-view options overload
 * of optri::triangulatePoints: the answer, status and view masks are the C
 * core's (optri_rig_triangulate() with the same options, point by point),
 * the wrong view is named, and the drop-in signature is untouched (no rule).
 */
#include <cmath>
#include <vector>

#include <opencv2/core.hpp>

#include "optri/opencv.hpp"
#include "optri_calls.h"
#include "random.h"
#include "scenes.h"

// Last: check.h defines macros that clash with the C++ library.
#include "check_util.h"

using namespace optri_test;

START_TEST(the_options_overload_gives_the_cores_robust_answer_and_names_the_view)
{
    Rng rng(1717);
    const int N = OPTRI_MAX_VIEWS < 6 ? OPTRI_MAX_VIEWS : 6, n = 50, wrong = 2 % N;
    const Config c0 = random_config(rng, N, Family::generic, 1.0, 1.0);
    std::vector<Points2> pts(n);
    for (int i = 0; i < n; ++i) {
        pts[i] = noisy_projections(rng, c0.P, rng.in_cube(1.0), 1.0);
        if (i % 2)
            pts[i][wrong] += Eigen::Vector2d(70.0, 30.0);
    }
    std::vector<cv::Mat> x2d(N), Ps(N);
    for (int k = 0; k < N; ++k) {
        x2d[k].create(2, n, CV_64F);
        for (int i = 0; i < n; ++i)
            x2d[k].at<double>(0, i) = pts[i][k](0), x2d[k].at<double>(1, i) = pts[i][k](1);
        cv::Mat(3, 4, CV_64F).copyTo(Ps[k]);
        for (int r = 0; r < 3; ++r)
            for (int col = 0; col < 4; ++col)
                Ps[k].at<double>(r, col) = c0.P[k](r, col);
    }
    optri::TriangulationOptions o;
    o.robust = optri::Robust::Chi2;
    o.robustPx = 1.0;
    cv::Mat X, err, st, it, views, rejected;
    optri::triangulatePoints(x2d, Ps, X, o, err, st, it, views, rejected);
    ck_assert(views.type() == CV_32S && rejected.type() == CV_32S && views.cols == n);

    optri_status_t rs;
    const optri_rig_t rig = make_rig(c0.P, OPTRI_DEFAULT_F0, &rs);
    optri_options_t co = optri_options_default();
    co.robust = OPTRI_ROBUST_CHI2, co.robust_px = 1.0;
    int left_out = 0;
    for (int i = 0; i < n; ++i) {
        const optri_result_t r = triangulate(rig, co, pts[i]);
        ck_assert_int_eq(st.at<int>(0, i), r.status);
        ck_assert(err.at<double>(0, i) == r.err_px2);
        for (int a = 0; a < 3; ++a)
            ck_assert(X.at<double>(a, i) == r.X_world[a]);
        ck_assert(static_cast<uint32_t>(views.at<int>(0, i)) == r.views);
        ck_assert(static_cast<uint32_t>(rejected.at<int>(0, i)) == r.rejected);
        if (i % 2) {
            ck_assert_int_eq(r.status, OPTRI_VIEWS_LEFT_OUT);
            ck_assert_int_eq(rejected.at<int>(0, i), 1 << wrong);
            ++left_out;
        }
    }
    ck_assert_int_eq(left_out, n / 2);

    // The drop-in form: no rule, every view used.
    cv::Mat X0;
    optri::triangulatePoints(x2d, Ps, X0);
    optri::TriangulationOptions off;
    cv::Mat X1, st1, v1, rej1;
    optri::triangulatePoints(x2d, Ps, X1, off, cv::noArray(), st1, cv::noArray(), v1, rej1);
    ck_assert(cv::norm(X0, X1, cv::NORM_INF) == 0.0);
    ck_assert(cv::countNonZero(rej1) == 0 && cv::countNonZero(v1 != (1 << N) - 1) == 0);

    o.robustPx = -1.0;
    bool threw = false;
    try {
        optri::triangulatePoints(x2d, Ps, X, o);
    } catch (const cv::Exception &e) {
        threw = std::string(e.what()).find("options.robustPx must be finite and > 0") !=
                std::string::npos;
    }
    ck_assert(threw);
}
END_TEST

int main()
{
    Suite *s = suite_create("robust");
    TCase *tc = optri_test::make_tcase("robust");
    tcase_add_test(tc, the_options_overload_gives_the_cores_robust_answer_and_names_the_view);
    suite_add_tcase(s, tc);
    return optri_test::run_suite(s);
}
