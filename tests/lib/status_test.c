/*
 * status_test.c -- lib/src/status.c: optri_status_str() names every code of
 * status.h with the words the CLI, the daemon and the bindings print, and
 * never returns NULL.  In C, where a caller can pass any int as the enum
 * (defined in C, unlike in C++), so the codes outside the enum are real
 * cases here: 42, -99, INT_MIN, INT_MAX.
 */
#include <limits.h>
#include <stdlib.h>
#include <string.h>

#include <check.h>

#include "optri/status.h"

static const struct {
    optri_status_t code;
    const char *word;
} kWords[] = {
    {OPTRI_OK, "ok"},
    {OPTRI_NOT_CONVERGED, "not_converged"},
    {OPTRI_BEHIND_CAMERA, "behind_camera"},
    {OPTRI_DEGENERATE, "degenerate"},
    {OPTRI_VIEWS_LEFT_OUT, "views_left_out"},
    {OPTRI_NO_INLIERS, "no_inliers"},
    {OPTRI_SMALL_ANGLE, "small_angle"},
    {OPTRI_ERR_NULL, "null_argument"},
    {OPTRI_ERR_SIZE, "bad_size"},
    {OPTRI_ERR_NONFINITE, "non_finite"},
    {OPTRI_ERR_CAMERA, "bad_camera"},
    {OPTRI_ERR_OPTION, "bad_option"},
    {OPTRI_ERR_UNSUPPORTED, "unsupported"},
};
enum {
    kCodes = sizeof kWords / sizeof kWords[0]
};

START_TEST(every_code_has_its_documented_word)
{
    for (int i = 0; i < kCodes; ++i)
        ck_assert_str_eq(optri_status_str(kWords[i].code), kWords[i].word);
}
END_TEST

START_TEST(no_two_codes_share_a_word_and_none_is_unknown)
{
    for (int i = 0; i < kCodes; ++i) {
        ck_assert_str_ne(optri_status_str(kWords[i].code), "unknown");
        for (int j = i + 1; j < kCodes; ++j)
            ck_assert_str_ne(optri_status_str(kWords[i].code), optri_status_str(kWords[j].code));
    }
}
END_TEST

START_TEST(codes_outside_the_enum_are_unknown_never_null)
{
    const int others[] = {7, 8, -7, -8, 42, -99, INT_MIN, INT_MAX};
    for (size_t i = 0; i < sizeof others / sizeof others[0]; ++i) {
        const char *w = optri_status_str((optri_status_t)others[i]);
        ck_assert_ptr_nonnull(w);
        ck_assert_str_eq(w, "unknown");
    }
}
END_TEST

int main(void)
{
    Suite *s = suite_create("status");
    TCase *tc = tcase_create("status");
    tcase_add_test(tc, every_code_has_its_documented_word);
    tcase_add_test(tc, no_two_codes_share_a_word_and_none_is_unknown);
    tcase_add_test(tc, codes_outside_the_enum_are_unknown_never_null);
    suite_add_tcase(s, tc);
    SRunner *sr = srunner_create(s);
    srunner_run_all(sr, CK_NORMAL);
    const int failed = srunner_ntests_failed(sr);
    srunner_free(sr);
    return failed == 0 ? EXIT_SUCCESS : EXIT_FAILURE;
}
