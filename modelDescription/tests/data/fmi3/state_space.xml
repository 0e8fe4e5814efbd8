<?xml version="1.0" encoding="UTF-8"?>
<!-- Hand-written from the FMI 3.0 standard in the style of the Reference-FMUs' StateSpace:
     arrays whose sizes are structural parameters (section 2.4.7.7), a matrix, a
     calculated parameter and array states. -->
<fmiModelDescription
  fmiVersion="3.0"
  modelName="StateSpace"
  description="A linear state space model with variable sizes"
  instantiationToken="{D773325B-AB94-4630-BF85-643EB24FCB78}"
  variableNamingConvention="structured">

  <ModelExchange modelIdentifier="StateSpace"/>
  <CoSimulation modelIdentifier="StateSpace" canHandleVariableCommunicationStepSize="true"/>

  <ModelVariables>
    <Float64 name="time" valueReference="0" causality="independent" variability="continuous"/>
    <UInt64 name="m" valueReference="1" description="Number of inputs" causality="structuralParameter" variability="tunable" start="3"/>
    <UInt64 name="n" valueReference="2" description="Number of states" causality="structuralParameter" variability="tunable" start="3"/>
    <UInt64 name="r" valueReference="3" description="Number of outputs" causality="structuralParameter" variability="tunable" start="3"/>
    <Float64 name="A" valueReference="4" causality="parameter" variability="tunable" start="1 0 0 0 1 0 0 0 1">
      <Dimension valueReference="2"/>
      <Dimension valueReference="2"/>
    </Float64>
    <Float64 name="x0" valueReference="5" causality="parameter" variability="tunable" start="0 0 0">
      <Dimension valueReference="2"/>
    </Float64>
    <Float64 name="u" valueReference="6" causality="input" start="1 2 3">
      <Dimension valueReference="1"/>
    </Float64>
    <Float64 name="y" valueReference="7" causality="output">
      <Dimension valueReference="3"/>
    </Float64>
    <Float64 name="x" valueReference="8" causality="local" initial="exact" start="0 0 0">
      <Dimension valueReference="2"/>
    </Float64>
    <Float64 name="der(x)" valueReference="9" causality="local" derivative="8">
      <Dimension valueReference="2"/>
    </Float64>
    <Float64 name="gain" valueReference="10" causality="calculatedParameter" variability="fixed"/>
  </ModelVariables>

  <ModelStructure>
    <Output valueReference="7" dependencies="6 8"/>
    <ContinuousStateDerivative valueReference="9"/>
    <InitialUnknown valueReference="7"/>
    <InitialUnknown valueReference="9"/>
    <InitialUnknown valueReference="10"/>
  </ModelStructure>

</fmiModelDescription>
