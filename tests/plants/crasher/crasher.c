/*
 * An FMU that misbehaves on purpose, for the crash containment of `pgnn simulate --isolate`
 * and `pgnn batch`: the step that would pass the parameter crash_at segfaults (crash_mode 1),
 * aborts (2), calls _exit(3) (3), never returns (4: waits for signals; only a kill ends it)
 * or returns fmi2Error (5: an ordinary failure, for comparison), after logging a warning
 * that says so; crash_mode 0 never misbehaves. Otherwise it integrates k*u: y is the sum of
 * k*u*h over the completed steps (y = k t for the default u = 1), steps their count.
 *
 * Value references: Real 0 u (input), 1 y (output), 2 crash_at, 3 k (parameters);
 * Integer 0 crash_mode (parameter), 1 steps (output).
 */
#include <signal.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "../fmi2_types.h"
#define GUID "{8d2f4c6a-crasher-c-fmu-0001}"

typedef struct {
    fmi2CallbackFunctions cb;
    char name[128];
    double u, y, crash_at, k;
    int crash_mode, steps, initialized;
} Instance;

#define LOG(c, status, cat, ...) (c)->cb.logger((c)->cb.componentEnvironment, (c)->name, status, cat, __VA_ARGS__)

/* A pointer the optimizer cannot prove null, so the store is a real invalid access. */
static int *volatile nowhere = NULL;

EXPORT const char *fmi2GetTypesPlatform(void) { return "default"; }
EXPORT const char *fmi2GetVersion(void) { return "2.0"; }

EXPORT fmi2Component fmi2Instantiate(fmi2String name, fmi2Type type, fmi2String guid, fmi2String res,
                                     const fmi2CallbackFunctions *f, fmi2Boolean visible, fmi2Boolean loggingOn) {
    (void)visible; (void)loggingOn; (void)res;
    if (f == NULL || f->logger == NULL || f->allocateMemory == NULL) return NULL;
    if (type != fmi2CoSimulation || guid == NULL || strcmp(guid, GUID) != 0) {
        f->logger(f->componentEnvironment, name, fmi2Error, "logStatusError", "co-simulation with GUID %s only", GUID);
        return NULL;
    }
    Instance *c = f->allocateMemory(1, sizeof(Instance));
    if (c == NULL) return NULL;
    c->cb = *f;
    snprintf(c->name, sizeof c->name, "%s", name ? name : "");
    c->crash_at = 0.5;
    c->u = 1.0;
    c->k = 1.0;
    return c;
}

EXPORT void fmi2FreeInstance(fmi2Component comp) {
    Instance *c = comp;
    if (c) c->cb.freeMemory(c);
}

EXPORT fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean on, size_t n, const fmi2String cats[]) {
    (void)c; (void)on; (void)n; (void)cats;
    return fmi2OK;
}
EXPORT fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean tolDef, fmi2Real tol, fmi2Real start,
                                      fmi2Boolean stopDef, fmi2Real stop) {
    (void)c; (void)tolDef; (void)tol; (void)start; (void)stopDef; (void)stop;
    return fmi2OK;
}
EXPORT fmi2Status fmi2EnterInitializationMode(fmi2Component c) { (void)c; return fmi2OK; }
EXPORT fmi2Status fmi2ExitInitializationMode(fmi2Component comp) {
    Instance *c = comp;
    c->initialized = 1;
    return fmi2OK;
}
EXPORT fmi2Status fmi2Terminate(fmi2Component c) { (void)c; return fmi2OK; }
EXPORT fmi2Status fmi2Reset(fmi2Component comp) {
    Instance *c = comp;
    c->y = 0.0;
    c->steps = 0;
    c->initialized = 0;
    return fmi2OK;
}

EXPORT fmi2Status fmi2GetReal(fmi2Component comp, const fmi2ValueReference vr[], size_t n, fmi2Real v[]) {
    Instance *c = comp;
    for (size_t i = 0; i < n; i++) {
        switch (vr[i]) {
        case 0: v[i] = c->u; break;
        case 1: v[i] = c->y; break;
        case 2: v[i] = c->crash_at; break;
        case 3: v[i] = c->k; break;
        default: LOG(c, fmi2Error, "logStatusError", "fmi2GetReal: unknown value reference %u", vr[i]); return fmi2Error;
        }
    }
    return fmi2OK;
}
EXPORT fmi2Status fmi2SetReal(fmi2Component comp, const fmi2ValueReference vr[], size_t n, const fmi2Real v[]) {
    Instance *c = comp;
    for (size_t i = 0; i < n; i++) {
        if (vr[i] == 0) c->u = v[i];
        else if (vr[i] == 2 && !c->initialized) c->crash_at = v[i];
        else if (vr[i] == 3 && !c->initialized) c->k = v[i];
        else { LOG(c, fmi2Error, "logStatusError", "fmi2SetReal: value reference %u cannot be set now", vr[i]); return fmi2Error; }
    }
    return fmi2OK;
}
EXPORT fmi2Status fmi2GetInteger(fmi2Component comp, const fmi2ValueReference vr[], size_t n, fmi2Integer v[]) {
    Instance *c = comp;
    for (size_t i = 0; i < n; i++) {
        if (vr[i] == 0) v[i] = c->crash_mode;
        else if (vr[i] == 1) v[i] = c->steps;
        else return fmi2Error;
    }
    return fmi2OK;
}
EXPORT fmi2Status fmi2SetInteger(fmi2Component comp, const fmi2ValueReference vr[], size_t n, const fmi2Integer v[]) {
    Instance *c = comp;
    for (size_t i = 0; i < n; i++) {
        if (vr[i] == 0 && !c->initialized) c->crash_mode = v[i];
        else { LOG(c, fmi2Error, "logStatusError", "fmi2SetInteger: value reference %u cannot be set now", vr[i]); return fmi2Error; }
    }
    return fmi2OK;
}
EXPORT fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Boolean v[]) {
    (void)c; (void)vr; (void)v;
    return n == 0 ? fmi2OK : fmi2Error;
}
EXPORT fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Boolean v[]) {
    (void)c; (void)vr; (void)v;
    return n == 0 ? fmi2OK : fmi2Error;
}
EXPORT fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2String v[]) {
    (void)c; (void)vr; (void)v;
    return n == 0 ? fmi2OK : fmi2Error;
}
EXPORT fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2String v[]) {
    (void)c; (void)vr; (void)v;
    return n == 0 ? fmi2OK : fmi2Error;
}

EXPORT fmi2Status fmi2DoStep(fmi2Component comp, fmi2Real t, fmi2Real h, fmi2Boolean noSetPrior) {
    Instance *c = comp;
    (void)noSetPrior;
    if (c->crash_mode != 0 && t + h > c->crash_at) {
        static const char *how[] = {"", "segfaulting", "aborting", "calling _exit(3)", "hanging", "failing"};
        int mode = c->crash_mode >= 1 && c->crash_mode <= 5 ? c->crash_mode : 1;
        LOG(c, fmi2Warning, "logStatusWarning", "%s at t = %g as crash_mode %d asks", how[mode], t, c->crash_mode);
        switch (mode) {
        case 2: abort();
        case 3: _exit(3);
        case 4: for (;;) pause();
        case 5: LOG(c, fmi2Error, "logStatusError", "failing at t = %g as crash_mode 5 asks", t); return fmi2Error;
        default: *nowhere = 1; abort();
        }
    }
    c->y += c->k * c->u * h;
    c->steps += 1;
    return fmi2OK;
}

EXPORT fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind k, fmi2Boolean *v) {
    (void)c; (void)k; (void)v;
    return fmi2Discard;
}
EXPORT fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind k, fmi2Real *v) {
    (void)c; (void)k; (void)v;
    return fmi2Discard;
}

#include "../fmi2_unsupported.h"
