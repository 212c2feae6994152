/* calibrate.c — fitting scene values to a recording by re-simulating it
 * (calibrate.h). */
#include "identify/calibrate.h"

#include <cjson/cJSON.h>
#include <lapacke.h>
#include <limits.h>
#include <math.h>
#include <nlopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/fileio.h"
#include "base/parallel.h"
#include "engine/run.h"
#include "scene/scene_edit.h"

#define DIVERGED_SSR_PER_RESIDUAL 1e6 /* what a diverged run scores, per residual */
#define SHIFT_GRID_MAX 40             /* grid intervals of the time-shift search */
#define GOLDEN_STEPS 30
#define LM_MAX_STEPS 30               /* Levenberg-Marquardt steps of a fit by that method */

double cal_bic(double ssr, int n, int k)
{
    if (n <= 0)
        return 0;
    return n * log(fmax(ssr, 1e-300) / n) + k * log((double)n);
}

/* ------------------------------------------------------------ parameters */

int cal_param_overrides(const CalParam *k, double v, char out[][512], int max)
{
    int n = 0;
    if (k->kind == CAL_SCENE) {
        for (int i = 0; i < k->n_paths && n < max; i++)
            snprintf(out[n++], 512, "%s=%.17g", k->path[i], v);
    } else if (k->kind == CAL_SCENE_SCALE && max > 0) {
        char vec[256] = "[";
        for (int i = 0; i < k->n_base; i++) {
            size_t used = strlen(vec);
            snprintf(vec + used, sizeof vec - used, "%s%.17g", i ? "," : "", k->base[i] * v);
        }
        strncat(vec, "]", sizeof vec - strlen(vec) - 1);
        snprintf(out[n++], 512, "%s=%s", k->path[0], vec);
    }
    return n;
}

double cal_param_to_unit(const CalParam *k, double v)
{
    if (k->log)
        return (log(v) - log(k->lo)) / (log(k->hi) - log(k->lo));
    return (v - k->lo) / (k->hi - k->lo);
}

double cal_param_from_unit(const CalParam *k, double u)
{
    u = fmin(1, fmax(0, u));
    if (k->log)
        return exp(log(k->lo) + u * (log(k->hi) - log(k->lo)));
    return k->lo + u * (k->hi - k->lo);
}

/* dv/du at v */
double cal_param_unit_slope(const CalParam *k, double v)
{
    return k->log ? v * (log(k->hi) - log(k->lo)) : k->hi - k->lo;
}

/* ------------------------------------------------------------ comparison */

/* A run's channels as functions of time. */
typedef struct Series {
    const double *s;  /* samples, rows of w: t then channels */
    int n, w;
    double t0, h;     /* first time, s; interval, s */
} Series;

static inline double series_at(const Series *z, int col, double t)
{
    double x = (t - z->t0) / z->h;
    if (!(x > 0))
        return z->s[1 + col];
    int k = (int)x;
    if (k >= z->n - 1)
        return z->s[(size_t)(z->n - 1) * z->w + 1 + col];
    double u = x - k;
    const double *a = z->s + (size_t)k * z->w + 1 + col;
    return a[0] + u * (a[z->w] - a[0]);
}

/* What the comparison needs, fixed for one problem and one run. */
typedef struct Compare {
    const Recording *rec;
    Series z;
    int nc;
    int col[RECORDING_MAX_CHANNELS];    /* run column of each recording channel */
    double gain[RECORDING_MAX_CHANNELS];
    double delay[RECORDING_MAX_CHANNELS];
    double weight[RECORDING_MAX_CHANNELS];
    const int *fit;                     /* sample indices */
    int n_fit;
} Compare;

/* SSR over the fit samples at time shift tau, offsets profiled (written to
 * offset when not NULL) */
static double ssr_at(const Compare *c, double tau, double *offset)
{
    double total = 0;
    for (int ch = 0; ch < c->nc; ch++) {
        double sum = 0, sum2 = 0, K = 0;
        for (int j = 0; j < c->n_fit; j++) {
            int i = c->fit[j];
            double d = recording_value(c->rec, i, ch) -
                       c->gain[ch] * series_at(&c->z, c->col[ch], c->rec->t[i] - tau - c->delay[ch]);
            if (j == 0)
                K = d;
            d -= K;
            sum += d;
            sum2 += d * d;
        }
        double n = c->n_fit > 0 ? c->n_fit : 1;
        if (offset)
            offset[ch] = K + sum / n;
        total += fmax(0, sum2 - sum * sum / n) / (c->weight[ch] * c->weight[ch]);
    }
    return total;
}

static double best_shift(const Compare *c, double shift0, double max_shift, double dt)
{
    if (!(max_shift > 0))
        return shift0;
    int m = (int)ceil(2 * max_shift / dt);
    if (m > SHIFT_GRID_MAX)
        m = SHIFT_GRID_MAX;
    if (m < 2)
        m = 2;
    double step = 2 * max_shift / m, best = 0, best_ssr = INFINITY;
    int jb = 0;
    for (int j = 0; j <= m; j++) {
        double tau = shift0 - max_shift + j * step, s = ssr_at(c, tau, NULL);
        if (s < best_ssr) {
            best_ssr = s;
            best = tau;
            jb = j;
        }
    }
    double a = shift0 - max_shift + (jb > 0 ? jb - 1 : 0) * step;
    double b = shift0 - max_shift + (jb < m ? jb + 1 : m) * step;
    const double g = 0.6180339887498949;
    double x1 = b - g * (b - a), x2 = a + g * (b - a);
    double f1 = ssr_at(c, x1, NULL), f2 = ssr_at(c, x2, NULL);
    for (int it = 0; it < GOLDEN_STEPS; it++) {
        if (f1 < f2) {
            b = x2;
            x2 = x1;
            f2 = f1;
            x1 = b - g * (b - a);
            f1 = ssr_at(c, x1, NULL);
        } else {
            a = x1;
            x1 = x2;
            f1 = f2;
            x2 = a + g * (b - a);
            f2 = ssr_at(c, x2, NULL);
        }
    }
    double mid = 0.5 * (a + b);
    return ssr_at(c, mid, NULL) <= best_ssr ? mid : best;
}

/* The recording's RMS about its mean over the used samples, per channel. */
static void channel_weights(const CalProblem *p, double *w)
{
    const Recording *r = p->rec;
    for (int c = 0; c < r->n_channels; c++) {
        double sum = 0, sum2 = 0, K = recording_value(r, 0, c);
        int n = 0;
        for (int i = 0; i < r->n; i++) {
            if (p->mask && !p->mask[i])
                continue;
            double d = recording_value(r, i, c) - K;
            sum += d;
            sum2 += d * d;
            n++;
        }
        double var = n > 0 ? fmax(0, sum2 / n - (sum / n) * (sum / n)) : 0;
        w[c] = var > 0 ? sqrt(var) : 1.0;
    }
}

/* Compares a run with the recording (see calibrate.h). */
static int compare_run(const CalProblem *p, const RunResult *run, const double *gain,
                       const double *delay, const int *fit, int n_fit, int keep_pred,
                       double *resid, CalEval *out, BsError *err)
{
    const Recording *rec = p->rec;
    Compare c;
    memset(&c, 0, sizeof c);
    c.rec = rec;
    c.nc = rec->n_channels;
    c.z.s = run->samples;
    c.z.n = run->n_samples;
    c.z.w = 1 + run->n_channels;
    c.z.t0 = run->samples[0];
    c.z.h = run->n_samples > 1 ? (run->samples[(size_t)(run->n_samples - 1) * c.z.w] - c.z.t0) /
                                     (run->n_samples - 1)
                               : 1;
    c.fit = fit;
    c.n_fit = n_fit;
    channel_weights(p, c.weight);
    for (int ch = 0; ch < c.nc; ch++) {
        c.col[ch] = -1;
        for (int k = 0; k < run->n_channels; k++)
            if (!strcmp(run->names[k], rec->name[ch]))
                c.col[ch] = k;
        if (c.col[ch] < 0)
            return bs_error(err, BS_ERR_INPUT, "the simulation has no channel '%s'", rec->name[ch]);
        c.gain[ch] = gain ? gain[ch] : 1;
        c.delay[ch] = delay ? delay[ch] : 0;
    }
    double dt = (rec->t[rec->n - 1] - rec->t[0]) / (rec->n - 1);
    out->shift = best_shift(&c, p->shift0, p->max_shift, dt);
    out->ssr_fit = ssr_at(&c, out->shift, out->offset);
    out->n_channels = c.nc;
    memcpy(out->weight, c.weight, sizeof c.weight);
    out->n_fit = n_fit * c.nc;
    out->ssr_hold = 0;
    out->n_hold = 0;
    if (keep_pred && !out->pred) {
        out->pred = malloc((size_t)rec->n * c.nc * sizeof *out->pred);
        if (!out->pred)
            return bs_error(err, BS_ERR_RUN, "out of memory");
    }
    int n_used = 0, r = 0;
    double sq[RECORDING_MAX_CHANNELS] = {0};
    for (int i = 0; i < rec->n; i++) {
        int m = p->mask ? p->mask[i] : 1;
        for (int ch = 0; ch < c.nc; ch++) {
            double pred = c.gain[ch] * series_at(&c.z, c.col[ch], rec->t[i] - out->shift - c.delay[ch]) +
                          out->offset[ch];
            if (out->pred)
                out->pred[(size_t)i * c.nc + ch] = pred;
            if (!m)
                continue;
            double d = recording_value(rec, i, ch) - pred;
            sq[ch] += d * d;
            if (m == 2) {
                out->ssr_hold += d * d / (c.weight[ch] * c.weight[ch]);
                out->n_hold++;
            } else if (resid) {
                resid[r++] = d / c.weight[ch];
            }
        }
        n_used += m != 0;
    }
    for (int ch = 0; ch < c.nc; ch++)
        out->rms_err[ch] = n_used ? sqrt(sq[ch] / n_used) : 0;
    return BS_OK;
}

/* ------------------------------------------------------------ evaluation */

#define REST_HISTORY 24 /* rests an evaluator keeps to predict the next one from */

typedef struct Evaluator {
    const CalProblem *p;
    const CalParam *params;
    int n;
    int *fit;          /* fit sample indices */
    int n_fit;
    /* the last run and the scene values it was made with */
    RunResult run;
    int have_run;
    double run_values[CAL_MAX_PARAMS];
    int run_status;
    char run_message[512]; /* why the last run failed */
    int sims;          /* simulations made */
    /* the rests of the last runs and their scene values (scaled): each search
       starts from their prediction at its values (rest_predict) */
    int n_rest, next_rest, run_rest; /* run_rest: the last run's, -1 none */
    SimRest rest[REST_HISTORY];
    double rest_u[REST_HISTORY][CAL_MAX_PARAMS];
    SimRest pred;      /* the prediction (x allocated as needed) */
} Evaluator;

static int scene_value_params_equal(const Evaluator *e, const double *values)
{
    for (int k = 0; k < e->n; k++) {
        CalParamKind kind = e->params[k].kind;
        if ((kind == CAL_SCENE || kind == CAL_SCENE_SCALE) && values[k] != e->run_values[k])
            return 0;
    }
    return 1;
}

static int evaluator_init(Evaluator *e, const CalProblem *p, const CalParam *params, int n,
                          BsError *err)
{
    memset(e, 0, sizeof *e);
    e->p = p;
    e->params = params;
    e->n = n;
    e->run_rest = -1;
    e->fit = malloc((size_t)p->rec->n * sizeof *e->fit);
    if (!e->fit)
        return bs_error(err, BS_ERR_RUN, "out of memory");
    for (int i = 0; i < p->rec->n; i++)
        if (!p->mask || p->mask[i] == 1)
            e->fit[e->n_fit++] = i;
    if (e->n_fit == 0)
        return bs_error(err, BS_ERR_INPUT, "%s: no samples to fit in the chosen window",
                        p->rec->path);
    return BS_OK;
}

static void evaluator_free(Evaluator *e)
{
    free(e->fit);
    if (e->have_run)
        run_result_free(&e->run);
    for (int i = 0; i < e->n_rest; i++)
        sim_rest_free(&e->rest[i]);
    sim_rest_free(&e->pred);
    memset(e, 0, sizeof *e);
}

/* the scene values of values, scaled to their bounds (sensor values: 0, they move no rest) */
static void rest_coords(const Evaluator *e, const double *values, double *u)
{
    for (int k = 0; k < e->n; k++) {
        const CalParam *q = &e->params[k];
        u[k] = q->kind == CAL_SCENE || q->kind == CAL_SCENE_SCALE ? cal_param_to_unit(q, values[k]) : 0;
    }
}

/* Where the equilibrium search for values starts: the nearest rest of the history,
   moved by the affine fit of up to n + 2 others around it (the combination of their
   value steps nearest the step to values, min-norm least squares), when that fit is
   well inside the others' span; else the nearest itself; the problem's warm rest
   before any. */
static const SimRest *rest_predict(Evaluator *e, const double *values)
{
    if (e->p->fresh_searches)
        return NULL;
    if (e->n_rest == 0)
        return e->p->warm;
    double u[CAL_MAX_PARAMS], d[REST_HISTORY];
    rest_coords(e, values, u);
    int i0 = 0;
    for (int i = 0; i < e->n_rest; i++) {
        d[i] = 0;
        for (int k = 0; k < e->n; k++)
            d[i] += (e->rest_u[i][k] - u[k]) * (e->rest_u[i][k] - u[k]);
        if (d[i] < d[i0])
            i0 = i;
    }
    const SimRest *r0 = &e->rest[i0];
    if (e->n_rest == 1 || e->n == 0 || d[i0] == 0)
        return r0;
    /* the others, nearest first */
    int other[REST_HISTORY], K = 0;
    for (int i = 0; i < e->n_rest; i++)
        if (i != i0 && e->rest[i].n == r0->n && !memcmp(e->rest[i].layout, r0->layout, sizeof r0->layout))
            other[K++] = i;
    for (int a = 1; a < K; a++)
        for (int b = a; b > 0 && d[other[b]] < d[other[b - 1]]; b--) {
            int t = other[b];
            other[b] = other[b - 1];
            other[b - 1] = t;
        }
    if (K > e->n + 2)
        K = e->n + 2;
    if (K == 0)
        return r0;
    int n = e->n, ld = n > K ? n : K;
    double A[CAL_MAX_PARAMS * (CAL_MAX_PARAMS + 2)], B[CAL_MAX_PARAMS + 2], sv[CAL_MAX_PARAMS + 2];
    for (int j = 0; j < K; j++)
        for (int k = 0; k < n; k++)
            A[(size_t)j * n + k] = e->rest_u[other[j]][k] - e->rest_u[i0][k];
    for (int k = 0; k < ld; k++)
        B[k] = k < n ? u[k] - e->rest_u[i0][k] : 0;
    lapack_int rank = 0;
    if (LAPACKE_dgelsd(LAPACK_COL_MAJOR, n, K, 1, A, n, B, ld, sv, 1e-8, &rank) != 0)
        return r0;
    for (int j = 0; j < K; j++)
        if (!(fabs(B[j]) <= 3))
            return r0; /* far outside the others: their fit says little there */
    if (e->pred.n != r0->n || !e->pred.x) {
        sim_rest_free(&e->pred);
        e->pred.x = malloc(sizeof *e->pred.x * (size_t)(r0->n + 1));
        if (!e->pred.x)
            return r0;
    }
    e->pred.n = r0->n;
    memcpy(e->pred.layout, r0->layout, sizeof r0->layout);
    for (int i = 0; i < r0->n; i++) {
        double x = r0->x[i];
        for (int j = 0; j < K; j++)
            x += B[j] * (e->rest[other[j]].x[i] - r0->x[i]);
        e->pred.x[i] = x;
    }
    return &e->pred;
}

/* keeps the rest of the run just made with values (its x taken) */
static void rest_keep(Evaluator *e, SimRest *r, const double *values)
{
    int i = e->n_rest < REST_HISTORY ? e->n_rest++ : e->next_rest;
    if (i == e->next_rest)
        e->next_rest = (e->next_rest + 1) % REST_HISTORY;
    sim_rest_free(&e->rest[i]);
    e->rest[i] = *r;
    memset(r, 0, sizeof *r);
    rest_coords(e, values, e->rest_u[i]);
    e->run_rest = i;
}

int cal_load_model(const char *scene_text, const char *source, const char *base_dir,
                   const SceneOverride *fixed, int n_fixed, const CalParam *params, int n,
                   const double *values, Model *out, BsError *err)
{
    int maxo = n_fixed + CAL_MAX_PARAMS * CAL_MAX_PATHS;
    SceneOverride *ov = malloc(sizeof *ov * (size_t)maxo);
    char (*text)[512] = malloc(sizeof(char[512]) * CAL_MAX_PARAMS * CAL_MAX_PATHS);
    if (!ov || !text) {
        free(ov);
        free(text);
        return bs_error(err, BS_ERR_RUN, "out of memory");
    }
    int no = 0;
    for (int i = 0; i < n_fixed; i++)
        ov[no++] = fixed[i];
    int nt = 0;
    for (int k = 0; k < n; k++) {
        int w = cal_param_overrides(&params[k], values[k], text + nt,
                                    CAL_MAX_PARAMS * CAL_MAX_PATHS - nt);
        for (int j = 0; j < w; j++)
            ov[no++].text = text[nt + j];
        nt += w;
    }
    int rc = scene_load_string(scene_text, source, base_dir, ov, no, out, err);
    free(text);
    free(ov);
    if (rc)
        return rc;
    out->output_rate = 1.0 / out->step;
    return BS_OK;
}

static int simulate(Evaluator *e, const double *values, BsError *err)
{
    const CalProblem *p = e->p;
    if (e->have_run && scene_value_params_equal(e, values))
        return BS_OK;
    if (e->have_run)
        run_result_free(&e->run);
    e->have_run = 0;
    Model model;
    int rc = cal_load_model(p->scene_text, p->source, p->base_dir, p->fixed, p->n_fixed,
                            e->params, e->n, values, &model, err);
    if (rc)
        return rc;
    RunOptions ropt = run_options_default();
    BsError run_err = {0, ""};
    SimRest rest = {{0}, 0, NULL};
    ropt.start_rest = rest_predict(e, values);
    ropt.rest_out = &rest;
    ropt.skip_ground_watch = 1; /* a fit reads the sensors only */
    rc = run_model(&model, &ropt, &e->run, &run_err);
    if (rc == BS_ERR_RUN && ropt.start_rest) {
        /* from the scene's pose, as without a start */
        run_result_free(&e->run);
        sim_rest_free(&rest);
        ropt.start_rest = NULL;
        run_err.message[0] = 0;
        rc = run_model(&model, &ropt, &e->run, &run_err);
        e->sims++;
    }
    model_free(&model);
    e->sims++;
    e->run_rest = -1;
    if (rc == BS_OK && !e->run.equilibrium_failed && rest.x)
        rest_keep(e, &rest, values);
    sim_rest_free(&rest);
    if (rc == BS_ERR_INPUT) {
        run_result_free(&e->run);
        return bs_error(err, BS_ERR_INPUT, "%s", run_err.message);
    }
    e->run_status = rc == BS_OK ? BS_OK : BS_ERR_RUN;
    snprintf(e->run_message, sizeof e->run_message, "%.500s", rc == BS_OK ? "" : run_err.message);
    if (e->run_status != BS_OK && e->run.n_samples < 2) {
        run_result_free(&e->run);
    } else {
        e->have_run = 1;
    }
    if (e->n > 0)
        memcpy(e->run_values, values, sizeof(double) * (size_t)e->n);
    if (!e->have_run)
        e->run_status = BS_ERR_RUN;
    return BS_OK;
}

static int evaluate(Evaluator *e, const double *values, int keep_pred, double *resid,
                    CalEval *out, BsError *err)
{
    double *keep = out->pred;
    memset(out, 0, sizeof *out);
    out->pred = keep;
    int rc = simulate(e, values, err);
    if (rc)
        return rc;
    const CalProblem *p = e->p;
    if (!e->have_run || e->run_status != BS_OK) {
        out->status = BS_ERR_RUN;
        out->n_channels = p->rec->n_channels;
        out->n_fit = e->n_fit * p->rec->n_channels;
        out->ssr_fit = DIVERGED_SSR_PER_RESIDUAL * out->n_fit;
        out->ssr_hold = INFINITY;
        for (int c = 0; c < out->n_channels; c++)
            out->rms_err[c] = INFINITY;
        if (resid)
            for (int i = 0; i < out->n_fit; i++)
                resid[i] = sqrt(DIVERGED_SSR_PER_RESIDUAL);
        return BS_OK;
    }
    double gain[RECORDING_MAX_CHANNELS], delay[RECORDING_MAX_CHANNELS];
    for (int c = 0; c < p->rec->n_channels; c++) {
        gain[c] = 1;
        delay[c] = 0;
    }
    for (int k = 0; k < e->n; k++) {
        const CalParam *q = &e->params[k];
        if (q->kind == CAL_SENSOR_GAIN)
            gain[q->channel] = values[k];
        else if (q->kind == CAL_SENSOR_DELAY)
            delay[q->channel] = values[k];
    }
    out->status = BS_OK;
    return compare_run(p, &e->run, gain, delay, e->fit, e->n_fit, keep_pred, resid, out, err);
}

int calibrate_eval(const CalProblem *p, const CalParam *params, int n, const double *values,
                   int keep_pred, double *resid, CalEval *out, BsError *err)
{
    Evaluator e;
    memset(out, 0, sizeof *out);
    int rc = evaluator_init(&e, p, params, n, err);
    if (!rc)
        rc = evaluate(&e, values, keep_pred, resid, out, err);
    evaluator_free(&e);
    return rc;
}

void cal_eval_free(CalEval *e)
{
    free(e->pred);
    e->pred = NULL;
}

void cal_result_free(CalResult *r)
{
    cal_eval_free(&r->before);
    cal_eval_free(&r->after);
    sim_rest_free(&r->rest);
}

/* ------------------------------------------------------------ the fit */

typedef struct Objective {
    Evaluator *e;
    const CalParam *params;
    int n;
    BsError *err;
    int failed;                       /* an input error: stop */
    double best;
    double best_values[CAL_MAX_PARAMS];
} Objective;

static double objective(unsigned n, const double *u, double *grad, void *data)
{
    (void)grad;
    Objective *o = data;
    double values[CAL_MAX_PARAMS];
    for (unsigned k = 0; k < n; k++)
        values[k] = cal_param_from_unit(&o->params[k], u[k]);
    CalEval ev;
    memset(&ev, 0, sizeof ev);
    if (evaluate(o->e, values, 0, NULL, &ev, o->err)) {
        o->failed = 1;
        return HUGE_VAL;
    }
    if (ev.ssr_fit < o->best) {
        o->best = ev.ssr_fit;
        memcpy(o->best_values, values, sizeof(double) * n);
    }
    return ev.ssr_fit;
}

/* The residuals rp with value k of v moved to u in the scaled values. */
static int stepped_residuals(Evaluator *e, const CalParam *params, int n, const double *v, int k, double u,
                             double *rp, BsError *err)
{
    double vals[CAL_MAX_PARAMS];
    memcpy(vals, v, sizeof(double) * n);
    vals[k] = cal_param_from_unit(&params[k], u);
    CalEval ev;
    memset(&ev, 0, sizeof ev);
    return evaluate(e, vals, 0, rp, &ev, err);
}

/* One column of the Jacobian at v (child side of parallel_run): the residuals with
   value k stepped by h[k] in the scaled values, then the simulations it made. */
typedef struct ColumnCtx {
    Evaluator *e;
    const CalParam *params;
    int n, m;
    const double *v, *u0, *h;
} ColumnCtx;

static int column_task(int k, void *vctx, void **out, size_t *len)
{
    ColumnCtx *c = vctx;
    double *rp = malloc(sizeof *rp * ((size_t)c->m + 1));
    if (!rp)
        return 1;
    BsError err = {0, ""};
    int sims0 = c->e->sims;
    if (stepped_residuals(c->e, c->params, c->n, c->v, k, c->u0[k] + c->h[k], rp, &err)) {
        free(rp);
        return 1;
    }
    rp[c->m] = c->e->sims - sims0;
    *out = rp;
    *len = sizeof *rp * ((size_t)c->m + 1);
    return 0;
}

/* The Jacobian dr/du at v by forward differences (r0: the residuals at v, the last
   run), its columns in up to e->p->jobs processes; u0 filled. */
static int jacobian(Evaluator *e, const CalParam *params, int n, const double *v, const double *r0,
                    double *u0, double *J, double *rp, BsError *err)
{
    int m = e->n_fit * e->p->rec->n_channels;
    double h[CAL_MAX_PARAMS];
    for (int k = 0; k < n; k++) {
        u0[k] = cal_param_to_unit(&params[k], v[k]);
        h[k] = u0[k] + 1e-3 <= 1 ? 1e-3 : -1e-3;
    }
    void *outs[CAL_MAX_PARAMS] = {0};
    size_t lens[CAL_MAX_PARAMS] = {0};
    int done[CAL_MAX_PARAMS] = {0};
    if (e->p->jobs > 1 && n > 1) {
        ColumnCtx ctx = {e, params, n, m, v, u0, h};
        BsError perr = {0, ""}; /* a failed child's column is made here */
        if (parallel_run(n, e->p->jobs, column_task, &ctx, outs, lens, &perr) == BS_OK)
            for (int k = 0; k < n; k++) {
                if (!outs[k] || lens[k] != sizeof(double) * ((size_t)m + 1))
                    continue;
                const double *col = outs[k];
                for (int i = 0; i < m; i++)
                    J[(size_t)i * n + k] = (col[i] - r0[i]) / h[k];
                e->sims += (int)col[m];
                done[k] = 1;
            }
        for (int k = 0; k < n; k++)
            free(outs[k]);
    }
    for (int k = 0; k < n; k++) { /* here: one process, or a child that failed */
        if (done[k])
            continue;
        int rc = stepped_residuals(e, params, n, v, k, u0[k] + h[k], rp, err);
        if (rc)
            return rc;
        for (int i = 0; i < m; i++)
            J[(size_t)i * n + k] = (rp[i] - r0[i]) / h[k];
    }
    return BS_OK;
}

/* Gauss-Newton covariance of the values at v: J = dr/du given (the polish's, made
   at v), or by forward differences in u from the residual at v (the point just
   simulated: no run of its own), a step of 1e-3 inwards from a bound. */
static int covariance(Evaluator *e, const CalParam *params, int n, const double *v,
                      double s2, const double *J_at_v, double *cov, BsError *err)
{
    int m = e->n_fit * e->p->rec->n_channels;
    double *J = malloc((size_t)m * n * sizeof *J);
    double *rp = malloc((size_t)m * sizeof *rp), *r0 = malloc((size_t)m * sizeof *r0);
    int rc = BS_OK;
    if (!J || !rp || !r0) {
        rc = bs_error(err, BS_ERR_RUN, "out of memory for the Jacobian");
        goto done;
    }
    if (J_at_v) {
        memcpy(J, J_at_v, (size_t)m * n * sizeof *J);
    } else {
        CalEval ev;
        memset(&ev, 0, sizeof ev);
        double u0[CAL_MAX_PARAMS];
        if ((rc = evaluate(e, v, 0, r0, &ev, err)) || (rc = jacobian(e, params, n, v, r0, u0, J, rp, err)))
            goto done;
    }
    /* A = J^T J (u units), inverted by Cholesky */
    double A[CAL_MAX_PARAMS * CAL_MAX_PARAMS];
    for (int a = 0; a < n; a++)
        for (int b = 0; b <= a; b++) {
            double s = 0;
            for (int i = 0; i < m; i++)
                s += J[(size_t)i * n + a] * J[(size_t)i * n + b];
            A[a * n + b] = A[b * n + a] = s;
        }
    int ok = LAPACKE_dpotrf(LAPACK_ROW_MAJOR, 'L', n, A, n) == 0 &&
             LAPACKE_dpotri(LAPACK_ROW_MAJOR, 'L', n, A, n) == 0;
    for (int a = 0; a < n; a++)
        for (int b = 0; b < n; b++) {
            double inv = a >= b ? A[a * n + b] : A[b * n + a];
            cov[a * n + b] = ok ? s2 * inv * cal_param_unit_slope(&params[a], v[a]) * cal_param_unit_slope(&params[b], v[b])
                                : (a == b ? INFINITY : 0);
        }
done:
    free(J);
    free(rp);
    free(r0);
    return rc;
}


/* The Levenberg-Marquardt step du of the free values fr (nf of n) from A = J'J and
   g = J'r: (A_ff + lambda diag A_ff) du = -g_f; lambda 0: the Gauss-Newton step.
   0 when solved. */
static int lm_step(const double *A, const double *g, int n, const int *fr, int nf, double lambda,
                   double *du)
{
    double M[CAL_MAX_PARAMS * CAL_MAX_PARAMS];
    for (int a = 0; a < nf; a++) {
        for (int b = 0; b < nf; b++)
            M[a * nf + b] = A[fr[a] * n + fr[b]];
        M[a * nf + a] += lambda * fmax(A[fr[a] * n + fr[a]], 1e-12);
        du[a] = -g[fr[a]];
    }
    return LAPACKE_dposv(LAPACK_ROW_MAJOR, 'L', nf, 1, M, nf, du, 1) != 0;
}

/* Levenberg-Marquardt steps from v (CalProblem.polish_steps and method); v and *ssr
   updated in place. Down a long valley a derivative-free optimiser stops short; a
   step along the Jacobian goes down it. At most max_steps steps and max_sims
   simulations (a Jacobian and one trial must fit in what is left). A value on a
   bound of its scaled range whose gradient pushes it out is held there for the step.
   Ends when the Gauss-Newton step would move the values by less than 0.1 sigma
   (du' J'J du < 0.01 s^2) or no trial lowers the SSR: then J_out holds the Jacobian at
   v (*J_at_v = 1) for the covariance. */
static int polish(Evaluator *e, const CalParam *params, int n, double *v, double *ssr, int max_steps,
                  int max_sims, double *J_out, int *J_at_v, BsError *err)
{
    *J_at_v = 0;
    int m = e->n_fit * e->p->rec->n_channels, sims0 = e->sims;
    double *J = malloc((size_t)m * n * sizeof *J);
    double *r0 = malloc((size_t)m * sizeof *r0), *rp = malloc((size_t)m * sizeof *rp);
    int rc = BS_OK;
    if (!J || !r0 || !rp) {
        rc = bs_error(err, BS_ERR_RUN, "out of memory for the Jacobian");
        goto done;
    }
    double lambda = 1e-3;
    for (int it = 0; it < max_steps; it++) {
        CalEval ev;
        memset(&ev, 0, sizeof ev);
        if ((rc = evaluate(e, v, 0, r0, &ev, err)))
            goto done;
        if (ev.status != BS_OK || e->sims - sims0 + n + 1 > max_sims)
            break;
        double s0 = ev.ssr_fit, u0[CAL_MAX_PARAMS];
        if ((rc = jacobian(e, params, n, v, r0, u0, J, rp, err)))
            goto done;
        double A[CAL_MAX_PARAMS * CAL_MAX_PARAMS], g[CAL_MAX_PARAMS];
        for (int a = 0; a < n; a++) {
            g[a] = 0;
            for (int i = 0; i < m; i++)
                g[a] += J[(size_t)i * n + a] * r0[i];
            for (int b = 0; b <= a; b++) {
                double sum = 0;
                for (int i = 0; i < m; i++)
                    sum += J[(size_t)i * n + a] * J[(size_t)i * n + b];
                A[a * n + b] = A[b * n + a] = sum;
            }
        }
        /* the free values: not on a bound with the gradient pushing out */
        int fr[CAL_MAX_PARAMS], nf = 0;
        for (int k = 0; k < n; k++)
            if (!((u0[k] <= 0 && g[k] > 0) || (u0[k] >= 1 && g[k] < 0)))
                fr[nf++] = k;
        if (nf == 0) {
            memcpy(J_out, J, (size_t)m * n * sizeof *J);
            *J_at_v = 1;
            break;
        }
        /* the Gauss-Newton step's size in sigma: converged below 0.1 */
        double s2 = s0 / (m > n ? m - n : 1), du[CAL_MAX_PARAMS];
        if (lm_step(A, g, n, fr, nf, 0, du) == 0) {
            double q = 0;
            for (int a = 0; a < nf; a++)
                for (int b = 0; b < nf; b++)
                    q += du[a] * A[fr[a] * n + fr[b]] * du[b];
            if (q < 1e-2 * s2) {
                memcpy(J_out, J, (size_t)m * n * sizeof *J);
                *J_at_v = 1;
                break;
            }
        }
        int taken = 0;
        for (int trial = 0; trial < 4 && !taken; trial++, lambda *= 10) {
            double vals[CAL_MAX_PARAMS];
            if (lm_step(A, g, n, fr, nf, lambda, du))
                continue;
            memcpy(vals, v, sizeof(double) * n);
            for (int a = 0; a < nf; a++)
                vals[fr[a]] = cal_param_from_unit(&params[fr[a]], u0[fr[a]] + du[a]);
            if ((rc = evaluate(e, vals, 0, NULL, &ev, err)))
                goto done;
            if (ev.status == BS_OK && ev.ssr_fit < s0) {
                memcpy(v, vals, sizeof(double) * n);
                *ssr = ev.ssr_fit;
                lambda /= 30;
                taken = 1;
            }
        }
        if (!taken) {
            /* v has not moved since J was made: the covariance's Jacobian */
            memcpy(J_out, J, (size_t)m * n * sizeof *J);
            *J_at_v = 1;
            break;
        }
        if (s0 - *ssr < 1e-9 * s0)
            break;
    }
done:
    free(J);
    free(r0);
    free(rp);
    return rc;
}

int calibrate_fit(const CalProblem *p, CalParam *params, int n, CalResult *out, BsError *err)
{
    memset(out, 0, sizeof *out);
    if (n < 0 || n > CAL_MAX_PARAMS)
        return bs_error(err, BS_ERR_INPUT, "%d parameters; expected 0..%d", n, CAL_MAX_PARAMS);
    for (int k = 0; k < n; k++) {
        CalParam *q = &params[k];
        if (!(q->hi > q->lo) || (q->log && !(q->lo > 0)))
            return bs_error(err, BS_ERR_INPUT, "%s: bounds %g:%g; expected LO < HI (and LO > 0 "
                            "for a log-scaled value)", q->name, q->lo, q->hi);
        q->start = fmin(q->hi, fmax(q->lo, q->start));
    }
    Evaluator e;
    int rc = evaluator_init(&e, p, params, n, err);
    if (rc) {
        evaluator_free(&e);
        return rc;
    }
    double start[CAL_MAX_PARAMS], u[CAL_MAX_PARAMS], lo[CAL_MAX_PARAMS], hi[CAL_MAX_PARAMS];
    for (int k = 0; k < n; k++)
        start[k] = params[k].start;
    rc = evaluate(&e, start, 1, NULL, &out->before, err);
    if (!rc && out->before.status != BS_OK)
        rc = bs_error(err, BS_ERR_RUN, "the simulation at the start values failed: %s", e.run_message);
    if (rc) {
        evaluator_free(&e);
        return rc;
    }
    int n_nuisance = p->rec->n_channels + (p->max_shift > 0);
    out->bic_before = cal_bic(out->before.ssr_fit, out->before.n_fit, n_nuisance);
    double best[CAL_MAX_PARAMS];
    memcpy(best, start, sizeof best);
    double *J_polish = NULL; /* the polish's last Jacobian, at best when J_valid */
    int J_valid = 0;
    Objective o = {&e, params, n, err, 0, out->before.ssr_fit, {0}};
    memcpy(o.best_values, start, sizeof(double) * n);
    int lm = p->method == CAL_LEVENBERG_MARQUARDT;
    if (n > 0 && !lm) {
        nlopt_opt opt = nlopt_create(NLOPT_LN_BOBYQA, (unsigned)n);
        for (int k = 0; k < n; k++) {
            lo[k] = 0;
            hi[k] = 1;
            u[k] = cal_param_to_unit(&params[k], start[k]);
        }
        double step[CAL_MAX_PARAMS];
        for (int k = 0; k < n; k++)
            step[k] = fmin(p->initial_step > 0 ? p->initial_step : 0.1, 0.5 * fmax(u[k], 1 - u[k]));
        nlopt_set_lower_bounds(opt, lo);
        nlopt_set_upper_bounds(opt, hi);
        nlopt_set_initial_step(opt, step);
        nlopt_set_min_objective(opt, objective, &o);
        nlopt_set_xtol_abs1(opt, p->xtol > 0 ? p->xtol : 1e-4);
        nlopt_set_ftol_rel(opt, 1e-9);
        nlopt_set_maxeval(opt, p->max_evals > 0 ? p->max_evals : 200);
        double f = 0;
        out->nlopt_status = nlopt_optimize(opt, u, &f);
        nlopt_destroy(opt);
        if (o.failed) {
            evaluator_free(&e);
            cal_result_free(out);
            return BS_ERR_INPUT;
        }
        memcpy(best, o.best_values, sizeof(double) * n);
    }
    /* Levenberg-Marquardt: the whole fit (within max_evals), or the polish after BOBYQA */
    int lm_steps = lm ? LM_MAX_STEPS : p->polish_steps;
    if (n > 0 && lm_steps > 0) {
        double ssr = o.best;
        J_polish = malloc(sizeof *J_polish * (size_t)e.n_fit * p->rec->n_channels * n);
        if (!J_polish)
            rc = bs_error(err, BS_ERR_RUN, "out of memory for the Jacobian");
        int max_sims = !lm ? INT_MAX : p->max_evals > 0 ? p->max_evals : 200;
        if (rc || (rc = polish(&e, params, n, best, &ssr, lm_steps, max_sims, J_polish, &J_valid, err))) {
            free(J_polish);
            evaluator_free(&e);
            cal_result_free(out);
            return rc;
        }
    }
    rc = evaluate(&e, best, 1, NULL, &out->after, err);
    if (!rc && e.run_rest >= 0) { /* the rest at the fitted values */
        const SimRest *r = &e.rest[e.run_rest];
        out->rest = *r;
        out->rest.x = malloc(sizeof *r->x * (size_t)(r->n + 1));
        if (out->rest.x)
            memcpy(out->rest.x, r->x, sizeof *r->x * (size_t)r->n);
        else
            out->rest.n = 0;
    }
    int k_total = n + n_nuisance;
    out->bic = cal_bic(out->after.ssr_fit, out->after.n_fit, k_total);
    double dof = out->after.n_fit - k_total;
    double s2 = out->after.ssr_fit / (dof > 0 ? dof : 1);
    for (int k = 0; k < n * n; k++)
        out->cov[k] = k % (n + 1) == 0 ? INFINITY : 0;
    if (!rc && n > 0 && !p->skip_covariance)
        rc = covariance(&e, params, n, best, s2, J_valid ? J_polish : NULL, out->cov, err);
    free(J_polish);
    for (int k = 0; k < n; k++) {
        params[k].value = best[k];
        params[k].sigma = n > 0 && !rc ? sqrt(out->cov[k * n + k]) : INFINITY;
    }
    out->n_evals = e.sims;
    evaluator_free(&e);
    if (rc)
        cal_result_free(out);
    return rc;
}

/* ------------------------------------------------------------ set-up */

int calibrate_setup_add_fixed(CalSetup *s, const char *text, BsError *err)
{
    if (s->n_fixed >= CAL_MAX_FIXED)
        return bs_error(err, BS_ERR_INPUT, "more than %d fixed edits", CAL_MAX_FIXED);
    if (strlen(text) >= sizeof s->fixed_text[0])
        return bs_error(err, BS_ERR_INPUT, "an edit of %zu characters; expected at most %zu",
                        strlen(text), sizeof s->fixed_text[0] - 1);
    snprintf(s->fixed_text[s->n_fixed], sizeof s->fixed_text[0], "%s", text);
    s->fixed[s->n_fixed].text = s->fixed_text[s->n_fixed];
    s->n_fixed++;
    s->problem.n_fixed = s->n_fixed;
    return BS_OK;
}

/* The release of a free decay (recording_checks.h): when the recording starts
 * before it (a hand still moves the first samples), the times are shifted so
 * that t = 0 there and the samples before fall out of the window (t < from = 0).
 * Not with an explicit --from (the user chose the window), nor with driven
 * inputs (their signals read the file's own times). */
static void release_cut(const CalSetupOptions *opt, int n_drives, CalSetup *s)
{
    RecordingRelease *rl = &s->release;
    memset(rl, 0, sizeof *rl);
    int kind = s->model.test.kind;
    if (kind != TEST_RELEASE && kind != TEST_FREE)
        return;
    if (opt->no_release_cut || opt->from > 0 || n_drives > 0) {
        snprintf(rl->why, sizeof rl->why, "no release looked for (%s)", opt->no_release_cut ? "asked not to" :
                 opt->from > 0 ? "the window starts at --from" : "inputs read the recording's times");
        return;
    }
    if (recording_release_find(&s->rec, rl) || rl->index <= 0)
        return;
    double t0 = rl->t; /* t = 0 at the release, between samples: the samples before it left out */
    for (int i = 0; i < s->rec.n; i++)
        s->rec.t[i] -= t0;
    s->release_cut = 1;
}

int calibrate_setup(const CalSetupOptions *opt, CalSetup *s, BsError *err)
{
    memset(s, 0, sizeof *s);
    snprintf(s->source, sizeof s->source, "%s", opt->scene_path ? opt->scene_path : "<default>");
    if (opt->scene_path)
        bs_folder_of(opt->scene_path, s->base_dir, sizeof s->base_dir);
    s->scene_text = scene_text_with_overrides(opt->scene_path, opt->sets, opt->n_sets, err);
    if (!s->scene_text)
        return BS_ERR_INPUT;
    const char *base = opt->scene_path ? s->base_dir : NULL;
    int rc = scene_load_string(s->scene_text, s->source, base, NULL, 0, &s->model, err);
    /* inputs driven by recording columns */
    const char *cols[CAL_MAX_FIXED];
    char inputs[CAL_MAX_FIXED][BS_NAME_MAX];
    int nd = 0;
    for (int i = 0; !rc && i < opt->n_drives; i++) {
        const char *eq = strchr(opt->drives[i], '=');
        if (!eq || eq == opt->drives[i] || !eq[1] || (size_t)(eq - opt->drives[i]) >= BS_NAME_MAX ||
            nd >= CAL_MAX_FIXED) {
            rc = bs_error(err, BS_ERR_INPUT, "--drive '%s': expected INPUT=COLUMN", opt->drives[i]);
            break;
        }
        snprintf(inputs[nd], BS_NAME_MAX, "%.*s", (int)(eq - opt->drives[i]), opt->drives[i]);
        cols[nd++] = eq + 1;
    }
    RecordingOptions ro = {opt->sensors, opt->n_sensors, cols, nd};
    if (!rc)
        rc = recording_read(opt->rec_path, &s->model, &ro, &s->rec, err);
    for (int i = 0; !rc && i < nd; i++) {
        char ov[2048];
        rc = recording_drive_override(&s->rec, &s->model, inputs[i], cols[i], ov, sizeof ov, err);
        if (!rc)
            rc = calibrate_setup_add_fixed(s, ov, err);
    }
    /* a free or release test whose recording starts before the release: cut there */
    if (!rc)
        release_cut(opt, nd, s);
    /* the test covers the recording (and the largest shift) */
    if (!rc) {
        char ov[128];
        double end = s->rec.t[s->rec.n - 1] + fmax(0, opt->max_shift) + 2 * s->model.step;
        snprintf(ov, sizeof ov, "test.duration=%.17g", end);
        rc = calibrate_setup_add_fixed(s, ov, err);
    }
    if (!rc) {
        model_free(&s->model);
        rc = scene_load_string(s->scene_text, s->source, base, s->fixed, s->n_fixed, &s->model, err);
    }
    /* the samples used: the window, with held-out blocks */
    if (!rc) {
        s->mask = calloc((size_t)s->rec.n, 1);
        if (!s->mask)
            rc = bs_error(err, BS_ERR_RUN, "out of memory");
    }
    if (!rc) {
        int first = -1, last = -1;
        for (int i = 0; i < s->rec.n; i++) {
            double t = s->rec.t[i];
            if (t >= opt->from && (opt->to <= opt->from || t <= opt->to)) {
                s->mask[i] = 1;
                if (first < 0)
                    first = i;
                last = i;
            }
        }
        if (first < 0 || last - first < 10)
            rc = bs_error(err, BS_ERR_INPUT, "%s: fewer than 10 samples in the window %g .. %g s",
                          s->rec.path, opt->from, opt->to);
        else if (opt->holdout_blocks > 0) {
            int blocks = 4 * opt->holdout_blocks, span = last - first + 1;
            for (int i = first; i <= last; i++) {
                int b = (int)((long)(i - first) * blocks / span);
                if (b % 4 == 1)
                    s->mask[i] = 2;
            }
        }
    }
    if (rc) {
        calibrate_setup_free(s);
        return rc;
    }
    CalProblem *p = &s->problem;
    p->scene_text = s->scene_text;
    p->source = s->source;
    p->base_dir = base;
    p->fixed = s->fixed;
    p->n_fixed = s->n_fixed;
    p->rec = &s->rec;
    p->mask = s->mask;
    p->max_shift = opt->max_shift;
    return BS_OK;
}

void calibrate_setup_window(const CalSetup *s, int *first, int *last)
{
    *first = *last = -1;
    for (int i = 0; i < s->rec.n; i++)
        if (s->mask[i]) {
            if (*first < 0)
                *first = i;
            *last = i;
        }
}

void calibrate_setup_free(CalSetup *s)
{
    free(s->scene_text);
    free(s->mask);
    model_free(&s->model);
    recording_free(&s->rec);
    memset(s, 0, sizeof *s);
}

int calibrate_param_parse(const CalSetup *s, const char *text, CalParam *q, BsError *err)
{
    memset(q, 0, sizeof *q);
    char path[256];
    const char *eq = strchr(text, '=');
    size_t len = eq ? (size_t)(eq - text) : strlen(text);
    if (len == 0 || len >= sizeof path)
        return bs_error(err, BS_ERR_INPUT, "--fit '%s': expected PATH[=LO:HI]", text);
    memcpy(path, text, len);
    path[len] = '\0';
    int have_bounds = 0;
    if (eq) {
        char *end = NULL;
        q->lo = strtod(eq + 1, &end);
        if (end == eq + 1 || *end != ':')
            return bs_error(err, BS_ERR_INPUT, "--fit '%s': expected bounds LO:HI after '='", text);
        const char *h = end + 1;
        q->hi = strtod(h, &end);
        if (end == h || *end || !(q->hi > q->lo) || !isfinite(q->lo) || !isfinite(q->hi))
            return bs_error(err, BS_ERR_INPUT, "--fit '%s': expected LO < HI", text);
        have_bounds = 1;
    }
    snprintf(q->name, sizeof q->name, "%s", path);
    if (!strncmp(path, "gain:", 5) || !strncmp(path, "delay:", 6)) {
        int gain = path[0] == 'g';
        const char *sensor = path + (gain ? 5 : 6);
        q->channel = -1;
        for (int c = 0; c < s->rec.n_channels; c++)
            if (!strcmp(s->rec.name[c], sensor))
                q->channel = c;
        if (q->channel < 0)
            return bs_error(err, BS_ERR_INPUT, "--fit %s: '%s' is not a channel of the recording",
                            path, sensor);
        q->kind = gain ? CAL_SENSOR_GAIN : CAL_SENSOR_DELAY;
        q->start = gain ? 1 : 0;
        if (!have_bounds) {
            q->lo = gain ? 0.5 : -0.05;
            q->hi = gain ? 2 : 0.05;
        }
        q->log = gain && q->lo > 0;
        return BS_OK;
    }
    cJSON *root = cJSON_Parse(s->scene_text);
    if (!root)
        return bs_error(err, BS_ERR_INPUT, "%s: the scene text is not JSON", s->source);
    /* the value in the scene as the user gave it (before the fixed edits) */
    const cJSON *item = scene_edit_at(root, path);
    q->kind = CAL_SCENE;
    q->n_paths = 1;
    snprintf(q->path[0], sizeof q->path[0], "%s", path);
    int rc = BS_OK;
    size_t pl = strlen(path);
    if (cJSON_IsArray(item)) {
        int n = cJSON_GetArraySize(item);
        const cJSON *e;
        cJSON_ArrayForEach(e, item) if (!cJSON_IsNumber(e)) n = 0;
        if (n < 1 || n > 3) {
            rc = bs_error(err, BS_ERR_INPUT, "--fit %s: an array that is not 1 to 3 numbers; "
                          "expected a number or a vector", path);
        } else {
            q->kind = CAL_SCENE_SCALE;
            q->n_base = 0;
            cJSON_ArrayForEach(e, item) q->base[q->n_base++] = e->valuedouble;
            q->start = 1;
            if (!have_bounds) {
                q->lo = 0.5;
                q->hi = 2;
            }
            snprintf(q->name, sizeof q->name, "%s (multiplier)", path);
        }
    } else if (cJSON_IsNumber(item)) {
        double v = item->valuedouble;
        q->start = v;
        if (!have_bounds) {
            if (v > 0) {
                q->lo = v / 10;
                q->hi = v * 10;
            } else {
                rc = bs_error(err, BS_ERR_INPUT, "--fit %s: the value is %g; give bounds "
                              "PATH=LO:HI for a value that is not positive", path, v);
            }
        }
    } else if (!item && pl >= 5 && !strcmp(path + pl - 5, "scale")) {
        q->start = 1;
        if (!have_bounds) {
            q->lo = 0.1;
            q->hi = 10;
        }
    } else if (!item && have_bounds) {
        q->start = q->lo > 0 ? sqrt(q->lo * q->hi) : 0.5 * (q->lo + q->hi);
    } else {
        rc = bs_error(err, BS_ERR_INPUT, "--fit %s: %s in the scene %s; expected the path of a "
                      "number (or give bounds PATH=LO:HI for a key to add)", path,
                      item ? "not a number" : "no such value", s->source);
    }
    cJSON_Delete(root);
    if (rc)
        return rc;
    q->log = q->lo > 0;
    if (q->start < q->lo || q->start > q->hi)
        q->start = q->log ? sqrt(q->lo * q->hi) : 0.5 * (q->lo + q->hi);
    return BS_OK;
}
