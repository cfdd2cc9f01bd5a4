/*
 * optimalN.c -- the n-view maximum-likelihood point: primary solution,
 * certificate, rescue.
 *
 * Why a rescue.  The reprojection error of n >= 4 views can have several
 * local minima, and then any local method -- the paper's projection, or
 * Levenberg-Marquardt on X -- may stop in the wrong one.  Measured against a
 * multi-start oracle this happens almost only in forward motion (centres on
 * a line, the point within a degree of it), where Levenberg-Marquardt from
 * the linear point stops in a wrong minimum for 14 % of the points at
 * n = 4 and 35 % at n = 16.  The certificate (certify.h) proves the global
 * minimum for nearly every point in general position; where it cannot, the
 * rescue looks in the other basins.
 *
 * Where the other basins are.  Every local minimum projects close to the
 * data in every view, so it lies near the ray of every view.  Along the ray
 * of view i the error of view j is the squared distance from x_j to a
 * point moving along the epipolar line of that ray; it is smallest at the
 * foot of x_j on the line.  The points of the ray with those images, one
 * per other view, spread over the stretches between the views' principal
 * planes -- in forward motion, between the camera centres, which is where
 * the wrong basins are.  Levenberg-Marquardt from those that are local
 * minima of E along the ray (in the ray's cyclic projective order), for
 * every view's ray, reached the oracle's minimum in each of 2,400
 * forward-motion configurations (n = 4 .. 16, 300 per n); the candidates
 * of the first and last views' rays alone missed 5 % of them.
 *
 * What is then trusted.  The result is the best point found.  Whenever it
 * differs from the primary solution (the error really has several minima
 * there), a wider set is tried as well -- the linear point, every pair's
 * two-view optimum, every consecutive triplet's three-view optimum, each
 * polished -- and if any of them still improves on the rescue, the report
 * says so (report.unsettled), for the point's status (point_status.c).  In
 * the configurations above none did.
 */
#include "optimalN.h"

#include <float.h>
#include <math.h>
#include <string.h>

#include "certify.h"
#include "correct.h"
#include "dense.h"
#include "optri/geometry.h"
#include "optri/svd.h"
#include "point_lm.h"
#include "reconstruct.h"
#include "svd_work.h"
#include "tolerances.h"

/* The linear point: the eigenvector of the smallest eigenvalue of the 4x4
 * normal matrix of the unit-normalised rows of eq. 40 (the DLT of
 * optri_dlt() without its SVD: a start, polished anyway).  0 when no point
 * is defined. */
static int linear_point(int n, const double P[][3][4], const double x[][2], double Xh[4])
{
    double A[4][4] = {{0.0}}, u[4];
    for (int k = 0; k < n; ++k)
        for (int r = 0; r < 2; ++r) {
            double row[4], s = 0.0;
            for (int c = 0; c < 4; ++c) {
                row[c] = x[k][r] * P[k][2][c] - P[k][r][c];
                s += row[c] * row[c];
            }
            if (!(s > 0.0))
                continue;
            s = 1.0 / s;
            for (int i = 0; i < 4; ++i)
                for (int j = i; j < 4; ++j)
                    A[i][j] += s * row[i] * row[j];
        }
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < i; ++j)
            A[i][j] = A[j][i];
    if (!(optri_smallest_eigvec4((const double(*)[4])A, u) > 0.0)) {
        /* adj(A) = 0: rank(A) <= 2, the rays coincide or worse. */
        double w[4], V[4][4], work[OPTRI_SYMEIG_WORK(4)];
        if (optri_symeig_work(4, &A[0][0], w, &V[0][0], work) < 0 || !(w[2] > 0.0))
            return 0;
        for (int c = 0; c < 4; ++c)
            u[c] = V[c][3];
    }
    const double sg = u[3] < 0.0 ? -1.0 : 1.0;
    for (int c = 0; c < 4; ++c)
        Xh[c] = sg * u[c];
    return 1;
}

/* Polish a candidate and keep it if it is the best so far. */
static void consider(int n, const double P[][3][4], const double x[][2], const optri_options_t *opt,
                     const double Xs[4], double *Ebest, double Xbest[4], int *count)
{
    double Xc[4] = {Xs[0], Xs[1], Xs[2], Xs[3]};
    const double E = optri_lm_point(n, P, x, Xc, opt->max_iterations, opt->tol, NULL, NULL);
    ++*count;
    if (E < *Ebest) {
        *Ebest = E;
        memcpy(Xbest, Xc, sizeof Xc);
    }
}

/* The candidates along the ray of view i (see the top of the file): for
 * each other view j the point of the ray whose image in j is the foot of
 * x_j on the ray's epipolar line, polished where E along the ray has a
 * local minimum. */
static void ray_candidates(int n, const double P[][3][4], const double C[][4], const double x[][2],
                           const optri_options_t *opt, int i, double *Ebest, double Xbest[4],
                           int *count)
{
    double Xs[OPTRI_MAX_VIEWS][4], Es[OPTRI_MAX_VIEWS], th[OPTRI_MAX_VIEWS], D[4];
    /* The ray is the line through the centre C_i and the point at infinity
     * D = (M^-1 x~, 0); M^-1 up to scale is adj(M). */
    const double(*M)[4] = P[i];
    const double xi[3] = {x[i][0], x[i][1], 1.0};
    const double adj[3][3] = {
        {M[1][1] * M[2][2] - M[1][2] * M[2][1], M[0][2] * M[2][1] - M[0][1] * M[2][2],
         M[0][1] * M[1][2] - M[0][2] * M[1][1]},
        {M[1][2] * M[2][0] - M[1][0] * M[2][2], M[0][0] * M[2][2] - M[0][2] * M[2][0],
         M[0][2] * M[1][0] - M[0][0] * M[1][2]},
        {M[1][0] * M[2][1] - M[1][1] * M[2][0], M[0][1] * M[2][0] - M[0][0] * M[2][1],
         M[0][0] * M[1][1] - M[0][1] * M[1][0]}};
    double dn = 0.0;
    for (int r = 0; r < 3; ++r) {
        D[r] = adj[r][0] * xi[0] + adj[r][1] * xi[1] + adj[r][2] * xi[2];
        dn += D[r] * D[r];
    }
    if (!(dn > 0.0))
        return;
    dn = 1.0 / sqrt(dn);
    D[0] *= dn, D[1] *= dn, D[2] *= dn, D[3] = 0.0;
    int m = 0;
    for (int j = 0; j < n; ++j) {
        if (j == i)
            continue;
        /* Images of C_i (the epipole e) and of D (the ray's vanishing point
         * v) in view j span the epipolar line l = e x v. */
        double e[3], v[3];
        for (int r = 0; r < 3; ++r) {
            e[r] = P[j][r][0] * C[i][0] + P[j][r][1] * C[i][1] + P[j][r][2] * C[i][2] +
                   P[j][r][3] * C[i][3];
            v[r] = P[j][r][0] * D[0] + P[j][r][1] * D[1] + P[j][r][2] * D[2];
        }
        const double l[3] = {e[1] * v[2] - e[2] * v[1], e[2] * v[0] - e[0] * v[2],
                             e[0] * v[1] - e[1] * v[0]};
        const double ll = l[0] * l[0] + l[1] * l[1];
        /* ll = 0: the ray passes through C_j (or the line is at infinity),
         * and view j says nothing about where along the ray to look. */
        if (!(ll > 0.0))
            continue;
        const double h = (l[0] * x[j][0] + l[1] * x[j][1] + l[2]) / ll;
        const double q[3] = {x[j][0] - h * l[0], x[j][1] - h * l[1], 1.0};
        /* q ~ alpha e + beta v on the line: q x v = alpha (e x v) and
         * q x e = -beta (e x v). */
        const double qv[3] = {q[1] * v[2] - q[2] * v[1], q[2] * v[0] - q[0] * v[2],
                              q[0] * v[1] - q[1] * v[0]};
        const double qe[3] = {q[1] * e[2] - q[2] * e[1], q[2] * e[0] - q[0] * e[2],
                              q[0] * e[1] - q[1] * e[0]};
        const double alpha = qv[0] * l[0] + qv[1] * l[1] + qv[2] * l[2];
        const double beta = -(qe[0] * l[0] + qe[1] * l[1] + qe[2] * l[2]);
        double nn = 0.0;
        for (int c = 0; c < 4; ++c) {
            Xs[m][c] = alpha * C[i][c] + beta * D[c];
            nn += Xs[m][c] * Xs[m][c];
        }
        if (!(nn > 0.0) || !isfinite(nn))
            continue;
        /* The cyclic order along the projective line: the angle of
         * (alpha, beta) modulo pi. */
        th[m] = atan2(beta, alpha);
        if (th[m] < 0.0)
            th[m] += 3.14159265358979323846;
        Es[m] = optri_reprojection_error(n, P, x, Xs[m]);
        if (!(Es[m] <= DBL_MAX))
            Es[m] = INFINITY; /* NaN: the point is on a principal plane */
        ++m;
    }
    /* Insertion sort along the ray (m < 16). */
    for (int a = 1; a < m; ++a)
        for (int b = a; b > 0 && th[b - 1] > th[b]; --b) {
            double t = th[b];
            th[b] = th[b - 1], th[b - 1] = t;
            t = Es[b], Es[b] = Es[b - 1], Es[b - 1] = t;
            for (int c = 0; c < 4; ++c)
                t = Xs[b][c], Xs[b][c] = Xs[b - 1][c], Xs[b - 1][c] = t;
        }
    for (int s = 0; s < m; ++s)
        if (isfinite(Es[s]) && Es[s] <= Es[(s + m - 1) % m] && Es[s] <= Es[(s + 1) % m])
            consider(n, P, x, opt, Xs[s], Ebest, Xbest, count);
}

/* The two-view optimum of views i, j as a point. */
static int pair_point(const double P[][3][4], const double C[][4], const double x[][2], int i,
                      int j, const optri_options_t *opt, double Xh[4])
{
    double F[3][3], xp[2][2], xhp[2][2];
    int it;
    if (optri_fundamental(P[i], P[j], F) != OPTRI_OK)
        return 0;
    xp[0][0] = x[i][0], xp[0][1] = x[i][1], xp[1][0] = x[j][0], xp[1][1] = x[j][1];
    if (optri_correct2(F, NULL, (const double(*)[2])xp, opt, xhp, &it) < 0)
        return 0;
    return optri_intersect2(P[i], C[i], P[j], xhp[0], xhp[1], Xh) > 0.0;
}

/* The three-view optimum (FAST) of views i, i+1, i+2 as a point. */
static int triplet_point(const double P[][3][4], const double C[][4], const double x[][2], int i,
                         const optri_options_t *opt, double Xh[4])
{
    double T[3][3][3], xt[3][2], xht[3][2];
    optri_options_t o = *opt;
    int it;
    o.solver = OPTRI_SOLVER_FAST;
    if (optri_trifocal(P[i], P[i + 1], P[i + 2], T) != OPTRI_OK)
        return 0;
    for (int k = 0; k < 3; ++k)
        xt[k][0] = x[i + k][0], xt[k][1] = x[i + k][1];
    if (optri_correct3((const double(*)[3][3])T, (const double(*)[2])xt, &o, xht, &it) < 0)
        return 0;
    return optri_point_of_corrected(3, P + i, C + i, NULL, (const double(*)[2])xht, Xh, NULL) > 0.0;
}

/* The paper's projection (PAPER, NORMAL) as a point: corrected points,
 * their best-conditioned pair's intersection (optri_point_of_corrected()).
 * *consistent says whether the correction converged and its points were
 * the projections of one point (the stacked constraints also vanish where
 * the rays do not meet): optri_e_consistent(), the test of three views. */
static double projection_point(int n, const double P[][3][4], const double C[][4],
                               const double (*T)[3][3][3], const double x[][2],
                               const optri_options_t *opt, double Xh[4], int *iters,
                               int *consistent)
{
    double xh[OPTRI_MAX_VIEWS][2], E_corr;
    *consistent = 0;
    const optri_status_t st = optri_correctN(n, T, x, opt, xh, iters);
    if (st != OPTRI_OK && st != OPTRI_NOT_CONVERGED)
        return INFINITY; /* it could not start (or n is out of its range) */
    if (!(optri_point_of_corrected(n, P, C, x, (const double(*)[2])xh, Xh, &E_corr) > 0.0))
        return INFINITY;
    const double E = optri_reprojection_error(n, P, x, Xh);
    *consistent = st == OPTRI_OK && optri_e_consistent(E_corr, E);
    return E;
}

double optri_optimal_n(int n, const double P[][3][4], const double C[][4],
                       const double (*T)[3][3][3], const double x[][2], const optri_options_t *opt,
                       double Xh[4], optri_nview_report_t *rep)
{
    const int projection = T != NULL && n >= 4 && opt->solver != OPTRI_SOLVER_FAST;
    double E = INFINITY, Xs[4];
    int settled = 1, still = 0;
    memset(rep, 0, sizeof *rep);

    /* The primary solution. */
    if (projection) {
        int consistent;
        E = projection_point(n, P, C, T, x, opt, Xh, &rep->iterations, &consistent);
        settled = consistent;
        if (isfinite(E))
            E = optri_lm_point(n, P, x, Xh, opt->max_iterations, opt->tol, NULL, &still);
    } else if (linear_point(n, P, x, Xh)) {
        E = optri_lm_point(n, P, x, Xh, opt->max_iterations, opt->tol, &rep->iterations, &still);
    }
    rep->stationary = still;
    if (settled && still && isfinite(E) && optri_certify_global_min(n, P, x, Xh)) {
        rep->certified = 1;
        return E;
    }

    /* The rescue: the ray candidates of every view, and the linear point
     * where the primary did not start from it. */
    rep->rescued = 1;
    const double E_primary = settled ? E : INFINITY;
    if (!settled)
        E = INFINITY; /* an inconsistent projection is no answer */
    if (projection && linear_point(n, P, x, Xs))
        consider(n, P, x, opt, Xs, &E, Xh, &rep->candidates);
    for (int i = 0; i < n; ++i)
        if (C[i][3] != 0.0)
            ray_candidates(n, P, C, x, opt, i, &E, Xh, &rep->candidates);
    rep->beaten = optri_e_beaten(E_primary, E);
    if (rep->beaten) {
        const double E1 = E;
        if (!projection && linear_point(n, P, x, Xs))
            consider(n, P, x, opt, Xs, &E, Xh, &rep->candidates);
        for (int i = 0; i < n; ++i)
            for (int j = i + 1; j < n; ++j)
                if (pair_point(P, C, x, i, j, opt, Xs))
                    consider(n, P, x, opt, Xs, &E, Xh, &rep->candidates);
        for (int i = 0; i + 2 < n; ++i)
            if (triplet_point(P, C, x, i, opt, Xs))
                consider(n, P, x, opt, Xs, &E, Xh, &rep->candidates);
        rep->unsettled = optri_e_beaten(E1, E);
    }
    if (!isfinite(E))
        return E;
    /* The best point's own verdicts: is it stationary, and provably the
     * global minimum after all? */
    double Xc[4] = {Xh[0], Xh[1], Xh[2], Xh[3]};
    const double Ec = optri_lm_point(n, P, x, Xc, opt->max_iterations, opt->tol, NULL, &still);
    if (Ec < E)
        E = Ec, memcpy(Xh, Xc, sizeof Xc);
    rep->stationary = still;
    rep->certified = still && optri_certify_global_min(n, P, x, Xh);
    return E;
}
