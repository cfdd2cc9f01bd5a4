/*
 * correct2.c -- optimal correction for two views (Kanatani, Sugaya &
 * Niitsuma, BMVC 2008; lib/doc/math.md, "Two views"), solved exactly.
 *
 * The problem: move the data z0 = (x0, x1) in R^4 by the least delta such
 * that g(z0 + delta) = 0, g(x0, x1) = (x0, 1)^T F (x1, 1).  Around the data
 * g is exactly quadratic,
 *     g(z0 + delta) = g0 + 2 b^T delta + delta^T Q delta,
 * with 2b = the gradient at the data (the J of the paper's iteration) and
 * Q = [0 A; A^T 0] / 2, A the top-left 2x2 block of F.
 *
 * Why not the paper's iteration.  Kanatani's step linearises g at the
 * current corrected points.  Where both points sit near their epipoles the
 * data lie near the apex of the cone g = 0 (there the gradient vanishes),
 * the linearisation is poor at the scale of the correction, and the
 * iteration crawls or oscillates: on a forward-motion pair with a feature
 * at the focus of expansion it was still moving after 50 iterations, 1e-8
 * to 1e-3 px from the epipoles, and with both points exactly on them it
 * stopped with a zero gradient.
 *
 * The exact solution instead (Moré, "Generalizations of the trust region
 * problem", 1993, Thm 3.2: one quadratic equality constraint that takes
 * both signs).  delta is a global minimiser iff g(z0 + delta) = 0 and, for
 * some mu,
 *     (I + mu Q) delta = -mu b     with I + mu Q positive semidefinite.
 * In the singular vectors of A (A = U diag(s1, s2) V^T) I + mu Q splits
 * into two 2x2 blocks [1 m_i; m_i 1], m_i = mu s_i / 2, so the condition is
 * |mu| <= 2 / s1, and delta(mu) is explicit.  phi(mu) = g(z0 + delta(mu))
 * is strictly decreasing on that interval (phi' = -2 (Q delta + b)^T
 * (I + mu Q)^-1 (Q delta + b)) and has poles at its ends: a unique root,
 * found by Newton's method inside a shrinking bracket.  This is the same
 * Lagrange condition the paper's iteration approaches; the root is the
 * Hartley-Sturm optimum, for any distance to the epipoles and with
 * epipoles at infinity (A singular) alike.
 *
 * Variables.  With t = m_1 = mu s1 / 2 in (-1, 1) the denominators are
 * 1 +- t and 1 +- r t, r = s2 / s1 in [-1, 1].  The root can sit next to a
 * pole (1 - t of 1e-10 and less, when b is nearly orthogonal to that
 * block's pole direction), where 1 - t computed from t has lost its
 * digits; so 1 - t and 1 + t are carried along with t, each updated by the
 * same steps, and every denominator is formed as a sum of non-negative
 * terms from whichever of them is small.
 */
#include <float.h>
#include <math.h>

#include "correct.h"

/* The iterate t with 1 - t and 1 + t, each accurate where it is small. */
typedef struct tpt {
    double t, om, op; /* t, 1 - t, 1 + t */
} tpt_t;

/* The coordinate in which p is accurate: t itself in the middle of
 * (-1, 1), the distance to the nearer end next to it.  It increases with t
 * in each case, so comparisons of it order points as t does. */
static double coord(const tpt_t *p, const tpt_t *ref)
{
    if (ref->t > 0.5)
        return -p->om;
    if (ref->t < -0.5)
        return p->op;
    return p->t;
}

/* a < b in t, compared where ref is accurate. */
static int before(const tpt_t *a, const tpt_t *b, const tpt_t *ref)
{
    return coord(a, ref) < coord(b, ref);
}

/* 1 - k t for k in [-1, 1], accurate also where it is tiny. */
static double one_minus(const tpt_t *p, double k)
{
    const double kt = k * p->t;
    if (kt <= 0.0)
        return 1.0 - kt;
    const double ak = fabs(k);
    return (1.0 - ak) + ak * (p->t > 0.0 ? p->om : p->op);
}

/* The block data in the singular basis: P_i, M_i (the right-hand side -mu b
 * along the (1, 1) and (1, -1) directions of block i), r = s2 / s1. */
typedef struct secular {
    double g0, s1, inv_s1, r;
    double P[2], M[2];
} secular_t;

/* The terms of phi whose denominator vanishes at the root's end of the
 * interval (t -> 1 when g0 > 0, t -> -1 when g0 < 0), as flags: bit 2i for
 * P_i, bit 2i + 1 for M_i.  Block 1 always has one; block 2 shares the pole
 * only when s2 = +-s1 (pure forward motion: A antisymmetric). */
static int pole_terms(const secular_t *q, int up)
{
    int mask = up ? 2 : 1;
    if (fabs(q->r) == 1.0)
        mask |= (up == (q->r > 0.0)) ? 8 : 4;
    return mask;
}

/* phi(t), dphi/dt and E = |delta|^2 at t, and delta in the singular basis
 * (alpha for view 0, beta for view 1) when asked.  A term whose coefficient
 * is zero is left out, so that the hard case below may evaluate on its
 * pole.  *pole_num is sum c^2 (2 -+ m) over the terms in `mask`: those
 * terms of phi are -2 mu pole_num / w^2, w the distance to the pole. */
static double phi_at(const secular_t *q, const tpt_t *p, int mask, double *dphi, double *E,
                     double *pole_num, double alpha[2], double beta[2])
{
    const double mu = 2.0 * p->t * q->inv_s1;
    double sum = 0.0, dsum = 0.0, esum = 0.0, pn = 0.0;
    for (int i = 0; i < 2; ++i) {
        const double k = i == 0 ? 1.0 : q->r;
        const double m = k * p->t;
        const double dp = q->P[i] != 0.0 ? one_minus(p, -k) : 1.0; /* 1 + m_i */
        const double dm = q->M[i] != 0.0 ? one_minus(p, k) : 1.0;  /* 1 - m_i */
        const double inv = 1.0 / (dp * dm), ip = dm * inv, im = dp * inv;
        const double P = q->P[i] * ip, M = q->M[i] * im;
        sum += P * P * (2.0 + m) + M * M * (2.0 - m);
        dsum += P * P * ip + M * M * im;
        esum += P * P + M * M;
        if (mask & (1 << (2 * i)))
            pn += q->P[i] * q->P[i] * (2.0 + m);
        if (mask & (2 << (2 * i)))
            pn += q->M[i] * q->M[i] * (2.0 - m);
        if (alpha) {
            alpha[i] = -mu * (P + M);
            beta[i] = -mu * (P - M);
        }
    }
    /* dphi/dmu = -4 sum (P^2/(1+m)^3 + M^2/(1-m)^3), dmu/dt = 2 / s1. */
    *dphi = -8.0 * dsum * q->inv_s1;
    *E = 2.0 * mu * mu * esum;
    *pole_num = pn;
    return q->g0 - 2.0 * mu * sum;
}

/* phi's rounding at the root, in ulps of g0 (see solve_secular()). */
#define PHI_ROUND_ULPS 4.0
/* A pole term's coefficient within this many ulps of the largest counts as
 * zero (the hard case, see solve_secular()). */
#define HARD_CASE_ULPS 16.0
/* Data whose g is within this many ulps of the sum of its terms' absolute
 * values satisfy the constraint to the rounding of its evaluation. */
#define ON_CONSTRAINT_ULPS 8.0

/* The root of phi on (-1, 1): delta in the singular basis, the iteration
 * count, OPTRI_OK or OPTRI_NOT_CONVERGED (opt->max_iterations reached;
 * delta is the last iterate). */
static optri_status_t solve_secular(const secular_t *q, const optri_options_t *opt, double alpha[2],
                                    double beta[2], int *iters)
{
    /* phi = g0 - 2 mu sum, and at the root the two terms are equal: its
     * rounding is a few ulps of g0. */
    const double phi_round = PHI_ROUND_ULPS * DBL_EPSILON * fabs(q->g0);
    const int up = q->g0 > 0.0; /* phi(0) = g0 and phi decreases */
    const int mask = pole_terms(q, up);
    /* The bracket [lo, hi] in t, the poles as its outer ends. */
    tpt_t lo = {-1.0, 2.0, 0.0}, hi = {1.0, 0.0, 2.0}, cur = {0.0, 1.0, 1.0};
    if (up)
        lo = cur;
    else
        hi = cur;
    double dphi, E, pole;
    /* Hard case (Moré): b has no component along the pole direction on the
     * root's side, so phi has no pole there and may not reach zero before
     * it.  Then t sits on the pole and the free direction of that block
     * takes up the rest of the constraint: along (1, -1) of block 1 (pole at
     * t = 1) g changes by -s1 tau^2, along (1, 1) (pole at t = -1) by
     * +s1 tau^2.  A coefficient at the rounding of its rotation counts as
     * zero: symmetric data (two points at right angles about the focus of
     * expansion) put it there, on a circle of equal optima. */
    double big = 0.0;
    for (int i = 0; i < 2; ++i)
        big = fmax(big, fmax(fabs(q->P[i]), fabs(q->M[i])));
    secular_t qh = *q;
    int hard = 1;
    for (int i = 0; i < 4; ++i)
        if (mask & (1 << i)) {
            double *c = i % 2 ? &qh.M[i / 2] : &qh.P[i / 2];
            if (fabs(*c) <= HARD_CASE_ULPS * DBL_EPSILON * big)
                *c = 0.0;
            else
                hard = 0;
        }
    if (hard) {
        const double phi_end = phi_at(&qh, up ? &hi : &lo, 0, &dphi, &E, &pole, alpha, beta);
        if (up ? phi_end >= 0.0 : phi_end <= 0.0) {
            const double tau = sqrt(fabs(phi_end) / q->s1);
            alpha[0] += tau;
            beta[0] += up ? -tau : tau;
            *iters = 1;
            return OPTRI_OK;
        }
    }
    /* At t = 0: phi = g0, dphi/dt = -8 sum (P^2 + M^2) / s1, no pole term
     * beyond its coefficient. */
    double phi = q->g0;
    dphi = -8.0 * (q->P[0] * q->P[0] + q->M[0] * q->M[0] + q->P[1] * q->P[1] + q->M[1] * q->M[1]) *
           q->inv_s1;
    pole = 0.0;
    optri_status_t st = OPTRI_NOT_CONVERGED;
    int it = 0;
    while (it < opt->max_iterations) {
        /* Newton on t.  Where Newton would leave the bracket -- next to a
         * pole, where phi ~ S - 2 mu pole / w^2 dives too fast for its
         * tangent -- solve that model for w instead (exact when S and the
         * pole's numerator are constant), and bisect only if that fails. */
        const double step = -phi / dphi;
        tpt_t next = {cur.t + step, cur.om - step, cur.op + step};
        if (!(before(&lo, &next, &next) && before(&next, &hi, &next))) {
            const double w = up ? cur.om : cur.op, mu = 2.0 * cur.t * q->inv_s1;
            const double S = phi + 2.0 * mu * pole / (w * w);
            const double w2 = 2.0 * mu * pole / S;
            const double wm = w2 > 0.0 ? sqrt(w2) : -1.0;
            if (up)
                next.om = wm, next.op = 2.0 - wm, next.t = 1.0 - wm;
            else
                next.op = wm, next.om = 2.0 - wm, next.t = wm - 1.0;
            if (!(wm > 0.0) || !(before(&lo, &next, &next) && before(&next, &hi, &next))) {
                next.t = 0.5 * (lo.t + hi.t);
                next.om = 0.5 * (lo.om + hi.om);
                next.op = 0.5 * (lo.op + hi.op);
            }
        }
        if (coord(&next, &cur) == coord(&cur, &cur)) { /* no progress: at the root */
            st = OPTRI_OK;
            break;
        }
        cur = next;
        ++it;
        phi = phi_at(q, &cur, mask, &dphi, &E, &pole, NULL, NULL);
        if (phi > 0.0)
            lo = cur;
        else if (phi < 0.0)
            hi = cur;
        /* Done when phi is zero to its rounding, or when the next step would
         * change E by less than tol: dE/dmu = -mu dphi/dmu, so a Newton step
         * changes E by mu phi to first order. */
        if (!(fabs(phi) > phi_round)) {
            st = OPTRI_OK;
            break;
        }
        if (fabs(2.0 * cur.t * q->inv_s1 * phi) <= opt->tol * E) {
            /* Take that last step all the same: it costs no evaluation of
             * phi, and it puts the points on the constraint to rounding. */
            const double last = -phi / dphi;
            const tpt_t fin = {cur.t + last, cur.om - last, cur.op + last};
            if (before(&lo, &fin, &fin) && before(&fin, &hi, &fin))
                cur = fin;
            st = OPTRI_OK;
            break;
        }
    }
    *iters = it;
    phi_at(q, &cur, mask, &dphi, &E, &pole, alpha, beta);
    return st;
}

/* SVD of a 2x2 matrix, A = U diag(s1, s2) V^T with s1 >= |s2| (s2 may be
 * negative): V from one Jacobi rotation of A^T A, U from A V.  Backward
 * stable: U diag V^T equals A to O(eps |A|), all this needs. */
static void svd2(const double A[2][2], double U[2][2], double s[2], double V[2][2])
{
    const double p = A[0][0] * A[0][0] + A[1][0] * A[1][0];
    const double q = A[0][1] * A[0][1] + A[1][1] * A[1][1];
    const double w = A[0][0] * A[0][1] + A[1][0] * A[1][1];
    double c = 1.0, sn = 0.0;
    if (w != 0.0) {
        const double tau = (q - p) / (2.0 * w);
        const double t = (tau >= 0.0 ? 1.0 : -1.0) / (fabs(tau) + sqrt(1.0 + tau * tau));
        c = 1.0 / sqrt(1.0 + t * t);
        sn = t * c;
    }
    /* Columns of V: (c, -sn) and (sn, c), eigenvectors of A^T A. */
    double v[2][2] = {{c, sn}, {-sn, c}};
    double b[2][2]; /* b[j] = A v_j */
    for (int j = 0; j < 2; ++j) {
        b[j][0] = A[0][0] * v[0][j] + A[0][1] * v[1][j];
        b[j][1] = A[1][0] * v[0][j] + A[1][1] * v[1][j];
    }
    int first =
        (b[0][0] * b[0][0] + b[0][1] * b[0][1] >= b[1][0] * b[1][0] + b[1][1] * b[1][1]) ? 0 : 1;
    const double n1 = sqrt(b[first][0] * b[first][0] + b[first][1] * b[first][1]);
    double u1[2] = {1.0, 0.0};
    if (n1 > 0.0)
        u1[0] = b[first][0] / n1, u1[1] = b[first][1] / n1;
    const double u2[2] = {-u1[1], u1[0]};
    s[0] = n1;
    s[1] = u2[0] * b[1 - first][0] + u2[1] * b[1 - first][1];
    U[0][0] = u1[0], U[1][0] = u1[1], U[0][1] = u2[0], U[1][1] = u2[1];
    V[0][0] = v[0][first], V[1][0] = v[1][first];
    V[0][1] = v[0][1 - first], V[1][1] = v[1][1 - first];
}

/* The null vector of three 3-vectors taken two at a time (rows or columns
 * of a rank-2 matrix): the largest of their cross products. */
static void null3(const double a[3], const double b[3], const double c[3], double e[3])
{
    const double *v[3][2] = {{a, b}, {a, c}, {b, c}};
    double best = -1.0;
    for (int i = 0; i < 3; ++i) {
        const double *p = v[i][0], *q = v[i][1];
        const double x[3] = {p[1] * q[2] - p[2] * q[1], p[2] * q[0] - p[0] * q[2],
                             p[0] * q[1] - p[1] * q[0]};
        const double n = x[0] * x[0] + x[1] * x[1] + x[2] * x[2];
        if (n > best)
            best = n, e[0] = x[0], e[1] = x[1], e[2] = x[2];
    }
}

void optri_f_basis(const double F[3][3], const double e0[3], const double e1[3],
                   optri_f_basis_t *basis)
{
    const double A[2][2] = {{F[0][0], F[0][1]}, {F[1][0], F[1][1]}};
    double s[2];
    svd2(A, basis->U, s, basis->V);
    /* kappa = s1 / s2 of F (unit Frobenius norm, rank 2): the epipoles
     * agree with F's null vectors to about eps kappa, not eps (measured on
     * short baselines: 1e-13).  s1 s2 is the norm of F's adjugate, whose
     * columns are the cross products of F's rows; the largest of them is
     * within sqrt(3) of it, and so is kappa. */
    {
        double p = 0.0;
        for (int i = 0; i < 3; ++i) {
            const double *a = F[i], *b = F[(i + 1) % 3];
            const double x[3] = {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2],
                                 a[0] * b[1] - a[1] * b[0]};
            p = fmax(p, sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]));
        }
        double ff = 0.0;
        for (int i = 0; i < 9; ++i)
            ff += F[i / 3][i % 3] * F[i / 3][i % 3];
        /* s1^2 + s2^2 = ff, s1 s2 = p: s2^2 = (ff - sqrt(ff^2 - 4 p^2)) / 2,
         * formed without cancellation. */
        const double disc = sqrt(fmax(0.0, ff * ff - 4.0 * p * p));
        const double s2sq = 2.0 * p * p / (ff + disc), s1sq = ff - s2sq;
        basis->kappa = s2sq > 0.0 ? sqrt(s1sq / s2sq) : 1.0 / DBL_EPSILON;
    }
    basis->s1 = s[0];
    basis->r = s[0] > 0.0 ? s[1] / s[0] : 0.0;
    double h0[3], h1[3];
    if (e0 && e1) {
        for (int i = 0; i < 3; ++i)
            h0[i] = e0[i], h1[i] = e1[i];
    } else {
        const double c0[3] = {F[0][0], F[1][0], F[2][0]}, c1[3] = {F[0][1], F[1][1], F[2][1]},
                     c2[3] = {F[0][2], F[1][2], F[2][2]};
        null3(c0, c1, c2, h0); /* e0^T F = 0: orthogonal to the columns */
        null3(F[0], F[1], F[2], h1);
    }
    /* An epipole at infinity (or beyond 1e12 of the image scale, which is
     * the same to working precision) has no neighbourhood to be near. */
    basis->finite = 1;
    const double *h[2] = {h0, h1};
    double *e[2] = {basis->e0, basis->e1};
    for (int k = 0; k < 2; ++k) {
        const double m = fmax(fabs(h[k][0]), fabs(h[k][1]));
        if (!(fabs(h[k][2]) * 1e12 > m)) {
            basis->finite = 0;
            e[k][0] = e[k][1] = 0.0;
        } else {
            e[k][0] = h[k][0] / h[k][2];
            e[k][1] = h[k][1] / h[k][2];
        }
    }
}

optri_status_t optri_correct2(const double F[3][3], const optri_f_basis_t *basis,
                              const double x[2][2], const optri_options_t *opt, double xh[2][2],
                              int *iters)
{
    optri_f_basis_t local;
    if (!basis) {
        optri_f_basis(F, NULL, NULL, &local);
        basis = &local;
    }
    /* g and its gradient at the data, two ways.  Directly, from F: each
     * term is O(|x0| |F| |x1|), and next to the epipoles they cancel to a
     * tiny g, keeping their rounding.  Around the epipoles, the same
     * constraint of rank 2 is g = u^T A v, u = x0 - e0, v = x1 - e1, whose
     * terms are as small as u and v.  The two agree to the rounding of F
     * and of the epipoles (~1e-14 of |x0| |F| |x1| for short baselines);
     * F's form is kept unless the other's terms are 16 times smaller, i.e.
     * next to the epipoles, where only it is exact (or see below). */
    const double a[3] = {x[0][0], x[0][1], 1.0}, c3[3] = {x[1][0], x[1][1], 1.0};
    double g0 = 0.0, gabs = 0.0, bu[2], bv[2];
    {
        double Fb[3], Fta[3];
        for (int r = 0; r < 3; ++r) {
            Fb[r] = F[r][0] * c3[0] + F[r][1] * c3[1] + F[r][2] * c3[2];
            Fta[r] = F[0][r] * a[0] + F[1][r] * a[1] + F[2][r] * a[2];
            for (int k = 0; k < 3; ++k)
                gabs += fabs(a[r] * F[r][k] * c3[k]);
        }
        for (int r = 0; r < 3; ++r)
            g0 += a[r] * Fb[r];
        bu[0] = 0.5 * Fb[0], bu[1] = 0.5 * Fb[1], bv[0] = 0.5 * Fta[0], bv[1] = 0.5 * Fta[1];
    }
    if (basis->finite) {
        const double u[2] = {x[0][0] - basis->e0[0], x[0][1] - basis->e0[1]};
        const double v[2] = {x[1][0] - basis->e1[0], x[1][1] - basis->e1[1]};
        /* The terms, and the rounding of the epipoles carried into u and v
         * (eps kappa |e| each), bounded alike. */
        double cabs = 0.0;
        for (int i = 0; i < 2; ++i)
            for (int j = 0; j < 2; ++j)
                cabs += fabs(F[i][j]) * (fabs(u[i]) * fabs(v[j]) +
                                         basis->kappa * (fabs(basis->e0[i]) * fabs(v[j]) +
                                                         fabs(u[i]) * fabs(basis->e1[j])));
        /* Also where one point is within 1e-6 of the image scale of its
         * epipole (6e-4 px at f0 = 600) and this form's bound is the
         * smaller, even if not 16 times: there F's form has cancelled more
         * than six of its digits, and it would call a match 1e-11 px from
         * its epipole "on the constraint" (measured: E 3e-27 for 1e-22
         * px^2; 4e-12 px off the constraint at 8e-5 px).  Elsewhere the
         * epipoles' own error (~50 eps in u^T A v, measured on generic
         * pairs) makes this form the worse one. */
        const double nu = fabs(u[0]) + fabs(u[1]), nv = fabs(v[0]) + fabs(v[1]);
        const double ne0 = 1.0 + fabs(basis->e0[0]) + fabs(basis->e0[1]);
        const double ne1 = 1.0 + fabs(basis->e1[0]) + fabs(basis->e1[1]);
        const int beside = nu <= 1e-6 * ne0 || nv <= 1e-6 * ne1;
        if (16.0 * cabs < gabs || (beside && cabs < gabs)) {
            const double Av[2] = {F[0][0] * v[0] + F[0][1] * v[1], F[1][0] * v[0] + F[1][1] * v[1]};
            const double Atu[2] = {F[0][0] * u[0] + F[1][0] * u[1],
                                   F[0][1] * u[0] + F[1][1] * u[1]};
            g0 = u[0] * Av[0] + u[1] * Av[1];
            gabs = cabs;
            bu[0] = 0.5 * Av[0], bu[1] = 0.5 * Av[1], bv[0] = 0.5 * Atu[0], bv[1] = 0.5 * Atu[1];
        }
    }
    xh[0][0] = x[0][0], xh[0][1] = x[0][1];
    xh[1][0] = x[1][0], xh[1][1] = x[1][1];
    *iters = 0;
    if (!isfinite(g0))
        return OPTRI_DEGENERATE;
    /* The data satisfy the constraint to the rounding of its evaluation: a
     * match on its epipole (F x1 = 0 or x0^T F = 0) is its own optimum.
     * Anywhere else the correction this skips is below 1e-15 of the
     * coordinates. */
    if (!(fabs(g0) > ON_CONSTRAINT_ULPS * DBL_EPSILON * gabs))
        return OPTRI_OK;

    const double(*U)[2] = basis->U, (*V)[2] = basis->V;
    double pu[2], pv[2];
    for (int i = 0; i < 2; ++i) {
        pu[i] = U[0][i] * bu[0] + U[1][i] * bu[1];
        pv[i] = V[0][i] * bv[0] + V[1][i] * bv[1];
    }
    double alpha[2], beta[2];
    optri_status_t st = OPTRI_OK;
    if (!(basis->s1 > 0.0)) {
        /* A = 0 (two affine cameras, or the like): g is affine in the
         * coordinates, and one projection is exact. */
        const double bb = pu[0] * pu[0] + pu[1] * pu[1] + pv[0] * pv[0] + pv[1] * pv[1];
        const double mu = g0 / (2.0 * bb);
        for (int i = 0; i < 2; ++i)
            alpha[i] = -mu * pu[i], beta[i] = -mu * pv[i];
        *iters = 1;
    } else {
        secular_t q;
        q.g0 = g0, q.s1 = basis->s1, q.inv_s1 = 1.0 / basis->s1, q.r = basis->r;
        for (int i = 0; i < 2; ++i)
            q.P[i] = 0.5 * (pu[i] + pv[i]), q.M[i] = 0.5 * (pu[i] - pv[i]);
        st = solve_secular(&q, opt, alpha, beta, iters);
    }
    for (int i = 0; i < 2; ++i) {
        xh[0][i] = x[0][i] + U[i][0] * alpha[0] + U[i][1] * alpha[1];
        xh[1][i] = x[1][i] + V[i][0] * beta[0] + V[i][1] * beta[1];
    }
    return st;
}
