<?xml version="1.0" encoding="UTF-8"?>
<!-- Hand-written from the FMI 3.0 standard in the style of the Reference-FMUs' Feedthrough:
     an input and an output of every variable type, with their direct dependencies, an
     enumeration with its type, String and Binary start elements, and an array. -->
<fmiModelDescription
  fmiVersion="3.0"
  modelName="Feedthrough"
  description="A model that passes its inputs through to its outputs"
  instantiationToken="{37B954F1-CC86-4D8F-B97F-C7C36F6670D2}">

  <CoSimulation modelIdentifier="Feedthrough" canHandleVariableCommunicationStepSize="true" canGetAndSetFMUState="true"/>

  <TypeDefinitions>
    <EnumerationType name="Option">
      <Item name="Option 1" value="1" description="First option"/>
      <Item name="Option 2" value="2" description="Second option"/>
    </EnumerationType>
  </TypeDefinitions>

  <DefaultExperiment stopTime="2"/>

  <ModelVariables>
    <Float64 name="time" valueReference="0" causality="independent" variability="continuous"/>
    <Float32 name="Float32_continuous_input" valueReference="1" causality="input" start="0"/>
    <Float32 name="Float32_continuous_output" valueReference="2" causality="output"/>
    <Float64 name="Float64_fixed_parameter" valueReference="3" causality="parameter" variability="fixed" start="0"/>
    <Float64 name="Float64_continuous_input" valueReference="4" causality="input" start="-INF"/>
    <Float64 name="Float64_continuous_output" valueReference="5" causality="output"/>
    <Int8 name="Int8_input" valueReference="6" causality="input" start="-128" min="-128"/>
    <Int8 name="Int8_output" valueReference="7" causality="output"/>
    <UInt8 name="UInt8_input" valueReference="8" causality="input" start="255"/>
    <UInt8 name="UInt8_output" valueReference="9" causality="output"/>
    <Int16 name="Int16_input" valueReference="10" causality="input" start="0"/>
    <Int16 name="Int16_output" valueReference="11" causality="output"/>
    <UInt16 name="UInt16_input" valueReference="12" causality="input" start="0"/>
    <UInt16 name="UInt16_output" valueReference="13" causality="output"/>
    <Int32 name="Int32_input" valueReference="14" causality="input" start="0"/>
    <Int32 name="Int32_output" valueReference="15" causality="output"/>
    <UInt32 name="UInt32_input" valueReference="16" causality="input" start="0"/>
    <UInt32 name="UInt32_output" valueReference="17" causality="output"/>
    <Int64 name="Int64_input" valueReference="18" causality="input" start="-9223372036854775808"/>
    <Int64 name="Int64_output" valueReference="19" causality="output"/>
    <UInt64 name="UInt64_input" valueReference="20" causality="input" start="18446744073709551615"/>
    <UInt64 name="UInt64_output" valueReference="21" causality="output"/>
    <Boolean name="Boolean_input" valueReference="22" causality="input" start="false"/>
    <Boolean name="Boolean_output" valueReference="23" causality="output"/>
    <String name="String_parameter" valueReference="24" causality="parameter" variability="fixed">
      <Start value="Set me!"/>
    </String>
    <Binary name="Binary_input" valueReference="25" causality="input">
      <Start value="666f6f"/>
    </Binary>
    <Binary name="Binary_output" valueReference="26" causality="output"/>
    <Enumeration name="Enumeration_input" declaredType="Option" valueReference="27" causality="input" start="1"/>
    <Enumeration name="Enumeration_output" declaredType="Option" valueReference="28" causality="output"/>
    <Float64 name="Float64_array_input" valueReference="29" causality="input" start="1 2 3">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="Float64_array_output" valueReference="30" causality="output">
      <Dimension start="3"/>
    </Float64>
  </ModelVariables>

  <ModelStructure>
    <Output valueReference="2" dependencies="1" dependenciesKind="dependent"/>
    <Output valueReference="5" dependencies="4" dependenciesKind="dependent"/>
    <Output valueReference="7" dependencies="6"/>
    <Output valueReference="9" dependencies="8"/>
    <Output valueReference="11" dependencies="10"/>
    <Output valueReference="13" dependencies="12"/>
    <Output valueReference="15" dependencies="14"/>
    <Output valueReference="17" dependencies="16"/>
    <Output valueReference="19" dependencies="18"/>
    <Output valueReference="21" dependencies="20"/>
    <Output valueReference="23" dependencies="22"/>
    <Output valueReference="26" dependencies="25"/>
    <Output valueReference="28" dependencies="27"/>
    <Output valueReference="30" dependencies="29"/>
    <InitialUnknown valueReference="2" dependencies="1"/>
    <InitialUnknown valueReference="5" dependencies="4"/>
    <InitialUnknown valueReference="7" dependencies="6"/>
    <InitialUnknown valueReference="9" dependencies="8"/>
    <InitialUnknown valueReference="11" dependencies="10"/>
    <InitialUnknown valueReference="13" dependencies="12"/>
    <InitialUnknown valueReference="15" dependencies="14"/>
    <InitialUnknown valueReference="17" dependencies="16"/>
    <InitialUnknown valueReference="19" dependencies="18"/>
    <InitialUnknown valueReference="21" dependencies="20"/>
    <InitialUnknown valueReference="23" dependencies="22"/>
    <InitialUnknown valueReference="26" dependencies="25"/>
    <InitialUnknown valueReference="28" dependencies="27"/>
    <InitialUnknown valueReference="30" dependencies="29"/>
  </ModelStructure>

</fmiModelDescription>
