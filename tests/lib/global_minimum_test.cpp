/*
 * global_minimum_test.cpp -- the optimal method returns the global minimum
 * of the reprojection error, checked against the independent multi-start
 * Levenberg-Marquardt oracle (tests/support/lm_oracle.h) and, for two
 * views, against OpenCV's Hartley-Sturm cv::correctMatches.
 *
 * Every configuration is a random rig, a random point and Gaussian noise
 * with sigma log-uniform on [0.1, 10] px (tests/support/scenes.h).  The
 * claim checked is E_optri <= E_oracle (1 + 1e-9): the oracle's E is an
 * achievable reprojection error, so a larger E_optri is a missed optimum.
 * Because a claimed E is only worth something if it is achieved, each
 * result is also checked to be the reprojection error of the returned
 * X_world, whose projections are the returned corrected points.
 */
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>

#include "camera.h"
#include "lm_oracle.h"
#include "optimality.h"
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

struct Tally {
    int configs = 0;
    double worst_gap = -1e300; // max over configs of (E_optri - E_oracle) / E_oracle
    double worst_abs = -1e300; // max over configs of E_optri - E_oracle, px^2
    int worst_index = -1;
    int optri_lower_count = 0;   // optri found a lower E than the oracle (by > 1e-9)
    int multi_minima = 0;        // configs whose oracle runs ended at several different E
    int flagged_but_optimal = 0; // non-OK results whose E is the optimum anyway
    std::map<std::string, int> status_count;
    std::vector<int> iterations;

    void add(double gap, double abs_gap, int index)
    {
        worst_abs = std::max(worst_abs, abs_gap);
        if (gap > worst_gap) {
            worst_gap = gap;
            worst_index = index;
        }
    }
};

// Across all families, for the one summary line main() prints: the worst
// gap over generic and near-degenerate rigs (index 2 or 3 = views), and
// over forward motion separately.  Only meaningful without fork (CK_FORK=no,
// as CTest runs it), where every test runs in this process.
struct Summary {
    double worst = -1e300, worst_abs = -1e300;
    int configs = 0;
    std::vector<int> iterations;
};
Summary g_summary[4], g_forward[4];

int median(std::vector<int> v)
{
    if (v.empty())
        return -1;
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
}

void print_tally(const char *label, const Tally &t)
{
    printf("GLOBAL-MIN %-40s configs %5d  worst relative gap (optri - oracle)/oracle = %+.3e "
           "(config %d)  iterations median %d max %d  oracle runs ending at different E in %d",
           label, t.configs, t.worst_gap, t.worst_index, median(t.iterations),
           t.iterations.empty() ? -1 : *std::max_element(t.iterations.begin(), t.iterations.end()),
           t.multi_minima);
    if (t.optri_lower_count)
        printf("  optri below oracle in %d", t.optri_lower_count);
    if (t.flagged_but_optimal)
        printf("  flagged yet optimal %d", t.flagged_but_optimal);
    printf("  statuses:");
    for (const auto &kv : t.status_count)
        printf(" %s=%d", kv.first.c_str(), kv.second);
    printf("\n");
    fflush(stdout);
}

// Distance from X to the ray of the pixel point u in camera P: the two
// planes of eq. 40 through that ray, each scaled to a unit normal.
double distance_to_ray(const Mat34 &P, const Eigen::Vector2d &u, const Eigen::Vector3d &X)
{
    double d2 = 0.0;
    for (int r = 0; r < 2; ++r) {
        const Eigen::RowVector4d plane = u(r) * P.row(2) - P.row(r);
        const double s = plane.dot(X.homogeneous()) / plane.head<3>().norm();
        d2 += s * s;
    }
    return std::sqrt(d2);
}

// Is the returned point what the result claims?  Empty string when it is.
// err_px2 must be the error of the returned corrected points, and each
// corrected point the image of X_world: its projection, or -- where X_world
// sits at that camera's centre to working precision and the projection is
// rounding divided by a tiny depth -- a point whose ray passes within 1e-10
// of the scene's size of X_world.  (That is weak next to a centre, where
// every ray of the camera passes close to X; E, checked against the
// oracles, is what pins those corrected points down.)
std::string inconsistency(const Config &c, const optri_result_t &r)
{
    Eigen::Vector3d X = result_point(r);
    if (!X.allFinite())
        return "X_world is not finite";
    char buf[200];
    double Ecorr = 0.0;
    for (size_t k = 0; k < c.P.size(); ++k)
        Ecorr += (c.x[k] - corrected_point(r, static_cast<int>(k))).squaredNorm();
    if (!close(Ecorr, r.err_px2, 1e-9, 1e-20)) {
        snprintf(buf, sizeof buf, "err_px2 %.12g but the corrected points are %.12g px^2 away",
                 r.err_px2, Ecorr);
        return buf;
    }
    double scale = 1.0 + X.norm();
    for (const Mat34 &Pk : c.P)
        if (!is_affine(Pk))
            scale = std::max(scale, camera_centre(Pk).norm());
    for (size_t k = 0; k < c.P.size(); ++k) {
        const Eigen::Vector2d u = corrected_point(r, static_cast<int>(k));
        double d = (u - project(c.P[k], X)).norm();
        if (!(d <= kPixConsistency) && !(distance_to_ray(c.P[k], u, X) <= 1e-10 * scale)) {
            snprintf(buf, sizeof buf, "corrected point %zu is %.3g px from the projection", k, d);
            return buf;
        }
    }
    return "";
}

std::string describe(const Config &c)
{
    std::string s;
    char buf[160];
    snprintf(buf, sizeof buf, "sigma %.4g, epipole %.3g px, X_true (%.6g %.6g %.6g), x =", c.sigma,
             c.epipole_px, c.X_true(0), c.X_true(1), c.X_true(2));
    s += buf;
    for (const Eigen::Vector2d &p : c.x) {
        snprintf(buf, sizeof buf, " (%.10g %.10g)", p(0), p(1));
        s += buf;
    }
    return s;
}

// Compares one optimal result with the oracle and applies the demand.
// Fails the test with the full case on a violation.
void check_result(const Config &c, Family family, int index, Demand demand, const OracleResult &o,
                  double oracle_pix, const optri_result_t &r, optri_solver_t solver, Tally &t)
{
    ++t.configs;
    t.status_count[optri_status_str(r.status)]++;
    if (o.distinct_minima > 1)
        ++t.multi_minima;

    double gap = (r.err_px2 - o.E) / o.E;
    bool optimal = within_gap(r.err_px2, o.E, oracle_pix);
    if (r.err_px2 < o.E * (1.0 - kRelGap))
        ++t.optri_lower_count;

    char name[64];
    snprintf(name, sizeof name, "%s (%s solver)", family_name(family), solver_name(solver));
    std::string why = inconsistency(c, r);
    switch (demand) {
    case Demand::ok_and_optimal:
        ck_assert_msg(r.status == OPTRI_OK, "%s config %d: status %s (E %.10g, oracle %.10g); %s",
                      name, index, optri_status_str(r.status), r.err_px2, o.E, describe(c).c_str());
        break;
    case Demand::optimal:
        ck_assert_msg(r.status == OPTRI_OK || r.status == OPTRI_BEHIND_CAMERA,
                      "%s config %d: status %s (E %.10g, oracle %.10g); %s", name, index,
                      optri_status_str(r.status), r.err_px2, o.E, describe(c).c_str());
        break;
    case Demand::optimal_or_degenerate:
        ck_assert_msg(r.status == OPTRI_OK || r.status == OPTRI_BEHIND_CAMERA ||
                          r.status == OPTRI_DEGENERATE,
                      "%s config %d: status %s (E %.10g, oracle %.10g); %s", name, index,
                      optri_status_str(r.status), r.err_px2, o.E, describe(c).c_str());
        break;
    case Demand::optimal_and_determined:
        ck_assert_msg(r.status == OPTRI_OK || r.status == OPTRI_BEHIND_CAMERA ||
                          r.status == OPTRI_NOT_CONVERGED,
                      "%s config %d: status %s (E %.10g, oracle %.10g); %s", name, index,
                      optri_status_str(r.status), r.err_px2, o.E, describe(c).c_str());
        break;
    case Demand::optimal_unless_flagged:
        break;
    }
    // A status must be true of the point returned.
    Eigen::Vector3d X = result_point(r);
    const Depths ds = depth_signs(c.P, X);
    if (r.status == OPTRI_OK)
        ck_assert_msg(!(ds.pos && ds.neg), "%s config %d: status ok but depth signs disagree", name,
                      index);
    if (r.status == OPTRI_BEHIND_CAMERA && X.allFinite())
        ck_assert_msg((ds.pos && ds.neg) || ds.unclear,
                      "%s config %d: behind_camera but all depth signs agree", name, index);
    if (demand == Demand::optimal_unless_flagged && r.status != OPTRI_OK) {
        // Flagged; counted in the tally.
        if (optimal)
            ++t.flagged_but_optimal;
        return;
    }
    // A relative gap means nothing against an optimum of zero (a match on
    // its epipole); the absolute one still counts.
    t.add(o.E > kPixExact * kPixExact ? gap : 0.0, r.err_px2 - o.E, index);
    t.iterations.push_back(r.iterations);
    ck_assert_msg(optimal,
                  "%s config %d: optri E %.12g > oracle E %.12g (relative gap %.3g), status %s, "
                  "optri X (%.9g %.9g %.9g), oracle X (%.9g %.9g %.9g); %s",
                  name, index, r.err_px2, o.E, gap, optri_status_str(r.status), r.X_world[0],
                  r.X_world[1], r.X_world[2], o.X(0), o.X(1), o.X(2), describe(c).c_str());
    // A degenerate point may be at infinity; its corrected points are still
    // checked through E above.
    if (r.status != OPTRI_DEGENERATE || result_point(r).allFinite())
        ck_assert_msg(why.empty(), "%s config %d (status %s): %s; %s", name, index,
                      optri_status_str(r.status), why.c_str(), describe(c).c_str());
}

// Three views: every solver of optri.h, each against the same oracle run.
// Two views: the solver does not apply (invariance_test checks that), so
// the default only.
// cam_scale != 1: optri is given camera k multiplied by cam_scale for even
// k and by 1 / cam_scale for odd k (the same cameras: the oracle and the
// checks use the unscaled ones).
void run_family(int n_views, Family family, int count, std::uint64_t seed, Demand demand,
                const char *label, double cam_scale = 1.0)
{
    const int n_solvers = n_views == 3 ? kSolverCount : 1;
    Rng rng(seed);
    Tally t[kSolverCount];
    for (int i = 0; i < count; ++i) {
        Config c = random_config(rng, n_views, family);
        optri_status_t st;
        std::vector<Mat34> P = c.P;
        for (size_t k = 0; k < P.size(); ++k)
            P[k] *= k % 2 ? 1.0 / cam_scale : cam_scale;
        optri_rig_t rig = make_rig(P, OPTRI_DEFAULT_F0, &st);
        ck_assert_msg(st == OPTRI_OK, "%s config %d: optri_rig_init -> %s", family_name(family), i,
                      optri_status_str(st));
        OracleResult o = lm_oracle(c.P, c.x);
        double oracle_pix = 0.0;
        if (n_views == 2) {
            // Next to an epipole the optimum is a point at a camera centre
            // or on the baseline, where starts along the rays reach it only
            // slowly; the pencil search finds it directly.
            const PencilResult pr = pencil_oracle(c.P[0], c.P[1], c.x[0], c.x[1]);
            if (pr.E < o.E)
                o.E = pr.E, oracle_pix = kPixPencil;
        }
        for (int s = 0; s < n_solvers; ++s) {
            optri_options_t opt = optri_options_default();
            if (n_views == 3)
                opt.solver = kSolvers[s];
            optri_result_t r = triangulate(rig, opt, c.x);
            check_result(c, family, i, demand, o, oracle_pix, r, opt.solver, t[s]);
        }
    }
    Summary &sum = family == Family::forward_motion ? g_forward[n_views] : g_summary[n_views];
    for (int s = 0; s < n_solvers; ++s) {
        sum.worst = std::max(sum.worst, t[s].worst_gap);
        sum.worst_abs = std::max(sum.worst_abs, t[s].worst_abs);
        sum.configs += t[s].configs;
        sum.iterations.insert(sum.iterations.end(), t[s].iterations.begin(), t[s].iterations.end());
    }
    for (int s = 0; s < n_solvers; ++s) {
        char full[80];
        snprintf(full, sizeof full, "%d views, %s, %s", n_views, label,
                 n_views == 3 ? solver_name(kSolvers[s]) : "default");
        print_tally(full, t[s]);
    }
}

} // namespace

/* 10,000 configurations per view count in all: 4000 generic and 1500 of
 * each near-degenerate kind. */

START_TEST(two_view_optimal_reaches_global_minimum_on_generic_rigs)
{
    run_family(2, Family::generic, 4000, 2001, Demand::ok_and_optimal, "generic");
}
END_TEST

START_TEST(two_view_optimal_reaches_global_minimum_on_near_degenerate_rigs)
{
    run_family(2, Family::short_baseline, 1500, 2002, Demand::optimal, "short baseline");
    run_family(2, Family::collinear, 1500, 2003, Demand::optimal, "sideways motion");
    run_family(2, Family::trifocal_plane, 1500, 2004, Demand::optimal, "coplanar/grazing");
    run_family(2, Family::skewed, 1500, 2005, Demand::ok_and_optimal, "skewed intrinsics");
}
END_TEST

START_TEST(three_view_optimal_reaches_global_minimum_on_generic_rigs)
{
    run_family(3, Family::generic, 4000, 3001, Demand::ok_and_optimal, "generic");
}
END_TEST

START_TEST(three_view_optimal_reaches_global_minimum_on_near_degenerate_rigs)
{
    run_family(3, Family::short_baseline, 1500, 3002, Demand::optimal, "short baseline");
    run_family(3, Family::collinear, 1500, 3003, Demand::optimal, "collinear centres");
    run_family(3, Family::trifocal_plane, 1500, 3004, Demand::optimal, "point near trifocal plane");
    run_family(3, Family::skewed, 1500, 3005, Demand::ok_and_optimal, "skewed intrinsics");
}
END_TEST

/* Matches on or next to their epipoles (scenes.h, near_epipole): 1e-12 to
 * 1e-3 px from the focus of expansion of a forward-motion pair, or next to
 * the image of the other camera's centre.  Two views: the optimum is a
 * point on the baseline or at a camera centre.  Three views: a side view
 * fixes the point on the baseline, which is then no degenerate point; the
 * trilinear projection, with two views on their mutual epipoles, is at the
 * variety's singular line there and often does not settle, so the answer
 * comes from the pair candidates and may say not_converged -- but it must
 * be the optimum. */
START_TEST(two_view_optimal_reaches_global_minimum_next_to_an_epipole)
{
    run_family(2, Family::near_epipole, 1500, 2010, Demand::optimal_or_degenerate,
               "next to an epipole");
}
END_TEST

START_TEST(three_view_optimal_reaches_global_minimum_next_to_an_epipole)
{
    run_family(3, Family::near_epipole, 1000, 3010, Demand::optimal_and_determined,
               "next to an epipole");
}
END_TEST

/* Issue 11, point 5: cameras multiplied by 1e150 and 1e-150 (alternately)
 * are the same cameras, and reach the same optimum as the unscaled ones
 * (the oracle's). */
START_TEST(optimal_reaches_global_minimum_with_cameras_scaled_by_1e150_and_1e_minus_150)
{
    run_family(2, Family::generic, 1000, 2020, Demand::ok_and_optimal, "generic, scaled 1e+-150",
               1e150);
    run_family(2, Family::near_epipole, 500, 2021, Demand::optimal_or_degenerate,
               "next to an epipole, scaled 1e+-150", 1e150);
    run_family(3, Family::generic, 1000, 3020, Demand::ok_and_optimal, "generic, scaled 1e+-150",
               1e150);
    run_family(3, Family::mixed, 500, 3021, Demand::ok_and_optimal,
               "affine and perspective, scaled 1e+-150", 1e150);
}
END_TEST

/* Affine cameras (last row 0 0 0 d) have no depth sign; rigs of them alone
 * and rigs that mix them with perspective cameras are ordinary rigs. */
START_TEST(two_view_optimal_reaches_global_minimum_on_affine_and_mixed_rigs)
{
    run_family(2, Family::affine, 1000, 2011, Demand::ok_and_optimal, "affine");
    run_family(2, Family::mixed, 1000, 2012, Demand::ok_and_optimal, "affine and perspective");
}
END_TEST

START_TEST(three_view_optimal_reaches_global_minimum_on_affine_and_mixed_rigs)
{
    run_family(3, Family::affine, 1000, 3011, Demand::ok_and_optimal, "affine");
    run_family(3, Family::mixed, 1000, 3012, Demand::ok_and_optimal, "affine and perspective");
}
END_TEST

/* lib/doc/math.md, "Safeguards": in forward motion with the point
 * within about a degree of the line of centres the paper's iteration can
 * oscillate or stop at a local minimum.  The library may say so (any
 * non-OK status), but an OK must be the optimum. */
START_TEST(two_view_forward_motion_is_optimal_or_flagged)
{
    run_family(2, Family::forward_motion, 1000, 2006, Demand::optimal_unless_flagged,
               "forward motion");
}
END_TEST

START_TEST(three_view_forward_motion_is_optimal_or_flagged)
{
    run_family(3, Family::forward_motion, 1500, 3006, Demand::optimal_unless_flagged,
               "forward motion");
}
END_TEST

/* Hartley-Sturm (cv::correctMatches) solves the two-view problem exactly
 * through a degree-6 polynomial.  It is fed f0-normalised coordinates and
 * the normalised F in OpenCV's convention x1^T G x0 = 0 (G = F^T): on raw
 * pixels it loses up to 1e-3 relative (lib/doc/math.md).  Even so its corrected
 * points sit off the epipolar constraint by ~1e-10 px, which makes their
 * raw E up to ~1e-8 lower than any achievable one; so optri is held to
 * the E that OpenCV's answer achieves (the reprojection error of the point
 * triangulated from OpenCV's corrected points), and the raw agreement is
 * held to 1e-7 relative. */
/* The E that cv::correctMatches' answer achieves (see above); *raw is the
 * E of its corrected points as returned. */
double opencv_achieved_error(const Config &c, double f0, double *raw)
{
    Eigen::Matrix3d D = Eigen::Vector3d(f0, f0, 1.0).asDiagonal();
    Eigen::Matrix3d Fn = D * fundamental_matrix(c.P[0], c.P[1]) * D; // x0^T Fn x1 = 0
    cv::Mat G(3, 3, CV_64F);
    for (int r = 0; r < 3; ++r)
        for (int s = 0; s < 3; ++s)
            G.at<double>(r, s) = Fn(s, r);
    cv::Mat p0(1, 1, CV_64FC2), p1(1, 1, CV_64FC2), q0, q1;
    p0.at<cv::Vec2d>(0) = cv::Vec2d(c.x[0](0) / f0, c.x[0](1) / f0);
    p1.at<cv::Vec2d>(0) = cv::Vec2d(c.x[1](0) / f0, c.x[1](1) / f0);
    cv::correctMatches(G, p0, p1, q0, q1);
    Points2 xc = {Eigen::Vector2d(q0.at<cv::Vec2d>(0)[0] * f0, q0.at<cv::Vec2d>(0)[1] * f0),
                  Eigen::Vector2d(q1.at<cv::Vec2d>(0)[0] * f0, q1.at<cv::Vec2d>(0)[1] * f0)};
    *raw = (c.x[0] - xc[0]).squaredNorm() + (c.x[1] - xc[1]).squaredNorm();
    return reprojection_error_h(c.P, c.x, triangulate_dlt(c.P, xc));
}

START_TEST(two_view_optimal_is_never_worse_than_opencv_correct_matches)
{
    const double f0 = OPTRI_DEFAULT_F0;
    const Family families[] = {Family::generic, Family::short_baseline, Family::collinear,
                               Family::trifocal_plane, Family::skewed};
    Rng rng(2007);
    double worst = -1e300, best = 1e300, worst_achieved = -1e300;
    int count = 0;
    for (int i = 0; i < 10000; ++i) {
        Family fam = families[i % 5];
        Config c = random_config(rng, 2, fam);
        double Ecv;
        double Ecv_achieved = opencv_achieved_error(c, f0, &Ecv);

        optri_status_t st;
        optri_rig_t rig = make_rig(c.P, f0, &st);
        ck_assert_int_eq(st, OPTRI_OK);
        optri_result_t r = triangulate(rig, options(OPTRI_METHOD_OPTIMAL), c.x);
        ck_assert_msg(r.status == OPTRI_OK || r.status == OPTRI_BEHIND_CAMERA,
                      "config %d (%s): status %s", i, family_name(fam), optri_status_str(r.status));
        double gap = (r.err_px2 - Ecv) / Ecv;
        worst = std::max(worst, gap);
        best = std::min(best, gap);
        worst_achieved = std::max(worst_achieved, (r.err_px2 - Ecv_achieved) / Ecv_achieved);
        ++count;
        ck_assert_msg(within_gap(r.err_px2, Ecv_achieved),
                      "config %d (%s): optri E %.12g > E achieved by correctMatches %.12g "
                      "(raw %.12g); %s",
                      i, family_name(fam), r.err_px2, Ecv_achieved, Ecv, describe(c).c_str());
        ck_assert_msg(not_above(r.err_px2, Ecv, 1e-7, 2.0 * std::sqrt(Ecv) * kPixExact),
                      "config %d (%s): optri E %.12g > correctMatches E %.12g (gap %.3g); %s", i,
                      family_name(fam), r.err_px2, Ecv, gap, describe(c).c_str());
    }
    printf("GLOBAL-MIN 2 views vs cv::correctMatches: %d configs, (optri - opencv)/opencv in "
           "[%+.3e, %+.3e]; vs the E OpenCV's answer achieves at most %+.3e\n",
           count, best, worst, worst_achieved);
}
END_TEST

/* The oracle itself: on two views, where Hartley-Sturm is exact, it must
 * find the global minimum, also in forward motion, where the error has
 * several local minima along the rays. */
START_TEST(lm_oracle_finds_the_hartley_sturm_optimum_on_two_views)
{
    const Family families[] = {Family::generic, Family::short_baseline, Family::forward_motion,
                               Family::skewed};
    Rng rng(2008);
    double worst = -1e300;
    for (int i = 0; i < 1200; ++i) {
        Config c = random_config(rng, 2, families[i % 4]);
        double raw;
        double Ecv = opencv_achieved_error(c, OPTRI_DEFAULT_F0, &raw);
        OracleResult o = lm_oracle(c.P, c.x);
        worst = std::max(worst, (o.E - Ecv) / Ecv);
        ck_assert_msg(within_gap(o.E, Ecv),
                      "config %d (%s): oracle E %.12g > Hartley-Sturm E %.12g; %s", i,
                      family_name(families[i % 4]), o.E, Ecv, describe(c).c_str());
    }
    printf("GLOBAL-MIN oracle self-check, 2 views vs cv::correctMatches: worst relative "
           "(oracle - opencv)/opencv %+.3e\n",
           worst);
}
END_TEST

START_TEST(lm_oracle_recovers_exact_points_with_zero_error)
{
    Rng rng(2009);
    for (int i = 0; i < 300; ++i) {
        Config c = random_config(rng, 2 + i % 3, i % 2 ? Family::generic : Family::skewed);
        Points2 x = project_all(c.P, c.X_true);
        OracleResult o = lm_oracle(c.P, x);
        ck_assert_msg(o.E < 1e-16, "config %d: oracle E %.3g on exact data", i, o.E);
        ck_assert_msg((o.X - c.X_true).norm() < 1e-7, "config %d: oracle X off by %.3g", i,
                      (o.X - c.X_true).norm());
    }
}
END_TEST

int main(void)
{
    Suite *s = suite_create("global_minimum");
    TCase *tc = make_tcase("global_minimum");
    tcase_add_test(tc, lm_oracle_recovers_exact_points_with_zero_error);
    tcase_add_test(tc, lm_oracle_finds_the_hartley_sturm_optimum_on_two_views);
    tcase_add_test(tc, two_view_optimal_reaches_global_minimum_on_generic_rigs);
    tcase_add_test(tc, two_view_optimal_reaches_global_minimum_on_near_degenerate_rigs);
    tcase_add_test(tc, two_view_forward_motion_is_optimal_or_flagged);
    tcase_add_test(tc, two_view_optimal_is_never_worse_than_opencv_correct_matches);
    tcase_add_test(tc, three_view_optimal_reaches_global_minimum_on_generic_rigs);
    tcase_add_test(tc, three_view_optimal_reaches_global_minimum_on_near_degenerate_rigs);
    tcase_add_test(tc, three_view_forward_motion_is_optimal_or_flagged);
    tcase_add_test(tc, two_view_optimal_reaches_global_minimum_next_to_an_epipole);
    tcase_add_test(tc,
                   optimal_reaches_global_minimum_with_cameras_scaled_by_1e150_and_1e_minus_150);
    tcase_add_test(tc, three_view_optimal_reaches_global_minimum_next_to_an_epipole);
    tcase_add_test(tc, two_view_optimal_reaches_global_minimum_on_affine_and_mixed_rigs);
    tcase_add_test(tc, three_view_optimal_reaches_global_minimum_on_affine_and_mixed_rigs);
    suite_add_tcase(s, tc);
    int rc = run_suite(s);
    const char *fork = std::getenv("CK_FORK");
    if (fork && std::string(fork) == "no")
        for (int n = 2; n <= 3; ++n) {
            const Summary &a = g_summary[n], &b = g_forward[n];
            auto max_of = [](const std::vector<int> &v) {
                return v.empty() ? -1 : *std::max_element(v.begin(), v.end());
            };
            printf("GLOBAL-MIN SUMMARY %d views: worst gap (optri - oracle) relative %+.3e, "
                   "absolute %+.3e px^2, over %d results (3 views: every solver), "
                   "iterations median %d max %d; forward motion, status-ok results: relative "
                   "%+.3e, absolute %+.3e "
                   "px^2 (of %d runs), iterations median %d max %d\n",
                   n, a.worst, a.worst_abs, a.configs, median(a.iterations), max_of(a.iterations),
                   b.worst, b.worst_abs, b.configs, median(b.iterations), max_of(b.iterations));
        }
    return rc;
}
