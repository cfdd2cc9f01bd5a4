/*
 * csv_writer.c -- rows of results, in the one format the tests and the
 * acceptance checks read.
 */
#include "csv_writer.h"

#include <math.h>

const char *csv_status_word(optri_status_t s)
{
    /* The library's words for the numerical outcomes are stable (status.c)
     * and are the CLI's too; every caller error of a track is "bad_input". */
    return s < 0 ? "bad_input" : optri_status_str(s);
}

static void put_number(FILE *fp, double v)
{
    /* glibc prints a NaN with its sign bit set as "-nan"; readers differ on
     * whether they accept that, so every NaN is written the same way. */
    if (isnan(v)) {
        fputs("nan", fp);
    } else {
        fprintf(fp, "%.17g", v);
    }
}

void csv_write_header(FILE *fp, int n_views, int cov, int robust, int angle)
{
    int k;
    fputs("X,Y,Z,err_px2,iterations,status", fp);
    for (k = 0; k < n_views; k++) {
        fprintf(fp, ",x%d,y%d", k, k);
    }
    if (cov) {
        fputs(",cov_xx,cov_xy,cov_xz,cov_yy,cov_yz,cov_zz", fp);
    }
    if (robust) {
        fputs(",views,rejected", fp);
    }
    if (angle) {
        fputs(",angle_deg", fp);
    }
    fputc('\n', fp);
}

void csv_write_row(FILE *fp, int n_views, const double X[3], double err_px2, int iterations,
                   optri_status_t status, const double (*x_corr)[2], const double (*cov)[3],
                   const uint32_t masks[2], const double *angle)
{
    /* The upper triangle, row by row. */
    static const int cov_r[6] = {0, 0, 0, 1, 1, 2}, cov_c[6] = {0, 1, 2, 1, 2, 2};
    int k;
    if (status < 0) {
        csv_write_bad_input(fp, n_views, cov != NULL, masks != NULL, angle != NULL);
        return;
    }
    put_number(fp, X[0]);
    fputc(',', fp);
    put_number(fp, X[1]);
    fputc(',', fp);
    put_number(fp, X[2]);
    fputc(',', fp);
    put_number(fp, err_px2);
    fprintf(fp, ",%d,%s", iterations, csv_status_word(status));
    for (k = 0; k < n_views; k++) {
        fputc(',', fp);
        put_number(fp, x_corr[k][0]);
        fputc(',', fp);
        put_number(fp, x_corr[k][1]);
    }
    if (cov != NULL) {
        for (k = 0; k < 6; k++) {
            fputc(',', fp);
            put_number(fp, cov[cov_r[k]][cov_c[k]]);
        }
    }
    if (masks != NULL) {
        fprintf(fp, ",%lu,%lu", (unsigned long)masks[0], (unsigned long)masks[1]);
    }
    if (angle != NULL) {
        fputc(',', fp);
        put_number(fp, *angle);
    }
    fputc('\n', fp);
}

void csv_write_bad_input(FILE *fp, int n_views, int cov, int robust, int angle)
{
    int k;
    fputs("nan,nan,nan,nan,0,bad_input", fp);
    for (k = 0; k < n_views; k++) {
        fputs(",nan,nan", fp);
    }
    if (cov) {
        fputs(",nan,nan,nan,nan,nan,nan", fp);
    }
    if (robust) {
        fputs(",0,0", fp);
    }
    if (angle) {
        fputs(",nan", fp);
    }
    fputc('\n', fp);
}
