/*
 * A small hand-written FMI 2.0 Co-Simulation FMU used only by the importer's tests.
 *
 * Model: x' = k * u, integrated exactly over each communication step (x += k * u * h for the
 * constant input u held over the step). Variables (value references are this FMU's own choice;
 * the tests resolve them by name from the modelDescription.xml they ship):
 *   k (Real parameter, vr 10), u (Real input, vr 20), x (Real output, vr 30),
 *   steps (Integer output, vr 40), positive (Boolean output, vr 50: x > 0),
 *   label (String parameter, vr 60), resources (String output, vr 61: the fmuResourceLocation).
 * Error paths the tests exercise:
 *   - fmi2Instantiate with a wrong GUID logs and returns NULL;
 *   - fmi2DoStep with h <= 0 logs "... step size %g ..." and returns fmi2Error;
 *   - fmi2SetReal of a value whose magnitude exceeds 1e6 logs and returns fmi2Warning (value kept).
 * Compiled with -DOMIT_DO_STEP it lacks the fmi2DoStep symbol (the missing-symbol test).
 */
#include <stdlib.h>
#include <string.h>

typedef void *fmi2Component;
typedef void *fmi2ComponentEnvironment;
typedef void *fmi2FMUstate;
typedef unsigned int fmi2ValueReference;
typedef double fmi2Real;
typedef int fmi2Integer;
typedef int fmi2Boolean;
typedef char fmi2Char;
typedef const fmi2Char *fmi2String;
typedef char fmi2Byte;
typedef enum { fmi2OK, fmi2Warning, fmi2Discard, fmi2Error, fmi2Fatal, fmi2Pending } fmi2Status;
typedef enum { fmi2ModelExchange, fmi2CoSimulation } fmi2Type;
typedef enum { fmi2DoStepStatus, fmi2PendingStatus, fmi2LastSuccessfulTime, fmi2Terminated } fmi2StatusKind;
typedef void (*fmi2CallbackLogger)(fmi2ComponentEnvironment, fmi2String, fmi2Status, fmi2String, fmi2String, ...);
typedef void *(*fmi2CallbackAllocateMemory)(size_t, size_t);
typedef void (*fmi2CallbackFreeMemory)(void *);
typedef void (*fmi2StepFinished)(fmi2ComponentEnvironment, fmi2Status);
typedef struct {
    const fmi2CallbackLogger logger;
    const fmi2CallbackAllocateMemory allocateMemory;
    const fmi2CallbackFreeMemory freeMemory;
    const fmi2StepFinished stepFinished;
    const fmi2ComponentEnvironment componentEnvironment;
} fmi2CallbackFunctions;

#define EXPORT __attribute__((visibility("default")))
#define GUID "{8c4e810f-3df3-4a00-8276-176fa3c9f000}"
#define LABEL_CAPACITY 64
#define RESOURCES_CAPACITY 1024

enum { VR_K = 10, VR_U = 20, VR_X = 30, VR_STEPS = 40, VR_POSITIVE = 50, VR_LABEL = 60, VR_RESOURCES = 61 };

typedef struct {
    double k, u, x, time;
    int steps;
    char label[LABEL_CAPACITY];
} State;

typedef struct {
    const fmi2CallbackFunctions *functions;
    char *instance_name;
    char resources[RESOURCES_CAPACITY];
    int logging_on;
    State state;
} Instance;

static void copy_text(char *destination, size_t capacity, const char *source)
{
    size_t length = source ? strlen(source) : 0;
    if (length >= capacity) {
        length = capacity - 1;
    }
    if (length > 0) {
        memcpy(destination, source, length);
    }
    destination[length] = '\0';
}

static void reset_state(State *s)
{
    s->k = 1.0;
    s->u = 0.0;
    s->x = 0.0;
    s->time = 0.0;
    s->steps = 0;
    copy_text(s->label, LABEL_CAPACITY, "integrator");
}

EXPORT const char *fmi2GetTypesPlatform(void) { return "default"; }
EXPORT const char *fmi2GetVersion(void) { return "2.0"; }

EXPORT fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean on, size_t n, const fmi2String categories[])
{
    (void)n;
    (void)categories;
    ((Instance *)c)->logging_on = on;
    return fmi2OK;
}

EXPORT fmi2Component fmi2Instantiate(fmi2String name, fmi2Type type, fmi2String guid, fmi2String resources,
                                     const fmi2CallbackFunctions *functions, fmi2Boolean visible,
                                     fmi2Boolean logging_on)
{
    (void)visible;
    if (functions == NULL || functions->logger == NULL || functions->allocateMemory == NULL) {
        return NULL;
    }
    if (type != fmi2CoSimulation) {
        functions->logger(functions->componentEnvironment, name, fmi2Error, "logStatusError",
                          "fmi2Instantiate: only Co-Simulation is supported (type %d)", (int)type);
        return NULL;
    }
    if (guid == NULL || strcmp(guid, GUID) != 0) {
        functions->logger(functions->componentEnvironment, name, fmi2Error, "logStatusError",
                          "fmi2Instantiate: GUID %s does not match %s", guid ? guid : "(null)", GUID);
        return NULL;
    }
    Instance *c = (Instance *)functions->allocateMemory(1, sizeof(Instance));
    if (c == NULL) {
        return NULL;
    }
    size_t name_length = strlen(name) + 1;
    c->instance_name = (char *)functions->allocateMemory(name_length, 1);
    memcpy(c->instance_name, name, name_length);
    c->functions = functions;
    c->logging_on = logging_on;
    copy_text(c->resources, RESOURCES_CAPACITY, resources);
    reset_state(&c->state);
    if (logging_on) {
        functions->logger(functions->componentEnvironment, name, fmi2OK, "logAll",
                          "fmi2Instantiate: instance %s ready, %d variables", name, 7);
    }
    return c;
}

EXPORT void fmi2FreeInstance(fmi2Component component)
{
    Instance *c = (Instance *)component;
    if (c == NULL) {
        return;
    }
    fmi2CallbackFreeMemory free_memory = c->functions->freeMemory;
    free_memory(c->instance_name);
    free_memory(c);
}

EXPORT fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean tolerance_defined, fmi2Real tolerance,
                                      fmi2Real start, fmi2Boolean stop_defined, fmi2Real stop)
{
    (void)tolerance_defined;
    (void)tolerance;
    (void)stop_defined;
    (void)stop;
    ((Instance *)c)->state.time = start;
    return fmi2OK;
}

EXPORT fmi2Status fmi2EnterInitializationMode(fmi2Component c) { (void)c; return fmi2OK; }
EXPORT fmi2Status fmi2ExitInitializationMode(fmi2Component c) { (void)c; return fmi2OK; }
EXPORT fmi2Status fmi2Terminate(fmi2Component c) { (void)c; return fmi2OK; }

EXPORT fmi2Status fmi2Reset(fmi2Component c)
{
    reset_state(&((Instance *)c)->state);
    return fmi2OK;
}

static fmi2Status unknown_reference(Instance *c, const char *function, fmi2ValueReference vr)
{
    c->functions->logger(c->functions->componentEnvironment, c->instance_name, fmi2Error, "logStatusError",
                         "%s: unknown value reference %u", function, vr);
    return fmi2Error;
}

EXPORT fmi2Status fmi2GetReal(fmi2Component component, const fmi2ValueReference vr[], size_t n, fmi2Real value[])
{
    Instance *c = (Instance *)component;
    for (size_t i = 0; i < n; i++) {
        switch (vr[i]) {
        case VR_K: value[i] = c->state.k; break;
        case VR_U: value[i] = c->state.u; break;
        case VR_X: value[i] = c->state.x; break;
        default: return unknown_reference(c, "fmi2GetReal", vr[i]);
        }
    }
    return fmi2OK;
}

EXPORT fmi2Status fmi2SetReal(fmi2Component component, const fmi2ValueReference vr[], size_t n,
                              const fmi2Real value[])
{
    Instance *c = (Instance *)component;
    fmi2Status status = fmi2OK;
    for (size_t i = 0; i < n; i++) {
        if (value[i] > 1e6 || value[i] < -1e6) {
            c->functions->logger(c->functions->componentEnvironment, c->instance_name, fmi2Warning,
                                 "logStatusWarning", "fmi2SetReal: value %g of vr %u is very large", value[i],
                                 vr[i]);
            status = fmi2Warning;
        }
        switch (vr[i]) {
        case VR_K: c->state.k = value[i]; break;
        case VR_U: c->state.u = value[i]; break;
        default: return unknown_reference(c, "fmi2SetReal", vr[i]);
        }
    }
    return status;
}

EXPORT fmi2Status fmi2GetInteger(fmi2Component component, const fmi2ValueReference vr[], size_t n,
                                 fmi2Integer value[])
{
    Instance *c = (Instance *)component;
    for (size_t i = 0; i < n; i++) {
        if (vr[i] != VR_STEPS) {
            return unknown_reference(c, "fmi2GetInteger", vr[i]);
        }
        value[i] = c->state.steps;
    }
    return fmi2OK;
}

EXPORT fmi2Status fmi2SetInteger(fmi2Component component, const fmi2ValueReference vr[], size_t n,
                                 const fmi2Integer value[])
{
    (void)value;
    Instance *c = (Instance *)component;
    return n == 0 ? fmi2OK : unknown_reference(c, "fmi2SetInteger", vr[0]);
}

EXPORT fmi2Status fmi2GetBoolean(fmi2Component component, const fmi2ValueReference vr[], size_t n,
                                 fmi2Boolean value[])
{
    Instance *c = (Instance *)component;
    for (size_t i = 0; i < n; i++) {
        if (vr[i] != VR_POSITIVE) {
            return unknown_reference(c, "fmi2GetBoolean", vr[i]);
        }
        value[i] = c->state.x > 0.0;
    }
    return fmi2OK;
}

EXPORT fmi2Status fmi2SetBoolean(fmi2Component component, const fmi2ValueReference vr[], size_t n,
                                 const fmi2Boolean value[])
{
    (void)value;
    Instance *c = (Instance *)component;
    return n == 0 ? fmi2OK : unknown_reference(c, "fmi2SetBoolean", vr[0]);
}

EXPORT fmi2Status fmi2GetString(fmi2Component component, const fmi2ValueReference vr[], size_t n,
                                fmi2String value[])
{
    Instance *c = (Instance *)component;
    for (size_t i = 0; i < n; i++) {
        switch (vr[i]) {
        case VR_LABEL: value[i] = c->state.label; break;
        case VR_RESOURCES: value[i] = c->resources; break;
        default: return unknown_reference(c, "fmi2GetString", vr[i]);
        }
    }
    return fmi2OK;
}

EXPORT fmi2Status fmi2SetString(fmi2Component component, const fmi2ValueReference vr[], size_t n,
                                const fmi2String value[])
{
    Instance *c = (Instance *)component;
    for (size_t i = 0; i < n; i++) {
        if (vr[i] != VR_LABEL) {
            return unknown_reference(c, "fmi2SetString", vr[i]);
        }
        copy_text(c->state.label, LABEL_CAPACITY, value[i]);
    }
    return fmi2OK;
}

EXPORT fmi2Status fmi2GetFMUstate(fmi2Component component, fmi2FMUstate *state)
{
    Instance *c = (Instance *)component;
    if (*state == NULL) {
        *state = c->functions->allocateMemory(1, sizeof(State));
        if (*state == NULL) {
            return fmi2Error;
        }
    }
    memcpy(*state, &c->state, sizeof(State));
    return fmi2OK;
}

EXPORT fmi2Status fmi2SetFMUstate(fmi2Component component, fmi2FMUstate state)
{
    memcpy(&((Instance *)component)->state, state, sizeof(State));
    return fmi2OK;
}

EXPORT fmi2Status fmi2FreeFMUstate(fmi2Component component, fmi2FMUstate *state)
{
    ((Instance *)component)->functions->freeMemory(*state);
    *state = NULL;
    return fmi2OK;
}

EXPORT fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate state, size_t *size)
{
    (void)c;
    (void)state;
    *size = sizeof(State);
    return fmi2OK;
}

EXPORT fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate state, fmi2Byte bytes[], size_t size)
{
    (void)c;
    if (size < sizeof(State)) {
        return fmi2Error;
    }
    memcpy(bytes, state, sizeof(State));
    return fmi2OK;
}

EXPORT fmi2Status fmi2DeSerializeFMUstate(fmi2Component component, const fmi2Byte bytes[], size_t size,
                                          fmi2FMUstate *state)
{
    Instance *c = (Instance *)component;
    if (size != sizeof(State)) {
        c->functions->logger(c->functions->componentEnvironment, c->instance_name, fmi2Error, "logStatusError",
                             "fmi2DeSerializeFMUstate: %zu bytes, expected %zu", size, sizeof(State));
        return fmi2Error;
    }
    *state = c->functions->allocateMemory(1, sizeof(State));
    if (*state == NULL) {
        return fmi2Error;
    }
    memcpy(*state, bytes, sizeof(State));
    return fmi2OK;
}

EXPORT fmi2Status fmi2GetDirectionalDerivative(fmi2Component c, const fmi2ValueReference unknown[], size_t n_unknown,
                                               const fmi2ValueReference known[], size_t n_known,
                                               const fmi2Real dv_known[], fmi2Real dv_unknown[])
{
    (void)c; (void)unknown; (void)n_unknown; (void)known; (void)n_known; (void)dv_known; (void)dv_unknown;
    return fmi2Error;
}

EXPORT fmi2Status fmi2SetRealInputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t n,
                                              const fmi2Integer order[], const fmi2Real value[])
{
    (void)c; (void)vr; (void)n; (void)order; (void)value;
    return fmi2Error;
}

EXPORT fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t n,
                                               const fmi2Integer order[], fmi2Real value[])
{
    (void)c; (void)vr; (void)n; (void)order; (void)value;
    return fmi2Error;
}

#ifndef OMIT_DO_STEP
EXPORT fmi2Status fmi2DoStep(fmi2Component component, fmi2Real t, fmi2Real h, fmi2Boolean no_prior)
{
    (void)no_prior;
    Instance *c = (Instance *)component;
    if (!(h > 0.0)) {
        c->functions->logger(c->functions->componentEnvironment, c->instance_name, fmi2Error, "logStatusError",
                             "fmi2DoStep: communication step size %g s at t = %g s is not positive", h, t);
        return fmi2Error;
    }
    c->state.x += c->state.k * c->state.u * h;
    c->state.time = t + h;
    c->state.steps += 1;
    return fmi2OK;
}
#endif

EXPORT fmi2Status fmi2CancelStep(fmi2Component c) { (void)c; return fmi2Error; }

EXPORT fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind s, fmi2Status *value)
{
    (void)c; (void)s; (void)value;
    return fmi2Discard;
}

EXPORT fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind s, fmi2Real *value)
{
    if (s != fmi2LastSuccessfulTime) {
        return fmi2Discard;
    }
    *value = ((Instance *)c)->state.time;
    return fmi2OK;
}

EXPORT fmi2Status fmi2GetIntegerStatus(fmi2Component c, const fmi2StatusKind s, fmi2Integer *value)
{
    (void)c; (void)s; (void)value;
    return fmi2Discard;
}

EXPORT fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind s, fmi2Boolean *value)
{
    (void)c; (void)s; (void)value;
    return fmi2Discard;
}

EXPORT fmi2Status fmi2GetStringStatus(fmi2Component c, const fmi2StatusKind s, fmi2String *value)
{
    (void)c; (void)s; (void)value;
    return fmi2Discard;
}
