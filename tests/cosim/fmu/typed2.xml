<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="typed2" guid="{5e2a9c1f-typed2-loco-cosim-0000000002}"
  description="every FMI 2.0 type and a structured vector (loco-cosim test FMU)"
  generationTool="hand-written" variableNamingConvention="structured" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="typed2" canHandleVariableCommunicationStepSize="true"
    canGetAndSetFMUstate="true"/>
  <UnitDefinitions>
    <Unit name="rad"/>
  </UnitDefinitions>
  <TypeDefinitions>
    <SimpleType name="Level">
      <Enumeration>
        <Item name="low" value="1"/>
        <Item name="mid" value="2"/>
        <Item name="high" value="3"/>
      </Enumeration>
    </SimpleType>
  </TypeDefinitions>
  <DefaultExperiment startTime="0" stopTime="1" stepSize="0.1"/>
  <ModelVariables>
    <ScalarVariable name="gain" valueReference="0" causality="parameter" variability="tunable"><Real start="2"/></ScalarVariable>
    <ScalarVariable name="offset" valueReference="0" causality="parameter" variability="tunable"><Integer start="10"/></ScalarVariable>
    <ScalarVariable name="prefix" valueReference="0" causality="parameter" variability="fixed"><String start="got "/></ScalarVariable>
    <ScalarVariable name="level" valueReference="4" causality="parameter" variability="fixed"><Enumeration declaredType="Level" start="1"/></ScalarVariable>
    <ScalarVariable name="x" valueReference="1" causality="input"><Real start="0" unit="rad"/></ScalarVariable>
    <ScalarVariable name="v[0]" valueReference="2" causality="input"><Real start="0" unit="rad"/></ScalarVariable>
    <ScalarVariable name="v[1]" valueReference="3" causality="input"><Real start="0" unit="rad"/></ScalarVariable>
    <ScalarVariable name="v[2]" valueReference="4" causality="input"><Real start="0" unit="rad"/></ScalarVariable>
    <ScalarVariable name="k" valueReference="1" causality="input" variability="discrete"><Integer start="0"/></ScalarVariable>
    <ScalarVariable name="b" valueReference="0" causality="input" variability="discrete"><Boolean start="false"/></ScalarVariable>
    <ScalarVariable name="s" valueReference="1" causality="input" variability="discrete"><String start=""/></ScalarVariable>
    <ScalarVariable name="e" valueReference="5" causality="input" variability="discrete"><Enumeration declaredType="Level" start="1"/></ScalarVariable>
    <ScalarVariable name="y" valueReference="5" causality="output" initial="calculated"><Real unit="rad"/></ScalarVariable>
    <ScalarVariable name="w[0]" valueReference="6" causality="output" initial="calculated"><Real unit="rad"/></ScalarVariable>
    <ScalarVariable name="w[1]" valueReference="7" causality="output" initial="calculated"><Real unit="rad"/></ScalarVariable>
    <ScalarVariable name="w[2]" valueReference="8" causality="output" initial="calculated"><Real unit="rad"/></ScalarVariable>
    <ScalarVariable name="k_out" valueReference="2" causality="output" variability="discrete" initial="calculated"><Integer/></ScalarVariable>
    <ScalarVariable name="steps" valueReference="3" causality="output" variability="discrete" initial="calculated"><Integer/></ScalarVariable>
    <ScalarVariable name="b_out" valueReference="1" causality="output" variability="discrete" initial="calculated"><Boolean/></ScalarVariable>
    <ScalarVariable name="s_out" valueReference="2" causality="output" variability="discrete" initial="calculated"><String/></ScalarVariable>
    <ScalarVariable name="e_out" valueReference="6" causality="output" variability="discrete" initial="calculated"><Enumeration declaredType="Level"/></ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="13"/>
      <Unknown index="14"/>
      <Unknown index="15"/>
      <Unknown index="16"/>
      <Unknown index="17"/>
      <Unknown index="18"/>
      <Unknown index="19"/>
      <Unknown index="20"/>
      <Unknown index="21"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="13"/>
      <Unknown index="14"/>
      <Unknown index="15"/>
      <Unknown index="16"/>
      <Unknown index="17"/>
      <Unknown index="18"/>
      <Unknown index="19"/>
      <Unknown index="20"/>
      <Unknown index="21"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
