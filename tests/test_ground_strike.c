/* Ground strikes and skids (issue 14).
 * - A rigid boom lowered at 0.1 m/s onto ground that slopes across the track
 *   (tests/scenes/boom_lowered.json) strikes once, with its left tip (9.0 m from
 *   the centre) at t = (1.0 - 0.18) / 0.1 = 8.2 s, at 0.1 m/s, and is 0.08 m deep
 *   when the run ends at 9 s: all from the geometry.
 * - End skids carry a freely sliding frame and its boom (tests/scenes/boom_on_skids.json):
 *   at rest each is pressed in by half the weight over its stiffness, so the tip
 *   rides at reach - W / 2k above the ground; the run strikes nothing (the
 *   skids' reach keeps the line 0.3 m up).
 * - The same lowered boom carrying 36 nozzles 0.5 m apart 0.3 m below its line:
 *   the outermost left nozzle (8.75 m out, ground 0.175 m up) strikes first, at
 *   t = (1.0 - 0.3 - 0.175) / 0.1 = 5.25 s, long before the line would (8.2 s);
 *   on the right, where the ground falls away from the centre, the innermost
 *   nozzle (0.25 m out, on the centre frame; ground -0.005 m) at 7.05 s.
 * - The same boom as 20 beam elements onto flat ground: its tips, sagged by
 *   w L^4 / 8 EI = 0.0615 m, strike first, at (1.0 - 0.0615) / 0.1 = 9.385 s.
 * - Skids at a point inside each wing (5.0 m from the centre, not the tips), on
 *   the sliding frame: each skid carries half the weight, so the boom's line at
 *   5.0 m rides at reach - W / 2k; the wings bend about the skids as
 *   Euler-Bernoulli cantilevers clamped to the frame (it slides but does not
 *   turn) under their weight, the tip masses and the skid's reaction W / 2, so
 *   the tips ride at that height plus the beam-theory difference of the tip's and
 *   the skid point's deflections (FEM within 1 %; the 8-segment chain, fast and
 *   all-in-ODE, within 3 % of that difference, and within 0.5 % of each other).
 * - The lowered boom's run again without the watch (RunOptions.skip_ground_watch, as a
 *   fit runs it): no strike recorded and every logged value the same to the bit, since
 *   the watch only reads the motion.
 * - The default scene over 10 s of its track never touches: no event, and its
 *   tips' lowest height is above the ground. */
#include "check.h"
#include "sim_testlib.h"

int main(void)
{
    Model m;
    RunResult r;
    load_scene("tests/scenes/boom_lowered.json", &m, NULL);
    run_in_memory(&m, &r);
    CHECK("lowered boom: one ground strike", r.n_strikes == 1, "%d", r.n_strikes);
    if (r.n_strikes >= 1) {
        const GroundStrike *g = &r.strikes[0];
        CHECK("lowered boom: the left wing strikes", g->wing == 0, "wing %d", g->wing);
        CHECK_ABS("lowered boom: strike time (s), (1.0 - 0.18 m) / 0.1 m/s", g->t, 8.2, 2e-3);
        CHECK_ABS("lowered boom: where along the boom (m from the centre), the left tip", g->along, 9.0, 1e-6);
        CHECK_REL("lowered boom: speed into the ground (m/s)", g->speed, 0.1, 0.01);
        CHECK_ABS("lowered boom: deepest at the run's end (m), 0.1 m/s x 0.8 s", g->depth, 0.08, 2e-4);
        CHECK_ABS("lowered boom: still in at the run's end (s)", g->t_end, 9.0, 1e-9);
    }
    {
        RunOptions unwatched = run_options_default();
        unwatched.skip_ground_watch = 1;
        RunResult u;
        BsError err = {0, ""};
        if (run_model(&m, &unwatched, &u, &err)) {
            FAILF("FAIL lowered boom without the ground watch: %s\n", err.message);
        } else {
            CHECK("lowered boom without the ground watch: no strike recorded", u.n_strikes == 0, "%d", u.n_strikes);
            size_t n = (size_t)r.n_samples * (1 + r.n_channels), differ = 0;
            if (u.n_samples == r.n_samples && u.n_channels == r.n_channels)
                for (size_t i = 0; i < n; i++)
                    differ += u.samples[i] != r.samples[i];
            CHECK("lowered boom without the ground watch: every logged value the same to the bit",
                  u.n_samples == r.n_samples && u.n_channels == r.n_channels && differ == 0,
                  "%d rows against %d, %zu values differ", u.n_samples, r.n_samples, differ);
            run_result_free(&u);
        }
    }
    run_result_free(&r);
    model_free(&m);

    load_scene("tests/scenes/boom_on_skids.json", &m, NULL);
    run_in_memory(&m, &r);
    double W = (100 + 2 * 8.6 * 7.0 + 2 * 2.0) * 9.81, k = 4e5, reach = 0.3; /* N, N/m, m */
    double delta = W / 2 / k;
    for (int w = 0; w < 2; w++) {
        const char *ch = w == 0 ? "tip_left_height" : "tip_right_height";
        const ChannelStats *s = &r.stats[channel_index(&r, ch)];
        char name[160];
        snprintf(name, sizeof name, "skids: %s at rest, reach - W / 2k = %.6f m (within 1 %% of the skid's %.2f mm)",
                 ch, reach - delta, 1e3 * delta);
        CHECK_ABS(name, s->mean, reach - delta, 0.01 * delta);
        snprintf(name, sizeof name, "skids: %s stays within the skid's static deflection over the run", ch);
        CHECK(name, s->min > reach - 2 * delta && s->max < reach, "min %.6f m, max %.6f m", s->min, s->max);
    }
    CHECK("skids: the boom on its skids strikes nothing", r.n_strikes == 0, "%d", r.n_strikes);
    run_result_free(&r);
    model_free(&m);

    const char *noz[] = {"nozzles=[{\"name\": \"row\", \"beam\": \"boom\", \"spacing\": 0.5, \"count\": 36, "
                         "\"height_offset\": -0.3, \"spray_angle\": 1.92, \"flow\": 1.3e-5}]",
                         NULL};
    load_scene("tests/scenes/boom_lowered.json", &m, noz);
    run_in_memory(&m, &r);
    CHECK("lowered boom with nozzles: two ground strikes, one each wing", r.n_strikes == 2, "%d", r.n_strikes);
    for (int i = 0; i < r.n_strikes && i < 2; i++) {
        const GroundStrike *g = &r.strikes[i];
        char name[160];
        double t = i == 0 ? 5.25 : 7.05, y = i == 0 ? 8.75 : 0.25; /* s, m */
        snprintf(name, sizeof name, "lowered boom with nozzles: strike %d is the %s wing's, by a nozzle", i + 1,
                 i == 0 ? "left" : "right");
        CHECK(name, g->wing == i && g->nozzle == 1, "wing %d, nozzle %d", g->wing, g->nozzle);
        snprintf(name, sizeof name, "lowered boom with nozzles: strike %d time (s), (0.7 %s m) / 0.1 m/s", i + 1,
                 i == 0 ? "- 0.175" : "+ 0.005");
        CHECK_ABS(name, g->t, t, 2e-3);
        snprintf(name, sizeof name, "lowered boom with nozzles: strike %d where (m from the centre), the %s nozzle",
                 i + 1, i == 0 ? "outermost" : "innermost");
        CHECK_ABS(name, g->along, y, 1e-9);
        snprintf(name, sizeof name, "lowered boom with nozzles: strike %d deepest at the run's end (m), 0.1 m/s x %.2f s",
                 i + 1, 9 - t);
        CHECK_ABS(name, g->depth, 0.1 * (9 - t), 2e-4);
    }
    run_result_free(&r);
    model_free(&m);

    /* the same boom as 20 beam elements lowered onto flat ground: its tips, sagged
       by w L^4 / 8 EI, touch first, at (1.0 - w L^4 / 8 EI) / 0.1 m/s */
    const char *flat[] = {"terrain={\"type\": \"flat\"}", "beams[0].model=\"fem\"", "beams[0].elements=20",
                          "test.duration=10", NULL};
    load_scene("tests/scenes/boom_lowered.json", &m, flat);
    run_in_memory(&m, &r);
    double sag = 7.0 * 9.81 * pow(8.6, 4) / (8 * 7.64e5), t_flat = (1.0 - sag) / 0.1; /* m, s */
    CHECK("flexible boom onto flat ground: one strike for each wing", r.n_strikes == 2, "%d", r.n_strikes);
    for (int i = 0; i < r.n_strikes && i < 2; i++) {
        const GroundStrike *g = &r.strikes[i];
        char name[160];
        snprintf(name, sizeof name, "flexible boom onto flat ground: a wing's tip strikes (m from the centre, along the "
                                    "sagged line)");
        CHECK_ABS(name, g->along, 9.0, 1e-3);
        snprintf(name, sizeof name, "flexible boom onto flat ground: at (1.0 - %.4f m sag) / 0.1 m/s (s)", sag);
        CHECK_ABS(name, g->t, t_flat, 0.01);
    }
    run_result_free(&r);
    model_free(&m);

    /* skids 5.0 m out on each wing: fast segments, the all-in-ODE chain, the FEM */
    const char *models[3][3] = {{"beams[0].segments=8", "beams[0].solver=\"fast\"", "fast segments 8"},
                                {"beams[0].segments=8", "beams[0].solver=\"ode\"", "all-in-ODE segments 8"},
                                {"beams[0].model=\"fem\"", "beams[0].elements=20", "FEM 20"}};
    const double at = 5.0, a_w = at - 0.4, L = 8.6, EI = 7.64e5, q = 7.0 * 9.81, Pt = 2.0 * 9.81; /* m, N m^2, N/m, N */
    const double Rk = W / 2;                                                                       /* N, each skid */
    /* deflection, up, of a cantilever clamped at 0 at x >= a_w */
    double up_L = Rk * a_w * a_w * (3 * L - a_w) / (6 * EI) - q * pow(L, 4) / (8 * EI) - Pt * pow(L, 3) / (3 * EI);
    double up_a = Rk * pow(a_w, 3) / (3 * EI) - q * a_w * a_w * (6 * L * L - 4 * L * a_w + a_w * a_w) / (24 * EI) -
                  Pt * a_w * a_w * (3 * L - a_w) / (6 * EI);
    double rise = up_L - up_a, tips[3] = {0, 0, 0}; /* m, the tip above the skid's point of the line */
    for (int mi = 0; mi < 3; mi++) {
        const char *sk[] = {"beams[0].skids.at=[5.0]", models[mi][0], models[mi][1], NULL};
        load_scene("tests/scenes/boom_on_skids.json", &m, sk);
        Sim *sim = NULL;
        BsError err = {0, ""};
        if (sim_create(&m, &sim, &err)) {
            FAILF("FAIL skids at 5.0 m, %s: %s\n", models[mi][2], err.message);
            model_free(&m);
            continue;
        }
        for (int i = 0; i < 1000; i++)
            if (sim_step(sim, &err)) {
                FAILF("FAIL skids at 5.0 m, %s: %s\n", models[mi][2], err.message);
                break;
            }
        for (int w = 0; w < 2; w++) {
            double line[3 * 256], tip[3];
            int n = sim_beam_line(sim, 0, w, line, 256);
            sim_beam_tip(sim, 0, w, tip);
            /* the line's height 5.0 m out: between the two points that bound it */
            double z = NAN;
            for (int i = 0; i + 1 < n; i++) {
                double y0 = fabs(line[3 * i + 1]), y1 = fabs(line[3 * i + 4]);
                if (y0 <= at && at <= y1 && y1 > y0)
                    z = line[3 * i + 2] + (at - y0) / (y1 - y0) * (line[3 * i + 5] - line[3 * i + 2]);
            }
            char name[200];
            snprintf(name, sizeof name, "skids at 5.0 m, %s, %s wing: the line there at reach - W / 2k (m)",
                     models[mi][2], w == 0 ? "left" : "right");
            CHECK_ABS(name, z, reach - delta, 0.01 * delta);
            snprintf(name, sizeof name,
                     "skids at 5.0 m, %s, %s wing: tip above that point (m), Euler-Bernoulli %.5f m", models[mi][2],
                     w == 0 ? "left" : "right", rise);
            CHECK_ABS(name, tip[2] - z, rise, (mi == 2 ? 0.01 : 0.03) * fabs(rise));
            if (w == 0)
                tips[mi] = tip[2] - z;
        }
        CHECK("skids at 5.0 m: nothing struck", sim_n_ground_strikes(sim) == 0, "%d", sim_n_ground_strikes(sim));
        sim_destroy(sim);
        model_free(&m);
    }
    CHECK_REL("skids at 5.0 m: tip above the skid's point, fast segments 8 vs the all-in-ODE chain", tips[0], tips[1],
              0.005);

    const char *sets[] = {"test.duration=10", NULL};
    load_scene(NULL, &m, sets);
    run_in_memory(&m, &r);
    double lowest = fmin(r.stats[channel_index(&r, "tip_left_height")].min, r.stats[channel_index(&r, "tip_right_height")].min);
    CHECK("default scene, 10 s of track: the tips stay above the ground", lowest > 0, "lowest %.4f m", lowest);
    CHECK("default scene, 10 s of track: no ground strike reported", r.n_strikes == 0, "%d", r.n_strikes);
    run_result_free(&r);
    model_free(&m);
    return check_exit_code();
}
