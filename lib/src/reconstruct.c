/*
 * reconstruct.c -- eq. 40 (homogeneous least squares), the point of
 * corrected points, reprojection, Gauss-Newton refinement of X, and the
 * depth votes of cheirality (lib/doc/math.md, "The 3-D point" and
 * "Cheirality").
 */
#include "reconstruct.h"

#include <float.h>
#include <math.h>

#include "dense.h"
#include "optri/svd.h"
#include "svd_work.h"
#include "tolerances.h"

optri_status_t optri_dlt(int n, const double P[][3][4], const double x[][2], int normalize_rows,
                         double Xh[4])
{
    double A[2 * OPTRI_MAX_VIEWS][4], S[4], V[4][4], work[OPTRI_SVD_WORK(2 * OPTRI_MAX_VIEWS, 4)];
    for (int k = 0; k < n; ++k) {
        for (int c = 0; c < 4; ++c) {
            A[2 * k][c] = x[k][0] * P[k][2][c] - P[k][0][c];
            A[2 * k + 1][c] = x[k][1] * P[k][2][c] - P[k][1][c];
        }
        if (normalize_rows) {
            for (int r = 2 * k; r < 2 * k + 2; ++r) {
                double s = 0.0;
                for (int c = 0; c < 4; ++c)
                    s += A[r][c] * A[r][c];
                s = sqrt(s);
                if (s > 0.0)
                    for (int c = 0; c < 4; ++c)
                        A[r][c] /= s;
            }
        }
    }
    /* With two views A is 4x4; the SVD needs m >= 1 only, any shape works. */
    optri_status_t st = optri_svd_work(2 * n, 4, &A[0][0], NULL, S, &V[0][0], work);
    if (st < 0)
        return st;
    const double sgn = V[3][3] < 0.0 ? -1.0 : 1.0;
    for (int c = 0; c < 4; ++c)
        Xh[c] = sgn * V[c][3];
    /* If the two smallest singular values are equal (to rounding) the null
     * space is two-dimensional: the rays are one and the same line. */
    if (!(S[2] > OPTRI_DLT_TIE_ULPS * DBL_EPSILON * S[0]))
        return OPTRI_DEGENERATE;
    return st;
}

/* Row r of the eq. 40 system of one view; returns its squared length. */
static double plane_row(const double P[3][4], double u, int r, double out[4])
{
    double s = 0.0;
    for (int c = 0; c < 4; ++c) {
        out[c] = u * P[2][c] - P[r][c];
        s += out[c] * out[c];
    }
    return s;
}

double optri_intersect2(const double P0[3][4], const double C0[4], const double P1[3][4],
                        const double x0[2], const double x1[2], double Xh[4])
{
    double a[4], b[4], c[4], d[4];
    plane_row(P0, x0[0], 0, a);
    plane_row(P0, x0[1], 1, b);
    plane_row(P1, x1[0], 0, c);
    plane_row(P1, x1[1], 1, d);
    /* Ray 0: its direction D (the normals of its two planes crossed; a
     * point at infinity) and a finite anchor A on it -- the centre, or for
     * an affine camera, whose centre is that same direction, the ray's
     * point on the plane through the origin normal to it. */
    const double D[4] = {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2],
                         a[0] * b[1] - a[1] * b[0], 0.0};
    const double DD = D[0] * D[0] + D[1] * D[1] + D[2] * D[2];
    double A[4];
    const double CC = C0[0] * C0[0] + C0[1] * C0[1] + C0[2] * C0[2] + C0[3] * C0[3];
    if (C0[3] * C0[3] > 1e-24 * CC) {
        for (int k = 0; k < 4; ++k)
            A[k] = C0[k];
    } else {
        optri_null4(a, b, D, A);
    }
    /* The plane of view 1 that ray 0 crosses at the larger angle. */
    const double cD = c[0] * D[0] + c[1] * D[1] + c[2] * D[2];
    const double dD = d[0] * D[0] + d[1] * D[1] + d[2] * D[2];
    const double cn = c[0] * c[0] + c[1] * c[1] + c[2] * c[2];
    const double dn = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
    const double sc = cn * DD > 0.0 ? cD * cD / (cn * DD) : 0.0;
    const double sd = dn * DD > 0.0 ? dD * dD / (dn * DD) : 0.0;
    const double *e = sc >= sd ? c : d;
    const double eD = sc >= sd ? cD : dD, s2 = sc >= sd ? sc : sd;
    /* A sine at the rounding of the dot products (1e-14, squared) is zero:
     * ray 0 lies in both planes of ray 1 (the rays are one line) or is
     * parallel to it (they meet at infinity), and the point is not made
     * here (the caller's DLT gives the point at infinity). */
    if (!(s2 > 1e-28))
        return 0.0;
    /* X = (e.D) A - (e.A) D: on ray 0 to the rounding of A and D, whatever
     * the angle (null4(a, b, e) would carry rounding / sin(angle) into
     * every coordinate), and on e exactly. */
    const double eA = e[0] * A[0] + e[1] * A[1] + e[2] * A[2] + e[3] * A[3];
    double X[4], n = 0.0;
    for (int k = 0; k < 4; ++k) {
        X[k] = eD * A[k] - eA * D[k];
        n += X[k] * X[k];
    }
    if (!(n > 0.0))
        return 0.0;
    const double sg = (X[3] < 0.0 ? -1.0 : 1.0) / sqrt(n);
    for (int k = 0; k < 4; ++k)
        Xh[k] = sg * X[k];
    return sqrt(s2);
}

double optri_project(const double P[3][4], const double Xh[4], double x[2])
{
    double p[3];
    for (int r = 0; r < 3; ++r)
        p[r] = P[r][0] * Xh[0] + P[r][1] * Xh[1] + P[r][2] * Xh[2] + P[r][3] * Xh[3];
    x[0] = p[0] / p[2];
    x[1] = p[1] / p[2];
    return p[2];
}

double optri_reprojection_error(int n, const double P[][3][4], const double x[][2],
                                const double Xh[4])
{
    double E = 0.0, u[2];
    for (int k = 0; k < n; ++k) {
        if (optri_at_centre(P[k], Xh))
            continue; /* every ray of camera k passes through X */
        optri_project(P[k], Xh, u);
        E += (x[k][0] - u[0]) * (x[k][0] - u[0]) + (x[k][1] - u[1]) * (x[k][1] - u[1]);
    }
    return E;
}

/* |P Xh|^2 into *px and |P|^2 |Xh|^2 (Frobenius norm of P) into *scale:
 * Xh is within tau, relative, of the null space of P, i.e. of its centre,
 * when px <= tau^2 scale.  No square roots. */
static void centre_terms(const double P[3][4], const double Xh[4], double *px, double *scale)
{
    double w2 = 0.0, pp = 0.0;
    for (int r = 0; r < 3; ++r) {
        const double *q = P[r];
        const double w = q[0] * Xh[0] + q[1] * Xh[1] + q[2] * Xh[2] + q[3] * Xh[3];
        w2 += w * w;
        pp += q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3];
    }
    *px = w2;
    *scale = pp * (Xh[0] * Xh[0] + Xh[1] * Xh[1] + Xh[2] * Xh[2] + Xh[3] * Xh[3]);
}

int optri_at_centre(const double P[3][4], const double Xh[4])
{
    double px, scale;
    centre_terms(P, Xh, &px, &scale);
    return px <= OPTRI_AT_CENTRE * OPTRI_AT_CENTRE * scale;
}

int optri_near_centre(const double P[3][4], const double Xh[4])
{
    double px, scale;
    centre_terms(P, Xh, &px, &scale);
    return px <= OPTRI_NEAR_CENTRE * OPTRI_NEAR_CENTRE * scale;
}

int optri_centre_class(const double P[3][4], const double Xh[4])
{
    double px, scale;
    centre_terms(P, Xh, &px, &scale);
    if (px <= OPTRI_AT_CENTRE * OPTRI_AT_CENTRE * scale)
        return OPTRI_AT_CENTRE_OF;
    return px <= OPTRI_NEAR_CENTRE * OPTRI_NEAR_CENTRE * scale ? OPTRI_NEAR_CENTRE_OF : 0;
}

/* Reprojection residuals of X over n views, accumulated into the
 * Gauss-Newton system H = A^T A, g = A^T r; returns E = |r|^2.  H is 3x3,
 * stored with the row stride optri_cholesky_solve() takes. */
static double gauss_newton_system(int n, const double P[][3][4], const double x[][2],
                                  const double X[3], double H[3][OPTRI_CHOLESKY_MAX], double g[3])
{
    double E = 0.0;
    for (int a = 0; a < 3; ++a) {
        g[a] = 0.0;
        for (int b = 0; b < 3; ++b)
            H[a][b] = 0.0;
    }
    const double Xh[4] = {X[0], X[1], X[2], 1.0};
    for (int k = 0; k < n; ++k) {
        /* A view whose centre X sits at has no residual (every ray of it
         * passes through X) and no usable derivative: it is left out. */
        if (optri_at_centre(P[k], Xh))
            continue;
        double p[3];
        for (int r = 0; r < 3; ++r)
            p[r] = P[k][r][0] * X[0] + P[k][r][1] * X[1] + P[k][r][2] * X[2] + P[k][r][3];
        const double iw = 1.0 / p[2];
        const double u = p[0] * iw, v = p[1] * iw;
        const double ru = x[k][0] - u, rv = x[k][1] - v;
        E += ru * ru + rv * rv;
        double Ju[3], Jv[3];
        for (int c = 0; c < 3; ++c) {
            Ju[c] = (P[k][0][c] - u * P[k][2][c]) * iw;
            Jv[c] = (P[k][1][c] - v * P[k][2][c]) * iw;
        }
        for (int a = 0; a < 3; ++a) {
            g[a] += Ju[a] * ru + Jv[a] * rv;
            for (int b = 0; b <= a; ++b)
                H[a][b] += Ju[a] * Ju[b] + Jv[a] * Jv[b];
        }
    }
    for (int a = 0; a < 3; ++a)
        for (int b = a + 1; b < 3; ++b)
            H[a][b] = H[b][a];
    return E;
}

void optri_refine_point(int n, const double P[][3][4], const double x[][2], double Xh[4], double *E)
{
    /* Near infinity the inhomogeneous parametrisation breaks down; the
     * corrected points already describe such a point well. */
    const double nrm = sqrt(Xh[0] * Xh[0] + Xh[1] * Xh[1] + Xh[2] * Xh[2] + Xh[3] * Xh[3]);
    if (!(fabs(Xh[3]) > 1e-9 * nrm))
        return;
    double X[3] = {Xh[0] / Xh[3], Xh[1] / Xh[3], Xh[2] / Xh[3]};
    double Xbest[3] = {X[0], X[1], X[2]};
    double Ebest = INFINITY;
    /* Started at the corrected solution this converges quadratically and
     * usually stops at once: the predicted gain g^T H^-1 g is already below
     * rounding.  8 passes bound the work on anything else. */
    for (int it = 0; it < 8; ++it) {
        double H[3][OPTRI_CHOLESKY_MAX], g[3], d[3];
        const double Ecur = gauss_newton_system(n, P, x, X, H, g);
        if (!(Ecur < Ebest))
            break; /* the last step did not help: keep the best point */
        Ebest = Ecur;
        Xbest[0] = X[0], Xbest[1] = X[1], Xbest[2] = X[2];
        if (!optri_cholesky_solve(3, (const double(*)[OPTRI_CHOLESKY_MAX])H, g, d))
            break;
        const double gain = g[0] * d[0] + g[1] * d[1] + g[2] * d[2];
        if (!(gain > 1e-15 * Ecur))
            break;
        X[0] += d[0], X[1] += d[1], X[2] += d[2];
    }
    if (Ebest < *E) {
        Xh[0] = Xbest[0], Xh[1] = Xbest[1], Xh[2] = Xbest[2], Xh[3] = 1.0;
        *E = Ebest;
    }
}

void optri_depth_votes(int n, const double P[][3][4], const double sign[], const double Xh[4],
                       optri_depths_t *d)
{
    d->front = d->behind = d->flat = 0;
    for (int k = 0; k < n; ++k) {
        /* An affine camera (det M = 0: its last row is 0 0 0 p34) looks at
         * the world along parallel rays and puts nothing behind itself; a
         * point at a camera's centre -- where a match on its epipole puts
         * it -- has rounding for the sign of its depth.  Neither votes. */
        if (sign[k] == 0.0 || optri_at_centre(P[k], Xh))
            continue;
        const double *r = P[k][2];
        const double w = r[0] * Xh[0] + r[1] * Xh[1] + r[2] * Xh[2] + r[3] * Xh[3];
        if (!(w != 0.0) || !isfinite(w)) {
            d->flat = 1; /* on the principal plane: at infinity in that image */
            return;
        }
        /* A homogeneous point with Xh[3] < 0 is the same point as -Xh. */
        const double depth = sign[k] * w * (Xh[3] < 0.0 ? -1.0 : 1.0);
        if (depth > 0.0)
            ++d->front;
        else
            ++d->behind;
    }
}

double optri_point_of_corrected(int n, const double P[][3][4], const double C[][4],
                                const double x[][2], const double xh[][2], double Xh[4],
                                double *E_claimed)
{
    if (E_claimed) {
        double E = 0.0;
        for (int k = 0; k < n; ++k)
            E += (x[k][0] - xh[k][0]) * (x[k][0] - xh[k][0]) +
                 (x[k][1] - xh[k][1]) * (x[k][1] - xh[k][1]);
        *E_claimed = E;
    }
    /* Consistent points: any two rays meet at X.  The best-conditioned
     * pair carries the least of the points' rounding into X. */
    double best = 0.0;
    for (int i = 0; i < n; ++i)
        for (int j = i + 1; j < n; ++j) {
            double Xc[4];
            const double c = optri_intersect2(P[i], C[i], P[j], xh[i], xh[j], Xc);
            if (c > best) {
                best = c;
                for (int m = 0; m < 4; ++m)
                    Xh[m] = Xc[m];
            }
        }
    return best;
}
