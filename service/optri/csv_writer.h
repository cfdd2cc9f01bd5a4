/*
 * csv_writer.h -- the output of `optri triangulate`: a CSV file with
 *   X,Y,Z,err_px2,iterations,status,x0,y0,x1,y1,...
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

/* The header row for n_views views. */
void csv_write_header(FILE *fp, int n_views);

/* One row from a result.  A negative status gives a bad_input row. */
void csv_write_result(FILE *fp, int n_views, const optri_result_t *res);

/* A bad_input row: NaN everywhere, 0 iterations. */
void csv_write_bad_input(FILE *fp, int n_views);

#endif /* OPTRI_SERVICE_CSV_WRITER_H */
