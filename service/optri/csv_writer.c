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

void csv_write_header(FILE *fp, int n_views)
{
    int k;
    fputs("X,Y,Z,err_px2,iterations,status", fp);
    for (k = 0; k < n_views; k++) {
        fprintf(fp, ",x%d,y%d", k, k);
    }
    fputc('\n', fp);
}

void csv_write_result(FILE *fp, int n_views, const optri_result_t *res)
{
    int k;
    if (res->status < 0) {
        csv_write_bad_input(fp, n_views);
        return;
    }
    put_number(fp, res->X_world[0]);
    fputc(',', fp);
    put_number(fp, res->X_world[1]);
    fputc(',', fp);
    put_number(fp, res->X_world[2]);
    fputc(',', fp);
    put_number(fp, res->err_px2);
    fprintf(fp, ",%d,%s", res->iterations, csv_status_word(res->status));
    for (k = 0; k < n_views; k++) {
        fputc(',', fp);
        put_number(fp, res->x_corr_pix[k][0]);
        fputc(',', fp);
        put_number(fp, res->x_corr_pix[k][1]);
    }
    fputc('\n', fp);
}

void csv_write_bad_input(FILE *fp, int n_views)
{
    int k;
    fputs("nan,nan,nan,nan,0,bad_input", fp);
    for (k = 0; k < n_views; k++) {
        fputs(",nan,nan", fp);
    }
    fputc('\n', fp);
}
