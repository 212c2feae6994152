/* sim_internal.h — the Sim's state, shared by the files of the step.
 * Not part of the public API (sim.h). */
#ifndef BOOMSIM_SIM_INTERNAL_H
#define BOOMSIM_SIM_INTERNAL_H

#include <math.h>
#include <ode/ode.h>

#include "engine/beam.h"
#include "engine/model.h"
#include "engine/sim.h"

/* A point of a wing, s m from its root: where it is and how a force on it loads
 * the boom (boom_point_init, boom_dynamics.c). Fast solver: its start position
 * in the carrier's coordinates and its displacement per coordinate (3 x n, the
 * line's map interpolated between the points that bound it: exact between a
 * rigid segment's ends, linear between FEM nodes). All-in-ODE: the body it is
 * fixed to (a segment, or the carrier before the first joint) and its position
 * there. */
typedef struct BoomPoint {
    double rest[3];        /* m, carrier coordinates (fast) */
    double *map;           /* 3 x n (fast; NULL when n = 0) */
    dBodyID body;          /* the body the point is on (all-in-ODE, or the carrier) */
    double local[3];       /* m, in that body's coordinates (all-in-ODE) */
    int on_segment;        /* 1: all-in-ODE segment; 0: fast path or the carrier */
} BoomPoint;

/* A boom's deformation state (floating frame of reference, beam.h). */
typedef struct BoomState {
    BeamMatrices mat;
    int body;              /* carrying body index */
    int n;                 /* = mat.n */
    double *q, *qd, *qdd;  /* n: coordinates, rates, accelerations */
    /* coordinates are the boom's modes (boom_dynamics.c): M = I, K and C diagonal */
    double *s_run;         /* n: Newmark diagonal 1 + h/2 c_i + h^2/4 w_i^2 */
    double *s_settle;      /* n: the same with the settle damping */
    double *rhs, *work, *tmp; /* n scratch */
    double tip_force[2][3];/* N, world: release force on a tip (held before t = 0) */
    /* monolithic coupling (boom_dynamics.c): the boom's flexible added mass
       P = Mqr^T S^-1 Mqr is taken out of the carrier's ODE mass as a point mass
       at `added_c` with added_J (Q), and what Q takes beyond P (along y, and along
       the axis of less added mass) is given back by two proxy bodies */
    double *G, *G_settle;  /* n x 6: S^-1 Mqr for the run and for the settle */
    double *qdd_free;      /* n: accelerations with the carrier held still, m/s^2 or rad/s^2 */
    double added_mass;     /* kg */
    double added_c[3];     /* m, body coordinates */
    double added_J[9];     /* kg m^2 about added_c, body axes */
    double sag_tip;        /* m, the largest tip sag under gravity at the start pose */
    double added_a, added_b; /* kg: the added mass along body x and along body z (P_xx, P_zz) */
    double residual[36];   /* 6 x 6 part of P the fit does not carry: only its weight is applied */
    double sag_moment[3];  /* kg m: first moment of the static sag, Smap u_s (in the rigid boom's mass) */
    /* proxies: what the carrier's ODE mass lacks against P. proxy_x slides along the
       body axis `proxy_axis1` (x or z) and carries |P_xx - P_zz| in the other two
       directions; proxy_xz slides on it along the other of x and z and carries
       min(P_xx, P_zz) along y */
    dBodyID proxy_x, proxy_xz;
    dJointID proxy_joint_x, proxy_joint_z;
    int proxy_axis1;       /* 0: proxy_x free along body x; 2: along body z */
    double proxy_rest[2][7]; /* m and quaternion: each proxy's pose where the last equilibrium
                                search ended, before it was put back on its carrier (SimRest) */
    double proxy_mass1, proxy_mass2; /* kg */
    dJointID settle_lmotor, settle_amotor; /* implicit dampers of Q while settling (boom_set_damping) */
    /* skids (beams[].skids, at skid_at along each wing), ground_strike.c */
    BoomPoint skid_point[2][BEAM_MAX_SKIDS];
    double skid_force[2][BEAM_MAX_SKIDS][3];  /* N, world, on each skid's point this step */
    double skid_prev_gap[2][BEAM_MAX_SKIDS];  /* m, the contact's height above the ground a step ago */
    double skid_prev_pos[2][BEAM_MAX_SKIDS][3]; /* m, world */
    int skid_have_prev[2][BEAM_MAX_SKIDS];
    /* ground strikes, ground_strike.c */
    double *strike_prev[2];   /* m, each line point's depth under the ground a step ago */
    int strike_n[2];          /* points in strike_prev */
    int strike_open[2];       /* 1 + index of the strike this wing is in, 0 when clear */
    /* the all-in-ODE reference (solver "ode", boom_ode.c); n = 0 then */
    int ode_joints;        /* joints per wing, 0 when the fast path is used */
    dBodyID *seg;          /* 2 x ode_joints segment bodies, wing-major */
    dJointID *seg_joint;   /* 2 x ode_joints universal joints */
    double *seg_k;         /* 2 x ode_joints x 2: N m/rad about z (horizontal), x (vertical) */
    double (*seg_origin0)[3]; /* m, segment centres at start */
    double ode_tip_local[2][3]; /* m, tip in the last segment's coordinates */
} BoomState;

struct Sim {
    const Model *model;
    dWorldID world;
    dBodyID *body;             /* n_bodies */
    dJointID *joint;           /* n_joints */
    double (*origin0)[3];      /* m, world position of each body origin at start */
    /* force elements: attachment points in body coordinates (ground: world) */
    double (*fe_local1)[3], (*fe_local2)[3];
    double *fe_rest;           /* m or rad */
    /* tires */
    double (*tire_local)[3];   /* hub, body coordinates */
    double (*tire_contact0)[2];/* m, x and y the tire's horizontal springs pull the hub to:
                                  where it started, or for a rolling tire
                                  (relaxation_length > 0) its contact patch, which
                                  relaxes towards the hub as the tire rolls */
    double (*tire_axle)[2];    /* m, m/s: an open axle's mean fore-aft stretch and slip
                                  velocity, taken for every tire before the patches move */
    double *tire_deflection;   /* m */
    double *tire_ground;       /* m */
    double *tire_force;        /* N vertical */
    double foremost_x0;        /* m, x of the foremost tire contact at start */
    /* the driver (driver.c), applied by the rolling tires of its body */
    double driver_steer;       /* rad, the steered tires' angle about z (left positive) */
    double driver_wheel_speed; /* m/s, the wheels' rolling speed above the test speed */
    double driver_origin[2];   /* m, world x and y of the reference point at rest at t = 0 */
    /* booms */
    BoomState *boom;           /* n_beams */
    /* body accelerations over the last step, world */
    double (*lin_acc)[3];      /* m/s^2 */
    double (*ang_acc)[3];      /* rad/s^2 */
    double (*vel_prev)[6];     /* m/s, rad/s */
    /* sensors */
    double *sensor_ref;        /* static value subtracted from each channel */
    double *hinge_angle;       /* rad, per joint: a hinge's angle followed step by step, so
                                  that it stays continuous past +-pi (ODE's is wrapped) */
    /* time */
    double t;                  /* s */
    long steps;
    int settling;              /* 1 while the static equilibrium is searched */
    double settle_rate;        /* 1/s, artificial damping rate while settling */
    int release_active;        /* release force applied (before t = 0) */
    double settle_t;           /* s into the equilibrium search */
    SimSampleFn on_settle_sample; /* called at the output rate during the search; may be NULL */
    void *settle_ctx;
    int equilibrium_failed;
    int from_rest;             /* 1: the search started from a given rest (sim_create_from) */
    /* ground strikes so far (ground_strike.c) */
    int watch_ground;          /* 1: ground_strike_check every step (sim_watch_ground) */
    GroundStrike *strikes;
    int n_strikes, cap_strikes;
};

/* sim_build.c */
int sim_build_world(Sim *sim, BsError *err);
/* forces.c */
void forces_apply(Sim *sim);
double forces_energy(const Sim *sim);
/* tires.c */
void tires_apply(Sim *sim);
double tires_energy(const Sim *sim);
/* driver.c: driver_start after the equilibrium, driver_apply every step */
void driver_start(Sim *sim);
void driver_apply(Sim *sim);
/* inputs.c */
void inputs_apply(Sim *sim);
/* ground_strike.c */
void ground_strike_check(Sim *sim);
void skid_forces(Sim *sim, int beam);
/* boom_dynamics.c: a point s m from a wing's root (0 <= s <= wing length); the
 * fast path's map is allocated (boom_point_free) */
int boom_point_init(const Sim *sim, int beam, int wing, double s, BoomPoint *p);
void boom_point_free(BoomPoint *p);
void boom_point_world(const Sim *sim, int beam, const BoomPoint *p, double out[3]);
/* boom_dynamics.c */
int boom_create(Sim *sim, int beam, BsError *err);
void boom_added_mass_world(const Sim *sim, int beam, double *mass, double c_world[3], double J[9]);
int boom_attach(Sim *sim, int beam, BsError *err);
double boom_max_speed(const Sim *sim);
int boom_check_divergence(const Sim *sim, BsError *err);
void boom_set_damping(Sim *sim, double scale);
void boom_zero_velocities(Sim *sim);
void boom_free(BoomState *b);
void boom_apply_reaction(Sim *sim);
void boom_step(Sim *sim);
void boom_tip_world(const Sim *sim, int beam, int wing, double out[3]);
double boom_energy(const Sim *sim);
/* boom_ode.c */
int boom_ode_joints_per_wing(const BeamDef *beam);
void boom_ode_stub(const BeamDef *beam, double *mass, double com[3], double inertia[6]);
int boom_ode_build(Sim *sim, int beam, BsError *err);
void boom_ode_free(BoomState *b);
void boom_ode_tip_world(const Sim *sim, const BoomState *b, int wing, double out[3]);
int boom_ode_line(const Sim *sim, const BoomState *b, int wing, double *xyz, int max);
double boom_ode_energy(const Sim *sim, const BoomState *b);
/* sensors.c */
void sensors_set_reference(Sim *sim);
/* follows each hinge's angle through the step (continuous past +-pi) */
void sensors_track(Sim *sim);
/* equilibrium.c */
int equilibrium_find(Sim *sim, BsError *err);
/* the Sim's layout (SimRest.layout) and its number of values */
int equilibrium_layout(const Sim *sim, int layout[SIM_REST_LAYOUT]);
/* puts the Sim in the state r at rest (r's layout must be the Sim's) */
void equilibrium_restore(Sim *sim, const SimRest *r);

/* s: the run's time, or the time into the equilibrium search while it runs */
static inline double sim_clock(const Sim *sim) { return sim->settling ? sim->settle_t : sim->t; }

/* small vector helpers */
static inline void v3_copy(double *d, const double *s) { d[0] = s[0]; d[1] = s[1]; d[2] = s[2]; }
static inline double v3_dot(const double *a, const double *b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
static inline void v3_sub(double *d, const double *a, const double *b)
{
    d[0] = a[0] - b[0]; d[1] = a[1] - b[1]; d[2] = a[2] - b[2];
}
static inline void v3_cross(double *d, const double *a, const double *b)
{
    double x = a[1] * b[2] - a[2] * b[1], y = a[2] * b[0] - a[0] * b[2], z = a[0] * b[1] - a[1] * b[0];
    d[0] = x; d[1] = y; d[2] = z;
}
/* body rotation R (row-major, body to world) from ODE */
static inline void ode_rotation(dBodyID b, double R[9])
{
    const dReal *r = dBodyGetRotation(b); /* ODE: 3x4 row-major */
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            R[3 * i + j] = r[4 * i + j];
}
/* a body's yaw, rad: the angle of its x axis about world z (bodies start unrotated) */
static inline double ode_yaw(dBodyID b)
{
    const dReal *r = dBodyGetRotation(b); /* ODE: 3x4 row-major */
    return atan2(r[4], r[0]);
}
/* track distance under a world x now, m */
double sim_track_distance_at(const Sim *sim, double x);

#endif
