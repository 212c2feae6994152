/* sim.h — the mutable simulation of a Model.
 *
 * sim_create builds the ODE world from the model, finds the static equilibrium
 * (with the release force applied, for a release test) and sets t = 0. Each
 * sim_step advances one step of model->step seconds:
 *   inputs -> force elements -> tires -> boom reaction (with the tips' skids) ->
 *   ODE step -> boom step -> ground strikes -> divergence check. Sensors are read when asked (sim_read_channels).
 * No global state: any number of Sims may live in one process.
 */
#ifndef BOOMSIM_SIM_H
#define BOOMSIM_SIM_H

#include "base/error.h"
#include "engine/model.h"

typedef struct Sim Sim;

int sim_create(const Model *model, Sim **out, BsError *err);

/* sim_create that calls on_sample(ctx, sim) at the model's output rate during
 * the static equilibrium search (sim_settle_time says how far into it), so that
 * a search that diverges still leaves its record. */
typedef void (*SimSampleFn)(void *ctx, const Sim *sim);
int sim_create_observed(const Model *model, SimSampleFn on_sample, void *ctx, Sim **out,
                        BsError *err);
double sim_settle_time(const Sim *sim); /* s into the equilibrium search */

/* The state a static equilibrium search ended in, to start another search from
 * (equilibrium.c). A scene whose values moved a little has its equilibrium near,
 * and one whose changes leave the static load alone (damping, Coulomb friction,
 * which the search leaves out, sensors) has the same one: the search, which still
 * runs until every body has been at rest for the same time as from the scene's
 * pose, then ends in a fraction of the steps. The state is a vector of numbers (the
 * bodies' positions and quaternions, the booms' coordinates, segment bodies and proxies
 * (where the search left them, before they were put back on their carriers), the
 * tires' contact points, the hinges' angles) that may be combined linearly (a
 * prediction from several rests; quaternions are normalised when applied). It
 * applies to a model that builds the same bodies, joints, booms and tires (layout);
 * any other starts from the scene's pose. */
#define SIM_REST_LAYOUT 7
typedef struct SimRest {
    int layout[SIM_REST_LAYOUT]; /* bodies, joints, tires, beams, boom coordinates, boom
                                    segment bodies, boom proxy bodies */
    int n;                       /* values */
    double *x;                   /* owned */
} SimRest;
/* The Sim's state now (after sim_create: its equilibrium) into out (x allocated). */
int sim_rest_save(const Sim *sim, SimRest *out, BsError *err);
void sim_rest_free(SimRest *r);
/* sim_create_observed whose search starts from start (NULL, or a layout the model
 * does not build: from the scene's pose). */
int sim_create_from(const Model *model, const SimRest *start, SimSampleFn on_sample, void *ctx,
                    Sim **out, BsError *err);
/* 1 when the Sim's search started from a given rest */
int sim_started_from_rest(const Sim *sim);
void sim_destroy(Sim *sim);

/* One step. BS_ERR_RUN when the run diverged: the message names the time and
 * the body (or boom) that diverged; the state is left as it was. */
int sim_step(Sim *sim, BsError *err);

const Model *sim_model(const Sim *sim);
double sim_time(const Sim *sim);          /* s since the release / start of the track */
double sim_distance(const Sim *sim);      /* m, track distance travelled since t = 0 */

/* Sensors: one channel per model sensor, in model order. */
int sim_n_channels(const Sim *sim);
const char *sim_channel_name(const Sim *sim, int i);
const char *sim_channel_unit(const Sim *sim, int i);
void sim_read_channels(const Sim *sim, double *values);

/* Body state. pos: m, world position of the body origin (its centre of mass,
 * including the boom it carries); R: row-major 3x3 rotation, body to world. */
void sim_body_pose(const Sim *sim, int body, double pos[3], double R[9]);
void sim_body_velocity(const Sim *sim, int body, double v[3], double w[3]);
/* A point given in world coordinates at the start pose, where it is now (m). */
void sim_point_now(const Sim *sim, int body, const double start_point[3], double out[3]);

/* The deformed centre line of one wing of a beam, root to tip, world (m).
 * Returns the number of points written (at most max). */
int sim_beam_line(const Sim *sim, int beam, int wing, double *xyz, int max);
/* The track distance (m) of the ground now under world x: test.start plus the
 * travelled distance plus x's offset from the foremost tire at the start (a track
 * test; other tests do not travel). */
double sim_track_distance_at(const Sim *sim, double x);
/* A boom tip now, world (m). */
void sim_beam_tip(const Sim *sim, int beam, int wing, double out[3]);

/* Tire state: deflection m (positive = compressed, 0 when lifted off), ground
 * height under the contact m, and the vertical force N. */
void sim_tire_state(const Sim *sim, int tire, double *deflection, double *ground,
                    double *force);

/* Force element i now: its elongation x (m, or the joint coordinate minus
 * rest, m or rad), rate v (m/s or rad/s) and tension T (N or N m, the law with
 * its scale; T > 0 pulls the points together). Bushings: all 0. */
void sim_force_element_state(const Sim *sim, int i, double *x, double *v, double *T);

/* Mechanical energy, J: kinetic, gravity, springs (force elements with a
 * stiffness), tires and boom strain. For conservation checks. */
double sim_energy(const Sim *sim);

/* The driver's outputs this step (model.h DriverDef): the steered tires' angle
 * (rad, about z, left positive) and the wheels' rolling speed above the test
 * speed (m/s); both 0 without a driver and while the equilibrium is searched. */
void sim_driver_state(const Sim *sim, double *steer, double *wheel_speed);

/* Ground strikes (ground_strike.c): a wing's line (segment ends or FEM nodes to
 * the tip) or one of its nozzles going below the ground under it is one event from
 * the moment its first point crosses until its last point is out again. */
typedef struct GroundStrike {
    double t;      /* s, when the first point crossed (interpolated within the step) */
    double t_end;  /* s, when the last point was out again (the last step while still in) */
    int beam;      /* beams[] index */
    int wing;      /* 0 left, 1 right */
    int nozzle;    /* 1: the first point in was a nozzle (nozzles[] on this beam); 0: the boom's line */
    double along;  /* m from the boom's centre along the wing, of the first point in */
    double depth;  /* m, the deepest any point of the wing went while it lasted */
    double speed;  /* m/s, the first point's speed into the ground as it crossed */
    double x, y;   /* m, world position of the first point as it crossed */
    double z;      /* m, the ground's height there */
} GroundStrike;
int sim_n_ground_strikes(const Sim *sim);
const GroundStrike *sim_ground_strikes(const Sim *sim);
/* on 0: the strikes are not watched (none recorded; the motion is the same, for the
 * watch only reads it): a run whose strikes nobody reads (a fit) saves a sixth of a
 * release test's time. On by default. */
void sim_watch_ground(Sim *sim, int on);

/* Bodies whose static equilibrium search did not converge (0 = all found). */
int sim_equilibrium_failed(const Sim *sim);

#endif
