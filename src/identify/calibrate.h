/* calibrate.h — fitting scene values to a recording by re-simulating it.
 *
 * A problem is a scene text (with every fixed edit as --set overrides), a
 * recording (recording.h) and the parameters to fit. Each evaluation loads the
 * scene with the parameters' values, runs its test in memory (run_model, every
 * step logged) and compares it with the recording:
 *
 *   prediction  p_c(t_i) = g_c z_c(t_i - shift - d_c) + o_c
 *   residual    r_ci = (y_ci - p_c(t_i)) / w_c
 *
 * z_c: the simulated sensor, linear between steps (held before t = 0 and after
 * the end); g_c, d_c: a sensor gain and delay (1 and 0 unless fitted as
 * parameters); w_c: the recording's RMS about its mean on the samples used, so
 * that channels of different units weigh alike. The alignment is profiled out
 * of every evaluation: the offsets o_c in closed form (the mean residual on the
 * fit samples) and the time shift (|shift - shift0| <= max_shift) by a grid search then
 * golden-section refinement. The objective is SSR = sum of r^2 over the fit
 * samples (mask 1); held-out samples (mask 2) are compared but not fitted.
 *
 * The optimiser is NLopt's BOBYQA (derivative-free, within bounds) on scaled
 * variables: u = ln(v) for a log-scaled (positive) parameter, else v, each
 * mapped onto [0, 1] of its bounds. The uncertainty is Gauss-Newton's at the
 * optimum: J = dr/du by forward differences of 1e-3 in u from the optimum (offsets
 * and shift profiled again at each point; the polish's last Jacobian when the polish
 * ended at the optimum without moving), cov(u) = s^2 (J^T J)^-1 with s^2 = SSR / (n - k - nuisance),
 * carried to the values by dv/du. It assumes independent residuals; with
 * correlated (model-error) residuals the figures are lower bounds.
 *
 * Each simulation's static equilibrium search starts from a prediction of its
 * rest (sim.h SimRest): the rest of the nearest values simulated before in the same
 * evaluation or fit, moved by the affine fit of the other rests around it (exact
 * while the rest is linear in the values; a value that leaves the static load alone
 * moves nothing), or the problem's warm rest before any; a search so started that
 * fails is made again from the scene's pose. The search's own rule ends it wherever
 * it starts, so the start changes the equilibrium only within that rule's tolerance.
 *
 * Simulation times must cover the recording: the caller sets test.duration
 * (calibrate_setup does). A run that diverges scores a very large SSR and the
 * optimiser moves away; the evaluation at the start values must not diverge. */
#ifndef BOOMSIM_CALIBRATE_H
#define BOOMSIM_CALIBRATE_H

#include "base/error.h"
#include "identify/recording.h"
#include "identify/recording_checks.h"
#include "engine/sim.h"
#include "scene/scene.h"

/* values one fit takes (diagnose's joint fits: the release amplitude, the user's
   --fit values, earlier rounds' effects and levels, a candidate and its competitors) */
#define CAL_MAX_PARAMS 16
/* values a user names with --fit */
#define CAL_MAX_FITS 8
#define CAL_MAX_PATHS 4
#define CAL_MAX_FIXED 64

typedef enum {
    CAL_SCENE,         /* the value at each of path[] */
    CAL_SCENE_SCALE,   /* path[0] holds a vector: base[] times the value */
    CAL_SENSOR_GAIN,   /* g_c of recording channel `channel` */
    CAL_SENSOR_DELAY   /* d_c of recording channel `channel`, s */
} CalParamKind;

typedef struct CalParam {
    char name[300];                 /* as shown: the path, or "gain:lvdt" */
    CalParamKind kind;
    int n_paths;
    char path[CAL_MAX_PATHS][256];  /* scene paths given the value (CAL_SCENE*) */
    int n_base;
    double base[3];                 /* CAL_SCENE_SCALE: the vector scaled */
    int channel;                    /* CAL_SENSOR_*: recording channel */
    double lo, hi;                  /* bounds, unit of the value */
    double start;                   /* start value, within the bounds */
    int log;                        /* optimise ln(value); needs lo > 0 */
    /* results of calibrate_fit */
    double value;                   /* fitted */
    double sigma;                   /* standard uncertainty (INFINITY: not identifiable) */
} CalParam;

enum { CAL_BOBYQA = 0, CAL_LEVENBERG_MARQUARDT = 1 };

typedef struct CalProblem {
    const char *scene_text;         /* the scene (JSON) */
    const char *source;             /* names it in messages */
    const char *base_dir;           /* resolves its relative file names */
    const SceneOverride *fixed;     /* applied before the parameters' overrides */
    int n_fixed;
    const Recording *rec;
    const unsigned char *mask;      /* rec->n: 0 unused, 1 fit, 2 held out; NULL: all fit */
    double max_shift;               /* s: the time shift is fitted within shift0 +- max_shift */
    double shift0;                  /* s, default 0 */
    int max_evals;                  /* simulations per fit, default 200 when 0 */
    double xtol;                    /* on the scaled variables, default 1e-4 when 0 */
    double initial_step;            /* the optimiser's first step on the scaled variables,
                                       default 0.1 when 0 */
    int skip_covariance;            /* 1: no Jacobian (sigma left INFINITY) */
    int polish_steps;               /* Levenberg-Marquardt steps after the optimiser (forward-
                                       difference Jacobian in the scaled values), each kept
                                       only when it lowers the SSR; 0: none */
    int method;                     /* CAL_BOBYQA (0): the derivative-free optimiser, then
                                       polish_steps; CAL_LEVENBERG_MARQUARDT: Levenberg-
                                       Marquardt steps alone (forward-difference Jacobian, the
                                       values on a bound held while the gradient pushes them
                                       out) until the Gauss-Newton step is below 0.1 sigma or
                                       no step lowers the SSR, within max_evals simulations:
                                       fewer simulations on a smooth least-squares problem
                                       started near its optimum (diagnose's fits) */
    int jobs;                       /* processes a Levenberg-Marquardt Jacobian's columns run
                                       in (parallel_run; 0 or 1: one after the other here) */
    const SimRest *warm;            /* the first equilibrium search starts here (NULL: from
                                       the scene's pose) */
    int fresh_searches;             /* 1: every search from the scene's pose (no rests: the
                                       reference the rests are checked against) */
} CalProblem;

/* One simulation compared with the recording. */
typedef struct CalEval {
    int status;                     /* BS_OK, or BS_ERR_RUN when the simulation diverged */
    double ssr_fit, ssr_hold;       /* sums of squared normalised residuals */
    int n_fit, n_hold;              /* residuals counted (samples x channels) */
    double shift;                   /* s */
    int n_channels;
    double offset[RECORDING_MAX_CHANNELS];  /* o_c, channel unit */
    double weight[RECORDING_MAX_CHANNELS];  /* w_c, channel unit */
    double rms_err[RECORDING_MAX_CHANNELS]; /* RMS of y - p over the used samples, channel unit */
    double *pred;                   /* rec->n x n_channels: p at the recording's times; owned,
                                       filled when asked (calibrate_eval keep_pred) */
} CalEval;

typedef struct CalResult {
    CalEval before;                 /* at the start values (pred kept) */
    CalEval after;                  /* at the fitted values (pred kept) */
    int n_evals;                    /* simulations */
    int nlopt_status;
    double bic;                     /* n ln(SSR/n) + k ln n at the fit, k = parameters +
                                       offsets + shift */
    double bic_before;              /* the same at the start values with k = offsets + shift */
    double cov[CAL_MAX_PARAMS * CAL_MAX_PARAMS]; /* of the values, row-major */
    SimRest rest;                   /* the equilibrium at the fitted values (x NULL: none);
                                       owned */
} CalResult;

/* Evaluates the values (one per parameter). keep_pred: fill out->pred. When
 * resid is not NULL it receives the n_fit normalised fit residuals (the caller
 * sizes it rec->n x channels). BS_ERR_INPUT when the scene does not load with
 * the values; a diverged run returns BS_OK with out->status = BS_ERR_RUN. */
int calibrate_eval(const CalProblem *p, const CalParam *params, int n, const double *values,
                   int keep_pred, double *resid, CalEval *out, BsError *err);

/* Fits the parameters (start, bounds in each; value and sigma filled). */
int calibrate_fit(const CalProblem *p, CalParam *params, int n, CalResult *out, BsError *err);

void cal_eval_free(CalEval *e);
void cal_result_free(CalResult *r);

/* The override that sets parameter k to value v ("path=..."), into out;
 * returns the number of overrides written (its paths), 0 for sensor parameters. */
int cal_param_overrides(const CalParam *k, double v, char out[][512], int max);

/* The scene text with the fixed edits and each of the n parameters set to
 * values[k], loaded into *out with one output sample per step (the rate the fits
 * compare at). */
int cal_load_model(const char *scene_text, const char *source, const char *base_dir,
                   const SceneOverride *fixed, int n_fixed, const CalParam *params, int n,
                   const double *values, Model *out, BsError *err);

/* A parameter's scaled variable u in [0, 1] of its bounds (ln v for a
 * log-scaled one), back, and dv/du at v. */
double cal_param_to_unit(const CalParam *k, double v);
double cal_param_from_unit(const CalParam *k, double u);
double cal_param_unit_slope(const CalParam *k, double v);

/* BIC of a sum of squares over n residuals with k fitted values. */
double cal_bic(double ssr, int n, int k);

/* ------------------------------------------------------------ set-up */

/* What calibrate and diagnose share: the scene (file or built-in default) with
 * the user's --set overrides, the recording read against it, inputs driven by
 * recording columns, the test's duration set to cover the recording, and the
 * mask of fit and held-out samples. */
typedef struct CalSetupOptions {
    const char *scene_path;         /* NULL: the built-in default scene */
    const SceneOverride *sets;      /* the user's --set */
    int n_sets;
    const char *rec_path;
    const char *const *sensors;     /* --sensor list, or NULL */
    int n_sensors;
    const char *const *drives;      /* "INPUT=COLUMN" (--drive) */
    int n_drives;
    double from, to;                /* s: samples used (to <= from: to the end) */
    int holdout_blocks;             /* 0: none; else the window is cut into 4 x this blocks
                                       and every 4th (the 2nd of each 4) is held out */
    double max_shift;               /* s */
    int no_release_cut;             /* 1: keep a free or release test's samples before the
                                       release (recording_release_find) */
} CalSetupOptions;

typedef struct CalSetup {
    char *scene_text;               /* the scene after the user's overrides; owned */
    char source[BS_PATH_MAX];
    char base_dir[BS_PATH_MAX];
    Model model;                    /* the scene as loaded, with the fixed edits */
    Recording rec;
    unsigned char *mask;            /* rec.n */
    int n_fixed;
    SceneOverride fixed[CAL_MAX_FIXED];
    char fixed_text[CAL_MAX_FIXED][2048]; /* storage of fixed[] */
    CalProblem problem;             /* ready to use (points into this struct) */
    int release_cut;                /* 1: the recording started before the release and was cut
                                       there: rec.t is shifted so that t = 0 at the release
                                       (release.t in the file's time), the samples before are
                                       unused */
    RecordingRelease release;       /* what the release search found (free and release tests
                                       without --from or --drive; release.why otherwise says) */
} CalSetup;

int calibrate_setup(const CalSetupOptions *opt, CalSetup *out, BsError *err);
void calibrate_setup_free(CalSetup *s);
/* The used window: the first and last sample with a nonzero mask (-1, -1: none). */
void calibrate_setup_window(const CalSetup *s, int *first, int *last);
/* Adds a fixed override (copied). */
int calibrate_setup_add_fixed(CalSetup *s, const char *text, BsError *err);

/* A parameter from the command line's "PATH[=LO:HI]" against the setup's scene:
 * a number at PATH (default bounds value/10 .. value*10, log-scaled; a negative
 * or absent value needs bounds), a vector (fits a multiplier, default 0.5..2),
 * an absent "...scale" (starts at 1), "gain:SENSOR" (0.5..2) or
 * "delay:SENSOR" (+-0.05 s). Bounds with LO > 0 are log-scaled. */
int calibrate_param_parse(const CalSetup *s, const char *text, CalParam *out, BsError *err);

/* ------------------------------------------------------------ statistics targets
 *
 * Published studies give statistics of a channel, not recordings: a target is
 * CHANNEL.STAT=VALUE[+-U] with STAT one of rms (about zero), sd (population),
 * mean, min, max or band:F1-F2 (the RMS of the mean-removed channel between F1
 * and F2 Hz, from its periodogram). Each evaluation runs the scene with the
 * parameters' values (every step logged) and computes the statistic over the
 * run (or from .. to s). The residual of target j is
 *   r_j = (S_j - VALUE_j) / sigma_j,   sigma_j^2 = U_j^2 + sigma_sim_j^2
 * where sigma_sim is the statistic's own sampling uncertainty in one run,
 * estimated by batch means: the statistic on each of CAL_STAT_BLOCKS equal
 * blocks of the window, SD of the block values / sqrt(blocks) (min and max:
 * the SD of the block values itself, not divided). For a track test sigma_sim
 * stands for the spread of the statistic between realisations of a random
 * track. The weights are taken at the start values; the fit minimises sum r^2
 * (BOBYQA on the scaled variables, as calibrate_fit) and the uncertainty is
 * Gauss-Newton's with the weights known, cov = (J^T J)^-1, J = dr/du at the fit
 * with the weights of the fit, carried to the values by dv/du. */

#define CAL_MAX_TARGETS 16
#define CAL_STAT_BLOCKS 8

typedef enum { CAL_STAT_RMS, CAL_STAT_SD, CAL_STAT_MEAN, CAL_STAT_MIN, CAL_STAT_MAX,
               CAL_STAT_BAND } CalStatKind;

typedef struct CalTarget {
    char text[300];                 /* as given */
    char channel[64];               /* a sensor of the scene */
    CalStatKind stat;
    double f_lo, f_hi;              /* Hz, CAL_STAT_BAND */
    double value;                   /* the target, unit of the channel */
    double sigma_user;              /* U, unit of the channel, 0 when not given */
} CalTarget;

/* Parses CHANNEL.STAT=VALUE[+-U]. The channel is checked when evaluated. */
int cal_target_parse(const char *text, CalTarget *out, BsError *err);

/* The statistic of target t over n samples of a column (stride doubles a row,
 * sample interval dt s) and its batch-means sampling SD. */
int cal_target_statistic(const CalTarget *t, const double *x, int n, int stride, double dt,
                         double *value, double *sigma_sim, BsError *err);

typedef struct CalTargetProblem {
    const char *scene_text;
    const char *source;
    const char *base_dir;
    const SceneOverride *fixed;
    int n_fixed;
    const CalTarget *targets;
    int n_targets;
    double from, to;                /* s: the window (to <= from: to the end) */
    int max_evals;                  /* default 200 */
    double xtol;                    /* default 1e-4 */
    int skip_covariance;
} CalTargetProblem;

typedef struct CalTargetEval {
    int status;                     /* BS_OK, or BS_ERR_RUN when the run diverged */
    double ssr;
    double value[CAL_MAX_TARGETS];  /* the statistic */
    double sigma_sim[CAL_MAX_TARGETS];
    double sigma[CAL_MAX_TARGETS];  /* the weight used */
} CalTargetEval;

typedef struct CalTargetResult {
    CalTargetEval before, after;
    int n_evals;
    int nlopt_status;
    double cov[CAL_MAX_PARAMS * CAL_MAX_PARAMS];
} CalTargetResult;

/* Fits the parameters to the targets (params: start, bounds; value, sigma filled). */
int calibrate_fit_targets(const CalTargetProblem *p, CalParam *params, int n,
                          CalTargetResult *out, BsError *err);

#endif
