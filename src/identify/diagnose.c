/* diagnose.c — locate the mismatch, name the missing physics, model it, show
 * the fit improve (diagnose.h). */
#include "identify/diagnose.h"

#include <cjson/cJSON.h>
#include <lapacke.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "identify/diagnose_internal.h"
#include "analysis/hilbert.h"
#include "base/parallel.h"
#include "engine/run.h"
#include "scene/scene_edit.h"
#include "scene/scene_internal.h"
#include "engine/sim.h"
#include "analysis/spectrum.h"

/* periods of phase drift over a window beyond which a least-squares fit of an
 * oscillation loses its way (the amplitude shrinks, the minima multiply) */
#define DRIFT_LIMIT 0.15
/* a residual whose lag-1 autocorrelation is below this is taken for sensor noise */
#define WHITE_LAG1 0.3

DiagnoseOptions diagnose_options_default(void)
{
    DiagnoseOptions o;
    memset(&o, 0, sizeof o);
    o.max_evals = 60;
    o.max_fits = 2;
    o.max_rounds = 2;
    o.min_screen = 0.02;
    o.bic_margin = 10;
    o.holdout_gain = 0.02;
    o.release_amplitude = 1;
    o.jobs = parallel_cpu_count();
    return o;
}

static double wall_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

static void add_line(DiagnoseResult *r, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void add_line(DiagnoseResult *r, const char *fmt, ...)
{
    if (r->n_lines >= DIAG_MAX_LINES)
        return;
    char buf[1024];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(buf, sizeof buf, fmt, ap);
    va_end(ap);
    r->lines[r->n_lines] = strdup(buf);
    if (r->lines[r->n_lines])
        r->n_lines++;
}

/* ------------------------------------------------------------ the state of a round */

typedef struct State {
    int n_edits;
    char *edits[DIAG_MAX_FOUND * CAND_MAX_EDITS]; /* accepted candidates' edits (borrowed) */
    int n_params;
    CalParam params[CAL_MAX_PARAMS];  /* [release multiplier], accepted candidates' */
    int cand_of[CAL_MAX_PARAMS];      /* candidate index of each parameter, -1: release */
    CalEval eval;                     /* at the values (pred kept) */
    double bic;
    cJSON *tree;                      /* the scene with the accepted edits and values */
    /* fits over growing windows when the phase drifts (see staged_fit) */
    int n_stages;
    double stage_end[8];              /* s; the last stage is the whole window */
    unsigned char *screen_mask;       /* the first stage's samples (NULL: the set-up's mask) */
    SimRest rest;                     /* the baseline's equilibrium: every search of the
                                         screens and fits starts from it (x NULL: none) */
} State;

/* the overrides of a problem: the set-up's fixed edits, the state's, the candidate's */
typedef struct Fixed {
    SceneOverride ov[CAL_MAX_FIXED + DIAG_MAX_FOUND * CAND_MAX_EDITS + CAND_MAX_EDITS +
                     CAL_MAX_PARAMS * CAL_MAX_PATHS]; /* the last for element_stats' values */
    int n;
} Fixed;

static void fixed_make(const CalSetup *s, const State *st, const Candidate *c, Fixed *f)
{
    f->n = 0;
    for (int i = 0; i < s->n_fixed; i++)
        f->ov[f->n++] = s->fixed[i];
    for (int i = 0; i < st->n_edits; i++)
        f->ov[f->n++].text = st->edits[i];
    for (int i = 0; c && i < c->n_edits; i++)
        f->ov[f->n++].text = c->edits[i];
}

static CalProblem problem_with(const CalSetup *s, const State *st, const Fixed *f,
                               const DiagnoseOptions *opt)
{
    CalProblem p = s->problem;
    p.warm = st->rest.x ? &st->rest : NULL;
    p.fixed = f->ov;
    p.n_fixed = f->n;
    p.max_evals = opt->max_evals;
    p.method = CAL_LEVENBERG_MARQUARDT; /* started near the optimum (the screen's step, the
                                           round's state): a few Jacobians */
    return p;
}

/* ------------------------------------------------------------ element scales */

static int element_stats(const CalSetup *s, const State *st, ElementStats *out, int n_out,
                         int *sims, BsError *err)
{
    Fixed f;
    fixed_make(s, st, NULL, &f);
    char texts[CAL_MAX_PARAMS * CAL_MAX_PATHS][512];
    int nt = 0;
    for (int k = 0; k < st->n_params; k++) {
        int w = cal_param_overrides(&st->params[k], st->params[k].value, texts + nt,
                                    CAL_MAX_PARAMS * CAL_MAX_PATHS - nt);
        for (int j = 0; j < w; j++)
            f.ov[f.n++].text = texts[nt + j];
        nt += w;
    }
    Model m;
    int rc = scene_load_string(s->scene_text, s->source, s->problem.base_dir, f.ov, f.n, &m, err);
    if (rc)
        return rc;
    Sim *sim = NULL;
    rc = sim_create_from(&m, st->rest.x ? &st->rest : NULL, NULL, NULL, &sim, err);
    if (rc) {
        model_free(&m);
        return rc;
    }
    int ne = m.n_force_elements < n_out ? m.n_force_elements : n_out;
    double *sv = calloc((size_t)ne * 3 + 1, sizeof *sv); /* sum v^2, sum T, sum T^2 */
    memset(out, 0, sizeof *out * (size_t)n_out);
    long steps = lround(model_duration(&m) / m.step), k = 0;
    BsError step_err = {0, ""};
    for (; sv && k < steps; k++) {
        if (sim_step(sim, &step_err))
            break;
        for (int i = 0; i < ne; i++) {
            double x, v, T;
            sim_force_element_state(sim, i, &x, &v, &T);
            out[i].x_max = fmax(out[i].x_max, fabs(x));
            out[i].t_max = fmax(out[i].t_max, fabs(T));
            sv[3 * i] += v * v;
            sv[3 * i + 1] += T;
            sv[3 * i + 2] += T * T;
        }
    }
    for (int i = 0; sv && k > 0 && i < ne; i++) {
        out[i].v_rms = sqrt(sv[3 * i] / k);
        double mean = sv[3 * i + 1] / k;
        out[i].t_rms = sqrt(fmax(0, sv[3 * i + 2] / k - mean * mean));
    }
    free(sv);
    sim_destroy(sim);
    model_free(&m);
    (*sims)++;
    return BS_OK;
}

/* ------------------------------------------------------------ least squares */

/* r ~ X beta (m x k, column-major) by least squares (SVD, rank-revealing):
 * returns the sum of squares it removes from r, beta in beta. The columns are
 * scaled to unit norm first: the rank is judged on their directions, not their
 * units (a cubic coefficient's column, per N/m^3, is 1e-10 of an offset's and
 * was cut as rank-deficient). */
static double lsq_removed(const double *r, int m, const double *X, int k, double *beta)
{
    double *A = malloc(sizeof *A * (size_t)m * k), *b = malloc(sizeof *b * (size_t)m);
    double sv[48], norm[48];
    if (!A || !b || k > 48) {
        free(A);
        free(b);
        return 0;
    }
    memcpy(A, X, sizeof *A * (size_t)m * k);
    memcpy(b, r, sizeof *b * (size_t)m);
    for (int j = 0; j < k; j++) {
        double ss = 0;
        for (int i = 0; i < m; i++)
            ss += A[(size_t)j * m + i] * A[(size_t)j * m + i];
        norm[j] = ss > 0 && isfinite(ss) ? sqrt(ss) : 1;
        for (int i = 0; i < m; i++)
            A[(size_t)j * m + i] /= norm[j];
    }
    /* a non-finite entry makes dgelsd loop for ever: nothing is removed then */
    for (size_t i = 0; i < (size_t)m * k; i++)
        if (!isfinite(A[i]) || (i < (size_t)m && !isfinite(b[i]))) {
            free(A);
            free(b);
            return 0;
        }
    lapack_int rank = 0;
    int info = LAPACKE_dgelsd(LAPACK_COL_MAJOR, m, k, 1, A, m, b, m, sv, 1e-10, &rank);
    double removed = 0;
    if (info == 0) {
        for (int j = 0; j < k; j++)
            beta[j] = b[j] / norm[j];
        double ss0 = 0, ss1 = 0;
        for (int i = 0; i < m; i++) {
            double fit = 0;
            for (int j = 0; j < k; j++)
                fit += X[(size_t)j * m + i] * beta[j];
            ss0 += r[i] * r[i];
            ss1 += (r[i] - fit) * (r[i] - fit);
        }
        removed = ss0 - ss1;
    }
    free(A);
    free(b);
    return removed;
}

/* The set-up's mask cut at t_end (s): fit and held-out samples after it unused. */
static unsigned char *mask_until(const CalSetup *s, double t_end)
{
    unsigned char *m = malloc((size_t)s->rec.n);
    if (!m)
        return NULL;
    for (int i = 0; i < s->rec.n; i++)
        m[i] = s->rec.t[i] <= t_end ? s->mask[i] : 0;
    return m;
}

/* A fit over growing windows of the record (a continuation): when the scene's
 * frequency is off, the phase drifts over a long record and the objective has
 * many minima in every parameter that moves the frequency; over a window short
 * enough that the drift stays below a quarter period it has one. Each stage
 * starts from the one before, the last is the whole window (with the
 * uncertainty). */
static int staged_fit(const CalSetup *s, const State *st, const CalProblem *p0, CalParam *params,
                      int n, CalResult *res, BsError *err)
{
    int sims = 0;
    SimRest stage_rest = {{0}, 0, NULL};
    for (int k = 0; k + 1 < st->n_stages; k++) {
        CalProblem p = *p0;
        unsigned char *m = mask_until(s, st->stage_end[k]);
        if (!m)
            return bs_error(err, BS_ERR_RUN, "out of memory");
        p.mask = m;
        p.skip_covariance = 1;
        p.max_evals = p0->max_evals / 2 > 8 ? p0->max_evals / 2 : 8;
        CalResult r;
        int rc = calibrate_fit(&p, params, n, &r, err);
        free(m);
        sims += r.n_evals;
        /* the next stage's searches start from this one's rest */
        sim_rest_free(&stage_rest);
        stage_rest = r.rest;
        r.rest.x = NULL;
        cal_result_free(&r);
        if (rc) {
            sim_rest_free(&stage_rest);
            return rc;
        }
        for (int j = 0; j < n; j++)
            params[j].start = params[j].value;
    }
    CalProblem p = *p0;
    if (stage_rest.x)
        p.warm = &stage_rest;
    int rc = calibrate_fit(&p, params, n, res, err);
    sim_rest_free(&stage_rest);
    res->n_evals += sims;
    return rc;
}

/* ------------------------------------------------------------ screening */

/* Is q the same scene parameter as one of the state's? Its index, or -1. */
static int state_index(const State *st, const CalParam *q)
{
    for (int j = 0; j < st->n_params; j++) {
        const CalParam *a = &st->params[j];
        if (a->kind == q->kind && a->n_paths == q->n_paths && a->channel == q->channel &&
            (a->n_paths == 0 || !strcmp(a->path[0], q->path[0])))
            return j;
    }
    return -1;
}

/* What every screen of a round shares: the rows (the screen mask's fit samples,
 * every channel), the residual, and the columns the alignment and the state's own
 * parameters already explain: a constant per channel, the time shift, the release
 * amplitude and each fitted scene parameter of the state (the user's --fit values,
 * the effects accepted and the levels refitted with them). Column-major. */
typedef struct ScreenBase {
    int m, k;               /* rows, columns */
    double *X;              /* m x k */
    double *r;              /* m */
    double *z, *dzdt;       /* m: the baseline's signal (offset removed) and rate, normalised */
    int *ch;                /* m: the channel of each row */
    double ssr;
    const unsigned char *mask;
} ScreenBase;

static void screen_base_free(ScreenBase *b)
{
    free(b->X);
    free(b->r);
    free(b->z);
    free(b->dzdt);
    free(b->ch);
    memset(b, 0, sizeof *b);
}

/* The sensitivity of the prediction to the scene parameter q (with candidate c's
 * edits when not NULL): one simulation at probe against the baseline at absent,
 * over the base's rows, normalised; the probe's own offsets removed (the
 * constant columns carry them). 0, or -1 when the run failed. */
static int sensitivity(const CalSetup *s, const State *st, const Candidate *c, const CalParam *q,
                       double probe, double absent, const DiagnoseOptions *opt, const ScreenBase *b,
                       double *col, int *sims, BsError *err)
{
    Fixed f;
    fixed_make(s, st, c, &f);
    CalProblem p = problem_with(s, st, &f, opt);
    p.shift0 = st->eval.shift;
    p.max_shift = 0;
    CalParam params[CAL_MAX_PARAMS];
    double values[CAL_MAX_PARAMS];
    int np = st->n_params;
    memcpy(params, st->params, sizeof params[0] * (size_t)np);
    for (int j = 0; j < np; j++)
        values[j] = st->params[j].value;
    int idx = state_index(st, q);
    if (idx < 0) {
        if (np >= CAL_MAX_PARAMS)
            return -1;
        idx = np++;
        params[idx] = *q;
    }
    values[idx] = probe;
    CalEval e;
    memset(&e, 0, sizeof e);
    int rc = calibrate_eval(&p, params, np, values, 1, NULL, &e, err);
    (*sims)++;
    if (rc || e.status != BS_OK) {
        cal_eval_free(&e);
        return -1;
    }
    const CalEval *B = &st->eval;
    const Recording *rec = &s->rec;
    int nc = rec->n_channels, row = 0;
    double dv = probe - absent;
    for (int i = 0; i < rec->n; i++) {
        if (b->mask[i] != 1)
            continue;
        for (int ch = 0; ch < nc; ch++, row++) {
            size_t at = (size_t)i * nc + ch;
            double d = e.pred[at] - e.offset[ch] + B->offset[ch] - B->pred[at];
            col[row] = dv != 0 ? d / dv / B->weight[ch] : 0;
        }
    }
    cal_eval_free(&e);
    return 0;
}

static int screen_base_make(const CalSetup *s, const State *st, const DiagnoseOptions *opt,
                            ScreenBase *b, int *sims, BsError *err)
{
    memset(b, 0, sizeof *b);
    const Recording *rec = &s->rec;
    const CalEval *B = &st->eval;
    b->mask = st->screen_mask ? st->screen_mask : s->mask;
    int nc = rec->n_channels, n = rec->n, n_fit = 0;
    for (int i = 0; i < n; i++)
        n_fit += b->mask[i] == 1;
    b->m = n_fit * nc;
    int n_scene = 0;
    for (int j = 0; j < st->n_params; j++)
        n_scene += st->cand_of[j] != -1 && (st->params[j].kind == CAL_SCENE);
    int has_release = st->n_params > 0 && st->cand_of[0] == -1;
    int kmax = nc + (s->problem.max_shift > 0) + has_release + n_scene;
    b->X = calloc((size_t)b->m * (kmax + 1), sizeof *b->X);
    b->r = malloc(sizeof *b->r * (size_t)b->m);
    b->z = malloc(sizeof *b->z * (size_t)b->m);
    b->dzdt = malloc(sizeof *b->dzdt * (size_t)b->m);
    b->ch = malloc(sizeof *b->ch * (size_t)b->m);
    if (!b->X || !b->r || !b->z || !b->dzdt || !b->ch) {
        screen_base_free(b);
        return bs_error(err, BS_ERR_RUN, "out of memory");
    }
    int row = 0, m = b->m;
    for (int i = 0; i < n; i++) {
        if (b->mask[i] != 1)
            continue;
        int i0 = i > 0 ? i - 1 : i, i1 = i < n - 1 ? i + 1 : i;
        for (int ch = 0; ch < nc; ch++, row++) {
            double w = B->weight[ch], pb = B->pred[(size_t)i * nc + ch];
            b->r[row] = (recording_value(rec, i, ch) - pb) / w;
            b->z[row] = (pb - B->offset[ch]) / w;
            b->dzdt[row] = (B->pred[(size_t)i1 * nc + ch] - B->pred[(size_t)i0 * nc + ch]) /
                           (rec->t[i1] - rec->t[i0]) / w;
            b->ch[row] = ch;
            int col = 0;
            for (int cc = 0; cc < nc; cc++)
                b->X[(size_t)(col++) * m + row] = cc == ch ? 1 / w : 0;
            if (s->problem.max_shift > 0)
                b->X[(size_t)(col++) * m + row] = b->dzdt[row];
            if (has_release)
                b->X[(size_t)(col++) * m + row] = b->z[row];
        }
    }
    b->k = nc + (s->problem.max_shift > 0) + has_release;
    for (int j = 0; j < st->n_params; j++) {
        const CalParam *q = &st->params[j];
        if (st->cand_of[j] == -1 || q->kind != CAL_SCENE)
            continue;
        double v = q->value, probe = q->log ? v * 1.05 : v + 0.02 * (q->hi - q->lo);
        if (probe > q->hi)
            probe = q->log ? v / 1.05 : v - 0.02 * (q->hi - q->lo);
        if (!sensitivity(s, st, NULL, q, probe, v, opt, b, b->X + (size_t)b->k * m, sims, err))
            b->k++;
    }
    for (int i = 0; i < m; i++)
        b->ssr += b->r[i] * b->r[i];
    return BS_OK;
}

/* Screens a candidate whose sensitivity column is col: the share of the residual
 * it removes beyond the base's columns and its competitors' (comp: n_comp columns),
 * and the linearised step's value. */
static void screen_with(const ScreenBase *b, const double *col, const double *const *comp, int n_comp,
                        const int *comp_of, const double *comp_absent, DiagCandidate *dc,
                        const DiagnoseOptions *opt)
{
    for (int j = 0; j < DIAG_MAX_COMP; j++)
        dc->screen_comp[j] = NAN;
    int m = b->m, k = 1 + n_comp + b->k;
    double *X = malloc(sizeof *X * (size_t)m * k);
    dc->screened = 0;
    dc->screen_gain = 0;
    dc->plausible = 0;
    if (!X)
        return;
    memcpy(X, col, sizeof *X * (size_t)m);
    for (int j = 0; j < n_comp; j++)
        memcpy(X + (size_t)(1 + j) * m, comp[j], sizeof *X * (size_t)m);
    memcpy(X + (size_t)(1 + n_comp) * m, b->X, sizeof *X * (size_t)m * b->k);
    double beta[48] = {0}, beta0[48] = {0};
    /* the share the candidate with its competitors removes beyond the base (their
       fit is joint): so a level's column does not hide what shares its shape */
    double with = lsq_removed(b->r, m, X, k, beta);
    double without = lsq_removed(b->r, m, X + (size_t)(1 + n_comp) * m, k - 1 - n_comp, beta0);
    free(X);
    const Candidate *c = &dc->cand;
    const CalParam *q = &c->param;
    dc->screened = 1;
    dc->screen_gain = b->ssr > 0 ? fmax(0, with - without) / b->ssr : 0;
    dc->screen_value = c->absent + beta[0];
    /* the competitors' values of the same linearised joint step */
    for (int j = 0; j < n_comp && comp_of; j++)
        if (comp_of[j] >= 0 && comp_of[j] < 2)
            dc->screen_comp[comp_of[j]] = comp_absent[j] + beta[1 + j];
    /* a step of the wrong sign for a new element (a negative friction) is unphysical;
       a step past a bound only starts the fit at the bound (the fit says where it ends) */
    int new_element = !(c->absent > q->lo);
    int wrong_sign = new_element && dc->screen_value <= c->absent;
    /* fitted with its competitors, a new element's linearised step far from their
       optimum says little: its fit starts at the probe */
    if (wrong_sign && dc->n_comp > 0) {
        wrong_sign = 0;
        dc->screen_value = c->probe;
    }
    dc->screen_value_out = wrong_sign || dc->screen_value < q->lo || dc->screen_value > q->hi;
    dc->plausible = !wrong_sign && isfinite(dc->screen_value) && dc->screen_gain >= opt->min_screen;
}

/* the sensitivity column of a candidate (sensor parameters: from the baseline's
 * signal; scene parameters: one simulation); 0 or -1 */
static int candidate_column(const CalSetup *s, const State *st, const DiagCandidate *dc,
                            const DiagnoseOptions *opt, const ScreenBase *b, double *col, int *sims)
{
    const CalParam *q = &dc->cand.param;
    if (q->kind == CAL_SENSOR_GAIN || q->kind == CAL_SENSOR_DELAY) {
        for (int i = 0; i < b->m; i++)
            col[i] = b->ch[i] != q->channel ? 0 : q->kind == CAL_SENSOR_GAIN ? b->z[i] : -b->dzdt[i];
        return 0;
    }
    BsError e = {0, ""};
    return sensitivity(s, st, &dc->cand, q, dc->cand.probe, dc->cand.absent, opt, b, col, sims, &e);
}

/* ------------------------------------------------------------ fitting */

/* The values a candidate's joint fit holds: the state's, its competitors not in the
 * state, itself. At most CAL_MAX_PARAMS (diagnose_run checks before fitting). */
static int fit_size(const State *st, const DiagCandidate *dc)
{
    int n = st->n_params + 1;
    for (int j = 0; j < dc->n_comp; j++)
        n += state_index(st, &dc->comp[j]) < 0;
    return n;
}

/* Fits a candidate with the state's parameters and its competitors (child side). */
static int fit_candidate(const CalSetup *s, const State *st, const DiagCandidate *dc,
                         const DiagnoseOptions *opt, int jobs, CalParam *params_out, int *n_out,
                         CalResult *res, BsError *err)
{
    Fixed f;
    fixed_make(s, st, &dc->cand, &f);
    CalProblem p = problem_with(s, st, &f, opt);
    p.jobs = jobs;
    if (fit_size(st, dc) > CAL_MAX_PARAMS)
        return bs_error(err, BS_ERR_INPUT, "%s %s: its fit would hold %d values, more than %d",
                        CANDIDATE_KINDS[dc->cand.kind].name, dc->cand.where, fit_size(st, dc),
                        CAL_MAX_PARAMS);
    int np = st->n_params;
    memcpy(params_out, st->params, sizeof params_out[0] * (size_t)np);
    for (int j = 0; j < np; j++)
        params_out[j].start = dc->have_start ? dc->start_state[j] : st->params[j].value;
    for (int j = 0; j < dc->n_comp; j++)
        if (state_index(st, &dc->comp[j]) < 0) {
            params_out[np] = dc->comp[j];
            if (dc->have_start)
                params_out[np].start = dc->comp_start[j];
            np++;
        }
    params_out[np] = dc->cand.param;
    const CalParam *q = &dc->cand.param;
    double start = dc->screen_value;
    if (!isfinite(start))
        start = dc->cand.probe;
    if (dc->cand.level && q->log && dc->cand.absent > 0) /* a level: a third to three times */
        start = fmin(3 * dc->cand.absent, fmax(dc->cand.absent / 3, start));
    if (q->log)
        start = fmin(q->hi / 1.01, fmax(q->lo * 1.01, start));
    else
        start = fmin(q->hi, fmax(q->lo, start));
    params_out[np].start = start;
    np++;
    *n_out = np;
    if (np > 2)
        p.max_evals = opt->max_evals * np / 2; /* a joint fit needs more */
    return staged_fit(s, st, &p, params_out, np, res, err);
}

typedef struct ScreenCtx {
    const CalSetup *s;
    const State *st;
    DiagCandidate *cand;          /* the round's candidates */
    const DiagnoseOptions *opt;
    const ScreenBase *base;
    int n;                        /* the round's candidates */
    double **level_col;           /* per candidate: its column when it is a level, else NULL */
    int *task;                    /* task index -> candidate index */
} ScreenCtx;

typedef struct ScreenOut {
    int screened, plausible, out_of_bounds, sims;
    double gain, value, comp_value[DIAG_MAX_COMP];
} ScreenOut;

/* the level candidates' columns (phase 1): m doubles out */
static int level_task(int i, void *vctx, void **out, size_t *len)
{
    ScreenCtx *c = vctx;
    const DiagCandidate *dc = &c->cand[c->task[i]];
    double *col = malloc(sizeof *col * (size_t)c->base->m + sizeof(int));
    if (!col)
        return 1;
    int sims = 0;
    if (candidate_column(c->s, c->st, dc, c->opt, c->base, col, &sims)) {
        free(col);
        *out = NULL;
        *len = 0;
        return 0;
    }
    memcpy(col + c->base->m, &sims, sizeof sims);
    *out = col;
    *len = sizeof *col * (size_t)c->base->m + sizeof(int);
    return 0;
}

/* the competitors' columns of a candidate: the level candidates at its site */
static int competitor_columns(const ScreenCtx *c, int n_cand, const DiagCandidate *dc, const double **cols,
                              int *comp_of, double *absent)
{
    int n = 0;
    for (int j = 0; j < dc->n_comp; j++) {
        if (state_index(c->st, &dc->comp[j]) >= 0)
            continue; /* in the base already */
        for (int i = 0; i < n_cand; i++)
            if (c->level_col[i] && !strcmp(c->cand[i].cand.param.path[0], dc->comp[j].path[0])) {
                comp_of[n] = j;
                absent[n] = c->cand[i].cand.absent;
                cols[n++] = c->level_col[i];
                break;
            }
    }
    return n;
}

static int screen_task(int i, void *vctx, void **out, size_t *len)
{
    ScreenCtx *c = vctx;
    int ci = c->task[i];
    DiagCandidate dc = c->cand[ci];
    ScreenOut *o = calloc(1, sizeof *o);
    double *col = malloc(sizeof *col * (size_t)c->base->m);
    if (!o || !col) {
        free(o);
        free(col);
        return 1;
    }
    int sims = 0;
    if (!candidate_column(c->s, c->st, &dc, c->opt, c->base, col, &sims)) {
        const double *comp[DIAG_MAX_COMP];
        int comp_of[DIAG_MAX_COMP];
        double comp_absent[DIAG_MAX_COMP];
        int n_comp = competitor_columns(c, c->n, &dc, comp, comp_of, comp_absent);
        screen_with(c->base, col, comp, n_comp, comp_of, comp_absent, &dc, c->opt);
    }
    free(col);
    o->screened = dc.screened;
    o->plausible = dc.plausible;
    o->out_of_bounds = dc.screen_value_out;
    o->sims = sims;
    o->gain = dc.screen_gain;
    o->value = dc.screen_value;
    for (int j = 0; j < DIAG_MAX_COMP; j++)
        o->comp_value[j] = dc.screen_comp[j];
    *out = o;
    *len = sizeof *o;
    return 0;
}

/* One start of a candidate's fit, a child's task: the candidate alone (the levels at
   its site kept), jointly with its competitors, or jointly from half its site's level
   fit moved into it. The starts of all candidates run side by side; which one a
   candidate keeps is decided afterwards, the same as one after the other. */
enum { START_ALONE, START_JOINT, START_SPLIT };

typedef struct FitJob {
    DiagCandidate d;              /* the candidate, with the start it is fitted from */
    int cand;                     /* its index in the round's fit order */
    int start;                    /* START_* */
} FitJob;

typedef struct FitCtx {
    const CalSetup *s;
    const State *st;
    const FitJob *job;
    const DiagnoseOptions *opt;
    int jobs_per_fit;             /* processes each fit's Jacobians may use */
} FitCtx;

/* a fit's result, the prediction (rec.n x channels doubles) after it */
typedef struct FitOut {
    int rc, sims, np;
    double value, sigma, bic;
    CalParam params[CAL_MAX_PARAMS];
    CalEval after;                /* .pred not used: the doubles follow */
    char message[1024];
} FitOut;

static int fit_task(int i, void *vctx, void **out, size_t *len)
{
    FitCtx *c = vctx;
    size_t npred = (size_t)c->s->rec.n * c->s->rec.n_channels;
    FitOut *o = calloc(1, sizeof *o + npred * sizeof(double));
    if (!o)
        return 1;
    CalResult r;
    memset(&r, 0, sizeof r);
    BsError e = {0, ""};
    o->rc = fit_candidate(c->s, c->st, &c->job[i].d, c->opt, c->jobs_per_fit, o->params, &o->np, &r, &e);
    o->sims = r.n_evals;
    snprintf(o->message, sizeof o->message, "%.1000s", e.message);
    if (o->rc == BS_OK) {
        o->value = o->params[o->np - 1].value;
        o->sigma = o->params[o->np - 1].sigma;
        o->bic = r.bic;
        o->after = r.after;
        o->after.pred = NULL;
        if (r.after.pred)
            memcpy(o + 1, r.after.pred, npred * sizeof(double));
    }
    cal_result_free(&r);
    *out = o;
    *len = sizeof *o + npred * sizeof(double);
    return 0;
}

/* The joint start from the screen's linearised joint step (the candidate and its
   competitors together) when it gives every competitor inside its bounds: the same
   point whatever the competitors' values before (a scene calibrated first or not).
   1 and dj filled, or 0. */
static int joint_from_screen(const State *st, const DiagCandidate *dc, DiagCandidate *dj)
{
    *dj = *dc;
    int ok = 1;
    for (int j = 0; j < dc->n_comp; j++) {
        const CalParam *q = &dc->comp[j];
        double v = dc->screen_comp[j];
        if (state_index(st, q) >= 0)
            v = q->value;
        ok &= isfinite(v) && v > q->lo && v < q->hi;
        dj->comp_start[j] = v;
    }
    if (ok) {
        dj->have_start = 1;
        for (int k = 0; k < st->n_params; k++)
            dj->start_state[k] = st->params[k].value;
    }
    return ok;
}

/* A candidate with competitors is fitted first alone (the site's level kept), then
   jointly with them, the lower BIC kept; when the joint fit is the better (a level
   that matters: the valley between a level and a damping law is long) also from half
   the level fit's damping moved into the new term (on the real pendulum the screen's
   joint step lies far from the optimum), the better kept. The split start exists when
   the candidate starts from its site's level fit and has a split value. */
static int has_split(const DiagCandidate *dc)
{
    return dc->n_comp > 0 && dc->have_start && dc->split_per_level > 0;
}

static FitJob job_of(const DiagCandidate *dc, int cand, int start)
{
    FitJob j;
    memset(&j, 0, sizeof j);
    j.d = *dc;
    j.cand = cand;
    j.start = start;
    if (start == START_ALONE) {
        j.d.n_comp = 0;
        j.d.have_start = 0;
    } else if (start == START_SPLIT) {
        j.d.comp_start[0] = 0.5 * dc->comp_start[0];
        j.d.screen_value = dc->split_per_level * dc->comp_start[0];
    }
    return j;
}

/* a job's result, NULL when its child failed */
static const FitOut *job_out(void *const *outs, const size_t *lens, int j, size_t npred)
{
    return outs[j] && lens[j] == sizeof(FitOut) + npred * sizeof(double) ? outs[j] : NULL;
}

/* ------------------------------------------------------------ the signature */

/* the dominant spectral peak of a channel (Hz), 0 if none */
static double dominant_frequency(const double *x, int n, int stride, double fs, double f_min)
{
    Spectrum sp;
    BsError e;
    if (spectrum_amplitude(x, n, stride, fs, &sp, &e))
        return 0;
    SpectrumPeak pk[1];
    int np = spectrum_peaks(&sp, f_min, fs / 2.5, 0, 1, pk);
    spectrum_free(&sp);
    return np > 0 ? pk[0].frequency : 0;
}

static int decay_of(const CalSetup *s, const double *series, int stride, int first, int count,
                    double fp, DecayCurves *out)
{
    BsError e;
    double *x = malloc(sizeof *x * (size_t)count);
    if (!x)
        return -1;
    for (int i = 0; i < count; i++)
        x[i] = series[(size_t)(first + i) * stride];
    int rc = decay_curves(x, count, s->rec.sample_rate, s->rec.t[first], fp / 2, fp * 2, out, &e);
    free(x);
    return rc;
}

static void slope_fit(const double *x, const double *y, int n, double *mean_y, double *slope)
{
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (int i = 0; i < n; i++) {
        sx += x[i];
        sy += y[i];
        sxx += x[i] * x[i];
        sxy += x[i] * y[i];
    }
    *mean_y = n ? sy / n : NAN;
    double d = n * sxx - sx * sx;
    *slope = n > 1 && d > 0 ? (n * sxy - sx * sy) / d : NAN;
}

/* Backbone and damping of recording and simulation on their common amplitudes.
 * The channel is the one with the largest share of the baseline's residual. */
static void signature_of(const CalSetup *s, const CalEval *B, int free_decay, Signature *sig,
                         DiagDecay *dd)
{
    const Recording *rec = &s->rec;
    int nc = rec->n_channels;
    sig->decay = 0;
    sig->free_decay = free_decay;
    sig->damping_excess = sig->damping_slope = sig->freq_excess = sig->freq_slope = NAN;
    sig->error_exponent = NAN;
    sig->missing_peak = NAN;
    /* the used window: first .. last sample with mask != 0 */
    int first, last;
    calibrate_setup_window(s, &first, &last);
    int count = last - first + 1;
    if (first < 0 || count < 16)
        return;
    double worst = -1;
    int ch = 0;
    for (int c = 0; c < nc; c++) {
        double e = B->rms_err[c] / B->weight[c];
        if (e > worst) {
            worst = e;
            ch = c;
        }
    }
    dd->channel = ch;
    double span = rec->t[last] - rec->t[first];
    /* the error against the amplitude, window by window */
    enum { W = 10 };
    double lr[W], ls[W];
    int nw = 0;
    double amin = INFINITY, amax = 0;
    for (int w = 0; w < W; w++) {
        int a = first + (int)((long)count * w / W), b = first + (int)((long)count * (w + 1) / W);
        double sum = 0, sum2 = 0, e2 = 0;
        int k = 0;
        for (int i = a; i < b; i++) {
            if (!s->mask[i])
                continue;
            double y = recording_value(rec, i, ch), d = y - B->pred[(size_t)i * nc + ch];
            sum += y;
            sum2 += y * y;
            e2 += d * d;
            k++;
        }
        if (k < 4)
            continue;
        double sd = sqrt(fmax(0, sum2 / k - (sum / k) * (sum / k))), er = sqrt(e2 / k);
        dd->win_t[dd->n_win] = 0.5 * (rec->t[a] + rec->t[b - 1]);
        dd->win_err[dd->n_win] = er;
        dd->win_sd[dd->n_win] = sd;
        dd->n_win++;
        if (sd > 0 && er > 0) {
            lr[nw] = log(er);
            ls[nw] = log(sd);
            amin = fmin(amin, sd);
            amax = fmax(amax, sd);
            nw++;
        }
    }
    if (nw >= 4 && amax > 1.5 * amin) {
        double mean;
        slope_fit(ls, lr, nw, &mean, &sig->error_exponent);
    }
    /* in frequency: the strongest recorded peak with no simulated one within 10 % */
    if (rec->uniform) {
        Spectrum sr, ss;
        BsError e;
        memset(&sr, 0, sizeof sr);
        memset(&ss, 0, sizeof ss);
        if (!spectrum_amplitude(rec->y + (size_t)first * nc + ch, count, nc, rec->sample_rate, &sr, &e) &&
            !spectrum_amplitude(B->pred + (size_t)first * nc + ch, count, nc, rec->sample_rate, &ss, &e)) {
            SpectrumPeak pr[3], ps[3];
            int nr = spectrum_peaks(&sr, 2.0 / span, rec->sample_rate / 2.5, 0.1, 3, pr);
            int ns = spectrum_peaks(&ss, 2.0 / span, rec->sample_rate / 2.5, 0.1, 3, ps);
            sig->missing_peak = 0;
            for (int i = 0; i < nr && !(sig->missing_peak > 0); i++) {
                int matched = 0;
                for (int k = 0; k < ns; k++)
                    matched |= fabs(ps[k].frequency / pr[i].frequency - 1) < 0.1;
                if (!matched)
                    sig->missing_peak = pr[i].frequency;
            }
        }
        spectrum_free(&sr);
        spectrum_free(&ss);
    }
    if (!free_decay || !rec->uniform)
        return;
    /* the decay band: the recording's dominant peak */
    double fp = dominant_frequency(rec->y + (size_t)first * nc + ch, count, nc, rec->sample_rate,
                                   3.0 / span);
    if (!(fp > 0))
        return;
    dd->f_peak = fp;
    if (decay_of(s, rec->y + ch, nc, first, count, fp, &dd->rec) ||
        decay_of(s, B->pred + ch, nc, first, count, fp, &dd->sim))
        return;
    /* each curve over its own amplitudes (the simulation's may be scaled by the
       alignment): from 5 % of its largest to its largest, 8 bins */
    const DecayCurves *cv[2] = {&dd->rec, &dd->sim};
    AmpBins *bins[2] = {&dd->rec_bins, &dd->sim_bins};
    double h_mean[2], h_slope[2], f_mean[2], f_slope[2], a_ref = 0;
    for (int i = 0; i < dd->rec.n; i++)
        a_ref = fmax(a_ref, dd->rec.amp[i]);
    for (int k = 0; k < 2; k++) {
        double amax = 0;
        for (int i = 0; i < cv[k]->n; i++)
            amax = fmax(amax, cv[k]->amp[i]);
        double amin = amax;
        for (int i = 0; i < cv[k]->n; i++)
            if (cv[k]->amp[i] >= 0.05 * amax)
                amin = fmin(amin, cv[k]->amp[i]);
        decay_bin(cv[k], amin, amax * (1 + 1e-9), 8, 20, bins[k]);
        if (bins[k]->n < 3)
            return;
        double la[DECAY_MAX_BINS], lh[DECAY_MAX_BINS], a2[DECAY_MAX_BINS], f[DECAY_MAX_BINS];
        int n = 0;
        for (int j = 0; j < bins[k]->n; j++) {
            if (!(bins[k]->decay[j] > 0))
                continue;
            la[n] = log(bins[k]->amp[j]);
            lh[n] = log(bins[k]->decay[j]);
            a2[n] = (bins[k]->amp[j] / a_ref) * (bins[k]->amp[j] / a_ref);
            f[n] = bins[k]->freq[j];
            n++;
        }
        if (n < 3)
            return;
        slope_fit(la, lh, n, &h_mean[k], &h_slope[k]);
        slope_fit(a2, f, n, &f_mean[k], &f_slope[k]);
        h_mean[k] = exp(h_mean[k]);
        if (k == 0) {
            dd->amp_lo = amin;
            dd->amp_hi = amax;
        } else {
            dd->amp_lo = fmin(dd->amp_lo, amin);
            dd->amp_hi = fmax(dd->amp_hi, amax);
        }
    }
    sig->decay = 1;
    sig->damping_excess = h_mean[0] / h_mean[1] - 1;
    sig->damping_slope = h_slope[0] - h_slope[1];
    sig->freq_excess = f_mean[0] / f_mean[1] - 1;
    sig->freq_slope = (f_slope[0] - f_slope[1]) / f_mean[1];
}

/* The findings of step 2, as sentences. */
static void locate(const CalSetup *s, const CalEval *B, const Signature *sig, const DiagDecay *dd,
                   DiagnoseResult *res)
{
    const Recording *rec = &s->rec;
    int ch = dd->channel, nc = rec->n_channels;
    /* in time */
    if (dd->n_win >= 2) {
        int wmax = 0;
        for (int w = 1; w < dd->n_win; w++)
            if (dd->win_err[w] > dd->win_err[wmax])
                wmax = w;
        double sd = B->weight[ch], e0 = dd->win_err[0], e1 = dd->win_err[dd->n_win - 1];
        add_line(res, "in time (%s): the error is largest near t = %.3g s (RMS %.3g, %.1f %% of the "
                 "recording's SD); it is %.1f %% in the first tenth of the record and %.1f %% in the "
                 "last%s", rec->name[ch], dd->win_t[wmax], dd->win_err[wmax], 100 * dd->win_err[wmax] / sd,
                 100 * e0 / sd, 100 * e1 / sd,
                 e1 > 1.5 * e0 ? ": it grows with time" : e0 > 1.5 * e1 ? ": it shrinks with time" : "");
    }
    /* in frequency: peaks of recording, simulation and residual */
    int first, last;
    calibrate_setup_window(s, &first, &last);
    int count = last - first + 1;
    if (rec->uniform && count >= 16) {
        double *res_x = malloc(sizeof *res_x * (size_t)count);
        Spectrum sr, ss, se;
        BsError e;
        if (res_x) {
            for (int i = 0; i < count; i++)
                res_x[i] = recording_value(rec, first + i, ch) - B->pred[(size_t)(first + i) * nc + ch];
            double span = rec->t[last] - rec->t[first], f_min = 2.0 / span;
            if (!spectrum_amplitude(rec->y + (size_t)first * nc + ch, count, nc, rec->sample_rate, &sr, &e) &&
                !spectrum_amplitude(B->pred + (size_t)first * nc + ch, count, nc, rec->sample_rate, &ss, &e) &&
                !spectrum_amplitude(res_x, count, 1, rec->sample_rate, &se, &e)) {
                SpectrumPeak pr[3], ps[3], pe[3];
                int nr = spectrum_peaks(&sr, f_min, rec->sample_rate / 2.5, 0.1, 3, pr);
                int ns = spectrum_peaks(&ss, f_min, rec->sample_rate / 2.5, 0.1, 3, ps);
                int ne = spectrum_peaks(&se, f_min, rec->sample_rate / 2.5, 0.1, 3, pe);
                char text[512] = "";
                for (int i = 0; i < nr; i++) {
                    int j = -1;
                    for (int k = 0; k < ns; k++)
                        if (fabs(ps[k].frequency / pr[i].frequency - 1) < 0.1)
                            j = k;
                    size_t u = strlen(text);
                    if (j >= 0)
                        snprintf(text + u, sizeof text - u, "%s%.4g Hz (simulation %.4g Hz, %+.2f %%, "
                                 "amplitude x%.3g)", i ? "; " : "", pr[i].frequency, ps[j].frequency,
                                 100 * (ps[j].frequency / pr[i].frequency - 1),
                                 ps[j].amplitude / pr[i].amplitude);
                    else
                        snprintf(text + u, sizeof text - u, "%s%.4g Hz (missing in the simulation)",
                                 i ? "; " : "", pr[i].frequency);
                }
                add_line(res, "in frequency (%s): recording peaks %s", rec->name[ch], nr ? text : "(none)");
                for (int k = 0; k < ns; k++) {
                    int j = -1;
                    for (int i = 0; i < nr; i++)
                        if (fabs(ps[k].frequency / pr[i].frequency - 1) < 0.1)
                            j = i;
                    if (j < 0)
                        add_line(res, "in frequency (%s): the simulation has a peak at %.4g Hz the "
                                 "recording lacks", rec->name[ch], ps[k].frequency);
                }
                if (ne > 0 && nr > 0) {
                    char t2[512] = "";
                    for (int k = 0; k < ne; k++) {
                        double ratio = pe[k].frequency / pr[0].frequency;
                        int harmonic = ratio > 1.8 && fabs(ratio - lround(ratio)) < 0.05;
                        size_t u = strlen(t2);
                        snprintf(t2 + u, sizeof t2 - u, "%s%.4g Hz (%.3g x the main peak%s)", k ? ", " : "",
                                 pe[k].frequency, ratio, harmonic ? ": a harmonic, a nonlinearity" : "");
                    }
                    add_line(res, "in frequency (%s): the residual's peaks are at %s", rec->name[ch], t2);
                }
            }
            spectrum_free(&sr);
            spectrum_free(&ss);
            spectrum_free(&se);
            free(res_x);
        }
    }
    /* in amplitude */
    if (isfinite(sig->error_exponent))
        add_line(res, "in amplitude: the error grows as the signal's amplitude to the power %.2f "
                 "(0: noise or friction, 1: a level error, 2: quadratic, 3: cubic)", sig->error_exponent);
    if (sig->decay) {
        add_line(res, "in amplitude (free decay of %s at %.4g Hz, amplitudes %.3g..%.3g): the recording's "
                 "damping is %+.1f %% of the simulation's on average and %s as the amplitude falls "
                 "(d ln ratio / d ln A = %.2f)%s", rec->name[ch], dd->f_peak, dd->amp_lo, dd->amp_hi,
                 100 * sig->damping_excess, sig->damping_slope < -0.05 ? "rises" :
                 sig->damping_slope > 0.05 ? "falls" : "stays", sig->damping_slope,
                 sig->damping_slope < -0.05 && sig->damping_excess > 0 ? ": Coulomb friction's signature"
                 : sig->damping_slope > 0.05 && sig->damping_excess > 0 ? ": quadratic damping's signature"
                 : fabs(sig->damping_excess) > 0.02 ? ": a damping level's signature" : "");
        add_line(res, "in amplitude (backbone of %s): the recording's frequency is %+.2f %% of the "
                 "simulation's%s (slope %.3g per (A / A_max)^2)%s", rec->name[ch], 100 * sig->freq_excess,
                 fabs(sig->freq_slope) > 0.005 ? (sig->freq_slope > 0 ? " and rises with the amplitude"
                                                                      : " and falls with the amplitude")
                                               : ", the same at every amplitude",
                 sig->freq_slope, fabs(sig->freq_slope) > 0.005 ? (sig->freq_slope > 0 ?
                 ": a hardening spring" : ": a softening spring") : "");
    }
}

/* ------------------------------------------------------------ the run */

/* The largest lag-1 autocorrelation over the channels of the fit samples'
 * residual: near 0 for sensor noise, near 1 for a smooth model error. */
static double residual_lag1(const CalSetup *s, const CalEval *e)
{
    const Recording *rec = &s->rec;
    int nc = rec->n_channels;
    double worst = -1;
    for (int c = 0; c < nc; c++) {
        double num = 0, den = 0, prev = 0;
        int have = 0;
        for (int i = 0; i < rec->n; i++) {
            if (s->mask[i] != 1) {
                have = 0;
                continue;
            }
            double d = recording_value(rec, i, c) - e->pred[(size_t)i * nc + c];
            if (have)
                num += d * prev;
            den += d * d;
            prev = d;
            have = 1;
        }
        worst = fmax(worst, den > 0 ? num / den : 0);
    }
    return worst;
}

static int is_free_decay(const Model *m)
{
    if (m->test.kind == TEST_TRACK)
        return 0;
    for (int i = 0; i < m->n_inputs; i++)
        if (m->inputs[i].signal.kind != SIGNAL_CONSTANT)
            return 0;
    return 1;
}

static void state_free(State *st)
{
    cal_eval_free(&st->eval);
    sim_rest_free(&st->rest);
    cJSON_Delete(st->tree);
    free(st->screen_mask);
    memset(st, 0, sizeof *st);
}

/* applies the overrides of a candidate and of parameter values to a tree */
static int tree_apply(cJSON *tree, const CalSetup *s, const Candidate *c, const CalParam *params,
                      int n, BsError *err)
{
    for (int i = 0; c && i < c->n_edits; i++)
        if (scene_apply_override(tree, c->edits[i], s->source, err))
            return BS_ERR_INPUT;
    char texts[CAL_MAX_PATHS][512];
    for (int k = 0; k < n; k++) {
        if (params[k].kind == CAL_SCENE_SCALE)
            continue; /* the release force: left at the scene's in the tree */
        int w = cal_param_overrides(&params[k], params[k].value, texts, CAL_MAX_PATHS);
        for (int j = 0; j < w; j++)
            if (scene_apply_override(tree, texts[j], s->source, err))
                return BS_ERR_INPUT;
    }
    return BS_OK;
}

static int candidate_order(const void *a, const void *b)
{
    const DiagCandidate *x = *(const DiagCandidate *const *)a, *y = *(const DiagCandidate *const *)b;
    double kx = x->screen_gain * (x->signature == SIG_CONSISTENT ? 2 : x->signature == SIG_CONTRADICTS ? 0.5 : 1);
    double ky = y->screen_gain * (y->signature == SIG_CONSISTENT ? 2 : y->signature == SIG_CONTRADICTS ? 0.5 : 1);
    return kx < ky ? 1 : kx > ky ? -1 : 0;
}

int diagnose_run(CalSetup *s, const DiagnoseOptions *opt_in, DiagnoseResult *res, BsError *err)
{
    DiagnoseOptions opt = opt_in ? *opt_in : diagnose_options_default();
    memset(res, 0, sizeof *res);
    double t_start = wall_now();
    State st;
    memset(&st, 0, sizeof st);
    int rc = BS_OK;
    const Model *model = &s->model;
    res->cand = calloc(DIAG_MAX_CANDIDATES, sizeof *res->cand);
    DiagDecay dd;
    memset(&dd, 0, sizeof dd);
    ElementStats *stats = NULL;
    if (!res->cand)
        return bs_error(err, BS_ERR_RUN, "out of memory");

    /* 1. align: the release amplitude (release tests), the shift and offsets */
    if (model->test.kind == TEST_RELEASE && opt.release_amplitude) {
        CalParam *q = &st.params[0];
        memset(q, 0, sizeof *q);
        snprintf(q->name, sizeof q->name, "release amplitude (test.force multiplier)");
        q->kind = CAL_SCENE_SCALE;
        q->n_paths = 1;
        snprintf(q->path[0], sizeof q->path[0], "test.force");
        q->n_base = 3;
        memcpy(q->base, model->test.release_force, sizeof q->base);
        q->lo = 0.5;
        q->hi = 2;
        q->log = 1;
        q->start = 1;
        st.cand_of[0] = -1;
        st.n_params = 1;
    }
    /* the user's --fit values: fitted in the alignment and with every candidate; a
       candidate's fit adds itself and up to DIAG_MAX_COMP competitors */
    if (st.n_params + opt.n_fit + 1 + DIAG_MAX_COMP > CAL_MAX_PARAMS) {
        rc = bs_error(err, BS_ERR_INPUT, "--fit: %d values%s leave no room for a candidate and its "
                      "competitors in one fit of at most %d values (at most %d --fit values)", opt.n_fit,
                      st.n_params ? " with the release amplitude" : "", CAL_MAX_PARAMS,
                      CAL_MAX_PARAMS - 1 - DIAG_MAX_COMP - st.n_params);
        goto done;
    }
    for (int k = 0; k < opt.n_fit; k++) {
        st.params[st.n_params] = opt.fit[k];
        st.cand_of[st.n_params++] = -2;
    }
    Fixed f;
    fixed_make(s, &st, NULL, &f);
    CalProblem p = problem_with(s, &st, &f, &opt);
    p.jobs = opt.jobs; /* the alignment runs alone: its Jacobians' columns side by side */
    /* the window and the recording's dominant frequency */
    int w0, w1;
    calibrate_setup_window(s, &w0, &w1);
    if (w0 < 0) {
        rc = bs_error(err, BS_ERR_INPUT, "%s: no samples in the window", s->rec.path);
        goto done;
    }
    double t0 = s->rec.t[w0], span = s->rec.t[w1] - t0;
    int primary = 0;
    double f_rec = 0;
    if (s->rec.uniform && w1 - w0 >= 16)
        for (int c = 0; c < s->rec.n_channels && !(f_rec > 0); c++) {
            f_rec = dominant_frequency(s->rec.y + (size_t)w0 * s->rec.n_channels + c, w1 - w0 + 1,
                                       s->rec.n_channels, s->rec.sample_rate, 3.0 / span);
            primary = c;
        }
    /* the release amplitude shows in the first swings: fit them first; then the
       whole window, unless the phase drifts so far over it that a least-squares
       amplitude shrinks towards nothing (then the first swings' values stay) */
    CalResult base;
    memset(&base, 0, sizeof base);
    int early = st.n_params > 0 && f_rec > 0 && 2.0 / f_rec < 0.5 * span;
    double drift = 0, f_sim = 0;
    if (early) {
        CalProblem pe = p;
        unsigned char *m = mask_until(s, t0 + fmax(2.0 / f_rec, 0.15 * span));
        if (!m) {
            rc = bs_error(err, BS_ERR_RUN, "out of memory");
            goto done;
        }
        pe.mask = m;
        pe.skip_covariance = 1;
        pe.max_evals = 8;
        rc = calibrate_fit(&pe, st.params, st.n_params, &base, err);
        free(m);
        res->sims += base.n_evals;
        res->sims_align += base.n_evals;
        st.rest = base.rest; /* the equilibrium at the first swings' values */
        base.rest.x = NULL;
        cal_result_free(&base);
        p.warm = st.rest.x ? &st.rest : NULL;
        if (rc)
            goto done;
        for (int k = 0; k < st.n_params; k++)
            st.params[k].start = st.params[k].value;
    }
    /* the drift with these values: the dominant frequencies of recording and simulation */
    double values0[CAL_MAX_PARAMS];
    for (int k = 0; k < st.n_params; k++)
        values0[k] = st.params[k].start;
    CalEval e0;
    memset(&e0, 0, sizeof e0);
    rc = calibrate_eval(&p, st.params, st.n_params, values0, 1, NULL, &e0, err);
    res->sims++;
    res->sims_align++;
    if (!rc && e0.status != BS_OK)
        rc = bs_error(err, BS_ERR_RUN, "the simulation of the scene as it is failed (diverged)");
    if (!rc) /* a column in mm against a simulation in m cannot be diagnosed */
        rc = recording_unit_check(&s->rec, s->mask, e0.pred, err);
    if (rc) {
        cal_eval_free(&e0);
        goto done;
    }
    if (f_rec > 0 && is_free_decay(model)) /* a driven response does not drift: its phase follows the input */
        f_sim = dominant_frequency(e0.pred + (size_t)w0 * s->rec.n_channels + primary, w1 - w0 + 1,
                                   s->rec.n_channels, s->rec.sample_rate, 3.0 / span);
    /* the same mode in both (within 20 %), else no drift to speak of */
    drift = f_sim > 0 && fabs(f_sim / f_rec - 1) < 0.2 ? fabs(f_rec - f_sim) * span : 0; /* periods */
    res->drift_cycles = drift;
    if (drift > DRIFT_LIMIT && early) {
        res->baseline = e0;  /* the first swings' alignment, compared over the whole window */
        base.bic = cal_bic(e0.ssr_fit, e0.n_fit, st.n_params + s->rec.n_channels + (p.max_shift > 0));
    } else {
        cal_eval_free(&e0);
        rc = calibrate_fit(&p, st.params, st.n_params, &base, err);
        res->sims += base.n_evals;
        res->sims_align += base.n_evals;
        if (rc)
            goto done;
        if (base.rest.x) { /* the baseline's equilibrium */
            sim_rest_free(&st.rest);
            st.rest = base.rest;
            base.rest.x = NULL;
        }
        res->baseline = base.after; /* kept with its prediction */
        base.after.pred = NULL;
        cal_result_free(&base);
    }
    st.eval = res->baseline;
    st.eval.pred = malloc(sizeof(double) * (size_t)s->rec.n * s->rec.n_channels);
    if (!st.eval.pred) {
        rc = bs_error(err, BS_ERR_RUN, "out of memory");
        goto done;
    }
    memcpy(st.eval.pred, res->baseline.pred, sizeof(double) * (size_t)s->rec.n * s->rec.n_channels);
    st.bic = base.bic;
    res->baseline_bic = base.bic;
    diag_bounds_text(s, st.params, st.n_params, res->baseline.shift, res->baseline_bounds,
                     sizeof res->baseline_bounds);
    res->release_scale = st.n_params && st.cand_of[0] == -1 ? st.params[0].value : 1;
    /* the phase drift over the window: fits in stages when it passes DRIFT_LIMIT */
    st.n_stages = 1;
    if (drift > DRIFT_LIMIT && span * DRIFT_LIMIT / drift > 2.0 / f_rec) {
        double t = t0 + span * DRIFT_LIMIT / drift;
        while (t < t0 + span && st.n_stages < 7) {
            st.stage_end[st.n_stages - 1] = t;
            st.n_stages++;
            t = t0 + 2 * (t - t0);
        }
        st.stage_end[st.n_stages - 1] = INFINITY;
        st.screen_mask = mask_until(s, st.stage_end[0]);
        add_line(res, "in phase: the main frequency differs by %.3g Hz (%.4g Hz recorded, %.4g Hz "
                 "simulated): %.2f periods of drift over the window, so %scandidates are screened on the "
                 "first %.3g s and fitted over %d growing windows", f_sim - f_rec, f_rec, f_sim, drift,
                 early ? "the release amplitude is taken from the first swings, and " : "",
                 st.stage_end[0] - t0, st.n_stages);
    }
    st.tree = cJSON_Parse(s->scene_text);
    if (!st.tree) {
        rc = bs_error(err, BS_ERR_INPUT, "%s: the scene text is not JSON", s->source);
        goto done;
    }

    res->wall_align_s = wall_now() - t_start;
    /* 2. locate */
    signature_of(s, &st.eval, is_free_decay(model), &res->signature, &dd);
    locate(s, &st.eval, &res->signature, &dd, res);

    /* 3, 4: candidates, round by round */
    int n_elems = model->n_force_elements;
    stats = calloc((size_t)n_elems + DIAG_MAX_FOUND * 2 + 1, sizeof *stats);
    if (!stats) {
        rc = bs_error(err, BS_ERR_RUN, "out of memory");
        goto done;
    }
    if ((rc = element_stats(s, &st, stats, n_elems, &res->sims, err)))
        goto done;
    for (int round = 1; round <= opt.max_rounds && res->n_found < DIAG_MAX_FOUND; round++) {
        if (st.n_params + 1 + DIAG_MAX_COMP > CAL_MAX_PARAMS) {
            add_line(res, "round %d not made: the state holds %d fitted values (release amplitude, --fit "
                     "values, the effects found and their levels), and a candidate's fit with its "
                     "competitors would pass the %d values a fit takes", round, st.n_params,
                     CAL_MAX_PARAMS);
            break;
        }
        /* the scene of this round */
        char *text = cJSON_PrintUnformatted(st.tree);
        Model cur;
        rc = text ? scene_load_string(text, s->source, s->problem.base_dir, s->fixed, s->n_fixed, &cur, err)
                  : bs_error(err, BS_ERR_RUN, "out of memory");
        cJSON_free(text);
        if (rc)
            goto done;
        CandidateContext ctx = {st.tree, &cur, stats, &s->rec};
        int first = res->n_cand;
        /* enumerate into a scratch array, then keep those not yet accepted at their site */
        Candidate *scratch = calloc(DIAG_MAX_CANDIDATES, sizeof *scratch);
        int n = scratch ? candidates_enumerate(&ctx, opt.only, opt.n_only, scratch, DIAG_MAX_CANDIDATES, err) : -1;
        if (n < 0) {
            model_free(&cur);
            free(scratch);
            rc = scratch ? BS_ERR_INPUT : bs_error(err, BS_ERR_RUN, "out of memory");
            goto done;
        }
        for (int i = 0; i < n; i++) {
            int taken = 0;
            for (int k = 0; k < res->n_found; k++) {
                const Candidate *a = &res->cand[res->found[k]].cand;
                taken |= a->kind == scratch[i].kind && !strcmp(a->where, scratch[i].where);
            }
            /* a level already in the state (accepted, or refitted with an effect) */
            if (scratch[i].level && state_index(&st, &scratch[i].param) >= 0)
                taken = 1;
            if (taken || res->n_cand >= DIAG_MAX_CANDIDATES) {
                candidate_free(&scratch[i]);
                continue;
            }
            DiagCandidate *dc = &res->cand[res->n_cand++];
            memset(dc, 0, sizeof *dc);
            dc->cand = scratch[i];
            dc->round = round;
            dc->signature = CANDIDATE_KINDS[dc->cand.kind].test(&res->signature);
            dc->n_comp = candidate_competitors(&ctx, &dc->cand, dc->comp, DIAG_MAX_COMP);
            /* half the damper's work moved into the new term: a friction force F
               dissipates 4 F A a cycle against the damper's pi c w A^2, a quadratic c2
               (8/3) c2 w^2 A^3; with A w ~ sqrt 2 v_rms and c v_rms ~ T_rms */
            const char *kn = CANDIDATE_KINDS[dc->cand.kind].name;
            if (dc->n_comp > 0 && dc->cand.site < cur.n_force_elements) {
                const ElementStats *es = &stats[dc->cand.site];
                double scale = cur.force_elements[dc->cand.site].scale;
                if (!strcmp(kn, "coulomb"))
                    dc->split_per_level = 0.5 * (M_PI * sqrt(2) / 4) * es->t_rms / scale;
                else if (!strcmp(kn, "quadratic_damping") && es->v_rms > 0)
                    dc->split_per_level = 0.5 * (3 * M_PI / (8 * sqrt(2))) * es->t_rms /
                                          (es->v_rms * es->v_rms) / scale;
            }
            for (int j = 0; j < dc->n_comp; j++) {
                int k = state_index(&st, &dc->comp[j]);
                if (k >= 0)
                    dc->comp[j] = st.params[k]; /* in the state: already fitted with the others */
            }
        }
        model_free(&cur);
        free(scratch);
        int n_new = res->n_cand - first;
        /* screen: the shared columns, then the levels' columns (phase 1), then the
           others with their competitors' columns (phase 2), in child processes */
        ScreenBase base;
        int sims_screen0 = res->sims_screen;
        double wall_screen0 = wall_now();
        if ((rc = screen_base_make(s, &st, &opt, &base, &res->sims_screen, err)))
            goto done;
        double **level_col = calloc((size_t)n_new + 1, sizeof *level_col);
        int *task = calloc((size_t)n_new + 1, sizeof *task);
        void **outs = calloc((size_t)n_new + 1, sizeof *outs);
        size_t *lens = calloc((size_t)n_new + 1, sizeof *lens);
        if (!outs || !lens || !level_col || !task) {
            free(outs);
            free(lens);
            free(level_col);
            free(task);
            screen_base_free(&base);
            rc = bs_error(err, BS_ERR_RUN, "out of memory");
            goto done;
        }
        ScreenCtx sc = {s, &st, res->cand + first, &opt, &base, n_new, level_col, task};
        int n_task = 0;
        for (int i = 0; i < n_new; i++)
            if (res->cand[first + i].cand.level)
                task[n_task++] = i;
        rc = parallel_run(n_task, opt.jobs, level_task, &sc, outs, lens, err);
        for (int j = 0; j < n_task; j++) {
            int i = task[j];
            if (outs[j] && lens[j] == sizeof(double) * (size_t)base.m + sizeof(int)) {
                int sims = 0;
                level_col[i] = outs[j];
                memcpy(&sims, level_col[i] + base.m, sizeof sims);
                res->sims_screen += sims;
                screen_with(&base, level_col[i], NULL, 0, NULL, NULL, &res->cand[first + i], &opt);
            } else {
                free(outs[j]);
            }
            outs[j] = NULL;
        }
        int n_task2 = 0;
        for (int i = 0; !rc && i < n_new; i++)
            if (!res->cand[first + i].cand.level)
                task[n_task2++] = i;
        if (!rc)
            rc = parallel_run(n_task2, opt.jobs, screen_task, &sc, outs, lens, err);
        for (int j = 0; j < n_task2; j++) {
            DiagCandidate *dc = &res->cand[first + task[j]];
            if (!rc && outs[j] && lens[j] == sizeof(ScreenOut)) {
                const ScreenOut *o = outs[j];
                dc->screened = o->screened;
                dc->screen_gain = o->gain;
                dc->screen_value = o->value;
                dc->plausible = o->plausible;
                dc->screen_value_out = o->out_of_bounds;
                for (int k = 0; k < DIAG_MAX_COMP; k++)
                    dc->screen_comp[k] = o->comp_value[k];
                res->sims_screen += o->sims;
            }
            free(outs[j]);
        }
        for (int i = 0; i < n_new; i++)
            free(level_col[i]);
        free(level_col);
        free(task);
        free(outs);
        free(lens);
        screen_base_free(&base);
        res->sims += res->sims_screen - sims_screen0;
        res->wall_screen_s += wall_now() - wall_screen0;
        if (rc)
            goto done;
        /* fit the most promising plausible ones, and with each the level of its site
           (the nested model it must beat; the ranking then does not depend on how the
           scene was calibrated before), in child processes */
        DiagCandidate *order[DIAG_MAX_CANDIDATES];
        int no = 0;
        for (int i = first; i < res->n_cand; i++)
            if (res->cand[i].plausible)
                order[no++] = &res->cand[i];
        qsort(order, (size_t)no, sizeof order[0], candidate_order);
        int n_fit = no < opt.max_fits ? no : opt.max_fits;
        for (int j = 0, n0 = n_fit; j < n0; j++) {
            const DiagCandidate *a = order[j];
            for (int c = 0; c < a->n_comp; c++)
                for (int i = first; i < res->n_cand; i++) {
                    DiagCandidate *lv = &res->cand[i];
                    int listed = 0;
                    for (int k = 0; k < n_fit; k++)
                        listed |= order[k] == lv;
                    if (!listed && lv->cand.level && !strcmp(lv->cand.param.path[0], a->comp[c].path[0]) &&
                        n_fit < DIAG_MAX_CANDIDATES) {
                        if (!isfinite(lv->screen_value))
                            lv->screen_value = lv->cand.absent;
                        order[n_fit++] = lv;
                    }
                }
        }
        /* every start that needs no other fit runs at once, in child processes: the
           levels, each other candidate alone and jointly from the screen's step. Then
           the starts that need a level fit (each other candidate's joint fit starts from
           the level fit at its site, the nested model's optimum, where the joint fit's
           valley is near, when the screen's step gives none), then the split starts */
        size_t npred = (size_t)s->rec.n * s->rec.n_channels;
        double wall_fit0 = wall_now();
        int max_jobs = 3 * n_fit + 1, n_job = 0;
        FitJob *job = calloc((size_t)max_jobs, sizeof *job);
        outs = calloc((size_t)max_jobs, sizeof *outs);
        lens = calloc((size_t)max_jobs, sizeof *lens);
        int *alone = calloc((size_t)n_fit + 1, sizeof *alone), *joint = calloc((size_t)n_fit + 1, sizeof *joint);
        int *split = calloc((size_t)n_fit + 1, sizeof *split);
        if (!job || !outs || !lens || !alone || !joint || !split) {
            free(job);
            free(outs);
            free(lens);
            free(alone);
            free(joint);
            free(split);
            rc = bs_error(err, BS_ERR_RUN, "out of memory");
            goto done;
        }
        for (int j = 0; j < n_fit; j++) {
            joint[j] = split[j] = -1;
            alone[j] = n_job;
            job[n_job++] = job_of(order[j], j, START_ALONE);
            DiagCandidate dj;
            if (!order[j]->cand.level && order[j]->n_comp > 0 && joint_from_screen(&st, order[j], &dj)) {
                joint[j] = n_job;
                job[n_job++] = job_of(&dj, j, START_JOINT);
            }
        }
        int phase_first = 0;
        for (int phase = 0; phase < 3 && !rc; phase++) {
            if (phase == 1) {
                /* the level fits' values: the start of the joint fits at their sites */
                for (int j = 0; j < n_fit; j++) {
                    DiagCandidate *dc = order[j];
                    if (dc->cand.level || dc->n_comp < 1)
                        continue;
                    for (int i = 0; i < n_fit; i++) {
                        const FitOut *o = job_out(outs, lens, alone[i], npred);
                        if (!order[i]->cand.level || !o || o->rc ||
                            strcmp(order[i]->cand.param.path[0], dc->comp[0].path[0]))
                            continue;
                        dc->have_start = 1;
                        for (int k = 0; k < st.n_params; k++)
                            dc->start_state[k] = o->params[k].value;
                        dc->comp_start[0] = o->value;
                        for (int k = 1; k < DIAG_MAX_COMP; k++)
                            dc->comp_start[k] = k < dc->n_comp ? dc->comp[k].start : 0;
                    }
                    if (joint[j] < 0) {
                        joint[j] = n_job;
                        job[n_job++] = job_of(dc, j, START_JOINT);
                    }
                }
            }
            /* the split starts of the candidates whose joint fit is done and the better */
            for (int j = 0; phase > 0 && j < n_fit; j++) {
                const FitOut *a = job_out(outs, lens, alone[j], npred);
                const FitOut *b = joint[j] >= 0 && joint[j] < phase_first ? job_out(outs, lens, joint[j], npred) : NULL;
                if (split[j] < 0 && a && a->rc == BS_OK && b && b->rc == BS_OK && b->bic < a->bic &&
                    has_split(order[j])) {
                    split[j] = n_job;
                    job[n_job++] = job_of(order[j], j, START_SPLIT);
                }
            }
            /* the largest fits first: the two processes end together */
            int n_now = n_job - phase_first;
            int *by_size = calloc((size_t)n_now + 1, sizeof *by_size);
            FitJob *sorted = calloc((size_t)n_now + 1, sizeof *sorted);
            void **souts = calloc((size_t)n_now + 1, sizeof *souts);
            size_t *slens = calloc((size_t)n_now + 1, sizeof *slens);
            if (!by_size || !sorted || !souts || !slens) {
                rc = bs_error(err, BS_ERR_RUN, "out of memory");
            } else {
                for (int i = 0; i < n_now; i++)
                    by_size[i] = phase_first + i;
                for (int i = 1; i < n_now; i++) /* insertion sort, stable */
                    for (int k = i; k > 0 && fit_size(&st, &job[by_size[k]].d) > fit_size(&st, &job[by_size[k - 1]].d); k--) {
                        int t = by_size[k];
                        by_size[k] = by_size[k - 1];
                        by_size[k - 1] = t;
                    }
                for (int i = 0; i < n_now; i++)
                    sorted[i] = job[by_size[i]];
                /* fewer fits than processes: the rest run their Jacobians' columns */
                FitCtx fc = {s, &st, sorted, &opt, n_now > 0 && n_now < opt.jobs ? opt.jobs / n_now : 1};
                rc = parallel_run(n_now, opt.jobs, fit_task, &fc, souts, slens, err);
                for (int i = 0; i < n_now; i++) {
                    outs[by_size[i]] = souts[i];
                    lens[by_size[i]] = slens[i];
                }
            }
            free(by_size);
            free(sorted);
            free(souts);
            free(slens);
            phase_first = n_job;
        }
        res->wall_fit_s += wall_now() - wall_fit0;
        /* each candidate's kept start, with the simulations of all its starts */
        const FitOut **kept = calloc((size_t)n_fit + 1, sizeof *kept);
        if (!kept && !rc)
            rc = bs_error(err, BS_ERR_RUN, "out of memory");
        for (int j = 0; !rc && j < n_fit; j++) {
            FitOut *a = (FitOut *)job_out(outs, lens, alone[j], npred);
            const FitOut *b = joint[j] >= 0 ? job_out(outs, lens, joint[j], npred) : NULL;
            const FitOut *c2 = split[j] >= 0 ? job_out(outs, lens, split[j], npred) : NULL;
            kept[j] = a;
            if (!a)
                continue; /* the child failed */
            int sims = a->sims + (b ? b->sims : 0) + (c2 ? c2->sims : 0);
            order[j]->start_sims[0] = a->sims;
            order[j]->start_sims[1] = b ? b->sims : 0;
            order[j]->start_sims[2] = c2 ? c2->sims : 0;
            if (a->rc == BS_OK && b && b->rc == BS_OK && b->bic < a->bic) {
                kept[j] = b;
                if (c2 && c2->rc == BS_OK && c2->bic < b->bic)
                    kept[j] = c2;
            }
            ((FitOut *)kept[j])->sims = sims;
        }
        int best = -1, best_np = 0;
        CalParam best_params[CAL_MAX_PARAMS];
        CalEval best_eval;
        memset(&best_eval, 0, sizeof best_eval);
        double best_bic = st.bic;
        for (int j = 0; rc == BS_OK && j < n_fit; j++) {
            DiagCandidate *dc = order[j];
            const FitOut *o = kept[j];
            if (!o)
                continue; /* the child failed */
            res->sims += o->sims;
            res->sims_fit += o->sims;
            if (o->rc == BS_ERR_RUN) {
                snprintf(dc->verdict, sizeof dc->verdict, "its simulation diverged at the start");
                continue;
            }
            if (o->rc) {
                rc = bs_error(err, o->rc, "%s", o->message);
                break;
            }
            dc->fitted = 1;
            dc->base_ssr_fit = st.eval.ssr_fit;
            dc->base_ssr_hold = st.eval.ssr_hold;
            dc->value = o->value;
            dc->sigma = o->sigma;
            dc->ssr_fit = o->after.ssr_fit;
            dc->ssr_hold = o->after.ssr_hold;
            dc->bic = o->bic;
            dc->dbic = o->bic - st.bic;
            memcpy(dc->rms_err, o->after.rms_err, sizeof dc->rms_err);
            /* the competitors' refitted values */
            for (int c = 0; c < dc->n_comp; c++)
                for (int k = 0; k < o->np - 1; k++)
                    if (!strcmp(o->params[k].path[0], dc->comp[c].path[0])) {
                        dc->comp[c].value = o->params[k].value;
                        dc->comp[c].sigma = o->params[k].sigma;
                        dc->comp_refitted[c] = 1;
                    }
            const CalParam *q = &o->params[o->np - 1];
            dc->on_bound = diag_on_bound(q, dc->value);
            /* the values fitted with it (the state's, its competitors) and the time shift */
            char others[sizeof dc->verdict - 64];
            int others_on_bound = diag_bounds_text(s, o->params, o->np - 1, o->after.shift, others,
                                                   sizeof others);
            int hold_ok = o->after.n_hold == 0 ||
                          o->after.ssr_hold < (1 - opt.holdout_gain) * st.eval.ssr_hold;
            int clear = isfinite(dc->sigma) && fabs(dc->value - dc->cand.absent) >= 3 * dc->sigma;
            if (!(dc->dbic < -opt.bic_margin))
                snprintf(dc->verdict, sizeof dc->verdict, "not accepted: the BIC falls by %.1f, not by more "
                         "than %g", -dc->dbic, opt.bic_margin);
            else if (dc->on_bound)
                snprintf(dc->verdict, sizeof dc->verdict, "not accepted: the value ends on its %s bound (%.4g)",
                         dc->on_bound < 0 ? "lower" : "upper", dc->on_bound < 0 ? q->lo : q->hi);
            else if (others_on_bound)
                snprintf(dc->verdict, sizeof dc->verdict, "not accepted: in its fit %s", others);
            else if (!clear)
                snprintf(dc->verdict, sizeof dc->verdict, "not accepted: %.3g from its absent value %.3g is "
                         "less than 3 sigma (%.3g)", fabs(dc->value - dc->cand.absent), dc->cand.absent,
                         3 * dc->sigma);
            else if (!hold_ok)
                snprintf(dc->verdict, sizeof dc->verdict, "not accepted: the held-out part does not agree "
                         "(its sum of squares falls by less than %g %%)", 100 * opt.holdout_gain);
            else
                snprintf(dc->verdict, sizeof dc->verdict, "acceptable");
            if (!strcmp(dc->verdict, "acceptable") && o->bic < best_bic) {
                best = (int)(dc - res->cand);
                best_bic = o->bic;
                best_np = o->np;
                memcpy(best_params, o->params, sizeof best_params);
                cal_eval_free(&best_eval);
                best_eval = o->after;
                best_eval.pred = malloc(npred * sizeof(double));
                if (best_eval.pred)
                    memcpy(best_eval.pred, o + 1, npred * sizeof(double));
            }
        }
        for (int j = 0; j < n_job; j++)
            free(outs[j]);
        free(outs);
        free(lens);
        free(job);
        free(alone);
        free(joint);
        free(split);
        free(kept);
        if (rc) {
            cal_eval_free(&best_eval);
            goto done;
        }
        for (int j = 0; j < n_fit; j++)
            if (order[j]->fitted && !strcmp(order[j]->verdict, "acceptable") && order[j] != &res->cand[best])
                snprintf(order[j]->verdict, sizeof order[j]->verdict, "acceptable, but another has the "
                         "lower BIC");
        if (best < 0) {
            cal_eval_free(&best_eval);
            break;
        }
        /* accept it: the state becomes the scene with it (and its refitted levels) */
        DiagCandidate *acc = &res->cand[best];
        acc->accepted = 1;
        snprintf(acc->verdict, sizeof acc->verdict, "FOUND");
        res->found[res->n_found++] = best;
        int np_old = st.n_params, np = best_np;
        memcpy(st.params, best_params, sizeof best_params[0] * (size_t)np);
        for (int k = 0; k < np; k++)
            st.params[k].start = st.params[k].value;
        for (int k = np_old; k < np - 1; k++)
            st.cand_of[k] = -3;
        st.cand_of[np - 1] = best;
        st.n_params = np;
        for (int i = 0; i < acc->cand.n_edits; i++)
            st.edits[st.n_edits++] = acc->cand.edits[i];
        cal_eval_free(&st.eval);
        st.eval = best_eval;
        st.bic = best_bic;
        if ((rc = tree_apply(st.tree, s, &acc->cand, st.params, st.n_params, err)))
            goto done;
        /* a white residual (sensor noise) leaves nothing for another round */
        double r1 = residual_lag1(s, &st.eval);
        if (r1 < WHITE_LAG1) {
            add_line(res, "after %s %s the residual is white (lag-1 autocorrelation %.2f): nothing more "
                     "to look for", CANDIDATE_KINDS[acc->cand.kind].name, acc->cand.where, r1);
            break;
        }
    }

    /* the result */
    res->final = st.eval;
    st.eval.pred = NULL;
    res->final_bic = st.bic;
    res->final_release_scale = st.n_params && st.cand_of[0] == -1 ? st.params[0].value : 1;
    diag_bounds_text(s, st.params, st.n_params, res->final.shift, res->final_bounds, sizeof res->final_bounds);
    for (int k = 0; k < st.n_params; k++) {
        int c = st.cand_of[k];
        for (int j = 0; c >= 0 && j < res->n_found; j++)
            if (res->found[j] == c) {
                res->found_value[j] = st.params[k].value;
                res->found_sigma[j] = st.params[k].sigma;
            }
    }
    res->overrides = calloc((size_t)st.n_edits + CAL_MAX_PARAMS * CAL_MAX_PATHS + 1, sizeof *res->overrides);
    if (!res->overrides) {
        rc = bs_error(err, BS_ERR_RUN, "out of memory");
        goto done;
    }
    for (int i = 0; i < st.n_edits; i++)
        res->overrides[res->n_overrides++] = strdup(st.edits[i]);
    for (int k = 0; k < st.n_params; k++) {
        char texts[CAL_MAX_PATHS][512];
        int w = cal_param_overrides(&st.params[k], st.params[k].value, texts, CAL_MAX_PATHS);
        for (int j = 0; j < w; j++)
            res->overrides[res->n_overrides++] = strdup(texts[j]);
    }
done:
    if (rc == BS_OK)
        diagnose_verdict(s, res);
    if (rc == BS_OK && opt.out_dir && !opt.quiet_plots)
        rc = diagnose_figures(s, res, &dd, opt.out_dir, err);
    decay_curves_free(&dd.rec);
    decay_curves_free(&dd.sim);
    free(stats);
    state_free(&st);
    res->wall_s = wall_now() - t_start;
    return rc;
}

void diagnose_result_free(DiagnoseResult *r)
{
    cal_eval_free(&r->baseline);
    cal_eval_free(&r->final);
    for (int i = 0; i < r->n_cand; i++)
        candidate_free(&r->cand[i].cand);
    free(r->cand);
    for (int i = 0; i < r->n_overrides; i++)
        free(r->overrides[i]);
    free(r->overrides);
    for (int i = 0; i < r->n_lines; i++)
        free(r->lines[i]);
    memset(r, 0, sizeof *r);
}
