/*
 * progress.c -- a bar redrawn in place with "\r", on one line of stderr.
 */
#include "progress.h"

#include <time.h>

#define PROGRESS_WIDTH 40
#define PROGRESS_PERIOD_S 0.1

static double now_s(void)
{
    struct timespec ts;
    if (clock_gettime(CLOCK_MONOTONIC, &ts) != 0) {
        return 0.0;
    }
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

void progress_init(progress_t *p, FILE *tty, unsigned long long total_bytes)
{
    p->fp = tty;
    p->total_bytes = total_bytes;
    p->last_draw_s = -1.0;
    p->drawn = 0;
}

static void draw(progress_t *p, unsigned long long bytes_done, long tracks_done)
{
    if (p->total_bytes > 0) {
        char bar[PROGRESS_WIDTH + 1];
        double frac = (double)bytes_done / (double)p->total_bytes;
        int i, filled;
        if (frac > 1.0) {
            frac = 1.0; /* the file grew while we read it */
        }
        filled = (int)(frac * PROGRESS_WIDTH);
        for (i = 0; i < PROGRESS_WIDTH; i++) {
            bar[i] = i < filled ? '#' : '.';
        }
        bar[PROGRESS_WIDTH] = '\0';
        fprintf(p->fp, "\roptri: [%s] %3d%%  %ld tracks", bar, (int)(100.0 * frac), tracks_done);
    } else {
        fprintf(p->fp, "\roptri: %ld tracks", tracks_done);
    }
    fflush(p->fp);
}

void progress_update(progress_t *p, unsigned long long bytes_done, long tracks_done)
{
    double t;
    if (p->fp == NULL) {
        return;
    }
    if (p->total_bytes > 0 ? p->total_bytes < PROGRESS_MIN_BYTES
                           : tracks_done < PROGRESS_MIN_TRACKS) {
        return;
    }
    t = now_s();
    if (p->drawn && t - p->last_draw_s < PROGRESS_PERIOD_S) {
        return;
    }
    p->last_draw_s = t;
    p->drawn = 1;
    draw(p, bytes_done, tracks_done);
}

void progress_finish(progress_t *p, unsigned long long bytes_done, long tracks_done)
{
    if (p->fp != NULL && p->drawn) {
        draw(p, bytes_done, tracks_done);
        /* Clear to the end of the line first: the last count may be
         * shorter than what was there. */
        fputs("\033[K\n", p->fp);
        fflush(p->fp);
        p->drawn = 0;
    }
}
