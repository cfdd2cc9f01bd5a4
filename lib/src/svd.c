/*
 * svd.c -- allocation-free one-sided Jacobi SVD, truncated pseudo-inverse and
 * symmetric Jacobi eigen-decomposition (see optri/svd.h).
 *
 * Layout.  The public matrices are row-major, but Jacobi works on columns.
 * The working matrix is therefore held transposed: W + j len is the j-th
 * column (of length len), contiguous, and likewise Vt + j k is the j-th
 * column of V.  Every inner loop is then a unit-stride loop over one or two
 * rows, with no branch in it.
 *
 * Storage.  The columns are packed at the length of the call, in a
 * workspace the caller passes (svd_work.h): an internal call of a 9 x 6 or
 * 2n x 4 matrix holds 9 x 6 or 2n x 4 doubles, not OPTRI_SVD_MAX^2, and
 * the public functions are those calls with a workspace of the largest
 * size on their own stack.  Packing changes where a number is stored, not
 * one operation on it: the results are the same to the bit.
 *
 * Wide matrices (m < n) are factored through their transpose: if
 * A^T = U' S V'^T then A = V' S U'^T.  Since W holds columns, the columns of
 * A^T are simply the rows of A, so the transpose costs nothing.
 *
 * References for the choices below: Demmel & Veselic, "Jacobi's method is
 * more accurate than QR" (SIAM J. Matrix Anal. Appl. 13, 1992); Drmac &
 * Veselic, "New fast and accurate Jacobi SVD algorithm" (LAPACK dgesvj,
 * 2008); Eigen's JacobiSVD (scaling and the NaN-false threshold test).
 */
#include "optri/svd.h"

#include "svd_work.h"

#include <float.h>
#include <math.h>
#include <stddef.h>

#define NMAX OPTRI_SVD_MAX

/*
 * Squared column norms below this are treated as exactly zero.  The input is
 * scaled so that max|a_ij| lies in [0.5, 1), so this flushes only singular
 * values below ~1.5e-154 * max|a_ij|.  Without the floor, a column whose
 * squared norm has underflowed (computed 0 or subnormal) while its inner
 * products with other columns have not would be "rotated" forever by
 * angles too small to change it, and the sweep cap would be the only exit.
 */
#define SQ_TINY DBL_MIN

/* Beyond this |zeta|, zeta^2 would overflow; sqrt(1 + zeta^2) == |zeta| in
 * double long before that (|zeta| > 1e8), so t = 1 / (2 |zeta|) is exact. */
#define ZETA_BIG 1e150

static void fill_nan(double *x, int count)
{
    int i;
    if (x == NULL) {
        return;
    }
    for (i = 0; i < count; ++i) {
        x[i] = NAN;
    }
}

/*
 * Scan count values: return 0 if any is NaN or Inf, else 1 with *e set so
 * that max|x| = f * 2^e, f in [0.5, 1) (e = 0 for an all-zero input).
 * Scaling by a power of two is exact, so it costs no accuracy at all.
 */
static int scan_finite_max(const double *x, int count, int *e)
{
    double amax = 0.0;
    int i;
    for (i = 0; i < count; ++i) {
        double a = fabs(x[i]);
        /* Written so that NaN fails the test as well as Inf. */
        if (!(a <= DBL_MAX)) {
            return 0;
        }
        amax = a > amax ? a : amax;
    }
    *e = 0;
    if (amax > 0.0) {
        (void)frexp(amax, e);
    }
    return 1;
}

/*
 * Two factors whose product is exactly 2^-e.  One factor alone cannot hold
 * 2^-e for every double exponent (e ranges over [-1073, 1024]); halves can.
 */
static void pow2_factors(int e, double *f1, double *f2)
{
    int h = -e / 2;
    *f1 = ldexp(1.0, h);
    *f2 = ldexp(1.0, -e - h);
}

/*
 * The Jacobi rotation (c, s) that makes the 2x2 symmetric matrix
 * [app apq; apq aqq] diagonal: with x' = c x - s y, y' = s x + c y,
 *   x'.y' = cs (app - aqq) + (c^2 - s^2) apq = 0
 *   <=>  t^2 + 2 zeta t - 1 = 0,  t = s / c,  zeta = (aqq - app) / (2 apq).
 * The smaller root |t| <= 1 (rotation angle <= 45 degrees) is the one that
 * makes Jacobi converge (Rutishauser).  Returns t, for the diagonal update.
 * apq must be nonzero.
 */
static double rotation(double app, double aqq, double apq, double *c, double *s)
{
    double zeta = (aqq - app) / (2.0 * apq);
    double az = fabs(zeta);
    double t = az < ZETA_BIG ? 1.0 / (az + sqrt(1.0 + az * az)) : 0.5 / az;
    t = zeta < 0.0 ? -t : t;
    *c = 1.0 / sqrt(1.0 + t * t);
    *s = *c * t;
    return t;
}

/* x <- c x - s y,  y <- s x + c y  over len entries. */
static void rotate_rows(int len, double *x, double *y, double c, double s)
{
    int i;
    for (i = 0; i < len; ++i) {
        double xi = x[i];
        double yi = y[i];
        x[i] = c * xi - s * yi;
        y[i] = s * xi + c * yi;
    }
}

/* As rotate_rows(), and *dx, *dy := the squared norms of the new x and y,
 * summed from the stored (rounded) values: exactly what a fresh dot product
 * would return, for two multiply-adds per entry in a loop already running. */
static void rotate_rows_norms(int len, double *x, double *y, double c, double s, double *dx,
                              double *dy)
{
    double sx = 0.0, sy = 0.0;
    int i;
    for (i = 0; i < len; ++i) {
        double xn = c * x[i] - s * y[i];
        double yn = s * x[i] + c * y[i];
        x[i] = xn;
        y[i] = yn;
        sx += xn * xn;
        sy += yn * yn;
    }
    *dx = sx;
    *dy = sy;
}

static double dot(int len, const double *x, const double *y)
{
    double acc = 0.0;
    int i;
    for (i = 0; i < len; ++i) {
        acc += x[i] * y[i];
    }
    return acc;
}

static void swap_rows(int len, double *x, double *y)
{
    int i;
    for (i = 0; i < len; ++i) {
        double t = x[i];
        x[i] = y[i];
        y[i] = t;
    }
}

/*
 * One-sided Jacobi on the k columns W + j len, j < k (each of length
 * len >= k), accumulating the rotations in the columns Vt + j k of V, of
 * length kv: k, or 0 when the caller wants no V (a third of the work saved).
 *
 * A pair (p, q) is rotated when
 *   |w_p . w_q| > tol * ||w_p|| * ||w_q||,
 * i.e. when the cosine of the angle between the columns exceeds tol.  This
 * is dgesvj's relative test: unlike Eigen's absolute one (off-diagonal
 * against eps * max diagonal) it keeps orthogonalising small columns against
 * each other, so small singular values come out with small relative error and
 * the columns of U built from them are orthonormal.  tol = sqrt(len) * eps
 * is dgesvj's choice: the expected rounding error of a length-len dot
 * product, so the test asks no more than the arithmetic can deliver.
 * The test is written so that a NaN makes it false.
 *
 * The squared column norms d[j] (and nrm[j] = sqrt(d[j])) are kept, and
 * re-summed from the data after each rotation rather than updated by the
 * textbook d_p' = d_p - t apq, which loses all relative accuracy when a
 * rotation moves most of a column's weight to its partner.  A pair that
 * needs no rotation then costs one dot product and no sqrt.
 *
 * Before the pairs of column p are visited, the largest remaining column is
 * swapped into place p (de Rijk's pivoting, as in dgesvj).  It orders the
 * columns roughly by norm as the sweeps proceed, which cuts the sweep count
 * by one for random 9x9 input and by two for rank-deficient or graded input
 * (measured: means 7.0 -> 6.0 and 9.9 -> 7.9 sweeps), for k swaps a sweep.
 *
 * Returns the number of sweeps done (the last one rotated nothing), or
 * OPTRI_SVD_MAX_SWEEPS + 1 if the cap was reached.
 */
static int hestenes(int len, int k, int kv, double *W, double *Vt)
{
    const double tol = sqrt((double)len) * DBL_EPSILON;
    double d[NMAX], nrm[NMAX];
    int sweep, j;
    for (j = 0; j < k; ++j) {
        d[j] = dot(len, W + j * len, W + j * len);
        nrm[j] = sqrt(d[j]);
    }
    for (sweep = 1; sweep <= OPTRI_SVD_MAX_SWEEPS; ++sweep) {
        int rotated = 0;
        int p, q;
        for (p = 0; p < k - 1; ++p) {
            int big = p;
            for (q = p + 1; q < k; ++q) {
                big = d[q] > d[big] ? q : big;
            }
            if (big != p) {
                double t = d[p];
                d[p] = d[big];
                d[big] = t;
                t = nrm[p];
                nrm[p] = nrm[big];
                nrm[big] = t;
                swap_rows(len, W + p * len, W + big * len);
                swap_rows(kv, Vt + p * k, Vt + big * k);
            }
            for (q = p + 1; q < k; ++q) {
                double apq, c, s;
                /* Columns at or below the underflow floor count as zero
                 * (see SQ_TINY): a zero column is orthogonal to anything. */
                if (!(d[p] >= SQ_TINY && d[q] >= SQ_TINY)) {
                    continue;
                }
                apq = dot(len, W + p * len, W + q * len);
                /* nrm[p] * nrm[q], not sqrt(d[p] * d[q]): the product
                 * underflows for column norms near 1e-77. */
                if (fabs(apq) > tol * nrm[p] * nrm[q]) {
                    (void)rotation(d[p], d[q], apq, &c, &s);
                    rotate_rows_norms(len, W + p * len, W + q * len, c, s, &d[p], &d[q]);
                    rotate_rows(kv, Vt + p * k, Vt + q * k, c, s);
                    nrm[p] = sqrt(d[p]);
                    nrm[q] = sqrt(d[q]);
                    rotated = 1;
                }
            }
        }
        if (!rotated) {
            return sweep;
        }
    }
    return OPTRI_SVD_MAX_SWEEPS + 1;
}

/* perm[0..k-1] := indices of s sorted by descending value.  Insertion sort:
 * k <= 16, and the input is often sorted already (after a converged
 * hestenes(), whose last sweep's pivoting is a full selection sort), so
 * this costs k - 1 comparisons then; it is what guarantees the order after
 * OPTRI_NOT_CONVERGED and for the eigenvalues of jacobi_sym(). */
static void sort_descending(int k, const double *s, int *perm)
{
    int i, j;
    for (i = 0; i < k; ++i) {
        int pi = i;
        for (j = i; j > 0 && s[perm[j - 1]] < s[pi]; --j) {
            perm[j] = perm[j - 1];
        }
        perm[j] = pi;
    }
}

/*
 * Make column perm[j] of W a unit vector orthogonal to the orthonormal
 * columns perm[0..j-1] (all of length len > j).  Used for the left singular
 * vectors of zero singular values, which the factorisation leaves free.
 *
 * Start from the unit vector e_r that is least inside the current span: its
 * residual norm^2 is 1 - sum_l u_l[r]^2, and since these residuals sum to
 * len - j >= 1 over r, the best is >= 1/len.  Two Gram-Schmidt passes then
 * give orthogonality to working precision ("twice is enough").
 */
static void complete_basis(int len, int j, const int *perm, double *W)
{
    double *x = W + perm[j] * len;
    double best = -1.0, nrm2 = 0.0, inv;
    int r, l, pass, rbest = 0;
    for (r = 0; r < len; ++r) {
        double res = 1.0;
        for (l = 0; l < j; ++l) {
            res -= W[perm[l] * len + r] * W[perm[l] * len + r];
        }
        if (res > best) {
            best = res;
            rbest = r;
        }
    }
    for (r = 0; r < len; ++r) {
        x[r] = r == rbest ? 1.0 : 0.0;
    }
    for (pass = 0; pass < 2; ++pass) {
        for (l = 0; l < j; ++l) {
            const double *u = W + perm[l] * len;
            double d = 0.0;
            for (r = 0; r < len; ++r) {
                d += u[r] * x[r];
            }
            for (r = 0; r < len; ++r) {
                x[r] -= d * u[r];
            }
        }
    }
    for (r = 0; r < len; ++r) {
        nrm2 += x[r] * x[r];
    }
    inv = 1.0 / sqrt(nrm2);
    for (r = 0; r < len; ++r) {
        x[r] *= inv;
    }
}

static int svd_size_ok(int m, int n)
{
    return m >= 1 && n >= 1 && m <= NMAX && n <= NMAX;
}

/*
 * The factorisation of B (len x k, len >= k) held as its k columns
 * W + j len, already scaled (see optri_svd_work()): Vt := I, the sweeps,
 * then the columns normalised to the left singular vectors of B (completed
 * where s = 0), Vt + j k its right ones (when kv = k); s[j] is the
 * singular value of column j, still scaled, and perm[] their descending
 * order.  Returns the sweeps (hestenes()).
 */
static int factor_columns(int len, int k, int kv, double *W, double *Vt, double *s, int *perm)
{
    int i, j, sweeps;
    for (j = 0; j < k; ++j) {
        for (i = 0; i < k; ++i) {
            Vt[j * k + i] = i == j ? 1.0 : 0.0;
        }
    }
    sweeps = hestenes(len, k, kv, W, Vt);

    /* The singular values are the column norms, recomputed after the last
     * rotation; the left vectors are the normalised columns. */
    for (j = 0; j < k; ++j) {
        double *w = W + j * len;
        double nrm2 = 0.0;
        for (i = 0; i < len; ++i) {
            nrm2 += w[i] * w[i];
        }
        s[j] = nrm2 >= SQ_TINY ? sqrt(nrm2) : 0.0;
        if (s[j] > 0.0) {
            double inv = 1.0 / s[j];
            for (i = 0; i < len; ++i) {
                w[i] *= inv;
            }
        }
    }
    sort_descending(k, s, perm);
    /* Zero singular values sort last, so each one is completed against all
     * the vectors before it, nonzero or already completed. */
    for (j = 0; j < k; ++j) {
        if (!(s[perm[j]] > 0.0)) {
            complete_basis(len, j, perm, W);
        }
    }
    return sweeps;
}

/*
 * Load the k columns of B = A (m >= n) or B = A^T (m < n), each of length
 * len = max(m, n), into work, scaled by 2^-e so that max|b_ij| is in
 * [0.5, 1): no product in the sweeps can overflow, and underflow starts
 * only ~1e-154 below the largest entry.  Then factor_columns(), with the
 * rotations at work + len k.  Returns 0 (and touches nothing) when A holds
 * NaN or Inf.
 */
static int load_and_factor(int m, int n, const double *A, int want_vb, double *work, double *s,
                           int *perm, int *e, int *sweeps)
{
    const int k = m < n ? m : n, wide = m < n, len = wide ? n : m;
    double f1, f2;
    int i, j;
    if (!scan_finite_max(A, m * n, e)) {
        return 0;
    }
    pow2_factors(*e, &f1, &f2);
    for (j = 0; j < k; ++j) {
        for (i = 0; i < len; ++i) {
            double b = wide ? A[j * n + i] : A[i * n + j];
            work[j * len + i] = b * f1 * f2;
        }
    }
    *sweeps = factor_columns(len, k, want_vb ? k : 0, work, work + len * k, s, perm);
    return 1;
}

optri_status_t optri_svd(int m, int n, const double *A, double *U, double *S, double *V)
{
    double work[OPTRI_SVD_WORK(NMAX, NMAX)];
    return optri_svd_work(m, n, A, U, S, V, work);
}

optri_status_t optri_svd_work(int m, int n, const double *A, double *U, double *S, double *V,
                              double *work)
{
    double s[NMAX];
    int perm[NMAX];
    int k, len, wide, e, i, j, sweeps;

    if (!svd_size_ok(m, n)) {
        return OPTRI_ERR_SIZE;
    }
    k = m < n ? m : n;
    if (A == NULL || S == NULL) {
        fill_nan(U, m * k);
        fill_nan(S, k);
        fill_nan(V, n * k);
        return OPTRI_ERR_NULL;
    }
    wide = m < n;
    len = wide ? n : m;
    /* V_B is only needed for V_A (B = A) or U_A (B = A^T). */
    if (!load_and_factor(m, n, A, (wide ? U : V) != NULL, work, s, perm, &e, &sweeps)) {
        fill_nan(U, m * k);
        fill_nan(S, k);
        fill_nan(V, n * k);
        return OPTRI_ERR_NONFINITE;
    }

    for (j = 0; j < k; ++j) {
        const double *u = work + perm[j] * len;         /* left vector of B, length len */
        const double *v = work + len * k + perm[j] * k; /* right vector of B, length k  */
        S[j] = ldexp(s[perm[j]], e);
        /* B = A: U_A = U_B, V_A = V_B.  B = A^T: U_A = V_B, V_A = U_B. */
        if (U != NULL) {
            const double *ua = wide ? v : u;
            for (i = 0; i < m; ++i) {
                U[i * k + j] = ua[i];
            }
        }
        if (V != NULL) {
            const double *va = wide ? u : v;
            for (i = 0; i < n; ++i) {
                V[i * k + j] = va[i];
            }
        }
    }
    return sweeps > OPTRI_SVD_MAX_SWEEPS ? OPTRI_NOT_CONVERGED : OPTRI_OK;
}

optri_status_t optri_svd_columns(int n, double *work, double *S, int *perm)
{
    double s[NMAX];
    double f1, f2;
    int e, i, j, sweeps;
    if (n < 1 || n > NMAX) {
        return OPTRI_ERR_SIZE;
    }
    /* The scaling of load_and_factor(), in place: the same numbers. */
    if (!scan_finite_max(work, n * n, &e)) {
        return OPTRI_ERR_NONFINITE;
    }
    pow2_factors(e, &f1, &f2);
    for (i = 0; i < n * n; ++i) {
        work[i] = work[i] * f1 * f2;
    }
    sweeps = factor_columns(n, n, n, work, work + n * n, s, perm);
    for (j = 0; j < n; ++j) {
        S[j] = ldexp(s[perm[j]], e);
    }
    return sweeps > OPTRI_SVD_MAX_SWEEPS ? OPTRI_NOT_CONVERGED : OPTRI_OK;
}

optri_status_t optri_svd9(const double A[9][9], double U[9][9], double S[9], double V[9][9])
{
    /* Casts rather than &A[0][0], which would dereference a NULL A. */
    return optri_svd(9, 9, (const double *)A, (double *)U, S, (double *)V);
}

optri_status_t optri_pinv_rank(int m, int n, const double *A, int k, double *Apinv)
{
    double work[OPTRI_SVD_WORK(NMAX, NMAX)];
    return optri_pinv_rank_work(m, n, A, k, Apinv, work);
}

optri_status_t optri_pinv_rank_work(int m, int n, const double *A, int k, double *Apinv,
                                    double *work)
{
    double s[NMAX], S[NMAX], inv[NMAX];
    int perm[NMAX];
    double thr;
    int kk, len, wide, e, sweeps, i, r, c;

    if (!svd_size_ok(m, n)) {
        return OPTRI_ERR_SIZE;
    }
    kk = m < n ? m : n;
    if (A == NULL || Apinv == NULL) {
        fill_nan(Apinv, n * m);
        return OPTRI_ERR_NULL;
    }
    if (k < 0 || k > kk) {
        fill_nan(Apinv, n * m);
        return OPTRI_ERR_SIZE;
    }
    if (!load_and_factor(m, n, A, 1, work, s, perm, &e, &sweeps)) {
        fill_nan(Apinv, n * m);
        return OPTRI_ERR_NONFINITE;
    }
    wide = m < n;
    len = wide ? n : m;
    for (i = 0; i < kk; ++i) {
        S[i] = ldexp(s[perm[i]], e);
    }

    /* n * eps * s_1 is the size of the rounding noise the SVD leaves in the
     * singular values of a rank-deficient matrix; inverting anything at that
     * level would amplify noise, not signal.  "Keep" is written as s > thr,
     * so that an all-zero matrix (s_1 = thr = 0) keeps nothing. */
    thr = (double)n * DBL_EPSILON * S[0];
    for (i = 0; i < kk; ++i) {
        inv[i] = (i < k && S[i] > thr) ? 1.0 / S[i] : 0.0;
    }
    /* A_k^+ = V diag(inv) U^T (eq. 35); row r of V times column c of U^T,
     * read where the factorisation left them: u_i of B is column perm[i]
     * of work, v_i of B column perm[i] of the rotations (for B = A^T the
     * two swap roles, as in optri_svd_work()). */
    for (r = 0; r < n; ++r) {
        for (c = 0; c < m; ++c) {
            double acc = 0.0;
            for (i = 0; i < kk; ++i) {
                const double *u = work + perm[i] * len, *v = work + len * kk + perm[i] * kk;
                const double vr = wide ? u[r] : v[r], uc = wide ? v[c] : u[c];
                acc += vr * inv[i] * uc;
            }
            Apinv[r * m + c] = acc;
        }
    }
    return sweeps > OPTRI_SVD_MAX_SWEEPS ? OPTRI_NOT_CONVERGED : OPTRI_OK;
}

/*
 * Cyclic two-sided Jacobi on the full symmetric matrix a (n x n, row i at
 * a + i n), with the rotations accumulated in the columns Vt + j n of V, of
 * length nv (n, or 0 when no V is wanted).
 *
 * Pair (p, q) is rotated when |a_pq| > tol * sqrt(|a_pp|) * sqrt(|a_qq|):
 * the relative test of Demmel & Veselic, which for a positive definite
 * matrix (the J^T J of the correction step) gives every eigenvalue to small
 * relative error, not only the large ones.  Unlike the one-sided method the
 * rotated entry is set to an exact zero, so there is no dot-product noise
 * floor to respect and tol = eps.  The floor DBL_MIN keeps zero diagonals
 * (indefinite or zero matrices) from asking for off-diagonals below the
 * underflow threshold.  Written so that NaN makes the test false.
 * sqrt(|a_jj|) is cached in rt[j], since only two diagonal entries change
 * per rotation.
 *
 * Returns the number of sweeps, or OPTRI_SVD_MAX_SWEEPS + 1 at the cap.
 */
static int jacobi_sym(int n, int nv, double *a, double *Vt)
{
    const double tol = DBL_EPSILON;
    double rt[NMAX];
    int sweep, j;
    for (j = 0; j < n; ++j) {
        rt[j] = sqrt(fabs(a[j * n + j]));
    }
    for (sweep = 1; sweep <= OPTRI_SVD_MAX_SWEEPS; ++sweep) {
        int rotated = 0;
        int p, q, r;
        for (p = 0; p < n - 1; ++p) {
            for (q = p + 1; q < n; ++q) {
                double apq = a[p * n + q];
                double thr = tol * rt[p] * rt[q];
                double c, s, t;
                thr = thr > DBL_MIN ? thr : DBL_MIN;
                if (fabs(apq) > thr) {
                    t = rotation(a[p * n + p], a[q * n + q], apq, &c, &s);
                    /* The 2x2 block in closed form: exact zero off the
                     * diagonal, and a_pp - t a_pq is more accurate than
                     * c^2 a_pp - 2 c s a_pq + s^2 a_qq. */
                    a[p * n + p] -= t * apq;
                    a[q * n + q] += t * apq;
                    a[p * n + q] = 0.0;
                    a[q * n + p] = 0.0;
                    rt[p] = sqrt(fabs(a[p * n + p]));
                    rt[q] = sqrt(fabs(a[q * n + q]));
                    /* Rows and columns p, q together, keeping a symmetric. */
                    for (r = 0; r < n; ++r) {
                        double g, h;
                        if (r == p || r == q) {
                            continue;
                        }
                        g = a[r * n + p];
                        h = a[r * n + q];
                        a[r * n + p] = a[p * n + r] = c * g - s * h;
                        a[r * n + q] = a[q * n + r] = s * g + c * h;
                    }
                    rotate_rows(nv, Vt + p * n, Vt + q * n, c, s);
                    rotated = 1;
                }
            }
        }
        if (!rotated) {
            return sweep;
        }
    }
    return OPTRI_SVD_MAX_SWEEPS + 1;
}

/*
 * The upper triangle of the n x n matrix a (row i at a + i n) checked
 * finite, scaled by 2^-e and mirrored into the lower one, in place (a may
 * be the caller's A copied, or the caller's own matrix); then the sweeps,
 * the rotations at Vt, and d[j] the eigenvalue of column j (still scaled),
 * perm[] their descending order.  Returns 0 when the upper triangle holds
 * NaN or Inf (only it is read, so only it is checked: the lower one may
 * hold anything).
 */
static int scale_and_diagonalise(int n, int want_v, double *a, double *Vt, double *d, int *perm,
                                 int *e, int *sweeps)
{
    double f1, f2, amax = 0.0;
    int i, j;
    for (i = 0; i < n; ++i) {
        for (j = i; j < n; ++j) {
            double x = fabs(a[i * n + j]);
            if (!(x <= DBL_MAX)) {
                return 0;
            }
            amax = x > amax ? x : amax;
        }
    }
    *e = 0;
    if (amax > 0.0) {
        (void)frexp(amax, e);
    }
    pow2_factors(*e, &f1, &f2);
    for (i = 0; i < n; ++i) {
        for (j = i; j < n; ++j) {
            a[i * n + j] = a[j * n + i] = a[i * n + j] * f1 * f2;
        }
        for (j = 0; j < n; ++j) {
            Vt[i * n + j] = i == j ? 1.0 : 0.0;
        }
    }
    *sweeps = jacobi_sym(n, want_v ? n : 0, a, Vt);
    for (i = 0; i < n; ++i) {
        d[i] = a[i * n + i];
    }
    sort_descending(n, d, perm);
    return 1;
}

optri_status_t optri_symeig(int n, const double *A, double *w, double *V)
{
    double work[OPTRI_SYMEIG_WORK(NMAX)];
    return optri_symeig_work(n, A, w, V, work);
}

optri_status_t optri_symeig_work(int n, const double *A, double *w, double *V, double *work)
{
    double d[NMAX];
    int perm[NMAX];
    int i, j, e, sweeps;

    if (n < 1 || n > NMAX) {
        return OPTRI_ERR_SIZE;
    }
    if (A == NULL || w == NULL) {
        fill_nan(w, n);
        fill_nan(V, n * n);
        return OPTRI_ERR_NULL;
    }
    for (i = 0; i < n; ++i) {
        for (j = i; j < n; ++j) {
            work[i * n + j] = A[i * n + j];
        }
    }
    if (!scale_and_diagonalise(n, V != NULL, work, work + n * n, d, perm, &e, &sweeps)) {
        fill_nan(w, n);
        fill_nan(V, n * n);
        return OPTRI_ERR_NONFINITE;
    }
    for (j = 0; j < n; ++j) {
        w[j] = ldexp(d[perm[j]], e);
        if (V != NULL) {
            for (i = 0; i < n; ++i) {
                V[i * n + j] = work[n * n + perm[j] * n + i];
            }
        }
    }
    return sweeps > OPTRI_SVD_MAX_SWEEPS ? OPTRI_NOT_CONVERGED : OPTRI_OK;
}

optri_status_t optri_symeig_columns(int n, double *work, double *w, int *perm)
{
    double d[NMAX];
    int j, e, sweeps;
    if (n < 1 || n > NMAX) {
        return OPTRI_ERR_SIZE;
    }
    if (!scale_and_diagonalise(n, 1, work, work + n * n, d, perm, &e, &sweeps)) {
        return OPTRI_ERR_NONFINITE;
    }
    for (j = 0; j < n; ++j) {
        w[j] = ldexp(d[perm[j]], e);
    }
    return sweeps > OPTRI_SVD_MAX_SWEEPS ? OPTRI_NOT_CONVERGED : OPTRI_OK;
}
