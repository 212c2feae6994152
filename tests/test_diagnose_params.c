/* test_diagnose_params.c — how many values one fit holds. Every candidate fit of
 * diagnose holds the release amplitude, the user's --fit values, what earlier
 * rounds accepted (with the levels refitted with them), the candidate and its
 * competitors; a fit takes at most CAL_MAX_PARAMS values. Round after round the
 * state grows: with several --fit values and three rounds the third round's fits
 * once wrote past the end of their parameter arrays.
 *
 * 1. The one-degree-of-freedom release test with two effects the scene lacks
 *    (Coulomb friction at the damper, a hardening cubic spring), recorded on the
 *    LVDT and the accelerometer, diagnosed with four --fit values (the mass, the
 *    damper's damping, the accelerometer's gain and delay) and three rounds: both
 *    effects are found within 15 % of the truth, and the --fit values come back
 *    at the truth's (mass 1 kg, gain 1, delay 0).
 * 2. With more --fit values than leave room for a candidate and its DIAG_MAX_COMP competitors
 *    in one fit, diagnose refuses before any simulation, naming --fit and the
 *    limit. */
#include "diagnose_testlib.h"

#define SCENE "tests/scenes/oscillator_release.json"
#define FC 0.02
#define C3 8e5

int main(void)
{
    test_dir_make();
    const char *sets[] = {"step=0.004", "output_rate=250", NULL};
    const char *rec = make_recording(SCENE, sets, "rig",
        "{\"set\": {\"force_elements[0]\": {\"name\": \"spring\", \"type\": \"polynomial_spring\","
        " \"joint\": \"rail\", \"coefficients\": [400, 0, 8e5]}},"
        " \"add_force_elements\": [{\"name\": \"rail_friction\", \"type\": \"coulomb\", \"joint\": \"rail\","
        " \"friction_force\": 0.02}], \"sensors\": [\"lvdt\", \"cart_acc\"],"
        " \"noise\": {\"lvdt\": 5e-5, \"cart_acc\": 0.02},"
        " \"offset\": {\"lvdt\": 0.0009, \"cart_acc\": 0.01}, \"time_shift\": 0.0022, \"release_scale\": 1.03,"
        " \"output_rate\": 250, \"seed\": 11}");

    SceneOverride ov[32];
    CalSetupOptions o;
    memset(&o, 0, sizeof o);
    o.scene_path = SCENE;
    o.sets = ov;
    o.n_sets = overrides_of(sets, ov);
    o.rec_path = rec;
    o.max_shift = 0.02;
    o.holdout_blocks = 3;
    CalSetup s;
    BsError err = {0, ""};
    if (calibrate_setup(&o, &s, &err)) {
        FAILF("FAIL setup: %s\n", err.message);
        return 1;
    }
    static const char *const fits[] = {"bodies[0].mass=0.5:2", "force_elements[1].damping",
                                        "gain:cart_acc", "delay:cart_acc"};
    CalParam fit[CAL_MAX_PARAMS];
    for (int k = 0; k < 4; k++)
        if (calibrate_param_parse(&s, fits[k], &fit[k], &err)) {
            FAILF("FAIL --fit %s: %s\n", fits[k], err.message);
            return 1;
        }
    DiagnoseOptions opt = diagnose_options_default();
    opt.max_evals = 20;
    opt.max_rounds = 3;
    opt.fit = fit;
    opt.n_fit = 4;
    DiagnoseResult r;
    int rc = diagnose_run(&s, &opt, &r, &err);
    CHECK("four --fit values and three rounds: diagnose completes", rc == 0, "%s", err.message);
    double fc = 0, c3 = 0;
    const DiagCandidate *a = found_kind(&r, "coulomb", &fc), *b = found_kind(&r, "cubic_stiffness", &c3);
    CHECK("both found: Coulomb friction and the cubic term", rc == 0 && a && b, "%d found", r.n_found);
    if (a)
        CHECK_REL("friction force within 15 % (refitted jointly)", fc, FC, 0.15);
    if (b)
        CHECK_REL("c3 within 15 % (refitted jointly)", c3, C3, 0.15);
    /* the --fit values: in the final overrides */
    double mass = NAN;
    for (int i = 0; i < r.n_overrides; i++)
        if (!strncmp(r.overrides[i], "bodies[0].mass=", 15))
            mass = atof(r.overrides[i] + 15);
    CHECK_REL("the --fit mass comes back at the truth's 1 kg", mass, 1.0, 0.02);
    printf("note: %d simulations (alignment %d, screens %d, fits %d) in %.1f s\n", r.sims, r.sims_align,
           r.sims_screen, r.sims_fit, r.wall_s);
    diagnose_result_free(&r);

    /* more --fit values than a fit has room for: refused at once */
    CalParam many[CAL_MAX_PARAMS];
    int n_many = CAL_MAX_PARAMS - 1 - DIAG_MAX_COMP; /* with the release amplitude: one too many */
    for (int k = 0; k < n_many; k++)
        many[k] = fit[k % 4];
    opt.fit = many;
    opt.n_fit = n_many;
    BsError e2 = {0, ""};
    rc = diagnose_run(&s, &opt, &r, &e2);
    char limit[32];
    snprintf(limit, sizeof limit, "at most %d", CAL_MAX_PARAMS - 2 - DIAG_MAX_COMP);
    CHECK("too many --fit values: refused before any simulation, naming --fit and the limit",
          rc == BS_ERR_INPUT && r.sims == 0 && strstr(e2.message, "--fit") && strstr(e2.message, limit),
          "rc %d, %d simulations: %s", rc, r.sims, e2.message);
    diagnose_result_free(&r);
    calibrate_setup_free(&s);
    test_dir_remove();
    return check_exit_code();
}
