<?xml version="1.0" encoding="UTF-8"?>
<!-- Hand-written for motor8.c. -->
<fmiModelDescription fmiVersion="2.0" modelName="Motor8" guid="{8a0c51e2-3b7d-4c11-9d2e-motor8-plant-0001}"
  description="Linear motor, 8 kg: viscous, Coulomb and Stribeck friction, two-harmonic cogging; RK4 substeps with exact stick-slip"
  author="pgnn-fmu tests" version="1.0" generationTool="hand-written" variableNamingConvention="flat" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="Motor8" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false"
    canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUstate="false" canSerializeFMUstate="false"
    providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="N"><BaseUnit kg="1" m="1" s="-2"/></Unit>
    <Unit name="m"><BaseUnit m="1"/></Unit>
    <Unit name="m/s"><BaseUnit m="1" s="-1"/></Unit>
    <Unit name="kg"><BaseUnit kg="1"/></Unit>
    <Unit name="N.s/m"><BaseUnit kg="1" s="-1"/></Unit>
    <Unit name="s"><BaseUnit s="1"/></Unit>
    <Unit name="rad"><BaseUnit rad="1"/></Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logStatusError" description="Errors: rejected calls and invalid parameters"/>
    <Category name="logEvents" description="Initialization summary"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="1" stepSize="0.0001"/>
  <ModelVariables>
    <!-- 1 --><ScalarVariable name="F" valueReference="0" causality="input" variability="continuous"
      description="Motor force, held over each communication step">
      <Real start="0" unit="N"/>
    </ScalarVariable>
    <!-- 2 --><ScalarVariable name="x" valueReference="1" causality="output" variability="continuous" initial="calculated"
      description="Position of the mover">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- 3 --><ScalarVariable name="v" valueReference="2" causality="output" variability="continuous" initial="calculated"
      description="Velocity of the mover">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- 4 --><ScalarVariable name="m" valueReference="3" causality="parameter" variability="fixed"
      description="Moving mass">
      <Real start="8" unit="kg" min="0"/>
    </ScalarVariable>
    <!-- 5 --><ScalarVariable name="fv" valueReference="4" causality="parameter" variability="fixed"
      description="Viscous friction coefficient">
      <Real start="12" unit="N.s/m" min="0"/>
    </ScalarVariable>
    <!-- 6 --><ScalarVariable name="fc" valueReference="5" causality="parameter" variability="fixed"
      description="Coulomb friction">
      <Real start="3.5" unit="N" min="0"/>
    </ScalarVariable>
    <!-- 7 --><ScalarVariable name="fs" valueReference="6" causality="parameter" variability="fixed"
      description="Static friction: the break-away force at rest (fs &gt;= fc)">
      <Real start="5" unit="N" min="0"/>
    </ScalarVariable>
    <!-- 8 --><ScalarVariable name="vs" valueReference="7" causality="parameter" variability="fixed"
      description="Stribeck velocity">
      <Real start="0.004" unit="m/s" min="0"/>
    </ScalarVariable>
    <!-- 9 --><ScalarVariable name="cog_a1" valueReference="8" causality="parameter" variability="fixed"
      description="Cogging force amplitude of the fundamental">
      <Real start="0.3" unit="N"/>
    </ScalarVariable>
    <!-- 10 --><ScalarVariable name="cog_a2" valueReference="9" causality="parameter" variability="fixed"
      description="Cogging force amplitude of the second harmonic">
      <Real start="0.1" unit="N"/>
    </ScalarVariable>
    <!-- 11 --><ScalarVariable name="cog_pitch" valueReference="10" causality="parameter" variability="fixed"
      description="Cogging period in position (the pole pitch)">
      <Real start="0.016" unit="m" min="0"/>
    </ScalarVariable>
    <!-- 12 --><ScalarVariable name="cog_phase2" valueReference="11" causality="parameter" variability="fixed"
      description="Phase of the second cogging harmonic">
      <Real start="0.7" unit="rad"/>
    </ScalarVariable>
    <!-- 13 --><ScalarVariable name="x0" valueReference="12" causality="parameter" variability="fixed"
      description="Initial position (the mover starts at rest)">
      <Real start="0" unit="m"/>
    </ScalarVariable>
    <!-- 14 --><ScalarVariable name="max_substep" valueReference="13" causality="parameter" variability="fixed"
      description="Longest RK4 substep inside a communication step">
      <Real start="1e-05" unit="s" min="0"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="2" dependencies=""/>
      <Unknown index="3" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="2" dependencies="13"/>
      <Unknown index="3" dependencies=""/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
