/* FMI 2.0 co-simulation test FMU "typed2": inputs, outputs and parameters of every FMI 2.0
 * type (Real, Integer, Boolean, String, Enumeration) and a structured vector v[0..2].
 * Written for loco-cosim's importer tests (tests/cosim/test_fmu_types.py). At the end of
 * every doStep, from the inputs held over the step:
 *   y = gain * x, k_out = k + offset, b_out = !b, s_out = prefix + s, e_out = e,
 *   w[i] = gain * v[i], steps = number of doStep calls. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "fmi2Functions.h"

#define GUID "{5e2a9c1f-typed2-loco-cosim-0000000002}"
#define SLEN 256
/* Real: 0 gain, 1 x, 2-4 v[0..2], 5 y, 6-8 w[0..2]; Integer: 0 offset, 1 k, 2 k_out,
 * 3 steps, 4 level (enum parameter), 5 e, 6 e_out; Boolean: 0 b, 1 b_out;
 * String: 0 prefix, 1 s, 2 s_out */
#define NR 9
#define NI 7
enum { INSTANTIATED, INIT, STEP };

typedef struct {
    fmi2Real r[NR]; fmi2Integer i[NI]; fmi2Boolean b[2]; char s[3][SLEN];
} Values;

typedef struct {
    Values x;
    int state;
    const char *sp[3];
    fmi2CallbackFunctions cb;
    char name[128];
} Model;

static fmi2Status fail(Model *m, const char *msg) {
    if (m->cb.logger) m->cb.logger(m->cb.componentEnvironment, m->name, fmi2Error, "error", msg);
    return fmi2Error;
}

static void defaults(Model *m) {
    memset(&m->x, 0, sizeof m->x);
    m->x.r[0] = 2.0; m->x.i[0] = 10; m->x.i[4] = 1; m->x.i[5] = 1;
    strcpy(m->x.s[0], "got ");
}

static void outputs(Model *m) {
    Values *x = &m->x;
    int k;
    x->r[5] = x->r[0] * x->r[1];
    for (k = 0; k < 3; k++) x->r[6 + k] = x->r[0] * x->r[2 + k];
    x->i[2] = x->i[1] + x->i[0];
    x->i[6] = x->i[5];
    x->b[1] = !x->b[0];
    snprintf(x->s[2], SLEN, "%.120s%.120s", x->s[0], x->s[1]);
}

const char *fmi2GetTypesPlatform(void) { return fmi2TypesPlatform; }
const char *fmi2GetVersion(void) { return fmi2Version; }
fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean on, size_t n, const fmi2String cat[]) {
    (void)c; (void)on; (void)n; (void)cat; return fmi2OK;
}
fmi2Component fmi2Instantiate(fmi2String name, fmi2Type type, fmi2String guid, fmi2String loc,
                              const fmi2CallbackFunctions *cb, fmi2Boolean vis, fmi2Boolean log) {
    Model *m;
    (void)loc; (void)vis; (void)log;
    if (type != fmi2CoSimulation || !guid || strcmp(guid, GUID) != 0) return NULL;
    m = (Model *)calloc(1, sizeof(Model));
    if (!m) return NULL;
    if (cb) m->cb = *cb;
    strncpy(m->name, name ? name : "typed2", sizeof(m->name) - 1);
    defaults(m);
    return m;
}
void fmi2FreeInstance(fmi2Component c) { free(c); }
fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean a, fmi2Real b, fmi2Real t0,
                               fmi2Boolean d, fmi2Real e) {
    (void)c; (void)a; (void)b; (void)t0; (void)d; (void)e; return fmi2OK;
}
fmi2Status fmi2EnterInitializationMode(fmi2Component c) {
    Model *m = (Model *)c;
    if (m->state != INSTANTIATED) return fail(m, "fmi2EnterInitializationMode: illegal call sequence");
    m->state = INIT; return fmi2OK;
}
fmi2Status fmi2ExitInitializationMode(fmi2Component c) {
    Model *m = (Model *)c;
    if (m->state != INIT) return fail(m, "fmi2ExitInitializationMode: illegal call sequence");
    if (m->x.i[4] < 1 || m->x.i[4] > 3) return fail(m, "level must be 1, 2 or 3");
    outputs(m); m->state = STEP; return fmi2OK;
}
fmi2Status fmi2Terminate(fmi2Component c) {
    Model *m = (Model *)c;
    if (m->state != STEP) return fail(m, "fmi2Terminate: illegal call sequence");
    return fmi2OK;
}
fmi2Status fmi2Reset(fmi2Component c) {
    Model *m = (Model *)c; defaults(m); m->state = INSTANTIATED; return fmi2OK;
}

fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Real v[]) {
    Model *m = (Model *)c; size_t k;
    for (k = 0; k < n; k++) { if (vr[k] >= NR) return fail(m, "fmi2GetReal: bad reference"); v[k] = m->x.r[vr[k]]; }
    return fmi2OK;
}
fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Real v[]) {
    Model *m = (Model *)c; size_t k;
    for (k = 0; k < n; k++) { if (vr[k] >= 5) return fail(m, "fmi2SetReal: not settable"); m->x.r[vr[k]] = v[k]; }
    if (m->state != INSTANTIATED) outputs(m);
    return fmi2OK;
}
fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Integer v[]) {
    Model *m = (Model *)c; size_t k;
    for (k = 0; k < n; k++) { if (vr[k] >= NI) return fail(m, "fmi2GetInteger: bad reference"); v[k] = m->x.i[vr[k]]; }
    return fmi2OK;
}
fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Integer v[]) {
    Model *m = (Model *)c; size_t k;
    for (k = 0; k < n; k++) {
        if (!(vr[k] == 0 || vr[k] == 1 || vr[k] == 4 || vr[k] == 5)) return fail(m, "fmi2SetInteger: not settable");
        if (vr[k] == 4 && m->state == STEP) return fail(m, "fmi2SetInteger: level is fixed");
        if (vr[k] == 5 && (v[k] < 1 || v[k] > 3)) return fail(m, "fmi2SetInteger: e must be 1, 2 or 3");
        m->x.i[vr[k]] = v[k];
    }
    if (m->state != INSTANTIATED) outputs(m);
    return fmi2OK;
}
fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Boolean v[]) {
    Model *m = (Model *)c; size_t k;
    for (k = 0; k < n; k++) { if (vr[k] >= 2) return fail(m, "fmi2GetBoolean: bad reference"); v[k] = m->x.b[vr[k]]; }
    return fmi2OK;
}
fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Boolean v[]) {
    Model *m = (Model *)c; size_t k;
    for (k = 0; k < n; k++) { if (vr[k] != 0) return fail(m, "fmi2SetBoolean: not settable"); m->x.b[0] = v[k]; }
    if (m->state != INSTANTIATED) outputs(m);
    return fmi2OK;
}
fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2String v[]) {
    Model *m = (Model *)c; size_t k;
    for (k = 0; k < n; k++) { if (vr[k] >= 3) return fail(m, "fmi2GetString: bad reference"); v[k] = m->x.s[vr[k]]; }
    return fmi2OK;
}
fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2String v[]) {
    Model *m = (Model *)c; size_t k;
    for (k = 0; k < n; k++) {
        if (vr[k] >= 2 || !v[k] || strlen(v[k]) >= SLEN) return fail(m, "fmi2SetString: not settable");
        if (vr[k] == 0 && m->state == STEP) return fail(m, "fmi2SetString: prefix is fixed");
        strcpy(m->x.s[vr[k]], v[k]);
    }
    if (m->state != INSTANTIATED) outputs(m);
    return fmi2OK;
}

fmi2Status fmi2DoStep(fmi2Component c, fmi2Real t, fmi2Real h, fmi2Boolean noPrior) {
    Model *m = (Model *)c;
    (void)t; (void)noPrior;
    if (m->state != STEP || h < 0) return fail(m, "fmi2DoStep: illegal call");
    m->x.i[3] += 1;
    outputs(m);
    return fmi2OK;
}

fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate *s) {
    Values *v = *s ? (Values *)*s : (Values *)malloc(sizeof(Values));
    if (!v) return fmi2Error;
    *v = ((Model *)c)->x; *s = v; return fmi2OK;
}
fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate s) {
    if (!s) return fmi2Error;
    ((Model *)c)->x = *(Values *)s; return fmi2OK;
}
fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate *s) { (void)c; free(*s); *s = NULL; return fmi2OK; }
fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate s, size_t *n) { (void)c; (void)s; (void)n; return fmi2Error; }
fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate s, fmi2Byte b[], size_t n) { (void)c; (void)s; (void)b; (void)n; return fmi2Error; }
fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const fmi2Byte b[], size_t n, fmi2FMUstate *s) { (void)c; (void)b; (void)n; (void)s; return fmi2Error; }
fmi2Status fmi2GetDirectionalDerivative(fmi2Component c, const fmi2ValueReference u[], size_t nu,
                                        const fmi2ValueReference z[], size_t nz,
                                        const fmi2Real du[], fmi2Real dz[]) {
    (void)c; (void)u; (void)nu; (void)z; (void)nz; (void)du; (void)dz; return fmi2Error;
}
fmi2Status fmi2SetRealInputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t n,
                                       const fmi2Integer o[], const fmi2Real v[]) {
    (void)c; (void)vr; (void)n; (void)o; (void)v; return fmi2Error;
}
fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t n,
                                        const fmi2Integer o[], fmi2Real v[]) {
    (void)c; (void)vr; (void)n; (void)o; (void)v; return fmi2Error;
}
fmi2Status fmi2CancelStep(fmi2Component c) { (void)c; return fmi2Error; }
fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind s, fmi2Status *v) { (void)c; (void)s; *v = fmi2OK; return fmi2OK; }
fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind s, fmi2Real *v) { (void)c; (void)s; (void)v; return fmi2Discard; }
fmi2Status fmi2GetIntegerStatus(fmi2Component c, const fmi2StatusKind s, fmi2Integer *v) { (void)c; (void)s; (void)v; return fmi2Discard; }
fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind s, fmi2Boolean *v) { (void)c; (void)s; (void)v; return fmi2Discard; }
fmi2Status fmi2GetStringStatus(fmi2Component c, const fmi2StatusKind s, fmi2String *v) { (void)c; (void)s; (void)v; return fmi2Discard; }
