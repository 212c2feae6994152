/* sim.c — creating a Sim and its step, which reads as the list of its stages. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "engine/sim_internal.h"

#define SETTLE_RATE 1.5 /* 1/s: damping rate of the equilibrium search */

static void release_apply(Sim *sim)
{
    const TestDef *test = &sim->model->test;
    if (!sim->release_active || test->kind != TEST_RELEASE || test->release_body < 0)
        return;
    double local[3];
    v3_sub(local, test->release_point, sim->origin0[test->release_body]);
    dVector3 p;
    dBodyGetRelPointPos(sim->body[test->release_body], local[0], local[1], local[2], p);
    const double *F = test->release_force;
    dBodyAddForceAtPos(sim->body[test->release_body], F[0], F[1], F[2], p[0], p[1], p[2]);
}

static void accelerations_update(Sim *sim)
{
    double h = sim->model->step;
    for (int i = 0; i < sim->model->n_bodies; i++) {
        const dReal *v = dBodyGetLinearVel(sim->body[i]), *w = dBodyGetAngularVel(sim->body[i]);
        for (int k = 0; k < 3; k++) {
            sim->lin_acc[i][k] = (v[k] - sim->vel_prev[i][k]) / h;
            sim->ang_acc[i][k] = (w[k] - sim->vel_prev[i][3 + k]) / h;
            sim->vel_prev[i][k] = v[k];
            sim->vel_prev[i][3 + k] = w[k];
        }
    }
}

static int divergence_check(Sim *sim, BsError *err)
{
    const Model *model = sim->model;
    for (int i = 0; i < model->n_bodies; i++) {
        const dReal *p = dBodyGetPosition(sim->body[i]), *v = dBodyGetLinearVel(sim->body[i]);
        double speed = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
        if (!isfinite(p[0] + p[1] + p[2]) || !(speed <= model->divergence_speed))
            return bs_error(err, BS_ERR_RUN,
                            "the simulation diverged at t = %.4f s: body '%s' reached %.3g m/s "
                            "(limit divergence_speed = %g m/s)",
                            sim_clock(sim), model->bodies[i].name, speed, model->divergence_speed);
    }
    return boom_check_divergence(sim, err);
}

/* The forces and torques the stages applied, before ODE steps with them: a
 * non-finite one, or one that would change a body's speed by more than 1000
 * times divergence_speed in one step (joints may balance large applied forces,
 * so the margin is wide; the speed check after the step catches the rest), is a
 * divergence reported here: ODE aborts the process on a non-finite pose. */
#define FORCE_MARGIN 1000.0
static int forces_check(Sim *sim, BsError *err)
{
    const Model *model = sim->model;
    double h = model->step;
    for (int i = 0; i < model->n_bodies; i++) {
        const dReal *f = dBodyGetForce(sim->body[i]), *tq = dBodyGetTorque(sim->body[i]);
        dMass m;
        dBodyGetMass(sim->body[i], &m);
        double fn = sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]);
        double tn = sqrt(tq[0] * tq[0] + tq[1] * tq[1] + tq[2] * tq[2]);
        double imin = fmin(m.I[0], fmin(m.I[5], m.I[10]));
        double dv = fn * h / m.mass, dw = tn * h / imin;
        double limit = FORCE_MARGIN * model->divergence_speed;
        if (!(dv <= limit) || !(dw <= limit))
            return bs_error(err, BS_ERR_RUN,
                            "the simulation diverged at t = %.4f s: the forces on body '%s' "
                            "(%.3g N, %.3g N m) would change its speed by %.3g m/s (%.3g rad/s) "
                            "in one step (limit 1000 divergence_speed = %g m/s)",
                            sim_clock(sim), model->bodies[i].name, fn, tn, dv, dw, limit);
    }
    return BS_OK;
}

int sim_step(Sim *sim, BsError *err)
{
    inputs_apply(sim);
    release_apply(sim);
    forces_apply(sim);
    driver_apply(sim);
    tires_apply(sim);
    boom_apply_reaction(sim);
    if (forces_check(sim, err))
        return BS_ERR_RUN;
    dWorldStep(sim->world, sim->model->step);
    sensors_track(sim);
    accelerations_update(sim);
    boom_step(sim);
    if (!sim->settling) {
        sim->t += sim->model->step;
        sim->steps++;
        if (sim->watch_ground)
            ground_strike_check(sim);
    }
    return divergence_check(sim, err);
}

#define ALLOC(ptr, count)                                                  \
    do {                                                                   \
        (ptr) = calloc((size_t)(count) + 1, sizeof *(ptr));                \
        if (!(ptr))                                                        \
            goto out_of_memory;                                            \
    } while (0)

static void release_set_tip_forces(Sim *sim, int on)
{
    const TestDef *test = &sim->model->test;
    sim->release_active = on;
    if (test->kind != TEST_RELEASE || test->release_beam < 0)
        return;
    for (int c = 0; c < 3; c++)
        sim->boom[test->release_beam].tip_force[test->release_wing][c] = on ? test->release_force[c] : 0;
}

int sim_create(const Model *model, Sim **out, BsError *err)
{
    return sim_create_observed(model, NULL, NULL, out, err);
}

double sim_settle_time(const Sim *sim) { return sim->settle_t; }

int sim_create_observed(const Model *model, SimSampleFn on_sample, void *ctx, Sim **out,
                        BsError *err)
{
    return sim_create_from(model, NULL, on_sample, ctx, out, err);
}

int sim_started_from_rest(const Sim *sim) { return sim->from_rest; }

int sim_create_from(const Model *model, const SimRest *start, SimSampleFn on_sample, void *ctx,
                    Sim **out, BsError *err)
{
    static const int ode_ready_flags = 0;
    *out = NULL;
    dInitODE2(ode_ready_flags);
    Sim *sim = calloc(1, sizeof *sim);
    if (!sim)
        return bs_error(err, BS_ERR_RUN, "out of memory");
    sim->model = model;
    sim->on_settle_sample = on_sample;
    sim->settle_ctx = ctx;
    sim->settle_rate = SETTLE_RATE;
    sim->watch_ground = 1;
    ALLOC(sim->body, model->n_bodies);
    ALLOC(sim->joint, model->n_joints);
    ALLOC(sim->origin0, model->n_bodies);
    ALLOC(sim->fe_local1, model->n_force_elements);
    ALLOC(sim->fe_local2, model->n_force_elements);
    ALLOC(sim->fe_rest, model->n_force_elements);
    ALLOC(sim->tire_local, model->n_tires);
    ALLOC(sim->tire_contact0, model->n_tires);
    ALLOC(sim->tire_axle, model->n_tires);
    ALLOC(sim->tire_deflection, model->n_tires);
    ALLOC(sim->tire_ground, model->n_tires);
    ALLOC(sim->tire_force, model->n_tires);
    ALLOC(sim->boom, model->n_beams);
    ALLOC(sim->lin_acc, model->n_bodies);
    ALLOC(sim->ang_acc, model->n_bodies);
    ALLOC(sim->vel_prev, model->n_bodies);
    ALLOC(sim->sensor_ref, model->n_sensors);
    ALLOC(sim->hinge_angle, model->n_joints);
    int rc = sim_build_world(sim, err);
    if (!rc)
        sensors_track(sim);
    if (!rc) {
        /* a free test starts from the pose the scene gives; the others from rest */
        if (model->test.kind != TEST_FREE) {
            int layout[SIM_REST_LAYOUT];
            if (start && start->x && equilibrium_layout(sim, layout) == start->n &&
                !memcmp(layout, start->layout, sizeof layout)) {
                equilibrium_restore(sim, start);
                sim->from_rest = 1;
            }
            release_set_tip_forces(sim, 1);
            rc = equilibrium_find(sim, err);
            release_set_tip_forces(sim, 0);
        }
    }
    if (rc) {
        sim_destroy(sim);
        return rc;
    }
    driver_start(sim);
    sensors_set_reference(sim);
    *out = sim;
    return BS_OK;
out_of_memory:
    sim_destroy(sim);
    return bs_error(err, BS_ERR_RUN, "out of memory");
}

void sim_destroy(Sim *sim)
{
    if (!sim)
        return;
    if (sim->boom)
        for (int k = 0; k < sim->model->n_beams; k++)
            boom_free(&sim->boom[k]);
    if (sim->world)
        dWorldDestroy(sim->world);
    free(sim->body);
    free(sim->joint);
    free(sim->origin0);
    free(sim->fe_local1);
    free(sim->fe_local2);
    free(sim->fe_rest);
    free(sim->tire_local);
    free(sim->tire_contact0);
    free(sim->tire_axle);
    free(sim->tire_deflection);
    free(sim->tire_ground);
    free(sim->tire_force);
    free(sim->boom);
    free(sim->lin_acc);
    free(sim->ang_acc);
    free(sim->vel_prev);
    free(sim->sensor_ref);
    free(sim->hinge_angle);
    free(sim->strikes);
    free(sim);
}

const Model *sim_model(const Sim *sim) { return sim->model; }
double sim_time(const Sim *sim) { return sim->t; }
double sim_distance(const Sim *sim)
{
    return sim->model->test.kind == TEST_TRACK ? sim->model->test.speed * sim->t : 0;
}
int sim_n_channels(const Sim *sim) { return sim->model->n_sensors; }
const char *sim_channel_name(const Sim *sim, int i) { return sim->model->sensors[i].name; }
int sim_equilibrium_failed(const Sim *sim) { return sim->equilibrium_failed; }

void sim_body_pose(const Sim *sim, int body, double pos[3], double R[9])
{
    v3_copy(pos, dBodyGetPosition(sim->body[body]));
    ode_rotation(sim->body[body], R);
}

void sim_body_velocity(const Sim *sim, int body, double v[3], double w[3])
{
    v3_copy(v, dBodyGetLinearVel(sim->body[body]));
    v3_copy(w, dBodyGetAngularVel(sim->body[body]));
}

void sim_point_now(const Sim *sim, int body, const double start_point[3], double out[3])
{
    if (body == BS_GROUND) {
        v3_copy(out, start_point);
        return;
    }
    double local[3];
    v3_sub(local, start_point, sim->origin0[body]);
    dVector3 w;
    dBodyGetRelPointPos(sim->body[body], local[0], local[1], local[2], w);
    v3_copy(out, w);
}

void sim_beam_tip(const Sim *sim, int beam, int wing, double out[3]) { boom_tip_world(sim, beam, wing, out); }

void sim_tire_state(const Sim *sim, int tire, double *deflection, double *ground, double *force)
{
    *deflection = sim->tire_deflection[tire];
    *ground = sim->tire_ground[tire];
    *force = sim->tire_force[tire];
}

double sim_energy(const Sim *sim)
{
    const Model *model = sim->model;
    double e = 0;
    for (int i = 0; i < model->n_bodies; i++) {
        dBodyID b = sim->body[i];
        dMass m;
        dBodyGetMass(b, &m);
        const dReal *v = dBodyGetLinearVel(b), *w = dBodyGetAngularVel(b), *p = dBodyGetPosition(b);
        double R[9], wb[3];
        ode_rotation(b, R);
        for (int k = 0; k < 3; k++)
            wb[k] = R[k] * w[0] + R[3 + k] * w[1] + R[6 + k] * w[2];
        double Iw[3];
        for (int r = 0; r < 3; r++)
            Iw[r] = m.I[4 * r] * wb[0] + m.I[4 * r + 1] * wb[1] + m.I[4 * r + 2] * wb[2];
        e += 0.5 * m.mass * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]) + 0.5 * v3_dot(wb, Iw);
        e -= m.mass * (model->gravity[0] * p[0] + model->gravity[1] * p[1] + model->gravity[2] * p[2]);
    }
    return e + forces_energy(sim) + tires_energy(sim) + boom_energy(sim);
}

void sim_driver_state(const Sim *sim, double *steer, double *wheel_speed)
{
    *steer = sim->driver_steer;
    *wheel_speed = sim->driver_wheel_speed;
}
