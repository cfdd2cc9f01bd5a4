/*
 * optimalN_test.cpp -- lib/src/optimalN.c, the global optimum of N views:
 * the primary solution (the paper's projection, or Newton on X), the
 * certificate, the rescue, and the report of what happened.  Oracle: the
 * independent multi-start Levenberg-Marquardt minimiser
 * (tests/support/lm_oracle.h); the paper's N-view correction (correctN.c)
 * is compared with it on the same data, both against the oracle.
 */
#include <cmath>
#include <cstdio>
#include <vector>

#include <Eigen/Dense>

#include "camera.h"
#include "correct.h"
#include "lm_oracle.h"
#include "optimalN.h"
#include "optimality.h"
#include "optri/optri.h"
#include "optri_calls.h"
#include "random.h"
#include "scenes.h"

#include "check_util.h"

using namespace optri_test;

namespace
{

struct Problem {
    Config c;
    optri_rig_t rig;
    int n;
    double x[OPTRI_MAX_VIEWS][2]; // normalised observations
};

bool make_problem(Rng &rng, int n, Family f, double lo, double hi, Problem *p)
{
    p->c = random_config(rng, n, f, lo, hi);
    p->n = n;
    optri_status_t st;
    p->rig = make_rig(p->c.P, OPTRI_DEFAULT_F0, &st);
    normalised_points(p->rig, p->c.x, p->x);
    return st == OPTRI_OK;
}

struct Optimum {
    double E_px2;
    Eigen::Vector4d Xh;
    optri_nview_report_t rep;
};

// optri_optimal_n() on the whole rig with the solver's inputs: the rig's
// tensors for the projection solvers, none for FAST.
Optimum optimal_n(const Problem &p, optri_solver_t solver)
{
    const optri_options_t opt = options(OPTRI_METHOD_OPTIMAL, solver);
    const double(*T)[3][3][3] =
        solver == OPTRI_SOLVER_FAST ? NULL : (const double(*)[3][3][3])p.rig.T;
    double X[4];
    Optimum o;
    const double E = optri_optimal_n(p.n, (const double(*)[3][4])p.rig.P,
                                     (const double(*)[4])p.rig.C, T, p.x, &opt, X, &o.rep);
    o.E_px2 = E * p.rig.f0 * p.rig.f0;
    o.Xh = Eigen::Vector4d(X[0], X[1], X[2], X[3]);
    return o;
}

} // namespace

START_TEST(the_papers_N_view_correction_agrees_with_optimalN_on_the_same_data)
{
    // The paper's stacked-constraint correction and Newton on X are two
    // routes to the same minimum: the same E, and the corrected points are
    // the projections of optimalN's point; the oracle vouches for both.
    Rng rng(1631);
    double worst_px = 0.0;
    for (int t = 0; t < 200; ++t) {
        Problem p;
        const int n = 4 + t % 5;
        ck_assert(make_problem(rng, n, Family::generic, 0.1, 2.0, &p));
        const OracleResult oracle = lm_oracle(p.c.P, p.c.x);
        const Optimum o = optimal_n(p, OPTRI_SOLVER_FAST);
        const optri_options_t opt = options(OPTRI_METHOD_OPTIMAL, OPTRI_SOLVER_PAPER);
        double xh[OPTRI_MAX_VIEWS][2];
        int it;
        ck_assert_int_eq(
            optri_correctN(n, (const double(*)[3][3][3])p.rig.T, p.x, &opt, xh, &it), OPTRI_OK);
        double E_paper = 0.0, far_px = 0.0;
        for (int k = 0; k < n; ++k) {
            E_paper += std::pow(p.x[k][0] - xh[k][0], 2) + std::pow(p.x[k][1] - xh[k][1], 2);
            const Eigen::Vector2d proj = project_h(p.c.P[k], o.Xh);
            const Eigen::Vector2d corr(xh[k][0] * p.rig.f0, xh[k][1] * p.rig.f0);
            far_px = std::fmax(far_px, (proj - corr).norm());
        }
        E_paper *= p.rig.f0 * p.rig.f0;
        ck_assert_msg(close(E_paper, o.E_px2, 1e-8, 1e-14),
                      "config %d, %d views: paper %.12g px^2, optimalN %.12g", t, n, E_paper,
                      o.E_px2);
        // Both stop when E changes by 1e-12 relative; at a minimum that
        // leaves the points free by about sqrt(1e-12 E), 1e-6 sqrt(E) px.
        ck_assert_msg(far_px < 1e-5 * (1.0 + std::sqrt(o.E_px2)),
                      "config %d: corrected points %g px from the projections (E %g px^2)", t,
                      far_px, o.E_px2);
        ck_assert_msg(close(o.E_px2, oracle.E, 1e-8, 1e-14), "config %d: %.12g, oracle %.12g", t,
                      o.E_px2, oracle.E);
        worst_px = std::fmax(worst_px, far_px);
    }
    printf("OPTIMALN paper correction vs optimalN: corrected points within %.3g px of its "
           "projections\n",
           worst_px);
}
END_TEST

START_TEST(noise_free_data_are_certified_without_a_rescue)
{
    Rng rng(1632);
    for (int t = 0; t < 90; ++t) {
        Problem p;
        ck_assert(make_problem(rng, 4 + t % 6, Family::generic, 1.0, 1.0, &p));
        normalised_points(p.rig, project_all(p.c.P, p.c.X_true), p.x);
        for (int s = 0; s < kSolverCount; ++s) {
            const Optimum o = optimal_n(p, kSolvers[s]);
            ck_assert_msg(o.rep.certified && !o.rep.rescued && o.rep.stationary,
                          "config %d, %s: certified %d rescued %d stationary %d", t,
                          solver_name(kSolvers[s]), o.rep.certified, o.rep.rescued,
                          o.rep.stationary);
            ck_assert(o.E_px2 < 1e-12);
            const Eigen::Vector3d X = o.Xh.head<3>() / o.Xh(3);
            ck_assert(close((X - p.c.X_true).norm(), 0.0, 0.0, 1e-9 * (1.0 + X.norm())));
        }
    }
}
END_TEST

START_TEST(every_solver_reaches_the_oracle_minimum_and_reports_how)
{
    // Where E has one minimum the primary is certified; in forward motion
    // and short baselines with gross noise it may not be, and the rescue
    // must still end at the oracle's minimum.  The report must hold
    // together: a certified point is stationary, a point not rescued was
    // certified, and "unsettled" follows only a beaten primary.
    Rng rng(1633);
    const Family families[] = {Family::generic, Family::forward_motion, Family::short_baseline};
    int rescued = 0, beaten = 0, total = 0;
    for (int t = 0; t < 150; ++t) {
        const Family f = families[t % 3];
        Problem p;
        if (!make_problem(rng, 4 + t % 3, f, 0.5, 20.0, &p))
            continue;
        const OracleResult oracle = lm_oracle(p.c.P, p.c.x);
        for (int s = 0; s < kSolverCount; ++s) {
            const Optimum o = optimal_n(p, kSolvers[s]);
            ++total;
            ck_assert_msg(within_gap(o.E_px2, oracle.E),
                          "%s config %d, %s: E %.12g px^2 above the oracle's %.12g",
                          family_name(f), t, solver_name(kSolvers[s]), o.E_px2, oracle.E);
            ck_assert(close(reprojection_error_h(p.c.P, p.c.x, o.Xh), o.E_px2, 1e-9, 1e-18));
            ck_assert(!o.rep.certified || o.rep.stationary);
            ck_assert(o.rep.rescued || o.rep.certified);
            ck_assert(!o.rep.unsettled || o.rep.beaten);
            ck_assert(o.rep.rescued || o.rep.candidates == 0);
            rescued += o.rep.rescued;
            beaten += o.rep.beaten;
        }
    }
    printf("OPTIMALN %d runs: %d rescued, %d primaries beaten\n", total, rescued, beaten);
    ck_assert(rescued > 0);
}
END_TEST

int main()
{
    Suite *s = suite_create("optimalN");
    TCase *tc = make_tcase("core");
    tcase_add_test(tc, the_papers_N_view_correction_agrees_with_optimalN_on_the_same_data);
    tcase_add_test(tc, noise_free_data_are_certified_without_a_rescue);
    tcase_add_test(tc, every_solver_reaches_the_oracle_minimum_and_reports_how);
    suite_add_tcase(s, tc);
    return run_suite(s);
}
