/* candidates.c — the library of missing physics (candidates.h): one table
 * entry per kind of effect. */
#include "identify/candidates.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "scene/scene_edit.h"

/* ------------------------------------------------------------ helpers */

static int is_damping(ForceLaw law)
{
    return law == LAW_DAMPER || law == LAW_DAMPER_CURVE || law == LAW_QUADRATIC_DAMPER ||
           law == LAW_COULOMB;
}

/* a damper whose force follows the rate: the site of a friction or quadratic term */
static int is_viscous(ForceLaw law) { return law == LAW_DAMPER || law == LAW_DAMPER_CURVE; }

static int is_spring(ForceLaw law) { return law == LAW_SPRING || law == LAW_POLYNOMIAL; }

static int same_point(const double a[3], const double b[3])
{
    return fabs(a[0] - b[0]) < 1e-9 && fabs(a[1] - b[1]) < 1e-9 && fabs(a[2] - b[2]) < 1e-9;
}

static int mirrored(const double a[3], const double b[3])
{
    return fabs(a[0] - b[0]) < 1e-9 && fabs(a[1] + b[1]) < 1e-9 && fabs(a[2] - b[2]) < 1e-9 &&
           fabs(a[1]) > 1e-9;
}

static int same_law(const ForceElementDef *a, const ForceElementDef *b)
{
    if (a->law != b->law || a->scale != b->scale || a->stiffness != b->stiffness ||
        a->damping != b->damping || a->damping2 != b->damping2 ||
        a->friction_force != b->friction_force || a->n_coefficients != b->n_coefficients ||
        a->n_curve != b->n_curve)
        return 0;
    for (int k = 0; k < a->n_coefficients; k++)
        if (a->coefficients[k] != b->coefficients[k])
            return 0;
    for (int k = 0; k < a->n_curve; k++)
        if (a->curve[k][0] != b->curve[k][0] || a->curve[k][1] != b->curve[k][1])
            return 0;
    return 1;
}

int candidate_partner(const Model *m, int i)
{
    const ForceElementDef *a = &m->force_elements[i];
    if (a->joint >= 0 || a->law == LAW_BUSHING)
        return -1;
    for (int j = 0; j < m->n_force_elements; j++) {
        const ForceElementDef *b = &m->force_elements[j];
        if (j == i || b->joint >= 0 || b->body1 != a->body1 || b->body2 != a->body2 ||
            !same_law(a, b))
            continue;
        if (mirrored(a->point1, b->point1) && mirrored(a->point2, b->point2))
            return j;
    }
    return -1;
}

/* Is there already a live element of law `law` with the attachment of element i? */
static int has_law_at(const Model *m, int i, ForceLaw law)
{
    const ForceElementDef *a = &m->force_elements[i];
    for (int j = 0; j < m->n_force_elements; j++) {
        const ForceElementDef *b = &m->force_elements[j];
        if (j == i || b->law != law || !(b->scale > 0))
            continue;
        if (a->joint >= 0 ? b->joint == a->joint
                          : b->joint < 0 && b->body1 == a->body1 && b->body2 == a->body2 &&
                                same_point(a->point1, b->point1) && same_point(a->point2, b->point2))
            return 1;
    }
    return 0;
}

static const cJSON *element_json(const CandidateContext *ctx, int i)
{
    return cJSON_GetArrayItem(cJSON_GetObjectItemCaseSensitive(ctx->scene, "force_elements"), i);
}

/* A new element with element i's attachment: {"name", "type", joint | body1,
 * point1, body2, point2}. */
static cJSON *element_like(const CandidateContext *ctx, int i, const char *suffix, const char *type)
{
    const cJSON *src = element_json(ctx, i);
    cJSON *o = cJSON_CreateObject();
    char name[BS_NAME_MAX];
    snprintf(name, sizeof name, "%.40s_%s", ctx->model->force_elements[i].name, suffix);
    cJSON_AddStringToObject(o, "name", name);
    cJSON_AddStringToObject(o, "type", type);
    static const char *const keys[] = {"joint", "body1", "point1", "body2", "point2", NULL};
    for (int k = 0; keys[k]; k++) {
        const cJSON *v = cJSON_GetObjectItemCaseSensitive(src, keys[k]);
        if (v)
            cJSON_AddItemToObject(o, keys[k], cJSON_Duplicate(v, 1));
    }
    return o;
}

static void where_text(const CandidateContext *ctx, const char *prep, int i, int partner,
                       char *out, size_t cap)
{
    const Model *m = ctx->model;
    if (partner >= 0)
        snprintf(out, cap, "%s %s and %s", prep, m->force_elements[i].name,
                 m->force_elements[partner].name);
    else
        snprintf(out, cap, "%s %s", prep, m->force_elements[i].name);
}

/* Appends one new element per site element (i, and partner when >= 0) and sets
 * the parameter's paths to `key` of each. */
static int add_elements(const CandidateContext *ctx, int i, int partner, const char *suffix,
                        const char *type, const char *key, double value, const char *extra_key,
                        double extra, Candidate *out, BsError *err)
{
    cJSON *items = cJSON_CreateArray();
    int sites[2] = {i, partner};
    for (int s = 0; s < 2; s++) {
        if (sites[s] < 0)
            continue;
        cJSON *o = element_like(ctx, sites[s], suffix, type);
        cJSON_AddNumberToObject(o, key, value);
        if (extra_key)
            cJSON_AddNumberToObject(o, extra_key, extra);
        cJSON_AddItemToArray(items, o);
    }
    int index = 0;
    char *edit = NULL;
    int rc = scene_edit_append_tree(ctx->scene, "force_elements", items, &edit, &index, err);
    cJSON *shown_item = cJSON_Duplicate(cJSON_GetArrayItem(items, 0), 1);
    cJSON_DeleteItemFromObjectCaseSensitive(shown_item, key); /* the value is the fit's */
    char *shown = cJSON_PrintUnformatted(shown_item);
    cJSON_Delete(shown_item);
    snprintf(out->adds, sizeof out->adds, "a force element %s with %s = the fitted value%s",
             shown ? shown : "", key, partner >= 0 ? " (and its mirror)" : "");
    cJSON_free(shown);
    cJSON_Delete(items);
    if (rc)
        return -1;
    out->edits[out->n_edits++] = edit;
    out->param.kind = CAL_SCENE;
    out->param.n_paths = partner >= 0 ? 2 : 1;
    for (int k = 0; k < out->param.n_paths; k++)
        snprintf(out->param.path[k], sizeof out->param.path[k], "force_elements[%d].%s", index + k, key);
    return 1;
}

static void set_bounds(Candidate *c, double lo, double hi, int log_scaled, double absent, double probe,
                       const char *name, const char *unit)
{
    c->param.lo = lo;
    c->param.hi = hi;
    c->param.log = log_scaled;
    c->absent = absent;
    c->probe = probe;
    c->param.start = fmin(hi, fmax(lo, absent));
    snprintf(c->param.name, sizeof c->param.name, "%s", name);
    snprintf(c->unit, sizeof c->unit, "%s", unit);
}

static const char *force_unit(const Model *m, int i)
{
    const ForceElementDef *f = &m->force_elements[i];
    return f->joint >= 0 && m->joints[f->joint].type == JOINT_HINGE ? "N m" : "N";
}

/* ------------------------------------------------------------ the makers */

static int make_coulomb(const CandidateContext *ctx, int i, int partner, Candidate *out, BsError *err)
{
    const ForceElementDef *f = &ctx->model->force_elements[i];
    /* the range from the damper's force in the run: up to its peak (a friction that
       large would hold the motion), down to a thousandth of it */
    double F = fmax(3 * ctx->stats[i].t_rms, ctx->stats[i].t_max);
    if (!is_viscous(f->law) || !(f->scale > 0) || !(F > 0))
        return 0;
    where_text(ctx, "parallel to", i, partner, out->where, sizeof out->where);
    if (has_law_at(ctx->model, i, LAW_COULOMB)) {
        size_t u = strlen(out->where);
        snprintf(out->where + u, sizeof out->where - u, " (beside its friction)");
    }
    if (add_elements(ctx, i, partner, "friction", "coulomb", "friction_force", 0.03 * F, NULL, 0, out,
                     err) < 0)
        return -1;
    set_bounds(out, 1e-3 * F, F, 1, 0, 0.03 * F, "friction_force", force_unit(ctx->model, i));
    return 1;
}

static int make_quadratic(const CandidateContext *ctx, int i, int partner, Candidate *out, BsError *err)
{
    const ForceElementDef *f = &ctx->model->force_elements[i];
    double F = ctx->stats[i].t_rms, v = ctx->stats[i].v_rms;
    if (!is_viscous(f->law) || !(f->scale > 0) || !(F > 0) || !(v > 0) ||
        has_law_at(ctx->model, i, LAW_QUADRATIC_DAMPER))
        return 0;
    double c2 = F / (v * v);
    where_text(ctx, "parallel to", i, partner, out->where, sizeof out->where);
    if (add_elements(ctx, i, partner, "quadratic", "quadratic_damper", "damping2", 0.1 * c2, NULL, 0,
                     out, err) < 0)
        return -1;
    int hinge = f->joint >= 0 && ctx->model->joints[f->joint].type == JOINT_HINGE;
    set_bounds(out, 1e-3 * c2, 3 * c2, 1, 0, 0.1 * c2, "damping2", hinge ? "N m s^2/rad^2" : "N s^2/m^2");
    return 1;
}

/* a scale of the element (and its mirror) */
static int scale_param(const CandidateContext *ctx, int i, int partner, double lo_f, double hi_f,
                       double probe_f, Candidate *out)
{
    const ForceElementDef *f = &ctx->model->force_elements[i];
    where_text(ctx, "of", i, partner, out->where, sizeof out->where);
    out->param.kind = CAL_SCENE;
    out->param.n_paths = partner >= 0 ? 2 : 1;
    snprintf(out->param.path[0], sizeof out->param.path[0], "force_elements[%d].scale", i);
    if (partner >= 0)
        snprintf(out->param.path[1], sizeof out->param.path[1], "force_elements[%d].scale", partner);
    set_bounds(out, f->scale * lo_f, f->scale * hi_f, 1, f->scale, f->scale * probe_f, "scale", "-");
    snprintf(out->adds, sizeof out->adds, "scale of %s (now %g)", f->name, f->scale);
    return 1;
}

static int make_damping_level(const CandidateContext *ctx, int i, int partner, Candidate *out,
                              BsError *err)
{
    (void)err;
    const ForceElementDef *f = &ctx->model->force_elements[i];
    if (!is_damping(f->law) || !(f->scale > 0) || !(ctx->stats[i].t_rms > 0))
        return 0;
    /* a damper's or a friction's level: any positive value is physical; the range,
       a hundredth to a hundred times the scene's, is where the optimiser looks */
    return scale_param(ctx, i, partner, 0.01, 100, 1.1, out);
}

static int make_stiffness_level(const CandidateContext *ctx, int i, int partner, Candidate *out,
                                BsError *err)
{
    (void)err;
    const ForceElementDef *f = &ctx->model->force_elements[i];
    if (!is_spring(f->law) || !(f->scale > 0) || !(ctx->stats[i].x_max > 0))
        return 0;
    /* a spring's level: a quarter to four times the scene's (the frequency halves or
       doubles) */
    return scale_param(ctx, i, partner, 0.25, 4, 1.05, out);
}

static int make_cubic(const CandidateContext *ctx, int i, int partner, Candidate *out, BsError *err)
{
    const ForceElementDef *f = &ctx->model->force_elements[i];
    double x = ctx->stats[i].x_max;
    double k1 = f->law == LAW_SPRING ? f->stiffness : f->n_coefficients > 0 ? f->coefficients[0] : 0;
    if (!is_spring(f->law) || !(f->scale > 0) || !(x > 0) || !(k1 > 0))
        return 0;
    double c3 = f->law == LAW_POLYNOMIAL && f->n_coefficients >= 3 ? f->coefficients[2] : 0;
    double unit = k1 / (x * x); /* the cubic term equals the linear one at x_max */
    where_text(ctx, "in", i, partner, out->where, sizeof out->where);
    out->param.kind = CAL_SCENE;
    out->param.n_paths = 0;
    int sites[2] = {i, partner};
    for (int s = 0; s < 2; s++) {
        int e = sites[s];
        if (e < 0)
            continue;
        cJSON *o = cJSON_Duplicate(element_json(ctx, e), 1);
        if (!o)
            return bs_error(err, BS_ERR_INPUT, "force_elements[%d]: missing in the scene", e), -1;
        const ForceElementDef *fe = &ctx->model->force_elements[e];
        cJSON *coef = cJSON_CreateArray();
        int n = fe->law == LAW_POLYNOMIAL ? fe->n_coefficients : 1;
        for (int k = 0; k < (n > 3 ? n : 3); k++) {
            double v = k == 0 && fe->law == LAW_SPRING ? fe->stiffness
                       : k < n && fe->law == LAW_POLYNOMIAL ? fe->coefficients[k] : 0;
            cJSON_AddItemToArray(coef, cJSON_CreateNumber(v));
        }
        cJSON_DeleteItemFromObjectCaseSensitive(o, "stiffness");
        cJSON_DeleteItemFromObjectCaseSensitive(o, "coefficients");
        cJSON_ReplaceItemInObjectCaseSensitive(o, "type", cJSON_CreateString("polynomial_spring"));
        cJSON_AddItemToObject(o, "coefficients", coef);
        char path[64];
        snprintf(path, sizeof path, "force_elements[%d]", e);
        char *edit = scene_edit_override(path, o);
        if (s == 0) {
            char *shown = cJSON_PrintUnformatted(o);
            snprintf(out->adds, sizeof out->adds, "a cubic term c3 x^3 in %s: %s%s", fe->name,
                     shown ? shown : "", partner >= 0 ? " (and its mirror)" : "");
            cJSON_free(shown);
        }
        cJSON_Delete(o);
        if (!edit)
            return bs_error(err, BS_ERR_INPUT, "out of memory"), -1;
        out->edits[out->n_edits++] = edit;
        snprintf(out->param.path[out->param.n_paths++], sizeof out->param.path[0],
                 "force_elements[%d].coefficients[2]", e);
    }
    int hinge = f->joint >= 0 && ctx->model->joints[f->joint].type == JOINT_HINGE;
    set_bounds(out, c3 - 0.5 * unit, c3 + 4 * unit, 0, c3, c3 + 0.2 * unit, "c3",
               hinge ? "N m/rad^3" : "N/m^3");
    return 1;
}

static int make_beam_damping(const CandidateContext *ctx, int b, int partner, Candidate *out,
                             BsError *err)
{
    (void)partner;
    (void)err;
    const BeamDef *bd = &ctx->model->beams[b];
    if (bd->model == BEAM_RIGID || (bd->model == BEAM_SEGMENTS && bd->segments <= 1) ||
        !(bd->damping_ratio > 0))
        return 0;
    snprintf(out->where, sizeof out->where, "of the boom %s", bd->name);
    out->param.kind = CAL_SCENE;
    out->param.n_paths = 1;
    snprintf(out->param.path[0], sizeof out->param.path[0], "beams[%d].damping_ratio", b);
    double z = bd->damping_ratio;
    set_bounds(out, z / 5, fmin(1, 5 * z), 1, z, 1.2 * z, "damping_ratio", "-");
    snprintf(out->adds, sizeof out->adds, "structural damping ratio of %s (now %g)", bd->name, z);
    return 1;
}

/* The boom's mass per length (the scene's from a data sheet or a weighing; a
 * heavier or lighter boom than the scene says lowers or raises every frequency of
 * the boom on its suspension): half to twice the scene's. */
static int make_mass_level(const CandidateContext *ctx, int b, int partner, Candidate *out, BsError *err)
{
    (void)partner;
    (void)err;
    const BeamDef *bd = &ctx->model->beams[b];
    if (!(bd->mass_per_length > 0))
        return 0;
    snprintf(out->where, sizeof out->where, "of the boom %s", bd->name);
    out->param.kind = CAL_SCENE;
    out->param.n_paths = 1;
    snprintf(out->param.path[0], sizeof out->param.path[0], "beams[%d].mass_per_length", b);
    double m = bd->mass_per_length;
    set_bounds(out, 0.5 * m, 2 * m, 1, m, 1.05 * m, "mass_per_length", "kg/m");
    snprintf(out->adds, sizeof out->adds, "mass per length of %s (now %g kg/m)", bd->name, m);
    return 1;
}

/* A rigid boom made flexible: segments per wing, the structural damping ratio fitted
 * (the scene's EI values are kept: with them the segments give the bending modes'
 * frequencies; the ratio, how they ring). */
#define FLEX_SEGMENTS 8
static int make_flexible(const CandidateContext *ctx, int b, int partner, Candidate *out, BsError *err)
{
    (void)partner;
    const BeamDef *bd = &ctx->model->beams[b];
    if (!(bd->model == BEAM_RIGID || (bd->model == BEAM_SEGMENTS && bd->segments <= 1)))
        return 0;
    char path[64];
    snprintf(path, sizeof path, "beams[%d].model", b);
    cJSON *v = cJSON_CreateString("segments");
    char *e1 = scene_edit_override(path, v);
    cJSON_Delete(v);
    snprintf(path, sizeof path, "beams[%d].segments", b);
    v = cJSON_CreateNumber(FLEX_SEGMENTS);
    char *e2 = scene_edit_override(path, v);
    cJSON_Delete(v);
    if (!e1 || !e2) {
        free(e1);
        free(e2);
        return bs_error(err, BS_ERR_INPUT, "out of memory"), -1;
    }
    out->edits[out->n_edits++] = e1;
    out->edits[out->n_edits++] = e2;
    snprintf(out->where, sizeof out->where, "of the boom %s", bd->name);
    out->param.kind = CAL_SCENE;
    out->param.n_paths = 1;
    snprintf(out->param.path[0], sizeof out->param.path[0], "beams[%d].damping_ratio", b);
    /* "absent" is a critically damped boom (ratio 1 at its first cantilever mode: the
       mode does not ring, the nearest the segments come to the rigid boom); the screen
       probes the scene's own ratio */
    double z = bd->damping_ratio > 0 && bd->damping_ratio < 0.5 ? bd->damping_ratio : 0.02;
    set_bounds(out, 0.002, 1, 1, 1, z, "damping_ratio", "-");
    snprintf(out->adds, sizeof out->adds, "the boom %s flexible: model segments, %d segments per wing "
             "(EI as the scene's), with damping_ratio = the fitted value", bd->name, FLEX_SEGMENTS);
    return 1;
}

/* A linear spring with a dead zone (backlash) of half-width gap about its rest. */
static int make_dead_zone(const CandidateContext *ctx, int i, int partner, Candidate *out, BsError *err)
{
    const ForceElementDef *f = &ctx->model->force_elements[i];
    double x = ctx->stats[i].x_max;
    if (f->law != LAW_SPRING || !(f->scale > 0) || !(x > 0))
        return 0;
    where_text(ctx, "in", i, partner, out->where, sizeof out->where);
    out->param.kind = CAL_SCENE;
    out->param.n_paths = 0;
    int sites[2] = {i, partner};
    for (int s = 0; s < 2; s++) {
        int e = sites[s];
        if (e < 0)
            continue;
        cJSON *o = cJSON_Duplicate(element_json(ctx, e), 1);
        if (!o)
            return bs_error(err, BS_ERR_INPUT, "force_elements[%d]: missing in the scene", e), -1;
        cJSON_ReplaceItemInObjectCaseSensitive(o, "type", cJSON_CreateString("dead_zone_spring"));
        cJSON_DeleteItemFromObjectCaseSensitive(o, "gap");
        cJSON_AddNumberToObject(o, "gap", 0);
        char path[64];
        snprintf(path, sizeof path, "force_elements[%d]", e);
        char *edit = scene_edit_override(path, o);
        if (s == 0) {
            cJSON_DeleteItemFromObjectCaseSensitive(o, "gap"); /* the value is the fit's */
            char *shown = cJSON_PrintUnformatted(o);
            snprintf(out->adds, sizeof out->adds, "a dead zone in %s: %s with gap = the fitted value%s",
                     ctx->model->force_elements[e].name, shown ? shown : "",
                     partner >= 0 ? " (and its mirror)" : "");
            cJSON_free(shown);
        }
        cJSON_Delete(o);
        if (!edit)
            return bs_error(err, BS_ERR_INPUT, "out of memory"), -1;
        out->edits[out->n_edits++] = edit;
        snprintf(out->param.path[out->param.n_paths++], sizeof out->param.path[0],
                 "force_elements[%d].gap", e);
    }
    int hinge = f->joint >= 0 && ctx->model->joints[f->joint].type == JOINT_HINGE;
    set_bounds(out, 0, 0.3 * x, 0, 0, 0.02 * x, "gap", hinge ? "rad" : "m");
    return 1;
}

static int make_sensor_gain(const CandidateContext *ctx, int c, int partner, Candidate *out,
                            BsError *err)
{
    (void)partner;
    (void)err;
    snprintf(out->where, sizeof out->where, "on sensor %s", ctx->rec->name[c]);
    out->param.kind = CAL_SENSOR_GAIN;
    out->param.channel = c;
    set_bounds(out, 0.5, 2, 1, 1, 1.05, "gain", "-");
    snprintf(out->adds, sizeof out->adds, "a gain on the recorded %s (not a scene value)", ctx->rec->name[c]);
    return 1;
}

static int make_sensor_delay(const CandidateContext *ctx, int c, int partner, Candidate *out,
                             BsError *err)
{
    (void)partner;
    (void)err;
    if (ctx->rec->n_channels < 2)
        return 0; /* one channel: a delay is the time shift the alignment already fits */
    snprintf(out->where, sizeof out->where, "on sensor %s", ctx->rec->name[c]);
    out->param.kind = CAL_SENSOR_DELAY;
    out->param.channel = c;
    set_bounds(out, -0.05, 0.05, 0, 0, 0.002, "delay", "s");
    snprintf(out->adds, sizeof out->adds, "a delay of the recorded %s against the others (not a scene "
             "value)", ctx->rec->name[c]);
    return 1;
}

/* ------------------------------------------------------------ signature tests */

static int known(double x) { return isfinite(x); }

/* the error's growth with the amplitude, for driven tests */
static int driven(const Signature *s) { return !s->free_decay && known(s->error_exponent); }

/* With the damper's level fitted beside it, the level of the damping says nothing:
   its trend with the amplitude does. */
static int test_coulomb(const Signature *s)
{
    if (s->decay && known(s->damping_slope)) {
        if (s->damping_slope < -0.05)
            return SIG_CONSISTENT;
        if (s->damping_slope > 0.1)
            return SIG_CONTRADICTS;
    }
    if (driven(s))
        return s->error_exponent < 0.7 ? SIG_CONSISTENT : s->error_exponent > 1.5 ? SIG_CONTRADICTS : SIG_UNKNOWN;
    return SIG_UNKNOWN;
}

static int test_quadratic(const Signature *s)
{
    if (s->decay && known(s->damping_slope)) {
        if (s->damping_slope > 0.05)
            return SIG_CONSISTENT;
        if (s->damping_slope < -0.1)
            return SIG_CONTRADICTS;
    }
    if (driven(s))
        return s->error_exponent > 1.5 && s->error_exponent < 2.6 ? SIG_CONSISTENT : SIG_UNKNOWN;
    return SIG_UNKNOWN;
}

static int test_damping_level(const Signature *s)
{
    if (s->decay && known(s->damping_slope) && known(s->damping_excess)) {
        if (fabs(s->damping_excess) > 0.02 && fabs(s->damping_slope) < 0.1)
            return SIG_CONSISTENT;
        if (fabs(s->damping_excess) < 0.01)
            return SIG_CONTRADICTS;
    }
    if (driven(s))
        return s->error_exponent > 0.6 && s->error_exponent < 1.5 ? SIG_CONSISTENT : SIG_UNKNOWN;
    return SIG_UNKNOWN;
}

static int test_cubic(const Signature *s)
{
    if (s->decay && known(s->freq_slope)) {
        if (fabs(s->freq_slope) > 0.005)
            return SIG_CONSISTENT;
        if (fabs(s->freq_slope) < 0.001)
            return SIG_CONTRADICTS;
    }
    if (driven(s))
        return s->error_exponent > 2.2 ? SIG_CONSISTENT : s->error_exponent < 1.2 ? SIG_CONTRADICTS : SIG_UNKNOWN;
    return SIG_UNKNOWN;
}

static int test_stiffness_level(const Signature *s)
{
    if (s->decay && known(s->freq_excess) && known(s->freq_slope)) {
        if (fabs(s->freq_excess) > 0.003 && fabs(s->freq_slope) < 0.5 * fabs(s->freq_excess))
            return SIG_CONSISTENT;
        if (fabs(s->freq_excess) < 0.001)
            return SIG_CONTRADICTS;
    }
    if (driven(s))
        return s->error_exponent > 0.6 && s->error_exponent < 1.5 ? SIG_CONSISTENT : SIG_UNKNOWN;
    return SIG_UNKNOWN;
}

/* a dead zone: the effective stiffness, so the frequency, falls as the amplitude falls */
static int test_dead_zone(const Signature *s)
{
    if (s->decay && known(s->freq_slope)) {
        if (s->freq_slope > 0.005)
            return SIG_CONSISTENT;
        if (s->freq_slope < -0.005 || fabs(s->freq_slope) < 0.001)
            return SIG_CONTRADICTS;
    }
    return SIG_UNKNOWN;
}

/* a mode the model lacks: a recorded peak without a simulated one */
static int test_flexible(const Signature *s)
{
    if (known(s->missing_peak))
        return s->missing_peak > 0 ? SIG_CONSISTENT : SIG_UNKNOWN;
    return SIG_UNKNOWN;
}

static int test_none(const Signature *s)
{
    (void)s;
    return SIG_UNKNOWN;
}

/* ------------------------------------------------------------ the table */

const CandidateKind CANDIDATE_KINDS[] = {
    {"coulomb", "Coulomb (dry) friction in parallel with a damper",
     "damping rises as the amplitude falls (h ~ 1/A); the error does not grow with the amplitude",
     test_coulomb, SITE_ELEMENT, make_coulomb},
    {"quadratic_damping", "quadratic (velocity-squared) damping in parallel with a damper",
     "damping rises with the amplitude (h ~ A); error ~ amplitude^2", test_quadratic, SITE_ELEMENT,
     make_quadratic},
    {"damping_level", "a damper's level is off (its scale)",
     "damping wrong by the same factor at every amplitude; error ~ amplitude", test_damping_level,
     SITE_ELEMENT, make_damping_level},
    {"cubic_stiffness", "a hardening or softening cubic term in a spring",
     "frequency changes with the amplitude (backbone); error ~ amplitude^3, odd harmonics",
     test_cubic, SITE_ELEMENT, make_cubic},
    {"stiffness_level", "a spring's stiffness is off (its scale)",
     "frequency wrong by the same amount at every amplitude; error ~ amplitude",
     test_stiffness_level, SITE_ELEMENT, make_stiffness_level},
    {"beam_damping", "the boom's structural damping is off",
     "the boom's own modes decay at another rate", test_damping_level, SITE_BEAM, make_beam_damping},
    {"mass_level", "the boom's mass per length is off (a heavier or lighter boom)",
     "every frequency of the boom on its suspension wrong by the same amount at every amplitude",
     test_stiffness_level, SITE_BEAM, make_mass_level},
    {"dead_zone", "backlash or a dead zone in a spring (a dead_zone_spring of the same stiffness)",
     "frequency falls as the amplitude falls (the gap softens small motions); a flat spot in "
     "the decay", test_dead_zone, SITE_ELEMENT, make_dead_zone},
    {"flexible_mode", "a flexible mode of the boom the rigid model lacks (segments per wing)",
     "a peak in the recording's spectrum with no counterpart in the simulation", test_flexible,
     SITE_BEAM, make_flexible},
    {"sensor_gain", "a sensor's gain (calibration factor) is off",
     "one channel's amplitude off by the same factor throughout", test_none, SITE_CHANNEL,
     make_sensor_gain},
    {"sensor_delay", "a sensor lags the others", "one channel's phase off by a constant time",
     test_none, SITE_CHANNEL, make_sensor_delay},
};
const int N_CANDIDATE_KINDS = (int)(sizeof CANDIDATE_KINDS / sizeof CANDIDATE_KINDS[0]);

/* ------------------------------------------------------------ enumeration */

void candidate_free(Candidate *c)
{
    for (int i = 0; i < c->n_edits; i++)
        free(c->edits[i]);
    c->n_edits = 0;
}

int candidates_enumerate(const CandidateContext *ctx, const char *const *only, int n_only,
                         Candidate *out, int max, BsError *err)
{
    int n = 0;
    const Model *m = ctx->model;
    for (int k = 0; k < N_CANDIDATE_KINDS; k++) {
        const CandidateKind *kind = &CANDIDATE_KINDS[k];
        int listed = n_only == 0;
        for (int j = 0; j < n_only; j++)
            listed |= !strcmp(only[j], kind->name);
        if (!listed)
            continue;
        int sites = kind->site == SITE_ELEMENT ? m->n_force_elements
                    : kind->site == SITE_BEAM  ? m->n_beams
                                               : ctx->rec->n_channels;
        for (int s = 0; s < sites; s++) {
            int partner = kind->site == SITE_ELEMENT ? candidate_partner(m, s) : -1;
            if (partner >= 0 && partner < s)
                continue; /* the pair was made at its first element */
            if (n >= max)
                return bs_error(err, BS_ERR_INPUT, "more than %d candidates", max), -1;
            Candidate *c = &out[n];
            memset(c, 0, sizeof *c);
            c->kind = k;
            c->site = s;
            c->partner = partner;
            c->level = kind->make == make_damping_level || kind->make == make_stiffness_level ||
                       kind->make == make_beam_damping || kind->make == make_mass_level;
            int made = kind->make(ctx, s, partner, c, err);
            if (made < 0) {
                candidate_free(c);
                for (int i = 0; i < n; i++)
                    candidate_free(&out[i]);
                return -1;
            }
            if (made)
                n++;
            else
                candidate_free(c);
        }
    }
    return n;
}

/* Is element j attached as element i (the same joint, or the same bodies and points)? */
static int same_site(const Model *m, int i, int j)
{
    const ForceElementDef *a = &m->force_elements[i], *b = &m->force_elements[j];
    if (a->joint >= 0 || b->joint >= 0)
        return a->joint >= 0 && b->joint == a->joint;
    return b->body1 == a->body1 && b->body2 == a->body2 && same_point(a->point1, b->point1) &&
           same_point(a->point2, b->point2);
}

int candidate_competitors(const CandidateContext *ctx, const Candidate *c, CalParam *out, int max)
{
    const CandidateKind *kind = &CANDIDATE_KINDS[c->kind];
    /* a spring's term (a cubic term, a dead zone) is fitted with its spring's stiffness
       level and the dampers' levels at its site: with a friction the model lacks too
       (test_diagnose_two) how the frequency moves with the amplitude is the only lever a
       pair of the spring's level and its term has on a wrong decay, and round 1 took up
       part of the friction (c3 1.12e6 for 8e5); with the damper's level beside them the
       damper takes the decay (c3 7.86e5) and round 2's Levenberg-Marquardt refit ends at
       the friction (0.0204 N for 0.02, c3 8.03e5; BOBYQA stopped at 0.012-0.014 N along
       the valley between the damper's level and the friction, measured 2026-12-17). A
       dead zone with its spring's level: the gap softens small motions, a stiffer spring
       all, and the cubic term keeps the lower BIC where it is the truth
       (test_diagnose_cubic, test_diagnose_two) */
    if (c->level || kind->site != SITE_ELEMENT || max < 1)
        return 0;
    const Model *m = ctx->model;
    /* the law the candidate adds: an element of that law at the site is the same
       effect (Coulomb beside a friction element: its level is a candidate of its own,
       and the two together are one value twice) */
    ForceLaw adds = kind->make == make_coulomb ? LAW_COULOMB
                    : kind->make == make_quadratic ? LAW_QUADRATIC_DAMPER : LAW_BUSHING;
    int spring = kind->make == make_cubic || kind->make == make_dead_zone;
    int n = 0;
    /* the element the candidate sits beside or changes first (a damping law's split
       start uses it), then the others at its site */
    for (int pass = 0; pass < 2; pass++)
        for (int j = 0; j < m->n_force_elements && n < max; j++) {
            if ((pass == 0) != (j == c->site) || !same_site(m, c->site, j))
                continue;
            const ForceElementDef *f = &m->force_elements[j];
            if (f->law == adds || (spring ? j != c->site && !is_damping(f->law) : !is_damping(f->law)))
                continue;
            int partner = c->partner >= 0 ? candidate_partner(m, j) : -1;
            Candidate lv;
            memset(&lv, 0, sizeof lv);
            BsError err = {0, ""};
            int made = is_spring(f->law) ? make_stiffness_level(ctx, j, partner, &lv, &err)
                                         : make_damping_level(ctx, j, partner, &lv, &err);
            candidate_free(&lv);
            if (made <= 0)
                continue;
            out[n] = lv.param;
            snprintf(out[n].name, sizeof out[n].name, "scale of %s", f->name);
            n++;
        }
    return n;
}
