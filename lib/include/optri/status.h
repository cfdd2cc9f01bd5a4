/*
 * optri/status.h -- the one status type shared by every optri function.
 *
 * 0 is success.  Negative codes are caller errors: nothing useful was
 * computed and the outputs hold NaN.  Positive codes are numerical outcomes:
 * the outputs are filled in with the best answer found, and the code says
 * why that answer deserves less trust than OPTRI_OK.
 */
#ifndef OPTRI_STATUS_H
#define OPTRI_STATUS_H

/* Marks the public API.  lib/ is compiled with hidden visibility, so a
 * shared liboptri exports these functions and nothing else: the internal
 * helpers (the headers of lib/src) cannot collide with a user's symbols or be linked
 * against by accident. */
#ifndef OPTRI_API /* a build that links the core into its own shared object \
                     may define it empty, to keep the core's symbols hidden */
#if defined(__GNUC__) || defined(__clang__)
#define OPTRI_API __attribute__((visibility("default")))
#else
#define OPTRI_API
#endif
#endif

#ifdef __cplusplus
extern "C" {
#endif

typedef enum optri_status {
    OPTRI_OK = 0,

    /* Caller errors (negative). */
    OPTRI_ERR_NULL = -1,        /* a required pointer argument is NULL            */
    OPTRI_ERR_SIZE = -2,        /* a count or size is out of range                */
    OPTRI_ERR_NONFINITE = -3,   /* an input holds NaN or Inf                      */
    OPTRI_ERR_CAMERA = -4,      /* a projection matrix is zero or rank-deficient  */
    OPTRI_ERR_OPTION = -5,      /* an option is out of range (f0 <= 0, ...)       */
    OPTRI_ERR_UNSUPPORTED = -6, /* a valid request this version cannot serve yet  */

    /* Numerical outcomes (positive): outputs are filled in. */
    OPTRI_NOT_CONVERGED = 1, /* iteration cap reached or oscillation detected  */
    OPTRI_BEHIND_CAMERA = 2, /* the point is in front of some cameras and
                                behind others (depth signs disagree)           */
    OPTRI_DEGENERATE = 3,    /* the data do not determine the point: parallel
                                rays, coincident camera centres, a point at
                                infinity, every ray on one line              */
    /* Outcomes of the outlier rule (optri_options_t.robust) only. */
    OPTRI_VIEWS_LEFT_OUT = 4, /* some views failed the rule and were left out:
                                 the point, OK otherwise, is that of the
                                 passing views (result.views, .rejected)    */
    OPTRI_NO_INLIERS = 5,     /* no set of two or more views passes the rule:
                                 the point of all the views, flagged        */
    /* The opt-in angle flag (optri_options_t.min_angle_deg) only. */
    OPTRI_SMALL_ANGLE = 6     /* asked for only (opt.min_angle_deg > 0): an
                                 otherwise ok point whose rays meet at less
                                 than that angle; X is the optimum, its
                                 first-order covariance optimistic (COLMAP's
                                 min_tri_angle).  It outranks
                                 OPTRI_VIEWS_LEFT_OUT: result.rejected still
                                 names the views the rule left out           */
} optri_status_t;

/* A short lower-case name for s, e.g. "ok", "not_converged", "bad_input"
 * style words; never NULL.  Every negative code maps to a word that names
 * the problem ("null_argument", "bad_size", "non_finite", "bad_camera",
 * "bad_option", "unsupported"); unknown codes give "unknown". */
OPTRI_API const char *optri_status_str(optri_status_t s);

#ifdef __cplusplus
}
#endif

#endif /* OPTRI_STATUS_H */
