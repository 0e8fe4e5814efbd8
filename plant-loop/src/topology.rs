//! The plant/controller loop, written once: which components it has, what their
//! loop variables are called, and how they are connected. The co-simulation evaluator
//! builds its system from it and the SSP writer ([`crate::ssp`]) writes `ClmLoop.ssp`
//! from it.
//!
//! The controller FMU measures the position at its input `y` and drives the force at its
//! output `u`; the plant's names for those two are settings, so that a plant FMU with its
//! own names fits the same loop.

use std::fmt;

use pgnn_cosim::system::System;

/// A variable of one of the loop's components.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Port<'a> {
    /// The component ([`LoopTopology::PLANT`] or [`LoopTopology::CONTROLLER`]).
    pub component: &'static str,
    /// The variable's name in that component's FMU.
    pub variable: &'a str,
}

impl fmt::Display for Port<'_> {
    /// `component.variable`, as the master resolves names.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}.{}", self.component, self.variable)
    }
}

/// One component of the loop with its loop input and output.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct LoopComponent<'a> {
    /// The component's name in the system.
    pub name: &'static str,
    /// The input the other component drives.
    pub input: &'a str,
    /// The output that drives the other component.
    pub output: &'a str,
}

/// The closed loop of a plant and the controller FMU: the plant's output drives the
/// controller's input and the controller's output drives the plant's input.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct LoopTopology {
    /// The plant's force input \[N\] (`ClmPlant`: `u`).
    pub plant_input: String,
    /// The plant's position output \[m\] (`ClmPlant`: `y`).
    pub plant_output: String,
}

impl LoopTopology {
    /// The plant's component name.
    pub const PLANT: &'static str = "plant";
    /// The controller's component name.
    pub const CONTROLLER: &'static str = "controller";
    /// The controller FMU's position input.
    pub const CONTROLLER_INPUT: &'static str = "y";
    /// The controller FMU's force output.
    pub const CONTROLLER_OUTPUT: &'static str = "u";

    /// The loop of `ClmPlant.fmu`: force input `u`, position output `y`.
    pub fn clm() -> Self {
        Self {
            plant_input: "u".into(),
            plant_output: "y".into(),
        }
    }

    /// The two components, plant first.
    pub fn components(&self) -> [LoopComponent<'_>; 2] {
        [
            LoopComponent {
                name: Self::PLANT,
                input: &self.plant_input,
                output: &self.plant_output,
            },
            LoopComponent {
                name: Self::CONTROLLER,
                input: Self::CONTROLLER_INPUT,
                output: Self::CONTROLLER_OUTPUT,
            },
        ]
    }

    /// The connections (from, to): each component's output to the other's input, in
    /// component order (plant.y -> controller.y, controller.u -> plant.u).
    pub fn connections(&self) -> [(Port<'_>, Port<'_>); 2] {
        let [a, b] = self.components();
        [link(&a, &b), link(&b, &a)]
    }

    /// Connects the loop in `system`, whose slaves are named [`Self::PLANT`] and
    /// [`Self::CONTROLLER`]; an unknown variable is an error that names it.
    pub fn connect(&self, system: &mut System) -> Result<(), pgnn_cosim::Error> {
        for (from, to) in self.connections() {
            system.connect(&from.to_string(), &to.to_string())?;
        }
        Ok(())
    }

    /// The plant's position output as a port.
    pub fn plant_position(&self) -> Port<'_> {
        Port {
            component: Self::PLANT,
            variable: &self.plant_output,
        }
    }

    /// A controller variable as a port.
    pub fn controller(variable: &str) -> Port<'_> {
        Port {
            component: Self::CONTROLLER,
            variable,
        }
    }
}

/// The connection from `from`'s output to `to`'s input.
fn link<'a>(from: &LoopComponent<'a>, to: &LoopComponent<'a>) -> (Port<'a>, Port<'a>) {
    (
        Port {
            component: from.name,
            variable: from.output,
        },
        Port {
            component: to.name,
            variable: to.input,
        },
    )
}
