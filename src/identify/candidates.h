/* candidates.h — the library of missing physics that diagnose tries.
 *
 * Each entry of the table (candidates.c) is one kind of effect: its name, the
 * physics in a line, its signature (what it looks like against the model, as
 * text and as a test on the measured signature), and a maker that, for one
 * site of the scene (a force element, a mirrored pair of them, a beam or a
 * recorded channel), returns the scene edits that add it (as --set overrides)
 * and its parameter with bounds — or says it does not apply there. Adding a
 * candidate is adding an entry.
 *
 * Parameter bounds are set from the site's own scale in the baseline run
 * (ElementStats): a friction force from the damper's RMS force, a quadratic
 * coefficient from its RMS force and speed, a cubic coefficient from the
 * spring's stiffness and largest deflection, a dead zone's gap from the
 * spring's largest deflection. */
#ifndef BOOMSIM_CANDIDATES_H
#define BOOMSIM_CANDIDATES_H

#include <cjson/cJSON.h>

#include "identify/calibrate.h"
#include "engine/model.h"
#include "identify/recording.h"

/* A force element in the baseline run. */
typedef struct ElementStats {
    double x_max;    /* m or rad: largest |elongation| (joint: |coordinate - rest|) */
    double v_rms;    /* m/s or rad/s: RMS rate */
    double t_rms;    /* N or N m: RMS tension about its mean */
    double t_max;    /* N or N m: largest |tension| */
} ElementStats;

/* What the recording shows against the baseline simulation. NAN when unknown. */
typedef struct Signature {
    int free_decay;          /* 1: the test is a free decay (release or free, no driving input) */
    int decay;               /* 1: free-decay curves were compared */
    double damping_excess;   /* mean of h_rec / h_sim - 1 over the common amplitudes */
    double damping_slope;    /* d ln(h_rec / h_sim) / d ln A: < 0 the excess grows as A falls */
    double freq_excess;      /* mean of f_rec / f_sim - 1 */
    double freq_slope;       /* d (f_rec / f_sim - 1) / d (A / A_max)^2 */
    double missing_peak;     /* Hz: the strongest peak of the recording's spectrum with no
                                simulation peak within 10 % (0: every one has its
                                counterpart) */
    double error_exponent;   /* slope of ln RMS(residual) against ln RMS(signal) over
                                windows: 0 noise or friction, 1 a level error, 2 quadratic,
                                3 cubic; the tests use it for driven tests only (in a free
                                decay a phase drift dominates the residual) */
} Signature;

/* The sign of an effect's test on a signature. */
enum { SIG_CONTRADICTS = -1, SIG_UNKNOWN = 0, SIG_CONSISTENT = 1 };

#define CAND_MAX_EDITS 4

/* One candidate at one site, ready to fit. */
typedef struct Candidate {
    int kind;                      /* index in the table */
    char where[200];               /* "parallel to frame_damper" */
    int n_edits;
    char *edits[CAND_MAX_EDITS];   /* overrides that add it (owned) */
    CalParam param;                /* its parameter (bounds, start = "absent" or current) */
    double probe;                  /* the value the screening simulates */
    double absent;                 /* the value at which the effect is absent (the baseline) */
    char unit[24];
    char adds[400];                /* what it adds, for the report */
    int site, partner;             /* its site: element, beam or channel index (partner: the
                                      mirrored element, -1 when none) */
    int level;                     /* 1: the candidate is a level (a scale) of its site */
} Candidate;

typedef struct CandidateContext {
    const cJSON *scene;            /* the scene as the baseline has it */
    const Model *model;            /* the same, loaded */
    const ElementStats *stats;     /* model->n_force_elements */
    const Recording *rec;
} CandidateContext;

typedef struct CandidateKind {
    const char *name;
    const char *physics;
    const char *signature;
    /* the test on a measured signature */
    int (*test)(const Signature *s);
    /* sites: force elements (site = element index, pairs by their first), beams, or channels */
    enum { SITE_ELEMENT, SITE_BEAM, SITE_CHANNEL } site;
    /* fills out for site; 0 when it does not apply there, -1 on error (err set) */
    int (*make)(const CandidateContext *ctx, int site, int partner, Candidate *out, BsError *err);
} CandidateKind;

extern const CandidateKind CANDIDATE_KINDS[];
extern const int N_CANDIDATE_KINDS;

/* Every candidate of the table at every site of the scene, into out (at most
 * max; owned: candidate_free each). Mirrored pairs of force elements (same law,
 * values and bodies, points mirrored in y) are one site. only (may be NULL)
 * keeps the kinds whose names it lists. Returns the count, or -1 (err). */
int candidates_enumerate(const CandidateContext *ctx, const char *const *only, int n_only,
                         Candidate *out, int max, BsError *err);
void candidate_free(Candidate *c);

/* The parameters a candidate competes with at its site, to be fitted together with
 * it: the levels (scales) of the elements attached as the element it sits beside or
 * changes, that one first — a damping term's: the dampers' and friction elements'
 * (not one of the law it adds); a spring's term's (a cubic term, a dead zone): its
 * spring's stiffness level, then the dampers' and friction elements' there. None
 * for a level itself, a beam or a sensor. Returns the count written to out (at most
 * max). */
int candidate_competitors(const CandidateContext *ctx, const Candidate *c, CalParam *out, int max);

/* The other element of force element i's mirrored pair, or -1. */
int candidate_partner(const Model *m, int i);

#endif
