/* FMI 3.0 co-simulation test FMU "typed3": one input and one output of every FMI 3.0 type,
 * array variables (fixed and structural-parameter dimensions) and parameters of several
 * types. Written for loco-cosim's importer tests (tests/cosim/test_fmu_types.py).
 * Outputs are computed from the inputs held over a step, at the end of every doStep:
 *   numeric out = in + 1 (Float64: gain * in), Boolean out = !in, String out = prefix + in,
 *   Binary out = the input bytes reversed, Enumeration out = in,
 *   a_out = gain * a (fixed [3]), v_out = running sum of v (structural [n]),
 *   m_out = transpose of m (Int32 [2][2]), steps = number of doStep calls (Int32). */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "fmi3Functions.h"

#define TOKEN "{b7c4a1d0-typed3-loco-cosim-0000000003}"
#define NMAX 8
#define SLEN 256

enum { VR_TIME, VR_GAIN, VR_N, VR_PREFIX, VR_LEVEL,
       VR_F32, VR_F64, VR_I8, VR_U8, VR_I16, VR_U16, VR_I32, VR_U32, VR_I64, VR_U64,
       VR_B, VR_S, VR_BIN, VR_E, VR_A, VR_V, VR_M,
       VR_F32o, VR_F64o, VR_I8o, VR_U8o, VR_I16o, VR_U16o, VR_I32o, VR_U32o, VR_I64o, VR_U64o,
       VR_Bo, VR_So, VR_BINo, VR_Eo, VR_Ao, VR_Vo, VR_Mo, VR_STEPS, NVR };

enum { CONFIG, INSTANTIATED, INIT, STEP };

typedef struct {
    double time, gain; uint64_t n; char prefix[SLEN]; int64_t level;
    float f32[2]; double f64[2]; int8_t i8[2]; uint8_t u8[2]; int16_t i16[2]; uint16_t u16[2];
    int32_t i32[2]; uint32_t u32[2]; int64_t i64[2]; uint64_t u64[2];
    fmi3Boolean b[2]; char s[2][SLEN]; uint8_t bin[2][SLEN]; size_t binlen[2]; int64_t e[2];
    double a[2][3]; double v[2][NMAX]; int32_t m[2][4]; int32_t steps;
} Values;

typedef struct {
    Values x;
    int state;
    fmi3LogMessageCallback log;
    fmi3InstanceEnvironment env;
} Model;

static fmi3Status fail(Model *m, const char *what, fmi3ValueReference vr) {
    char msg[300];
    snprintf(msg, sizeof msg, "%s: value reference %u not allowed here", what, (unsigned)vr);
    if (m && m->log) m->log(m->env, fmi3Error, "logStatusError", msg);
    return fmi3Error;
}

static void defaults(Model *m) {
    memset(&m->x, 0, sizeof m->x);
    m->x.gain = 2.0; m->x.n = 2; strcpy(m->x.prefix, "got "); m->x.level = 1;
    m->x.e[0] = m->x.e[1] = 1;
    m->x.binlen[0] = 3; memcpy(m->x.bin[0], "foo", 3);
}

static void outputs(Model *m) {
    Values *x = &m->x;
    size_t k, i;
    x->f32[1] = x->f32[0] + 1; x->f64[1] = x->gain * x->f64[0];
    x->i8[1] = (int8_t)(x->i8[0] + 1); x->u8[1] = (uint8_t)(x->u8[0] + 1);
    x->i16[1] = (int16_t)(x->i16[0] + 1); x->u16[1] = (uint16_t)(x->u16[0] + 1);
    x->i32[1] = x->i32[0] + 1; x->u32[1] = x->u32[0] + 1;
    x->i64[1] = x->i64[0] + 1; x->u64[1] = x->u64[0] + 1;
    x->b[1] = !x->b[0];
    snprintf(x->s[1], SLEN, "%s%s", x->prefix, x->s[0]);
    x->binlen[1] = x->binlen[0];
    for (k = 0; k < x->binlen[0]; k++) x->bin[1][k] = x->bin[0][x->binlen[0] - 1 - k];
    x->e[1] = x->e[0];
    for (k = 0; k < 3; k++) x->a[1][k] = x->gain * x->a[0][k];
    for (k = 0; k < x->n; k++) x->v[1][k] = x->v[0][k] + (k ? x->v[1][k - 1] : 0.0);
    for (i = 0; i < 2; i++) for (k = 0; k < 2; k++) x->m[1][2 * i + k] = x->m[0][2 * k + i];
}

/* storage of a numeric value reference: pointer, element count, element size */
static void *slot(Model *m, fmi3ValueReference vr, size_t *cnt, int *settable) {
    Values *x = &m->x;
    *cnt = 1;
    *settable = (vr >= VR_F32 && vr <= VR_M) || vr == VR_GAIN || vr == VR_LEVEL;
    switch (vr) {
    case VR_TIME: return &x->time;  case VR_GAIN: return &x->gain;
    case VR_N: *settable = m->state == CONFIG; return &x->n;
    case VR_LEVEL: return &x->level;
    case VR_F32: return &x->f32[0]; case VR_F32o: return &x->f32[1];
    case VR_F64: return &x->f64[0]; case VR_F64o: return &x->f64[1];
    case VR_I8: return &x->i8[0];   case VR_I8o: return &x->i8[1];
    case VR_U8: return &x->u8[0];   case VR_U8o: return &x->u8[1];
    case VR_I16: return &x->i16[0]; case VR_I16o: return &x->i16[1];
    case VR_U16: return &x->u16[0]; case VR_U16o: return &x->u16[1];
    case VR_I32: return &x->i32[0]; case VR_I32o: return &x->i32[1];
    case VR_U32: return &x->u32[0]; case VR_U32o: return &x->u32[1];
    case VR_I64: return &x->i64[0]; case VR_I64o: return &x->i64[1];
    case VR_U64: return &x->u64[0]; case VR_U64o: return &x->u64[1];
    case VR_B: return &x->b[0];     case VR_Bo: return &x->b[1];
    case VR_E: return &x->e[0];     case VR_Eo: return &x->e[1];
    case VR_A: *cnt = 3; return x->a[0];  case VR_Ao: *cnt = 3; return x->a[1];
    case VR_V: *cnt = x->n; return x->v[0]; case VR_Vo: *cnt = x->n; return x->v[1];
    case VR_M: *cnt = 4; return x->m[0];  case VR_Mo: *cnt = 4; return x->m[1];
    case VR_STEPS: return &x->steps;
    default: return NULL;
    }
}

/* which FMI type each numeric value reference has */
static int vr_type(fmi3ValueReference vr) {
    switch (vr) {
    case VR_TIME: case VR_GAIN: case VR_F64: case VR_F64o: case VR_A: case VR_Ao:
    case VR_V: case VR_Vo: return 'd';
    case VR_F32: case VR_F32o: return 'f';
    case VR_I8: case VR_I8o: return 1;    case VR_U8: case VR_U8o: return 2;
    case VR_I16: case VR_I16o: return 3;  case VR_U16: case VR_U16o: return 4;
    case VR_I32: case VR_I32o: case VR_M: case VR_Mo: case VR_STEPS: return 5;
    case VR_U32: case VR_U32o: return 6;
    case VR_I64: case VR_I64o: case VR_E: case VR_Eo: case VR_LEVEL: return 7;
    case VR_U64: case VR_U64o: case VR_N: return 8;
    case VR_B: case VR_Bo: return 'b';
    default: return 0;
    }
}

#define ACCESS(NAME, CT, TYPE)                                                              \
fmi3Status fmi3Get##NAME(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr,         \
                         CT values[], size_t nv) {                                          \
    Model *m = (Model *)c; size_t i, k, idx = 0, cnt; int settable;                         \
    for (i = 0; i < nvr; i++) {                                                             \
        CT *p = vr_type(vr[i]) == TYPE ? (CT *)slot(m, vr[i], &cnt, &settable) : NULL;      \
        if (!p || idx + cnt > nv) return fail(m, "fmi3Get" #NAME, vr[i]);                   \
        for (k = 0; k < cnt; k++) values[idx++] = p[k];                                     \
    }                                                                                       \
    return idx == nv ? fmi3OK : fail(m, "fmi3Get" #NAME " (nValues)", 0);                   \
}                                                                                           \
fmi3Status fmi3Set##NAME(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr,         \
                         const CT values[], size_t nv) {                                    \
    Model *m = (Model *)c; size_t i, k, idx = 0, cnt; int settable;                         \
    for (i = 0; i < nvr; i++) {                                                             \
        CT *p = vr_type(vr[i]) == TYPE ? (CT *)slot(m, vr[i], &cnt, &settable) : NULL;      \
        if (!p || !settable || idx + cnt > nv) return fail(m, "fmi3Set" #NAME, vr[i]);      \
        if (vr[i] == VR_N && ((double)values[idx] < 1 || (double)values[idx] > NMAX))                       \
            return fail(m, "fmi3Set" #NAME " (n must be in 1..8)", vr[i]);                  \
        if ((vr[i] == VR_E || vr[i] == VR_LEVEL) && ((double)values[idx] < 1 || (double)values[idx] > 3))   \
            return fail(m, "fmi3Set" #NAME " (enumeration items are 1..3)", vr[i]);         \
        for (k = 0; k < cnt; k++) p[k] = values[idx++];                                     \
    }                                                                                       \
    if (m->state == STEP || m->state == INIT) outputs(m);                                   \
    return idx == nv ? fmi3OK : fail(m, "fmi3Set" #NAME " (nValues)", 0);                   \
}

ACCESS(Float64, fmi3Float64, 'd')
ACCESS(Float32, fmi3Float32, 'f')
ACCESS(Int8, fmi3Int8, 1)
ACCESS(UInt8, fmi3UInt8, 2)
ACCESS(Int16, fmi3Int16, 3)
ACCESS(UInt16, fmi3UInt16, 4)
ACCESS(Int32, fmi3Int32, 5)
ACCESS(UInt32, fmi3UInt32, 6)
ACCESS(Int64, fmi3Int64, 7)
ACCESS(UInt64, fmi3UInt64, 8)
ACCESS(Boolean, fmi3Boolean, 'b')

fmi3Status fmi3GetString(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr,
                         fmi3String values[], size_t nv) {
    Model *m = (Model *)c; size_t i;
    if (nv != nvr) return fail(m, "fmi3GetString (nValues)", 0);
    for (i = 0; i < nvr; i++) {
        if (vr[i] == VR_S) values[i] = m->x.s[0];
        else if (vr[i] == VR_So) values[i] = m->x.s[1];
        else if (vr[i] == VR_PREFIX) values[i] = m->x.prefix;
        else return fail(m, "fmi3GetString", vr[i]);
    }
    return fmi3OK;
}
fmi3Status fmi3SetString(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr,
                         const fmi3String values[], size_t nv) {
    Model *m = (Model *)c; size_t i;
    if (nv != nvr) return fail(m, "fmi3SetString (nValues)", 0);
    for (i = 0; i < nvr; i++) {
        char *dst = vr[i] == VR_S ? m->x.s[0] : vr[i] == VR_PREFIX ? m->x.prefix : NULL;
        if (!dst || !values[i] || strlen(values[i]) >= SLEN) return fail(m, "fmi3SetString", vr[i]);
        strcpy(dst, values[i]);
    }
    if (m->state == STEP || m->state == INIT) outputs(m);
    return fmi3OK;
}
fmi3Status fmi3GetBinary(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr,
                         size_t sizes[], fmi3Binary values[], size_t nv) {
    Model *m = (Model *)c; size_t i;
    if (nv != nvr) return fail(m, "fmi3GetBinary (nValues)", 0);
    for (i = 0; i < nvr; i++) {
        int k = vr[i] == VR_BIN ? 0 : vr[i] == VR_BINo ? 1 : -1;
        if (k < 0) return fail(m, "fmi3GetBinary", vr[i]);
        values[i] = m->x.bin[k]; sizes[i] = m->x.binlen[k];
    }
    return fmi3OK;
}
fmi3Status fmi3SetBinary(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr,
                         const size_t sizes[], const fmi3Binary values[], size_t nv) {
    Model *m = (Model *)c; size_t i;
    if (nv != nvr) return fail(m, "fmi3SetBinary (nValues)", 0);
    for (i = 0; i < nvr; i++) {
        if (vr[i] != VR_BIN || sizes[i] > SLEN) return fail(m, "fmi3SetBinary", vr[i]);
        memcpy(m->x.bin[0], values[i], sizes[i]); m->x.binlen[0] = sizes[i];
    }
    if (m->state == STEP || m->state == INIT) outputs(m);
    return fmi3OK;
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
    (void)name; (void)resources; (void)visible; (void)logging; (void)earlyReturn;
    (void)req; (void)nreq; (void)upd;
    if (!token || strcmp(token, TOKEN) != 0 || eventMode) return NULL;
    m = (Model *)calloc(1, sizeof(Model));
    if (!m) return NULL;
    m->log = log; m->env = env; m->state = INSTANTIATED;
    defaults(m);
    return m;
}
void fmi3FreeInstance(fmi3Instance c) { free(c); }
fmi3Status fmi3EnterConfigurationMode(fmi3Instance c) {
    Model *m = (Model *)c;
    if (m->state != INSTANTIATED) return fail(m, "fmi3EnterConfigurationMode (state)", 0);
    m->state = CONFIG; return fmi3OK;
}
fmi3Status fmi3ExitConfigurationMode(fmi3Instance c) {
    Model *m = (Model *)c;
    if (m->state != CONFIG) return fail(m, "fmi3ExitConfigurationMode (state)", 0);
    m->state = INSTANTIATED; return fmi3OK;
}
fmi3Status fmi3EnterInitializationMode(fmi3Instance c, fmi3Boolean tolDef, fmi3Float64 tol,
                                       fmi3Float64 start, fmi3Boolean stopDef, fmi3Float64 stop) {
    Model *m = (Model *)c;
    (void)tolDef; (void)tol; (void)stopDef; (void)stop;
    if (m->state != INSTANTIATED) return fail(m, "fmi3EnterInitializationMode (state)", 0);
    m->x.time = start; m->state = INIT; return fmi3OK;
}
fmi3Status fmi3ExitInitializationMode(fmi3Instance c) {
    Model *m = (Model *)c;
    if (m->state != INIT) return fail(m, "fmi3ExitInitializationMode (state)", 0);
    outputs(m); m->state = STEP; return fmi3OK;
}
fmi3Status fmi3EnterStepMode(fmi3Instance c) { (void)c; return fmi3OK; }
fmi3Status fmi3Terminate(fmi3Instance c) {
    Model *m = (Model *)c;
    if (m->state != STEP) return fail(m, "fmi3Terminate: illegal call sequence", 0);
    return fmi3OK;
}
fmi3Status fmi3Reset(fmi3Instance c) {
    Model *m = (Model *)c; defaults(m); m->state = INSTANTIATED; return fmi3OK;
}
fmi3Status fmi3DoStep(fmi3Instance c, fmi3Float64 t, fmi3Float64 h, fmi3Boolean noPrior,
                      fmi3Boolean *event, fmi3Boolean *terminate, fmi3Boolean *early,
                      fmi3Float64 *last) {
    Model *m = (Model *)c;
    (void)t; (void)noPrior;
    if (m->state != STEP || h < 0) return fail(m, "fmi3DoStep", 0);
    m->x.time += h; m->x.steps += 1;
    outputs(m);
    *event = fmi3False; *terminate = fmi3False; *early = fmi3False; *last = m->x.time;
    return fmi3OK;
}
fmi3Status fmi3GetFMUState(fmi3Instance c, fmi3FMUState *state) {
    Model *m = (Model *)c;
    Values *s = *state ? (Values *)*state : (Values *)malloc(sizeof(Values));
    if (!s) return fmi3Error;
    *s = m->x; *state = s; return fmi3OK;
}
fmi3Status fmi3SetFMUState(fmi3Instance c, fmi3FMUState state) {
    if (!state) return fmi3Error;
    ((Model *)c)->x = *(Values *)state; return fmi3OK;
}
fmi3Status fmi3FreeFMUState(fmi3Instance c, fmi3FMUState *state) {
    (void)c; free(*state); *state = NULL; return fmi3OK;
}

#include "fmi3_unsupported.h"
