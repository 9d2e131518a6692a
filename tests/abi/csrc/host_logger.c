/*
 * The variadic fmi2CallbackLogger of the ABI test host.
 *
 * FMI 2.0 hands the FMU a printf-style logger: `message` is a format string followed by its
 * arguments. Stable Rust cannot define a C variadic function, so this shim does what a C host
 * does (vsnprintf) and passes BOTH the format string as received and the formatted text to a
 * Rust sink, so the tests can check the escaping of `%` on the wire and the text a host prints.
 * componentEnvironment points at a struct whose first member is the sink (struct abi_log_env).
 */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>

typedef void (*abi_log_sink)(void *env, const char *instance_name, int status,
                             const char *category, const char *format, const char *formatted,
                             int format_ok);

struct abi_log_env {
    abi_log_sink sink;
};

void abi_host_fmi2_logger(void *component_environment, const char *instance_name, int status,
                          const char *category, const char *message, ...)
{
    struct abi_log_env *env = (struct abi_log_env *)component_environment;
    if (env == NULL || env->sink == NULL) {
        return;
    }
    if (message == NULL) {
        env->sink(component_environment, instance_name, status, category, NULL, NULL, 0);
        return;
    }
    va_list args;
    va_start(args, message);
    int needed = vsnprintf(NULL, 0, message, args);
    va_end(args);
    if (needed < 0) {
        env->sink(component_environment, instance_name, status, category, message, NULL, 0);
        return;
    }
    char *text = (char *)malloc((size_t)needed + 1);
    if (text == NULL) {
        env->sink(component_environment, instance_name, status, category, message, NULL, 0);
        return;
    }
    va_start(args, message);
    vsnprintf(text, (size_t)needed + 1, message, args);
    va_end(args);
    env->sink(component_environment, instance_name, status, category, message, text, 1);
    free(text);
}
