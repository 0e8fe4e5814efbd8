//! Value buffers: [`Values`] holds values of one type, [`Buffer`] the value references of
//! one slave and type with such a buffer, read (or set) in one `fmi2Get*` (`fmi2Set*`)
//! call with a vector of value references, into memory allocated once.
//!
//! The exchange plans ([`crate::algorithm`]) and the recording ([`crate::observer`]) are
//! built from buffers when a run is prepared, so that a communication step makes one call
//! per slave and type instead of one per variable, resolves no names and allocates nothing
//! (String values aside: the FMU's text has to be copied). The isolation protocol carries
//! [`Values`] as they are ([`crate::isolate::protocol`]).

use std::ops::Range;

use crate::error::Result;
use crate::slave::{Slave, ValueRef};
use crate::system::VarRef;
use crate::value::{Value, ValueType};

/// Values of one type: a buffer's, or those of one get or set call.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum Values {
    Real(Vec<f64>),
    Integer(Vec<i32>),
    Boolean(Vec<bool>),
    String(Vec<String>),
}

impl Values {
    /// `n` default values of type `ty`.
    pub fn new(ty: ValueType, n: usize) -> Values {
        match ty {
            ValueType::Real => Values::Real(vec![0.0; n]),
            ValueType::Integer => Values::Integer(vec![0; n]),
            ValueType::Boolean => Values::Boolean(vec![false; n]),
            ValueType::String => Values::String(vec![String::new(); n]),
        }
    }

    pub fn value_type(&self) -> ValueType {
        match self {
            Values::Real(_) => ValueType::Real,
            Values::Integer(_) => ValueType::Integer,
            Values::Boolean(_) => ValueType::Boolean,
            Values::String(_) => ValueType::String,
        }
    }

    pub fn len(&self) -> usize {
        match self {
            Values::Real(v) => v.len(),
            Values::Integer(v) => v.len(),
            Values::Boolean(v) => v.len(),
            Values::String(v) => v.len(),
        }
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Value `i` (a String is copied).
    pub fn value(&self, i: usize) -> Value {
        match self {
            Values::Real(v) => Value::Real(v[i]),
            Values::Integer(v) => Value::Integer(v[i]),
            Values::Boolean(v) => Value::Boolean(v[i]),
            Values::String(v) => Value::String(v[i].clone()),
        }
    }
}

/// Value references of one slave and one type, with a buffer for their values.
#[derive(Debug, Clone, PartialEq)]
pub struct Buffer {
    pub slave: usize,
    pub vrs: Vec<u32>,
    pub values: Values,
}

impl Buffer {
    pub fn new(slave: usize, ty: ValueType, vrs: Vec<u32>) -> Buffer {
        let values = Values::new(ty, vrs.len());
        Buffer { slave, vrs, values }
    }

    /// Reads every value from `slave` (the buffer's slave) in one get call.
    pub fn read(&mut self, slave: &mut dyn Slave) -> Result<()> {
        match &mut self.values {
            Values::Real(v) => slave.get_real(&self.vrs, v),
            Values::Integer(v) => slave.get_integer(&self.vrs, v),
            Values::Boolean(v) => slave.get_boolean(&self.vrs, v),
            Values::String(v) => {
                *v = slave.get_string(&self.vrs)?;
                Ok(())
            }
        }
    }

    /// Sets values `range` of this buffer to the variables `vrs` of `target`, in one set
    /// call.
    pub fn write(&self, range: Range<usize>, target: &mut dyn Slave, vrs: &[u32]) -> Result<()> {
        match &self.values {
            Values::Real(v) => target.set_real(vrs, &v[range]),
            Values::Integer(v) => target.set_integer(vrs, &v[range]),
            Values::Boolean(v) => target.set_boolean(vrs, &v[range]),
            Values::String(v) => {
                let texts: Vec<&str> = v[range].iter().map(String::as_str).collect();
                target.set_string(vrs, &texts)
            }
        }
    }
}

/// Variables grouped into one buffer per slave and type (in the order each pair first
/// appears), and where each variable's value is: `(buffer, position)` per variable, in the
/// order given. A variable given twice is read once.
#[derive(Debug, Clone, PartialEq)]
pub struct Grouped {
    pub buffers: Vec<Buffer>,
    pub slots: Vec<(usize, usize)>,
}

impl Grouped {
    pub fn new<'a>(vars: impl IntoIterator<Item = &'a VarRef>) -> Grouped {
        let mut keys: Vec<(usize, ValueType)> = Vec::new();
        let mut vrs: Vec<Vec<u32>> = Vec::new();
        let mut slots = Vec::new();
        for var in vars {
            let key = (var.slave, var.value_type);
            let b = keys.iter().position(|k| *k == key).unwrap_or_else(|| {
                keys.push(key);
                vrs.push(Vec::new());
                keys.len() - 1
            });
            let at = vrs[b]
                .iter()
                .position(|vr| *vr == var.value_reference)
                .unwrap_or_else(|| {
                    vrs[b].push(var.value_reference);
                    vrs[b].len() - 1
                });
            slots.push((b, at));
        }
        let buffers = keys
            .into_iter()
            .zip(vrs)
            .map(|((slave, ty), vrs)| Buffer::new(slave, ty, vrs))
            .collect();
        Grouped { buffers, slots }
    }

    /// Reads every buffer from `slaves` (the system's slaves, which the buffers index).
    pub fn read(&mut self, slaves: &mut [Box<dyn Slave>]) -> Result<()> {
        for b in &mut self.buffers {
            let slave = b.slave;
            b.read(slaves[slave].as_mut())?;
        }
        Ok(())
    }

    /// Every variable read (slave index and variable), each once.
    pub fn refs(&self) -> Vec<(usize, ValueRef)> {
        self.buffers
            .iter()
            .flat_map(|b| {
                let ty = b.values.value_type();
                b.vrs.iter().map(move |vr| (b.slave, (ty, *vr)))
            })
            .collect()
    }

    /// The value of variable `i` (of those given), as last read.
    pub fn value(&self, i: usize) -> Value {
        let (b, at) = self.slots[i];
        self.buffers[b].values.value(at)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn var(slave: usize, vr: u32, ty: ValueType) -> VarRef {
        VarRef {
            slave,
            value_reference: vr,
            value_type: ty,
            name: format!("s{slave}.v{vr}"),
        }
    }

    #[test]
    fn groups_by_slave_and_type_in_first_appearance_order() {
        let vars = [
            var(1, 4, ValueType::Real),
            var(0, 2, ValueType::Real),
            var(1, 7, ValueType::Real),
            var(1, 4, ValueType::Integer),
            var(1, 4, ValueType::Real),
        ];
        let g = Grouped::new(&vars);
        let vrs: Vec<(usize, &[u32])> = g
            .buffers
            .iter()
            .map(|b| (b.slave, b.vrs.as_slice()))
            .collect();
        assert_eq!(vrs, [(1, &[4, 7][..]), (0, &[2][..]), (1, &[4][..])]);
        assert_eq!(g.buffers[2].values, Values::Integer(vec![0]));
        assert_eq!(g.slots, [(0, 0), (1, 0), (0, 1), (2, 0), (0, 0)]);
    }
}
