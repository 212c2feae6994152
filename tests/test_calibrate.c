/* test_calibrate.c — fitting scene values by re-simulating a recording:
 * a damper and the release amplitude recovered from a synthetic release test
 * (with its shift and offset), a sensor gain whose Gauss-Newton uncertainty
 * has a closed form, a test driven by a recorded force, and the command's
 * calibrated.json reproducing the fit. The damper's fit again by Levenberg-Marquardt
 * steps (diagnose's method), its Jacobians' columns in one process and in two: the
 * same truth recovered, in fewer simulations than BOBYQA's, and the two the same
 * (a child's column is the same simulation). */
#include "identify/calibrate.h"
#include "check.h"
#include "identify/synth.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#define SCENE "tests/scenes/oscillator_release.json"

static char dir[64];

/* writes a synthetic recording of truth_json to DIR/name.csv */
static const char *synth_file(const char *scene, const char *name, const char *truth_json)
{
    static char path[256];
    snprintf(path, sizeof path, "%s/%s.csv", dir, name);
    SynthSpec spec;
    CsvTable t;
    BsError err = {0, ""};
    int rc = synth_spec_parse(truth_json, name, &spec, &err);
    if (!rc)
        rc = synth_make(scene, NULL, 0, &spec, &t, NULL, &err);
    if (!rc)
        rc = csv_write(path, &t, &err);
    if (rc)
        FAILF("FAIL synth %s: %s\n", name, err.message);
    csv_free(&t);
    synth_spec_free(&spec);
    return path;
}

static int setup(const char *scene, const char *rec, const char *const *drives, int n_drives,
                 CalSetup *s)
{
    CalSetupOptions o;
    memset(&o, 0, sizeof o);
    o.scene_path = scene;
    o.rec_path = rec;
    o.drives = drives;
    o.n_drives = n_drives;
    o.max_shift = 0.02;
    BsError err = {0, ""};
    int rc = calibrate_setup(&o, s, &err);
    if (rc)
        FAILF("FAIL setup %s: %s\n", rec, err.message);
    return rc;
}

int main(void)
{
    snprintf(dir, sizeof dir, "/tmp/boomsim_calibrate_XXXXXX");
    if (!mkdtemp(dir)) {
        FAILF("FAIL mkdtemp\n");
        return 0;
    }
    BsError err = {0, ""};

    /* 1. a damper 0.8 N s/m where the scene has 0.5, the release 7 % stronger */
    const char *rec = synth_file(SCENE, "damper", "{\"set\": {\"force_elements[1].damping\": 0.8},"
                                 " \"sensors\": [\"lvdt\"], \"noise\": {\"lvdt\": 5e-5},"
                                 " \"offset\": {\"lvdt\": 0.0013}, \"time_shift\": 0.0031,"
                                 " \"release_scale\": 1.07, \"seed\": 3}");
    CalSetup s;
    if (setup(SCENE, rec, NULL, 0, &s))
        return 0;
    CalParam p[2];
    int rc = calibrate_param_parse(&s, "force_elements[1].damping", &p[0], &err) ||
             calibrate_param_parse(&s, "test.force", &p[1], &err);
    CHECK("parameters parsed", rc == 0 && p[0].kind == CAL_SCENE && p[0].log && p[0].start == 0.5 &&
          p[0].lo == 0.05 && p[0].hi == 5 && p[1].kind == CAL_SCENE_SCALE && p[1].base[0] == 4,
          "%s", err.message);
    CalResult r;
    rc = calibrate_fit(&s.problem, p, 2, &r, &err);
    CHECK("damper fit runs", rc == BS_OK, "%s", err.message);
    if (rc == BS_OK) {
        CHECK_REL("damping recovered (truth 0.8)", p[0].value, 0.8, 0.01);
        CHECK("damping within 4 sigma of the truth", fabs(p[0].value - 0.8) < 4 * p[0].sigma + 1e-12,
              "%.6g +- %.3g", p[0].value, p[0].sigma);
        CHECK_REL("release scale recovered (truth 1.07)", p[1].value, 1.07, 0.005);
        CHECK_ABS("time shift recovered (truth 3.1 ms)", r.after.shift, 0.0031, 2e-4);
        CHECK_ABS("offset recovered (truth 1.3 mm)", r.after.offset[0], 0.0013, 2e-5);
        CHECK_REL("error after = the noise (0.05 mm)", r.after.rms_err[0], 5e-5, 0.1);
        CHECK("error before well above the noise", r.before.rms_err[0] > 10 * 5e-5, "%.3g m",
              r.before.rms_err[0]);
        CHECK("BIC falls", r.bic < r.bic_before, "%.6g -> %.6g", r.bic_before, r.bic);
    }
    int bobyqa_sims = r.n_evals;
    cal_result_free(&r);
    double lm_value[2][2] = {{0}}, lm_sigma[2] = {0};
    for (int jobs = 1; jobs <= 2; jobs++) {
        CalProblem q = s.problem;
        q.method = CAL_LEVENBERG_MARQUARDT;
        q.jobs = jobs;
        p[0].start = 0.5;
        p[1].start = 1;
        rc = calibrate_fit(&q, p, 2, &r, &err);
        char name[160];
        snprintf(name, sizeof name, "Levenberg-Marquardt, %d process%s: the fit runs", jobs, jobs > 1 ? "es" : "");
        CHECK(name, rc == BS_OK, "%s", err.message);
        if (rc == BS_OK) {
            snprintf(name, sizeof name, "Levenberg-Marquardt, %d process%s: damping recovered (truth 0.8)", jobs,
                     jobs > 1 ? "es" : "");
            CHECK_REL(name, p[0].value, 0.8, 0.01);
            snprintf(name, sizeof name, "Levenberg-Marquardt, %d process%s: release scale recovered (truth 1.07)",
                     jobs, jobs > 1 ? "es" : "");
            CHECK_REL(name, p[1].value, 1.07, 0.005);
            snprintf(name, sizeof name, "Levenberg-Marquardt, %d process%s: fewer simulations than BOBYQA's %d",
                     jobs, jobs > 1 ? "es" : "", bobyqa_sims);
            CHECK(name, r.n_evals < bobyqa_sims, "%d", r.n_evals);
            lm_value[jobs - 1][0] = p[0].value;
            lm_value[jobs - 1][1] = p[1].value;
            lm_sigma[jobs - 1] = p[0].sigma;
        }
        cal_result_free(&r);
    }
    CHECK_REL("Levenberg-Marquardt: the damping the same in two processes as in one", lm_value[1][0],
              lm_value[0][0], 1e-6);
    CHECK_REL("Levenberg-Marquardt: the release scale the same in two processes as in one", lm_value[1][1],
              lm_value[0][1], 1e-6);
    CHECK_REL("Levenberg-Marquardt: the damping's sigma the same in two processes as in one", lm_sigma[1],
              lm_sigma[0], 1e-3);

    /* 2. a sensor gain: linear in the gain, so Gauss-Newton's sigma is exact:
       sigma_g = sigma_noise / sqrt(sum (z - mean z)^2) with z the noiseless signal */
    calibrate_setup_free(&s);
    rec = synth_file(SCENE, "gain", "{\"sensors\": [\"lvdt\"], \"noise\": {\"lvdt\": 1e-4}, \"seed\": 8}");
    if (setup(SCENE, rec, NULL, 0, &s))
        return 0;
    CalParam g;
    rc = calibrate_param_parse(&s, "gain:lvdt", &g, &err);
    CHECK("gain parameter parsed", rc == 0 && g.kind == CAL_SENSOR_GAIN && g.start == 1, "%s", err.message);
    CalProblem q = s.problem;
    q.max_shift = 0; /* no shift: the truth is the scene itself */
    rc = calibrate_fit(&q, &g, 1, &r, &err);
    CHECK("gain fit runs", rc == BS_OK, "%s", err.message);
    if (rc == BS_OK) {
        /* the noiseless prediction at gain 1 is before.pred minus its offset */
        double mean = 0, ss = 0;
        int n = s.rec.n;
        for (int i = 0; i < n; i++)
            mean += r.before.pred[i];
        mean /= n;
        for (int i = 0; i < n; i++)
            ss += (r.before.pred[i] - mean) * (r.before.pred[i] - mean);
        double expect = 1e-4 / sqrt(ss);
        CHECK_REL("gain sigma = sigma_noise / sqrt(sum (z - mean z)^2)", g.sigma, expect, 0.05);
        CHECK("gain within 4 sigma of 1", fabs(g.value - 1) < 4 * g.sigma, "%.6g +- %.3g", g.value, g.sigma);
    }
    cal_result_free(&r);
    calibrate_setup_free(&s);

    /* 3. a test driven by its recorded force (the oscillator scene's input) */
    rec = synth_file("scenes/oscillator.json", "driven", "{\"set\": {\"force_elements[1].damping\": 3},"
                     " \"sensors\": [\"position\"], \"inputs\": [\"drive\"], \"noise\": {\"position\": 1e-5},"
                     " \"seed\": 4}");
    const char *drive[] = {"drive=drive"};
    if (setup("scenes/oscillator.json", rec, drive, 1, &s))
        return 0;
    CHECK("the drive column is noted", strstr(s.rec.note, "column 'drive' drives an input") != NULL,
          "%s", s.rec.note);
    CalParam c;
    rc = calibrate_param_parse(&s, "force_elements[1].damping", &c, &err);
    rc = rc || calibrate_fit(&s.problem, &c, 1, &r, &err);
    CHECK("driven fit runs", rc == BS_OK, "%s", err.message);
    if (rc == BS_OK)
        CHECK_REL("driven: damping recovered (truth 3, scene 2)", c.value, 3, 0.02);
    cal_result_free(&r);
    calibrate_setup_free(&s);

    /* 4. the command: calibrated.json runs and reproduces the fit */
    const char *bin = getenv("BOOMSIM_BIN") ? getenv("BOOMSIM_BIN") : "build/boomsim";
    char cmd[2048], path[512];
    snprintf(path, sizeof path, "%s/damper.csv", dir);
    snprintf(cmd, sizeof cmd, "%s calibrate %s %s --fit force_elements[1].damping --fit test.force "
             "-o %s/out --quiet", bin, SCENE, path, dir);
    int st = system(cmd);
    CHECK("boomsim calibrate exits 0", WIFEXITED(st) && WEXITSTATUS(st) == 0, "status %d", st);
    snprintf(path, sizeof path, "%s/out/calibrated.json", dir);
    snprintf(cmd, sizeof cmd, "%s/damper.csv", dir);
    if (setup(path, cmd, NULL, 0, &s) == 0) {
        CalEval e;
        rc = calibrate_eval(&s.problem, NULL, 0, NULL, 0, NULL, &e, &err);
        CHECK("calibrated.json reproduces the fit: error = the noise", rc == BS_OK &&
              fabs(e.rms_err[0] - 5e-5) < 0.1 * 5e-5, "rms error %.4g m (%s)", e.rms_err[0], err.message);
        cal_eval_free(&e);
        calibrate_setup_free(&s);
    }
    snprintf(cmd, sizeof cmd, "%s calibrate %s %s/damper.csv --fit force_elements[9].damping -o %s/bad "
             "--quiet 2> /dev/null", bin, SCENE, dir, dir);
    st = system(cmd);
    snprintf(path, sizeof path, "%s/bad", dir);
    CHECK("a path that does not exist: exit 2, nothing written", WIFEXITED(st) && WEXITSTATUS(st) == 2 &&
          access(path, F_OK) != 0, "status %d", st);

    snprintf(cmd, sizeof cmd, "rm -rf %s", dir);
    if (system(cmd) != 0)
        printf("note: could not remove %s\n", dir);
    return check_exit_code();
}
