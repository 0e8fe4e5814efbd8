/*
 * fmi2_loop: the plant and controller FMU libraries in closed loop, as a minimal FMI 2.0
 * co-simulation master in portable C, so that the same loop runs on every platform the
 * FMUs ship for (natively, under Wine, under qemu-user) and the outputs can be compared
 * bit for bit (tests/test_platforms.py).
 *
 *   fmi2_loop PLANT_LIB PLANT_GUID PLANT_U PLANT_Y
 *             CONTROLLER_LIB CONTROLLER_GUID CONTROLLER_Y CONTROLLER_U
 *             CONTROLLER_RESOURCES_URI STEPS STEP_SIZE
 *
 * The value references and GUIDs come from the FMUs' modelDescription.xml (the caller
 * reads them), so nothing about the models is written twice. Each communication point
 * n = 0..STEPS-1 at t = n*STEP_SIZE is one Gauss-Seidel exchange in feedthrough order:
 * plant.y -> controller.y, then controller.u -> plant.u, then both step to t + STEP_SIZE.
 * Every point prints "y u" with %a (hexadecimal floating point: exact, unlike decimal
 * output, whatever the C library's rounding). Exit status 0 only if every call returned
 * fmi2OK; the reason of a failure goes to stderr.
 */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#ifdef _WIN32
#include <windows.h>
typedef HMODULE library;
static library open_library(const char *path) { return LoadLibraryA(path); }
static void *symbol(library lib, const char *name) {
    return (void *)GetProcAddress(lib, name);
}
static void close_library(library lib) { FreeLibrary(lib); }
static const char *library_error(void) {
    static char text[64];
    sprintf(text, "LoadLibrary failed with error %lu", (unsigned long)GetLastError());
    return text;
}
#else
#include <dlfcn.h>
typedef void *library;
static library open_library(const char *path) { return dlopen(path, RTLD_NOW | RTLD_LOCAL); }
static void *symbol(library lib, const char *name) { return dlsym(lib, name); }
static void close_library(library lib) { dlclose(lib); }
static const char *library_error(void) { return dlerror(); }
#endif

/* The FMI 2.0 types this harness uses (fmi2TypesPlatform.h, fmi2FunctionTypes.h). */
typedef void *fmi2Component;
typedef void *fmi2ComponentEnvironment;
typedef unsigned int fmi2ValueReference;
typedef double fmi2Real;
typedef int fmi2Boolean;
typedef const char *fmi2String;
typedef enum { fmi2OK, fmi2Warning, fmi2Discard, fmi2Error, fmi2Fatal, fmi2Pending } fmi2Status;
typedef enum { fmi2ModelExchange, fmi2CoSimulation } fmi2Type;

typedef void (*fmi2CallbackLogger)(fmi2ComponentEnvironment, fmi2String, fmi2Status,
                                   fmi2String, fmi2String, ...);
typedef struct {
    fmi2CallbackLogger logger;
    void *(*allocateMemory)(size_t, size_t);
    void (*freeMemory)(void *);
    void (*stepFinished)(fmi2ComponentEnvironment, fmi2Status);
    fmi2ComponentEnvironment componentEnvironment;
} fmi2CallbackFunctions;

typedef fmi2Component (*Instantiate)(fmi2String, fmi2Type, fmi2String, fmi2String,
                                     const fmi2CallbackFunctions *, fmi2Boolean, fmi2Boolean);
typedef fmi2Status (*SetupExperiment)(fmi2Component, fmi2Boolean, fmi2Real, fmi2Real,
                                      fmi2Boolean, fmi2Real);
typedef fmi2Status (*ComponentFn)(fmi2Component);
typedef fmi2Status (*RealsFn)(fmi2Component, const fmi2ValueReference *, size_t, fmi2Real *);
typedef fmi2Status (*SetRealFn)(fmi2Component, const fmi2ValueReference *, size_t,
                                const fmi2Real *);
typedef fmi2Status (*DoStep)(fmi2Component, fmi2Real, fmi2Real, fmi2Boolean);
typedef void (*FreeInstance)(fmi2Component);

/* One loaded FMU. */
typedef struct {
    const char *name;
    library lib;
    fmi2Component c;
    SetupExperiment setup_experiment;
    ComponentFn enter_initialization_mode, exit_initialization_mode, terminate;
    RealsFn get_real;
    SetRealFn set_real;
    DoStep do_step;
    FreeInstance free_instance;
} Fmu;

static void logger(fmi2ComponentEnvironment env, fmi2String instance, fmi2Status status,
                   fmi2String category, fmi2String message, ...) {
    va_list args;
    (void)env;
    fprintf(stderr, "[%s %d %s] ", instance, (int)status, category);
    va_start(args, message);
    vfprintf(stderr, message, args);
    va_end(args);
    fputc('\n', stderr);
}

static const fmi2CallbackFunctions callbacks = {logger, calloc, free, NULL, NULL};

static void fail(const char *what, const char *detail) {
    fprintf(stderr, "fmi2_loop: %s: %s\n", what, detail);
    exit(1);
}

static void check(const Fmu *fmu, const char *call, fmi2Status status) {
    if (status != fmi2OK) {
        fprintf(stderr, "fmi2_loop: %s: %s returned status %d\n", fmu->name, call, (int)status);
        exit(1);
    }
}

static void *need(const Fmu *fmu, const char *name) {
    void *f = symbol(fmu->lib, name);
    if (!f) fail(fmu->name, name);
    return f;
}

static void load(Fmu *fmu, const char *name, const char *path, const char *guid,
                 const char *resources) {
    Instantiate instantiate;
    fmu->name = name;
    fmu->lib = open_library(path);
    if (!fmu->lib) fail(path, library_error());
    instantiate = (Instantiate)need(fmu, "fmi2Instantiate");
    fmu->setup_experiment = (SetupExperiment)need(fmu, "fmi2SetupExperiment");
    fmu->enter_initialization_mode = (ComponentFn)need(fmu, "fmi2EnterInitializationMode");
    fmu->exit_initialization_mode = (ComponentFn)need(fmu, "fmi2ExitInitializationMode");
    fmu->terminate = (ComponentFn)need(fmu, "fmi2Terminate");
    fmu->get_real = (RealsFn)need(fmu, "fmi2GetReal");
    fmu->set_real = (SetRealFn)need(fmu, "fmi2SetReal");
    fmu->do_step = (DoStep)need(fmu, "fmi2DoStep");
    fmu->free_instance = (FreeInstance)need(fmu, "fmi2FreeInstance");
    fmu->c = instantiate(name, fmi2CoSimulation, guid, resources, &callbacks, 0, 0);
    if (!fmu->c) fail(name, "fmi2Instantiate returned NULL");
    check(fmu, "fmi2SetupExperiment", fmu->setup_experiment(fmu->c, 0, 0.0, 0.0, 0, 0.0));
    check(fmu, "fmi2EnterInitializationMode", fmu->enter_initialization_mode(fmu->c));
    check(fmu, "fmi2ExitInitializationMode", fmu->exit_initialization_mode(fmu->c));
}

static fmi2ValueReference value_reference(const char *arg) {
    char *end;
    unsigned long v = strtoul(arg, &end, 10);
    if (*arg == '\0' || *end != '\0') fail("not a value reference", arg);
    return (fmi2ValueReference)v;
}

int main(int argc, char **argv) {
    Fmu plant, controller;
    fmi2ValueReference plant_u, plant_y, controller_y, controller_u;
    long steps, n;
    double h;
    char *end;
    if (argc != 12) {
        fprintf(stderr,
                "usage: fmi2_loop PLANT_LIB PLANT_GUID PLANT_U PLANT_Y CONTROLLER_LIB "
                "CONTROLLER_GUID CONTROLLER_Y CONTROLLER_U CONTROLLER_RESOURCES_URI STEPS "
                "STEP_SIZE\n");
        return 2;
    }
    plant_u = value_reference(argv[3]);
    plant_y = value_reference(argv[4]);
    controller_y = value_reference(argv[7]);
    controller_u = value_reference(argv[8]);
    steps = strtol(argv[10], &end, 10);
    if (*end != '\0' || steps < 1) fail("not a step count", argv[10]);
    h = strtod(argv[11], &end);
    if (*end != '\0' || !(h > 0.0)) fail("not a step size", argv[11]);

    load(&plant, "plant", argv[1], argv[2], NULL);
    load(&controller, "controller", argv[5], argv[6], argv[9]);
    for (n = 0; n < steps; n++) {
        /* fmpy's points: start + n*h, the step the difference to the next one. */
        double t = (double)n * h, next = (double)(n + 1) * h, y, u;
        check(&plant, "fmi2GetReal(y)", plant.get_real(plant.c, &plant_y, 1, &y));
        check(&controller, "fmi2SetReal(y)",
              controller.set_real(controller.c, &controller_y, 1, &y));
        check(&controller, "fmi2GetReal(u)",
              controller.get_real(controller.c, &controller_u, 1, &u));
        check(&plant, "fmi2SetReal(u)", plant.set_real(plant.c, &plant_u, 1, &u));
        printf("%a %a\n", y, u);
        check(&controller, "fmi2DoStep", controller.do_step(controller.c, t, next - t, 1));
        check(&plant, "fmi2DoStep", plant.do_step(plant.c, t, next - t, 1));
    }
    check(&controller, "fmi2Terminate", controller.terminate(controller.c));
    check(&plant, "fmi2Terminate", plant.terminate(plant.c));
    controller.free_instance(controller.c);
    plant.free_instance(plant.c);
    close_library(controller.lib);
    close_library(plant.lib);
    return fflush(stdout) == 0 ? 0 : 1;
}
