/*
 * numbers_test.cpp -- the command-line number parsers of optrid and
 * optri-replay: the whole text or nothing, the range inclusive, nothing
 * written on failure.
 */
#include <initializer_list>
#include <limits>

#include "numbers.hpp"

#include "check_util.h"

using optrid::parse_integer;
using optrid::parse_number;

START_TEST(integers_take_the_whole_text_within_the_range)
{
    long long v = -7;
    ck_assert(parse_integer("12", 1, 12, &v) && v == 12);
    ck_assert(parse_integer("-3", -3, 0, &v) && v == -3);
    v = -7;
    for (const char *bad : {"", "12abc", "1.5", "1e3", "13", "0", "99999999999999999999"})
        ck_assert_msg(!parse_integer(bad, 1, 12, &v) && v == -7, "'%s' accepted", bad);
    ck_assert(parse_integer("-9223372036854775808", std::numeric_limits<long long>::min(),
                            std::numeric_limits<long long>::max(), &v) &&
              v == std::numeric_limits<long long>::min());
}
END_TEST

START_TEST(numbers_are_finite_whole_texts_within_the_range)
{
    double v = -7.0;
    ck_assert(parse_number("0.5", 0.0, 1.0, &v) && v == 0.5);
    ck_assert(parse_number("1e3", 0.0, 1e3, &v) && v == 1000.0);
    ck_assert(parse_number("0", 0.0, 1.0, &v) && v == 0.0);
    v = -7.0;
    for (const char *bad : {"", " ", "0.5x", "nan", "inf", "-inf", "1e400", "-0.001", "1001"})
        ck_assert_msg(!parse_number(bad, 0.0, 1e3, &v) && v == -7.0, "'%s' accepted", bad);
    ck_assert(!parse_number("inf", 0.0, std::numeric_limits<double>::infinity(), &v));
}
END_TEST

int main()
{
    Suite *s = suite_create("optrid numbers");
    TCase *tc = optri_test::make_tcase("numbers");
    tcase_add_test(tc, integers_take_the_whole_text_within_the_range);
    tcase_add_test(tc, numbers_are_finite_whole_texts_within_the_range);
    suite_add_tcase(s, tc);
    return optri_test::run_suite(s);
}
