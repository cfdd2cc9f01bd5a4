/*
 * progress.h -- a one-line progress bar on a terminal.
 *
 * Drawn only when the caller says the stream is a terminal, and only once
 * the input is large: a known size of at least PROGRESS_MIN_BYTES, or, for a
 * stream of unknown size, once PROGRESS_MIN_TRACKS tracks have been read.
 * Below that the run takes well under a second and a bar would only flicker.
 */
#ifndef OPTRI_SERVICE_PROGRESS_H
#define OPTRI_SERVICE_PROGRESS_H

#include <stdio.h>

#define PROGRESS_MIN_BYTES (1024ULL * 1024ULL)
#define PROGRESS_MIN_TRACKS 100000L

typedef struct progress {
    FILE *fp;                       /* the terminal, or NULL: never draw */
    unsigned long long total_bytes; /* input size, 0 when unknown */
    double last_draw_s;             /* monotonic time of the last drawing */
    int drawn;                      /* the line holds a bar to erase */
} progress_t;

/*
 * @param[in] tty          where to draw, or NULL to stay silent.
 * @param[in] total_bytes  the input size, or 0 when it is not known.
 */
void progress_init(progress_t *p, FILE *tty, unsigned long long total_bytes);

/* Report progress; redraws at most ten times a second. */
void progress_update(progress_t *p, unsigned long long bytes_done, long tracks_done);

/* If a bar was drawn, draw the final count and end the line: the user
 * keeps a record of what was done. */
void progress_finish(progress_t *p, unsigned long long bytes_done, long tracks_done);

#endif /* OPTRI_SERVICE_PROGRESS_H */
