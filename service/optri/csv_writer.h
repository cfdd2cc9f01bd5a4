/*
 * csv_writer.h -- the output of `optri triangulate`: a CSV file with
 *   X,Y,Z,err_px2,iterations,status,x0,y0,x1,y1,...[,cov_xx,...,cov_zz]
 * and one row per track.  Numbers are printed with %.17g, enough digits for
 * every double to read back exactly; NaN is always "nan" (never "-nan").
 */
#ifndef OPTRI_SERVICE_CSV_WRITER_H
#define OPTRI_SERVICE_CSV_WRITER_H

#include <stdio.h>

#include "optri/optri.h"

/* The status column's word for s: ok, not_converged, behind_camera,
 * degenerate, and bad_input for every caller error (negative s). */
const char *csv_status_word(optri_status_t s);

/* The header row for n_views views, with the six covariance columns
 * cov_xx,cov_xy,cov_xz,cov_yy,cov_yz,cov_zz when cov is non-zero, then
 * views,rejected when robust is non-zero (an outlier rule is on), then
 * angle_deg when angle is. */
void csv_write_header(FILE *fp, int n_views, int cov, int robust, int angle);

/* One row: the point X, its error, iterations and status, the n_views
 * corrected points x_corr (NaN for a view the track lacks), when cov is
 * not NULL the upper triangle of the 3x3 covariance, when masks is not
 * NULL the bit masks masks[0] (views used) and masks[1] (views rejected),
 * as integers (bit k: view k), then *angle when angle is not NULL.  A
 * negative status gives a bad_input row. */
void csv_write_row(FILE *fp, int n_views, const double X[3], double err_px2, int iterations,
                   optri_status_t status, const double (*x_corr)[2], const double (*cov)[3],
                   const uint32_t masks[2], const double *angle);

/* A bad_input row: NaN everywhere, 0 iterations, masks 0, angle NaN (cov,
 * robust, angle: as in the header). */
void csv_write_bad_input(FILE *fp, int n_views, int cov, int robust, int angle);

#endif /* OPTRI_SERVICE_CSV_WRITER_H */
