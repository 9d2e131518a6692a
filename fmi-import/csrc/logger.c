/*
 * The variadic fmi2CallbackLogger of the srths importer and of the ABI test host (tests/abi).
 *
 * FMI 2.0 gives the FMU a printf-style logger: message is a format string followed by its
 * arguments. Rust cannot define C variadic functions on stable, so this shim formats the message
 * with vsnprintf and hands both the format as received and the finished text to a Rust function
 * (the importer logs the text; the test host also checks the escaping of `%` in the format). The
 * Rust function is not linked by name: componentEnvironment points at a struct whose first member
 * is that function pointer (struct srths_log_env), so the shim works for any number of instances
 * and libraries.
 *
 * The sink gets format = NULL if the message is NULL, and formatted = NULL if the message is NULL
 * or not a valid format; if the memory for a long message cannot be had, formatted is its first
 * 1023 bytes.
 */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>

typedef void (*srths_log_sink)(void *env, const char *instance_name, int status,
                               const char *category, const char *format,
                               const char *formatted);

/* The head of the Rust per-instance environment (#[repr(C)], first field a srths_log_sink). */
struct srths_log_env {
    srths_log_sink sink;
};

/* Signature of fmi2CallbackLogger (fmi2FunctionTypes.h). */
void srths_fmi2_logger(void *component_environment, const char *instance_name, int status,
                       const char *category, const char *message, ...)
{
    struct srths_log_env *env = (struct srths_log_env *)component_environment;
    if (env == NULL || env->sink == NULL) {
        return;
    }
    if (message == NULL) {
        env->sink(component_environment, instance_name, status, category, NULL, NULL);
        return;
    }
    char stack_buffer[1024];
    va_list args;
    va_start(args, message);
    int needed = vsnprintf(stack_buffer, sizeof stack_buffer, message, args);
    va_end(args);
    if (needed < 0) {
        env->sink(component_environment, instance_name, status, category, message, NULL);
        return;
    }
    if ((size_t)needed < sizeof stack_buffer) {
        env->sink(component_environment, instance_name, status, category, message, stack_buffer);
        return;
    }
    /* Long message: format again into a buffer of the exact size. */
    char *heap_buffer = (char *)malloc((size_t)needed + 1);
    if (heap_buffer == NULL) {
        env->sink(component_environment, instance_name, status, category, message, stack_buffer);
        return;
    }
    va_start(args, message);
    vsnprintf(heap_buffer, (size_t)needed + 1, message, args);
    va_end(args);
    env->sink(component_environment, instance_name, status, category, message, heap_buffer);
    free(heap_buffer);
}
