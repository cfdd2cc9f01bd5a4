/*
 * track_stream.h -- the CLI's pipeline: read tracks, triangulate them with
 * the lean batch API in chunks of TRACK_STREAM_CHUNK, write one CSV row per
 * track in input order.  Memory stays bounded whatever the input size.  A
 * view a track lacks is "nan nan" or "* *" in the input and NaN in its
 * corrected columns.
 */
#ifndef OPTRI_SERVICE_TRACK_STREAM_H
#define OPTRI_SERVICE_TRACK_STREAM_H

#include <stdio.h>

#include "optri/optri.h"
#include "progress.h"

/* Tracks per batch call: big enough to make the call overhead vanish, small
 * enough (a few hundred KiB of results) to stay in cache-friendly memory. */
#define TRACK_STREAM_CHUNK 4096

typedef enum track_stream_outcome {
    TRACK_STREAM_OK = 0,
    TRACK_STREAM_READ_ERROR, /* the input could not be read: errno in stats */
    TRACK_STREAM_NO_MEMORY,  /* the chunk buffers could not be allocated */
    TRACK_STREAM_BATCH_ERROR /* the library refused a batch: stats.batch_status;
                                its rows were written as bad_input            */
} track_stream_outcome_t;

/* The status words of the CSV (csv_writer.h), as indices of by_status. */
typedef enum track_status_column {
    TRACK_OK = 0,
    TRACK_NOT_CONVERGED,
    TRACK_BEHIND_CAMERA,
    TRACK_DEGENERATE,
    TRACK_VIEWS_LEFT_OUT, /* --robust: some views failed the rule */
    TRACK_NO_INLIERS,     /* --robust: no set of two views passed */
    TRACK_SMALL_ANGLE,    /* --min-angle: ok, but the rays meet below it */
    TRACK_BAD_INPUT,      /* every caller error of the core */
    TRACK_STATUS_COLUMNS
} track_status_column_t;

typedef struct track_stream_stats {
    long tracks;                          /* rows written */
    unsigned long long bytes_read;        /* input bytes consumed */
    long by_status[TRACK_STATUS_COLUMNS]; /* rows per status word        */
    long first_bad_line;                  /* input line of the first bad_input, or 0 */
    char first_bad_reason[128];           /* why that line is bad */
    int read_errno;                       /* for TRACK_STREAM_READ_ERROR */
    optri_status_t batch_status;          /* for TRACK_STREAM_BATCH_ERROR */
} track_stream_stats_t;

/* The column of by_status that counts rows of status s. */
track_status_column_t track_stream_status_index(optri_status_t s);

/*
 * Header, then one row per track of in.  Stops at the end of in or at a read
 * error; a refused batch does not stop it.
 *
 * @param[in]  rig       from optri_rig_init(); its view count sets the
 *                       columns.
 * @param[in]  opt       options for every track (opt->sigma_px: the
 *                       covariance's sigma, 0 to estimate it per track).
 * @param[in]  covariance  non-zero: six covariance columns per row.
 * @param[in]  angle     non-zero: the angle_deg column, after them.
 * @param[in]  in, out   the points and the CSV (neither is closed).
 * @param[in]  progress  updated after every chunk.
 * @param[out] stats     counts, and the details of a failure.
 */
track_stream_outcome_t track_stream_run(const optri_rig_t *rig, const optri_options_t *opt,
                                        int covariance, int angle, FILE *in, FILE *out,
                                        progress_t *progress, track_stream_stats_t *stats);

#endif /* OPTRI_SERVICE_TRACK_STREAM_H */
