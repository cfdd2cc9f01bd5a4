/*
 * cli_args.c -- getopt_long() over `optri triangulate ...`.
 */
#include "cli_args.h"

#include <errno.h>
#include <getopt.h>
#include <limits.h>
#include <stdlib.h>
#include <string.h>

/* Long-only options get codes outside the character range. */
enum {
    OPT_F0 = 256,
    OPT_THREADS,
    OPT_NO_PROGRESS,
    OPT_VERSION,
    OPT_COVARIANCE,
    OPT_SIGMA
};

void cli_args_usage(FILE *fp)
{
    fprintf(fp,
            "Usage: optri triangulate --camera P0.txt --camera P1.txt [--camera P2.txt ...]\n"
            "                         [--method optimal|linear] [--f0 %g] [-o out.csv]\n"
            "                         [--covariance [--sigma PX]] [points.txt]\n"
            "       optri --help | --version\n"
            "\n"
            "Triangulate point tracks seen by calibrated cameras: 2 to %d views for\n"
            "the optimal method, up to %d for the linear one.  A track needs only two\n"
            "of the views: it is triangulated from those it has.\n"
            "\n"
            "Options:\n"
            "  -c, --camera FILE  a 3x4 pixel projection matrix, three lines of four\n"
            "                     numbers (Oxford VGG .P format); one per view, in the\n"
            "                     order of the point columns\n"
            "  -m, --method NAME  optimal: maximum likelihood, optimal correction\n"
            "                     (default); linear: homogeneous least squares (DLT)\n"
            "      --f0 VALUE     scale constant, about the image size in pixels\n"
            "                     (default %g); the results do not depend on it\n"
            "  -o, --output FILE  write the CSV to FILE (default, or \"-\": standard output)\n"
            "      --covariance   add the columns cov_xx,cov_xy,cov_xz,cov_yy,cov_yz,cov_zz:\n"
            "                     the first-order covariance of X (world units^2), with\n"
            "                     the pixel noise estimated from each track's residual,\n"
            "                     sqrt(err_px2 / (2n - 3)) for n views, unless --sigma\n"
            "      --sigma PX     the pixel noise for --covariance (standard deviation of\n"
            "                     each coordinate, pixels)\n"
            "      --threads N    worker threads, 0 to %d (default 1; 0: one per CPU);\n"
            "                     the output does not depend on N\n"
            "      --no-progress  never show the progress bar (it is shown only when\n"
            "                     standard error is a terminal and the input is large)\n"
            "  -h, --help         print this help and exit\n"
            "      --version      print the version and exit\n"
            "\n"
            "Input: points.txt, or standard input when it is absent or \"-\".  One track\n"
            "per line: x y for each view in --camera order, in pixels, separated by\n"
            "white space or commas; \"nan nan\" or \"* *\" marks a view the track lacks.\n"
            "Lines starting with '#' and blank lines are skipped.\n"
            "\n"
            "Output: CSV, header X,Y,Z,err_px2,iterations,status,x0,y0,x1,y1,... and one\n"
            "row per track in input order.  err_px2 is the squared pixel distance from\n"
            "the observed to the corrected points x0,y0,..., summed over the views the\n"
            "track has (the corrected columns of the others are nan); status is ok,\n"
            "not_converged, behind_camera, degenerate or bad_input.  A line that is not a\n"
            "track (wrong count, not a number, Inf, an empty field, one coordinate of a\n"
            "view missing, fewer than two views) gets bad_input and NaN values.\n"
            "\n"
            "Exit status: 0 every track answered (some may be bad_input); 1 a read or\n"
            "write error; 2 a usage error, or a camera, points or output file that\n"
            "cannot be used.\n",
            OPTRI_DEFAULT_F0, optri_method_max_views(OPTRI_METHOD_OPTIMAL),
            optri_method_max_views(OPTRI_METHOD_LINEAR), OPTRI_DEFAULT_F0, OPTRI_MAX_THREADS);
}

static void usage_error(FILE *err, const char *what, const char *arg)
{
    if (arg != NULL) {
        fprintf(err, "optri: %s: '%s'\n", what, arg);
    } else {
        fprintf(err, "optri: %s\n", what);
    }
    fprintf(err, "\n");
    cli_args_usage(err);
}

/* A whole number in the range the core accepts for n_threads (the core's
 * check decides, so that the CLI cannot drift from it). */
static int parse_threads(const char *text, int *n)
{
    char *end;
    errno = 0;
    long v = strtol(text, &end, 10);
    optri_options_t o = optri_options_default();
    if (end == text || *end != '\0' || errno != 0 || v < INT_MIN || v > INT_MAX) {
        return -1;
    }
    o.n_threads = (int)v;
    if (optri_options_check(&o) != OPTRI_OPTION_NONE) {
        return -1;
    }
    *n = o.n_threads;
    return 0;
}

/* A number that is the whole of text (strtod); the callers' checks give
 * the range. */
static int parse_number(const char *text, double *v)
{
    char *end;
    double x = strtod(text, &end);
    if (end == text || *end != '\0') {
        return -1;
    }
    *v = x;
    return 0;
}

/* A pixel noise in the range the core accepts for sigma_px (its check
 * decides). */
static int parse_sigma(const char *text, double *sigma)
{
    optri_options_t o = optri_options_default();
    if (parse_number(text, &o.sigma_px) != 0 || optri_options_check(&o) != OPTRI_OPTION_NONE) {
        return -1;
    }
    *sigma = o.sigma_px;
    return 0;
}

static int parse_f0(const char *text, double *f0)
{
    double v;
    if (parse_number(text, &v) != 0 || optri_f0_check(v) != OPTRI_OPTION_NONE) {
        return -1;
    }
    *f0 = v;
    return 0;
}

/* "--NAME RULE, not" for the core's rule of a field. */
static void rule_error(FILE *err, const char *option, optri_option_t field, const char *arg)
{
    char what[160];
    snprintf(what, sizeof what, "%s %s, not", option, optri_option_rule(field));
    usage_error(err, what, arg);
}

/* Keep going: not an outcome of cli_args_parse(). */
#define CLI_ARGS_CONTINUE (-1)

/* The jobs of cli_args_parse(), in its order (defined after it). */
static void set_defaults(cli_args_t *args);
static int parse_command(int argc, char **argv, FILE *out, FILE *err);
static int apply_option(int opt, char **argv, cli_args_t *args, int *sigma_given, FILE *out,
                        FILE *err);
static int finish_args(int argc, char **argv, cli_args_t *args, int sigma_given, FILE *err);

cli_args_outcome_t cli_args_parse(int argc, char **argv, cli_args_t *args, FILE *out, FILE *err)
{
    static const struct option long_options[] = {
        {"camera", required_argument, NULL, 'c'},
        {"method", required_argument, NULL, 'm'},
        {"f0", required_argument, NULL, OPT_F0},
        {"output", required_argument, NULL, 'o'},
        {"threads", required_argument, NULL, OPT_THREADS},
        {"no-progress", no_argument, NULL, OPT_NO_PROGRESS},
        {"covariance", no_argument, NULL, OPT_COVARIANCE},
        {"sigma", required_argument, NULL, OPT_SIGMA},
        {"help", no_argument, NULL, 'h'},
        {"version", no_argument, NULL, OPT_VERSION},
        {NULL, 0, NULL, 0}};
    int opt, rc, sigma_given = 0;

    set_defaults(args);
    rc = parse_command(argc, argv, out, err);
    if (rc != CLI_ARGS_CONTINUE) {
        return (cli_args_outcome_t)rc;
    }
    /* Parse after the command: argv[1] plays the role of argv[0].  The
     * leading ':' makes a missing value its own case; opterr = 0 because
     * getopt's own messages would be prefixed with "triangulate:". */
    argc -= 1;
    argv += 1;
    opterr = 0;
    optind = 1;
    while ((opt = getopt_long(argc, argv, ":c:m:o:h", long_options, NULL)) != -1) {
        rc = apply_option(opt, argv, args, &sigma_given, out, err);
        if (rc != CLI_ARGS_CONTINUE) {
            return (cli_args_outcome_t)rc;
        }
    }
    return (cli_args_outcome_t)finish_args(argc, argv, args, sigma_given, err);
}

static void set_defaults(cli_args_t *args)
{
    args->n_cameras = 0;
    args->method = OPTRI_METHOD_OPTIMAL;
    args->f0 = OPTRI_DEFAULT_F0;
    args->output_path = NULL;
    args->input_path = NULL;
    args->progress = 1;
    args->n_threads = 1;
    args->covariance = 0;
    args->sigma_px = 0.0;
}

static void print_version(FILE *out)
{
    fprintf(out, "optri %d.%d.%d\n", OPTRI_VERSION_MAJOR, OPTRI_VERSION_MINOR,
            OPTRI_VERSION_PATCH);
}

/* argv[1]: --help, --version or the one command, triangulate. */
static int parse_command(int argc, char **argv, FILE *out, FILE *err)
{
    if (argc < 2) {
        usage_error(err, "no command given", NULL);
        return CLI_ARGS_USAGE_ERROR;
    }
    if (strcmp(argv[1], "--help") == 0 || strcmp(argv[1], "-h") == 0) {
        cli_args_usage(out);
        return CLI_ARGS_DONE;
    }
    if (strcmp(argv[1], "--version") == 0) {
        print_version(out);
        return CLI_ARGS_DONE;
    }
    if (strcmp(argv[1], "triangulate") != 0) {
        usage_error(err, "unknown command", argv[1]);
        return CLI_ARGS_USAGE_ERROR;
    }
    return CLI_ARGS_CONTINUE;
}

/* One option from getopt_long() into *args. */
static int apply_option(int opt, char **argv, cli_args_t *args, int *sigma_given, FILE *out,
                        FILE *err)
{
    switch (opt) {
    case 'c':
        if (args->n_cameras == OPTRI_MAX_VIEWS) {
            char what[64];
            snprintf(what, sizeof what, "more than %d --camera options; the extra one is",
                     OPTRI_MAX_VIEWS);
            usage_error(err, what, optarg);
            return CLI_ARGS_USAGE_ERROR;
        }
        args->camera_paths[args->n_cameras++] = optarg;
        return CLI_ARGS_CONTINUE;
    case 'm':
        if (strcmp(optarg, "optimal") == 0) {
            args->method = OPTRI_METHOD_OPTIMAL;
        } else if (strcmp(optarg, "linear") == 0) {
            args->method = OPTRI_METHOD_LINEAR;
        } else {
            usage_error(err, "--method must be optimal or linear, not", optarg);
            return CLI_ARGS_USAGE_ERROR;
        }
        return CLI_ARGS_CONTINUE;
    case OPT_F0:
        if (parse_f0(optarg, &args->f0) != 0) {
            rule_error(err, "--f0", OPTRI_OPTION_F0, optarg);
            return CLI_ARGS_USAGE_ERROR;
        }
        return CLI_ARGS_CONTINUE;
    case OPT_THREADS:
        if (parse_threads(optarg, &args->n_threads) != 0) {
            rule_error(err, "--threads", OPTRI_OPTION_N_THREADS, optarg);
            return CLI_ARGS_USAGE_ERROR;
        }
        return CLI_ARGS_CONTINUE;
    case 'o':
        args->output_path = strcmp(optarg, "-") == 0 ? NULL : optarg;
        return CLI_ARGS_CONTINUE;
    case OPT_COVARIANCE:
        args->covariance = 1;
        return CLI_ARGS_CONTINUE;
    case OPT_SIGMA:
        if (parse_sigma(optarg, &args->sigma_px) != 0) {
            rule_error(err, "--sigma", OPTRI_OPTION_SIGMA_PX, optarg);
            return CLI_ARGS_USAGE_ERROR;
        }
        *sigma_given = 1;
        return CLI_ARGS_CONTINUE;
    case OPT_NO_PROGRESS:
        args->progress = 0;
        return CLI_ARGS_CONTINUE;
    case 'h':
        cli_args_usage(out);
        return CLI_ARGS_DONE;
    case OPT_VERSION:
        print_version(out);
        return CLI_ARGS_DONE;
    case ':':
        usage_error(err, "option needs a value", argv[optind - 1]);
        return CLI_ARGS_USAGE_ERROR;
    default:
        usage_error(err, "unknown option", argv[optind - 1]);
        return CLI_ARGS_USAGE_ERROR;
    }
}

/* The points file after the options, and what the options must add up to. */
static int finish_args(int argc, char **argv, cli_args_t *args, int sigma_given, FILE *err)
{
    if (optind < argc) {
        args->input_path = strcmp(argv[optind], "-") == 0 ? NULL : argv[optind];
        optind++;
    }
    if (optind < argc) {
        usage_error(err, "more than one points file given; the extra one is", argv[optind]);
        return CLI_ARGS_USAGE_ERROR;
    }
    if (args->n_cameras < 2) {
        usage_error(err, "at least two --camera files are needed", NULL);
        return CLI_ARGS_USAGE_ERROR;
    }
    if (args->n_cameras > optri_method_max_views(args->method)) {
        char what[128];
        snprintf(what, sizeof what,
                 "the %s method serves 2 to %d cameras, not %d; use --method linear for more",
                 args->method == OPTRI_METHOD_OPTIMAL ? "optimal" : "linear",
                 optri_method_max_views(args->method), args->n_cameras);
        usage_error(err, what, NULL);
        return CLI_ARGS_USAGE_ERROR;
    }
    if (sigma_given && !args->covariance) {
        usage_error(err, "--sigma sets the noise of --covariance, which is not given", NULL);
        return CLI_ARGS_USAGE_ERROR;
    }
    return CLI_ARGS_RUN;
}
