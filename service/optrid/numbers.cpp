/*
 * numbers.cpp -- whole-text number parsing (see numbers.hpp).
 */
#include "numbers.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>

namespace optrid
{

bool parse_integer(const char *text, long long lo, long long hi, long long *v)
{
    char *end;
    errno = 0;
    long long x = std::strtoll(text, &end, 10);
    if (end == text || *end != '\0' || errno != 0 || x < lo || x > hi)
        return false;
    *v = x;
    return true;
}

bool parse_number(const char *text, double lo, double hi, double *v)
{
    char *end;
    double x = std::strtod(text, &end);
    /* Written so that NaN fails every comparison. */
    if (end == text || *end != '\0' || !std::isfinite(x) || !(x >= lo && x <= hi))
        return false;
    *v = x;
    return true;
}

} // namespace optrid
