/*
 * rig.c -- the public entry points: the camera set ("rig"), per-point and
 * batch triangulation.  This file holds the flow, not the maths: f0
 * scaling, the choice of correction (correct2.c / correct3.c), the 3-D point
 * (reconstruct.c), and the safeguards math.md asks for.
 */
#include <float.h>
#include <math.h>
#include <string.h>

#include "correct.h"
#include "optri/geometry.h"
#include "optri/optri.h"
#include "optri/svd.h"
#include "reconstruct.h"
#include "rig_internal.h"

optri_options_t optri_options_default(void)
{
    optri_options_t o;
    o.method = OPTRI_METHOD_OPTIMAL;
    o.solver = OPTRI_SOLVER_FAST;
    o.max_iterations = 50;
    o.tol = 1e-12;
    o.n_threads = 1;
    return o;
}

int optri_options_valid(const optri_options_t *o)
{
    return (o->method == OPTRI_METHOD_OPTIMAL || o->method == OPTRI_METHOD_LINEAR) &&
           (o->solver == OPTRI_SOLVER_PAPER || o->solver == OPTRI_SOLVER_NORMAL ||
            o->solver == OPTRI_SOLVER_FAST) &&
           o->max_iterations >= 1 && o->tol >= 0.0 && isfinite(o->tol) && o->n_threads >= 0;
}

/* Camera centre: the unit null vector of P (rank 3 checked by the caller). */
static void camera_centre(const double P[3][4], double C[4])
{
    /* The null vector of a 3x4 matrix is the fourth right singular vector,
     * which a thin SVD does not return; for a rank-3 P it is the vector of
     * signed 3x3 minors (the generalised cross product of the rows). */
    for (int c = 0; c < 4; ++c) {
        double M[3][3];
        for (int r = 0; r < 3; ++r)
            for (int j = 0, cc = 0; j < 4; ++j)
                if (j != c)
                    M[r][cc++] = P[r][j];
        const double d = M[0][0] * (M[1][1] * M[2][2] - M[1][2] * M[2][1]) -
                         M[0][1] * (M[1][0] * M[2][2] - M[1][2] * M[2][0]) +
                         M[0][2] * (M[1][0] * M[2][1] - M[1][1] * M[2][0]);
        C[c] = (c % 2 ? -d : d);
    }
    double s = sqrt(C[0] * C[0] + C[1] * C[1] + C[2] * C[2] + C[3] * C[3]);
    for (int c = 0; c < 4; ++c)
        C[c] /= s;
}

optri_status_t optri_rig_init(optri_rig_t *rig, int n_views, const double P_pix[][3][4], double f0)
{
    if (!rig || !P_pix)
        return OPTRI_ERR_NULL;
    memset(rig, 0, sizeof *rig);
    rig->bad_camera = -1;
    if (n_views < 2 || n_views > OPTRI_MAX_VIEWS)
        return OPTRI_ERR_SIZE;
    if (!(f0 > 0.0) || !isfinite(f0))
        return OPTRI_ERR_OPTION;
    rig->n_views = n_views;
    rig->f0 = f0;
    double(*C)[4] = rig->C;
    for (int k = 0; k < n_views; ++k) {
        double S[3];
        for (int r = 0; r < 3; ++r)
            for (int c = 0; c < 4; ++c) {
                if (!isfinite(P_pix[k][r][c])) {
                    rig->bad_camera = k;
                    return OPTRI_ERR_NONFINITE;
                }
                rig->P_pix[k][r][c] = P_pix[k][r][c];
                rig->P[k][r][c] = r < 2 ? P_pix[k][r][c] / f0 : P_pix[k][r][c];
            }
        /* Rank 3 is what makes P a camera: a rank-2 matrix maps all of space
         * onto a line.  The relative threshold is far above rounding and far
         * below any real camera (conditioning of a pixel P is ~1e-4). */
        optri_status_t st = optri_svd(3, 4, &rig->P[k][0][0], NULL, S, NULL);
        if (st < 0 || !(S[0] > 0.0) || !(S[2] > 1e-12 * S[0])) {
            rig->bad_camera = k;
            return OPTRI_ERR_CAMERA;
        }
        /* Unit Frobenius norm (= the root sum of the squared singular values)
         * keeps T and F of order one whatever the scale of the input. */
        const double fro = sqrt(S[0] * S[0] + S[1] * S[1] + S[2] * S[2]);
        for (int r = 0; r < 3; ++r)
            for (int c = 0; c < 4; ++c)
                rig->P[k][r][c] /= fro;
        const double(*M)[4] = rig->P[k];
        const double detM = M[0][0] * (M[1][1] * M[2][2] - M[1][2] * M[2][1]) -
                            M[0][1] * (M[1][0] * M[2][2] - M[1][2] * M[2][0]) +
                            M[0][2] * (M[1][0] * M[2][1] - M[1][1] * M[2][0]);
        rig->depth_sign[k] = detM > 0.0 ? 1.0 : (detM < 0.0 ? -1.0 : 0.0);
        camera_centre(rig->P[k], C[k]);
    }
    /* Coincident centres: the unit homogeneous centres agree up to sign.
     * min |C_i -+ C_j| = 2 sin(angle / 2) is accurate for small angles
     * (1 - (C_i . C_j)^2 is not); below 1e-10 the baseline is ~1e-10 of the
     * scene scale, which no measurement can resolve. */
    for (int i = 0; i < n_views; ++i)
        for (int j = i + 1; j < n_views; ++j) {
            double dm = 0.0, dp = 0.0;
            for (int c = 0; c < 4; ++c) {
                dm += (C[i][c] - C[j][c]) * (C[i][c] - C[j][c]);
                dp += (C[i][c] + C[j][c]) * (C[i][c] + C[j][c]);
            }
            if ((dm < dp ? dm : dp) < 1e-20)
                rig->degenerate = 1;
            if (C[i][3] != 0.0 && C[j][3] != 0.0) {
                double b = 0.0;
                for (int c = 0; c < 3; ++c) {
                    const double d = C[i][c] / C[i][3] - C[j][c] / C[j][3];
                    b += d * d;
                }
                if (sqrt(b) > rig->baseline)
                    rig->baseline = sqrt(b);
            }
        }
    if (n_views == 2 && optri_fundamental(rig->P[0], rig->P[1], rig->F) != OPTRI_OK)
        rig->degenerate = 1;
    if (n_views == 3 && optri_trifocal(rig->P[0], rig->P[1], rig->P[2], rig->T) != OPTRI_OK)
        rig->degenerate = 1;
    return rig->degenerate ? OPTRI_DEGENERATE : OPTRI_OK;
}

/* NaN everywhere from view `from` on (0: the whole result). */
optri_status_t optri_rig_init_fundamental(optri_rig_t *rig, const double F_pix[3][3], double f0)
{
    if (!rig || !F_pix)
        return OPTRI_ERR_NULL;
    memset(rig, 0, sizeof *rig);
    rig->bad_camera = -1;
    if (!(f0 > 0.0) || !isfinite(f0))
        return OPTRI_ERR_OPTION;
    /* F in f0-scaled units, D F D with D = diag(f0, f0, 1), where its entries
     * are of one order and the rank-2 projection is meaningful. */
    double Fn[3][3], U[3][3], S[3], V[3][3];
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) {
            if (!isfinite(F_pix[i][j]))
                return OPTRI_ERR_NONFINITE;
            Fn[i][j] = F_pix[i][j] * (i < 2 ? f0 : 1.0) * (j < 2 ? f0 : 1.0);
        }
    if (optri_svd(3, 3, &Fn[0][0], &U[0][0], S, &V[0][0]) < 0 || !(S[1] > 1e-12 * S[0]))
        return OPTRI_ERR_CAMERA;
    /* Closest rank-2 matrix (scaled to s1 = 1), and its left null vector e0:
     * the epipole of view 0. */
    double F2[3][3], e[3] = {U[0][2], U[1][2], U[2][2]};
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            F2[i][j] = (U[i][0] * V[j][0] + U[i][1] * V[j][1] * (S[1] / S[0]));
    const double ex[3][3] = {{0.0, -e[2], e[1]}, {e[2], 0.0, -e[0]}, {-e[1], e[0], 0.0}};
    double P_pix[2][3][4];
    for (int i = 0; i < 3; ++i) {
        const double d = i < 2 ? f0 : 1.0; /* back to pixels: diag(f0, f0, 1) P */
        for (int j = 0; j < 3; ++j) {
            double m = e[i] * e[j];
            for (int k = 0; k < 3; ++k)
                m += ex[i][k] * F2[k][j];
            P_pix[0][i][j] = d * m;
            P_pix[1][i][j] = d * (i == j ? 1.0 : 0.0);
        }
        P_pix[0][i][3] = d * e[i];
        P_pix[1][i][3] = 0.0;
    }
    optri_status_t st = optri_rig_init(rig, 2, (const double(*)[3][4])P_pix, f0);
    rig->projective = 1;
    return st == OPTRI_OK ? OPTRI_OK : OPTRI_ERR_CAMERA;
}

static void fill_nan(optri_result_t *res, optri_status_t st, int from)
{
    res->X_world[0] = res->X_world[1] = res->X_world[2] = NAN;
    res->X_h[0] = res->X_h[1] = res->X_h[2] = res->X_h[3] = NAN;
    for (int k = from; k < OPTRI_MAX_VIEWS; ++k)
        res->x_corr_pix[k][0] = res->x_corr_pix[k][1] = NAN;
    res->err_px2 = NAN;
    res->iterations = 0;
    res->status = st;
}

/* A point whose distance from camera 0 exceeds 1e10 baselines subtends a
 * parallax below 1e-10 rad: at infinity to working precision, the rays are
 * parallel and the depth is not determined.  (Far points that noise pushes
 * towards infinity stay well inside this: their parallax is of the order of
 * the noise, ~1e-3 rad.) */
static int at_infinity(const optri_rig_t *rig, const double Xh[4])
{
    const double *C0 = rig->C[0];
    if (C0[3] == 0.0 || !(rig->baseline > 0.0))
        return 0;
    double d2 = 0.0;
    for (int c = 0; c < 3; ++c) {
        const double d = Xh[c] * C0[3] - C0[c] * Xh[3];
        d2 += d * d;
    }
    /* |X - C0| = sqrt(d2) / |w C0[3]|, compared without dividing. */
    return fabs(Xh[3] * C0[3]) * 1e10 * rig->baseline < sqrt(d2);
}

/* Write X, its projections and the pixel error for a homogeneous point, and
 * fold the cheirality verdict into st. */
static optri_status_t finish(const optri_rig_t *rig, const double x_pix[][2], const double Xh[4],
                             optri_status_t st, optri_result_t *res)
{
    const int n = rig->n_views;
    double nrm = 0.0;
    for (int c = 0; c < 4; ++c)
        nrm += Xh[c] * Xh[c];
    nrm = (Xh[3] < 0.0 ? -1.0 : 1.0) / sqrt(nrm);
    for (int c = 0; c < 4; ++c)
        res->X_h[c] = Xh[c] * nrm;
    for (int c = 0; c < 3; ++c)
        res->X_world[c] = Xh[c] / Xh[3];
    res->err_px2 = 0.0;
    for (int k = 0; k < n; ++k) {
        optri_project(rig->P_pix[k], Xh, res->x_corr_pix[k]);
        const double du = x_pix[k][0] - res->x_corr_pix[k][0];
        const double dv = x_pix[k][1] - res->x_corr_pix[k][1];
        res->err_px2 += du * du + dv * dv;
    }
    if (st == OPTRI_OK) {
        if (!isfinite(res->err_px2))
            st = OPTRI_DEGENERATE;
        else if (rig->projective)
            ; /* a projective frame has no depth and no metric infinity */
        else if (!isfinite(res->X_world[0]) || !isfinite(res->X_world[1]) ||
                 !isfinite(res->X_world[2]) || at_infinity(rig, Xh))
            st = OPTRI_DEGENERATE;
        else
            st = optri_cheirality(n, rig->P, rig->depth_sign, Xh);
    }
    res->status = st;
    return st;
}

/* Best 3-D point for the corrected points xh (normalised): eq. 40 on the
 * corrected points, then a Gauss-Newton polish of X.  Returns E (normalised)
 * of the result, and whether the corrected points were consistent, i.e.
 * the reprojections of X: math.md warns that the trilinear iteration can
 * converge onto a spurious component of the variety where all nine F_pq
 * vanish but the rays do not meet. */
static double point_from_corrected(const optri_rig_t *rig, const double xn[][2],
                                   const double xh[][2], int settled, double Xh[4], int *consistent)
{
    const int n = rig->n_views;
    double E_corr = 0.0;
    for (int k = 0; k < n; ++k)
        E_corr += (xn[k][0] - xh[k][0]) * (xn[k][0] - xh[k][0]) +
                  (xn[k][1] - xh[k][1]) * (xn[k][1] - xh[k][1]);
    /* Consistent points: any two rays meet at X.  Use the best conditioned
     * pair, in closed form, rather than an SVD of all 2n rows. */
    double best = 0.0;
    for (int i = 0; i < n; ++i)
        for (int j = i + 1; j < n; ++j) {
            double Xc[4];
            const double cond = optri_intersect2(rig->P[i], rig->P[j], xh[i], xh[j], Xc);
            if (cond > best)
                best = cond, memcpy(Xh, Xc, sizeof Xc);
        }
    if (!(best > 0.0))
        optri_dlt(n, rig->P, xh, 1, Xh);
    double E = optri_reprojection_error(n, rig->P, xn, Xh);
    /* Consistency: the claimed E and the E of X agree to 1e-6 relative, or
     * to 1e-20 absolute (1e-14 px^2 at f0 = 600), the rounding floor of a
     * noise-free point. */
    *consistent = E <= E_corr * (1.0 + 1e-6) + 1e-20;
    /* Two consistent views with well separated rays need no polish: X lies
     * on ray 0 and on a plane of ray 1 exactly, and the epipolar constraint
     * puts the rest of x^1 on it too.  Rays within ~3 degrees (cond < 0.05:
     * forward motion, far points) leave X, and so E, less exact than the
     * 1e-9 we promise; with three views the third ray meets only to the
     * precision of the trilinear fit; and a correction that ran long or
     * hit the cap (gross outliers converge slowly) is not at its fixed
     * point.  Gauss-Newton on X restores all of these. */
    if (n > 2 || !*consistent || best < 0.05 || !settled)
        optri_refine_point(n, rig->P, xn, Xh, &E);
    return E;
}

/* Another candidate, for doubtful three-view cases: optimal correction of
 * the view pair (i, j), the point from those two, polished over all views. */
static double candidate_pair(const optri_rig_t *rig, const optri_options_t *opt,
                             const double xn[][2], int i, int j, double Xh[4])
{
    double F[3][3], xp[2][2], xhp[2][2];
    int it;
    if (optri_fundamental(rig->P[i], rig->P[j], F) != OPTRI_OK)
        return INFINITY;
    xp[0][0] = xn[i][0], xp[0][1] = xn[i][1], xp[1][0] = xn[j][0], xp[1][1] = xn[j][1];
    if (optri_correct2(F, xp, opt, xhp, &it) < 0 ||
        !(optri_intersect2(rig->P[i], rig->P[j], xhp[0], xhp[1], Xh) > 0.0))
        return INFINITY;
    double E = optri_reprojection_error(rig->n_views, rig->P, xn, Xh);
    optri_refine_point(rig->n_views, rig->P, xn, Xh, &E);
    return E;
}

/* Near forward motion -- the point within a few degrees of the line through
 * two camera centres, so that it images close to an epipole -- the
 * trilinear projection can oscillate or settle in a local minimum (math.md,
 * "Where the method needs help").  5 degrees is generous: the failures seen
 * lie within about 1 degree, and the check costs a few dot products. */
static int near_baseline(const optri_rig_t *rig, const double Xh[4])
{
    const double sin2_max = 0.0076; /* sin^2(5 deg) */
    for (int i = 0; i < rig->n_views; ++i)
        for (int j = i + 1; j < rig->n_views; ++j) {
            const double *Ci = rig->C[i], *Cj = rig->C[j];
            if (Ci[3] == 0.0 || Cj[3] == 0.0)
                continue;
            double v[3], b[3];
            for (int c = 0; c < 3; ++c) {
                v[c] = Xh[c] * Ci[3] - Ci[c] * Xh[3]; /* X - C_i, up to scale */
                b[c] = Cj[c] / Cj[3] - Ci[c] / Ci[3];
            }
            const double cx = v[1] * b[2] - v[2] * b[1], cy = v[2] * b[0] - v[0] * b[2],
                         cz = v[0] * b[1] - v[1] * b[0];
            const double vv = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
            const double bb = b[0] * b[0] + b[1] * b[1] + b[2] * b[2];
            if (cx * cx + cy * cy + cz * cz < sin2_max * vv * bb)
                return 1;
        }
    return 0;
}

static optri_status_t triangulate_optimal(const optri_rig_t *rig, const optri_options_t *opt,
                                          const double x_pix[][2], optri_result_t *res)
{
    const int n = rig->n_views;
    double xn[OPTRI_MAX_VIEWS][2], xh[OPTRI_MAX_VIEWS][2], Xh[4];
    for (int k = 0; k < n; ++k)
        xn[k][0] = x_pix[k][0] / rig->f0, xn[k][1] = x_pix[k][1] / rig->f0;
    optri_status_t st;
    int iters = 0;
    if (n == 2)
        st = optri_correct2(rig->F, (const double(*)[2])xn, opt, xh, &iters);
    else
        st = optri_correct3(rig->T, (const double(*)[2])xn, opt, xh, &iters);
    int consistent = 0;
    double E = INFINITY;
    if (st != OPTRI_DEGENERATE)
        E = point_from_corrected(rig, (const double(*)[2])xn, (const double(*)[2])xh,
                                 st == OPTRI_OK && iters <= 6, Xh, &consistent);
    if (n == 3 && (st != OPTRI_OK || !consistent || near_baseline(rig, Xh))) {
        /* The projection did not settle, or may have settled in a local
         * minimum (math.md, "Where the method needs help"): compare with the
         * linear solution and the three pair optima, each polished on all
         * three views, and keep the best.  If one of them beats the
         * projection, the projection failed: say so. */
        const double E_proj = E;
        double Xc[4];
        optri_dlt(n, rig->P, (const double(*)[2])xn, 1, Xc);
        double Ec = optri_reprojection_error(n, rig->P, (const double(*)[2])xn, Xc);
        optri_refine_point(n, rig->P, (const double(*)[2])xn, Xc, &Ec);
        if (Ec < E)
            E = Ec, memcpy(Xh, Xc, sizeof Xc);
        for (int i = 0; i < 3; ++i) {
            Ec = candidate_pair(rig, opt, (const double(*)[2])xn, i, (i + 1) % 3, Xc);
            if (Ec < E)
                E = Ec, memcpy(Xh, Xc, sizeof Xc);
        }
        /* 1e-20 (normalised) is the rounding floor of a noise-free point,
         * as in point_from_corrected(). */
        if (st == OPTRI_OK && (!consistent || E < E_proj * (1.0 - 1e-9) - 1e-20))
            st = OPTRI_NOT_CONVERGED;
    }
    if (!isfinite(E)) {
        /* Degenerate correction: report the linear point for what it is. */
        optri_dlt(n, rig->P, (const double(*)[2])xn, 1, Xh);
        st = OPTRI_DEGENERATE;
    }
    res->iterations = iters;
    return finish(rig, x_pix, Xh, st, res);
}

optri_status_t optri_rig_triangulate(const optri_rig_t *rig, const optri_options_t *opt,
                                     const double x_pix[][2], optri_result_t *res)
{
    if (!res)
        return OPTRI_ERR_NULL;
    const optri_options_t def = optri_options_default();
    if (!opt)
        opt = &def;
    if (!rig || !x_pix) {
        fill_nan(res, OPTRI_ERR_NULL, 0);
        return OPTRI_ERR_NULL;
    }
    if (!optri_options_valid(opt)) {
        fill_nan(res, OPTRI_ERR_OPTION, 0);
        return OPTRI_ERR_OPTION;
    }
    if (rig->n_views < 2 || rig->n_views > OPTRI_MAX_VIEWS) {
        fill_nan(res, OPTRI_ERR_SIZE, 0);
        return OPTRI_ERR_SIZE;
    }
    /* Views past n_views are NaN in every result; the rest is written by
     * finish() or, on bad input, here. */
    fill_nan(res, OPTRI_OK, rig->n_views);
    for (int k = 0; k < rig->n_views; ++k)
        if (!isfinite(x_pix[k][0]) || !isfinite(x_pix[k][1])) {
            fill_nan(res, OPTRI_ERR_NONFINITE, 0);
            return OPTRI_ERR_NONFINITE;
        }
    if (opt->method == OPTRI_METHOD_LINEAR) {
        double Xh[4];
        optri_status_t st = optri_dlt(rig->n_views, rig->P_pix, x_pix, 0, Xh);
        if (rig->degenerate)
            st = OPTRI_DEGENERATE;
        return finish(rig, x_pix, Xh, st < 0 ? OPTRI_DEGENERATE : st, res);
    }
    if (rig->n_views > 3) {
        res->status = OPTRI_ERR_UNSUPPORTED;
        return OPTRI_ERR_UNSUPPORTED;
    }
    if (rig->degenerate) {
        double Xh[4];
        optri_dlt(rig->n_views, rig->P_pix, x_pix, 0, Xh);
        return finish(rig, x_pix, Xh, OPTRI_DEGENERATE, res);
    }
    return triangulate_optimal(rig, opt, x_pix, res);
}

optri_status_t optri_triangulate(int n_views, const double P_pix[][3][4], const double x_pix[][2],
                                 const optri_options_t *opt, optri_result_t *res)
{
    if (!res)
        return OPTRI_ERR_NULL;
    optri_rig_t rig;
    optri_status_t st = optri_rig_init(&rig, n_views, P_pix, OPTRI_DEFAULT_F0);
    if (st < 0) {
        fill_nan(res, st, 0);
        return st;
    }
    return optri_rig_triangulate(&rig, opt, x_pix, res);
}
