/*
 * triangulate_exact_point.c -- the installation check's consumer.
 *
 * Built only against the installed headers and library (by CMake package and
 * by pkg-config).  It projects a known 3-D point into two and into three
 * cameras without noise and asks optri_triangulate() for it back: the
 * optimal correction has nothing to correct, so the point must come back to
 * rounding.  Exit status 0 only if both do.
 */
#include <math.h>
#include <stdio.h>

#include "optri/optri.h"

/* P = K [R | -R C]: f = 800 px, principal point (320, 240), R a roll about
 * the optical axis by the angle with cosine c and sine s (a roll keeps every
 * depth positive), centre C. */
static void make_camera(double c, double s, const double C[3], double P[3][4])
{
    const double K[3][3] = {{800.0, 0.0, 320.0}, {0.0, 800.0, 240.0}, {0.0, 0.0, 1.0}};
    const double R[3][3] = {{c, -s, 0.0}, {s, c, 0.0}, {0.0, 0.0, 1.0}};
    double Rt[3][4];
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j)
            Rt[i][j] = R[i][j];
        Rt[i][3] = -(R[i][0] * C[0] + R[i][1] * C[1] + R[i][2] * C[2]);
    }
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 4; ++j)
            P[i][j] = K[i][0] * Rt[0][j] + K[i][1] * Rt[1][j] + K[i][2] * Rt[2][j];
}

static void project(const double P[3][4], const double X[3], double x[2])
{
    double h[3];
    for (int i = 0; i < 3; ++i)
        h[i] = P[i][0] * X[0] + P[i][1] * X[1] + P[i][2] * X[2] + P[i][3];
    x[0] = h[0] / h[2];
    x[1] = h[1] / h[2];
}

/* Before C23, C does not convert double (*)[N] to const double (*)[N] by
 * itself (gcc -Wpedantic warns), so a C caller that fills its arrays at run
 * time casts them for optri's const array parameters, as here. */
#define CONST_POINTS(x) ((const double(*)[2])(x))
#define CONST_CAMERAS(P) ((const double(*)[3][4])(P))

/* 0 when n views of X give X back, else 1 (and a line saying why). */
static int check(int n_views, const double P[][3][4], const double X[3])
{
    double x[3][2];
    optri_result_t res;
    for (int k = 0; k < n_views; ++k)
        project(P[k], X, x[k]);
    const optri_status_t s = optri_triangulate(n_views, P, CONST_POINTS(x), NULL, &res);
    double err = 0.0;
    for (int i = 0; i < 3; ++i)
        err = fmax(err, fabs(res.X_world[i] - X[i]));
    /* |X| is about 5 and the image points are exact to 1e-13 px, so rounding
     * leaves ~1e-12; 1e-9 is loose enough for any correct build and far
     * tighter than any wrong one (a pixel off moves X by ~1e-2). */
    const int ok = s == OPTRI_OK && res.status == s && err <= 1e-9 && res.err_px2 <= 1e-12;
    printf("%d views: status %s, X = (%.15g, %.15g, %.15g), |dX| = %.3g, E = %.3g px^2: %s\n",
           n_views, optri_status_str(s), res.X_world[0], res.X_world[1], res.X_world[2], err,
           res.err_px2, ok ? "ok" : "WRONG");
    return ok ? 0 : 1;
}

int main(void)
{
    const double X[3] = {0.3, -0.2, 5.0};
    const double C[3][3] = {{0.0, 0.0, 0.0}, {1.0, 0.0, 0.0}, {0.0, 1.0, 0.5}};
    double P[3][3][4];
    make_camera(1.0, 0.0, C[0], P[0]);
    make_camera(0.8, 0.6, C[1], P[1]); /* the 3-4-5 angles */
    make_camera(0.8, -0.6, C[2], P[2]);
    const int failures = check(2, CONST_CAMERAS(P), X) + check(3, CONST_CAMERAS(P), X);
    return failures == 0 ? 0 : 1;
}
