/*
 * track_stream.c -- chunked read / triangulate / write.
 *
 * A chunk holds up to TRACK_STREAM_CHUNK input tracks.  The good ones are
 * packed into the batch call's array; a flag per row remembers which rows
 * were bad, so the output can be merged back in input order with nothing
 * dropped or shifted.
 */
#include "track_stream.h"

#include <stdlib.h>
#include <string.h>

#include "csv_writer.h"
#include "record_reader.h"

track_status_column_t track_stream_status_index(optri_status_t s)
{
    switch (s) {
    case OPTRI_OK:
        return TRACK_OK;
    case OPTRI_NOT_CONVERGED:
        return TRACK_NOT_CONVERGED;
    case OPTRI_BEHIND_CAMERA:
        return TRACK_BEHIND_CAMERA;
    case OPTRI_DEGENERATE:
        return TRACK_DEGENERATE;
    case OPTRI_VIEWS_LEFT_OUT:
        return TRACK_VIEWS_LEFT_OUT;
    case OPTRI_NO_INLIERS:
        return TRACK_NO_INLIERS;
    case OPTRI_SMALL_ANGLE:
        return TRACK_SMALL_ANGLE;
    default:
        return TRACK_BAD_INPUT;
    }
}

/* Everything one chunk needs, allocated once per run.  The good tracks are
 * packed for the batch call, whose lean output writes into the arrays
 * below: nothing per track grows with the library's capacity. */
typedef struct chunk {
    record_reader_t reader;
    double (*x_pix)[2]; /* good tracks, packed: n_views points each */
    long *line;         /* their input lines, for messages */
    double (*X)[3];     /* per good track */
    double *err;
    optri_status_t *status;
    int *iterations;
    double (*x_corr)[2]; /* n_views per good track */
    double (*cov)[3][3]; /* per good track, when asked for */
    uint32_t *views;     /* per good track, with a robust rule: views used */
    uint32_t *rejected;  /* ... and views left out                       */
    double *angle;       /* per good track */
    unsigned char *good; /* per input row: 1 good, 0 bad_input */
} chunk_t;

static void chunk_free(chunk_t *c)
{
    if (c != NULL) {
        free(c->x_pix);
        free(c->line);
        free(c->X);
        free(c->err);
        free(c->status);
        free(c->iterations);
        free(c->x_corr);
        free(c->cov);
        free(c->views);
        free(c->rejected);
        free(c->angle);
        free(c->good);
        free(c);
    }
}

static chunk_t *chunk_alloc(int n_views, int covariance, int robust)
{
    const size_t n = TRACK_STREAM_CHUNK, nv = (size_t)n_views;
    chunk_t *c = calloc(1, sizeof *c);
    if (c == NULL) {
        return NULL;
    }
    c->x_pix = malloc(n * nv * sizeof *c->x_pix);
    c->line = malloc(n * sizeof *c->line);
    c->X = malloc(n * sizeof *c->X);
    c->err = malloc(n * sizeof *c->err);
    c->status = malloc(n * sizeof *c->status);
    c->iterations = malloc(n * sizeof *c->iterations);
    c->x_corr = malloc(n * nv * sizeof *c->x_corr);
    c->cov = covariance ? malloc(n * sizeof *c->cov) : NULL;
    c->views = robust ? malloc(n * sizeof *c->views) : NULL;
    c->rejected = robust ? malloc(n * sizeof *c->rejected) : NULL;
    c->angle = malloc(n * sizeof *c->angle);
    c->good = malloc(n);
    if (c->x_pix == NULL || c->line == NULL || c->X == NULL || c->err == NULL ||
        c->status == NULL || c->iterations == NULL || c->x_corr == NULL ||
        (covariance && c->cov == NULL) || (robust && (c->views == NULL || c->rejected == NULL)) ||
        c->angle == NULL || c->good == NULL) {
        chunk_free(c);
        return NULL;
    }
    return c;
}

/* Why the library refused a track that the reader took: the core decides
 * (a view the track lacks is a NaN pair; a lone NaN, or fewer than two
 * views, is an error), this only says which view. */
static void describe_refusal(optri_status_t st, const double (*x)[2], int n_views, char *buf,
                             size_t size)
{
    int k, observed = 0;
    for (k = 0; k < n_views; k++) {
        const int a = x[k][0] != x[k][0], b = x[k][1] != x[k][1];
        if (a != b && st == OPTRI_ERR_NONFINITE) {
            snprintf(buf, size,
                     "view %d has one coordinate missing (a view the track lacks is "
                     "\"nan nan\" or \"* *\")",
                     k);
            return;
        }
        observed += !a && !b;
    }
    if (st == OPTRI_ERR_SIZE) {
        snprintf(buf, size, "%d view%s observed; a track needs two", observed,
                 observed == 1 ? "" : "s");
    } else {
        snprintf(buf, size, "the library refused it: %s", optri_status_str(st));
    }
}

track_stream_outcome_t track_stream_run(const optri_rig_t *rig, const optri_options_t *opt,
                                        int covariance, int angle, FILE *in, FILE *out,
                                        progress_t *progress, track_stream_stats_t *stats)
{
    const int n_views = rig->n_views;
    const size_t n_values = 2 * (size_t)n_views;
    track_stream_outcome_t outcome = TRACK_STREAM_OK;
    const int robust = opt->robust != OPTRI_ROBUST_OFF;
    chunk_t *c = chunk_alloc(n_views, covariance, robust);
    double values[2 * OPTRI_MAX_VIEWS];
    int at_end = 0;

    memset(stats, 0, sizeof *stats);
    stats->batch_status = OPTRI_OK;
    if (c == NULL) {
        return TRACK_STREAM_NO_MEMORY;
    }
    record_reader_init(&c->reader, in, n_values);
    record_reader_allow_missing(&c->reader);
    csv_write_header(out, n_views, covariance, robust, angle);

    while (!at_end) {
        size_t n_rows = 0, n_good = 0, i, j;
        optri_status_t st = OPTRI_OK;

        while (n_rows < TRACK_STREAM_CHUNK) {
            record_t rec;
            int got = record_reader_next(&c->reader, values, &rec);
            if (got <= 0) {
                if (got < 0) {
                    stats->read_errno = c->reader.read_error;
                    outcome = TRACK_STREAM_READ_ERROR;
                }
                at_end = 1;
                break;
            }
            if (rec.status == RECORD_OK) {
                for (j = 0; j < (size_t)n_views; j++) {
                    c->x_pix[n_good * (size_t)n_views + j][0] = values[2 * j];
                    c->x_pix[n_good * (size_t)n_views + j][1] = values[2 * j + 1];
                }
                c->line[n_good] = rec.line;
                n_good++;
                c->good[n_rows] = 1;
            } else {
                c->good[n_rows] = 0;
                if (stats->first_bad_line == 0) {
                    stats->first_bad_line = rec.line;
                    record_describe(&rec, n_values, stats->first_bad_reason,
                                    sizeof stats->first_bad_reason);
                }
            }
            n_rows++;
        }

        if (n_good > 0) {
            optri_points_out_t o;
            memset(&o, 0, sizeof o);
            o.X_world = c->X;
            o.err_px2 = c->err;
            o.status = c->status;
            o.iterations = c->iterations;
            o.x_corr_pix = c->x_corr;
            o.covariance = c->cov;
            o.views = c->views; /* NULL without a rule */
            o.rejected = c->rejected;
            o.angle_deg = c->angle;
            st = optri_rig_triangulate_points(rig, opt, n_good, (const double(*)[2])c->x_pix, NULL,
                                              &o);
            if (st != OPTRI_OK) {
                /* A caller error for the whole batch (it should not happen
                 * with a valid rig): its rows become bad_input, and the run
                 * goes on so that the row count still matches the input. */
                stats->batch_status = st;
                outcome = outcome == TRACK_STREAM_OK ? TRACK_STREAM_BATCH_ERROR : outcome;
            }
        }
        for (i = 0, j = 0; i < n_rows; i++) {
            optri_status_t row_status = OPTRI_ERR_NONFINITE;
            if (c->good[i]) {
                if (st == OPTRI_OK) {
                    const uint32_t masks[2] = {robust ? c->views[j] : 0,
                                               robust ? c->rejected[j] : 0};
                    row_status = c->status[j];
                    csv_write_row(out, n_views, c->X[j], c->err[j], c->iterations[j], row_status,
                                  (const double(*)[2])(c->x_corr + j * (size_t)n_views),
                                  covariance ? (const double(*)[3])c->cov[j] : NULL,
                                  robust ? masks : NULL, angle ? &c->angle[j] : NULL);
                    if (row_status < 0 &&
                        (stats->first_bad_line == 0 || c->line[j] < stats->first_bad_line)) {
                        stats->first_bad_line = c->line[j];
                        describe_refusal(
                            row_status, (const double(*)[2])(c->x_pix + j * (size_t)n_views),
                            n_views, stats->first_bad_reason, sizeof stats->first_bad_reason);
                    }
                } else {
                    csv_write_bad_input(out, n_views, covariance, robust, angle);
                }
                j++;
            } else {
                csv_write_bad_input(out, n_views, covariance, robust, angle);
            }
            stats->by_status[track_stream_status_index(row_status)]++;
        }
        stats->tracks += (long)n_rows;
        stats->bytes_read = c->reader.bytes_read;
        progress_update(progress, c->reader.bytes_read, stats->tracks);
    }
    chunk_free(c);
    return outcome;
}
