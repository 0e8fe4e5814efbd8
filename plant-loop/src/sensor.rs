//! The position sensor between the plant's position output and the controller's input
//! `y`: an in-process slave of the master's system that quantizes the position and adds
//! noise as [`pgnn_physics::measurement`] says, with the same [`Encoder`] the in-process
//! loop runs, one measurement per communication point. The plant FMU and the controller
//! FMU stay as they are: a real encoder is neither.

use pgnn_cosim::slave::{Slave, StepOutcome, VariableInfo};
use pgnn_cosim::{Causality, Error, Result, ValueType};
use pgnn_physics::measurement::{Encoder, Measurement};

/// The sensor's true-position input.
pub const SENSOR_INPUT: &str = "position";
/// The sensor's measured-position output.
pub const SENSOR_OUTPUT: &str = "y";

const INPUT_VR: u32 = 0;
const OUTPUT_VR: u32 = 1;

/// The encoder as a slave: input [`SENSOR_INPUT`], output [`SENSOR_OUTPUT`] (direct
/// feedthrough: the measurement of the position at the same communication point).
#[derive(Debug, Clone)]
pub struct Sensor {
    name: String,
    variables: Vec<VariableInfo>,
    measurement: Measurement,
    encoder: Encoder,
    position: f64,
}

impl Sensor {
    /// A sensor named `name` measuring as `measurement` says.
    pub fn new(name: &str, measurement: Measurement) -> std::result::Result<Self, Error> {
        let encoder = Encoder::new(measurement).map_err(|e| Error::Usage {
            instance: name.to_owned(),
            why: e.to_string(),
        })?;
        Ok(Self {
            name: name.to_owned(),
            variables: vec![
                VariableInfo::new(SENSOR_INPUT, INPUT_VR, ValueType::Real, Causality::Input),
                VariableInfo::new(SENSOR_OUTPUT, OUTPUT_VR, ValueType::Real, Causality::Output)
                    .with_feedthrough(&[SENSOR_INPUT]),
            ],
            measurement,
            encoder,
            position: 0.0,
        })
    }

    fn only(&self, what: &str) -> Error {
        Error::Usage {
            instance: self.name.clone(),
            why: format!("the sensor has one Real input and one Real output, no {what}"),
        }
    }
}

impl Slave for Sensor {
    fn name(&self) -> &str {
        &self.name
    }

    fn variables(&self) -> &[VariableInfo] {
        &self.variables
    }

    /// Starts the noise sequence again (a sensor instance runs one experiment).
    fn setup_experiment(&mut self, _start: f64, _stop: Option<f64>) -> Result<()> {
        self.encoder = Encoder::new(self.measurement).map_err(|e| Error::Usage {
            instance: self.name.clone(),
            why: e.to_string(),
        })?;
        Ok(())
    }

    fn enter_initialization_mode(&mut self) -> Result<()> {
        Ok(())
    }

    fn exit_initialization_mode(&mut self) -> Result<()> {
        Ok(())
    }

    fn do_step(&mut self, _t: f64, _h: f64) -> Result<StepOutcome> {
        self.encoder.advance();
        Ok(StepOutcome::Completed)
    }

    fn terminate(&mut self) -> Result<()> {
        Ok(())
    }

    fn get_real(&mut self, vrs: &[u32], out: &mut [f64]) -> Result<()> {
        for (vr, o) in vrs.iter().zip(out.iter_mut()) {
            *o = match *vr {
                INPUT_VR => self.position,
                OUTPUT_VR => self.encoder.measure(self.position),
                _ => return Err(self.only(&format!("value reference {vr}"))),
            };
        }
        Ok(())
    }

    fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Result<()> {
        for (vr, x) in vrs.iter().zip(values) {
            match *vr {
                INPUT_VR => self.position = *x,
                _ => return Err(self.only(&format!("input with value reference {vr}"))),
            }
        }
        Ok(())
    }

    fn get_integer(&mut self, _: &[u32], _: &mut [i32]) -> Result<()> {
        Err(self.only("Integer"))
    }

    fn set_integer(&mut self, _: &[u32], _: &[i32]) -> Result<()> {
        Err(self.only("Integer"))
    }

    fn get_boolean(&mut self, _: &[u32], _: &mut [bool]) -> Result<()> {
        Err(self.only("Boolean"))
    }

    fn set_boolean(&mut self, _: &[u32], _: &[bool]) -> Result<()> {
        Err(self.only("Boolean"))
    }

    fn get_string(&mut self, _: &[u32]) -> Result<Vec<String>> {
        Err(self.only("String"))
    }

    fn set_string(&mut self, _: &[u32], _: &[&str]) -> Result<()> {
        Err(self.only("String"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_sensor_measures_as_the_encoder_does() {
        let m = Measurement {
            quantization: 1e-8,
            noise_std: 2e-9,
            seed: 3,
        };
        let mut s = Sensor::new("sensor", m).unwrap();
        s.setup_experiment(0.0, None).unwrap();
        let mut e = Encoder::new(m).unwrap();
        for k in 0..1000 {
            let y = 1e-6 * k as f64;
            s.set_real(&[INPUT_VR], &[y]).unwrap();
            let mut out = [0.0];
            s.get_real(&[OUTPUT_VR], &mut out).unwrap();
            assert_eq!(out[0].to_bits(), e.measure(y).to_bits());
            s.do_step(k as f64, 1e-4).unwrap();
            e.advance();
        }
        assert!(s.get_integer(&[0], &mut [0]).is_err());
        assert!(Sensor::new("s", Measurement::quantized(-1.0)).is_err());
    }
}
