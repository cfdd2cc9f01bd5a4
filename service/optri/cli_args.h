/*
 * cli_args.h -- the command line of `optri triangulate`.
 */
#ifndef OPTRI_SERVICE_CLI_ARGS_H
#define OPTRI_SERVICE_CLI_ARGS_H

#include <stdio.h>

#include "optri/optri.h"

typedef struct cli_args {
    const char *camera_paths[OPTRI_MAX_VIEWS]; /* in --camera order */
    int n_cameras;
    optri_method_t method;   /* default optimal */
    double f0;               /* default OPTRI_DEFAULT_F0 */
    const char *output_path; /* NULL: standard output */
    const char *input_path;  /* NULL: standard input */
    int progress;            /* 0 after --no-progress */
    int n_threads;           /* batch worker threads, default 1; 0: one per CPU
                                (the range is the core's, optri_options_check) */
    int covariance;          /* --covariance: six covariance columns */
    double sigma_px;         /* --sigma: pixel noise for them; 0: estimated */
    optri_robust_t robust;   /* --robust (PX), --robust-sigma (CHI2), else OFF */
    double robust_px;        /* their pixels: the threshold, or sigma        */
    double confidence;       /* --confidence, for --robust-sigma             */
    int max_rejected;        /* --max-rejected                               */
    int angle;               /* --angle: the angle_deg column */
    double min_angle_deg;    /* --min-angle: the core's opt-in flag; 0: off */
} cli_args_t;

typedef enum cli_args_outcome {
    CLI_ARGS_RUN = 0,        /* args filled in: go ahead */
    CLI_ARGS_DONE = 1,       /* --help or --version was served: exit 0 */
    CLI_ARGS_USAGE_ERROR = 2 /* a message and the usage went to err: exit 2 */
} cli_args_outcome_t;

/*
 * Parse argv (argv[0] the program, argv[1] the command).  Help and version
 * go to out, errors and the usage to err.  Uses getopt_long(), so it is not
 * re-entrant; call it once.
 */
cli_args_outcome_t cli_args_parse(int argc, char **argv, cli_args_t *args, FILE *out, FILE *err);

/* The usage text, with the defaults. */
void cli_args_usage(FILE *fp);

#endif /* OPTRI_SERVICE_CLI_ARGS_H */
