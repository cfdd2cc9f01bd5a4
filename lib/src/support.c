/*
 * support.c -- what the core serves: the view counts of each method, and
 * whether a rig's geometry lets a method determine any point.
 *
 * These two functions are the only statement of those rules.  The
 * triangulation entry points act on optri_rig_supports(), and the CLI, the
 * OpenCV and the Python layers ask it (or optri_method_max_views()) instead
 * of restating a number, so that serving more views is a change here alone
 * (lib/doc/math.md, "The rig").
 */
#include <stddef.h>

#include "optri/optri.h"

int optri_method_max_views(optri_method_t method)
{
    switch (method) {
    case OPTRI_METHOD_OPTIMAL:
        /* Two-view (correct2.c), three-view (correct3.c) and n-view
         * (optimalN.c) correction. */
        return OPTRI_MAX_VIEWS;
    case OPTRI_METHOD_LINEAR:
        /* The DLT takes any number of rows. */
        return OPTRI_MAX_VIEWS;
    }
    return 0;
}

optri_status_t optri_rig_supports(const optri_rig_t *rig, optri_method_t method)
{
    if (!rig)
        return OPTRI_ERR_NULL;
    /* A rig optri_rig_init() refused is no rig. */
    if (rig->failed < 0)
        return rig->failed;
    const int max_views = optri_method_max_views(method);
    if (max_views == 0)
        return OPTRI_ERR_OPTION;
    if (rig->n_views < 2 || rig->n_views > OPTRI_MAX_VIEWS)
        return OPTRI_ERR_SIZE;
    if (rig->n_views > max_views)
        return OPTRI_ERR_UNSUPPORTED;
    /* The two- and three-view corrections need every pair of views (the
     * epipolar or trilinear constraint of coincident centres is void).  From
     * four views on, and for the DLT, two distinct centres are enough --
     * rays from one centre meet only there -- and each point is judged by
     * the centres of the views it was seen in. */
    const int per_pair = method == OPTRI_METHOD_OPTIMAL && rig->n_views <= 3;
    if (per_pair ? rig->degenerate != 0 : rig->n_centres < 2)
        return OPTRI_DEGENERATE;
    return OPTRI_OK;
}
