<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="PgnnController" guid="{1fe0ba77-9ddf-4888-bdd2-cfff141df45f}" description="Sampled-data motion controller: corrected PID feedback plus recursive inversion-based feedforward (none, mass-acceleration, friction compensator, ideal, or the learned NNARX, PGNN-I, PGNN-II) and optional dither, after Bolderman et al. 2021" author="pgnn-fmu" version="0.1.0" generationTool="fmu-export 0.1.0" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="PgnnController" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="N">
      <BaseUnit kg="1" m="1" s="-2"/>
    </Unit>
    <Unit name="m">
      <BaseUnit m="1"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
    </Unit>
    <Unit name="m/s2">
      <BaseUnit m="1" s="-2"/>
    </Unit>
    <Unit name="m/s3">
      <BaseUnit m="1" s="-3"/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
    <Unit name="N/m">
      <BaseUnit kg="1" s="-2"/>
    </Unit>
    <Unit name="Hz">
      <BaseUnit s="-1"/>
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
    <ScalarVariable name="y" valueReference="0" description="Measured position y(t_k), set at each communication point before reading u; held over the step" causality="input" variability="continuous">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="r_next" valueReference="1" description="External reference one sample ahead, r(t_k + ts); used only when trajectory = &quot;external&quot;" causality="input" variability="continuous">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="u" valueReference="2" description="Total force u = u_fb + u_ff + dither, saturated at force_limit; held over the step" causality="output" variability="discrete">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="u_ff" valueReference="3" description="Feedforward force (recursive inverse model, eq. (7) of the paper)" causality="output" variability="discrete">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="u_fb" valueReference="4" description="Feedback force of the PID (series form of eq. (3) of the paper, Tustin at ts)" causality="output" variability="discrete">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="r" valueReference="5" description="Reference position r(t_k)" causality="output" variability="discrete">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="e" valueReference="6" description="Tracking error e = r - y" causality="output" variability="discrete">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="dither" valueReference="7" description="Dither added to u" causality="output" variability="discrete">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="feedforward" valueReference="0" description="Feedforward: default (the model this FMU ships, resources/feedforward.json), none, mass, friction, ideal, nnarx, pgnn1 or pgnn2 (learned kinds read resources/&lt;kind&gt;.json or model_file, made by pgnn train)" causality="parameter" variability="fixed">
      <String start="default"/>
    </ScalarVariable>
    <ScalarVariable name="model_file" valueReference="1" description="Feedforward model file (JSON); empty: resources/&lt;feedforward&gt;.json of this FMU; relative paths are looked up in resources/ first" causality="parameter" variability="fixed">
      <String start=""/>
    </ScalarVariable>
    <ScalarVariable name="trajectory" valueReference="2" description="Reference: nominal, fast, slow (the paper's presets), custom (the max_* parameters) or external (input r_next)" causality="parameter" variability="fixed">
      <String start="nominal"/>
    </ScalarVariable>
    <ScalarVariable name="distance" valueReference="10" description="Stroke of the custom trajectory" causality="parameter" variability="fixed">
      <Real unit="m" start="0.05"/>
    </ScalarVariable>
    <ScalarVariable name="max_velocity" valueReference="11" description="Velocity limit of the custom trajectory" causality="parameter" variability="fixed">
      <Real unit="m/s" start="0.05"/>
    </ScalarVariable>
    <ScalarVariable name="max_acceleration" valueReference="12" description="Acceleration limit of the custom trajectory" causality="parameter" variability="fixed">
      <Real unit="m/s2" start="4"/>
    </ScalarVariable>
    <ScalarVariable name="max_jerk" valueReference="13" description="Jerk limit of the custom trajectory" causality="parameter" variability="fixed">
      <Real unit="m/s3" start="1000"/>
    </ScalarVariable>
    <ScalarVariable name="cycles" valueReference="0" description="Back-and-forth cycles of the internal trajectory; at rest at 0 afterwards" causality="parameter" variability="fixed">
      <Integer min="1" max="1000000" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="r0" valueReference="14" description="External mode: reference before the start, r(t_0) = r(t_-1) = r(t_-2)" causality="parameter" variability="fixed">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="dither_std" valueReference="15" description="Standard deviation of the white-noise dither (identification: 80 N)" causality="parameter" variability="fixed">
      <Real unit="N" min="0" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="dither_hold" valueReference="16" description="Each dither value is held this long (0.01 s: 100 Hz)" causality="parameter" variability="fixed">
      <Real unit="s" min="0" start="0.01"/>
    </ScalarVariable>
    <ScalarVariable name="dither_seed" valueReference="1" description="Seed of the dither generator" causality="parameter" variability="fixed">
      <Integer start="0"/>
    </ScalarVariable>
    <ScalarVariable name="force_limit" valueReference="17" description="Saturation of the total force |u|" causality="parameter" variability="fixed">
      <Real unit="N" min="0" start="1000000"/>
    </ScalarVariable>
    <ScalarVariable name="ts" valueReference="18" description="Sample time of the controller's grid t_0 + k*ts: a communication step of any length runs every sample instant in it with y held at its start (one at its end belongs to the next step) and between instants the outputs hold the last sample's; at most 1e8 samples per step; with trajectory = &quot;external&quot; every step must be one sample" causality="parameter" variability="fixed">
      <Real unit="s" min="0" start="0.0001"/>
    </ScalarVariable>
    <ScalarVariable name="fb_gain" valueReference="19" description="Gain K of the PID feedback (must be &gt; 0); m*(2*pi*fb_bandwidth)^2/3 puts the crossover of a mover of mass m at fb_bandwidth (6600: the paper's 19.96 kg at 5 Hz)" causality="parameter" variability="fixed">
      <Real unit="N/m" min="0" start="6600"/>
    </ScalarVariable>
    <ScalarVariable name="fb_bandwidth" valueReference="20" description="Bandwidth fb of the PID feedback (must be &gt; 0 and at most 1/(120*ts)): integrator zero at fb/6, lead zero at fb/3, lead pole at 3*fb, low-pass at 6*fb" causality="parameter" variability="fixed">
      <Real unit="Hz" min="0" start="5"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="3" dependencies="1 2"/>
      <Unknown index="4" dependencies="2"/>
      <Unknown index="5" dependencies="1"/>
      <Unknown index="6" dependencies=""/>
      <Unknown index="7" dependencies="1"/>
      <Unknown index="8" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="3"/>
      <Unknown index="4"/>
      <Unknown index="5"/>
      <Unknown index="6"/>
      <Unknown index="7"/>
      <Unknown index="8"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
