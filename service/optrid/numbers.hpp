/*
 * numbers.hpp -- the command-line number parsers of optrid and
 * optri-replay (the CLI, in C, has its own in service/optri/cli_args.c).
 *
 * Both take the whole text or nothing: "12abc", "" and " " are refused,
 * and so is a value outside [lo, hi].  Nothing is written on failure.
 */
#ifndef OPTRID_NUMBERS_HPP
#define OPTRID_NUMBERS_HPP

namespace optrid
{

/* A base-10 integer (strtoll): no fraction, no exponent; refused when it
 * overflows long long. */
bool parse_integer(const char *text, long long lo, long long hi, long long *v);

/* A finite number (strtod: "1e3" and "0.5" are numbers); NaN and Inf are
 * refused whatever the range. */
bool parse_number(const char *text, double lo, double hi, double *v);

} // namespace optrid

#endif
