/*
 * options_test.cpp -- lib/src/options.c: the defaults, the one range check
 * of the options (which field it names, at both edges of each range), and
 * that every entry point taking options refuses exactly what the check
 * names.
 */
#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "camera.h"
#include "optri/optri.h"
#include "optri_calls.h"

#include "check_util.h"

using namespace optri_test;

namespace
{

const double kNaN = std::numeric_limits<double>::quiet_NaN();
const double kInf = std::numeric_limits<double>::infinity();

struct Case {
    const char *what;
    optri_options_t opt;
    optri_option_t field; /* OPTRI_OPTION_NONE: valid */
};

std::vector<Case> cases()
{
    std::vector<Case> c;
    auto add = [&](const char *what, optri_option_t field, void (*edit)(optri_options_t &)) {
        optri_options_t o = optri_options_default();
        edit(o);
        c.push_back({what, o, field});
    };
    add("defaults", OPTRI_OPTION_NONE, [](optri_options_t &) {});
    add("linear", OPTRI_OPTION_NONE, [](optri_options_t &o) { o.method = OPTRI_METHOD_LINEAR; });
    add("method 2", OPTRI_OPTION_METHOD,
        [](optri_options_t &o) { o.method = static_cast<optri_method_t>(2); });
    add("method -1", OPTRI_OPTION_METHOD,
        [](optri_options_t &o) { o.method = static_cast<optri_method_t>(-1); });
    add("paper", OPTRI_OPTION_NONE, [](optri_options_t &o) { o.solver = OPTRI_SOLVER_PAPER; });
    add("solver 3", OPTRI_OPTION_SOLVER,
        [](optri_options_t &o) { o.solver = static_cast<optri_solver_t>(3); });
    add("max_iterations 1", OPTRI_OPTION_NONE, [](optri_options_t &o) { o.max_iterations = 1; });
    add("max_iterations 0", OPTRI_OPTION_MAX_ITERATIONS,
        [](optri_options_t &o) { o.max_iterations = 0; });
    add("max_iterations at the limit", OPTRI_OPTION_NONE,
        [](optri_options_t &o) { o.max_iterations = OPTRI_MAX_ITERATIONS; });
    add("max_iterations above the limit", OPTRI_OPTION_MAX_ITERATIONS,
        [](optri_options_t &o) { o.max_iterations = OPTRI_MAX_ITERATIONS + 1; });
    add("tol 0", OPTRI_OPTION_NONE, [](optri_options_t &o) { o.tol = 0.0; });
    add("tol -1e-300", OPTRI_OPTION_TOL, [](optri_options_t &o) { o.tol = -1e-300; });
    add("tol NaN", OPTRI_OPTION_TOL, [](optri_options_t &o) { o.tol = kNaN; });
    add("tol Inf", OPTRI_OPTION_TOL, [](optri_options_t &o) { o.tol = kInf; });
    add("n_threads 0", OPTRI_OPTION_NONE, [](optri_options_t &o) { o.n_threads = 0; });
    add("n_threads -1", OPTRI_OPTION_N_THREADS, [](optri_options_t &o) { o.n_threads = -1; });
    add("n_threads at the limit", OPTRI_OPTION_NONE,
        [](optri_options_t &o) { o.n_threads = OPTRI_MAX_THREADS; });
    add("n_threads above the limit", OPTRI_OPTION_N_THREADS,
        [](optri_options_t &o) { o.n_threads = OPTRI_MAX_THREADS + 1; });
    add("sigma_px 0.5", OPTRI_OPTION_NONE, [](optri_options_t &o) { o.sigma_px = 0.5; });
    add("sigma_px -1", OPTRI_OPTION_SIGMA_PX, [](optri_options_t &o) { o.sigma_px = -1.0; });
    add("sigma_px NaN", OPTRI_OPTION_SIGMA_PX, [](optri_options_t &o) { o.sigma_px = kNaN; });
    add("sigma_px Inf", OPTRI_OPTION_SIGMA_PX, [](optri_options_t &o) { o.sigma_px = kInf; });
    add("sigma_px 1e-300 (its square underflows)", OPTRI_OPTION_SIGMA_PX,
        [](optri_options_t &o) { o.sigma_px = 1e-300; });
    add("sigma_px 1e300 (its square overflows)", OPTRI_OPTION_SIGMA_PX,
        [](optri_options_t &o) { o.sigma_px = 1e300; });
    add("sigma_px just below its range", OPTRI_OPTION_SIGMA_PX,
        [](optri_options_t &o) { o.sigma_px = OPTRI_SIGMA_MIN * (1.0 - 1e-15); });
    add("sigma_px just above its range", OPTRI_OPTION_SIGMA_PX,
        [](optri_options_t &o) { o.sigma_px = OPTRI_SIGMA_MAX * (1.0 + 1e-15); });
    add("sigma_px at the bottom of its range", OPTRI_OPTION_NONE,
        [](optri_options_t &o) { o.sigma_px = OPTRI_SIGMA_MIN; });
    add("sigma_px at the top of its range", OPTRI_OPTION_NONE,
        [](optri_options_t &o) { o.sigma_px = OPTRI_SIGMA_MAX; });
    add("min_angle_deg 180", OPTRI_OPTION_NONE, [](optri_options_t &o) { o.min_angle_deg = 180; });
    add("min_angle_deg 2", OPTRI_OPTION_NONE, [](optri_options_t &o) { o.min_angle_deg = 2; });
    add("min_angle_deg -1e-300", OPTRI_OPTION_MIN_ANGLE_DEG,
        [](optri_options_t &o) { o.min_angle_deg = -1e-300; });
    add("min_angle_deg above 180", OPTRI_OPTION_MIN_ANGLE_DEG,
        [](optri_options_t &o) { o.min_angle_deg = 180.00000000001; });
    add("min_angle_deg NaN", OPTRI_OPTION_MIN_ANGLE_DEG,
        [](optri_options_t &o) { o.min_angle_deg = kNaN; });
    // Two bad fields: the first in the enum's order is named.
    add("bad solver and tol", OPTRI_OPTION_SOLVER, [](optri_options_t &o) {
        o.solver = static_cast<optri_solver_t>(9);
        o.tol = -1.0;
    });
    return c;
}

std::vector<Mat34> two_cameras()
{
    const Eigen::Vector3d up(0.0, -1.0, 0.0);
    return {look_at_camera(Intrinsics(), {0.0, 0.0, -5.0}, Eigen::Vector3d::Zero(), up),
            look_at_camera(Intrinsics(), {3.0, 0.5, -4.0}, Eigen::Vector3d::Zero(), up)};
}

} // namespace

START_TEST(defaults_are_the_documented_ones)
{
    const optri_options_t o = optri_options_default();
    ck_assert_int_eq(o.method, OPTRI_METHOD_OPTIMAL);
    ck_assert_int_eq(o.solver, OPTRI_SOLVER_FAST);
    ck_assert_int_eq(o.max_iterations, 50);
    ck_assert(o.tol == 1e-12);
    ck_assert_int_eq(o.n_threads, 1);
    ck_assert(o.sigma_px == 0.0);
    ck_assert_int_eq(optri_options_check(NULL), OPTRI_OPTION_NONE);
}
END_TEST

START_TEST(check_names_the_field_out_of_range)
{
    for (const Case &c : cases())
        ck_assert_msg(optri_options_check(&c.opt) == c.field, "%s: check says '%s', expected '%s'",
                      c.what, optri_option_name(optri_options_check(&c.opt)),
                      optri_option_name(c.field));
}
END_TEST

START_TEST(every_entry_point_refuses_exactly_what_the_check_names)
{
    optri_status_t st;
    const optri_rig_t rig = make_rig(two_cameras(), OPTRI_DEFAULT_F0, &st);
    ck_assert_int_eq(st, OPTRI_OK);
    const double x[2][2] = {{500.0, 500.0}, {480.0, 510.0}};
    for (const Case &c : cases()) {
        const optri_status_t want = c.field == OPTRI_OPTION_NONE ? OPTRI_OK : OPTRI_ERR_OPTION;
        optri_result_t r;
        const optri_status_t one = optri_rig_triangulate(&rig, &c.opt, x, &r);
        ck_assert_msg((one < 0 ? one : OPTRI_OK) == want, "%s: optri_rig_triangulate %s", c.what,
                      optri_status_str(one));
        const optri_status_t batch = optri_rig_triangulate_batch(&rig, &c.opt, 1, x, &r);
        ck_assert_msg(batch == want, "%s: batch %s", c.what, optri_status_str(batch));
    }
}
END_TEST

/* Issue 11, point 5: f0 had no upper or lower bound, and 1e15 or 1e-9 made
 * valid cameras "rank-deficient".  It now has a documented range, refused
 * by name outside it (invariance_test checks the answers at its ends). */
START_TEST(f0_outside_its_documented_range_is_refused_by_name)
{
    for (double f0 : {OPTRI_F0_MIN, 1.0, 600.0, OPTRI_F0_MAX})
        ck_assert_msg(optri_f0_check(f0) == OPTRI_OPTION_NONE, "f0 = %g", f0);
    for (double f0 : {0.0, -0.0, -600.0, kNaN, kInf, -kInf, 1e-9, 1e15, 1e-300, 1e300,
                      OPTRI_F0_MIN * (1.0 - 1e-15), OPTRI_F0_MAX * (1.0 + 1e-15)})
        ck_assert_msg(optri_f0_check(f0) == OPTRI_OPTION_F0, "f0 = %g", f0);
    ck_assert_str_eq(optri_option_name(OPTRI_OPTION_F0), "f0");
    ck_assert_msg(strstr(optri_option_rule(OPTRI_OPTION_F0), "from 1e-6 to 1e9") != NULL,
                  "rule: %s", optri_option_rule(OPTRI_OPTION_F0));
}
END_TEST

START_TEST(names_and_rules_make_a_sentence_for_every_field)
{
    const optri_option_t fields[] = {
        OPTRI_OPTION_METHOD, OPTRI_OPTION_SOLVER,    OPTRI_OPTION_MAX_ITERATIONS,
        OPTRI_OPTION_TOL,    OPTRI_OPTION_N_THREADS, OPTRI_OPTION_SIGMA_PX,
        OPTRI_OPTION_MIN_ANGLE_DEG, OPTRI_OPTION_F0};
    const char *names[] = {"method",   "solver",        "max_iterations", "tol", "n_threads",
                           "sigma_px", "min_angle_deg", "f0"};
    for (int i = 0; i < 8; ++i) {
        ck_assert_str_eq(optri_option_name(fields[i]), names[i]);
        ck_assert_msg(std::strncmp(optri_option_rule(fields[i]), "must be ", 8) == 0, "%s: '%s'",
                      names[i], optri_option_rule(fields[i]));
    }
    // The limits in the rules are the limits the check applies.
    ck_assert(std::string(optri_option_rule(OPTRI_OPTION_MAX_ITERATIONS))
                  .find(std::to_string(OPTRI_MAX_ITERATIONS)) != std::string::npos);
    ck_assert(std::string(optri_option_rule(OPTRI_OPTION_N_THREADS))
                  .find(std::to_string(OPTRI_MAX_THREADS)) != std::string::npos);
    ck_assert_str_eq(optri_option_name(OPTRI_OPTION_NONE), "");
    ck_assert_str_eq(optri_option_rule(OPTRI_OPTION_NONE), "");
}
END_TEST

int main()
{
    Suite *s = suite_create("options");
    TCase *tc = make_tcase("options");
    tcase_add_test(tc, defaults_are_the_documented_ones);
    tcase_add_test(tc, check_names_the_field_out_of_range);
    tcase_add_test(tc, every_entry_point_refuses_exactly_what_the_check_names);
    tcase_add_test(tc, f0_outside_its_documented_range_is_refused_by_name);
    tcase_add_test(tc, names_and_rules_make_a_sentence_for_every_field);
    suite_add_tcase(s, tc);
    return run_suite(s);
}
