/* FMI 2.0 co-simulation wrapper around CasADi-generated step/output functions.
 * Written by cosim.fmu.export; the placeholders @...@ are filled in there.
 * State x advances by fixed internal steps DT: x+ = STEP(x, u, p, dt); y = OUT(x, u, p). */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "fmi2Functions.h"

#define NP @NP@
#define NX @NX@
#define NU @NU@
#define NY @NY@
#define SZ_ARG @SZ_ARG@
#define SZ_RES @SZ_RES@
#define SZ_IW @SZ_IW@
#define SZ_W @SZ_W@
#define VR_P 0
#define VR_X0 (NP)
#define VR_U (NP + NX)
#define VR_Y (NP + NX + NU)
#define VR_X (NP + NX + NU + NY)
#define VR_DT (NP + NX + NU + NY + NX)
#define N_VARS (VR_DT + 1)
#define GUID "@GUID@"

static const double P_START[NP + 1] = {@P_START@};
static const double X0_START[NX + 1] = {@X0_START@};

typedef struct {
    double v[N_VARS];           /* every variable by value reference */
    double time;
    int initialized;
    const casadi_real *arg[SZ_ARG + 1];
    casadi_real *res[SZ_RES + 1];
    casadi_int iw[SZ_IW + 1];
    casadi_real w[SZ_W + 1];
    fmi2CallbackFunctions cb;
    char name[256];
} Model;

typedef struct { double v[N_VARS]; double time; int initialized; } Snapshot;

static void logmsg(Model *m, fmi2Status s, const char *msg) {
    if (m->cb.logger) m->cb.logger(m->cb.componentEnvironment, m->name, s, "error", msg);
}

static void compute_outputs(Model *m) {
    m->arg[0] = m->v + VR_X; m->arg[1] = m->v + VR_U; m->arg[2] = m->v + VR_P;
    m->res[0] = m->v + VR_Y;
    @OUT@(m->arg, m->res, m->iw, m->w, 0);
}

static void restart(Model *m) {
    int i;
    for (i = 0; i < NP; i++) m->v[VR_P + i] = P_START[i];
    for (i = 0; i < NX; i++) m->v[VR_X0 + i] = X0_START[i];
    for (i = 0; i < NU; i++) m->v[VR_U + i] = 0.0;
    for (i = 0; i < NX; i++) m->v[VR_X + i] = X0_START[i];
    m->v[VR_DT] = @DT@;
    m->time = 0.0;
    m->initialized = 0;
    compute_outputs(m);
}

const char *fmi2GetTypesPlatform(void) { return fmi2TypesPlatform; }
const char *fmi2GetVersion(void) { return fmi2Version; }
fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean on, size_t n, const fmi2String cat[]) {
    (void)c; (void)on; (void)n; (void)cat; return fmi2OK;
}

fmi2Component fmi2Instantiate(fmi2String name, fmi2Type type, fmi2String guid,
                              fmi2String location, const fmi2CallbackFunctions *cb,
                              fmi2Boolean visible, fmi2Boolean logging) {
    Model *m;
    (void)location; (void)visible; (void)logging;
    if (type != fmi2CoSimulation || !guid || strcmp(guid, GUID) != 0) return NULL;
    m = (Model *)calloc(1, sizeof(Model));
    if (!m) return NULL;
    if (cb) m->cb = *cb;
    strncpy(m->name, name ? name : "fmu", sizeof(m->name) - 1);
    restart(m);
    return m;
}

void fmi2FreeInstance(fmi2Component c) { free(c); }

fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean tolDef, fmi2Real tol,
                               fmi2Real start, fmi2Boolean stopDef, fmi2Real stop) {
    (void)tolDef; (void)tol; (void)stopDef; (void)stop;
    ((Model *)c)->time = start;
    return fmi2OK;
}

fmi2Status fmi2EnterInitializationMode(fmi2Component c) { (void)c; return fmi2OK; }

fmi2Status fmi2ExitInitializationMode(fmi2Component c) {
    Model *m = (Model *)c;
    int i;
    for (i = 0; i < NX; i++) m->v[VR_X + i] = m->v[VR_X0 + i];
    m->initialized = 1;
    compute_outputs(m);
    return fmi2OK;
}

fmi2Status fmi2Terminate(fmi2Component c) { (void)c; return fmi2OK; }
fmi2Status fmi2Reset(fmi2Component c) { restart((Model *)c); return fmi2OK; }

fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Real value[]) {
    Model *m = (Model *)c;
    size_t i;
    for (i = 0; i < n; i++) {
        if (vr[i] >= N_VARS) { logmsg(m, fmi2Error, "fmi2GetReal: unknown value reference"); return fmi2Error; }
        value[i] = m->v[vr[i]];
    }
    return fmi2OK;
}

fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Real value[]) {
    Model *m = (Model *)c;
    size_t i;
    for (i = 0; i < n; i++) {
        if (vr[i] >= N_VARS || (vr[i] >= VR_Y && vr[i] < VR_DT)) {
            logmsg(m, fmi2Error, "fmi2SetReal: value reference is not settable");
            return fmi2Error;
        }
        if (vr[i] == VR_DT && m->initialized) {
            logmsg(m, fmi2Error, "fmi2SetReal: the internal step dt is fixed after initialization");
            return fmi2Error;
        }
        m->v[vr[i]] = value[i];
    }
    if (m->initialized) compute_outputs(m);
    return fmi2OK;
}

fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Integer v[]) {
    (void)c; (void)vr; (void)v; return n ? fmi2Error : fmi2OK;
}
fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Boolean v[]) {
    (void)c; (void)vr; (void)v; return n ? fmi2Error : fmi2OK;
}
fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2String v[]) {
    (void)c; (void)vr; (void)v; return n ? fmi2Error : fmi2OK;
}
fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Integer v[]) {
    (void)c; (void)vr; (void)v; return n ? fmi2Error : fmi2OK;
}
fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Boolean v[]) {
    (void)c; (void)vr; (void)v; return n ? fmi2Error : fmi2OK;
}
fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2String v[]) {
    (void)c; (void)vr; (void)v; return n ? fmi2Error : fmi2OK;
}

fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate *state) {
    Model *m = (Model *)c;
    Snapshot *s = *state ? (Snapshot *)*state : (Snapshot *)malloc(sizeof(Snapshot));
    if (!s) return fmi2Error;
    memcpy(s->v, m->v, sizeof(m->v));
    s->time = m->time;
    s->initialized = m->initialized;
    *state = s;
    return fmi2OK;
}
fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate state) {
    Model *m = (Model *)c;
    Snapshot *s = (Snapshot *)state;
    if (!s) return fmi2Error;
    memcpy(m->v, s->v, sizeof(m->v));
    m->time = s->time;
    m->initialized = s->initialized;
    return fmi2OK;
}
fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate *state) {
    (void)c; free(*state); *state = NULL; return fmi2OK;
}
fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate s, size_t *size) {
    (void)c; (void)s; *size = sizeof(Snapshot); return fmi2OK;
}
fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate s, fmi2Byte buf[], size_t size) {
    (void)c;
    if (size < sizeof(Snapshot)) return fmi2Error;
    memcpy(buf, s, sizeof(Snapshot));
    return fmi2OK;
}
fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const fmi2Byte buf[], size_t size, fmi2FMUstate *s) {
    (void)c;
    if (size < sizeof(Snapshot)) return fmi2Error;
    if (!*s) *s = malloc(sizeof(Snapshot));
    if (!*s) return fmi2Error;
    memcpy(*s, buf, sizeof(Snapshot));
    return fmi2OK;
}
fmi2Status fmi2GetDirectionalDerivative(fmi2Component c, const fmi2ValueReference u[], size_t nu,
                                        const fmi2ValueReference z[], size_t nz,
                                        const fmi2Real du[], fmi2Real dz[]) {
    (void)c; (void)u; (void)nu; (void)z; (void)nz; (void)du; (void)dz; return fmi2Error;
}
fmi2Status fmi2SetRealInputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t n,
                                       const fmi2Integer order[], const fmi2Real value[]) {
    (void)c; (void)vr; (void)n; (void)order; (void)value; return fmi2Error;
}
fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t n,
                                        const fmi2Integer order[], fmi2Real value[]) {
    (void)c; (void)vr; (void)n; (void)order; (void)value; return fmi2Error;
}

fmi2Status fmi2DoStep(fmi2Component c, fmi2Real t, fmi2Real h, fmi2Boolean noSetPrior) {
    Model *m = (Model *)c;
    double dt = m->v[VR_DT];
    long long k, n = llround(h / dt);
    casadi_real xn[NX + 1];
    int i;
    (void)t; (void)noSetPrior;
    if (n < 0 || fabs((double)n * dt - h) > 1e-9 * fmax(fabs(h), dt)) {
        logmsg(m, fmi2Error, "fmi2DoStep: the communication step must be a whole number of internal steps dt");
        return fmi2Error;
    }
    for (k = 0; k < n; k++) {
        m->arg[0] = m->v + VR_X; m->arg[1] = m->v + VR_U; m->arg[2] = m->v + VR_P; m->arg[3] = &dt;
        m->res[0] = xn;
        @STEP@(m->arg, m->res, m->iw, m->w, 0);
        for (i = 0; i < NX; i++) m->v[VR_X + i] = xn[i];
    }
    m->time += h;
    compute_outputs(m);
    return fmi2OK;
}

fmi2Status fmi2CancelStep(fmi2Component c) { (void)c; return fmi2Error; }
fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind s, fmi2Status *v) {
    (void)c; (void)s; *v = fmi2OK; return fmi2OK;
}
fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind s, fmi2Real *v) {
    Model *m = (Model *)c;
    if (s == fmi2LastSuccessfulTime) { *v = m->time; return fmi2OK; }
    return fmi2Discard;
}
fmi2Status fmi2GetIntegerStatus(fmi2Component c, const fmi2StatusKind s, fmi2Integer *v) {
    (void)c; (void)s; (void)v; return fmi2Discard;
}
fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind s, fmi2Boolean *v) {
    (void)c; (void)s; *v = fmi2False; return fmi2Discard;
}
fmi2Status fmi2GetStringStatus(fmi2Component c, const fmi2StatusKind s, fmi2String *v) {
    (void)c; (void)s; (void)v; return fmi2Discard;
}
