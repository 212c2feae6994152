/* run.h — running a model's test to its end and writing its outputs:
 * DIR/log.csv (time and every channel at the output rate), DIR/summary.json
 * (per-channel minimum, maximum, mean, standard deviation, RMS, the run's
 * figures and its ground strikes) and DIR/events.csv (one row per ground strike,
 * a header only when there was none). Files are written under a temporary name and renamed when complete.
 * A diverged or interrupted run keeps the log up to there, marked partial. */
#ifndef BOOMSIM_RUN_H
#define BOOMSIM_RUN_H

#include <signal.h>

#include "base/error.h"
#include "engine/model.h"
#include "engine/sim.h"

typedef struct ChannelStats {
    double min, max, mean, sd, rms; /* unit of the channel; sd: population */
} ChannelStats;

typedef enum { RUN_COMPLETE = 0, RUN_DIVERGED = 1, RUN_INTERRUPTED = 2 } RunStatus;

typedef struct RunResult {
    RunStatus status;
    double sim_time;          /* s simulated */
    double wall_time;         /* s of wall time for the time stepping (equilibrium included) */
    double realtime_factor;   /* simulated / wall */
    long steps;
    int n_samples;            /* log rows */
    int n_channels;
    char (*names)[64];        /* n_channels */
    char (*units)[16];        /* n_channels */
    ChannelStats *stats;      /* n_channels */
    double *samples;          /* n_samples x (1 + n_channels): t then channels; owned */
    int equilibrium_failed;
    double search_time;       /* s simulated by the static equilibrium search */
    int from_rest;            /* 1: the search started from RunOptions.start_rest */
    int log_written;          /* DIR/log.csv was written (complete or partial) */
    int n_strikes;            /* ground strikes (sim.h); also DIR/events.csv and summary.json */
    GroundStrike *strikes;    /* n_strikes; owned */
} RunResult;

struct Sim;
typedef struct RunOptions {
    const char *out_dir;      /* NULL: write nothing, keep samples in the result */
    const char *scene_text;   /* written to DIR/scene.json when given */
    volatile sig_atomic_t *cancel; /* set to non-zero to stop (Ctrl-C) */
    void (*progress)(void *ctx, double fraction, double wall_s); /* may be NULL */
    void *progress_ctx;
    /* called with the Sim at every log row (t = 0 and then at the output rate),
       also when nothing is written; may be NULL */
    void (*on_sample)(void *ctx, const struct Sim *sim);
    void *sample_ctx;
    /* the equilibrium search starts from this rest (sim_create_from; NULL: from the
       scene's pose), and the rest it ends in is saved into rest_out (owned by the
       caller: sim_rest_free) when not NULL */
    const SimRest *start_rest;
    SimRest *rest_out;
    int skip_ground_watch;    /* 1: no ground strikes watched (sim_watch_ground), none in
                                 the result */
} RunOptions;

RunOptions run_options_default(void);

/* Runs the model's test. BS_OK when complete; BS_ERR_RUN when it diverged or was
 * interrupted (result and partial outputs are still filled and written);
 * BS_ERR_INPUT for a model that cannot be simulated. */
int run_model(const Model *model, const RunOptions *opt, RunResult *result, BsError *err);
void run_result_free(RunResult *r);

/* Statistics of one column of a row-major table (stride doubles a row). */
ChannelStats channel_stats(const double *x, int n, int stride);

#endif
