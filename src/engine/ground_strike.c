/* ground_strike.c — the step's stage that watches the booms' lines against the
 * ground under them (a ground strike is what an operator fears most: the reason
 * booms carry end wheels or skids).
 *
 * Every step, each wing's line (its root, then the segment ends or FEM nodes out
 * to the tip, as sim_beam_line gives it) and the nozzles on it (nozzles[] of the
 * beam, hanging height_offset below the line: on the default boom 0.293 m, so
 * they meet the ground well before the line does) are checked point by point
 * against the terrain under the point (model_ground_height at the track
 * distance under its x). A strike
 * starts when the first point of a wing goes below the ground and ends when the
 * last one has come out; it is one event: the time the first point crossed
 * (interpolated within the step), where along the boom (m from the boom's centre)
 * and whether it was a nozzle, that point's speed into the ground, and the deepest penetration of any point
 * of the wing while it lasted. A wing already in the ground when the run
 * starts strikes at once, at its deepest point. Our own test against the profile rather than
 * ODE's collision detection: the boom's deformed line lives in the boom's own
 * coordinates, not in ODE geoms, and the profile is a function of the track
 * distance, which a height field would have to be rebuilt for as the track
 * scrolls under the machine. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "engine/sim_internal.h"

#define MAX_LINE 1024   /* points of a wing's line */
#define MAX_POINTS 2048 /* checked points of a wing: its line and its nozzles */

static GroundStrike *new_strike(Sim *sim)
{
    if (sim->n_strikes == sim->cap_strikes) {
        int cap = sim->cap_strikes ? 2 * sim->cap_strikes : 16;
        GroundStrike *s = realloc(sim->strikes, (size_t)cap * sizeof *s);
        if (!s)
            return NULL;
        sim->strikes = s;
        sim->cap_strikes = cap;
    }
    GroundStrike *g = &sim->strikes[sim->n_strikes++];
    memset(g, 0, sizeof *g);
    return g;
}

/* The nozzles of wing w of beam k (every nozzle set on the beam; a nozzle at
 * y >= 0 is on the left wing): each `height_offset` along the carrier's up axis
 * (made square to the line) from the point of the line at its lateral position,
 * as analysis/deposit_track.c places them. line: the wing root then the line's
 * points, n of them. Writes up to max points and their distances from the
 * boom's centre; returns how many. */
static int nozzle_points(const Sim *sim, int k, int w, const double *line, int n, double *out, double *along,
                         int max)
{
    const Model *model = sim->model;
    const BeamDef *beam = &model->beams[k];
    double pos[3], R[9];
    sim_body_pose(sim, beam->body, pos, R);
    const double up[3] = {R[2], R[5], R[8]};
    int m = 0;
    for (int s = 0; s < model->n_nozzle_sets; s++) {
        const NozzleSetDef *set = &model->nozzle_sets[s];
        if (set->beam != k)
            continue;
        for (int i = 0; i < set->count && m < max; i++) {
            double y = (i - 0.5 * (set->count - 1)) * set->spacing; /* m, + left */
            if ((w == 0) != (y >= 0))
                continue;
            /* the line's point |y| - r from the root (before the root: the first
               piece's line, which is the carrier's) */
            double a = fabs(y) - beam->root_half_width, run = 0;
            int seg = 0;
            double len = 0;
            for (seg = 0; seg < n - 1; seg++) {
                const double *p0 = line + 3 * seg, *p1 = p0 + 3;
                len = sqrt((p1[0] - p0[0]) * (p1[0] - p0[0]) + (p1[1] - p0[1]) * (p1[1] - p0[1]) +
                           (p1[2] - p0[2]) * (p1[2] - p0[2]));
                if (!(len > 1e-12))
                    continue; /* the fast line's first point is the root itself */
                if (run + len >= a || seg == n - 2)
                    break;
                run += len;
            }
            if (n < 2 || !(len > 0))
                continue;
            const double *p0 = line + 3 * seg, *p1 = p0 + 3;
            double f = (a - run) / len, t[3], p[3], u[3], dot = 0, norm = 0;
            for (int c = 0; c < 3; c++) {
                t[c] = (p1[c] - p0[c]) / len;
                p[c] = p0[c] + f * (p1[c] - p0[c]);
                dot += up[c] * t[c];
            }
            for (int c = 0; c < 3; c++) {
                u[c] = up[c] - dot * t[c];
                norm += u[c] * u[c];
            }
            norm = sqrt(norm);
            for (int c = 0; c < 3; c++)
                out[3 * m + c] = p[c] + set->height_offset * u[c] / norm;
            along[m++] = fabs(y);
        }
    }
    return m;
}

void ground_strike_check(Sim *sim)
{
    const Model *model = sim->model;
    double h = model->step;
    double xyz[3 * MAX_POINTS], along_at[MAX_POINTS]; /* m, world; m from the boom's centre */
    int is_nozzle[MAX_POINTS];
    for (int k = 0; k < model->n_beams; k++) {
        BoomState *b = &sim->boom[k];
        const BeamDef *beam = &model->beams[k];
        for (int w = 0; w < 2; w++) {
            /* the wing root, then the line (segment ends or FEM nodes to the tip) */
            const double side = w == 0 ? 1 : -1;
            const double root0[3] = {beam->root[0], beam->root[1] + side * beam->root_half_width, beam->root[2]};
            sim_point_now(sim, beam->body, root0, xyz);
            int n = 1 + sim_beam_line(sim, k, w, xyz + 3, MAX_LINE - 1);
            along_at[0] = beam->root_half_width;
            for (int i = 1; i < n; i++) {
                const double *q = xyz + 3 * i, *o = q - 3;
                along_at[i] = along_at[i - 1] + sqrt((q[0] - o[0]) * (q[0] - o[0]) + (q[1] - o[1]) * (q[1] - o[1]) +
                                                     (q[2] - o[2]) * (q[2] - o[2]));
            }
            /* the fast line starts at the root itself: keep one of the two */
            int first_pt = n > 1 && along_at[1] - along_at[0] < 1e-12 ? 1 : 0;
            for (int i = 0; i < n; i++)
                is_nozzle[i] = 0;
            int nn = nozzle_points(sim, k, w, xyz, n, xyz + 3 * n, along_at + n, MAX_POINTS - n);
            for (int i = n; i < n + nn; i++)
                is_nozzle[i] = 1;
            n += nn;
            if (n > b->strike_n[w]) {
                double *p = realloc(b->strike_prev[w], (size_t)n * sizeof *p);
                if (!p)
                    continue;
                for (int i = b->strike_n[w]; i < n; i++)
                    p[i] = -INFINITY; /* unknown: above */
                b->strike_prev[w] = p;
                b->strike_n[w] = n;
            }
            double *prev = b->strike_prev[w];
            double deepest = -INFINITY, first_tau = 2;
            double f_along = 0, f_speed = 0, f_x = 0, f_y = 0, f_z = 0, f_depth = 0; /* the first point in */
            int first = -1;
            for (int i = first_pt; i < n; i++) {
                const double *q = xyz + 3 * i;
                double depth = model_ground_height(model, sim_track_distance_at(sim, q[0]), q[1]) - q[2]; /* m */
                deepest = fmax(deepest, depth);
                if (depth > 0 && !(prev[i] > 0)) {
                    /* the fraction of the step at which it crossed */
                    double tau = isfinite(prev[i]) && depth > prev[i] ? -prev[i] / (depth - prev[i]) : 1;
                    if (tau < first_tau || (tau == first_tau && depth > f_depth)) {
                        f_depth = depth;
                        first_tau = tau;
                        first = i;
                        f_along = along_at[i];
                        f_speed = isfinite(prev[i]) ? (depth - prev[i]) / h : 0;
                        f_x = q[0];
                        f_y = q[1];
                        f_z = q[2] + depth;
                    }
                }
                prev[i] = depth;
            }
            int open = b->strike_open[w] - 1;
            if (open < 0 && deepest > 0 && first >= 0) {
                GroundStrike *g = new_strike(sim);
                if (!g)
                    continue;
                g->t = sim->t - h + first_tau * h;
                g->beam = k;
                g->wing = w;
                g->nozzle = is_nozzle[first];
                g->along = f_along;
                g->speed = f_speed;
                g->x = f_x;
                g->y = f_y;
                g->z = f_z;
                g->depth = deepest;
                g->t_end = sim->t;
                b->strike_open[w] = sim->n_strikes; /* index + 1 */
            } else if (open >= 0) {
                GroundStrike *g = &sim->strikes[open];
                g->depth = fmax(g->depth, deepest);
                g->t_end = sim->t;
                if (!(deepest > 0))
                    b->strike_open[w] = 0;
            }
        }
    }
}

/* The skids (beams[].skids): at each of the points `at` along both wings (the
 * tips unless told) a contact `reach` below the boom's line; below the ground
 * it is pushed up by N = k d + c d' (d the penetration, never pulling) and
 * dragged by Coulomb friction mu N against its velocity over the ground
 * (smoothed over 0.01 m/s). The ground of a track test moves under the machine
 * at the test's speed. The force acts at the boom's point like a release force
 * on a tip (boom_dynamics.c): on the boom's deformation through the point's map
 * and on its carrier (the fast path), or on the segment the point is on (the
 * all-in-ODE reference). Explicit in the point's motion: stable while
 * h sqrt(k / m) is small for the mass m the point carries (4e5 N/m on an 18 m
 * boom's tip: h omega about 0.2). */
void skid_forces(Sim *sim, int k)
{
    const Model *model = sim->model;
    const BeamDef *beam = &model->beams[k];
    BoomState *b = &sim->boom[k];
    const double h = model->step;
    if (!beam->has_skids)
        return;
    for (int w = 0; w < 2; w++)
        for (int j = 0; j < beam->n_skids; j++) {
            double *F = b->skid_force[w][j];
            F[0] = F[1] = F[2] = 0;
            double pos[3];
            boom_point_world(sim, k, &b->skid_point[w][j], pos);
            double gap =
                pos[2] - beam->skid_reach - model_ground_height(model, sim_track_distance_at(sim, pos[0]), pos[1]);
            double v[3] = {0, 0, 0}, gap_rate = 0;
            const double ground_vx = model->test.kind == TEST_TRACK && !sim->settling ? -model->test.speed : 0; /* m/s */
            if (b->skid_have_prev[w][j]) {
                for (int c = 0; c < 3; c++)
                    v[c] = (pos[c] - b->skid_prev_pos[w][j][c]) / h;
                v[0] -= ground_vx;
                gap_rate = (gap - b->skid_prev_gap[w][j]) / h;
            }
            b->skid_prev_gap[w][j] = gap;
            v3_copy(b->skid_prev_pos[w][j], pos);
            b->skid_have_prev[w][j] = 1;
            if (gap >= 0)
                continue;
            double N = -beam->skid_stiffness * gap - beam->skid_damping * gap_rate; /* N */
            if (!(N > 0))
                continue;
            double vt = sqrt(v[0] * v[0] + v[1] * v[1]), f = beam->skid_friction * N / sqrt(vt * vt + 1e-4);
            F[0] = -f * v[0];
            F[1] = -f * v[1];
            F[2] = N;
        }
}

int sim_n_ground_strikes(const Sim *sim) { return sim->n_strikes; }
const GroundStrike *sim_ground_strikes(const Sim *sim) { return sim->strikes; }
void sim_watch_ground(Sim *sim, int on) { sim->watch_ground = on != 0; }
