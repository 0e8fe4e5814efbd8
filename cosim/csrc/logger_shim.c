/*
 * The FMI 2.0 logger callback is C-variadic (printf-style), which stable Rust cannot
 * define. This shim formats the message with vsnprintf and forwards the finished string to
 * a Rust function whose pointer travels in the component environment, so no symbol of the
 * Rust side needs to be visible to the linker.
 */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>

typedef void (*pgnn_forward_fn)(void *ctx, const char *instance, int status,
                                const char *category, const char *message);

/* Layout shared with `LogEnv` in src/import/logger.rs (#[repr(C)]). */
typedef struct {
    pgnn_forward_fn forward;
    void *ctx;
} pgnn_log_env;

void pgnn_cosim_logger(void *env, const char *instance, int status,
                       const char *category, const char *message, ...) {
    pgnn_log_env *e = (pgnn_log_env *)env;
    if (e == NULL || e->forward == NULL) {
        return;
    }
    if (message == NULL) {
        e->forward(e->ctx, instance, status, category, "");
        return;
    }
    char small[1024];
    va_list args;
    va_start(args, message);
    int n = vsnprintf(small, sizeof small, message, args);
    va_end(args);
    if (n < 0) {
        /* A format the C library rejects: pass the raw format string rather than nothing. */
        e->forward(e->ctx, instance, status, category, message);
        return;
    }
    if ((size_t)n < sizeof small) {
        e->forward(e->ctx, instance, status, category, small);
        return;
    }
    char *big = malloc((size_t)n + 1);
    if (big == NULL) {
        e->forward(e->ctx, instance, status, category, small);
        return;
    }
    va_start(args, message);
    vsnprintf(big, (size_t)n + 1, message, args);
    va_end(args);
    e->forward(e->ctx, instance, status, category, big);
    free(big);
}

/* The importer's memory functions (FMI 2.0 requires them to be provided). */
void *pgnn_cosim_calloc(size_t count, size_t size) { return calloc(count, size); }
void pgnn_cosim_free(void *ptr) { free(ptr); }
