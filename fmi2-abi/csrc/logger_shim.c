/*
 * The FMI 2.0 logger callback is C-variadic (printf-style), which stable Rust cannot
 * define. This shim is the importer's fmi2CallbackLogger: it formats the message with
 * vsnprintf and forwards the finished text, with the format string it came from, to a
 * non-variadic Rust function whose pointer travels in the component environment, so no
 * symbol of the Rust side needs to be visible to the linker.
 */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>

typedef void (*fmi2_abi_forward_fn)(void *context, const char *instance, int status,
                                    const char *category, const char *message,
                                    const char *format);

/* Layout shared with `ShimEnvironment` in src/logger_shim.rs (#[repr(C)]). */
typedef struct {
    fmi2_abi_forward_fn forward;
    void *context;
} fmi2_abi_shim_environment;

void fmi2_abi_logger_shim(void *env, const char *instance, int status, const char *category,
                          const char *message, ...) {
    fmi2_abi_shim_environment *e = (fmi2_abi_shim_environment *)env;
    if (e == NULL || e->forward == NULL) {
        return;
    }
    if (message == NULL) {
        e->forward(e->context, instance, status, category, "", NULL);
        return;
    }
    char small[1024];
    va_list args;
    va_start(args, message);
    int n = vsnprintf(small, sizeof small, message, args);
    va_end(args);
    if (n < 0) {
        /* A format the C library rejects: pass the raw format string rather than nothing. */
        e->forward(e->context, instance, status, category, message, message);
        return;
    }
    if ((size_t)n < sizeof small) {
        e->forward(e->context, instance, status, category, small, message);
        return;
    }
    char *big = malloc((size_t)n + 1);
    if (big == NULL) {
        /* Out of memory: the truncated text is better than none. */
        e->forward(e->context, instance, status, category, small, message);
        return;
    }
    va_start(args, message);
    vsnprintf(big, (size_t)n + 1, message, args);
    va_end(args);
    e->forward(e->context, instance, status, category, big, message);
    free(big);
}

/* The importer's memory functions (FMI 2.0 requires importers to provide them). */
void *fmi2_abi_calloc(size_t count, size_t size) { return calloc(count, size); }
void fmi2_abi_free(void *ptr) { free(ptr); }
