/* help.c — per-command help (`boomsim help CMD`, `boomsim CMD --help`) and the
 * "did you mean" of a misspelled option. */
#include <stdio.h>
#include <string.h>

#include "commands.h"

typedef struct CommandHelp {
    const char *name;
    const char *text;           /* the usage and every option */
    const char *const *options; /* NULL-terminated, for suggestions */
} CommandHelp;

#define COMMON "  -o, --out DIR       output folder\n" \
               "  --set PATH=VALUE    override a scene value by its JSON path (repeatable),\n" \
               "                      e.g. --set beams[0].segments=8 (docs/scene.md)\n" \
               "  -q, --quiet         print only errors\n"

static const char *const RUN_OPTS[] = {"--out", "-o", "--set", "--quiet", "-q", "--no-analyze",
                                       "--deposit", "--cell", "--margin", "--criterion",
                                       "--help", NULL};
static const char *const DEPOSIT_OPTS[] = {"--cell", "--margin", "--criterion", "--quiet", "-q",
                                           "--help", NULL};
static const char *const ANALYZE_OPTS[] = {"--help", NULL};
static const char *const RENDER_OPTS[] = {
    "--output", "-o", "--fps", "--size", "--camera", "--camera-pos", "--camera-target", "--fov",
    "--from", "--to", "--frame", "--video", "--exaggerate", "--terrain-exaggerate", "--trail",
    "--ghost", "--ghost-set", "--side-by-side", "--set", "--aa", "--png-level", "--no-overlay",
    "--no-png", "--help", NULL};
static const char *const MODES_OPTS[] = {"--out", "-o", "--set", "--quiet", "-q", "--count",
                                         "--export-ccx", "--no-mounted", "--mounted-force",
                                         "--mounted-duration", "--help", NULL};
static const char *const COMPARE_OPTS[] = {"--out", "-o", "--set", "--quiet", "-q", "--segments",
                                           "--fem", "--tol", "--jobs", "--help", NULL};
static const char *const SYNTH_OPTS[] = {"--out", "-o", "--set", "--quiet", "-q", "--seed",
                                         "--noise", "--help", NULL};
static const char *const CALIBRATE_OPTS[] = {
    "--out", "-o", "--set", "--quiet", "-q", "--fit", "--target", "--sensor", "--drive", "--from",
    "--to", "--max-shift", "--max-evals", "--help", NULL};
static const char *const SWEEP_OPTS[] = {"--out", "-o", "--jobs", "-j", "--shard", "--resume",
                                         "--analyze", "--merge", "--quiet", "-q", "--help", NULL};
static const char *const REPORT_OPTS[] = {"--model-card", "--frames", "--help", NULL};
static const char *const DIAGNOSE_OPTS[] = {
    "--out", "-o", "--set", "--quiet", "-q", "--sensor", "--drive", "--from", "--to",
    "--max-shift", "--holdout", "--only", "--max-fits", "--rounds", "--no-plots", "--jobs",
    "--help", NULL};

static const char *const NEW_OPTS[] = {
    "-o", "--name", "--tractor-mass", "--wheelbase", "--track-width", "--front-tire-stiffness",
    "--rear-tire-stiffness", "--tire-damping", "--hitch-height", "--sprayer-mass", "--tank-volume",
    "--fill", "--span", "--mass-per-length", "--ei-horizontal", "--ei-vertical", "--tip-mass",
    "--nozzle-spacing", "--boom-height", "--upper-pivot-spacing", "--lower-pivot-spacing",
    "--link-length", "--lower-pivot-height", "--help", NULL};

static const CommandHelp HELP[] = {
    {"new",
     "usage: boomsim new sprayer -o FILE.json [options]\n"
     "Writes a complete scene for a tractor-mounted sprayer from its data-sheet dimensions\n"
     "(never over an existing file). Every option left out keeps the paper's machine's value,\n"
     "so without options it writes the default scene (docs/scene.md, docs/model.md). The scene\n"
     "is read as boomsim run reads it first: one the reader refuses is not written (exit 2).\n"
     "  -o FILE.json               the scene to write (required)\n"
     "  --name NAME                the scene's name\n"
     "  --tractor-mass KG          the tractor with its ballast (its inertia scaled with it)\n"
     "  --wheelbase M              front axle to rear axle\n"
     "  --track-width M            between the left and right tires' centres\n"
     "  --front-tire-stiffness N/M each front tire\n"
     "  --rear-tire-stiffness N/M  each rear side\n"
     "  --tire-damping NS/M        every tire\n"
     "  --hitch-height M           height of the sprayer body's centre of mass (1.3 m)\n"
     "  --sprayer-mass KG          dry: tank, chassis and the suspension's fixed frame\n"
     "  --tank-volume L            the tank (its length; radius 0.51 m kept)\n"
     "  --fill 0..1                the tank's liquid, a frozen mass (no sloshing)\n"
     "  --span M                   the boom, tip to tip (and its nozzle count)\n"
     "  --mass-per-length KG/M     the boom\n"
     "  --ei-horizontal NM2        the boom's fore-aft bending stiffness\n"
     "  --ei-vertical NM2          the boom's vertical bending stiffness\n"
     "  --tip-mass KG              at each tip\n"
     "  --nozzle-spacing M         the nozzles along the boom\n"
     "  --boom-height M            the boom's centre line above the ground (1.0 m): the\n"
     "                             suspension lifted with it, its geometry unchanged\n"
     "The suspension's trapezoid (A-form linkage; the oscillating frame and boom stay,\n"
     "the pivots move on their frames, the links and the frame damper's ends follow):\n"
     "  --upper-pivot-spacing M    between the upper pivots, on the movable frame (0.30 m);\n"
     "                             more than 0, less than the lower spacing\n"
     "  --lower-pivot-spacing M    between the lower pivots, on the oscillating frame (0.80 m)\n"
     "  --link-length M            each link, pivot to pivot (0.6042 m); more than half the\n"
     "                             spacings' difference\n"
     "  --lower-pivot-height M     the lower pivots above the boom's centre line (0.35 m), >= 0\n"
     "  The virtual roll centre, where the link lines cross, is h b/(b - a) above the lower\n"
     "  pivots (h = sqrt(L^2 - ((b - a)/2)^2)): 0.88 m on the paper's machine; it must lie\n"
     "  above the oscillating frame and boom's centre of mass.\n"
     "Booms of 12-48 m with their masses and stiffnesses: docs/model.md section 6.4.\n",
     NEW_OPTS},
    {"run",
     "usage: boomsim run [SCENE] [-o DIR] [--set PATH=VALUE ...] [--no-analyze] [--quiet]\n"
     "Simulates the scene's test from its static equilibrium and writes DIR/log.csv (time\n"
     "and every sensor, units in the header), DIR/summary.json, DIR/scene.json and\n"
     "DIR/analysis/ (default DIR: out/<scene name>).\n"
     COMMON
     "  --no-analyze        skip the spectra and plots of analysis/\n"
     "  --deposit           the spray deposit too, as boomsim deposit writes it\n"
     "                      (--cell M, --margin F, --criterion PCT: boomsim help deposit)\n"
     "Ctrl-C, SIGTERM and SIGHUP stop the run and keep the log up to there (marked partial).\n",
     RUN_OPTS},
    {"deposit",
     "usage: boomsim deposit RUNDIR [--cell M] [--margin F] [--criterion PCT]\n"
     "The spray deposit of a run's nozzles (its scene simulated again): deposit.csv,\n"
     "deposit.png, cv.csv, cv.png and the CVs in summary.json (docs/deposit.md). RUNDIR\n"
     "holds the scene.json that boomsim run wrote.\n",
     DEPOSIT_OPTS},
    {"analyze",
     "usage: boomsim analyze DIR\n"
     "Spectra, time plots, normal-distribution curves and peaks.json of a run folder\n"
     "(DIR/log.csv) into DIR/analysis/.\n",
     ANALYZE_OPTS},
    {"render",
     "usage: boomsim render [SCENE] -o DIR [options]\n"
     "Simulates the scene off-screen and writes DIR/frame_00001.png ... at the frame rate.\n"
     "  -o, --output DIR        output folder (with --frame, a name ending .png is the still)\n"
     "  --fps F                 frames per simulated second (30)\n"
     "  --size WxH              image size in pixels (1280x720)\n"
     "  --camera NAME           rear | top | side | three_quarter | follow_tip | follow_tip_right\n"
     "  --camera-pos X,Y,Z --camera-target X,Y,Z   a custom camera (m, world)\n"
     "  --fov DEG               vertical field of view\n"
     "  --from T0 --to T1       simulated time range, s\n"
     "  --frame T               one still at time T\n"
     "  --video FILE.mp4        also encode the frames with ffmpeg\n"
     "  --exaggerate K          boom deflection x K;  --terrain-exaggerate K  terrain x K\n"
     "  --trail S               the tip paths of the last S seconds\n"
     "  --ghost SCENE2 | --ghost-set P=V   a second run as a translucent ghost\n"
     "  --side-by-side          the second run in its own half of the frame\n"
     "  --set P=V               override for the main scene\n"
     "  --aa N, --png-level N, --no-overlay, --no-png   (render/render.h)\n",
     RENDER_OPTS},
    {"modes",
     "usage: boomsim modes [SCENE] [-o DIR] [--set ...] [--count N] [--export-ccx FILE.inp]\n"
     "                     [--no-mounted] [--mounted-force N] [--mounted-duration S]\n"
     "Natural frequencies and mode shapes of beams[0], clamped (DIR/modes.csv,\n"
     "mode_shapes.csv, modes.png) and mounted in the vehicle (release tests:\n"
     "mounted_spectra.png, mounted_records.csv); default DIR out/<scene>/modes.\n"
     COMMON
     "  --count N           modes to list\n"
     "  --export-ccx FILE   the boom wing as a CalculiX deck\n"
     "  --no-mounted        skip the release tests;  --mounted-force N, --mounted-duration S\n",
     MODES_OPTS},
    {"compare",
     "usage: boomsim compare [SCENE] [-o DIR] [--set ...] [--segments 1,2,4,8,16,32] [--fem 40]\n"
     "                       [--tol 2%] [--jobs J]\n"
     "The scene's test for the segmented boom at each N and the FEM: DIR/compare.csv,\n"
     "compare.png and a table (default DIR out/<scene>/compare).\n"
     COMMON
     "  --segments LIST     segments per wing to compare (N = 1 is the rigid boom)\n"
     "  --fem N             FEM elements per wing of the reference\n"
     "  --tol P%            the tolerance for the smallest N that agrees\n"
     "  --jobs J            runs at a time\n",
     COMPARE_OPTS},
    {"synth",
     "usage: boomsim synth [SCENE] TRUTH.json -o REC.csv [--seed S] [--noise SENSOR=SIGMA ...]\n"
     "A synthetic rig recording of a truth scene (docs/diagnose.md).\n"
     COMMON
     "  --seed S            the noise's seed;  --noise SENSOR=SIGMA  a channel's noise\n",
     SYNTH_OPTS},
    {"calibrate",
     "usage: boomsim calibrate [SCENE] REC.csv --fit PATH[=LO:HI] ... [--sensor NAME ...]\n"
     "         [--drive INPUT=COLUMN ...] [--from S] [--to S] [--max-shift S]\n"
     "         [--max-evals N] [--set PATH=VALUE ...] [-o DIR] [--quiet]\n"
     "       boomsim calibrate [SCENE] --target CHANNEL.STAT=VALUE[+-U] ... --fit PATH[=LO:HI] ...\n"
     "         [--from S] [--to S] [--max-evals N] [--set PATH=VALUE ...] [-o DIR] [--quiet]\n"
     "         (STAT: rms, sd, mean, min, max, band:F1-F2 in Hz)\n"
     "Fits scene values to a recording, or to statistics of channels; writes\n"
     "DIR/calibrated.json (docs/diagnose.md).\n",
     CALIBRATE_OPTS},
    {"sweep",
     "usage: boomsim sweep SWEEP.json [--jobs N] [--shard K/N] [--resume] [--analyze] [-o DIR]\n"
     "       boomsim sweep --merge DIR/shard-*-of-N.json -o DIR\n"
     "Design variants, each in its own process: DIR/results.csv, table3.md, ranking.csv,\n"
     "normal_curves.png (docs/sweep.md).\n"
     "  --jobs N     variants at a time (default: the CPUs, or SLURM_CPUS_PER_TASK)\n"
     "  --shard K/N  only the variants with index % N == K; --merge combines the shards\n"
     "  --resume     keep the finished variants and run the others\n"
     "  --analyze    also write each variant's analysis/\n"
     "Ctrl-C, SIGTERM and SIGHUP stop the sweep; --resume goes on from there.\n",
     SWEEP_OPTS},
    {"report",
     "usage: boomsim report DIR [--model-card FILE.md] [--frames N]\n"
     "One self-contained HTML page (DIR/report.html) of a run, sweep or comparison folder.\n",
     REPORT_OPTS},
    {"diagnose",
     "usage: boomsim diagnose [SCENE] REC.csv [--fit PATH[=LO:HI] ...] [--sensor NAME ...]\n"
     "         [--drive INPUT=COLUMN ...] [--from S] [--to S] [--max-shift S] [--max-evals N]\n"
     "         [--max-fits N] [--rounds N] [--only KIND,KIND] [--holdout N] [--jobs N]\n"
     "         [--set PATH=VALUE ...] [-o DIR] [--no-plots] [--quiet]\n"
     "Locates where a recording and the scene differ, names the missing physics and fits\n"
     "it: DIR/report.txt, report.json, calibrated.json and plots (docs/diagnose.md).\n"
     "  --fit PATH[=LO:HI]  a value fitted in the alignment and with every candidate\n"
     "  --max-evals N       simulations per candidate fit (default 60)\n"
     "  --max-fits N        candidates fitted a round, besides their sites' levels (default 2)\n"
     "  --rounds N          rounds, each looking for one more effect (default 2)\n"
     "  --only KIND,KIND    candidate kinds by name\n"
     "  --holdout N         the window in 4N blocks, every 4th held out of the fits (default 3)\n"
     "  --jobs N            fits at a time (default: the processors)\n",
     DIAGNOSE_OPTS},
};
enum { N_HELP = sizeof HELP / sizeof HELP[0] };

static const CommandHelp *find(const char *cmd)
{
    for (int i = 0; cmd && i < N_HELP; i++)
        if (!strcmp(HELP[i].name, cmd))
            return &HELP[i];
    return NULL;
}

int command_help(const char *cmd, FILE *f)
{
    const CommandHelp *h = find(cmd);
    if (!h)
        return 0;
    fputs(h->text, f);
    fputs("exit codes: 0 ok, 1 the run failed (diverged or interrupted), 2 bad input\n", f);
    return 1;
}

const char *command_nearest(const char *cmd)
{
    const char *names[N_HELP + 2];
    for (int i = 0; i < N_HELP; i++)
        names[i] = HELP[i].name;
    names[N_HELP] = "help";
    names[N_HELP + 1] = NULL;
    return scene_nearest_word(cmd, names);
}

void unknown_option(const char *cmd, const char *option)
{
    const CommandHelp *h = find(cmd);
    const char *near = h ? scene_nearest_word(option, h->options) : NULL;
    if (near)
        fprintf(stderr, "boomsim %s: unknown option '%s'; did you mean '%s'? (boomsim help %s "
                "lists the options)\n", cmd, option, near, cmd);
    else
        fprintf(stderr, "boomsim %s: unknown option '%s' (boomsim help %s lists the options)\n",
                cmd, option, cmd);
}
