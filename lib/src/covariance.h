/*
 * covariance.h (internal) -- the KCR covariance of a triangulated point
 * (covariance.c), computed only when a caller asks for it.
 */
#ifndef OPTRI_SRC_COVARIANCE_H
#define OPTRI_SRC_COVARIANCE_H

#include "optri/optri.h"

/*
 * V = sigma2 (sum_k A_k^T A_k)^-1, A_k the pixel Jacobian of view k at X.
 *
 * @param[in]  n       views the point was seen in.
 * @param[in]  P_pix   the rig's pixel matrices.
 * @param[in]  idx     the n views' indices into P_pix (NULL: 0 .. n - 1).
 * @param[in]  X       the point (world frame, finite).
 * @param[in]  sigma2  pixel noise variance (px^2), >= 0.
 * @param[out] V       world units^2; NaN when not OPTRI_OK.
 * @return OPTRI_OK; OPTRI_DEGENERATE when X is not finite, lies on a
 *         principal plane, or its rays are parallel (no finite covariance).
 */
optri_status_t optri_covariance(int n, const double P_pix[][3][4], const int idx[],
                                const double X[3], double sigma2, double V[3][3]);

/*
 * The covariance of a finished point seen in `views` (a bit mask of rig
 * views) with error err_px2 and status `status`: sigma_px > 0 as given,
 * else estimated as sqrt(err_px2 / (2n - 3)).  *sigma_used (may be NULL)
 * gets the sigma, NaN unless OPTRI_OK.  Returns `status` when it is a
 * caller error, OPTRI_DEGENERATE when the status says the data do not
 * determine the point (optri_status_determined()), OPTRI_ERR_SIZE for
 * fewer than two views, else as optri_covariance().
 */
optri_status_t optri_point_covariance(const optri_rig_t *rig, const double X_world[3],
                                      uint32_t views, double err_px2, optri_status_t status,
                                      double sigma_px, double V[3][3], double *sigma_used);

#endif
