/* diagnose_report.c — a diagnosis as text and JSON: the ranked table of
 * candidates, the RMS comparison of the paper's Table 1, the findings. */
#include <cjson/cJSON.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "identify/diagnose.h"

typedef struct Buf {
    char *s;
    size_t n, cap;
} Buf;

static void put(Buf *b, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void put(Buf *b, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    int w = vsnprintf(NULL, 0, fmt, ap);
    va_end(ap);
    if (w < 0)
        return;
    if (b->n + (size_t)w + 1 > b->cap) {
        size_t cap = (b->cap + (size_t)w + 1) * 2;
        char *ns = realloc(b->s, cap);
        if (!ns)
            return;
        b->s = ns;
        b->cap = cap;
    }
    va_start(ap, fmt);
    vsnprintf(b->s + b->n, b->cap - b->n, fmt, ap);
    va_end(ap);
    b->n += (size_t)w;
}

/* the overall error as % of the recordings' SD: sqrt(SSR / n) */
static double overall(double ssr, int n) { return n > 0 ? 100 * sqrt(ssr / n) : NAN; }

/* RMS about the mean over the used samples of channel c: the recording (pred
 * NULL) or a prediction */
static double rms_about_mean(const CalSetup *s, const double *pred, int c)
{
    double sum = 0, sum2 = 0, K = NAN;
    int n = 0, nc = s->rec.n_channels;
    for (int i = 0; i < s->rec.n; i++) {
        if (!s->mask[i])
            continue;
        double v = pred ? pred[(size_t)i * nc + c] : recording_value(&s->rec, i, c);
        if (isnan(K))
            K = v;
        sum += v - K;
        sum2 += (v - K) * (v - K);
        n++;
    }
    return n ? sqrt(fmax(0, sum2 / n - (sum / n) * (sum / n))) : NAN;
}

/* the candidates in report order: round by round; in a round the fitted ones by
 * BIC, then the rest by screen */
static int report_order(const DiagnoseResult *r, int *idx)
{
    int n = 0;
    for (int i = 0; i < r->n_cand; i++)
        idx[n++] = i;
    for (int a = 1; a < n; a++)
        for (int b = a; b > 0; b--) {
            const DiagCandidate *x = &r->cand[idx[b - 1]], *y = &r->cand[idx[b]];
            int swap;
            if (x->round != y->round)
                swap = y->round < x->round;
            else if (x->fitted != y->fitted)
                swap = y->fitted;
            else if (x->fitted)
                swap = y->bic < x->bic;
            else
                swap = y->screen_gain > x->screen_gain;
            if (!swap)
                break;
            int t = idx[b];
            idx[b] = idx[b - 1];
            idx[b - 1] = t;
        }
    return n;
}

static const char *sig_name(int s)
{
    return s == SIG_CONSISTENT ? "consistent" : s == SIG_CONTRADICTS ? "contradicts" : "-";
}

/* the held-out change of a fitted candidate against its round's baseline, % (NAN: none) */
static double held_out_change(const DiagnoseResult *r, const DiagCandidate *d)
{
    return r->baseline.n_hold > 0 && d->base_ssr_hold > 0 ? 100 * (d->ssr_hold / d->base_ssr_hold - 1) : NAN;
}

/* the index in found[] of an accepted candidate, -1 */
static int found_index(const DiagnoseResult *r, const DiagCandidate *d)
{
    for (int j = 0; j < r->n_found; j++)
        if (&r->cand[r->found[j]] == d)
            return j;
    return -1;
}

/* a later round refitted the accepted candidate's value */
static int refitted_later(const DiagnoseResult *r, const DiagCandidate *d)
{
    int j = found_index(r, d);
    return j >= 0 && j + 1 < r->n_found && r->found_value[j] != d->value;
}

static int held_out_percent(const CalSetup *s, int *n_used_out)
{
    int n_hold = 0, n_used = 0;
    for (int i = 0; i < s->rec.n; i++) {
        n_used += s->mask[i] != 0;
        n_hold += s->mask[i] == 2;
    }
    *n_used_out = n_used;
    return n_used ? 100 * n_hold / n_used : 0;
}

char *diagnose_report_text(const CalSetup *s, const DiagnoseResult *r)
{
    Buf b = {0};
    const Recording *rec = &s->rec;
    int n_used = 0, hold_pct = held_out_percent(s, &n_used);
    put(&b, "diagnose %s against %s: %d samples at %.6g Hz used, %d %% held out; channels:", s->source,
        rec->path, n_used, rec->sample_rate, hold_pct);
    for (int c = 0; c < rec->n_channels; c++)
        put(&b, " %s", rec->name[c]);
    put(&b, "\n");
    if (s->release_cut)
        put(&b, "release: the recording starts before it; cut at t = %.4g s of the file (line %d), t = 0 there, "
            "the %d samples before left out. Why: %s\n", s->release.t, s->release.line, s->release.index,
            s->release.why);
    else if (s->release.why[0])
        put(&b, "release: %s\n", s->release.why);
    if (rec->sampling[0])
        put(&b, "sampling: %s\n", rec->sampling);
    put(&b, "\n1. alignment (the scene as it is): time shift %.4g s", r->baseline.shift);
    if (r->release_scale != 1)
        put(&b, ", release amplitude x%.4f", r->release_scale);
    put(&b, ", offsets");
    for (int c = 0; c < rec->n_channels; c++)
        put(&b, " %s %.4g", rec->name[c], r->baseline.offset[c]);
    put(&b, "\n   error: %.2f %% of the recording's SD overall; BIC %.6g\n", overall(r->baseline.ssr_fit,
        r->baseline.n_fit), r->baseline_bic);
    if (r->baseline_bounds[0])
        put(&b, "   ON A BOUND (not an estimate): %s\n", r->baseline_bounds);
    if (r->final_bounds[0])
        put(&b, "   ON A BOUND after the effects found: %s\n", r->final_bounds);
    put(&b, "\n2. where the simulation and the recording differ:\n");
    for (int i = 0; i < r->n_lines; i++)
        put(&b, "   - %s\n", r->lines[i]);
    put(&b, "\n3-4. candidates, round by round (screen: the share of the residual one linearised step removes; "
        "error: RMS as %% of the recordings' SD, from the round's start; dBIC against the round's start, "
        "< -10 to accept; held out: change of the held-out sum of squares against the round's start)\n");
    put(&b, "%-4s %-5s %-18s %-44s %-30s %-17s %10s %9s %7s %-12s %s\n", "rank", "round", "candidate",
        "where", "fitted value +- 1 sigma", "error before->after", "dBIC", "held out", "screen",
        "signature", "");
    int idx[DIAG_MAX_CANDIDATES];
    int n = report_order(r, idx), rank = 0, round = 0;
    for (int k = 0; k < n; k++) {
        const DiagCandidate *d = &r->cand[idx[k]];
        const Candidate *c = &d->cand;
        if (d->round != round) {
            round = d->round;
            rank = 0;
            if (round == 1)
                put(&b, "  round 1, on the scene as it is:\n");
            else
                put(&b, "  round %d, on top of what round %d found (its values refitted with each):\n", round,
                    round - 1);
        }
        char value[64] = "", err_s[48] = "", dbic[24] = "", hold[24] = "";
        if (d->fitted) {
            snprintf(value, sizeof value, "%.4g +- %.2g %s", d->value, d->sigma, c->unit);
            snprintf(err_s, sizeof err_s, "%.2f -> %.2f %%", overall(d->base_ssr_fit, r->baseline.n_fit),
                     overall(d->ssr_fit, r->baseline.n_fit));
            snprintf(dbic, sizeof dbic, "%.1f", d->dbic);
            double h = held_out_change(r, d);
            if (isfinite(h))
                snprintf(hold, sizeof hold, "%+.1f %%", h);
        } else {
            snprintf(value, sizeof value, "(not fitted: %s)", d->plausible ? "ranked lower" :
                     !d->screened ? "not screened" : d->screen_value_out ? "step out of bounds" :
                     "screen too small");
        }
        char rk[16];
        if (d->fitted)
            snprintf(rk, sizeof rk, "%d", ++rank);
        else
            snprintf(rk, sizeof rk, "-");
        put(&b, "%-4s %-5d %-18s %-44.44s %-30s %-17s %10s %9s %6.1f%% %-12s %s\n", rk, d->round,
            CANDIDATE_KINDS[c->kind].name, c->where, value, err_s, dbic, hold, 100 * d->screen_gain,
            sig_name(d->signature), d->accepted ? "FOUND" : "");
        if (d->fitted) {
            put(&b, "%-10s %s", "", d->verdict);
            for (int j = 0; j < d->n_comp; j++)
                if (d->comp_refitted[j])
                    put(&b, "; %s refitted with it: %.4g +- %.2g", d->comp[j].name, d->comp[j].value,
                        d->comp[j].sigma);
                else
                    put(&b, "; %s kept as it was (the fit with it refitted had the higher BIC)",
                        d->comp[j].name);
            if (refitted_later(r, d)) {
                int j = found_index(r, d);
                put(&b, "; refitted with the later rounds' findings: %.4g +- %.2g %s", r->found_value[j],
                    r->found_sigma[j], c->unit);
            }
            put(&b, "\n");
        }
    }
    double before = overall(r->baseline.ssr_fit, r->baseline.n_fit);
    double after = overall(r->final.ssr_fit, r->final.n_fit);
    const DiagVerdict *v = &r->verdict;
    put(&b, "\n5. ");
    if (r->n_found > 0) {
        put(&b, "found %d effect%s:\n", r->n_found, r->n_found == 1 ? "" : "s");
        for (int j = 0; j < r->n_found; j++) {
            const DiagCandidate *d = &r->cand[r->found[j]];
            put(&b, "   - %s %s: %s = %.5g +- %.2g %s\n     (%s; %s)\n", CANDIDATE_KINDS[d->cand.kind].name,
                d->cand.where, d->cand.param.name, r->found_value[j], r->found_sigma[j], d->cand.unit,
                CANDIDATE_KINDS[d->cand.kind].physics, d->cand.adds);
        }
        put(&b, "   error %.2f %% -> %.2f %% of the recording's SD (%.1f x lower); BIC %.6g -> %.6g\n", before,
            after, before / after, r->baseline_bic, r->final_bic);
    }
    if (v->computed) {
        const char *ch = rec->name[v->channel];
        if (v->explained) {
            put(&b, "%sthe residual is at the noise level: %.2f x the noise estimated from the recording "
                "(at most %g; %s: RMS %.4g, noise SD %.4g from the sample-to-sample differences)%s\n",
                r->n_found ? "   " : "nothing is missing: ", v->ratio_max, DIAG_NOISE_RATIO, ch,
                r->final.rms_err[v->channel], v->noise[v->channel],
                r->n_found ? "" : "; no candidate beats the scene as it is by the criterion (BIC by more "
                "than the margin, and the held-out samples)");
        } else {
            put(&b, "%snot explained by the library: the residual is %.1f x the noise estimated from the "
                "recording (%s: RMS %.4g, noise SD %.4g from the sample-to-sample differences; at the noise "
                "it would be at most %g x).\n", r->n_found ? "   " : "", v->ratio_max, ch,
                r->final.rms_err[v->channel], v->noise[v->channel], DIAG_NOISE_RATIO);
            if (v->hint[0])
                put(&b, "   What is left points to: %s.\n", v->hint);
            if (v->best_rejected >= 0) {
                const DiagCandidate *d = &r->cand[v->best_rejected];
                put(&b, "   The best candidate not accepted: %s %s, %s = %.4g +- %.2g %s (error %.2f -> %.2f %%, "
                    "dBIC %.1f): %s.\n", CANDIDATE_KINDS[d->cand.kind].name, d->cand.where, d->cand.param.name,
                    d->value, d->sigma, d->cand.unit, overall(d->base_ssr_fit, r->baseline.n_fit),
                    overall(d->ssr_fit, r->baseline.n_fit), d->dbic, d->verdict);
            }
        }
    } else if (r->n_found == 0) {
        put(&b, "no candidate beats the scene as it is by the criterion (the residual against the noise "
            "could not be estimated)\n");
    }
    put(&b, "\nRMS comparison (cf. Kappaun et al. 2021, Table 1; RMS about the mean over the window)\n");
    put(&b, "%-24s %14s %14s %9s %14s %9s %14s %14s\n", "channel", "recording", "sim before", "diff", "sim after",
        "diff", "error before", "error after");
    for (int c = 0; c < rec->n_channels; c++) {
        double rr = rms_about_mean(s, NULL, c), sb = rms_about_mean(s, r->baseline.pred, c),
               sa = rms_about_mean(s, r->final.pred, c);
        put(&b, "%-24s %14.5g %14.5g %8.1f%% %14.5g %8.1f%% %14.4g %14.4g\n", rec->name[c], rr, sb,
            100 * (sb / rr - 1), sa, 100 * (sa / rr - 1), r->baseline.rms_err[c], r->final.rms_err[c]);
    }
    put(&b, "\n%d simulations (alignment %d, screens %d, candidate fits %d, element scales %d) in %.1f s "
        "(alignment %.1f s, screens %.1f s, candidate fits %.1f s)\n",
        r->sims, r->sims_align, r->sims_screen, r->sims_fit,
        r->sims - r->sims_align - r->sims_screen - r->sims_fit, r->wall_s, r->wall_align_s,
        r->wall_screen_s, r->wall_fit_s);
    return b.s;
}

static void num(cJSON *o, const char *k, double v)
{
    if (isfinite(v))
        cJSON_AddNumberToObject(o, k, v);
    else
        cJSON_AddNullToObject(o, k);
}

cJSON *diagnose_report_json(const CalSetup *s, const DiagnoseResult *r)
{
    const Recording *rec = &s->rec;
    cJSON *root = cJSON_CreateObject();
    cJSON_AddStringToObject(root, "scene", s->source);
    cJSON_AddStringToObject(root, "recording", rec->path);
    int n_used = 0, hold_pct = held_out_percent(s, &n_used);
    cJSON_AddNumberToObject(root, "samples_used", n_used);
    num(root, "sample_rate_hz", rec->sample_rate);
    cJSON_AddNumberToObject(root, "held_out_percent", hold_pct);
    cJSON *chs = cJSON_AddArrayToObject(root, "channels");
    for (int c = 0; c < rec->n_channels; c++)
        cJSON_AddItemToArray(chs, cJSON_CreateString(rec->name[c]));
    cJSON *rl = cJSON_AddObjectToObject(root, "release");
    cJSON_AddBoolToObject(rl, "cut", s->release_cut);
    if (s->release_cut) {
        num(rl, "t_s", s->release.t);
        cJSON_AddNumberToObject(rl, "line", s->release.line);
        cJSON_AddNumberToObject(rl, "samples_left_out", s->release.index);
        cJSON_AddStringToObject(rl, "channel", rec->name[s->release.channel]);
    }
    cJSON_AddStringToObject(rl, "why", s->release.why);
    cJSON *sm = cJSON_AddObjectToObject(root, "sampling");
    num(sm, "median_interval_s", rec->dt_median);
    cJSON_AddBoolToObject(sm, "uniform", rec->uniform);
    cJSON_AddNumberToObject(sm, "gaps", rec->n_gaps);
    num(sm, "longest_gap_s", rec->gap_largest);
    cJSON_AddStringToObject(sm, "note", rec->sampling);
    cJSON *al = cJSON_AddObjectToObject(root, "alignment");
    num(al, "time_shift_s", r->baseline.shift);
    num(al, "release_amplitude_multiplier", r->release_scale);
    cJSON_AddStringToObject(al, "on_bound", r->baseline_bounds);
    cJSON_AddStringToObject(al, "on_bound_after", r->final_bounds);
    cJSON *off = cJSON_AddObjectToObject(al, "offsets");
    for (int c = 0; c < rec->n_channels; c++)
        num(off, rec->name[c], r->baseline.offset[c]);
    cJSON *sig = cJSON_AddObjectToObject(root, "signature");
    cJSON_AddBoolToObject(sig, "free_decay", r->signature.decay);
    num(sig, "damping_excess", r->signature.damping_excess);
    num(sig, "damping_slope", r->signature.damping_slope);
    num(sig, "frequency_excess", r->signature.freq_excess);
    num(sig, "frequency_slope", r->signature.freq_slope);
    num(sig, "error_exponent", r->signature.error_exponent);
    cJSON *lines = cJSON_AddArrayToObject(root, "findings");
    for (int i = 0; i < r->n_lines; i++)
        cJSON_AddItemToArray(lines, cJSON_CreateString(r->lines[i]));
    num(root, "baseline_error_percent", overall(r->baseline.ssr_fit, r->baseline.n_fit));
    num(root, "baseline_bic", r->baseline_bic);
    num(root, "final_error_percent", overall(r->final.ssr_fit, r->final.n_fit));
    num(root, "final_bic", r->final_bic);
    num(root, "error_reduction_factor", overall(r->baseline.ssr_fit, r->baseline.n_fit) /
                                        overall(r->final.ssr_fit, r->final.n_fit));
    int idx[DIAG_MAX_CANDIDATES];
    int n = report_order(r, idx), rank = 0, round = 0;
    cJSON *arr = cJSON_AddArrayToObject(root, "candidates");
    for (int k = 0; k < n; k++) {
        const DiagCandidate *d = &r->cand[idx[k]];
        if (d->round != round) {
            round = d->round;
            rank = 0;
        }
        cJSON *o = cJSON_CreateObject();
        if (d->fitted)
            cJSON_AddNumberToObject(o, "rank", ++rank);
        cJSON_AddStringToObject(o, "candidate", CANDIDATE_KINDS[d->cand.kind].name);
        cJSON_AddStringToObject(o, "where", d->cand.where);
        cJSON_AddStringToObject(o, "adds", d->cand.adds);
        cJSON_AddStringToObject(o, "parameter", d->cand.param.name);
        cJSON_AddStringToObject(o, "unit", d->cand.unit);
        cJSON_AddNumberToObject(o, "round", d->round);
        num(o, "screen", d->screen_gain);
        num(o, "screen_percent", 100 * d->screen_gain);
        num(o, "screen_value", d->screen_value);
        cJSON_AddStringToObject(o, "signature", sig_name(d->signature));
        cJSON_AddBoolToObject(o, "fitted", d->fitted);
        if (d->fitted) {
            num(o, "value", d->value);
            num(o, "sigma", d->sigma);
            num(o, "error_before_percent", overall(d->base_ssr_fit, r->baseline.n_fit));
            num(o, "error_percent", overall(d->ssr_fit, r->baseline.n_fit));
            num(o, "bic", d->bic);
            num(o, "dbic", d->dbic);
            num(o, "ssr_held_out", d->ssr_hold);
            num(o, "held_out_change_percent", held_out_change(r, d));
            cJSON *ss = cJSON_AddObjectToObject(o, "simulations_by_start");
            cJSON_AddNumberToObject(ss, "alone", d->start_sims[0]);
            cJSON_AddNumberToObject(ss, "joint", d->start_sims[1]);
            cJSON_AddNumberToObject(ss, "split", d->start_sims[2]);
        }
        cJSON_AddBoolToObject(o, "found", d->accepted);
        if (refitted_later(r, d)) {
            int j = found_index(r, d);
            num(o, "final_value", r->found_value[j]);
            num(o, "final_sigma", r->found_sigma[j]);
        }
        if (d->fitted) {
            cJSON_AddStringToObject(o, "verdict", d->verdict);
            cJSON_AddNumberToObject(o, "on_bound", d->on_bound);
            cJSON *cp = cJSON_AddArrayToObject(o, "refitted_with_it");
            for (int j = 0; j < d->n_comp; j++) {
                if (!d->comp_refitted[j])
                    continue;
                cJSON *c = cJSON_CreateObject();
                cJSON_AddStringToObject(c, "parameter", d->comp[j].name);
                num(c, "value", d->comp[j].value);
                num(c, "sigma", d->comp[j].sigma);
                cJSON_AddItemToArray(cp, c);
            }
        }
        cJSON_AddItemToArray(arr, o);
    }
    cJSON *found = cJSON_AddArrayToObject(root, "found");
    for (int j = 0; j < r->n_found; j++) {
        const DiagCandidate *d = &r->cand[r->found[j]];
        cJSON *o = cJSON_CreateObject();
        cJSON_AddStringToObject(o, "candidate", CANDIDATE_KINDS[d->cand.kind].name);
        cJSON_AddStringToObject(o, "where", d->cand.where);
        cJSON_AddStringToObject(o, "parameter", d->cand.param.name);
        num(o, "value", r->found_value[j]);
        num(o, "sigma", r->found_sigma[j]);
        cJSON_AddStringToObject(o, "unit", d->cand.unit);
        cJSON_AddStringToObject(o, "physics", CANDIDATE_KINDS[d->cand.kind].physics);
        cJSON_AddItemToArray(found, o);
    }
    const DiagVerdict *v = &r->verdict;
    cJSON *vj = cJSON_AddObjectToObject(root, "verdict");
    cJSON_AddBoolToObject(vj, "computed", v->computed);
    if (v->computed) {
        cJSON_AddBoolToObject(vj, "explained", v->explained);
        cJSON_AddStringToObject(vj, "summary", v->explained ? (r->n_found ? "found; the residual is at the noise"
                                                              : "nothing is missing")
                                                           : "not explained by the library");
        num(vj, "residual_to_noise", v->ratio_max);
        num(vj, "noise_ratio_limit", DIAG_NOISE_RATIO);
        cJSON_AddStringToObject(vj, "channel", rec->name[v->channel]);
        num(vj, "residual_rms", r->final.rms_err[v->channel]);
        num(vj, "noise_sd", v->noise[v->channel]);
        cJSON *pc = cJSON_AddArrayToObject(vj, "per_channel");
        for (int c = 0; c < rec->n_channels; c++) {
            cJSON *o = cJSON_CreateObject();
            cJSON_AddStringToObject(o, "channel", rec->name[c]);
            num(o, "noise_sd", v->noise[c]);
            num(o, "residual_to_noise", v->ratio[c]);
            cJSON_AddItemToArray(pc, o);
        }
        num(vj, "main_frequency_hz", v->f_main);
        cJSON *bands = cJSON_AddObjectToObject(vj, "residual_power_share");
        static const char *const key[DIAG_BANDS] = {"slow", "main", "harmonic_2", "harmonic_3", "elsewhere"};
        for (int k = 0; k < DIAG_BANDS; k++)
            num(bands, key[k], v->band_share[k]);
        cJSON *bp = cJSON_AddObjectToObject(vj, "residual_power_percent");
        for (int k = 0; k < DIAG_BANDS; k++)
            num(bp, key[k], 100 * v->band_share[k]);
        cJSON_AddStringToObject(vj, "points_to", v->hint);
        if (v->best_rejected >= 0) {
            const DiagCandidate *d = &r->cand[v->best_rejected];
            cJSON *o = cJSON_AddObjectToObject(vj, "best_not_accepted");
            cJSON_AddStringToObject(o, "candidate", CANDIDATE_KINDS[d->cand.kind].name);
            cJSON_AddStringToObject(o, "where", d->cand.where);
            cJSON_AddStringToObject(o, "parameter", d->cand.param.name);
            num(o, "value", d->value);
            num(o, "sigma", d->sigma);
            num(o, "dbic", d->dbic);
            cJSON_AddStringToObject(o, "verdict", d->verdict);
        }
    }
    cJSON *t1 = cJSON_AddArrayToObject(root, "rms_comparison");
    for (int c = 0; c < rec->n_channels; c++) {
        cJSON *o = cJSON_CreateObject();
        cJSON_AddStringToObject(o, "channel", rec->name[c]);
        double rr = rms_about_mean(s, NULL, c), sb = rms_about_mean(s, r->baseline.pred, c),
               sa = rms_about_mean(s, r->final.pred, c);
        num(o, "recording_rms", rr);
        num(o, "simulation_rms_before", sb);
        num(o, "difference_before_percent", 100 * (sb / rr - 1));
        num(o, "simulation_rms_after", sa);
        num(o, "difference_after_percent", 100 * (sa / rr - 1));
        num(o, "rms_error_before", r->baseline.rms_err[c]);
        num(o, "rms_error_after", r->final.rms_err[c]);
        cJSON_AddItemToArray(t1, o);
    }
    cJSON_AddNumberToObject(root, "simulations", r->sims);
    cJSON *sims = cJSON_AddObjectToObject(root, "simulations_by_stage");
    cJSON_AddNumberToObject(sims, "alignment", r->sims_align);
    cJSON_AddNumberToObject(sims, "screens", r->sims_screen);
    cJSON_AddNumberToObject(sims, "candidate_fits", r->sims_fit);
    cJSON_AddNumberToObject(sims, "element_scales", r->sims - r->sims_align - r->sims_screen - r->sims_fit);
    num(root, "wall_time_s", r->wall_s);
    cJSON *walls = cJSON_AddObjectToObject(root, "wall_time_by_stage_s");
    num(walls, "alignment", r->wall_align_s);
    num(walls, "screens", r->wall_screen_s);
    num(walls, "candidate_fits", r->wall_fit_s);
    return root;
}
