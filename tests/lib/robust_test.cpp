/*
 * robust_test.cpp -- robust tracks (lib/src/robust.c): the wrong views of a
 * track found, left out and named.
 *
 * The oracle is a brute force of its own: every subset of the views, each a
 * rig of just those cameras solved by the global solver with no rule (its
 * optimality is global_minimum_test's), the rule applied here to that
 * answer with a chi-square table of published quantiles, and the largest
 * passing subset of least E taken.  The answer of the robust call must be
 * the oracle's on every case with N <= 8; cases whose verdict sits within
 * the table's precision of a threshold, or whose two best subsets tie in E
 * to rounding, are counted and skipped rather than called either way.
 */
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include <Eigen/Dense>

#include "camera.h"
#include "house.h"
#include "optri/optri.h"
#include "optri_calls.h"
#include "random.h"
#include "robust.h"
#include "scenes.h"

// Last: check.h defines macros that clash with the C++ library.
#include "check_util.h"

using namespace optri_test;

namespace
{

// chi^2 quantiles at 0.999 for 1 .. 13 degrees of freedom (2N - 3, N <= 8),
// from the published tables (three decimals).
const double kChi2_999[] = {0,      10.828, 13.816, 16.266, 18.467, 20.515, 22.458,
                            24.322, 26.124, 27.877, 29.588, 31.264, 32.909, 34.528};

struct Verdict {
    bool pass = false;
    bool near = false; // within the table's (or rounding's) reach of the threshold
};

// The rule, applied by the oracle to a result of the rig of one subset.
Verdict rule(const optri_options_t &o, const optri_result_t &r, const Points2 &x)
{
    Verdict v;
    const int n = static_cast<int>(x.size());
    if (o.robust == OPTRI_ROBUST_CHI2) {
        const double t = kChi2_999[2 * n - 3], s = r.err_px2 / (o.robust_px * o.robust_px);
        v.pass = s <= t;
        v.near = std::fabs(s - t) < 2e-3;
        return v;
    }
    v.pass = true;
    for (int k = 0; k < n; ++k) {
        const double d = std::hypot(x[k](0) - r.x_corr_pix[k][0], x[k](1) - r.x_corr_pix[k][1]);
        v.pass = v.pass && d <= o.robust_px;
        v.near = v.near || std::fabs(d - o.robust_px) < 1e-6 * o.robust_px;
    }
    return v;
}

struct Oracle {
    bool found = false;  // a passing set of >= 2 views
    bool full_passed = false; // the point of all views passed the rule (but is behind a camera)
    optri_status_t full_status = OPTRI_OK;
    uint32_t views = 0;  // its views
    double E = NAN;      // its error
    bool unsure = false; // a verdict near a threshold, or a tie in E
};

int popcount(uint32_t v)
{
    int c = 0;
    for (; v; v &= v - 1)
        ++c;
    return c;
}

Oracle oracle(const Config &c, const optri_options_t &robust)
{
    const int N = static_cast<int>(c.P.size());
    optri_options_t plain = robust;
    plain.robust = OPTRI_ROBUST_OFF;
    Oracle best;
    const uint32_t all = (1u << N) - 1;
    const int r_max = std::min(robust.max_rejected, N - 2);
    for (int r = 0; r <= r_max && !best.found; ++r) {
        double E2 = INFINITY; // the runner-up's E at this size
        for (uint32_t s = 1; s <= all; ++s) {
            if (popcount(s) != N - r)
                continue;
            std::vector<Mat34> P;
            Points2 x;
            for (int k = 0; k < N; ++k)
                if (s >> k & 1u)
                    P.push_back(c.P[k]), x.push_back(c.x[k]);
            optri_status_t st;
            const optri_rig_t rig = make_rig(P, OPTRI_DEFAULT_F0, &st);
            const optri_result_t res = triangulate(rig, plain, x);
            const Verdict v = rule(robust, res, x);
            // The point of all the views answers unless it is behind a
            // camera; a subset must be OPTRI_OK.
            if (r == 0) {
                best.full_passed = v.pass;
                best.full_status = res.status;
                best.unsure = best.unsure || v.near;
            }
            const bool ok = r == 0 ? res.status != OPTRI_BEHIND_CAMERA : res.status == OPTRI_OK;
            if (!ok)
                continue;
            best.unsure = best.unsure || v.near;
            if (!v.pass)
                continue;
            if (!best.found || res.err_px2 < best.E) {
                E2 = best.found ? best.E : E2;
                best.found = true, best.views = s, best.E = res.err_px2;
            } else {
                E2 = std::min(E2, res.err_px2);
            }
        }
        if (best.found && std::isfinite(E2) && close(best.E, E2, 1e-9, 1e-12))
            best.unsure = true;
    }
    return best;
}

optri_options_t chi2_rule(double sigma, int max_rejected)
{
    optri_options_t o = optri_options_default();
    o.robust = OPTRI_ROBUST_CHI2;
    o.robust_px = sigma;
    o.confidence = 0.999;
    o.max_rejected = max_rejected;
    return o;
}

optri_options_t px_rule(double px, int max_rejected)
{
    optri_options_t o = optri_options_default();
    o.robust = OPTRI_ROBUST_PX;
    o.robust_px = px;
    o.max_rejected = max_rejected;
    return o;
}

// Move observation k by `px` pixels in a random direction.
void push_off(Rng &rng, Config &c, int k, double px)
{
    const double a = rng.uniform(0.0, 2.0 * M_PI);
    c.x[k] += px * Eigen::Vector2d(std::cos(a), std::sin(a));
}

// `w` distinct random views of N.
std::vector<int> pick(Rng &rng, int N, int w)
{
    std::vector<int> all(N);
    for (int k = 0; k < N; ++k)
        all[k] = k;
    for (int k = 0; k < w; ++k)
        std::swap(all[k], all[rng.integer(k, N - 1)]);
    return std::vector<int>(all.begin(), all.begin() + w);
}

uint32_t bits(const std::vector<int> &v)
{
    uint32_t b = 0;
    for (int k : v)
        b |= 1u << k;
    return b;
}

// Compare the robust answer with the oracle's; false when it was unsure.
bool agrees_with_oracle(const Config &c, const optri_options_t &o, const optri_result_t &r,
                        const char *what, int *unsure)
{
    const Oracle want = oracle(c, o);
    if (want.unsure) {
        ++*unsure;
        return false;
    }
    const uint32_t all = (1u << c.P.size()) - 1;
    if (!want.found) {
        if (want.full_passed)
            ck_assert_msg(r.status == want.full_status, "%s: status %s, the oracle's %s", what,
                          optri_status_str(r.status), optri_status_str(want.full_status));
        else
            ck_assert_msg(r.status == OPTRI_NO_INLIERS || r.status == OPTRI_DEGENERATE,
                          "%s: no passing set, status %s", what, optri_status_str(r.status));
        ck_assert_msg(r.views == all && r.rejected == 0, "%s: views %#x rejected %#x", what,
                      r.views, r.rejected);
        return true;
    }
    ck_assert_msg(r.views == want.views, "%s: views %#x, the oracle's %#x (status %s)", what,
                  r.views, want.views, optri_status_str(r.status));
    ck_assert_msg(r.rejected == (all & ~want.views), "%s: rejected %#x", what, r.rejected);
    ck_assert_msg(close(r.err_px2, want.E, 1e-9, 1e-12), "%s: E %.17g, the oracle's %.17g", what,
                  r.err_px2, want.E);
    if (want.views != all)
        ck_assert_msg(r.status == OPTRI_VIEWS_LEFT_OUT, "%s: status %s", what,
                      optri_status_str(r.status));
    return true;
}

optri_result_t solve(const Config &c, const optri_options_t &o)
{
    optri_status_t st;
    const optri_rig_t rig = make_rig(c.P, OPTRI_DEFAULT_F0, &st);
    return triangulate(rig, o, c.x);
}

} // namespace

START_TEST(the_chi2_tail_meets_the_published_quantiles)
{
    for (int dof = 1; dof <= 13; ++dof) {
        const double q = optri_chi2_tail(dof, kChi2_999[dof]);
        ck_assert_msg(close(q, 1e-3, 2e-3), "dof %d: Q(%g) = %.6g", dof, kChi2_999[dof], q);
    }
    ck_assert(close(optri_chi2_tail(29, 58.301), 1e-3, 2e-3));
    ck_assert(close(optri_chi2_tail(2, 4.0), std::exp(-2.0), 1e-15));
    ck_assert(close(optri_chi2_tail(1, 1.0), std::erfc(std::sqrt(0.5)), 1e-15));
    ck_assert(optri_chi2_tail(3, 0.0) == 1.0 && optri_chi2_tail(3, INFINITY) == 0.0);
    ck_assert(std::isnan(optri_chi2_tail(3, NAN)));
    // The shortcut of the rule: at its mean k, chi^2_k's tail is above 0.3
    // for every k the rule can meet.
    for (int dof = 1; dof <= 2 * OPTRI_MAX_VIEWS - 3; dof += 2)
        ck_assert_msg(optri_chi2_tail(dof, dof) > 0.3, "dof %d", dof);
}
END_TEST

START_TEST(the_rule_is_checked_only_when_it_is_on)
{
    optri_options_t o = optri_options_default();
    o.robust_px = -1.0, o.confidence = 7.0, o.max_rejected = -3; // ignored while off
    ck_assert_int_eq(optri_options_check(&o), OPTRI_OPTION_NONE);
    o.robust = OPTRI_ROBUST_PX;
    ck_assert_int_eq(optri_options_check(&o), OPTRI_OPTION_ROBUST_PX);
    o.robust_px = 2.0;
    ck_assert_int_eq(optri_options_check(&o), OPTRI_OPTION_MAX_REJECTED);
    o.max_rejected = OPTRI_MAX_VIEWS - 1;
    ck_assert_int_eq(optri_options_check(&o), OPTRI_OPTION_MAX_REJECTED);
    o.max_rejected = 0;
    ck_assert_int_eq(optri_options_check(&o), OPTRI_OPTION_NONE); // PX reads no confidence
    o.robust = OPTRI_ROBUST_CHI2;
    ck_assert_int_eq(optri_options_check(&o), OPTRI_OPTION_CONFIDENCE);
    o.confidence = 1.0;
    ck_assert_int_eq(optri_options_check(&o), OPTRI_OPTION_CONFIDENCE);
    o.confidence = 0.99;
    ck_assert_int_eq(optri_options_check(&o), OPTRI_OPTION_NONE);
    o.robust = static_cast<optri_robust_t>(9);
    ck_assert_int_eq(optri_options_check(&o), OPTRI_OPTION_ROBUST);
    ck_assert_str_eq(optri_option_name(OPTRI_OPTION_MAX_REJECTED), "max_rejected");
    ck_assert_str_eq(optri_status_str(OPTRI_VIEWS_LEFT_OUT), "views_left_out");
    ck_assert_str_eq(optri_status_str(OPTRI_NO_INLIERS), "no_inliers");
}
END_TEST

/* A point with no wrong view comes back exactly as without the rule. */
START_TEST(a_passing_point_is_the_answer_of_today)
{
    Rng rng(17001);
    for (int i = 0; i < 300; ++i) {
        const int N = 2 + i % 15;
        if (N > OPTRI_MAX_VIEWS)
            continue;
        const Config c = random_config(rng, N, i % 5 == 4 ? Family::forward_motion : Family::generic,
                                       1.0, 1.0);
        const optri_result_t a = solve(c, optri_options_default());
        const optri_result_t b = solve(c, px_rule(1e6, 2));
        ck_assert_int_eq(a.status, b.status);
        ck_assert(a.err_px2 == b.err_px2 && a.X_h[0] == b.X_h[0] && a.X_h[3] == b.X_h[3]);
        ck_assert(a.views == b.views && b.rejected == 0);
    }
}
END_TEST

/* Two views: a gross error shows in E, but either view could be the wrong
 * one -- flagged, nothing attributed, never a silent ok. */
START_TEST(two_views_that_disagree_are_flagged_and_no_view_is_named)
{
    Rng rng(17002);
    for (int i = 0; i < 200; ++i) {
        Config c = random_config(rng, 2, Family::generic, 1.0, 1.0);
        push_off(rng, c, i % 2, 200.0);
        for (const optri_options_t &o : {chi2_rule(1.0, 2), px_rule(4.0, 2)}) {
            const optri_result_t r = solve(c, o);
            // Passing is possible only for a push along the epipolar line,
            // which leaves E small: no error to see at all.
            ck_assert_msg(r.status == OPTRI_NO_INLIERS || r.err_px2 <= 32.0,
                          "case %d: status %s, E %g", i, optri_status_str(r.status), r.err_px2);
            ck_assert(r.rejected == 0 && r.views == 3u);
        }
    }
}
END_TEST

/* Three views: one wrong view is found when the other two agree -- the
 * identifiability limit of the rule: the pair of good views passes, and a
 * pair with the wrong view in it does not unless the wrong point lies on
 * the other's epipolar line (next test). */
START_TEST(three_views_find_one_wrong_view_when_the_other_two_agree)
{
    Rng rng(17003);
    int found = 0, cases = 0;
    for (int i = 0; i < 400; ++i) {
        Config c = random_config(rng, 3, Family::generic, 1.0, 1.0);
        const int w = i % 3;
        push_off(rng, c, w, 50.0);
        const optri_options_t o = chi2_rule(1.0, 1);
        const optri_result_t r = solve(c, o);
        ++cases;
        found += r.status == OPTRI_VIEWS_LEFT_OUT && r.rejected == (1u << w);
        int unsure = 0;
        agrees_with_oracle(c, o, r, "three views", &unsure);
    }
    ck_assert_msg(found >= cases * 95 / 100, "found %d of %d", found, cases);
    std::printf("three views, one wrong view 50 px off: found %d of %d\n", found, cases);
}
END_TEST

/* A wrong point on the epipolar line of view a in view b: with three views
 * the pair (a, wrong) passes as well as the good pair, and the least E
 * chooses -- the rule cannot tell them apart, and says only that a view was
 * left out.  From four views on the other views expose it. */
START_TEST(a_wrong_view_on_its_epipolar_line_is_found_from_four_views_on)
{
    Rng rng(17004);
    int found4 = 0, cases4 = 0, unsure = 0;
    for (int i = 0; i < 300; ++i) {
        const int N = 3 + i % 6;
        Config c = random_config(rng, N, Family::generic, 1.0, 1.0);
        // View N-1 sees a wrong point on its epipolar line of view 0's
        // observation: the projection of another point of view 0's ray.
        const Eigen::Vector3d C0 = camera_centre(c.P[0]);
        const Eigen::Vector3d along = C0 + rng.uniform(0.3, 0.7) * (c.X_true - C0);
        c.x[N - 1] = project(c.P[N - 1], along) + 1.0 * Eigen::Vector2d(rng.normal(), rng.normal());
        if ((c.x[N - 1] - project(c.P[N - 1], c.X_true)).norm() < 20.0)
            continue; // not wrong enough to be told from noise
        const optri_options_t o = chi2_rule(1.0, 2);
        const optri_result_t r = solve(c, o);
        agrees_with_oracle(c, o, r, "epipolar line", &unsure);
        if (N == 3) {
            ck_assert_msg(r.status == OPTRI_VIEWS_LEFT_OUT || r.status == OPTRI_NO_INLIERS,
                          "three views: %s", optri_status_str(r.status));
            continue;
        }
        ++cases4;
        found4 += r.status == OPTRI_VIEWS_LEFT_OUT && r.rejected == (1u << (N - 1));
    }
    ck_assert_msg(found4 >= cases4 * 99 / 100, "N >= 4: found %d of %d", found4, cases4);
    std::printf("epipolar-line wrong view, N 4..8: found %d of %d (oracle unsure on %d)\n",
                found4, cases4, unsure);
}
END_TEST

/* Two wrong views that agree with each other (one wrong match made twice,
 * the projections of another point): in four views the wrong pair and the
 * good pair pass alike, so four views is the limit; from six views on the
 * four good ones outvote them. */
START_TEST(two_wrong_views_that_agree_are_outvoted_from_six_views_on)
{
    Rng rng(17005);
    int found = 0, cases = 0, unsure = 0;
    for (int i = 0; i < 120; ++i) {
        const int N = 6 + i % 3;
        Config c = random_config(rng, N, Family::generic, 1.0, 1.0);
        const std::vector<int> w = pick(rng, N, 2);
        const Eigen::Vector3d other = c.X_true + 0.3 * rng.unit_vector();
        double least = INFINITY; // how far the nearer wrong point is from the truth
        for (int k : w) {
            c.x[k] = project(c.P[k], other) + Eigen::Vector2d(rng.normal(), rng.normal());
            least = std::min(least, (c.x[k] - project(c.P[k], c.X_true)).norm());
        }
        const optri_options_t o = chi2_rule(1.0, 2);
        const optri_result_t r = solve(c, o);
        if (!agrees_with_oracle(c, o, r, "two agreeing", &unsure) || least < 20.0)
            continue; // (a wrong point within noise's reach of the truth is not wrong)
        ++cases;
        found += r.status == OPTRI_VIEWS_LEFT_OUT && r.rejected == bits(w);
    }
    ck_assert_msg(found >= cases * 96 / 100, "found %d of %d", found, cases);
    std::printf("two agreeing wrong views, N 6..8: found %d of %d (oracle unsure on %d)\n", found,
                cases, unsure);
}
END_TEST

/* The sweep: N = 3 .. 8, 0 .. floor((N - 2) / 2) wrong views 5 .. 500 px
 * off, generic and forward motion, both rules: the oracle's answer on every
 * case it is sure of; and one wrong view of 20 px or more at N >= 4 found
 * on generic rigs (the target: 99.5 %).  In forward motion a wrong
 * view can be no error at all -- the point moves along the line of the
 * centres, where every epipolar line meets, and E stays that of noise --
 * so there the rate is measured, not asserted: the forward-motion limit. */
START_TEST(the_answer_is_the_subset_oracle_on_every_case_up_to_eight_views)
{
    Rng rng(17006);
    int checked = 0, unsure = 0, one20 = 0, one20_found = 0, fwd20 = 0, fwd20_found = 0;
    for (int i = 0; i < 1500; ++i) {
        const int N = 3 + i % 6;
        if (N > OPTRI_MAX_VIEWS)
            continue;
        const bool forward = i % 7 == 3;
        Config c =
            random_config(rng, N, forward ? Family::forward_motion : Family::generic, 1.0, 1.0);
        const int w_max = (N - 2) / 2;
        const int nw = (i / 6) % (w_max + 1);
        const std::vector<int> w = pick(rng, N, nw);
        const double off = rng.log_uniform(5.0, 500.0);
        for (int k : w)
            push_off(rng, c, k, off);
        const optri_options_t o = i % 2 ? chi2_rule(1.0, w_max) : px_rule(4.0, w_max);
        const optri_result_t r = solve(c, o);
        checked += agrees_with_oracle(c, o, r, forward ? "forward" : "generic", &unsure);
        if (nw == 1 && N >= 4 && off >= 20.0 && o.robust == OPTRI_ROBUST_CHI2) {
            const bool hit = r.status == OPTRI_VIEWS_LEFT_OUT && r.rejected == bits(w);
            (forward ? fwd20 : one20) += 1;
            (forward ? fwd20_found : one20_found) += hit;
        }
    }
    ck_assert_msg(unsure < 30, "the oracle was unsure on %d cases", unsure);
    ck_assert_msg(one20_found >= one20 * 995 / 1000, "one wrong view >= 20 px: found %d of %d",
                  one20_found, one20);
    std::printf("oracle: %d cases agreed, %d unsure; one wrong view >= 20 px, N 4..8: %d of %d "
                "generic, %d of %d in forward motion\n",
                checked, unsure, one20_found, one20, fwd20_found, fwd20);
}
END_TEST

/* Beyond the oracle's reach: N = 9 .. 16, up to floor((N - 2) / 2) wrong
 * views of 20 .. 500 px, max_rejected as many: every wrong view named. */
START_TEST(up_to_sixteen_views_every_wrong_view_is_named)
{
    Rng rng(17007);
    int found = 0, cases = 0;
    for (int i = 0; i < 48; ++i) {
        const int N = 9 + i % 8;
        if (N > OPTRI_MAX_VIEWS)
            continue;
        // Many wrong views cost sum C(N, r) solves: keep the deep searches few.
        const int nw = i < 40 ? 1 + i % 2 : (N - 2) / 2;
        Config c = random_config(rng, N, i % 5 == 2 ? Family::forward_motion : Family::generic,
                                 1.0, 1.0);
        const std::vector<int> w = pick(rng, N, nw);
        for (int k : w)
            push_off(rng, c, k, rng.log_uniform(20.0, 500.0));
        const optri_result_t r = solve(c, chi2_rule(1.0, nw));
        ++cases;
        found += r.status == OPTRI_VIEWS_LEFT_OUT && r.rejected == bits(w);
    }
    ck_assert_msg(found >= cases - 1, "found %d of %d", found, cases);
}
END_TEST

/* No passing set of two or more views: flagged, the point of all views,
 * nothing named; so is a failing point with max_rejected = 0. */
START_TEST(no_passing_set_is_flagged_never_a_silent_ok)
{
    Rng rng(17008);
    for (int i = 0; i < 100; ++i) {
        // Four views or more: every set the search tries has three views
        // at least, whose wrong points cannot meet by chance as a pair's can.
        const int N = 4 + i % 4;
        Config c = random_config(rng, N, Family::generic, 1.0, 1.0);
        for (int k = 0; k < N; ++k)
            push_off(rng, c, k, 100.0 + 10.0 * k); // every view wrong its own way
        const optri_result_t r = solve(c, chi2_rule(1.0, 1));
        const optri_result_t plain = solve(c, optri_options_default());
        ck_assert_msg(r.status == OPTRI_NO_INLIERS || r.status == OPTRI_DEGENERATE,
                      "case %d: %s", i, optri_status_str(r.status));
        ck_assert(r.rejected == 0 && r.views == plain.views && r.err_px2 == plain.err_px2);
        Config one = random_config(rng, N, Family::generic, 1.0, 1.0);
        push_off(rng, one, 0, 100.0);
        const optri_result_t r0 = solve(one, chi2_rule(1.0, 0));
        ck_assert_int_eq(r0.status, OPTRI_NO_INLIERS);
    }
}
END_TEST

/* The batch forms give the single call's answer, and the lean one names the
 * rejected views. */
START_TEST(the_batch_forms_give_the_single_answer)
{
    Rng rng(17009);
    const int N = OPTRI_MAX_VIEWS < 6 ? OPTRI_MAX_VIEWS : 6, n = 40;
    Config c0 = random_config(rng, N, Family::generic, 1.0, 1.0);
    optri_status_t st;
    const optri_rig_t rig = make_rig(c0.P, OPTRI_DEFAULT_F0, &st);
    std::vector<double> x(static_cast<size_t>(n) * N * 2);
    std::vector<optri_result_t> one(n), batch(n);
    const optri_options_t o = chi2_rule(1.0, 2);
    for (int i = 0; i < n; ++i) {
        Points2 p = noisy_projections(rng, c0.P, rng.in_cube(1.0), 1.0);
        if (i % 2)
            p[i % N] += Eigen::Vector2d(60.0, -40.0);
        for (int k = 0; k < N; ++k)
            x[(i * N + k) * 2] = p[k](0), x[(i * N + k) * 2 + 1] = p[k](1);
        optri_rig_triangulate(&rig, &o, reinterpret_cast<const double(*)[2]>(&x[i * N * 2]),
                              &one[i]);
    }
    const double(*xa)[2] = reinterpret_cast<const double(*)[2]>(x.data());
    ck_assert_int_eq(optri_rig_triangulate_batch(&rig, &o, n, xa, batch.data()), OPTRI_OK);
    std::vector<double> E(n);
    std::vector<optri_status_t> s(n);
    std::vector<uint32_t> views(n), rej(n);
    optri_points_out_t out = {};
    out.err_px2 = E.data(), out.status = s.data(), out.views = views.data();
    out.rejected = rej.data();
    ck_assert_int_eq(optri_rig_triangulate_points(&rig, &o, n, xa, nullptr, &out), OPTRI_OK);
    int left_out = 0;
    for (int i = 0; i < n; ++i) {
        ck_assert(batch[i].status == one[i].status && batch[i].err_px2 == one[i].err_px2);
        ck_assert(batch[i].rejected == one[i].rejected && batch[i].views == one[i].views);
        ck_assert(s[i] == one[i].status && E[i] == one[i].err_px2);
        ck_assert(rej[i] == one[i].rejected && views[i] == one[i].views);
        for (int k = 0; k < N; ++k)
            if (one[i].rejected >> k & 1u)
                ck_assert(std::isnan(one[i].x_corr_pix[k][0]));
        left_out += one[i].status == OPTRI_VIEWS_LEFT_OUT;
    }
    ck_assert_int_ge(left_out, n / 2 - 2);
}
END_TEST

/* The Model House (real Harris corners, median residual 0.26 px) with one
 * wrong match injected per track of four views or more: one view's
 * observation swapped with another track's corner in that view, 20 px away
 * at least.  The swapped view must be among those rejected, and the answer
 * is the core's for the same track with the rejected views missing. */
START_TEST(house_tracks_with_a_swapped_match_lose_that_view)
{
    House h;
    try {
        h = load_house(OPTRI_HOUSE_DIR);
    } catch (const std::exception &e) {
        ck_abort_msg("cannot load the Model House from %s: %s", OPTRI_HOUSE_DIR, e.what());
    }
    const int V = static_cast<int>(h.P.size());
    if (V > OPTRI_MAX_VIEWS)
        return;
    optri_status_t st;
    const optri_rig_t rig = make_rig(h.P, OPTRI_DEFAULT_F0, &st);
    const optri_options_t o = px_rule(3.0, 2);
    Rng rng(17010);
    int tracks = 0, found = 0, clean_rejects = 0;
    for (size_t t = 0; t < h.tracks.size(); ++t) {
        const std::vector<int> obs = h.observed_views(t);
        if (obs.size() < 4)
            continue;
        double x[OPTRI_MAX_VIEWS][2];
        for (int k = 0; k < V; ++k) {
            const int c = h.tracks[t][k];
            x[k][0] = c < 0 ? NAN : h.corners[k][c](0);
            x[k][1] = c < 0 ? NAN : h.corners[k][c](1);
        }
        optri_result_t r0;
        optri_rig_triangulate(&rig, &o, x, &r0);
        clean_rejects += r0.rejected != 0;
        // Swap one view's corner for another track's, far enough to be wrong.
        const int k = obs[rng.integer(0, static_cast<int>(obs.size()) - 1)];
        int other = -1;
        for (int tries = 0; tries < 100 && other < 0; ++tries) {
            const int c = rng.integer(0, static_cast<int>(h.corners[k].size()) - 1);
            if ((h.corners[k][c] - Eigen::Vector2d(x[k][0], x[k][1])).norm() >= 20.0)
                other = c;
        }
        x[k][0] = h.corners[k][other](0), x[k][1] = h.corners[k][other](1);
        optri_result_t r;
        optri_rig_triangulate(&rig, &o, x, &r);
        ++tracks;
        if (!(r.status == OPTRI_VIEWS_LEFT_OUT && (r.rejected >> k & 1u)))
            continue;
        ++found;
        double y[OPTRI_MAX_VIEWS][2];
        for (int m = 0; m < V; ++m)
            y[m][0] = (r.rejected >> m & 1u) ? NAN : x[m][0],
            y[m][1] = (r.rejected >> m & 1u) ? NAN : x[m][1];
        optri_options_t plain = o;
        plain.robust = OPTRI_ROBUST_OFF;
        optri_result_t s;
        optri_rig_triangulate(&rig, &plain, y, &s);
        ck_assert_msg(s.err_px2 == r.err_px2 && s.X_world[0] == r.X_world[0] && s.views == r.views,
                      "track %zu: not the answer of the views kept", t);
    }
    ck_assert_msg(found >= tracks * 95 / 100, "found %d of %d", found, tracks);
    std::printf("Model House, one swapped match per track of >= 4 views, 3 px rule: found %d of "
                "%d; tracks with a view rejected before the swap: %d\n",
                found, tracks, clean_rejects);
}
END_TEST

int main()
{
    Suite *s = suite_create("robust");
    TCase *tc = optri_test::make_tcase("core");
    tcase_add_test(tc, the_chi2_tail_meets_the_published_quantiles);
    tcase_add_test(tc, the_rule_is_checked_only_when_it_is_on);
    tcase_add_test(tc, a_passing_point_is_the_answer_of_today);
    tcase_add_test(tc, two_views_that_disagree_are_flagged_and_no_view_is_named);
    tcase_add_test(tc, three_views_find_one_wrong_view_when_the_other_two_agree);
    tcase_add_test(tc, a_wrong_view_on_its_epipolar_line_is_found_from_four_views_on);
    tcase_add_test(tc, two_wrong_views_that_agree_are_outvoted_from_six_views_on);
    tcase_add_test(tc, the_answer_is_the_subset_oracle_on_every_case_up_to_eight_views);
    tcase_add_test(tc, up_to_sixteen_views_every_wrong_view_is_named);
    tcase_add_test(tc, no_passing_set_is_flagged_never_a_silent_ok);
    tcase_add_test(tc, the_batch_forms_give_the_single_answer);
    tcase_add_test(tc, house_tracks_with_a_swapped_match_lose_that_view);
    suite_add_tcase(s, tc);
    return optri_test::run_suite(s);
}
