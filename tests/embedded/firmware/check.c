/*
 * check.c -- the core's checks on an emulated Cortex-M4F (QEMU's
 * mps2-an386, semihosting), for one OPTRI_MAX_VIEWS (lib/README.md,
 * "Embedded").  Checked, against answers computed on the host
 * (make_cases.cpp writes them into m4_cases.h):
 *   - two- and three-view points (and N-view ones up to OPTRI_MAX_VIEWS),
 *     every solver: the same status as the host, the same point and error
 *     to 1e-9 relative;
 *   - the global minimum: no error above the independent multi-start
 *     oracle's by more than 1e-9 relative;
 *   - the bad-input cases, with the statuses optri.h documents.
 * Measured, and printed for run_m4_check.py (which holds them to the
 * README's budget): sizeof the structs, the deepest stack of each entry
 * point (stack painting), the emulated cycles a point, and the cost of a
 * double operation in software next to a single-precision one.
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "m4_support.h"
#include "optri/geometry.h"
#include "optri/optri.h"

typedef struct m4_host {
    int status;
    double E;
    double X[3];
} m4_host_t;

typedef struct m4_case {
    int n_views;
    const char *family;
    double P[16 * 12];
    double x[32];
    double E_oracle;
    double X_oracle[3];
    m4_host_t host[3]; /* PAPER, NORMAL, FAST */
} m4_case_t;

#include "m4_cases.h"

extern void initialise_monitor_handles(void);
extern uint32_t __stack_limit[];

static const optri_solver_t solvers[3] = {OPTRI_SOLVER_PAPER, OPTRI_SOLVER_NORMAL,
                                          OPTRI_SOLVER_FAST};
static const char *const solver_names[3] = {"paper", "normal", "fast"};

static int passed, failed;

static void check(int ok, const char *what)
{
    if (ok) {
        ++passed;
    } else {
        ++failed;
        printf("m4: FAIL %s\n", what);
    }
}

/* ---- stack painting --------------------------------------------------- */
/* Every word from below the caller's frame down to the stack's limit gets
 * the pattern; after a call, the lowest word that lost it is the deepest
 * the call went.  Interrupts are off (SysTick only counts), so nothing
 * else writes there. */
#define PAINT 0x5AA5C33Cu

static __attribute__((noinline)) void paint(void)
{
    uint32_t *p = (uint32_t *)((m4_sp() - 64) & ~(uintptr_t)3);
    while (p > __stack_limit)
        *--p = PAINT;
}

static uint32_t deepest_below(uintptr_t sp0)
{
    const uint32_t *p = __stack_limit;
    while (*p == PAINT)
        ++p;
    return (uint32_t)(sp0 - (uintptr_t)p);
}

enum {
    E_RIG_INIT,
    E_RIG_INIT_F,
    E_RIG_TRI_PAPER,
    E_RIG_TRI_NORMAL,
    E_RIG_TRI_FAST,
    E_TRIANGULATE,
    E_BATCH,
    E_POINTS,
    E_COVARIANCE,
    E_COUNT
};
static const char *const entry_names[E_COUNT] = {
    "optri_rig_init",           "optri_rig_init_fundamental", "optri_rig_triangulate/paper",
    "optri_rig_triangulate/normal", "optri_rig_triangulate/fast", "optri_triangulate",
    "optri_rig_triangulate_batch",  "optri_rig_triangulate_points", "optri_rig_covariance"};
static uint32_t stack_max[E_COUNT];

#define MEASURE(entry, call)                                                                   \
    do {                                                                                       \
        paint();                                                                               \
        const uintptr_t sp0_ = m4_sp();                                                        \
        call;                                                                                  \
        const uint32_t d_ = deepest_below(sp0_);                                               \
        if (d_ > stack_max[entry])                                                             \
            stack_max[entry] = d_;                                                             \
    } while (0)

/* ---- cycles ----------------------------------------------------------- */
/* SysTick on the processor clock, 24 bits, never interrupting.  Under
 * `-icount shift=0` QEMU's virtual time advances one nanosecond an
 * instruction, so a tick is a fixed number of instructions (40 at the
 * AN386's 25 MHz), measured here by a loop of known length: the emulated
 * cycle count is the instruction count, one cycle an instruction. */
#define SYST_CSR (*(volatile uint32_t *)0xE000E010)
#define SYST_RVR (*(volatile uint32_t *)0xE000E014)
#define SYST_CVR (*(volatile uint32_t *)0xE000E018)

static double insns_per_tick;

static uint32_t ticks(void)
{
    return SYST_CVR;
}

static uint32_t ticks_since(uint32_t t0)
{
    return (t0 - SYST_CVR) & 0xFFFFFFu;
}

static void cycles_init(void)
{
    SYST_RVR = 0xFFFFFFu;
    SYST_CVR = 0;
    SYST_CSR = 5u; /* enable, processor clock, no interrupt */
    uint32_t n = 1000000u;
    const uint32_t t0 = ticks();
    __asm__ volatile("1: subs %0, %0, #1\n\tbne 1b" : "+r"(n));
    insns_per_tick = 2.0e6 / (double)ticks_since(t0);
}

static double cycles_of(uint32_t t)
{
    return t * insns_per_tick;
}

/* What a double costs without a double FPU: the same multiply-add chain in
 * double (libgcc's __aeabi_dmul, __aeabi_dadd) and in float (vmul, vadd). */
static volatile double vd[8] = {0.51, 0.93, 0.75, 0.62, 0.88, 0.8, 0.97, 0.9};
static volatile float vf[8] = {0.51f, 0.93f, 0.75f, 0.62f, 0.88f, 0.8f, 0.97f, 0.9f};

static void soft_double_cost(void)
{
    enum { N = 20000 };
    double ad = 0.0, qd = 1.0;
    float af = 0.0f, qf = 1.0f;
    uint32_t t0 = ticks();
    for (int i = 0; i < N; ++i)
        ad = ad * vd[i & 7] + vd[(i + 1) & 7];
    const double c_dma = cycles_of(ticks_since(t0)) / N;
    t0 = ticks();
    for (int i = 0; i < N; ++i)
        af = af * vf[i & 7] + vf[(i + 1) & 7];
    const double c_fma = cycles_of(ticks_since(t0)) / N;
    t0 = ticks();
    for (int i = 0; i < N; ++i)
        qd = vd[(i >> 1) & 7] / qd; /* two steps with one v: bounded */
    const double c_ddiv = cycles_of(ticks_since(t0)) / N;
    t0 = ticks();
    for (int i = 0; i < N; ++i)
        qf = vf[(i >> 1) & 7] / qf;
    const double c_fdiv = cycles_of(ticks_since(t0)) / N;
    t0 = ticks();
    for (int i = 0; i < N; ++i)
        qd = sqrt(qd + vd[i & 7]);
    const double c_dsqrt = cycles_of(ticks_since(t0)) / N;
    t0 = ticks();
    for (int i = 0; i < N; ++i)
        qf = sqrtf(qf + vf[i & 7]);
    const double c_fsqrt = cycles_of(ticks_since(t0)) / N;
    printf("m4: cost multiply-add double %.0f float %.0f, divide double %.0f float %.0f, "
           "sqrt double %.0f float %.0f (emulated cycles a loop step; %g %g %g %g)\n",
           c_dma, c_fma, c_ddiv, c_fdiv, c_dsqrt, c_fsqrt, ad, (double)af, qd, (double)qf);
}

/* ---- the cases -------------------------------------------------------- */
static double rel(double a, double b)
{
    if (a == b)
        return 0.0;
    return fabs(a - b) / (1.0 + fabs(b));
}

static double worst_x, worst_e;
static double cycles_sum[17];
static int cycles_n[17];

static void run_case(int i, const m4_case_t *c)
{
    char what[160];
    optri_rig_t rig;
    optri_status_t st;
    const double(*P)[3][4] = (const double(*)[3][4])c->P;
    const double(*x)[2] = (const double(*)[2])c->x;
    MEASURE(E_RIG_INIT, st = optri_rig_init(&rig, c->n_views, P, OPTRI_DEFAULT_F0));
    snprintf(what, sizeof what, "case %d (%d views, %s): optri_rig_init %d", i, c->n_views,
             c->family, (int)st);
    check(st == OPTRI_OK, what);
    for (int s = 0; s < 3; ++s) {
        optri_options_t opt = optri_options_default();
        opt.solver = solvers[s];
        optri_result_t r;
        const uint32_t t0 = ticks();
        MEASURE(E_RIG_TRI_PAPER + s, st = optri_rig_triangulate(&rig, &opt, x, &r));
        const double cyc = cycles_of(ticks_since(t0));
        if (solvers[s] == OPTRI_SOLVER_FAST) {
            cycles_sum[c->n_views] += cyc;
            cycles_n[c->n_views] += 1;
        }
        const m4_host_t *h = &c->host[s];
        double dx = 0.0;
        for (int k = 0; k < 3; ++k) {
            const double d = rel(r.X_world[k], h->X[k]);
            dx = d > dx ? d : dx;
        }
        const double de = rel(r.err_px2, h->E);
        worst_x = dx > worst_x ? dx : worst_x;
        worst_e = de > worst_e ? de : worst_e;
        snprintf(what, sizeof what,
                 "case %d (%d views, %s), %s: status %d (host %d), X off %.3g, E off %.3g",
                 i, c->n_views, c->family, solver_names[s], (int)st, h->status, dx, de);
        check(st == (optri_status_t)h->status && dx <= 1e-9 && de <= 1e-9, what);
        snprintf(what, sizeof what, "case %d (%d views, %s), %s: E %.17g above the oracle's %.17g",
                 i, c->n_views, c->family, solver_names[s], r.err_px2, c->E_oracle);
        check(r.err_px2 <= c->E_oracle * (1.0 + 1e-9) + 1e-18, what);
    }
    /* The one-shot call (with each solver: its stack is the rig's and the
     * solver's) and the batch forms give the rig's answer. */
    optri_result_t a, b;
    optri_options_t opt = optri_options_default();
    optri_status_t st1, st2;
    for (int s = 0; s < 3; ++s) {
        opt.solver = solvers[s];
        MEASURE(E_TRIANGULATE, st1 = optri_triangulate(c->n_views, P, x, &opt, &a));
        (void)optri_rig_triangulate(&rig, &opt, x, &b);
        snprintf(what, sizeof what, "case %d, %s: optri_triangulate is optri_rig_triangulate", i,
                 solver_names[s]);
        check(st1 == b.status && a.err_px2 == b.err_px2 && a.X_world[0] == b.X_world[0], what);
    }
    MEASURE(E_BATCH, st2 = optri_rig_triangulate_batch(&rig, &opt, 1, x, &a));
    snprintf(what, sizeof what, "case %d: a batch of one is optri_rig_triangulate", i);
    check(st2 == OPTRI_OK && a.err_px2 == b.err_px2 && a.X_world[2] == b.X_world[2], what);
    double X[3], E, V[3][3], Vp[3][3], sig;
    optri_status_t pst;
    optri_points_out_t out;
    memset(&out, 0, sizeof out);
    out.X_world = &X;
    out.err_px2 = &E;
    out.status = &pst;
    out.covariance = &Vp;
    MEASURE(E_POINTS, st2 = optri_rig_triangulate_points(&rig, &opt, 1, x, NULL, &out));
    snprintf(what, sizeof what, "case %d: optri_rig_triangulate_points is the same", i);
    check(st2 == OPTRI_OK && E == b.err_px2 && X[1] == b.X_world[1], what);
    MEASURE(E_COVARIANCE, st2 = optri_rig_covariance(&rig, &b, 0.0, V, &sig));
    snprintf(what, sizeof what, "case %d: covariance %d", i, (int)st2);
    check(st2 == OPTRI_OK && V[0][0] == Vp[0][0] && V[2][1] == Vp[2][1], what);
}

static void run_fundamental(void)
{
    const double(*P)[3][4] = (const double(*)[3][4])m4_bad_P;
    const double(*x)[2] = (const double(*)[2])m4_bad_x;
    double F[3][3];
    optri_rig_t rig;
    optri_status_t st = optri_fundamental(P[0], P[1], F);
    check(st == OPTRI_OK, "optri_fundamental");
    MEASURE(E_RIG_INIT_F, st = optri_rig_init_fundamental(&rig, F, OPTRI_DEFAULT_F0));
    check(st == OPTRI_OK, "optri_rig_init_fundamental");
    optri_result_t r;
    st = optri_rig_triangulate(&rig, NULL, x, &r);
    check(st == OPTRI_OK && r.err_px2 < 1e-12, "a rig of F: exact images correct to themselves");
}

/* ---- bad input: the statuses optri.h documents ------------------------ */
static void run_bad_input(void)
{
    const double(*P)[3][4] = (const double(*)[3][4])m4_bad_P;
    const double(*x)[2] = (const double(*)[2])m4_bad_x;
    double Pb[OPTRI_MAX_VIEWS + 1][3][4];
    for (int k = 0; k <= OPTRI_MAX_VIEWS; ++k)
        memcpy(Pb[k], P[k % 3], sizeof Pb[k]);
    optri_rig_t rig;
    optri_result_t r;
    optri_options_t opt = optri_options_default();
    check(optri_rig_init(NULL, 2, P, 600.0) == OPTRI_ERR_NULL, "rig_init(NULL rig)");
    check(optri_rig_init(&rig, 2, NULL, 600.0) == OPTRI_ERR_NULL, "rig_init(NULL P)");
    check(optri_rig_init(&rig, 1, Pb, 600.0) == OPTRI_ERR_SIZE, "rig_init(1 view)");
    check(optri_rig_init(&rig, OPTRI_MAX_VIEWS + 1, Pb, 600.0) == OPTRI_ERR_SIZE,
          "rig_init(OPTRI_MAX_VIEWS + 1 views)");
    check(optri_rig_init(&rig, 2, P, 0.0) == OPTRI_ERR_OPTION, "rig_init(f0 = 0)");
    check(optri_rig_init(&rig, 2, P, NAN) == OPTRI_ERR_OPTION, "rig_init(f0 = NaN)");
    memcpy(Pb, P, 3 * sizeof Pb[0]);
    Pb[1][1][2] = NAN;
    check(optri_rig_init(&rig, 2, Pb, 600.0) == OPTRI_ERR_NONFINITE && rig.bad_camera == 1,
          "rig_init(NaN in camera 1)");
    memset(Pb[1], 0, sizeof Pb[1]);
    check(optri_rig_init(&rig, 2, Pb, 600.0) == OPTRI_ERR_CAMERA && rig.bad_camera == 1,
          "rig_init(zero camera 1)");
    memcpy(Pb[1], P[0], sizeof Pb[1]);
    check(optri_rig_init(&rig, 2, Pb, 600.0) == OPTRI_DEGENERATE && rig.degenerate,
          "rig_init(identical cameras) is degenerate");
    check(optri_rig_triangulate(&rig, &opt, x, &r) == OPTRI_DEGENERATE,
          "identical cameras: the point is degenerate");
    const int nv = OPTRI_MAX_VIEWS < 3 ? OPTRI_MAX_VIEWS : 3;
    check(optri_rig_init(&rig, nv, P, 600.0) == OPTRI_OK, "the good rig");
    check(optri_rig_triangulate(NULL, &opt, x, &r) == OPTRI_ERR_NULL && r.status == OPTRI_ERR_NULL &&
              isnan(r.X_world[0]),
          "rig_triangulate(NULL rig) is NaN");
    check(optri_rig_triangulate(&rig, &opt, NULL, &r) == OPTRI_ERR_NULL && isnan(r.err_px2),
          "rig_triangulate(NULL points) is NaN");
    check(optri_rig_triangulate(&rig, &opt, x, NULL) == OPTRI_ERR_NULL, "rig_triangulate(NULL res)");
    check(optri_rig_triangulate(&rig, NULL, x, &r) == OPTRI_OK &&
              fabs(r.X_world[0] - m4_bad_X[0]) < 1e-9 && fabs(r.X_world[2] - m4_bad_X[2]) < 1e-9,
          "rig_triangulate(NULL options) is the defaults, and exact");
    double xb[3][2];
    memcpy(xb, x, sizeof xb);
    xb[1][0] = INFINITY;
    check(optri_rig_triangulate(&rig, &opt, (const double(*)[2])xb, &r) == OPTRI_ERR_NONFINITE &&
              isnan(r.X_world[1]),
          "an infinite image coordinate");
    optri_options_t bad = opt;
    bad.max_iterations = 0;
    check(optri_rig_triangulate(&rig, &bad, x, &r) == OPTRI_ERR_OPTION, "max_iterations = 0");
    bad = opt;
    bad.tol = NAN;
    check(optri_rig_triangulate(&rig, &bad, x, &r) == OPTRI_ERR_OPTION, "tol = NaN");
    check(optri_rig_triangulate(&rig, &opt, (const double(*)[2])m4_parallel_x, &r) ==
              OPTRI_DEGENERATE,
          "parallel rays are degenerate");
    opt.method = OPTRI_METHOD_LINEAR;
    check(optri_rig_triangulate(&rig, &opt, (const double(*)[2])m4_parallel_x, &r) ==
              OPTRI_DEGENERATE,
          "parallel rays are degenerate, linear");
}

int main(void)
{
    initialise_monitor_handles();
    cycles_init();
    printf("m4: OPTRI_MAX_VIEWS %d, %.1f instructions a SysTick tick\n", OPTRI_MAX_VIEWS,
           insns_per_tick);
    printf("m4: sizeof optri_rig_t %u optri_result_t %u optri_options_t %u\n",
           (unsigned)sizeof(optri_rig_t), (unsigned)sizeof(optri_result_t),
           (unsigned)sizeof(optri_options_t));
    for (int i = 0; i < M4_CASE_COUNT; ++i)
        if (m4_cases[i].n_views <= OPTRI_MAX_VIEWS)
            run_case(i, &m4_cases[i]);
    run_fundamental();
    run_bad_input();
    soft_double_cost();
    printf("m4: worst relative difference from the host: X %.3g, E %.3g\n", worst_x, worst_e);
    for (int n = 2; n <= 16; ++n)
        if (cycles_n[n])
            printf("m4: cycles %d views %.0f (fast solver, mean of %d points, emulated)\n", n,
                   cycles_sum[n] / cycles_n[n], cycles_n[n]);
    for (int e = 0; e < E_COUNT; ++e)
        printf("m4: stack %s %u\n", entry_names[e], (unsigned)stack_max[e]);
    printf("m4: %d passed, %d failed\n", passed, failed);
    return failed == 0 && passed > 0 ? 0 : 1;
}
