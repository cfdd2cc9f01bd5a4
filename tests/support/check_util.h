/*
 * check_util.h -- small glue between the Check framework and the tests:
 * running a suite, test cases without Check's 4-second fork timeout, and
 * NaN-aware comparisons (every comparison is written so that NaN fails).
 */
#ifndef OPTRI_TEST_CHECK_UTIL_H
#define OPTRI_TEST_CHECK_UTIL_H

#include <cmath>
#include <cstdio>
#include <cstdlib>

// check.h defines a macro `fail` that breaks std::basic_ios::fail: every
// test includes this header (or check.h) after all C++ headers.
#include <check.h>

namespace optri_test
{

/* A test case whose timeout (used only when Check forks) is generous enough
 * for a sanitizer build. */
inline TCase *make_tcase(const char *name)
{
    TCase *tc = tcase_create(name);
    tcase_set_timeout(tc, 600.0);
    return tc;
}

/* Runs every test of s; the process exit code. */
inline int run_suite(Suite *s)
{
    // Line-buffered, so that what a test printed survives its failure even
    // when Check runs it in a child process.
    std::setvbuf(stdout, nullptr, _IOLBF, 0);
    SRunner *sr = srunner_create(s);
    srunner_run_all(sr, CK_NORMAL);
    int failed = srunner_ntests_failed(sr);
    srunner_free(sr);
    return failed == 0 ? EXIT_SUCCESS : EXIT_FAILURE;
}

/* |a - b| <= rel * max(|a|, |b|) + abs; false when either is NaN. */
inline bool close(double a, double b, double rel, double abs_tol = 0.0)
{
    double d = std::fabs(a - b);
    double m = std::fmax(std::fabs(a), std::fabs(b));
    return d <= rel * m + abs_tol;
}

/* a <= b * (1 + rel) + abs; false when either is NaN. */
inline bool not_above(double a, double b, double rel, double abs_tol = 0.0)
{
    return a <= b * (1.0 + rel) + abs_tol;
}

} // namespace optri_test

#endif
