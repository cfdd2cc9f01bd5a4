/*
 * batch.c -- n points for one rig, optionally on several threads.
 *
 * Points are independent and the rig is read-only.  Threads take blocks of
 * OPTRI_BATCH_BLOCK points from a shared counter until none are left, and
 * write only the results of their own blocks.  Taking blocks on demand,
 * rather than one fixed share each, keeps every thread busy to the end when
 * the threads do not run at the same speed: a shared or throttled core (a
 * virtual machine's), or points that cost more than others (the three-view
 * fallback).  Threads are POSIX threads; without them (OPTRI_WITH_THREADS
 * undefined) the same loop runs on the calling thread.
 */
#include <math.h>
#include <stddef.h>

#include "batch.h"
#include "covariance.h"
#include "optri/optri.h"
#include "robust.h"

#ifdef OPTRI_WITH_THREADS
#include <pthread.h>
#include <unistd.h>
#endif

typedef struct job {
    const optri_rig_t *rig;
    const optri_options_t *opt;
    optri_status_t support; /* optri_rig_supports(), checked once */
    const double (*x_pix)[2];
    const uint32_t *mask;          /* lean form: NULL, or one per point     */
    optri_result_t *res;           /* classic form, or NULL                 */
    const optri_points_out_t *out; /* lean form, or NULL                    */
    size_t n;
#ifdef OPTRI_WITH_THREADS
    pthread_mutex_t lock;
    size_t next; /* first point of the next block not yet taken */
#endif
} job_t;

/* One point into the caller's arrays. */
static void run_lean(const job_t *j, size_t i)
{
    const optri_points_out_t *o = j->out;
    const int nv = j->rig->n_views;
    optri_point_t pt;
    optri_point_robust(j->rig, j->opt, j->support, j->x_pix + i * (size_t)nv,
                            j->mask ? &j->mask[i] : NULL, &pt,
                            o->x_corr_pix ? o->x_corr_pix + i * (size_t)nv : NULL);
    if (o->X_world)
        o->X_world[i][0] = pt.X_world[0], o->X_world[i][1] = pt.X_world[1],
        o->X_world[i][2] = pt.X_world[2];
    if (o->err_px2)
        o->err_px2[i] = pt.err_px2;
    if (o->status)
        o->status[i] = pt.status;
    if (o->iterations)
        o->iterations[i] = pt.iterations;
    if (o->X_h)
        for (int c = 0; c < 4; ++c)
            o->X_h[i][c] = pt.X_h[c];
    if (o->views)
        o->views[i] = pt.views;
    if (o->rejected)
        o->rejected[i] = pt.rejected;
    if (o->angle_deg)
        o->angle_deg[i] = pt.angle_deg;
    if (o->covariance || o->sigma_px) {
        double V[3][3], sigma = NAN;
        optri_point_covariance(j->rig, pt.X_world, pt.views, pt.err_px2, pt.status,
                               j->opt->sigma_px, V, &sigma);
        if (o->covariance)
            for (int r = 0; r < 3; ++r)
                for (int c = 0; c < 3; ++c)
                    o->covariance[i][r][c] = V[r][c];
        if (o->sigma_px)
            o->sigma_px[i] = sigma;
    }
}

static void run_range(const job_t *j, size_t begin, size_t end)
{
    const size_t v = (size_t)j->rig->n_views;
    if (j->out) {
        for (size_t i = begin; i < end; ++i)
            run_lean(j, i);
        return;
    }
    for (size_t i = begin; i < end; ++i) {
        optri_point_t pt;
        optri_result_fill_nan(&j->res[i], OPTRI_OK, j->rig->n_views);
        optri_point_robust(j->rig, j->opt, j->support, j->x_pix + i * v, NULL, &pt,
                           j->res[i].x_corr_pix);
        optri_result_from_point(&pt, &j->res[i]);
    }
}

#ifdef OPTRI_WITH_THREADS
static void *thread_main(void *arg)
{
    job_t *j = (job_t *)arg;
    for (;;) {
        pthread_mutex_lock(&j->lock);
        const size_t begin = j->next;
        j->next = begin + OPTRI_BATCH_BLOCK < j->n ? begin + OPTRI_BATCH_BLOCK : j->n;
        const size_t end = j->next;
        pthread_mutex_unlock(&j->lock);
        if (begin >= end)
            return NULL;
        run_range(j, begin, end);
    }
}

#endif

int optri_batch_threads(int requested, long online_cpus, size_t n)
{
#ifndef OPTRI_WITH_THREADS
    (void)requested, (void)online_cpus, (void)n;
    return 1;
#else
    long t = requested;
    if (t == 0)
        t = online_cpus < 1 ? 1 : online_cpus;
    /* opt->n_threads is checked against OPTRI_MAX_THREADS; one per CPU is
     * capped to it. */
    if (t > OPTRI_MAX_THREADS)
        t = OPTRI_MAX_THREADS;
    /* One block per thread at least (batch.h). */
    if ((size_t)t > n / OPTRI_BATCH_BLOCK + 1)
        t = (long)(n / OPTRI_BATCH_BLOCK + 1);
    return t < 1 ? 1 : (int)t;
#endif
}

/* Both batch forms once the arguments are checked. */
static optri_status_t run(job_t *job)
{
#ifdef OPTRI_WITH_THREADS
    const int t = optri_batch_threads(job->opt->n_threads, sysconf(_SC_NPROCESSORS_ONLN), job->n);
    if (t > 1 && pthread_mutex_init(&job->lock, NULL) == 0) {
        pthread_t tid[OPTRI_MAX_THREADS];
        int started[OPTRI_MAX_THREADS];
        job->next = 0;
        for (int k = 1; k < t; ++k)
            started[k] = pthread_create(&tid[k], NULL, thread_main, job) == 0;
        /* The calling thread works too.  A thread that could not be started
         * just leaves its blocks to the others: no point is ever skipped. */
        thread_main(job);
        for (int k = 1; k < t; ++k)
            if (started[k])
                pthread_join(tid[k], NULL);
        pthread_mutex_destroy(&job->lock);
        return OPTRI_OK;
    }
#endif
    run_range(job, 0, job->n);
    return OPTRI_OK;
}

/* A rig optri_rig_init() refused: every result NaN, with its error. */
static void fill_refused(const job_t *j)
{
    const optri_rig_t *rig = j->rig;
    const int nv = rig->n_views >= 2 && rig->n_views <= OPTRI_MAX_VIEWS ? rig->n_views : 0;
    const optri_points_out_t *o = j->out;
    for (size_t i = 0; i < j->n; ++i) {
        if (j->res) {
            optri_result_fill_nan(&j->res[i], rig->failed, 0);
            continue;
        }
        optri_point_t pt;
        optri_point_fill_nan(&pt, rig->failed, nv,
                             o->x_corr_pix ? o->x_corr_pix + i * (size_t)nv : NULL);
        if (o->X_world)
            o->X_world[i][0] = o->X_world[i][1] = o->X_world[i][2] = NAN;
        if (o->err_px2)
            o->err_px2[i] = NAN;
        if (o->status)
            o->status[i] = pt.status;
        if (o->iterations)
            o->iterations[i] = 0;
        if (o->X_h)
            for (int c = 0; c < 4; ++c)
                o->X_h[i][c] = NAN;
        if (o->views)
            o->views[i] = 0;
        if (o->rejected)
            o->rejected[i] = 0;
        if (o->covariance)
            for (int r = 0; r < 3; ++r)
                for (int c = 0; c < 3; ++c)
                    o->covariance[i][r][c] = NAN;
        if (o->sigma_px)
            o->sigma_px[i] = NAN;
        if (o->angle_deg)
            o->angle_deg[i] = NAN;
    }
}

/* Both forms: check the arguments (nothing is written on a caller error,
 * except that a refused rig's results are NaN), then run. */
static optri_status_t start(const optri_rig_t *rig, const optri_options_t *opt, size_t n,
                            const double x_pix[][2], const uint32_t *mask, optri_result_t *res,
                            const optri_points_out_t *out)
{
    const optri_options_t def = optri_options_default();
    if (!opt)
        opt = &def;
    if (optri_options_check(opt) != OPTRI_OPTION_NONE)
        return OPTRI_ERR_OPTION;
    job_t job;
    /* A degenerate rig is served: every point says so in its status. */
    job.support = optri_rig_supports(rig, opt->method);
    job.rig = rig, job.opt = opt, job.x_pix = x_pix, job.mask = mask;
    job.res = res, job.out = out, job.n = n;
    if (job.support < 0 && rig->failed < 0)
        fill_refused(&job);
    if (job.support < 0)
        return job.support;
    return run(&job);
}

optri_status_t optri_rig_triangulate_batch(const optri_rig_t *rig, const optri_options_t *opt,
                                           size_t n, const double x_pix[][2], optri_result_t *res)
{
    if (!rig || (n > 0 && (!x_pix || !res)))
        return OPTRI_ERR_NULL;
    return start(rig, opt, n, x_pix, NULL, res, NULL);
}

optri_status_t optri_rig_triangulate_points(const optri_rig_t *rig, const optri_options_t *opt,
                                            size_t n, const double x_pix[][2], const uint32_t *mask,
                                            const optri_points_out_t *out)
{
    if (!rig || !out || (n > 0 && !x_pix))
        return OPTRI_ERR_NULL;
    return start(rig, opt, n, x_pix, mask, NULL, out);
}
