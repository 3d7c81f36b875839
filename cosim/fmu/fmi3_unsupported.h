/* FMI 3.0 functions a co-simulation-only FMU without clocks, event mode, model exchange,
 * serialisation or derivatives does not support: each returns fmi3Error (or NULL).
 * Included at the end of loco-cosim's FMI 3.0 C sources (cosim/fmu/wrapper3.c, test FMUs). */
fmi3Instance fmi3InstantiateModelExchange(fmi3String a, fmi3String b, fmi3String c,
    fmi3Boolean d, fmi3Boolean e, fmi3InstanceEnvironment f, fmi3LogMessageCallback g)
    { (void)a; (void)b; (void)c; (void)d; (void)e; (void)f; (void)g; return NULL; }
fmi3Instance fmi3InstantiateScheduledExecution(fmi3String a, fmi3String b, fmi3String c,
    fmi3Boolean d, fmi3Boolean e, fmi3InstanceEnvironment f, fmi3LogMessageCallback g,
    fmi3ClockUpdateCallback h, fmi3LockPreemptionCallback i, fmi3UnlockPreemptionCallback j)
    { (void)a; (void)b; (void)c; (void)d; (void)e; (void)f; (void)g; (void)h; (void)i; (void)j;
      return NULL; }
fmi3Status fmi3EnterEventMode(fmi3Instance c) { (void)c; return fmi3Error; }
fmi3Status fmi3GetClock(fmi3Instance c, const fmi3ValueReference v[], size_t n, fmi3Clock x[])
    { (void)c; (void)v; (void)n; (void)x; return fmi3Error; }
fmi3Status fmi3SetClock(fmi3Instance c, const fmi3ValueReference v[], size_t n,
    const fmi3Clock x[]) { (void)c; (void)v; (void)n; (void)x; return fmi3Error; }
fmi3Status fmi3GetNumberOfVariableDependencies(fmi3Instance c, fmi3ValueReference v, size_t *n)
    { (void)c; (void)v; (void)n; return fmi3Error; }
fmi3Status fmi3GetVariableDependencies(fmi3Instance c, fmi3ValueReference d, size_t a[],
    fmi3ValueReference b[], size_t e[], fmi3DependencyKind k[], size_t n)
    { (void)c; (void)d; (void)a; (void)b; (void)e; (void)k; (void)n; return fmi3Error; }
fmi3Status fmi3GetDirectionalDerivative(fmi3Instance c, const fmi3ValueReference u[], size_t nu,
    const fmi3ValueReference k[], size_t nk, const fmi3Float64 s[], size_t ns,
    fmi3Float64 r[], size_t nr)
    { (void)c; (void)u; (void)nu; (void)k; (void)nk; (void)s; (void)ns; (void)r; (void)nr;
      return fmi3Error; }
fmi3Status fmi3GetAdjointDerivative(fmi3Instance c, const fmi3ValueReference u[], size_t nu,
    const fmi3ValueReference k[], size_t nk, const fmi3Float64 s[], size_t ns,
    fmi3Float64 r[], size_t nr)
    { (void)c; (void)u; (void)nu; (void)k; (void)nk; (void)s; (void)ns; (void)r; (void)nr;
      return fmi3Error; }
fmi3Status fmi3GetIntervalDecimal(fmi3Instance c, const fmi3ValueReference v[], size_t n,
    fmi3Float64 i[], fmi3IntervalQualifier q[])
    { (void)c; (void)v; (void)n; (void)i; (void)q; return fmi3Error; }
fmi3Status fmi3GetIntervalFraction(fmi3Instance c, const fmi3ValueReference v[], size_t n,
    fmi3UInt64 a[], fmi3UInt64 b[], fmi3IntervalQualifier q[])
    { (void)c; (void)v; (void)n; (void)a; (void)b; (void)q; return fmi3Error; }
fmi3Status fmi3GetShiftDecimal(fmi3Instance c, const fmi3ValueReference v[], size_t n,
    fmi3Float64 s[]) { (void)c; (void)v; (void)n; (void)s; return fmi3Error; }
fmi3Status fmi3GetShiftFraction(fmi3Instance c, const fmi3ValueReference v[], size_t n,
    fmi3UInt64 a[], fmi3UInt64 b[]) { (void)c; (void)v; (void)n; (void)a; (void)b; return fmi3Error; }
fmi3Status fmi3SetIntervalDecimal(fmi3Instance c, const fmi3ValueReference v[], size_t n,
    const fmi3Float64 i[]) { (void)c; (void)v; (void)n; (void)i; return fmi3Error; }
fmi3Status fmi3SetIntervalFraction(fmi3Instance c, const fmi3ValueReference v[], size_t n,
    const fmi3UInt64 a[], const fmi3UInt64 b[])
    { (void)c; (void)v; (void)n; (void)a; (void)b; return fmi3Error; }
fmi3Status fmi3SetShiftDecimal(fmi3Instance c, const fmi3ValueReference v[], size_t n,
    const fmi3Float64 s[]) { (void)c; (void)v; (void)n; (void)s; return fmi3Error; }
fmi3Status fmi3SetShiftFraction(fmi3Instance c, const fmi3ValueReference v[], size_t n,
    const fmi3UInt64 a[], const fmi3UInt64 b[])
    { (void)c; (void)v; (void)n; (void)a; (void)b; return fmi3Error; }
fmi3Status fmi3EvaluateDiscreteStates(fmi3Instance c) { (void)c; return fmi3Error; }
fmi3Status fmi3UpdateDiscreteStates(fmi3Instance c, fmi3Boolean *a, fmi3Boolean *b,
    fmi3Boolean *d, fmi3Boolean *e, fmi3Boolean *f, fmi3Float64 *g)
    { (void)c; (void)a; (void)b; (void)d; (void)e; (void)f; (void)g; return fmi3Error; }
fmi3Status fmi3EnterContinuousTimeMode(fmi3Instance c) { (void)c; return fmi3Error; }
fmi3Status fmi3CompletedIntegratorStep(fmi3Instance c, fmi3Boolean a, fmi3Boolean *b,
    fmi3Boolean *d) { (void)c; (void)a; (void)b; (void)d; return fmi3Error; }
fmi3Status fmi3SetTime(fmi3Instance c, fmi3Float64 t) { (void)c; (void)t; return fmi3Error; }
fmi3Status fmi3SetContinuousStates(fmi3Instance c, const fmi3Float64 x[], size_t n)
    { (void)c; (void)x; (void)n; return fmi3Error; }
fmi3Status fmi3GetContinuousStateDerivatives(fmi3Instance c, fmi3Float64 x[], size_t n)
    { (void)c; (void)x; (void)n; return fmi3Error; }
fmi3Status fmi3GetEventIndicators(fmi3Instance c, fmi3Float64 x[], size_t n)
    { (void)c; (void)x; (void)n; return fmi3Error; }
fmi3Status fmi3GetContinuousStates(fmi3Instance c, fmi3Float64 x[], size_t n)
    { (void)c; (void)x; (void)n; return fmi3Error; }
fmi3Status fmi3GetNominalsOfContinuousStates(fmi3Instance c, fmi3Float64 x[], size_t n)
    { (void)c; (void)x; (void)n; return fmi3Error; }
fmi3Status fmi3GetNumberOfEventIndicators(fmi3Instance c, size_t *n)
    { (void)c; (void)n; return fmi3Error; }
fmi3Status fmi3GetNumberOfContinuousStates(fmi3Instance c, size_t *n)
    { (void)c; (void)n; return fmi3Error; }
fmi3Status fmi3GetOutputDerivatives(fmi3Instance c, const fmi3ValueReference v[], size_t n,
    const fmi3Int32 o[], fmi3Float64 x[], size_t nx)
    { (void)c; (void)v; (void)n; (void)o; (void)x; (void)nx; return fmi3Error; }
fmi3Status fmi3ActivateModelPartition(fmi3Instance c, fmi3ValueReference v, fmi3Float64 t)
    { (void)c; (void)v; (void)t; return fmi3Error; }
fmi3Status fmi3SerializedFMUStateSize(fmi3Instance c, fmi3FMUState s, size_t *n)
    { (void)c; (void)s; (void)n; return fmi3Error; }
fmi3Status fmi3SerializeFMUState(fmi3Instance c, fmi3FMUState s, fmi3Byte b[], size_t n)
    { (void)c; (void)s; (void)b; (void)n; return fmi3Error; }
fmi3Status fmi3DeserializeFMUState(fmi3Instance c, const fmi3Byte b[], size_t n, fmi3FMUState *s)
    { (void)c; (void)b; (void)n; (void)s; return fmi3Error; }
