/*
 * options.c -- the options: their defaults and the one check of their
 * ranges, with the names and rules the layers put in their messages.
 */
#include <math.h>

#include "optri/optri.h"

/* Two levels, so that the macro's value is what gets quoted. */
#define OPTRI_STR2(x) #x
#define OPTRI_STR(x) OPTRI_STR2(x)

optri_options_t optri_options_default(void)
{
    optri_options_t o;
    o.method = OPTRI_METHOD_OPTIMAL;
    o.solver = OPTRI_SOLVER_FAST;
    o.max_iterations = 50;
    o.tol = 1e-12;
    o.n_threads = 1;
    o.sigma_px = 0.0;
    o.robust = OPTRI_ROBUST_OFF;
    o.robust_px = 0.0;
    /* One point in a thousand with no outlier loses a view: the issue's
     * target for false rejections is 0.2 %. */
    o.confidence = 0.999;
    /* Two: the cost of a failing 16-view point stays at 136 subset solves
     * (lib/doc/math.md, "Robust tracks"), and more than two wrong views in
     * a track is rare enough to flag. */
    o.max_rejected = 2;
    o.min_angle_deg = 0.0;
    return o;
}

optri_option_t optri_options_check(const optri_options_t *o)
{
    if (!o)
        return OPTRI_OPTION_NONE;
    if (o->method != OPTRI_METHOD_OPTIMAL && o->method != OPTRI_METHOD_LINEAR)
        return OPTRI_OPTION_METHOD;
    if (o->solver != OPTRI_SOLVER_PAPER && o->solver != OPTRI_SOLVER_NORMAL &&
        o->solver != OPTRI_SOLVER_FAST)
        return OPTRI_OPTION_SOLVER;
    if (o->max_iterations < 1 || o->max_iterations > OPTRI_MAX_ITERATIONS)
        return OPTRI_OPTION_MAX_ITERATIONS;
    if (!(o->tol >= 0.0) || !isfinite(o->tol))
        return OPTRI_OPTION_TOL;
    if (o->n_threads < 0 || o->n_threads > OPTRI_MAX_THREADS)
        return OPTRI_OPTION_N_THREADS;
    /* Written so that NaN fails. */
    if (!(o->sigma_px == 0.0 || (o->sigma_px >= OPTRI_SIGMA_MIN && o->sigma_px <= OPTRI_SIGMA_MAX)))
        return OPTRI_OPTION_SIGMA_PX;
    if (o->robust != OPTRI_ROBUST_OFF && o->robust != OPTRI_ROBUST_PX &&
        o->robust != OPTRI_ROBUST_CHI2)
        return OPTRI_OPTION_ROBUST;
    /* The rule's own fields are checked only when it is on, so that a caller
     * who never turns it on never meets them. */
    if (o->robust != OPTRI_ROBUST_OFF) {
        if (!(o->robust_px > 0.0) || !isfinite(o->robust_px))
            return OPTRI_OPTION_ROBUST_PX;
        if (o->robust == OPTRI_ROBUST_CHI2 && !(o->confidence > 0.0 && o->confidence < 1.0))
            return OPTRI_OPTION_CONFIDENCE;
        if (o->max_rejected < 0 || o->max_rejected > OPTRI_MAX_VIEWS - 2)
            return OPTRI_OPTION_MAX_REJECTED;
    }
    if (!(o->min_angle_deg >= 0.0 && o->min_angle_deg <= 180.0))
        return OPTRI_OPTION_MIN_ANGLE_DEG;
    return OPTRI_OPTION_NONE;
}

optri_option_t optri_f0_check(double f0)
{
    return f0 >= OPTRI_F0_MIN && f0 <= OPTRI_F0_MAX ? OPTRI_OPTION_NONE : OPTRI_OPTION_F0;
}

const char *optri_option_name(optri_option_t field)
{
    switch (field) {
    case OPTRI_OPTION_NONE:
        return "";
    case OPTRI_OPTION_METHOD:
        return "method";
    case OPTRI_OPTION_SOLVER:
        return "solver";
    case OPTRI_OPTION_MAX_ITERATIONS:
        return "max_iterations";
    case OPTRI_OPTION_TOL:
        return "tol";
    case OPTRI_OPTION_N_THREADS:
        return "n_threads";
    case OPTRI_OPTION_SIGMA_PX:
        return "sigma_px";
    case OPTRI_OPTION_F0:
        return "f0";
    case OPTRI_OPTION_ROBUST:
        return "robust";
    case OPTRI_OPTION_ROBUST_PX:
        return "robust_px";
    case OPTRI_OPTION_CONFIDENCE:
        return "confidence";
    case OPTRI_OPTION_MAX_REJECTED:
        return "max_rejected";
    case OPTRI_OPTION_MIN_ANGLE_DEG:
        return "min_angle_deg";
    }
    return ""; /* not a field (a cast int); -Wswitch names a forgotten one */
}

const char *optri_option_rule(optri_option_t field)
{
    switch (field) {
    case OPTRI_OPTION_NONE:
        return "";
    case OPTRI_OPTION_METHOD:
        return "must be optimal or linear";
    case OPTRI_OPTION_SOLVER:
        return "must be fast, paper or normal";
    case OPTRI_OPTION_MAX_ITERATIONS:
        return "must be a whole number from 1 to " OPTRI_STR(OPTRI_MAX_ITERATIONS);
    case OPTRI_OPTION_TOL:
        return "must be finite and >= 0";
    case OPTRI_OPTION_N_THREADS:
        return "must be a whole number from 0 to " OPTRI_STR(OPTRI_MAX_THREADS) " (0: one per CPU)";
    case OPTRI_OPTION_SIGMA_PX:
        return "must be 0 (estimated from each point's residual) or from " OPTRI_STR(
            OPTRI_SIGMA_MIN) " to " OPTRI_STR(OPTRI_SIGMA_MAX) " pixels";
    case OPTRI_OPTION_MIN_ANGLE_DEG:
        return "must be from 0 to 180 degrees (0: no flag)";
    case OPTRI_OPTION_F0:
        return "must be from " OPTRI_STR(OPTRI_F0_MIN) " to " OPTRI_STR(
            OPTRI_F0_MAX) " (about the image size in pixels)";
    case OPTRI_OPTION_ROBUST:
        return "must be off, px or chi2";
    case OPTRI_OPTION_ROBUST_PX:
        return "must be finite and > 0 when a robust rule is on (pixels)";
    case OPTRI_OPTION_CONFIDENCE:
        return "must be above 0 and below 1";
    case OPTRI_OPTION_MAX_REJECTED:
        return "must be a whole number from 0 to " OPTRI_STR(OPTRI_MAX_VIEWS) " - 2";
    }
    return "";
}
