<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="Crasher" guid="{3c0d5a21-crasher-c-fmu-0001}"
  description="y = k t; fmi2DoStep segfaults, aborts, hangs or fails past the time a parameter gives"
  generationTool="hand-written" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="crasher" canHandleVariableCommunicationStepSize="true"/>
  <DefaultExperiment startTime="0" stopTime="1" stepSize="0.1"/>
  <ModelVariables>
    <ScalarVariable name="y" valueReference="0" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="k" valueReference="1" causality="parameter" variability="fixed">
      <Real start="1"/>
    </ScalarVariable>
    <ScalarVariable name="crash_at" valueReference="2" causality="parameter" variability="fixed">
      <Real start="-1"/>
    </ScalarVariable>
    <ScalarVariable name="abort_at" valueReference="3" causality="parameter" variability="fixed">
      <Real start="-1"/>
    </ScalarVariable>
    <ScalarVariable name="hang_at" valueReference="4" causality="parameter" variability="fixed">
      <Real start="-1"/>
    </ScalarVariable>
    <ScalarVariable name="fail_at" valueReference="5" causality="parameter" variability="fixed">
      <Real start="-1"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="1" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="1" dependencies="2"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
