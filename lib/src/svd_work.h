/*
 * svd_work.h (internal) -- the SVD, the truncated pseudo-inverse and the
 * symmetric eigensolver of optri/svd.h with the working storage passed in,
 * sized by the call instead of by OPTRI_SVD_MAX (svd.c).
 *
 * Why.  The public functions accept any size up to OPTRI_SVD_MAX, so their
 * scratch is two OPTRI_SVD_MAX^2 matrices (16 KB at OPTRI_MAX_VIEWS = 16,
 * 4 KB even in a three-view build), whatever the call.  The core's own
 * calls are small and of known size -- 3 x 4, 9 x 6, 2n x 4, 9 x 9 -- and
 * with these a call holds what its matrix needs (lib/README.md, "Memory
 * budget").  The arithmetic is that of the public functions, to the bit:
 * only the stride of the packed columns differs.
 */
#ifndef OPTRI_SRC_SVD_WORK_H
#define OPTRI_SRC_SVD_WORK_H

#include "optri/svd.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Doubles of workspace for an m x n SVD or pseudo-inverse: the k = min(m, n)
 * working columns of length max(m, n), and the k x k rotations.  A
 * constant expression for constant m, n, so that a caller sizes an array
 * with it. */
#define OPTRI_SVD_WORK(m, n)                             \
    (((m) < (n) ? (n) : (m)) * ((m) < (n) ? (m) : (n)) + \
     ((m) < (n) ? (m) : (n)) * ((m) < (n) ? (m) : (n)))

/* Doubles of workspace for an n x n symmetric eigen-decomposition: the
 * matrix and its rotations. */
#define OPTRI_SYMEIG_WORK(n) (2 * (n) * (n))

/* optri_svd(), optri_pinv_rank(), optri_symeig() with `work` of
 * OPTRI_SVD_WORK(m, n) (OPTRI_SYMEIG_WORK(n)) doubles; same contracts.
 * work is overwritten. */
optri_status_t optri_svd_work(int m, int n, const double *A, double *U, double *S, double *V,
                              double *work);
optri_status_t optri_pinv_rank_work(int m, int n, const double *A, int k, double *Apinv,
                                    double *work);
optri_status_t optri_symeig_work(int n, const double *A, double *w, double *V, double *work);

/*
 * The SVD of a square n x n matrix A that the caller has written into the
 * workspace as its columns, work[j * n + i] = A[i][j] (OPTRI_SVD_WORK(n, n)
 * doubles), left where it is: for a caller whose matrix is too big to hold
 * twice more (the 2n x 2n system of n-view correction, correctN.c).
 *
 * On return S[j] are the singular values, descending, and the vectors of
 * S[j] are u_j = work + perm[j] * n and v_j = work + n * n + perm[j] * n
 * (unit columns; u_j completed where S[j] = 0).  The numbers are those of
 * optri_svd(n, n, A, U, S, V): U[i][j] = u_j[i], V[i][j] = v_j[i].
 * @return as optri_svd(): OPTRI_OK, OPTRI_NOT_CONVERGED, OPTRI_ERR_SIZE,
 *         OPTRI_ERR_NONFINITE (nothing useful in work then).
 */
optri_status_t optri_svd_columns(int n, double *work, double *S, int *perm);

/*
 * The same for the symmetric eigen-decomposition: the upper triangle of
 * the n x n matrix A in work[i * n + j], j >= i (OPTRI_SYMEIG_WORK(n)
 * doubles; the lower triangle is overwritten, never read).  On return w[j]
 * are the eigenvalues, descending, and the eigenvector of w[j] is
 * work + n * n + perm[j] * n: those of optri_symeig(n, A, w, V).
 */
optri_status_t optri_symeig_columns(int n, double *work, double *w, int *perm);

#ifdef __cplusplus
}
#endif

#endif
