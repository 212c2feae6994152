/* diagnose.h — when simulation and recording differ: locate the mismatch, name
 * the missing physics, model it, show the fit improve.
 *
 * diagnose_run, on a calibrate set-up (the scene, the recording, the mask of
 * fit and held-out samples):
 *  1. align: simulate the recorded test with the scene as it is and fit the
 *     alignment — time shift and offsets (profiled, calibrate.h) and, for a
 *     release test, the release amplitude (a multiplier of test.force);
 *  2. locate: the residual in time (windows: where the error grows), in
 *     frequency (spectra of recording, simulation and residual: shifted, missing
 *     or extra peaks, harmonics) and in amplitude (the free decay's backbone and
 *     damping curves, hilbert.h; the growth of the error with the amplitude);
 *  3. name candidates: every entry of the library (candidates.h) at every site
 *     of the scene; each is screened with one simulation at a probe value — the
 *     fraction of the residual's sum of squares a Gauss-Newton step on its
 *     parameter (with the alignment's directions) would remove, and the step's
 *     value; a candidate is plausible when it would remove at least min_screen
 *     with a value inside its bounds (a friction force must be positive);
 *  4. fit the most promising plausible candidates (max_fits per round, ranked
 *     by the screen, a consistent signature first) by re-simulating the test
 *     (calibrate_fit: the candidate's parameter with the release amplitude);
 *     the criterion is BIC = n ln(SSR / n) + k ln n on the fit samples; the best
 *     is accepted when it lowers the BIC by more than bic_margin and the
 *     held-out sum of squares by more than holdout_gain (a fraction). Then the
 *     next round looks for a second effect on top of the first (joint refit),
 *     up to max_rounds, unless the residual is white by then (lag-1
 *     autocorrelation below 0.3: the sensor noise);
 *  5. report: a ranked table, the RMS comparison of the paper's Table 1, and
 *     (with out_dir) overlay plots before and after, the residual's spectrum,
 *     the backbone and damping curves, report.json, report.txt and
 *     calibrated.json (diagnose's caller writes that one: see overrides);
 *  6. when no candidate is accepted the report says nothing is missing.
 *
 * Not thread-safe (FFTW planning, PLplot). */
#ifndef BOOMSIM_DIAGNOSE_H
#define BOOMSIM_DIAGNOSE_H

#include <cjson/cJSON.h>

#include "identify/calibrate.h"
#include "identify/candidates.h"

typedef struct DiagnoseOptions {
    int max_evals;          /* simulations per candidate fit, default 60 */
    int max_fits;           /* candidates fitted per round, default 3 */
    int max_rounds;         /* effects found one after the other, default 2 */
    double min_screen;      /* default 0.02 */
    double bic_margin;      /* default 10 */
    double holdout_gain;    /* default 0.02 */
    const CalParam *fit;    /* the user's --fit parameters: fitted in the alignment and with
                               every candidate (start values and bounds as calibrate's) */
    int n_fit;
    const char *const *only;/* candidate kinds to try (names), NULL: all */
    int n_only;
    int release_amplitude;  /* fit the release amplitude of a release test, default 1 */
    int jobs;               /* child processes for the screens and fits, default: processors */
    const char *out_dir;    /* figures and reports (NULL: none) */
    int quiet_plots;        /* 1: no figures even with out_dir */
} DiagnoseOptions;

DiagnoseOptions diagnose_options_default(void);

#define DIAG_MAX_COMP 3     /* competitors of a candidate fitted with it: the levels of the
                               other elements at its site (the rubber mounts: spring,
                               damping, friction) */

typedef struct DiagCandidate {
    Candidate cand;
    int round;              /* 1, 2, ... */
    int signature;          /* SIG_* on the baseline's signature */
    int screened;           /* simulated for the screen */
    double screen_gain;     /* predicted fraction of the SSR removed */
    double screen_value;    /* the Gauss-Newton step's value */
    double screen_comp[DIAG_MAX_COMP];  /* its competitors' values in the same step (NAN: none) */
    int plausible;
    int screen_value_out;   /* the step's value is outside the bounds (a negative friction) */
    int fitted;
    double value, sigma;    /* fitted, unit of the candidate */
    double ssr_fit, ssr_hold;
    double bic, dbic;       /* dbic: against the round's baseline */
    double rms_err[RECORDING_MAX_CHANNELS];
    int n_comp;             /* the parameters it competes with at its site, fitted with it */
    CalParam comp[DIAG_MAX_COMP];       /* (value and sigma filled by the fit) */
    int comp_refitted[DIAG_MAX_COMP];   /* 1: in the kept fit (value and sigma its); 0: the kept fit
                               was the one without it (its value left as it was) */
    int on_bound;           /* the fitted value ended on a bound: -1 lower, 1 upper, 0 no */
    int have_start;         /* the fit starts from the level fit at its site: */
    double start_state[CAL_MAX_PARAMS]; /* the state's parameters there */
    double comp_start[DIAG_MAX_COMP];   /* and its competitors' */
    double split_per_level; /* a damping term's value that takes half the damper's force at
                               its level 1 x its present one (0: not a damping term) */
    double base_ssr_fit, base_ssr_hold; /* the round's baseline (the state it was fitted on) */
    int start_sims[3];      /* simulations of its fit from each start: alone, joint, split
                               (0: that start not made) */
    int accepted;
    char verdict[512];      /* why it was or was not accepted */
} DiagCandidate;

#define DIAG_MAX_CANDIDATES 256
#define DIAG_MAX_FOUND 4
#define DIAG_MAX_LINES 64

/* The end (diagnose_verdict.c): is the final residual the recording's noise? */
#define DIAG_NOISE_RATIO 1.5  /* at the noise: residual RMS at most this x the noise */
#define DIAG_BANDS 5          /* slow, at f0, 2 f0, 3 f0, elsewhere */
typedef struct DiagVerdict {
    int computed;
    int explained;          /* 1: every channel's residual is at the noise */
    double noise[RECORDING_MAX_CHANNELS]; /* SD, channel unit, from the final residual's
                                             second differences */
    double ratio[RECORDING_MAX_CHANNELS]; /* final RMS error / noise */
    double ratio_max;
    int channel;            /* the channel of ratio_max */
    double f_main;          /* Hz, the recording's main frequency on it (0: unknown) */
    double band_share[DIAG_BANDS]; /* the residual's power by band, fractions */
    int dominant_band;      /* -1: unknown */
    int best_rejected;      /* the fitted candidate of the last round with the lowest BIC
                               that was not accepted, index into cand, -1: none */
    char hint[1600];        /* what the residual's signature points to */
} DiagVerdict;
const char *diag_band_name(int band);

typedef struct DiagnoseResult {
    CalEval baseline;       /* the scene as it is, aligned (pred kept) */
    CalEval final;          /* with the effects found (pred kept) */
    double baseline_bic, final_bic;
    double release_scale;   /* baseline's fitted multiplier of test.force (1: none) */
    double drift_cycles;    /* the baseline's phase drift over the window, periods */
    double final_release_scale;
    char baseline_bounds[512]; /* the alignment's values on a bound (the time shift, the release
                                  amplitude, --fit values), as text; "" when none */
    char final_bounds[512];    /* the same after the effects found */
    Signature signature;    /* of the baseline */
    int n_cand;
    DiagCandidate *cand;    /* owned */
    int n_found;
    int found[DIAG_MAX_FOUND];          /* indices into cand, in the order found */
    double found_value[DIAG_MAX_FOUND]; /* final (jointly refitted) values */
    double found_sigma[DIAG_MAX_FOUND];
    int n_overrides;
    char **overrides;       /* the scene edits and values that make the calibrated scene
                               (after the set-up's fixed edits); owned */
    int n_lines;
    char *lines[DIAG_MAX_LINES]; /* the "locate" findings, one sentence each; owned */
    int sims;               /* simulations made */
    int sims_align, sims_screen, sims_fit; /* of which: alignment, screens, candidate fits */
    double wall_s;
    double wall_align_s, wall_screen_s, wall_fit_s; /* of which: alignment, screens, fits */
    DiagVerdict verdict;    /* the residual against the noise, its signature */
} DiagnoseResult;

int diagnose_run(CalSetup *setup, const DiagnoseOptions *opt, DiagnoseResult *out, BsError *err);
void diagnose_result_free(DiagnoseResult *r);

/* The report as text (ranked table, Table 1 comparison, findings; caller
 * frees) and as JSON (report.json; caller deletes). diagnose_report.c */
char *diagnose_report_text(const CalSetup *setup, const DiagnoseResult *r);
cJSON *diagnose_report_json(const CalSetup *setup, const DiagnoseResult *r);

#endif
