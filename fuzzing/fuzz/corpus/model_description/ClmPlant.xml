<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="ClmPlant" guid="{d914bde8-afb5-1971-2bbf-e88c86b0b6d8}" description="Coreless linear motor: m*ddy = u - F_fric(dy, y) - F_rip(y) with Coulomb, viscous, Stribeck and position-sinusoid friction (Bolderman et al. 2021, Table I) and a force ripple" author="pgnn-fmu" version="0.1.0" copyright="Copyright (c) the pgnn-fmu contributors" license="MIT OR Apache-2.0" generationTool="fmu-export 0.1.0" generationDateAndTime="2026-12-16T21:09:50Z" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="ClmPlant" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="N">
      <BaseUnit kg="1" m="1" s="-2"/>
    </Unit>
    <Unit name="m">
      <BaseUnit m="1"/>
      <DisplayUnit name="mm" factor="1000"/>
      <DisplayUnit name="um" factor="1000000"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
    </Unit>
    <Unit name="kg">
      <BaseUnit kg="1"/>
    </Unit>
    <Unit name="N.s/m">
      <BaseUnit kg="1" s="-1"/>
    </Unit>
    <Unit name="rad/m">
      <BaseUnit m="-1" rad="1"/>
    </Unit>
    <Unit name="rad">
      <BaseUnit rad="1"/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
      <DisplayUnit name="ms" factor="1000"/>
    </Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Log events and step information"/>
    <Category name="logStatusWarning" description="Log messages with status fmi2Warning"/>
    <Category name="logStatusDiscard" description="Log messages with status fmi2Discard"/>
    <Category name="logStatusError" description="Log messages with status fmi2Error"/>
    <Category name="logStatusFatal" description="Log messages with status fmi2Fatal"/>
    <Category name="logAll" description="Log everything"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="3.934" stepSize="0.0001"/>
  <ModelVariables>
    <ScalarVariable name="u" valueReference="0" description="Motor force, held constant over each communication step (ZOH)" causality="input" variability="continuous">
      <Real quantity="Force" unit="N" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="y" valueReference="1" description="Position of the mover at the communication point" causality="output" variability="continuous">
      <Real quantity="Length" unit="m" displayUnit="mm"/>
    </ScalarVariable>
    <ScalarVariable name="v" valueReference="2" description="Velocity of the mover at the communication point" causality="output" variability="continuous">
      <Real quantity="Velocity" unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="m" valueReference="10" description="Moving mass (Table I); must be &gt; 0, so no min is declared" causality="parameter" variability="fixed">
      <Real quantity="Mass" unit="kg" start="19.96"/>
    </ScalarVariable>
    <ScalarVariable name="fc" valueReference="11" description="Coulomb friction (Table I)" causality="parameter" variability="fixed">
      <Real unit="N" min="0" start="8.72"/>
    </ScalarVariable>
    <ScalarVariable name="fv" valueReference="12" description="Viscous friction (Table I)" causality="parameter" variability="fixed">
      <Real unit="N.s/m" min="0" start="41.22"/>
    </ScalarVariable>
    <ScalarVariable name="fs" valueReference="13" description="Static friction: break-away force at rest, &gt;= fc (Table I)" causality="parameter" variability="fixed">
      <Real unit="N" min="0" start="14.63"/>
    </ScalarVariable>
    <ScalarVariable name="vs" valueReference="14" description="Stribeck velocity (Table I); must be &gt; 0, so no min is declared" causality="parameter" variability="fixed">
      <Real unit="m/s" start="0.00123"/>
    </ScalarVariable>
    <ScalarVariable name="c1" valueReference="15" description="Amplitude of the position-dependent friction sinusoid (Table I)" causality="parameter" variability="fixed">
      <Real unit="N" start="-1.44"/>
    </ScalarVariable>
    <ScalarVariable name="omega" valueReference="16" description="Spatial frequency of the friction sinusoid (Table I)" causality="parameter" variability="fixed">
      <Real unit="rad/m" start="2.21"/>
    </ScalarVariable>
    <ScalarVariable name="ripple_period" valueReference="20" description="Magnet pitch: period of the force ripple in position; must be &gt; 0, so no min is declared" causality="parameter" variability="fixed">
      <Real unit="m" start="0.03"/>
    </ScalarVariable>
    <ScalarVariable name="ripple_a1" valueReference="21" description="Amplitude of the ripple's fundamental" causality="parameter" variability="fixed">
      <Real unit="N" start="0.05"/>
    </ScalarVariable>
    <ScalarVariable name="ripple_phi1" valueReference="22" description="Phase of the ripple's fundamental" causality="parameter" variability="fixed">
      <Real unit="rad" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="ripple_a2" valueReference="23" description="Amplitude of the ripple's second harmonic" causality="parameter" variability="fixed">
      <Real unit="N" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="ripple_phi2" valueReference="24" description="Phase of the ripple's second harmonic" causality="parameter" variability="fixed">
      <Real unit="rad" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="y0" valueReference="30" description="Initial position" causality="parameter" variability="fixed">
      <Real quantity="Length" unit="m" displayUnit="mm" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="v0" valueReference="31" description="Initial velocity" causality="parameter" variability="fixed">
      <Real unit="m/s" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="ts" valueReference="32" description="Integration chunk: a step of any length is split into chunks of at most ts, each integrated as one ZOH sample; at most 1e8 chunks per step; must be &gt; 0, so no min is declared" causality="parameter" variability="fixed">
      <Real unit="s" displayUnit="ms" start="0.0001"/>
    </ScalarVariable>
    <ScalarVariable name="substeps" valueReference="0" description="RK4 sub-steps per chunk near rest (Stribeck zone, break-away, reversals); one step per chunk elsewhere" causality="parameter" variability="fixed">
      <Integer min="1" max="100000" start="10"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="2" dependencies=""/>
      <Unknown index="3" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="2"/>
      <Unknown index="3"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
