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
    OPT_SIGMA,
    OPT_ROBUST,
    OPT_ROBUST_SIGMA,
    OPT_CONFIDENCE,
    OPT_MAX_REJECTED,
    OPT_ANGLE,
    OPT_MIN_ANGLE
};

void cli_args_usage(FILE *fp)
{
    fprintf(fp,
            "Usage: optri triangulate --camera P0.txt --camera P1.txt [--camera P2.txt ...]\n"
            "                         [--method optimal|linear] [--f0 %g] [-o out.csv]\n"
            "                         [--covariance [--sigma PX]] [--robust PX |\n"
            "                         --robust-sigma PX [--confidence P]] [--max-rejected N]\n"
            "                         [--angle] [--min-angle DEG]\n"
            "                         [points.txt]\n"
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
            "                     each coordinate, pixels): 0 (estimate) or 1e-6 to 1e6\n"
            "      --robust PX    leave out the views that disagree: a view is an inlier\n"
            "                     when its own reprojection error is at most PX pixels;\n"
            "                     a track that fails is answered from the largest set of\n"
            "                     its views that passes (least error among equals)\n"
            "      --robust-sigma PX  the same with the chi-square test: a set of n views\n"
            "                     passes when err_px2 / PX^2 is at most the --confidence\n"
            "                     quantile of chi^2 with 2n - 3 degrees of freedom\n"
            "      --confidence P for --robust-sigma, in (0, 1) (default 0.999)\n"
            "      --max-rejected N  the most views a track may lose (default 2); a\n"
            "                     failing n-view track costs up to sum C(n, r), r <= N,\n"
            "                     solves.  Both rules add the columns views,rejected: bit\n"
            "                     masks (bit k: view k) of the views used and left out\n",
            OPTRI_DEFAULT_F0, optri_method_max_views(OPTRI_METHOD_OPTIMAL),
            optri_method_max_views(OPTRI_METHOD_LINEAR), OPTRI_DEFAULT_F0);
    /* Two strings: C99 promises 4095 characters in one literal. */
    fprintf(fp,
            "      --angle        add the column angle_deg: the triangulation angle, the\n"
            "                     largest angle between the track's rays, degrees\n"
            "      --min-angle DEG  flag tracks whose rays meet below DEG degrees (0 to\n"
            "                     180): an ok track becomes small_angle (default 0: off)\n"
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
            "not_converged, behind_camera, degenerate, views_left_out, no_inliers (the\n"
            "two with a robust rule only), small_angle (--min-angle only) or\n"
            "bad_input.  A line that is not a track (wrong count, not a number, Inf, an\n"
            "empty field, one coordinate of a view missing, fewer than two views) gets\n"
            "bad_input and NaN values.\n"
            "\n"
            "Exit status: 0 every track answered (some may be bad_input); 1 a read or\n"
            "write error; 2 a usage error, or a camera, points or output file that\n"
            "cannot be used.\n",
            OPTRI_MAX_THREADS);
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

/* A value of one of the real options sigma_px (pixels) or min_angle_deg
 * (degrees), in the range the core accepts for it (its check decides). */
static int parse_real_option(const char *text, optri_option_t field, double *value)
{
    char *end;
    optri_options_t o = optri_options_default();
    const double v = strtod(text, &end);
    if (field == OPTRI_OPTION_SIGMA_PX) {
        o.sigma_px = v;
    } else {
        o.min_angle_deg = v;
    }
    if (end == text || *end != '\0' || optri_options_check(&o) != OPTRI_OPTION_NONE) {
        return -1;
    }
    *value = v;
    return 0;
}

/* The robust rule's numbers, through the core's check of a rule that is
 * on: robust_px (> 0), confidence (0, 1), max_rejected. */
static int parse_robust(const char *text, optri_option_t field, cli_args_t *args)
{
    char *end;
    optri_options_t o = optri_options_default();
    o.robust = args->robust != OPTRI_ROBUST_OFF ? args->robust : OPTRI_ROBUST_CHI2;
    o.robust_px = 1.0;
    if (field == OPTRI_OPTION_MAX_REJECTED) {
        errno = 0;
        long v = strtol(text, &end, 10);
        if (end == text || *end != '\0' || errno != 0 || v < INT_MIN || v > INT_MAX) {
            return -1;
        }
        o.max_rejected = (int)v;
    } else {
        const double v = strtod(text, &end);
        if (end == text || *end != '\0') {
            return -1;
        }
        if (field == OPTRI_OPTION_CONFIDENCE) {
            o.confidence = v;
        } else {
            o.robust_px = v;
        }
    }
    if (optri_options_check(&o) != OPTRI_OPTION_NONE) {
        return -1;
    }
    if (field == OPTRI_OPTION_MAX_REJECTED) {
        args->max_rejected = o.max_rejected;
    } else if (field == OPTRI_OPTION_CONFIDENCE) {
        args->confidence = o.confidence;
    } else {
        args->robust_px = o.robust_px;
    }
    return 0;
}

static int parse_f0(const char *text, double *f0)
{
    char *end;
    double v = strtod(text, &end);
    if (end == text || *end != '\0' || optri_f0_check(v) != OPTRI_OPTION_NONE) {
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
        {"robust", required_argument, NULL, OPT_ROBUST},
        {"robust-sigma", required_argument, NULL, OPT_ROBUST_SIGMA},
        {"confidence", required_argument, NULL, OPT_CONFIDENCE},
        {"max-rejected", required_argument, NULL, OPT_MAX_REJECTED},
        {"angle", no_argument, NULL, OPT_ANGLE},
        {"min-angle", required_argument, NULL, OPT_MIN_ANGLE},
        {"help", no_argument, NULL, 'h'},
        {"version", no_argument, NULL, OPT_VERSION},
        {NULL, 0, NULL, 0}};
    int opt;

    args->n_cameras = 0;
    args->method = OPTRI_METHOD_OPTIMAL;
    args->f0 = OPTRI_DEFAULT_F0;
    args->output_path = NULL;
    args->input_path = NULL;
    args->progress = 1;
    args->n_threads = 1;
    args->covariance = 0;
    args->sigma_px = 0.0;
    {
        const optri_options_t d = optri_options_default();
        args->robust = d.robust;
        args->robust_px = d.robust_px;
        args->confidence = d.confidence;
        args->max_rejected = d.max_rejected;
    }
    args->angle = 0;
    args->min_angle_deg = 0.0;
    int sigma_given = 0, confidence_given = 0, max_rejected_given = 0;

    if (argc < 2) {
        usage_error(err, "no command given", NULL);
        return CLI_ARGS_USAGE_ERROR;
    }
    if (strcmp(argv[1], "--help") == 0 || strcmp(argv[1], "-h") == 0) {
        cli_args_usage(out);
        return CLI_ARGS_DONE;
    }
    if (strcmp(argv[1], "--version") == 0) {
        fprintf(out, "optri %d.%d.%d\n", OPTRI_VERSION_MAJOR, OPTRI_VERSION_MINOR,
                OPTRI_VERSION_PATCH);
        return CLI_ARGS_DONE;
    }
    if (strcmp(argv[1], "triangulate") != 0) {
        usage_error(err, "unknown command", argv[1]);
        return CLI_ARGS_USAGE_ERROR;
    }

    /* Parse after the command: argv[1] plays the role of argv[0].  The
     * leading ':' makes a missing value its own case; opterr = 0 because
     * getopt's own messages would be prefixed with "triangulate:". */
    argc -= 1;
    argv += 1;
    opterr = 0;
    optind = 1;
    while ((opt = getopt_long(argc, argv, ":c:m:o:h", long_options, NULL)) != -1) {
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
            break;
        case 'm':
            if (strcmp(optarg, "optimal") == 0) {
                args->method = OPTRI_METHOD_OPTIMAL;
            } else if (strcmp(optarg, "linear") == 0) {
                args->method = OPTRI_METHOD_LINEAR;
            } else {
                usage_error(err, "--method must be optimal or linear, not", optarg);
                return CLI_ARGS_USAGE_ERROR;
            }
            break;
        case OPT_F0:
            if (parse_f0(optarg, &args->f0) != 0) {
                rule_error(err, "--f0", OPTRI_OPTION_F0, optarg);
                return CLI_ARGS_USAGE_ERROR;
            }
            break;
        case OPT_THREADS:
            if (parse_threads(optarg, &args->n_threads) != 0) {
                rule_error(err, "--threads", OPTRI_OPTION_N_THREADS, optarg);
                return CLI_ARGS_USAGE_ERROR;
            }
            break;
        case 'o':
            args->output_path = strcmp(optarg, "-") == 0 ? NULL : optarg;
            break;
        case OPT_COVARIANCE:
            args->covariance = 1;
            break;
        case OPT_SIGMA:
            if (parse_real_option(optarg, OPTRI_OPTION_SIGMA_PX, &args->sigma_px) != 0) {
                rule_error(err, "--sigma", OPTRI_OPTION_SIGMA_PX, optarg);
                return CLI_ARGS_USAGE_ERROR;
            }
            sigma_given = 1;
            break;
        case OPT_ROBUST:
        case OPT_ROBUST_SIGMA:
            if (args->robust != OPTRI_ROBUST_OFF) {
                usage_error(err, "give one of --robust and --robust-sigma, once; the extra is",
                            optarg);
                return CLI_ARGS_USAGE_ERROR;
            }
            args->robust = opt == OPT_ROBUST ? OPTRI_ROBUST_PX : OPTRI_ROBUST_CHI2;
            if (parse_robust(optarg, OPTRI_OPTION_ROBUST_PX, args) != 0) {
                rule_error(err, opt == OPT_ROBUST ? "--robust" : "--robust-sigma",
                           OPTRI_OPTION_ROBUST_PX, optarg);
                return CLI_ARGS_USAGE_ERROR;
            }
            break;
        case OPT_CONFIDENCE:
        case OPT_MAX_REJECTED: {
            const optri_option_t f =
                opt == OPT_CONFIDENCE ? OPTRI_OPTION_CONFIDENCE : OPTRI_OPTION_MAX_REJECTED;
            if (parse_robust(optarg, f, args) != 0) {
                rule_error(err, opt == OPT_CONFIDENCE ? "--confidence" : "--max-rejected", f,
                           optarg);
                return CLI_ARGS_USAGE_ERROR;
            }
            confidence_given |= opt == OPT_CONFIDENCE;
            max_rejected_given |= opt == OPT_MAX_REJECTED;
            break;
        }
        case OPT_ANGLE:
            args->angle = 1;
            break;
        case OPT_MIN_ANGLE:
            if (parse_real_option(optarg, OPTRI_OPTION_MIN_ANGLE_DEG, &args->min_angle_deg) != 0) {
                rule_error(err, "--min-angle", OPTRI_OPTION_MIN_ANGLE_DEG, optarg);
                return CLI_ARGS_USAGE_ERROR;
            }
            break;
        case OPT_NO_PROGRESS:
            args->progress = 0;
            break;
        case 'h':
            cli_args_usage(out);
            return CLI_ARGS_DONE;
        case OPT_VERSION:
            fprintf(out, "optri %d.%d.%d\n", OPTRI_VERSION_MAJOR, OPTRI_VERSION_MINOR,
                    OPTRI_VERSION_PATCH);
            return CLI_ARGS_DONE;
        case ':':
            usage_error(err, "option needs a value", argv[optind - 1]);
            return CLI_ARGS_USAGE_ERROR;
        default:
            usage_error(err, "unknown option", argv[optind - 1]);
            return CLI_ARGS_USAGE_ERROR;
        }
    }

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
    if (confidence_given && args->robust != OPTRI_ROBUST_CHI2) {
        usage_error(err, "--confidence sets the test of --robust-sigma, which is not given", NULL);
        return CLI_ARGS_USAGE_ERROR;
    }
    if (max_rejected_given && args->robust == OPTRI_ROBUST_OFF) {
        usage_error(err, "--max-rejected bounds --robust or --robust-sigma, neither given", NULL);
        return CLI_ARGS_USAGE_ERROR;
    }
    if (sigma_given && !args->covariance) {
        usage_error(err, "--sigma sets the noise of --covariance, which is not given", NULL);
        return CLI_ARGS_USAGE_ERROR;
    }
    return CLI_ARGS_RUN;
}
