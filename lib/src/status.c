/*
 * status.c -- names for optri_status_t.
 *
 * The words are stable: the CLI prints them, the daemon puts them in its
 * replies and the bindings put them in exception messages, so a change here
 * is a change of every one of those interfaces.
 */
#include "optri/status.h"

const char *optri_status_str(optri_status_t s)
{
    switch (s) {
    case OPTRI_OK:
        return "ok";
    case OPTRI_NOT_CONVERGED:
        return "not_converged";
    case OPTRI_BEHIND_CAMERA:
        return "behind_camera";
    case OPTRI_DEGENERATE:
        return "degenerate";
    case OPTRI_VIEWS_LEFT_OUT:
        return "views_left_out";
    case OPTRI_NO_INLIERS:
        return "no_inliers";
    case OPTRI_SMALL_ANGLE:
        return "small_angle";
    case OPTRI_ERR_NULL:
        return "null_argument";
    case OPTRI_ERR_SIZE:
        return "bad_size";
    case OPTRI_ERR_NONFINITE:
        return "non_finite";
    case OPTRI_ERR_CAMERA:
        return "bad_camera";
    case OPTRI_ERR_OPTION:
        return "bad_option";
    case OPTRI_ERR_UNSUPPORTED:
        return "unsupported";
    }
    /* Not a default label: with none, -Wswitch names any code added to the
     * enum but forgotten here.  Values outside the enum (a cast int) land
     * here. */
    return "unknown";
}
