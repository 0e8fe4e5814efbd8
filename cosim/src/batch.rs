//! [`Batch`]: variables of one slave and one type, read (or set) in one `fmi2Get*`
//! (`fmi2Set*`) call with a vector of value references, into buffers allocated once.
//!
//! The exchange plans ([`crate::algorithm`]) and the recording ([`crate::observer`]) are
//! built from batches when a run is prepared, so that a communication step makes one call
//! per slave and type instead of one per variable, resolves no names and allocates nothing
//! (String values aside: the FMU's text has to be copied).

use std::ops::Range;

use crate::error::Result;
use crate::slave::Slave;
use crate::system::VarRef;
use crate::value::{Value, ValueType};

/// The buffer of a batch's values, of the batch's type.
#[derive(Debug, Clone, PartialEq)]
pub enum Values {
    Real(Vec<f64>),
    Integer(Vec<i32>),
    Boolean(Vec<bool>),
    String(Vec<String>),
}

impl Values {
    fn new(ty: ValueType, n: usize) -> Values {
        match ty {
            ValueType::Real => Values::Real(vec![0.0; n]),
            ValueType::Integer => Values::Integer(vec![0; n]),
            ValueType::Boolean => Values::Boolean(vec![false; n]),
            ValueType::String => Values::String(vec![String::new(); n]),
        }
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
pub struct Batch {
    pub slave: usize,
    pub vrs: Vec<u32>,
    pub values: Values,
}

impl Batch {
    pub fn new(slave: usize, ty: ValueType, vrs: Vec<u32>) -> Batch {
        let values = Values::new(ty, vrs.len());
        Batch { slave, vrs, values }
    }

    /// Reads every value from `slave` (the batch's slave) in one get call.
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

    /// Sets values `range` of this batch to the variables `vrs` of `target`, in one set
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

/// Variables grouped into one batch per slave and type (in the order each pair first
/// appears), and where each variable's value is: `(batch, position)` per variable, in the
/// order given. A variable given twice is read once.
#[derive(Debug, Clone, PartialEq)]
pub struct Grouped {
    pub batches: Vec<Batch>,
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
        let batches = keys
            .into_iter()
            .zip(vrs)
            .map(|((slave, ty), vrs)| Batch::new(slave, ty, vrs))
            .collect();
        Grouped { batches, slots }
    }

    /// Reads every batch from `slaves` (the system's slaves, which the batches index).
    pub fn read(&mut self, slaves: &mut [Box<dyn Slave>]) -> Result<()> {
        for b in &mut self.batches {
            let slave = b.slave;
            b.read(slaves[slave].as_mut())?;
        }
        Ok(())
    }

    /// The value of variable `i` (of those given), as last read.
    pub fn value(&self, i: usize) -> Value {
        let (b, at) = self.slots[i];
        self.batches[b].values.value(at)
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
            .batches
            .iter()
            .map(|b| (b.slave, b.vrs.as_slice()))
            .collect();
        assert_eq!(vrs, [(1, &[4, 7][..]), (0, &[2][..]), (1, &[4][..])]);
        assert_eq!(g.batches[2].values, Values::Integer(vec![0]));
        assert_eq!(g.slots, [(0, 0), (1, 0), (0, 1), (2, 0), (0, 0)]);
    }
}
