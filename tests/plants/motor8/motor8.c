/*
 * Motor8: an 8 kg linear motor as an FMI 2.0 co-simulation FMU written by hand in C, a
 * plant this project did not derive from its physics crate (its names, mass, friction and
 * cogging all differ from ClmPlant's):
 *
 *   m dv/dt = F - Ffric(v) - Fcog(x),   dx/dt = v
 *   Ffric(v) = fv v + sign(v) (fc + (fs - fc) exp(-(v/vs)^2))          (v != 0)
 *   Fcog(x)  = cog_a1 sin(2 pi x / cog_pitch) + cog_a2 sin(4 pi x / cog_pitch + cog_phase2)
 *
 * Input F [N] held over each communication step; outputs x [m] and v [m/s].
 *
 * Integration of a step of any positive length h: ceil(h / max_substep) equal substeps,
 * each by classical RK4 with the sliding direction held, and rest treated exactly:
 *  - at rest (v == 0) the mover sticks while |F - Fcog(x)| <= fs; F is held and x does not
 *    move while stuck, so that decision holds for the rest of the step;
 *  - otherwise it slides in the direction of F - Fcog(x), where the dynamics are smooth;
 *  - a substep whose RK4 end velocity has the opposite sign of the sliding direction holds
 *    a velocity reversal: its instant is located by bisection on the RK4 solution, the
 *    state is put there with v = 0 exactly, and the rest of the substep continues from rest.
 *
 * Variants (compile defines, each with its own modelDescription):
 *  - MOTOR8_EXTRA_INPUT: a second Real input load_force [N] acting with F (a plant that
 *    needs an input besides the force);
 *  - MOTOR8_NO_REAL_OUTPUT: the position is an Integer output x_counts (1 um encoder
 *    counts) and there is no Real output at all.
 *
 * FMU states are not supported (canGetAndSetFMUstate = false): those functions log and
 * return fmi2Error.
 */
#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <string.h>

#include "../fmi2_types.h"
#define fmi2True 1
#define fmi2False 0
#define PI 3.14159265358979323846

#if defined(MOTOR8_EXTRA_INPUT)
#define GUID "{8a0c51e2-3b7d-4c11-9d2e-motor8-extra-input}"
#elif defined(MOTOR8_NO_REAL_OUTPUT)
#define GUID "{8a0c51e2-3b7d-4c11-9d2e-motor8-no-real-output}"
#else
#define GUID "{8a0c51e2-3b7d-4c11-9d2e-motor8-plant-0001}"
#endif

/* Real value references (the same in every variant; a variant leaves some out). */
enum {
    VR_F, VR_X, VR_V, VR_M, VR_FV, VR_FC, VR_FS, VR_VS,
    VR_COG_A1, VR_COG_A2, VR_COG_PITCH, VR_COG_PHASE2, VR_X0, VR_MAX_SUBSTEP, VR_LOAD_FORCE,
    NR
};
/* Integer value references. */
enum { VRI_X_COUNTS, NI };

typedef enum { INPUT, OUTPUT, PARAMETER } Role;
typedef struct {
    const char *name;
    Role role;
    double start;
} RealVar;

/* Names and start values; the modelDescription.xml beside this file says the same. */
static const RealVar REALS[NR] = {
    [VR_F] = {"F", INPUT, 0.0},
    [VR_X] = {"x", OUTPUT, 0.0},
    [VR_V] = {"v", OUTPUT, 0.0},
    [VR_M] = {"m", PARAMETER, 8.0},
    [VR_FV] = {"fv", PARAMETER, 12.0},
    [VR_FC] = {"fc", PARAMETER, 3.5},
    [VR_FS] = {"fs", PARAMETER, 5.0},
    [VR_VS] = {"vs", PARAMETER, 4e-3},
    [VR_COG_A1] = {"cog_a1", PARAMETER, 0.3},
    [VR_COG_A2] = {"cog_a2", PARAMETER, 0.1},
    [VR_COG_PITCH] = {"cog_pitch", PARAMETER, 0.016},
    [VR_COG_PHASE2] = {"cog_phase2", PARAMETER, 0.7},
    [VR_X0] = {"x0", PARAMETER, 0.0},
    [VR_MAX_SUBSTEP] = {"max_substep", PARAMETER, 1e-5},
    [VR_LOAD_FORCE] = {"load_force", INPUT, 0.0},
};

/* Whether this variant declares Real vr. */
static int declared(fmi2ValueReference vr) {
    if (vr >= NR) return 0;
#if defined(MOTOR8_EXTRA_INPUT)
    return 1;
#elif defined(MOTOR8_NO_REAL_OUTPUT)
    return vr != VR_X && vr != VR_V && vr != VR_LOAD_FORCE;
#else
    return vr != VR_LOAD_FORCE;
#endif
}

static int declared_integer(fmi2ValueReference vr) {
#if defined(MOTOR8_NO_REAL_OUTPUT)
    return vr == VRI_X_COUNTS;
#else
    (void)vr;
    return 0;
#endif
}

typedef enum { INSTANTIATED, INITIALIZATION, STEPPING, TERMINATED, FAILED } Phase;

typedef struct {
    fmi2CallbackFunctions cb;
    char name[128];
    int logging_on;
    Phase phase;
    double r[NR];
    double time;
    double dir; /* sliding direction, valid while r[VR_V] != 0 */
} Instance;

static void log_message(Instance *c, fmi2Status status, const char *category, const char *fmt, ...) {
    char msg[512];
    va_list ap;
    if (c->cb.logger == NULL) return;
    if (status == fmi2OK && !c->logging_on) return;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    /* The message goes through "%s": the logger's format string never holds user text. */
    c->cb.logger(c->cb.componentEnvironment, c->name, status, category, "%s", msg);
}

#define FAIL(c, ...) (log_message((c), fmi2Error, "logStatusError", __VA_ARGS__), fmi2Error)

static const char *phase_name(Phase p) {
    static const char *names[] = {"instantiated", "initialization mode", "stepping", "terminated", "error"};
    return names[p];
}

/* NULL-component guard and the call-state check of one function. */
#define CHECK(comp, fn, allowed)                                                                    \
    Instance *c = (Instance *)(comp);                                                               \
    if (c == NULL) return fmi2Error;                                                                \
    if (!((allowed) & (1 << c->phase)))                                                             \
        return FAIL(c, "%s: not allowed in state %s", fn, phase_name(c->phase));
#define IN(p) (1 << (p))
#define ANY (IN(INSTANTIATED) | IN(INITIALIZATION) | IN(STEPPING) | IN(TERMINATED) | IN(FAILED))

/* ------------------------------------------------------------------------ the model */

static double cogging(const Instance *c, double x) {
    const double k = 2.0 * PI / c->r[VR_COG_PITCH];
    return c->r[VR_COG_A1] * sin(k * x) + c->r[VR_COG_A2] * sin(2.0 * k * x + c->r[VR_COG_PHASE2]);
}

static double applied(const Instance *c) {
    return c->r[VR_F] + (declared(VR_LOAD_FORCE) ? c->r[VR_LOAD_FORCE] : 0.0);
}

/* Acceleration while sliding in direction dir. */
static double accel(const Instance *c, double x, double v, double force, double dir) {
    const double fc = c->r[VR_FC], fs = c->r[VR_FS], q = v / c->r[VR_VS];
    const double friction = c->r[VR_FV] * v + dir * (fc + (fs - fc) * exp(-q * q));
    return (force - friction - cogging(c, x)) / c->r[VR_M];
}

typedef struct {
    double x, v;
} State;

static State rk4(const Instance *c, State s, double force, double dir, double h) {
    const double a1 = accel(c, s.x, s.v, force, dir);
    const double v2 = s.v + 0.5 * h * a1;
    const double a2 = accel(c, s.x + 0.5 * h * s.v, v2, force, dir);
    const double v3 = s.v + 0.5 * h * a2;
    const double a3 = accel(c, s.x + 0.5 * h * v2, v3, force, dir);
    const double v4 = s.v + h * a3;
    const double a4 = accel(c, s.x + h * v3, v4, force, dir);
    State out = {s.x + h / 6.0 * (s.v + 2.0 * v2 + 2.0 * v3 + v4), s.v + h / 6.0 * (a1 + 2.0 * a2 + 2.0 * a3 + a4)};
    return out;
}

/* The instant in (0, len] at which the RK4 solution from s reaches v = 0 while sliding in
 * direction dir (its end velocity has the other sign): bisection to a relative 1e-15. */
static double time_to_rest(const Instance *c, State s, double force, double dir, double len) {
    double lo = 0.0, hi = len;
    for (int i = 0; i < 200 && hi - lo > 1e-15 * len; i++) {
        const double mid = 0.5 * (lo + hi);
        if (rk4(c, s, force, dir, mid).v * dir > 0.0) lo = mid;
        else hi = mid;
    }
    return hi;
}

/* Advances one substep of length len with the force held. Returns 1 when the mover is
 * stuck for the rest of the step. */
static int substep(Instance *c, double force, double len) {
    State s = {c->r[VR_X], c->r[VR_V]};
    double left = len;
    /* Each pass either ends the substep or ends at rest; a mover that comes to rest
     * either sticks or breaks away, and from rest it cannot reverse within a pass, so a
     * few passes always suffice. */
    for (int pass = 0; pass < 16 && left > 0.0; pass++) {
        const int from_rest = s.v == 0.0;
        if (from_rest) {
            const double net = force - cogging(c, s.x);
            if (fabs(net) <= c->r[VR_FS]) {
                c->r[VR_X] = s.x;
                c->r[VR_V] = 0.0;
                return 1;
            }
            c->dir = net > 0.0 ? 1.0 : -1.0;
        }
        const State next = rk4(c, s, force, c->dir, left);
        if (next.v * c->dir > 0.0) {
            s = next;
            left = 0.0;
        } else if (from_rest) {
            /* Broke away by a rounding error only: stays at rest. */
            break;
        } else {
            const double tau = time_to_rest(c, s, force, c->dir, left);
            s.x = rk4(c, s, force, c->dir, tau).x;
            s.v = 0.0;
            left -= tau;
        }
    }
    c->r[VR_X] = s.x;
    c->r[VR_V] = s.v;
    return 0;
}

/* More substeps than this in one step is refused rather than run for hours. */
#define MAX_SUBSTEPS_PER_STEP 1e9

static double substeps_for(const Instance *c, double h) {
    const double n = ceil(h / c->r[VR_MAX_SUBSTEP] * (1.0 - 1e-12));
    return n < 1.0 ? 1.0 : n;
}

static void advance(Instance *c, double h) {
    const double force = applied(c);
    const long substeps = (long)substeps_for(c, h);
    const double len = h / (double)substeps;
    for (long i = 0; i < substeps; i++) {
        if (substep(c, force, len)) return;
    }
}

/* The parameter rules; 0 and a logged reason when one is broken. */
static int valid_parameters(Instance *c) {
    for (int i = 0; i < NR; i++) {
        if (declared(i) && !isfinite(c->r[i])) {
            log_message(c, fmi2Error, "logStatusError", "fmi2ExitInitializationMode: %s = %g is not finite", REALS[i].name, c->r[i]);
            return 0;
        }
    }
    static const int positive[] = {VR_M, VR_VS, VR_COG_PITCH, VR_MAX_SUBSTEP};
    for (size_t i = 0; i < sizeof positive / sizeof positive[0]; i++) {
        if (!(c->r[positive[i]] > 0.0)) {
            log_message(c, fmi2Error, "logStatusError", "fmi2ExitInitializationMode: %s = %g must be > 0", REALS[positive[i]].name, c->r[positive[i]]);
            return 0;
        }
    }
    static const int non_negative[] = {VR_FV, VR_FC};
    for (size_t i = 0; i < sizeof non_negative / sizeof non_negative[0]; i++) {
        if (!(c->r[non_negative[i]] >= 0.0)) {
            log_message(c, fmi2Error, "logStatusError", "fmi2ExitInitializationMode: %s = %g must be >= 0", REALS[non_negative[i]].name,
                 c->r[non_negative[i]]);
            return 0;
        }
    }
    if (!(c->r[VR_FS] >= c->r[VR_FC])) {
        log_message(c, fmi2Error, "logStatusError", "fmi2ExitInitializationMode: fs = %g must be >= fc = %g", c->r[VR_FS], c->r[VR_FC]);
        return 0;
    }
    return 1;
}

static void set_starts(Instance *c) {
    for (int i = 0; i < NR; i++) c->r[i] = REALS[i].start;
    c->time = 0.0;
    c->dir = 0.0;
}

/* ------------------------------------------------------------------------ FMI 2.0 API */

EXPORT const char *fmi2GetTypesPlatform(void) { return "default"; }
EXPORT const char *fmi2GetVersion(void) { return "2.0"; }

EXPORT fmi2Component fmi2Instantiate(fmi2String name, fmi2Type type, fmi2String guid, fmi2String res,
                                     const fmi2CallbackFunctions *f, fmi2Boolean visible, fmi2Boolean loggingOn) {
    (void)visible;
    (void)res;
    if (f == NULL || f->logger == NULL || f->allocateMemory == NULL || f->freeMemory == NULL) return NULL;
    if (name == NULL || name[0] == '\0') {
        f->logger(f->componentEnvironment, "", fmi2Error, "logStatusError",
                  "fmi2Instantiate: missing instance name");
        return NULL;
    }
    if (type != fmi2CoSimulation) {
        f->logger(f->componentEnvironment, name, fmi2Error, "logStatusError",
                  "fmi2Instantiate: only co-simulation is supported");
        return NULL;
    }
    if (guid == NULL || strcmp(guid, GUID) != 0) {
        f->logger(f->componentEnvironment, name, fmi2Error, "logStatusError",
                  "fmi2Instantiate: GUID %s does not match this binary's %s", guid ? guid : "(null)", GUID);
        return NULL;
    }
    Instance *c = f->allocateMemory(1, sizeof(Instance));
    if (c == NULL) return NULL;
    c->cb = *f;
    snprintf(c->name, sizeof c->name, "%s", name);
    c->logging_on = loggingOn != 0;
    c->phase = INSTANTIATED;
    set_starts(c);
    return c;
}

EXPORT void fmi2FreeInstance(fmi2Component comp) {
    Instance *c = comp;
    if (c) c->cb.freeMemory(c);
}

EXPORT fmi2Status fmi2SetDebugLogging(fmi2Component comp, fmi2Boolean on, size_t n, const fmi2String cats[]) {
    CHECK(comp, "fmi2SetDebugLogging", ANY);
    for (size_t i = 0; i < n; i++) {
        if (cats == NULL || cats[i] == NULL ||
            (strcmp(cats[i], "logStatusError") != 0 && strcmp(cats[i], "logEvents") != 0))
            return FAIL(c, "fmi2SetDebugLogging: unknown log category %s", cats && cats[i] ? cats[i] : "(null)");
    }
    c->logging_on = on != 0;
    return fmi2OK;
}

EXPORT fmi2Status fmi2SetupExperiment(fmi2Component comp, fmi2Boolean tolDef, fmi2Real tol, fmi2Real start,
                                      fmi2Boolean stopDef, fmi2Real stop) {
    CHECK(comp, "fmi2SetupExperiment", IN(INSTANTIATED));
    (void)tolDef;
    (void)tol;
    (void)stopDef;
    (void)stop;
    if (!isfinite(start)) return FAIL(c, "fmi2SetupExperiment: start time %g is not finite", start);
    c->time = start;
    return fmi2OK;
}

EXPORT fmi2Status fmi2EnterInitializationMode(fmi2Component comp) {
    CHECK(comp, "fmi2EnterInitializationMode", IN(INSTANTIATED));
    c->phase = INITIALIZATION;
    return fmi2OK;
}

EXPORT fmi2Status fmi2ExitInitializationMode(fmi2Component comp) {
    CHECK(comp, "fmi2ExitInitializationMode", IN(INITIALIZATION));
    if (!valid_parameters(c)) {
        c->phase = FAILED;
        return fmi2Error;
    }
    c->r[VR_X] = c->r[VR_X0];
    c->r[VR_V] = 0.0;
    c->phase = STEPPING;
    log_message(c, fmi2OK, "logEvents", "Motor8 initialized: m = %g kg, fv = %g, fc = %g, fs = %g, vs = %g",
          c->r[VR_M], c->r[VR_FV], c->r[VR_FC], c->r[VR_FS], c->r[VR_VS]);
    return fmi2OK;
}

EXPORT fmi2Status fmi2Terminate(fmi2Component comp) {
    CHECK(comp, "fmi2Terminate", IN(STEPPING));
    c->phase = TERMINATED;
    return fmi2OK;
}

EXPORT fmi2Status fmi2Reset(fmi2Component comp) {
    CHECK(comp, "fmi2Reset", ANY);
    set_starts(c);
    c->phase = INSTANTIATED;
    return fmi2OK;
}

EXPORT fmi2Status fmi2GetReal(fmi2Component comp, const fmi2ValueReference vr[], size_t n, fmi2Real v[]) {
    CHECK(comp, "fmi2GetReal", IN(INITIALIZATION) | IN(STEPPING) | IN(TERMINATED) | IN(FAILED));
    if (n > 0 && (vr == NULL || v == NULL)) return FAIL(c, "fmi2GetReal: NULL argument");
    for (size_t i = 0; i < n; i++)
        if (!declared(vr[i])) return FAIL(c, "fmi2GetReal: unknown Real value reference %u", vr[i]);
    for (size_t i = 0; i < n; i++) {
        /* Before initialization ends the outputs are those of the start state. */
        if (c->phase == INITIALIZATION && vr[i] == VR_X) v[i] = c->r[VR_X0];
        else if (c->phase == INITIALIZATION && vr[i] == VR_V) v[i] = 0.0;
        else v[i] = c->r[vr[i]];
    }
    return fmi2OK;
}

EXPORT fmi2Status fmi2SetReal(fmi2Component comp, const fmi2ValueReference vr[], size_t n, const fmi2Real v[]) {
    CHECK(comp, "fmi2SetReal", IN(INSTANTIATED) | IN(INITIALIZATION) | IN(STEPPING));
    if (n > 0 && (vr == NULL || v == NULL)) return FAIL(c, "fmi2SetReal: NULL argument");
    /* Check all first: a rejected call writes nothing. */
    for (size_t i = 0; i < n; i++) {
        if (!declared(vr[i])) return FAIL(c, "fmi2SetReal: unknown Real value reference %u", vr[i]);
        const RealVar *var = &REALS[vr[i]];
        if (var->role == OUTPUT) return FAIL(c, "fmi2SetReal: %s is an output and cannot be set", var->name);
        if (var->role == PARAMETER && c->phase == STEPPING)
            return FAIL(c, "fmi2SetReal: %s is a fixed parameter and cannot be set after initialization", var->name);
        if (!isfinite(v[i])) return FAIL(c, "fmi2SetReal: %s = %g is not finite", var->name, v[i]);
    }
    for (size_t i = 0; i < n; i++) c->r[vr[i]] = v[i];
    return fmi2OK;
}

EXPORT fmi2Status fmi2GetInteger(fmi2Component comp, const fmi2ValueReference vr[], size_t n, fmi2Integer v[]) {
    CHECK(comp, "fmi2GetInteger", IN(INITIALIZATION) | IN(STEPPING) | IN(TERMINATED) | IN(FAILED));
    if (n > 0 && (vr == NULL || v == NULL)) return FAIL(c, "fmi2GetInteger: NULL argument");
    for (size_t i = 0; i < n; i++) {
        if (!declared_integer(vr[i])) return FAIL(c, "fmi2GetInteger: unknown Integer value reference %u", vr[i]);
        const double x = c->phase == INITIALIZATION ? c->r[VR_X0] : c->r[VR_X];
        const double counts = floor(x * 1e6 + 0.5);
        if (!(fabs(counts) < 2147483647.0)) return FAIL(c, "fmi2GetInteger: x_counts out of range at x = %g", x);
        v[i] = (fmi2Integer)counts;
    }
    return fmi2OK;
}

EXPORT fmi2Status fmi2SetInteger(fmi2Component comp, const fmi2ValueReference vr[], size_t n, const fmi2Integer v[]) {
    CHECK(comp, "fmi2SetInteger", IN(INSTANTIATED) | IN(INITIALIZATION) | IN(STEPPING));
    (void)v;
    if (n == 0) return fmi2OK;
    if (vr == NULL) return FAIL(c, "fmi2SetInteger: NULL argument");
    if (declared_integer(vr[0])) return FAIL(c, "fmi2SetInteger: x_counts is an output and cannot be set");
    return FAIL(c, "fmi2SetInteger: unknown Integer value reference %u", vr[0]);
}

EXPORT fmi2Status fmi2GetBoolean(fmi2Component comp, const fmi2ValueReference vr[], size_t n, fmi2Boolean v[]) {
    CHECK(comp, "fmi2GetBoolean", ANY);
    (void)v;
    if (n > 0) return FAIL(c, "fmi2GetBoolean: unknown Boolean value reference %u", vr ? vr[0] : 0u);
    return fmi2OK;
}

EXPORT fmi2Status fmi2SetBoolean(fmi2Component comp, const fmi2ValueReference vr[], size_t n, const fmi2Boolean v[]) {
    CHECK(comp, "fmi2SetBoolean", ANY);
    (void)v;
    if (n > 0) return FAIL(c, "fmi2SetBoolean: unknown Boolean value reference %u", vr ? vr[0] : 0u);
    return fmi2OK;
}

EXPORT fmi2Status fmi2GetString(fmi2Component comp, const fmi2ValueReference vr[], size_t n, fmi2String v[]) {
    CHECK(comp, "fmi2GetString", ANY);
    (void)v;
    if (n > 0) return FAIL(c, "fmi2GetString: unknown String value reference %u", vr ? vr[0] : 0u);
    return fmi2OK;
}

EXPORT fmi2Status fmi2SetString(fmi2Component comp, const fmi2ValueReference vr[], size_t n, const fmi2String v[]) {
    CHECK(comp, "fmi2SetString", ANY);
    (void)v;
    if (n > 0) return FAIL(c, "fmi2SetString: unknown String value reference %u", vr ? vr[0] : 0u);
    return fmi2OK;
}

EXPORT fmi2Status fmi2DoStep(fmi2Component comp, fmi2Real t, fmi2Real h, fmi2Boolean noSetPrior) {
    CHECK(comp, "fmi2DoStep", IN(STEPPING));
    (void)noSetPrior;
    if (!(h > 0.0) || !isfinite(h)) return FAIL(c, "fmi2DoStep: communicationStepSize must be > 0 and finite, is %g", h);
    if (!isfinite(t) || fabs(t - c->time) > 1e-9 * (1.0 + fabs(t)) + 1e-6 * h)
        return FAIL(c, "fmi2DoStep: currentCommunicationPoint %.17g is not the instance time %.17g", t, c->time);
    if (!(substeps_for(c, h) <= MAX_SUBSTEPS_PER_STEP))
        return FAIL(c, "fmi2DoStep: communicationStepSize %g needs more than %g substeps of max_substep = %g", h,
                    MAX_SUBSTEPS_PER_STEP, c->r[VR_MAX_SUBSTEP]);
    advance(c, h);
    c->time = t + h;
    return fmi2OK;
}

EXPORT fmi2Status fmi2CancelStep(fmi2Component comp) {
    CHECK(comp, "fmi2CancelStep", ANY);
    return FAIL(c, "fmi2CancelStep: doStep never runs asynchronously");
}

EXPORT fmi2Status fmi2GetStatus(fmi2Component comp, const fmi2StatusKind k, fmi2Status *v) {
    CHECK(comp, "fmi2GetStatus", ANY);
    (void)k;
    (void)v;
    return fmi2Discard;
}

EXPORT fmi2Status fmi2GetRealStatus(fmi2Component comp, const fmi2StatusKind k, fmi2Real *v) {
    CHECK(comp, "fmi2GetRealStatus", ANY);
    if (k != fmi2LastSuccessfulTime || v == NULL) return fmi2Discard;
    *v = c->time;
    return fmi2OK;
}

EXPORT fmi2Status fmi2GetIntegerStatus(fmi2Component comp, const fmi2StatusKind k, fmi2Integer *v) {
    CHECK(comp, "fmi2GetIntegerStatus", ANY);
    (void)k;
    (void)v;
    return fmi2Discard;
}

EXPORT fmi2Status fmi2GetBooleanStatus(fmi2Component comp, const fmi2StatusKind k, fmi2Boolean *v) {
    CHECK(comp, "fmi2GetBooleanStatus", ANY);
    if (k != fmi2Terminated || v == NULL) return fmi2Discard;
    *v = fmi2False;
    return fmi2OK;
}

EXPORT fmi2Status fmi2GetStringStatus(fmi2Component comp, const fmi2StatusKind k, fmi2String *v) {
    CHECK(comp, "fmi2GetStringStatus", ANY);
    (void)k;
    (void)v;
    return fmi2Discard;
}

/* Not supported: canGetAndSetFMUstate, canSerializeFMUstate and
 * providesDirectionalDerivative are false in the modelDescription. */
#define UNSUPPORTED(fn) return FAIL((Instance *)comp, fn ": not supported by this FMU")

EXPORT fmi2Status fmi2GetFMUstate(fmi2Component comp, fmi2FMUstate *s) {
    (void)s;
    if (!comp) return fmi2Error;
    UNSUPPORTED("fmi2GetFMUstate");
}
EXPORT fmi2Status fmi2SetFMUstate(fmi2Component comp, fmi2FMUstate s) {
    (void)s;
    if (!comp) return fmi2Error;
    UNSUPPORTED("fmi2SetFMUstate");
}
EXPORT fmi2Status fmi2FreeFMUstate(fmi2Component comp, fmi2FMUstate *s) {
    (void)s;
    if (!comp) return fmi2Error;
    UNSUPPORTED("fmi2FreeFMUstate");
}
EXPORT fmi2Status fmi2SerializedFMUstateSize(fmi2Component comp, fmi2FMUstate s, size_t *n) {
    (void)s;
    (void)n;
    if (!comp) return fmi2Error;
    UNSUPPORTED("fmi2SerializedFMUstateSize");
}
EXPORT fmi2Status fmi2SerializeFMUstate(fmi2Component comp, fmi2FMUstate s, fmi2Byte b[], size_t n) {
    (void)s;
    (void)b;
    (void)n;
    if (!comp) return fmi2Error;
    UNSUPPORTED("fmi2SerializeFMUstate");
}
EXPORT fmi2Status fmi2DeSerializeFMUstate(fmi2Component comp, const fmi2Byte b[], size_t n, fmi2FMUstate *s) {
    (void)b;
    (void)n;
    (void)s;
    if (!comp) return fmi2Error;
    UNSUPPORTED("fmi2DeSerializeFMUstate");
}
EXPORT fmi2Status fmi2GetDirectionalDerivative(fmi2Component comp, const fmi2ValueReference u[], size_t nu,
                                               const fmi2ValueReference z[], size_t nz, const fmi2Real dv[],
                                               fmi2Real dz[]) {
    (void)u;
    (void)nu;
    (void)z;
    (void)nz;
    (void)dv;
    (void)dz;
    if (!comp) return fmi2Error;
    UNSUPPORTED("fmi2GetDirectionalDerivative");
}
EXPORT fmi2Status fmi2SetRealInputDerivatives(fmi2Component comp, const fmi2ValueReference vr[], size_t n,
                                              const fmi2Integer o[], const fmi2Real v[]) {
    (void)vr;
    (void)n;
    (void)o;
    (void)v;
    if (!comp) return fmi2Error;
    UNSUPPORTED("fmi2SetRealInputDerivatives");
}
EXPORT fmi2Status fmi2GetRealOutputDerivatives(fmi2Component comp, const fmi2ValueReference vr[], size_t n,
                                               const fmi2Integer o[], fmi2Real v[]) {
    (void)vr;
    (void)n;
    (void)o;
    (void)v;
    if (!comp) return fmi2Error;
    UNSUPPORTED("fmi2GetRealOutputDerivatives");
}
