/* test_diagnose_two.c — two effects the scene lacks at once, Coulomb friction
 * at the damper and a hardening cubic spring, in the one-degree-of-freedom
 * release test with noise: diagnose must find both (one round each), each
 * within 15 % of the truth, cut the RMS error at least threefold and leave the
 * noise (0.05 mm, within 10 %: the joint refit of round 2 converges). The report's
 * table shows round 1's candidates, then round 2's, and the first effect with its
 * round-1 value and the value the second round refitted it to (both files). */
#include <math.h>

#include "diagnose_testlib.h"

#define SCENE "tests/scenes/oscillator_release.json"
#define FC 0.02
#define C3 8e5

int main(void)
{
    test_dir_make();
    const char *sets[] = {"step=0.002", "output_rate=500", NULL};
    const char *rec = make_recording(SCENE, sets, "rig",
        "{\"set\": {\"force_elements[0]\": {\"name\": \"spring\", \"type\": \"polynomial_spring\","
        " \"joint\": \"rail\", \"coefficients\": [400, 0, 8e5]}},"
        " \"add_force_elements\": [{\"name\": \"rail_friction\", \"type\": \"coulomb\", \"joint\": \"rail\","
        " \"friction_force\": 0.02}], \"sensors\": [\"lvdt\"], \"noise\": {\"lvdt\": 5e-5},"
        " \"offset\": {\"lvdt\": 0.0009}, \"time_shift\": 0.0022, \"release_scale\": 1.03, \"seed\": 11}");
    DiagnoseOptions opt = diagnose_options_default();
    opt.max_evals = 40; /* the joint refit of the spring's level, c3 and the friction (24 stopped at 0.029 N) */
    CalSetup s;
    DiagnoseResult r;
    run_diagnose(SCENE, sets, rec, NULL, 0, 0, 0, 0.02, &opt, &s, &r);
    double fc = 0, c3 = 0;
    const DiagCandidate *a = found_kind(&r, "coulomb", &fc), *b = found_kind(&r, "cubic_stiffness", &c3);
    CHECK("both found: Coulomb friction and the cubic term", r.n_found == 2 && a && b, "%d found: %s, %s",
          r.n_found, r.n_found > 0 ? kind_of(&r.cand[r.found[0]]) : "", r.n_found > 1 ? kind_of(&r.cand[r.found[1]]) : "");
    if (a)
        CHECK_REL("friction force within 15 % (refitted jointly)", fc, FC, 0.15);
    if (b)
        CHECK_REL("c3 within 15 % (refitted jointly)", c3, C3, 0.15);
    double before = r.baseline.rms_err[0], after = r.final.rms_err[0];
    CHECK("the RMS error falls at least threefold", before >= 3 * after, "%.4g m -> %.4g m (%.1f x)", before,
          after, before / after);
    CHECK_REL("after: the error at the noise (0.05 mm) within 10 %: the joint refit converged", after, 5e-5, 0.1);
    /* the table, round by round: round 1's rows before round 2's, and the first effect
       with its round-1 value and the value the second round refitted it to */
    char *text = diagnose_report_text(&s, &r);
    const char *h1 = text ? strstr(text, "round 1, on the scene as it is") : NULL;
    const char *h2 = text ? strstr(text, "round 2, on top of what round 1 found") : NULL;
    CHECK("the table shows round 1, then round 2", h1 && h2 && h1 < h2, "%s", text ? "" : "(no report)");
    if (r.n_found == 2 && text) {
        const DiagCandidate *d = &r.cand[r.found[0]];
        char want[160];
        snprintf(want, sizeof want, "refitted with the later rounds' findings: %.4g", r.found_value[0]);
        CHECK("the first effect's row gives its round-1 value and its final one", d->round == 1 &&
              strstr(text, want) != NULL && strstr(text, want) < h2, "round-1 value %.4g, final %.4g", d->value,
              r.found_value[0]);
        cJSON *j = diagnose_report_json(&s, &r);
        const cJSON *c;
        double final_json = NAN;
        cJSON_ArrayForEach(c, cJSON_GetObjectItem(j, "candidates"))
        {
            if (cJSON_IsTrue(cJSON_GetObjectItem(c, "found")) && cJSON_GetObjectItem(c, "round")->valueint == 1 &&
                cJSON_GetObjectItem(c, "final_value"))
                final_json = cJSON_GetObjectItem(c, "final_value")->valuedouble;
        }
        CHECK("report.json gives that final value", final_json == r.found_value[0], "%.6g", final_json);
        cJSON_Delete(j);
    }
    free(text);
    diagnose_result_free(&r);
    calibrate_setup_free(&s);
    test_dir_remove();
    return check_exit_code();
}
