/* run.c — a test run from equilibrium to its end, and its log and summary. */
#include "engine/run.h"

#include <cjson/cJSON.h>
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "base/fileio.h"
#include "engine/sim.h"

RunOptions run_options_default(void)
{
    RunOptions o;
    memset(&o, 0, sizeof o);
    return o;
}

static double wall_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

ChannelStats channel_stats(const double *x, int n, int stride)
{
    ChannelStats s = {0, 0, 0, 0, 0};
    if (n <= 0)
        return s;
    double sum = 0, sum2 = 0;
    s.min = s.max = x[0];
    for (int i = 0; i < n; i++) {
        double v = x[(size_t)i * stride];
        sum += v;
        sum2 += v * v;
        s.min = fmin(s.min, v);
        s.max = fmax(s.max, v);
    }
    s.mean = sum / n;
    double var = 0;
    for (int i = 0; i < n; i++) {
        double d = x[(size_t)i * stride] - s.mean;
        var += d * d;
    }
    s.sd = sqrt(var / n);
    s.rms = sqrt(sum2 / n);
    return s;
}

/* writes text to DIR/name through DIR/name.tmp */
static int write_in(const char *dir, const char *name, const char *text, BsError *err)
{
    char path[1024];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    return bs_write_text(path, text, err);
}

/* DIR/events.csv: one row per ground strike */
static char *events_csv(const Model *model, const RunResult *r)
{
    size_t cap = 256 + (size_t)r->n_strikes * 256, len = 0;
    char *text = malloc(cap);
    if (!text)
        return NULL;
    len += (size_t)snprintf(text, cap, "event,t_s,t_end_s,beam,wing,part,along_m,depth_m,speed_m_s,x_m,y_m\n");
    for (int i = 0; i < r->n_strikes && len < cap; i++) {
        const GroundStrike *g = &r->strikes[i];
        len += (size_t)snprintf(text + len, cap - len, "ground_strike,%.6f,%.6f,%s,%s,%s,%.6g,%.6g,%.6g,%.6g,%.6g\n",
                                g->t, g->t_end, model->beams[g->beam].name, g->wing == 0 ? "left" : "right",
                                g->nozzle ? "nozzle" : "boom", g->along, g->depth, g->speed, g->x, g->y);
    }
    return text;
}

static int write_log(const char *dir, const RunResult *r, const char *partial, BsError *err)
{
    char path[1024], tmp[1100];
    snprintf(path, sizeof path, "%s/log.csv", dir);
    bs_temp_name(path, tmp, sizeof tmp);
    FILE *f = fopen(tmp, "w");
    if (!f)
        return bs_error(err, BS_ERR_RUN, "%s: cannot write: %s", tmp, strerror(errno));
    /* every column with its unit, "name [unit]", as pandas and spreadsheets
       read it (csv_read strips it off again) */
    fprintf(f, "t [s]");
    for (int c = 0; c < r->n_channels; c++) {
        if (r->units[c][0])
            fprintf(f, ",%s [%s]", r->names[c], r->units[c]);
        else
            fprintf(f, ",%s", r->names[c]);
    }
    fprintf(f, "\n");
    int w = 1 + r->n_channels;
    for (int i = 0; i < r->n_samples; i++) {
        const double *row = r->samples + (size_t)i * w;
        fprintf(f, "%.6f", row[0]);
        for (int c = 1; c < w; c++)
            fprintf(f, ",%.9g", row[c]);
        fprintf(f, "\n");
    }
    if (partial)
        fprintf(f, "# partial: %s\n", partial);
    int bad = ferror(f);
    if (fclose(f) || bad || rename(tmp, path)) {
        int e = errno;
        remove(tmp); /* a full disk leaves no half log behind */
        return bs_error(err, BS_ERR_RUN, "%s: cannot write: %s", path, strerror(e));
    }
    return BS_OK;
}

static const char *status_name(RunStatus s)
{
    return s == RUN_COMPLETE ? "complete" : s == RUN_DIVERGED ? "diverged" : "interrupted";
}

static char *summary_json(const Model *model, const RunResult *r, const char *message)
{
    cJSON *root = cJSON_CreateObject();
    cJSON_AddStringToObject(root, "scene", model->name);
    cJSON_AddStringToObject(root, "source", model->source);
    cJSON_AddStringToObject(root, "status", status_name(r->status));
    if (message)
        cJSON_AddStringToObject(root, "message", message);
    cJSON_AddNumberToObject(root, "step_s", model->step);
    cJSON *beams = cJSON_AddArrayToObject(root, "beams");
    for (int b = 0; b < model->n_beams; b++) {
        const BeamDef *bd = &model->beams[b];
        cJSON *o = cJSON_CreateObject();
        cJSON_AddStringToObject(o, "name", bd->name);
        cJSON_AddStringToObject(o, "model", bd->model == BEAM_RIGID ? "rigid" : bd->model == BEAM_SEGMENTS ? "segments" : "fem");
        cJSON_AddNumberToObject(o, "segments_per_wing", bd->model == BEAM_RIGID ? 1 : bd->segments);
        cJSON_AddNumberToObject(o, "elements_per_wing", bd->elements);
        cJSON_AddStringToObject(o, "solver", bd->solver == BEAM_SOLVER_ODE ? "ode" : "fast");
        cJSON_AddItemToArray(beams, o);
    }
    cJSON_AddNumberToObject(root, "simulated_time_s", r->sim_time);
    cJSON_AddNumberToObject(root, "wall_time_s", r->wall_time);
    cJSON_AddNumberToObject(root, "realtime_factor", r->realtime_factor);
    cJSON_AddNumberToObject(root, "steps", (double)r->steps);
    cJSON_AddNumberToObject(root, "output_rate_hz", model->output_rate);
    cJSON_AddBoolToObject(root, "equilibrium_found", !r->equilibrium_failed);
    cJSON_AddNumberToObject(root, "ground_strikes", r->n_strikes);
    cJSON *ev = cJSON_AddArrayToObject(root, "events");
    for (int i = 0; i < r->n_strikes && i < 1000; i++) {
        const GroundStrike *g = &r->strikes[i];
        cJSON *o = cJSON_CreateObject();
        cJSON_AddStringToObject(o, "event", "ground_strike");
        cJSON_AddNumberToObject(o, "t_s", g->t);
        cJSON_AddNumberToObject(o, "t_end_s", g->t_end);
        cJSON_AddStringToObject(o, "beam", model->beams[g->beam].name);
        cJSON_AddStringToObject(o, "wing", g->wing == 0 ? "left" : "right");
        cJSON_AddStringToObject(o, "part", g->nozzle ? "nozzle" : "boom");
        cJSON_AddNumberToObject(o, "along_m", g->along);
        cJSON_AddNumberToObject(o, "depth_m", g->depth);
        cJSON_AddNumberToObject(o, "speed_m_s", g->speed);
        cJSON_AddItemToArray(ev, o);
    }
    cJSON *ch = cJSON_AddObjectToObject(root, "channels");
    for (int c = 0; c < r->n_channels; c++) {
        cJSON *o = cJSON_AddObjectToObject(ch, r->names[c]);
        cJSON_AddStringToObject(o, "unit", r->units[c]);
        const ChannelStats *s = &r->stats[c];
        cJSON_AddNumberToObject(o, "min", s->min);
        cJSON_AddNumberToObject(o, "max", s->max);
        cJSON_AddNumberToObject(o, "mean", s->mean);
        cJSON_AddNumberToObject(o, "sd", s->sd);
        cJSON_AddNumberToObject(o, "rms", s->rms);
    }
    char *text = cJSON_Print(root);
    cJSON_Delete(root);
    return text;
}

/* The rows of the equilibrium search (time into the search, then the channels
 * as the sensors read them, not yet referenced to the equilibrium). */
typedef struct SettleLog {
    RunResult *r;
    double *rows;
    long n, cap;
} SettleLog;

static void settle_sample(void *ctx, const Sim *sim)
{
    SettleLog *s = ctx;
    int w = 1 + sim_n_channels(sim);
    if (s->n >= s->cap) {
        long cap = s->cap ? 2 * s->cap : 1024;
        double *rows = realloc(s->rows, (size_t)cap * w * sizeof *rows);
        if (!rows)
            return; /* the record stops; the search goes on */
        s->rows = rows;
        s->cap = cap;
    }
    double *row = s->rows + (size_t)s->n * w;
    row[0] = sim_settle_time(sim);
    sim_read_channels(sim, row + 1);
    s->n++;
}

/* log.csv of a search that diverged: its rows and the partial line; the
 * message err holds is kept (rc BS_ERR_RUN), or a write error replaces it */
static int write_settle_log(const char *dir, const Model *model, const SettleLog *s,
                            BsError *err)
{
    RunResult *r = s->r;
    int nc = model->n_sensors;
    for (int c = 0; c < nc; c++) {
        snprintf(r->names[c], sizeof r->names[c], "%s", model->sensors[c].name);
        snprintf(r->units[c], sizeof r->units[c], "%s", model_sensor_unit(model, c));
    }
    RunResult view = *r;
    view.samples = s->rows;
    view.n_samples = (int)s->n;
    char partial[sizeof err->message + 160];
    snprintf(partial, sizeof partial, "%s; the rows are the static equilibrium search (t from "
             "its start, channels not yet referenced to an equilibrium)", err->message);
    BsError werr = {0, ""};
    if (write_log(dir, &view, partial, &werr)) {
        *err = werr;
        return BS_ERR_RUN;
    }
    return BS_OK;
}

static int record(RunResult *r, const Sim *sim, int capacity, const RunOptions *opt)
{
    if (opt->on_sample)
        opt->on_sample(opt->sample_ctx, sim);
    if (r->n_samples >= capacity)
        return 0;
    double *row = r->samples + (size_t)r->n_samples * (1 + r->n_channels);
    row[0] = sim_time(sim);
    sim_read_channels(sim, row + 1);
    r->n_samples++;
    return 1;
}

int run_model(const Model *model, const RunOptions *opt, RunResult *r, BsError *err)
{
    memset(r, 0, sizeof *r);
    double t0 = wall_now();
    double duration = model_duration(model);
    if (!(duration > 0))
        return bs_error(err, BS_ERR_INPUT, "%s: test: the test has no duration; expected test.duration > 0 "
                        "or test.distance and test.speed", model->source);
    if (opt->out_dir && bs_make_dirs(opt->out_dir, err))
        return BS_ERR_RUN;
    if (opt->out_dir)
        bs_remove_stale_temps(opt->out_dir);
    int nc = r->n_channels = model->n_sensors;
    long every = lround(1.0 / (model->output_rate * model->step));
    if (every < 1)
        every = 1;
    /* counted in 64 bits; the scene reader keeps the log within 2 GB */
    int64_t total_steps = llround(duration / model->step);
    int64_t rows = total_steps / every + 2;
    if (rows > INT_MAX / (1 + nc))
        return bs_error(err, BS_ERR_INPUT, "%s: test: %lld log rows of %d channels; expected at "
                        "most %d rows (a lower output_rate or a shorter test)", model->source,
                        (long long)rows, nc, INT_MAX / (1 + nc));
    int capacity = (int)rows;
    r->names = calloc((size_t)nc + 1, sizeof *r->names);
    r->units = calloc((size_t)nc + 1, sizeof *r->units);
    r->stats = calloc((size_t)nc + 1, sizeof *r->stats);
    r->samples = calloc((size_t)capacity * (1 + nc), sizeof *r->samples);
    if (!r->names || !r->units || !r->stats || !r->samples) {
        run_result_free(r);
        return bs_error(err, BS_ERR_RUN, "out of memory for %lld log rows", (long long)rows);
    }
    /* the equilibrium search is recorded too, for a search that diverges */
    SettleLog settle = {r, NULL, 0, 0};
    Sim *sim = NULL;
    int rc = sim_create_from(model, opt->start_rest, settle_sample, &settle, &sim, err);
    if (!rc && opt->rest_out && (rc = sim_rest_save(sim, opt->rest_out, err)) != BS_OK) {
        sim_destroy(sim);
        sim = NULL;
    }
    if (rc) {
        int written = 0;
        if (rc == BS_ERR_RUN && opt->out_dir && settle.rows && model->n_sensors > 0)
            written = write_settle_log(opt->out_dir, model, &settle, err) == BS_OK;
        free(settle.rows);
        run_result_free(r);
        r->status = RUN_DIVERGED;
        r->log_written = written;
        return rc;
    }
    free(settle.rows);
    sim_watch_ground(sim, !opt->skip_ground_watch);
    for (int c = 0; c < nc; c++) {
        snprintf(r->names[c], sizeof r->names[c], "%s", sim_channel_name(sim, c));
        snprintf(r->units[c], sizeof r->units[c], "%s", sim_channel_unit(sim, c));
    }
    r->equilibrium_failed = sim_equilibrium_failed(sim);
    r->search_time = sim_settle_time(sim);
    r->from_rest = sim_started_from_rest(sim);
    record(r, sim, capacity, opt);
    char message[2048] = "";
    BsError step_err = {0, ""};
    r->status = RUN_COMPLETE;
    for (int64_t k = 1; k <= total_steps; k++) {
        if (sim_step(sim, &step_err)) {
            r->status = RUN_DIVERGED;
            snprintf(message, sizeof message, "%s", step_err.message);
            break;
        }
        if (k % every == 0)
            record(r, sim, capacity, opt);
        if (opt->cancel && *opt->cancel) {
            r->status = RUN_INTERRUPTED;
            snprintf(message, sizeof message, "interrupted at t = %.4f s", sim_time(sim));
            break;
        }
        if (opt->progress && k % 1000 == 0)
            opt->progress(opt->progress_ctx, (double)k / total_steps, wall_now() - t0);
    }
    if (opt->progress)
        opt->progress(opt->progress_ctx, -1, wall_now() - t0);
    r->sim_time = sim_time(sim);
    if (sim_n_ground_strikes(sim) > 0) {
        r->strikes = malloc((size_t)sim_n_ground_strikes(sim) * sizeof *r->strikes);
        if (r->strikes) {
            r->n_strikes = sim_n_ground_strikes(sim);
            memcpy(r->strikes, sim_ground_strikes(sim), (size_t)r->n_strikes * sizeof *r->strikes);
        }
    }
    r->steps = (long)lround(r->sim_time / model->step);
    sim_destroy(sim);
    r->wall_time = wall_now() - t0;
    r->realtime_factor = r->sim_time / fmax(r->wall_time, 1e-9);
    for (int c = 0; c < nc; c++)
        r->stats[c] = channel_stats(r->samples + 1 + c, r->n_samples, 1 + nc);
    if (opt->out_dir) {
        const char *partial = r->status == RUN_COMPLETE ? NULL : message;
        char *summary = summary_json(model, r, partial);
        int wrc = write_log(opt->out_dir, r, partial, err);
        r->log_written = wrc == BS_OK;
        if (!wrc && summary)
            wrc = write_in(opt->out_dir, "summary.json", summary, err);
        char *events = events_csv(model, r);
        if (!wrc)
            wrc = events ? write_in(opt->out_dir, "events.csv", events, err)
                         : bs_error(err, BS_ERR_RUN, "out of memory for events.csv");
        free(events);
        if (!wrc && opt->scene_text)
            wrc = write_in(opt->out_dir, "scene.json", opt->scene_text, err);
        cJSON_free(summary);
        if (wrc)
            return wrc;
    }
    if (r->status != RUN_COMPLETE)
        return bs_error(err, BS_ERR_RUN, "%s", message);
    return BS_OK;
}

void run_result_free(RunResult *r)
{
    free(r->names);
    free(r->units);
    free(r->stats);
    free(r->samples);
    free(r->strikes);
    memset(r, 0, sizeof *r);
}
