/* FMI 3.0 co-simulation wrapper around CasADi-generated step/output functions.
 * Written by cosim.fmu.export; the placeholders @...@ are filled in there.
 * State x advances by fixed internal steps DT: x+ = STEP(x, u, p, dt); y = OUT(x, u, p).
 * Every value lives in the flat array v (parameters, initial states, inputs, outputs,
 * states, dt, as in the FMI 2.0 wrapper); FMI 3.0 variables (scalars or arrays) are slices
 * of it: value reference r covers v[VR_OFF[r]] ... v[VR_OFF[r] + VR_CNT[r] - 1]. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <stdio.h>
#include "fmi3Functions.h"

#define NP @NP@
#define NX @NX@
#define NU @NU@
#define NY @NY@
#define SZ_ARG @SZ_ARG@
#define SZ_RES @SZ_RES@
#define SZ_IW @SZ_IW@
#define SZ_W @SZ_W@
#define I_P 0
#define I_X0 (NP)
#define I_U (NP + NX)
#define I_Y (NP + NX + NU)
#define I_X (NP + NX + NU + NY)
#define I_DT (NP + NX + NU + NY + NX)
#define N_VALUES (I_DT + 1)
#define TOKEN "@GUID@"
#define NVR @NVR@
#define VR_TIME @VR_TIME@

static const double P_START[NP + 1] = {@P_START@};
static const double X0_START[NX + 1] = {@X0_START@};
/* per value reference: first value, number of values */
static const int VR_OFF[NVR] = {@VR_OFF@};
static const int VR_CNT[NVR] = {@VR_CNT@};

typedef struct {
    double v[N_VALUES];
    double time;
    int initialized;
    const casadi_real *arg[SZ_ARG + 1];
    casadi_real *res[SZ_RES + 1];
    casadi_int iw[SZ_IW + 1];
    casadi_real w[SZ_W + 1];
    fmi3LogMessageCallback log;
    fmi3InstanceEnvironment env;
} Model;

typedef struct { double v[N_VALUES]; double time; int initialized; } Snapshot;

static fmi3Status fail(Model *m, const char *msg) {
    if (m && m->log) m->log(m->env, fmi3Error, "logStatusError", msg);
    return fmi3Error;
}

static void compute_outputs(Model *m) {
    m->arg[0] = m->v + I_X; m->arg[1] = m->v + I_U; m->arg[2] = m->v + I_P;
    m->res[0] = m->v + I_Y;
    @OUT@(m->arg, m->res, m->iw, m->w, 0);
}

static void restart(Model *m) {
    int i;
    for (i = 0; i < NP; i++) m->v[I_P + i] = P_START[i];
    for (i = 0; i < NX; i++) m->v[I_X0 + i] = X0_START[i];
    for (i = 0; i < NU; i++) m->v[I_U + i] = 0.0;
    for (i = 0; i < NX; i++) m->v[I_X + i] = X0_START[i];
    m->v[I_DT] = @DT@;
    m->time = 0.0;
    m->initialized = 0;
    compute_outputs(m);
}

const char *fmi3GetVersion(void) { return fmi3Version; }
fmi3Status fmi3SetDebugLogging(fmi3Instance c, fmi3Boolean on, size_t n, const fmi3String cat[]) {
    (void)c; (void)on; (void)n; (void)cat; return fmi3OK;
}

fmi3Instance fmi3InstantiateCoSimulation(
    fmi3String name, fmi3String token, fmi3String resources, fmi3Boolean visible,
    fmi3Boolean logging, fmi3Boolean eventMode, fmi3Boolean earlyReturn,
    const fmi3ValueReference req[], size_t nreq, fmi3InstanceEnvironment env,
    fmi3LogMessageCallback log, fmi3IntermediateUpdateCallback upd) {
    Model *m;
    (void)name; (void)resources; (void)visible; (void)logging; (void)eventMode;
    (void)earlyReturn; (void)req; (void)nreq; (void)upd;
    if (!token || strcmp(token, TOKEN) != 0) return NULL;
    m = (Model *)calloc(1, sizeof(Model));
    if (!m) return NULL;
    m->log = log; m->env = env;
    restart(m);
    return m;
}
void fmi3FreeInstance(fmi3Instance c) { free(c); }

fmi3Status fmi3EnterInitializationMode(fmi3Instance c, fmi3Boolean tolDef, fmi3Float64 tol,
                                       fmi3Float64 start, fmi3Boolean stopDef, fmi3Float64 stop) {
    (void)tolDef; (void)tol; (void)stopDef; (void)stop;
    ((Model *)c)->time = start;
    return fmi3OK;
}
fmi3Status fmi3ExitInitializationMode(fmi3Instance c) {
    Model *m = (Model *)c;
    int i;
    for (i = 0; i < NX; i++) m->v[I_X + i] = m->v[I_X0 + i];
    m->initialized = 1;
    compute_outputs(m);
    return fmi3OK;
}
fmi3Status fmi3EnterStepMode(fmi3Instance c) { (void)c; return fmi3OK; }
fmi3Status fmi3Terminate(fmi3Instance c) { (void)c; return fmi3OK; }
fmi3Status fmi3Reset(fmi3Instance c) { restart((Model *)c); return fmi3OK; }

fmi3Status fmi3GetFloat64(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr,
                          fmi3Float64 values[], size_t nvalues) {
    Model *m = (Model *)c;
    size_t i, idx = 0;
    int k;
    for (i = 0; i < nvr; i++) {
        if (vr[i] == VR_TIME) {
            if (idx + 1 > nvalues) return fail(m, "fmi3GetFloat64: nValues too small");
            values[idx++] = m->time;
            continue;
        }
        if (vr[i] >= NVR) return fail(m, "fmi3GetFloat64: unknown value reference");
        if (idx + VR_CNT[vr[i]] > nvalues) return fail(m, "fmi3GetFloat64: nValues too small");
        for (k = 0; k < VR_CNT[vr[i]]; k++) values[idx++] = m->v[VR_OFF[vr[i]] + k];
    }
    if (idx != nvalues) return fail(m, "fmi3GetFloat64: nValues does not match the variables");
    return fmi3OK;
}

fmi3Status fmi3SetFloat64(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr,
                          const fmi3Float64 values[], size_t nvalues) {
    Model *m = (Model *)c;
    size_t i, idx = 0;
    int k, off;
    for (i = 0; i < nvr; i++) {
        if (vr[i] >= NVR) return fail(m, "fmi3SetFloat64: unknown or read-only value reference");
        off = VR_OFF[vr[i]];
        if (off >= I_Y && off < I_DT) return fail(m, "fmi3SetFloat64: variable is not settable");
        if ((off == I_DT || (off >= I_X0 && off < I_U)) && m->initialized)
            return fail(m, "fmi3SetFloat64: fixed parameters cannot change after initialization");
        if (idx + VR_CNT[vr[i]] > nvalues) return fail(m, "fmi3SetFloat64: nValues too small");
        for (k = 0; k < VR_CNT[vr[i]]; k++) m->v[off + k] = values[idx++];
    }
    if (idx != nvalues) return fail(m, "fmi3SetFloat64: nValues does not match the variables");
    if (m->initialized) compute_outputs(m);
    return fmi3OK;
}

fmi3Status fmi3DoStep(fmi3Instance c, fmi3Float64 t, fmi3Float64 h, fmi3Boolean noPrior,
                      fmi3Boolean *event, fmi3Boolean *terminate, fmi3Boolean *early,
                      fmi3Float64 *last) {
    Model *m = (Model *)c;
    double dt = m->v[I_DT];
    long long k, n = llround(h / dt);
    casadi_real xn[NX + 1];
    int i;
    (void)t; (void)noPrior;
    *event = fmi3False; *terminate = fmi3False; *early = fmi3False; *last = m->time;
    if (n < 0 || fabs((double)n * dt - h) > 1e-9 * fmax(fabs(h), dt))
        return fail(m, "fmi3DoStep: the communication step must be a whole number of internal steps dt");
    for (k = 0; k < n; k++) {
        m->arg[0] = m->v + I_X; m->arg[1] = m->v + I_U; m->arg[2] = m->v + I_P; m->arg[3] = &dt;
        m->res[0] = xn;
        @STEP@(m->arg, m->res, m->iw, m->w, 0);
        for (i = 0; i < NX; i++) m->v[I_X + i] = xn[i];
    }
    m->time += h;
    *last = m->time;
    compute_outputs(m);
    return fmi3OK;
}

fmi3Status fmi3GetFMUState(fmi3Instance c, fmi3FMUState *state) {
    Model *m = (Model *)c;
    Snapshot *s = *state ? (Snapshot *)*state : (Snapshot *)malloc(sizeof(Snapshot));
    if (!s) return fmi3Error;
    memcpy(s->v, m->v, sizeof(m->v));
    s->time = m->time; s->initialized = m->initialized;
    *state = s;
    return fmi3OK;
}
fmi3Status fmi3SetFMUState(fmi3Instance c, fmi3FMUState state) {
    Model *m = (Model *)c;
    Snapshot *s = (Snapshot *)state;
    if (!s) return fmi3Error;
    memcpy(m->v, s->v, sizeof(m->v));
    m->time = s->time; m->initialized = s->initialized;
    return fmi3OK;
}
fmi3Status fmi3FreeFMUState(fmi3Instance c, fmi3FMUState *state) {
    (void)c; free(*state); *state = NULL; return fmi3OK;
}

/* only Float64 variables: every other type's access is an error */
#define NO_TYPE(T, CT)                                                                       \
fmi3Status fmi3Get##T(fmi3Instance c, const fmi3ValueReference vr[], size_t n, CT v[],       \
                      size_t nv) { (void)vr; (void)v; (void)nv;                              \
    return n ? fail((Model *)c, "fmi3Get" #T ": this FMU has Float64 variables only") : fmi3OK; } \
fmi3Status fmi3Set##T(fmi3Instance c, const fmi3ValueReference vr[], size_t n, const CT v[], \
                      size_t nv) { (void)vr; (void)v; (void)nv;                              \
    return n ? fail((Model *)c, "fmi3Set" #T ": this FMU has Float64 variables only") : fmi3OK; }
NO_TYPE(Float32, fmi3Float32)
NO_TYPE(Int8, fmi3Int8)
NO_TYPE(UInt8, fmi3UInt8)
NO_TYPE(Int16, fmi3Int16)
NO_TYPE(UInt16, fmi3UInt16)
NO_TYPE(Int32, fmi3Int32)
NO_TYPE(UInt32, fmi3UInt32)
NO_TYPE(Int64, fmi3Int64)
NO_TYPE(UInt64, fmi3UInt64)
NO_TYPE(Boolean, fmi3Boolean)
NO_TYPE(String, fmi3String)
fmi3Status fmi3GetBinary(fmi3Instance c, const fmi3ValueReference vr[], size_t n, size_t s[],
                         fmi3Binary v[], size_t nv) {
    (void)vr; (void)s; (void)v; (void)nv;
    return n ? fail((Model *)c, "fmi3GetBinary: this FMU has Float64 variables only") : fmi3OK;
}
fmi3Status fmi3SetBinary(fmi3Instance c, const fmi3ValueReference vr[], size_t n,
                         const size_t s[], const fmi3Binary v[], size_t nv) {
    (void)vr; (void)s; (void)v; (void)nv;
    return n ? fail((Model *)c, "fmi3SetBinary: this FMU has Float64 variables only") : fmi3OK;
}
fmi3Status fmi3EnterConfigurationMode(fmi3Instance c) { (void)c; return fmi3Error; }
fmi3Status fmi3ExitConfigurationMode(fmi3Instance c) { (void)c; return fmi3Error; }

@UNSUPPORTED@
