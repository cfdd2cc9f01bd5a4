/*
 * main.c -- `optri triangulate`: the optri library as a command-line filter.
 *
 *   optri triangulate --camera P0.txt --camera P1.txt [--camera P2.txt ...]
 *                     [--method optimal|linear] [--f0 600] [-o out.csv]
 *                     [--covariance [--sigma PX]] [points.txt]
 *
 * Everything that can be checked before the first row is written is checked
 * first (the arguments, every camera, the rig, the input, the output), so a
 * run that will fail fails with exit status 2 and an untouched output file.
 * After that, every input track gets exactly one row: a line that is not a
 * track gets a bad_input row and the run goes on.
 */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "camera_file.h"
#include "cli_args.h"
#include "optri/optri.h"
#include "progress.h"
#include "track_stream.h"

enum {
    EXIT_RUN_ERROR = 1,
    EXIT_SETUP_ERROR = 2
};

/* Output buffer: rows are ~200 bytes, and stdout to a pipe would otherwise
 * be flushed every 4 KiB. */
#define OUTPUT_BUFFER_SIZE (1 << 16)

static int load_cameras(const cli_args_t *args, double P_pix[][3][4])
{
    int k;
    for (k = 0; k < args->n_cameras; k++) {
        char err[256];
        if (camera_file_read(args->camera_paths[k], P_pix[k], err, sizeof err) != 0) {
            fprintf(stderr, "optri: camera file %s: %s\n", args->camera_paths[k], err);
            return -1;
        }
    }
    return 0;
}

/* The rig, and the core's verdict on it for the chosen method
 * (optri_rig_supports): a rig that determines no point is refused, since
 * every row would say degenerate. */
static int init_rig(const cli_args_t *args, const double P_pix[][3][4], optri_rig_t *rig)
{
    optri_status_t st = optri_rig_init(rig, args->n_cameras, P_pix, args->f0);
    const char *bad = rig->bad_camera >= 0 && rig->bad_camera < args->n_cameras
                          ? args->camera_paths[rig->bad_camera]
                          : "(unknown)";
    int k;

    if (st >= 0) {
        st = optri_rig_supports(rig, args->method);
    }
    switch (st) {
    case OPTRI_OK:
        return 0;
    case OPTRI_ERR_CAMERA:
        fprintf(stderr,
                "optri: camera file %s: the projection matrix is rank-deficient "
                "(rank < 3): it is not a camera\n",
                bad);
        return -1;
    case OPTRI_ERR_NONFINITE:
        fprintf(stderr, "optri: camera file %s: the projection matrix holds NaN or Inf\n", bad);
        return -1;
    case OPTRI_DEGENERATE:
        fprintf(stderr, "optri: camera centres coincide, so the rig is degenerate (cameras:");
        for (k = 0; k < args->n_cameras; k++) {
            fprintf(stderr, " %s", args->camera_paths[k]);
        }
        /* Which rule the core applied (optri_rig_supports): all centres
         * are one, or a two- or three-view optimal rig has a shared one. */
        fputs(rig->n_centres < 2
                  ? "); every camera has the same centre, so no point is determined\n"
                  : "); the optimal method with two or three cameras needs every camera to "
                    "have its own centre (--method linear, or a fourth camera, needs only two "
                    "distinct ones)\n",
              stderr);
        return -1;
    default:
        fprintf(stderr, "optri: cannot use these cameras: %s\n", optri_status_str(st));
        return -1;
    }
}

static FILE *open_input(const char *path, unsigned long long *size)
{
    struct stat sb;
    FILE *fp = path != NULL ? fopen(path, "r") : stdin;
    const char *name = path != NULL ? path : "(standard input)";

    *size = 0;
    if (fp == NULL) {
        fprintf(stderr, "optri: points file %s: cannot open: %s\n", name, strerror(errno));
        return NULL;
    }
    if (fstat(fileno(fp), &sb) == 0) {
        if (S_ISDIR(sb.st_mode)) {
            fprintf(stderr, "optri: points file %s: is a directory\n", name);
            if (fp != stdin) {
                fclose(fp);
            }
            return NULL;
        }
        /* A regular file (also stdin redirected from one) has a size to
         * measure progress against; a pipe does not. */
        if (S_ISREG(sb.st_mode) && sb.st_size > 0) {
            *size = (unsigned long long)sb.st_size;
        }
    }
    return fp;
}

static FILE *open_output(const char *path, FILE *in)
{
    struct stat out_sb, in_sb;
    FILE *fp;

    if (path == NULL) {
        return stdout;
    }
    /* Opening for writing truncates: refuse before destroying the input. */
    if (stat(path, &out_sb) == 0 && fstat(fileno(in), &in_sb) == 0 &&
        out_sb.st_dev == in_sb.st_dev && out_sb.st_ino == in_sb.st_ino) {
        fprintf(stderr, "optri: output file %s is the points file\n", path);
        return NULL;
    }
    fp = fopen(path, "w");
    if (fp == NULL) {
        fprintf(stderr, "optri: output file %s: cannot open: %s\n", path, strerror(errno));
    }
    return fp;
}

static void report_bad_input(const track_stream_stats_t *stats)
{
    long n_bad = stats->by_status[TRACK_BAD_INPUT];
    if (n_bad == 0) {
        return;
    }
    if (stats->first_bad_line > 0) {
        fprintf(stderr,
                "optri: warning: %ld of %ld tracks are bad_input; the first is line %ld: %s\n",
                n_bad, stats->tracks, stats->first_bad_line, stats->first_bad_reason);
    } else {
        fprintf(stderr, "optri: warning: %ld of %ld tracks are bad_input\n", n_bad, stats->tracks);
    }
}

int main(int argc, char **argv)
{
    cli_args_t args;
    double P_pix[OPTRI_MAX_VIEWS][3][4];
    optri_rig_t rig;
    optri_options_t opt;
    unsigned long long in_size;
    FILE *in, *out;
    progress_t progress;
    track_stream_stats_t stats;
    track_stream_outcome_t outcome;
    const char *in_name, *out_name;
    int to_terminal, status = 0;

    switch (cli_args_parse(argc, argv, &args, stdout, stderr)) {
    case CLI_ARGS_RUN:
        break;
    case CLI_ARGS_DONE:
        return fflush(stdout) == 0 ? 0 : EXIT_RUN_ERROR;
    default:
        return EXIT_SETUP_ERROR;
    }
    if (load_cameras(&args, P_pix) != 0 ||
        init_rig(&args, (const double(*)[3][4])P_pix, &rig) != 0) {
        return EXIT_SETUP_ERROR;
    }
    opt = optri_options_default();
    opt.method = args.method;
    opt.n_threads = args.n_threads;
    opt.sigma_px = args.sigma_px;
    opt.robust = args.robust;
    opt.robust_px = args.robust_px;
    opt.confidence = args.confidence;
    opt.max_rejected = args.max_rejected;
    opt.min_angle_deg = args.min_angle_deg;

    in = open_input(args.input_path, &in_size);
    if (in == NULL) {
        return EXIT_SETUP_ERROR;
    }
    out = open_output(args.output_path, in);
    if (out == NULL) {
        return EXIT_SETUP_ERROR;
    }
    setvbuf(out, NULL, _IOFBF, OUTPUT_BUFFER_SIZE);
    in_name = args.input_path != NULL ? args.input_path : "(standard input)";
    out_name = args.output_path != NULL ? args.output_path : "(standard output)";

    /* The bar goes to stderr only when that is a terminal, and not when the
     * rows themselves scroll past on the same terminal. */
    to_terminal =
        args.progress && isatty(STDERR_FILENO) && !(out == stdout && isatty(STDOUT_FILENO));
    progress_init(&progress, to_terminal ? stderr : NULL, in_size);

    outcome =
        track_stream_run(&rig, &opt, args.covariance, args.angle, in, out, &progress, &stats);
    progress_finish(&progress, stats.bytes_read, stats.tracks);

    switch (outcome) {
    case TRACK_STREAM_OK:
        break;
    case TRACK_STREAM_READ_ERROR:
        fprintf(stderr, "optri: points file %s: read error after %ld tracks: %s\n", in_name,
                stats.tracks, strerror(stats.read_errno));
        status = EXIT_RUN_ERROR;
        break;
    case TRACK_STREAM_NO_MEMORY:
        fprintf(stderr, "optri: out of memory\n");
        status = EXIT_RUN_ERROR;
        break;
    case TRACK_STREAM_BATCH_ERROR:
        fprintf(stderr, "optri: the library refused a batch (%s); its rows are bad_input\n",
                optri_status_str(stats.batch_status));
        status = EXIT_RUN_ERROR;
        break;
    }
    report_bad_input(&stats);

    if (in != stdin) {
        fclose(in);
    }
    if (fflush(out) != 0 || ferror(out) || (out != stdout && fclose(out) != 0)) {
        fprintf(stderr, "optri: output %s: write error: %s\n", out_name, strerror(errno));
        status = EXIT_RUN_ERROR;
    }
    return status;
}
