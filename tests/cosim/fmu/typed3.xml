<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="typed3"
  instantiationToken="{b7c4a1d0-typed3-loco-cosim-0000000003}"
  description="every FMI 3.0 type, arrays and a structural parameter (loco-cosim test FMU)"
  generationTool="hand-written">
  <CoSimulation modelIdentifier="typed3" canHandleVariableCommunicationStepSize="true"
    canGetAndSetFMUState="true" canSerializeFMUState="false" fixedInternalStepSize="0.05"/>
  <UnitDefinitions>
    <Unit name="rad"/>
  </UnitDefinitions>
  <TypeDefinitions>
    <EnumerationType name="Level">
      <Item name="low" value="1"/>
      <Item name="mid" value="2"/>
      <Item name="high" value="3"/>
    </EnumerationType>
  </TypeDefinitions>
  <DefaultExperiment startTime="0" stopTime="1"/>
  <ModelVariables>
    <Float64 name="time" valueReference="0" causality="independent" variability="continuous"/>
    <Float64 name="gain" valueReference="1" causality="parameter" variability="tunable" start="2"/>
    <UInt64 name="n" valueReference="2" causality="structuralParameter" variability="fixed" start="2" min="1" max="8"/>
    <String name="prefix" valueReference="3" causality="parameter" variability="fixed"><Start value="got "/></String>
    <Enumeration name="level" valueReference="4" declaredType="Level" causality="parameter" variability="tunable" start="1"/>
    <Float32 name="f32" valueReference="5" causality="input" unit="rad" start="0"/>
    <Float64 name="f64" valueReference="6" causality="input" unit="rad" start="0"/>
    <Int8 name="i8" valueReference="7" causality="input" variability="discrete" start="0"/>
    <UInt8 name="u8" valueReference="8" causality="input" variability="discrete" start="0"/>
    <Int16 name="i16" valueReference="9" causality="input" variability="discrete" start="0"/>
    <UInt16 name="u16" valueReference="10" causality="input" variability="discrete" start="0"/>
    <Int32 name="i32" valueReference="11" causality="input" variability="discrete" start="0"/>
    <UInt32 name="u32" valueReference="12" causality="input" variability="discrete" start="0"/>
    <Int64 name="i64" valueReference="13" causality="input" variability="discrete" start="0"/>
    <UInt64 name="u64" valueReference="14" causality="input" variability="discrete" start="0"/>
    <Boolean name="b" valueReference="15" causality="input" variability="discrete" start="false"/>
    <String name="s" valueReference="16" causality="input" variability="discrete"><Start value=""/></String>
    <Binary name="bin" valueReference="17" causality="input" variability="discrete"><Start value="666f6f"/></Binary>
    <Enumeration name="e" valueReference="18" causality="input" variability="discrete" declaredType="Level" start="1"/>
    <Float64 name="a" valueReference="19" causality="input" unit="rad" start="0 0 0"><Dimension start="3"/></Float64>
    <Float64 name="v" valueReference="20" causality="input" start="0"><Dimension valueReference="2"/></Float64>
    <Int32 name="m" valueReference="21" causality="input" variability="discrete" start="0 0 0 0"><Dimension start="2"/><Dimension start="2"/></Int32>
    <Float32 name="f32_out" valueReference="22" causality="output" unit="rad"/>
    <Float64 name="f64_out" valueReference="23" causality="output" unit="rad"/>
    <Int8 name="i8_out" valueReference="24" causality="output" variability="discrete"/>
    <UInt8 name="u8_out" valueReference="25" causality="output" variability="discrete"/>
    <Int16 name="i16_out" valueReference="26" causality="output" variability="discrete"/>
    <UInt16 name="u16_out" valueReference="27" causality="output" variability="discrete"/>
    <Int32 name="i32_out" valueReference="28" causality="output" variability="discrete"/>
    <UInt32 name="u32_out" valueReference="29" causality="output" variability="discrete"/>
    <Int64 name="i64_out" valueReference="30" causality="output" variability="discrete"/>
    <UInt64 name="u64_out" valueReference="31" causality="output" variability="discrete"/>
    <Boolean name="b_out" valueReference="32" causality="output" variability="discrete"/>
    <String name="s_out" valueReference="33" causality="output" variability="discrete"/>
    <Binary name="bin_out" valueReference="34" causality="output" variability="discrete"/>
    <Enumeration name="e_out" valueReference="35" causality="output" variability="discrete" declaredType="Level"/>
    <Float64 name="a_out" valueReference="36" causality="output" unit="rad"><Dimension start="3"/></Float64>
    <Float64 name="v_out" valueReference="37" causality="output"><Dimension valueReference="2"/></Float64>
    <Int32 name="m_out" valueReference="38" causality="output" variability="discrete"><Dimension start="2"/><Dimension start="2"/></Int32>
    <Int32 name="steps" valueReference="39" causality="output" variability="discrete"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="22"/>
    <Output valueReference="23"/>
    <Output valueReference="24"/>
    <Output valueReference="25"/>
    <Output valueReference="26"/>
    <Output valueReference="27"/>
    <Output valueReference="28"/>
    <Output valueReference="29"/>
    <Output valueReference="30"/>
    <Output valueReference="31"/>
    <Output valueReference="32"/>
    <Output valueReference="33"/>
    <Output valueReference="34"/>
    <Output valueReference="35"/>
    <Output valueReference="36"/>
    <Output valueReference="37"/>
    <Output valueReference="38"/>
    <Output valueReference="39"/>
    <InitialUnknown valueReference="22"/>
    <InitialUnknown valueReference="23"/>
    <InitialUnknown valueReference="24"/>
    <InitialUnknown valueReference="25"/>
    <InitialUnknown valueReference="26"/>
    <InitialUnknown valueReference="27"/>
    <InitialUnknown valueReference="28"/>
    <InitialUnknown valueReference="29"/>
    <InitialUnknown valueReference="30"/>
    <InitialUnknown valueReference="31"/>
    <InitialUnknown valueReference="32"/>
    <InitialUnknown valueReference="33"/>
    <InitialUnknown valueReference="34"/>
    <InitialUnknown valueReference="35"/>
    <InitialUnknown valueReference="36"/>
    <InitialUnknown valueReference="37"/>
    <InitialUnknown valueReference="38"/>
    <InitialUnknown valueReference="39"/>
  </ModelStructure>
</fmiModelDescription>
