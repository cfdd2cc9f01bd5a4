/*
 * camera_file.c -- a 3x4 projection matrix from a text file.
 */
#include "camera_file.h"

#include <errno.h>
#include <stdio.h>
#include <string.h>

#include "record_reader.h"

int camera_file_read(const char *path, double P_pix[3][4], char *err, size_t err_size)
{
    const size_t n_cols = 4;
    record_reader_t reader;
    record_t rec;
    double row[4];
    char why[128];
    int n_rows = 0;
    int got = 0;
    int failed = 0;
    FILE *fp = fopen(path, "r");

    if (fp == NULL) {
        snprintf(err, err_size, "cannot open: %s", strerror(errno));
        return -1;
    }
    record_reader_init(&reader, fp, n_cols);
    while (!failed && (got = record_reader_next(&reader, row, &rec)) == 1) {
        if (rec.status != RECORD_OK) {
            snprintf(err, err_size, "line %ld: %s (a camera is three lines of four numbers)",
                     rec.line, record_describe(&rec, n_cols, why, sizeof why));
            failed = 1;
        } else if (n_rows == 3) {
            snprintf(err, err_size,
                     "line %ld: more than three rows (a camera is three lines of four numbers)",
                     rec.line);
            failed = 1;
        } else {
            memcpy(P_pix[n_rows], row, sizeof row);
            n_rows++;
        }
    }
    if (!failed && got < 0) {
        snprintf(err, err_size, "cannot read: %s", strerror(reader.read_error));
        failed = 1;
    }
    if (!failed && n_rows < 3) {
        snprintf(err, err_size, "found %d row%s of numbers, expected three lines of four numbers",
                 n_rows, n_rows == 1 ? "" : "s");
        failed = 1;
    }
    fclose(fp);
    return failed ? -1 : 0;
}
