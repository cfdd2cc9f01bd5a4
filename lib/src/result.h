/*
 * result.h (internal) -- the views one point was seen in (a track), and
 * writing its result: the one place that turns a homogeneous point into the
 * outputs, measures what they show (finite, at infinity, depth signs) and
 * has the point's status decided from all its facts (point_status.h).
 * lib/doc/math.md, "Finishing a result".
 */
#ifndef OPTRI_SRC_RESULT_H
#define OPTRI_SRC_RESULT_H

#include "optri/optri.h"
#include "point_status.h"

#ifdef __cplusplus
extern "C" {
#endif

/*
 * The views of one point, in rig order, and what the corrections read of
 * them.  A full track (every view of the rig) points at the rig's own
 * arrays; a partial one at copies of the views it has, so that every
 * correction sees n consecutive views either way.
 */
/* Per-view storage of a track: OPTRI_MAX_VIEWS, and at least the three of
 * the three-view correction's arguments, so that a two-view build compiles
 * that path (it never runs there) without out-of-range reads. */
#define OPTRI_TRACK_VIEWS (OPTRI_MAX_VIEWS > 3 ? OPTRI_MAX_VIEWS : 3)

typedef struct optri_track {
    int n;          /* observed views, 2 .. n_views                     */
    int full;       /* every view of the rig: idx[k] == k               */
    uint32_t views; /* bit idx[k] for each k                             */
    int idx[OPTRI_TRACK_VIEWS];
    const double (*P)[3][4];            /* normalised matrices, n                 */
    const double (*C)[4];               /* centres, n                             */
    const double *depth_sign;           /* n                                      */
    double xn[OPTRI_TRACK_VIEWS][2];    /* f0-normalised observations, n  */
    double x_pix[OPTRI_TRACK_VIEWS][2]; /* the pixels, n                  */
    /* Storage behind P, C and depth_sign for a partial track. */
    double P_own[OPTRI_TRACK_VIEWS][3][4];
    double C_own[OPTRI_TRACK_VIEWS][4];
    double sign_own[OPTRI_TRACK_VIEWS];
} optri_track_t;

/*
 * Gather the track of one point: the views whose bit is set in *mask, or,
 * with mask NULL, those whose pair is not (NaN, NaN).  Returns OPTRI_OK,
 * OPTRI_ERR_NONFINITE (an observed coordinate is NaN or Inf), or
 * OPTRI_ERR_SIZE (fewer than two views, or a mask bit at or above
 * n_views).
 */
optri_status_t optri_track_gather(const optri_rig_t *rig, const double x_pix[][2],
                                  const uint32_t *mask, optri_track_t *trk);

/* How many distinct camera centres the track's views have. */
int optri_track_centres(const optri_rig_t *rig, const optri_track_t *trk);

/* What a triangulation produces for one point, whatever the output. */
typedef struct optri_point {
    double X_world[3];
    double X_h[4];
    double err_px2;
    int iterations;
    optri_status_t status;
    uint32_t views;
    uint32_t rejected; /* the views the outlier rule left out (robust.c) */
    double angle_deg; /* optri_result_t.angle_deg */
} optri_point_t;

/* NaN in every output, no iterations, no views, status st; x_corr (NULL,
 * or n_views points) NaN too. */
void optri_point_fill_nan(optri_point_t *pt, optri_status_t st, int n_views, double (*x_corr)[2]);

/*
 * Write the point Xh (homogeneous, any scale and sign) for the track:
 * X_h (unit norm, w >= 0; a point at infinity gets w = 0 and the direction
 * in front of the first camera that has a depth), X_world, err_px2 over the
 * observed views and, when x_corr is not NULL, the corrected points of all
 * rig->n_views views (NaN for views the track lacks).  The corrected points
 * are the projections of X_h -- exact in the cameras, where a correction's
 * points are exact only to the rounding of F or T -- unless X_h is near a
 * camera's centre (optri_near_centre()), where projecting divides its
 * rounding by a small depth, or the facts say the point is not determined
 * (optri_point_determined(): X_h is one point of a line): then they are xh
 * (f0-scaled, in track order: the correction that gave Xh, when it is the
 * answer), or without one, in a view whose centre X_h is at
 * (optri_at_centre()), the observation.  The status is
 * optri_point_status() of *facts (what the method found) completed with
 * what the outputs show.  pt->iterations is not written.  Returns the
 * status (also in pt->status).
 */
optri_status_t optri_point_finish(const optri_rig_t *rig, const optri_track_t *trk,
                                  const double Xh[4], const double xh[][2],
                                  const optri_point_facts_t *facts, optri_point_t *pt,
                                  double (*x_corr)[2]);

/* The classic per-point struct: NaN fill from view `from` on, and the copy
 * of a finished point into it. */
void optri_result_fill_nan(optri_result_t *res, optri_status_t st, int from);
void optri_result_from_point(const optri_point_t *pt, optri_result_t *res);

#ifdef __cplusplus
}
#endif

#endif
