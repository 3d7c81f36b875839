<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="lag3"
  instantiationToken="{6c1b2f4e-3a5d-4e0f-9c1a-lag3-0000000001}"
  description="first-order lag with exact steps (loco-cosim test FMU)"
  generationTool="hand-written">
  <CoSimulation modelIdentifier="lag3" canHandleVariableCommunicationStepSize="true"
    canGetAndSetFMUState="true" canSerializeFMUState="false"/>
  <UnitDefinitions>
    <Unit name="s"/>
    <Unit name="rad"/>
  </UnitDefinitions>
  <DefaultExperiment startTime="0.0" stopTime="1.0" stepSize="0.01"/>
  <ModelVariables>
    <Float64 name="time" valueReference="4" causality="independent" variability="continuous" unit="s"/>
    <Float64 name="tau" valueReference="0" causality="parameter" variability="tunable" start="0.1" unit="s" description="time constant"/>
    <Float64 name="y0" valueReference="1" causality="parameter" variability="fixed" start="0.0" unit="rad" description="initial output"/>
    <Float64 name="u" valueReference="2" causality="input" variability="continuous" start="0.0" unit="rad" description="set-point"/>
    <Float64 name="y" valueReference="3" causality="output" variability="continuous" initial="calculated" unit="rad" description="lagged output"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="3"/>
    <InitialUnknown valueReference="3"/>
  </ModelStructure>
</fmiModelDescription>
