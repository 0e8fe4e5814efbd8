/*
 * A first-order lag written in plain C, as an FMU this project did not generate:
 *   dx/dt = (k*u - x) / T,  y = x,  z = k*u (direct feedthrough).
 * doStep uses the exact solution for an input held over the step:
 *   x(t+h) = k*u + (x - k*u) * exp(-h/T).
 * Parameter fail_at >= 0 makes doStep return fmi2Error once t >= fail_at (a failing FMU for
 * the master's error path). The string output `resources` echoes fmuResourceLocation.
 *
 * Value references: Real 0 u, 1 y, 2 k, 3 T, 4 x0, 5 fail_at, 6 z; Integer 0 steps;
 * Boolean 0 hold (freezes x); String 0 label (parameter), 1 resources (output).
 */
#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <string.h>

#include "../../../tests/plants/fmi2_types.h"
#define GUID "{6f1c2b7e-first-order-c-fmu-0001}"

enum { NR = 7 };
typedef struct {
    fmi2CallbackFunctions cb;
    char name[128];
    char label[128];
    char resources[1024];
    double r[NR];
    int steps;
    int hold;
    int initialized;
} Instance;

#define LOG(c, status, cat, ...) (c)->cb.logger((c)->cb.componentEnvironment, (c)->name, status, cat, __VA_ARGS__)

EXPORT const char *fmi2GetTypesPlatform(void) { return "default"; }
EXPORT const char *fmi2GetVersion(void) { return "2.0"; }

EXPORT fmi2Component fmi2Instantiate(fmi2String name, fmi2Type type, fmi2String guid, fmi2String res,
                                     const fmi2CallbackFunctions *f, fmi2Boolean visible, fmi2Boolean loggingOn) {
    (void)visible;
    (void)loggingOn;
    if (f == NULL || f->logger == NULL || f->allocateMemory == NULL) return NULL;
    if (type != fmi2CoSimulation) {
        f->logger(f->componentEnvironment, name, fmi2Error, "logStatusError", "only co-simulation is supported");
        return NULL;
    }
    if (guid == NULL || strcmp(guid, GUID) != 0) {
        f->logger(f->componentEnvironment, name, fmi2Error, "logStatusError",
                  "GUID mismatch: this binary is %s, the modelDescription says %s (100%% sure)", GUID,
                  guid ? guid : "(null)");
        return NULL;
    }
    if (res == NULL || strncmp(res, "file:/", 6) != 0) {
        f->logger(f->componentEnvironment, name, fmi2Error, "logStatusError", "bad resource location %s",
                  res ? res : "(null)");
        return NULL;
    }
    Instance *c = f->allocateMemory(1, sizeof(Instance));
    if (c == NULL) return NULL;
    c->cb = *f;
    snprintf(c->name, sizeof c->name, "%s", name ? name : "");
    snprintf(c->resources, sizeof c->resources, "%s", res);
    snprintf(c->label, sizeof c->label, "%s", "first order");
    c->r[0] = 0.0;  /* u */
    c->r[2] = 1.0;  /* k */
    c->r[3] = 0.1;  /* T */
    c->r[4] = 0.0;  /* x0 */
    c->r[5] = -1.0; /* fail_at */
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

static void outputs(Instance *c) {
    c->r[6] = c->r[2] * c->r[0];
}

EXPORT fmi2Status fmi2EnterInitializationMode(fmi2Component comp) {
    (void)comp;
    return fmi2OK;
}

EXPORT fmi2Status fmi2ExitInitializationMode(fmi2Component comp) {
    Instance *c = comp;
    if (!(c->r[3] > 0.0)) {
        LOG(c, fmi2Error, "logStatusError", "T must be positive, got %g", c->r[3]);
        return fmi2Error;
    }
    c->r[1] = c->r[4];
    c->initialized = 1;
    outputs(c);
    return fmi2OK;
}

EXPORT fmi2Status fmi2Terminate(fmi2Component c) { (void)c; return fmi2OK; }
EXPORT fmi2Status fmi2Reset(fmi2Component comp) {
    Instance *c = comp;
    c->r[1] = c->r[4];
    c->steps = 0;
    c->initialized = 0;
    return fmi2OK;
}

EXPORT fmi2Status fmi2GetReal(fmi2Component comp, const fmi2ValueReference vr[], size_t n, fmi2Real v[]) {
    Instance *c = comp;
    outputs(c);
    for (size_t i = 0; i < n; i++) {
        if (vr[i] >= NR) {
            LOG(c, fmi2Error, "logStatusError", "fmi2GetReal: unknown value reference %u", vr[i]);
            return fmi2Error;
        }
        v[i] = c->r[vr[i]];
    }
    return fmi2OK;
}

EXPORT fmi2Status fmi2SetReal(fmi2Component comp, const fmi2ValueReference vr[], size_t n, const fmi2Real v[]) {
    Instance *c = comp;
    for (size_t i = 0; i < n; i++) {
        if (vr[i] >= NR || vr[i] == 1 || vr[i] == 6) {
            LOG(c, fmi2Error, "logStatusError", "fmi2SetReal: value reference %u cannot be set", vr[i]);
            return fmi2Error;
        }
        if (c->initialized && vr[i] != 0) {
            LOG(c, fmi2Error, "logStatusError", "fmi2SetReal: parameter %u is fixed after initialization", vr[i]);
            return fmi2Error;
        }
        c->r[vr[i]] = v[i];
    }
    return fmi2OK;
}

EXPORT fmi2Status fmi2GetInteger(fmi2Component comp, const fmi2ValueReference vr[], size_t n, fmi2Integer v[]) {
    Instance *c = comp;
    for (size_t i = 0; i < n; i++) {
        if (vr[i] != 0) return fmi2Error;
        v[i] = c->steps;
    }
    return fmi2OK;
}

EXPORT fmi2Status fmi2SetInteger(fmi2Component comp, const fmi2ValueReference vr[], size_t n, const fmi2Integer v[]) {
    Instance *c = comp;
    (void)vr; (void)v;
    if (n > 0) {
        LOG(c, fmi2Error, "logStatusError", "no integer can be set");
        return fmi2Error;
    }
    return fmi2OK;
}

EXPORT fmi2Status fmi2GetBoolean(fmi2Component comp, const fmi2ValueReference vr[], size_t n, fmi2Boolean v[]) {
    Instance *c = comp;
    for (size_t i = 0; i < n; i++) {
        if (vr[i] != 0) return fmi2Error;
        v[i] = c->hold;
    }
    return fmi2OK;
}

EXPORT fmi2Status fmi2SetBoolean(fmi2Component comp, const fmi2ValueReference vr[], size_t n, const fmi2Boolean v[]) {
    Instance *c = comp;
    for (size_t i = 0; i < n; i++) {
        if (vr[i] != 0) return fmi2Error;
        c->hold = v[i] != 0;
    }
    return fmi2OK;
}

EXPORT fmi2Status fmi2GetString(fmi2Component comp, const fmi2ValueReference vr[], size_t n, fmi2String v[]) {
    Instance *c = comp;
    for (size_t i = 0; i < n; i++) {
        if (vr[i] == 0) v[i] = c->label;
        else if (vr[i] == 1) v[i] = c->resources;
        else return fmi2Error;
    }
    return fmi2OK;
}

EXPORT fmi2Status fmi2SetString(fmi2Component comp, const fmi2ValueReference vr[], size_t n, const fmi2String v[]) {
    Instance *c = comp;
    for (size_t i = 0; i < n; i++) {
        if (vr[i] != 0) return fmi2Error;
        snprintf(c->label, sizeof c->label, "%s", v[i]);
    }
    return fmi2OK;
}

EXPORT fmi2Status fmi2DoStep(fmi2Component comp, fmi2Real t, fmi2Real h, fmi2Boolean noSetPrior) {
    Instance *c = comp;
    (void)noSetPrior;
    if (c->r[5] >= 0.0 && t >= c->r[5]) {
        LOG(c, fmi2Error, "logStatusError", "failure requested by fail_at = %g at t = %g", c->r[5], t);
        return fmi2Error;
    }
    if (!c->hold) {
        double target = c->r[2] * c->r[0];
        c->r[1] = target + (c->r[1] - target) * exp(-h / c->r[3]);
    }
    c->steps++;
    return fmi2OK;
}

#include "../../../tests/plants/fmi2_unsupported.h"
EXPORT fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind k, fmi2Real *v) { (void)c; (void)k; (void)v; return fmi2Discard; }
EXPORT fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind k, fmi2Boolean *v) { (void)c; (void)k; (void)v; return fmi2Discard; }
