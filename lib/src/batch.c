/*
 * batch.c -- n points for one rig, optionally on several threads.
 *
 * Points are independent and the rig is read-only, so the batch is split
 * into contiguous shares, one per thread, with no locking and no shared
 * writes (each thread writes only its own results).  Threads are POSIX
 * threads; without them (OPTRI_WITH_THREADS undefined) the same loop runs on
 * the calling thread.
 */
#include <stddef.h>

#include "optri/optri.h"
#include "rig_internal.h"

#ifdef OPTRI_WITH_THREADS
#include <pthread.h>
#include <unistd.h>
#endif

/* More threads than this gain nothing for a CPU-bound loop on any machine
 * optri targets, and the cap keeps the bookkeeping on the stack. */
#define OPTRI_MAX_THREADS 64

typedef struct share {
    const optri_rig_t *rig;
    const optri_options_t *opt;
    const double (*x_pix)[2];
    optri_result_t *res;
    size_t begin, end;
} share_t;

static void run_share(const share_t *s)
{
    const size_t v = (size_t)s->rig->n_views;
    for (size_t i = s->begin; i < s->end; ++i)
        optri_rig_triangulate(s->rig, s->opt, s->x_pix + i * v, &s->res[i]);
}

#ifdef OPTRI_WITH_THREADS
static void *thread_main(void *arg)
{
    run_share((const share_t *)arg);
    return NULL;
}

static int thread_count(int requested, size_t n)
{
    long t = requested;
    if (t == 0) {
        t = sysconf(_SC_NPROCESSORS_ONLN);
        if (t < 1)
            t = 1;
    }
    if (t > OPTRI_MAX_THREADS)
        t = OPTRI_MAX_THREADS;
    /* Below ~256 points per thread, starting a thread costs more than it
     * saves (a point takes ~1 us, a thread start ~20 us). */
    if ((size_t)t > n / 256 + 1)
        t = (long)(n / 256 + 1);
    return (int)t;
}
#endif

optri_status_t optri_rig_triangulate_batch(const optri_rig_t *rig, const optri_options_t *opt,
                                           size_t n, const double x_pix[][2],
                                           optri_result_t *res)
{
    if (!rig || (n > 0 && (!x_pix || !res)))
        return OPTRI_ERR_NULL;
    const optri_options_t def = optri_options_default();
    if (!opt)
        opt = &def;
    if (!optri_options_valid(opt))
        return OPTRI_ERR_OPTION;
    if (rig->n_views < 2 || rig->n_views > OPTRI_MAX_VIEWS)
        return OPTRI_ERR_SIZE;
    if (opt->method == OPTRI_METHOD_OPTIMAL && rig->n_views > 3)
        return OPTRI_ERR_UNSUPPORTED;
    share_t all = {rig, opt, x_pix, res, 0, n};
#ifdef OPTRI_WITH_THREADS
    const int t = thread_count(opt->n_threads, n);
    if (t > 1) {
        pthread_t tid[OPTRI_MAX_THREADS];
        share_t sh[OPTRI_MAX_THREADS];
        int started[OPTRI_MAX_THREADS];
        for (int k = 0; k < t; ++k) {
            sh[k] = all;
            sh[k].begin = n * (size_t)k / (size_t)t;
            sh[k].end = n * (size_t)(k + 1) / (size_t)t;
        }
        /* Share 0 runs on the calling thread.  A thread that cannot be
         * started has its share run here too: no point is ever skipped. */
        for (int k = 1; k < t; ++k)
            started[k] = pthread_create(&tid[k], NULL, thread_main, &sh[k]) == 0;
        run_share(&sh[0]);
        for (int k = 1; k < t; ++k) {
            if (started[k])
                pthread_join(tid[k], NULL);
            else
                run_share(&sh[k]);
        }
        return OPTRI_OK;
    }
#endif
    run_share(&all);
    return OPTRI_OK;
}
