//! Which variables of someone else's plant FMU the loop uses, and the messages when it
//! cannot: no Real force input or position output, an unknown or ambiguous name, inputs
//! the loop does not drive.

use model_description::{
    Causality, IntegerVariable, ModelDescription, ModelVariables, RealVariable, ScalarVariable,
    Variability, VariableType,
};
use pgnn_physics::params::PlantParams;
use pgnn_plant_loop::{LoopTopology, PlantError, plant_fmu::ports};

fn real(name: &str, causality: Causality, start: Option<f64>) -> ScalarVariable {
    ScalarVariable {
        name: name.into(),
        value_reference: 0,
        description: None,
        causality,
        variability: Some(if causality == Causality::Parameter {
            Variability::Fixed
        } else {
            Variability::Continuous
        }),
        initial: None,
        can_handle_multiple_set_per_time_instant: None,
        kind: VariableType::Real(RealVariable {
            start,
            ..Default::default()
        }),
    }
}

fn integer(name: &str, causality: Causality) -> ScalarVariable {
    ScalarVariable {
        kind: VariableType::Integer(IntegerVariable::default()),
        variability: Some(Variability::Discrete),
        ..real(name, causality, None)
    }
}

fn md(name: &str, variables: Vec<ScalarVariable>) -> ModelDescription {
    ModelDescription {
        model_name: name.into(),
        model_variables: ModelVariables { variables },
        ..Default::default()
    }
}

/// Motor8's interface: input F, outputs x and v, a parameter.
fn motor8(extra: Vec<ScalarVariable>) -> ModelDescription {
    let mut v = vec![
        real("F", Causality::Input, Some(0.0)),
        real("x", Causality::Output, None),
        real("v", Causality::Output, None),
        real("m", Causality::Parameter, Some(8.0)),
    ];
    v.extend(extra);
    md("Motor8", v)
}

fn err(md: &ModelDescription, input: Option<&str>, output: Option<&str>) -> String {
    ports(md, "P.fmu", input, output).unwrap_err().to_string()
}

#[test]
fn the_single_real_input_and_the_first_real_output_by_default_or_the_named_ones() {
    let p = ports(&motor8(Vec::new()), "Motor8.fmu", None, None).unwrap();
    assert_eq!(
        p.topology,
        LoopTopology {
            plant_input: "F".into(),
            plant_output: "x".into()
        }
    );
    assert_eq!((p.model_name.as_str(), p.true_params), ("Motor8", None));
    let p = ports(&motor8(Vec::new()), "Motor8.fmu", Some("F"), Some("v")).unwrap();
    assert_eq!(p.topology.plant_output, "v");
}

#[test]
fn unknown_and_wrong_names_list_the_candidates() {
    let m = motor8(Vec::new());
    assert_eq!(
        err(&m, Some("force"), None),
        "P.fmu: no variable \"force\"; its Real inputs: F"
    );
    assert_eq!(
        err(&m, None, Some("m")),
        "P.fmu: \"m\" is a Real parameter, not a Real output; its Real outputs: x, v"
    );
    assert_eq!(
        err(&m, Some("x"), None),
        "P.fmu: \"x\" is a Real output, not a Real input; its Real inputs: F"
    );
}

#[test]
fn two_real_inputs_are_ambiguous_and_an_input_besides_the_force_is_refused() {
    let m = motor8(vec![real("load_force", Causality::Input, Some(0.0))]);
    assert_eq!(
        err(&m, None, None),
        "P.fmu: which input is the force is ambiguous: it has the Real inputs F, load_force; name it with --input NAME"
    );
    let e = ports(&m, "P.fmu", Some("F"), None).unwrap_err();
    assert!(matches!(e, PlantError::OtherInputs { .. }), "{e}");
    assert!(
        e.to_string()
            .starts_with("P.fmu needs inputs the loop does not drive: load_force (Real, start 0) (besides the force input F)"),
        "{e}"
    );
    // Inputs of other types count too.
    let m = motor8(vec![integer("mode", Causality::Input)]);
    assert!(
        err(&m, None, None).contains("mode (Integer, no start value)"),
        "{}",
        err(&m, None, None)
    );
}

#[test]
fn no_real_input_or_output_lists_what_there_is() {
    let m = md(
        "Counts",
        vec![
            real("F", Causality::Input, Some(0.0)),
            integer("x_counts", Causality::Output),
        ],
    );
    assert_eq!(
        err(&m, None, None),
        "P.fmu: no Real output for the position (its outputs: x_counts (Integer, no start value)); \
         the controller measures the position as a Real"
    );
    let m = md("Nothing", vec![real("x", Causality::Output, None)]);
    assert_eq!(
        err(&m, None, None),
        "P.fmu: no Real input for the force (its inputs: none); the controller drives the plant with a Real force"
    );
}

#[test]
fn a_clm_plant_declares_its_true_parameters() {
    let defaults = PlantParams::default();
    let f = defaults.friction;
    let h = defaults.ripple.harmonics[0];
    let p = |name: &str, x: f64| real(name, Causality::Parameter, Some(x));
    let mut variables = vec![
        real("u", Causality::Input, Some(0.0)),
        real("y", Causality::Output, None),
        p("m", defaults.mass),
        p("fc", f.fc),
        p("fv", f.fv),
        p("fs", f.fs),
        p("vs", f.vs),
        p("c1", f.c1),
        p("omega", f.omega),
        p("ripple_period", defaults.ripple.period),
        p("ripple_a1", h.amplitude),
        p("ripple_phi1", h.phase),
        p("ripple_a2", 0.0),
        p("ripple_phi2", 0.0),
    ];
    let clm = md("ClmPlant", variables.clone());
    assert_eq!(
        ports(&clm, "ClmPlant.fmu", None, None).unwrap().true_params,
        Some(defaults)
    );
    // Another model name, or a parameter missing: unknown.
    assert_eq!(
        ports(&md("Other", variables.clone()), "O.fmu", None, None)
            .unwrap()
            .true_params,
        None
    );
    variables.pop();
    assert_eq!(
        ports(&md("ClmPlant", variables), "C.fmu", None, None)
            .unwrap()
            .true_params,
        None
    );
}
