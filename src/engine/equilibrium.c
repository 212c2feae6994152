/* equilibrium.c — the static equilibrium a run starts from.
 *
 * Dynamic relaxation: the model's own dynamics with an added absolute viscous
 * damping (rate settle_rate, 1/s, on every body and on the boom's coordinates)
 * until every body and the boom are at rest, then all velocities are zeroed.
 * For a release test the release force is held during the search.
 *
 * A search may start from the state another one ended in (SimRest, sim.h): the
 * same rule ends it, so a start that is not at rest under this model's forces
 * only shortens the way, never changes where it ends beyond the rule's tolerance. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "engine/sim_internal.h"

#define REST_SPEED 1e-7      /* m/s and rad/s: at rest below this */
#define REST_TIME 0.5        /* s the bodies must stay at rest */

static double max_speed(const Sim *sim)
{
    double m = 0;
    for (int i = 0; i < sim->model->n_bodies; i++) {
        const dReal *v = dBodyGetLinearVel(sim->body[i]), *w = dBodyGetAngularVel(sim->body[i]);
        for (int k = 0; k < 3; k++)
            m = fmax(m, fmax(fabs(v[k]), fabs(w[k])));
    }
    return fmax(m, boom_max_speed(sim));
}

static void zero_velocities(Sim *sim)
{
    for (int i = 0; i < sim->model->n_bodies; i++) {
        dBodySetLinearVel(sim->body[i], 0, 0, 0);
        dBodySetAngularVel(sim->body[i], 0, 0, 0);
        for (int k = 0; k < 3; k++)
            sim->lin_acc[i][k] = sim->ang_acc[i][k] = sim->vel_prev[i][k] = sim->vel_prev[i][3 + k] = 0;
    }
    boom_zero_velocities(sim);
}

/* ODE multiplies each body's velocities by (1 - scale) after every step */
static void set_damping(Sim *sim, double scale)
{
    for (int i = 0; i < sim->model->n_bodies; i++) {
        dBodySetLinearDampingThreshold(sim->body[i], 0);
        dBodySetAngularDampingThreshold(sim->body[i], 0);
        dBodySetLinearDamping(sim->body[i], scale);
        dBodySetAngularDamping(sim->body[i], scale);
    }
    boom_set_damping(sim, scale);
}

static double *pose_save(dBodyID b, double *x)
{
    const dReal *p = dBodyGetPosition(b), *q = dBodyGetQuaternion(b);
    for (int k = 0; k < 3; k++)
        *x++ = p[k];
    for (int k = 0; k < 4; k++)
        *x++ = q[k];
    return x;
}

static const double *pose_restore(dBodyID b, const double *x)
{
    dBodySetPosition(b, x[0], x[1], x[2]);
    double n = sqrt(x[3] * x[3] + x[4] * x[4] + x[5] * x[5] + x[6] * x[6]);
    dQuaternion q = {1, 0, 0, 0};
    if (n > 0 && isfinite(n))
        for (int k = 0; k < 4; k++)
            q[k] = x[3 + k] / n;
    dBodySetQuaternion(b, q);
    return x + 7;
}

/* the most steps of one search, whatever settle_time and step say (the scene
   reader allows at most 1e9 steps for the search and the test together) */
#define MAX_SEARCH_STEPS 1000000000L

int equilibrium_find(Sim *sim, BsError *err)
{
    const Model *model = sim->model;
    double h = model->step;
    double max_time = model->test.settle_time > 0 ? model->test.settle_time : 60;
    /* counted in steps: t += h stops growing when h is below t's precision */
    double steps_wanted = ceil(max_time / h);
    long max_steps = steps_wanted < MAX_SEARCH_STEPS ? (long)steps_wanted : MAX_SEARCH_STEPS;
    long every = lround(1.0 / (model->output_rate * h));
    if (every < 1)
        every = 1;
    sim->settling = 1;
    set_damping(sim, sim->settle_rate * h);
    double rest_for = 0;
    int rc = BS_OK;
    sim->settle_t = 0;
    if (sim->on_settle_sample)
        sim->on_settle_sample(sim->settle_ctx, sim);
    for (long k = 1; k <= max_steps; k++) {
        sim->settle_t = k * h; /* the time the step reaches */
        rc = sim_step(sim, err);
        if (rc)
            break;
        if (sim->on_settle_sample && k % every == 0)
            sim->on_settle_sample(sim->settle_ctx, sim);
        rest_for = max_speed(sim) < REST_SPEED ? rest_for + h : 0;
        if (rest_for >= REST_TIME)
            break;
    }
    set_damping(sim, 0);
    sim->settling = 0;
    sim->equilibrium_failed = rest_for < REST_TIME;
    if (rc) {
        /* the state diverged: nothing to zero (a non-finite pose would reach ODE) */
        char why[sizeof err->message];
        snprintf(why, sizeof why, "%s", err ? err->message : "");
        return bs_error(err, BS_ERR_RUN, "%s: while finding the static equilibrium (t counts "
                        "from the search's start), %s", model->source, why);
    }
    /* the boom's proxies where the search left them: a search started from this rest
       starts from there (put back on their carriers, they would have to settle again) */
    for (int k = 0; k < model->n_beams; k++) {
        BoomState *b = &sim->boom[k];
        dBodyID proxies[2] = {b->proxy_x, b->proxy_xz};
        for (int i = 0; i < 2; i++)
            if (proxies[i])
                pose_save(proxies[i], b->proxy_rest[i]);
    }
    zero_velocities(sim);
    sim->t = 0;
    sim->steps = 0;
    return BS_OK;
}

/* ------------------------------------------------------------ rests */

int equilibrium_layout(const Sim *sim, int layout[SIM_REST_LAYOUT])
{
    const Model *m = sim->model;
    int coords = 0, segs = 0, proxies = 0;
    for (int k = 0; k < m->n_beams; k++) {
        coords += sim->boom[k].n;
        segs += 2 * sim->boom[k].ode_joints;
        proxies += (sim->boom[k].proxy_x != 0) + (sim->boom[k].proxy_xz != 0);
    }
    layout[0] = m->n_bodies;
    layout[1] = m->n_joints;
    layout[2] = m->n_tires;
    layout[3] = m->n_beams;
    layout[4] = coords;
    layout[5] = segs;
    layout[6] = proxies;
    return 7 * m->n_bodies + coords + 7 * segs + 7 * proxies + 2 * m->n_tires + m->n_joints;
}

int sim_rest_save(const Sim *sim, SimRest *out, BsError *err)
{
    memset(out, 0, sizeof *out);
    out->n = equilibrium_layout(sim, out->layout);
    out->x = malloc(sizeof *out->x * (size_t)(out->n + 1));
    if (!out->x)
        return bs_error(err, BS_ERR_RUN, "out of memory");
    const Model *m = sim->model;
    double *x = out->x;
    for (int i = 0; i < m->n_bodies; i++)
        x = pose_save(sim->body[i], x);
    for (int k = 0; k < m->n_beams; k++) {
        const BoomState *b = &sim->boom[k];
        for (int i = 0; i < b->n; i++)
            *x++ = b->q[i];
        for (int i = 0; i < 2 * b->ode_joints; i++)
            x = pose_save(b->seg[i], x);
        dBodyID proxies[2] = {b->proxy_x, b->proxy_xz};
        for (int i = 0; i < 2; i++)
            if (proxies[i]) {
                memcpy(x, b->proxy_rest[i], sizeof b->proxy_rest[i]);
                x += 7;
            }
    }
    for (int i = 0; i < m->n_tires; i++) {
        *x++ = sim->tire_contact0[i][0];
        *x++ = sim->tire_contact0[i][1];
    }
    for (int j = 0; j < m->n_joints; j++)
        *x++ = sim->hinge_angle[j];
    return BS_OK;
}

void sim_rest_free(SimRest *r)
{
    if (!r)
        return;
    free(r->x);
    memset(r, 0, sizeof *r);
}

void equilibrium_restore(Sim *sim, const SimRest *r)
{
    const Model *m = sim->model;
    const double *x = r->x;
    for (int i = 0; i < m->n_bodies; i++)
        x = pose_restore(sim->body[i], x);
    const double *beams_x = x; /* the booms' values: the proxies' are restored last */
    for (int k = 0; k < m->n_beams; k++) {
        BoomState *b = &sim->boom[k];
        for (int i = 0; i < b->n; i++)
            b->q[i] = *x++;
        for (int i = 0; i < 2 * b->ode_joints; i++)
            x = pose_restore(b->seg[i], x);
        x += 7 * ((b->proxy_x != 0) + (b->proxy_xz != 0));
    }
    for (int i = 0; i < m->n_tires; i++) {
        sim->tire_contact0[i][0] = *x++;
        sim->tire_contact0[i][1] = *x++;
    }
    for (int j = 0; j < m->n_joints; j++)
        sim->hinge_angle[j] = *x++;
    zero_velocities(sim);
    /* the proxies where the search that found r left them (zero_velocities put them
       back on their carriers) */
    x = beams_x;
    for (int k = 0; k < m->n_beams; k++) {
        BoomState *b = &sim->boom[k];
        x += b->n + 7 * 2 * b->ode_joints;
        dBodyID proxies[2] = {b->proxy_x, b->proxy_xz};
        for (int i = 0; i < 2; i++)
            if (proxies[i])
                x = pose_restore(proxies[i], x);
    }
}
