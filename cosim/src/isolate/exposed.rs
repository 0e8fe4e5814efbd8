//! [`Exposed`]: the values of an isolated FMU's exposed variables as its host last returned
//! them, and which of them are still what a get would return now.

use std::collections::HashMap;

use model_description::Causality;

use crate::buffer::Values;
use crate::slave::{ValueRef, VariableInfo};
use crate::value::ValueType;

/// A type of the get and set functions: its [`ValueType`], its part of [`Exposed`] and its
/// [`Values`], so that one generic get and set serve the four types.
pub(super) trait Scalar: Clone + Sized {
    const TYPE: ValueType;
    fn typed(exposed: &Exposed) -> &Typed<Self>;
    fn into_values(values: Vec<Self>) -> Values;
    /// The values, if they are of this type.
    fn from_values(values: Values) -> Option<Vec<Self>>;
}

macro_rules! scalar {
    ($t:ty, $variant:ident, $field:ident) => {
        impl Scalar for $t {
            const TYPE: ValueType = ValueType::$variant;
            fn typed(exposed: &Exposed) -> &Typed<Self> {
                &exposed.$field
            }
            fn into_values(values: Vec<Self>) -> Values {
                Values::$variant(values)
            }
            fn from_values(values: Values) -> Option<Vec<Self>> {
                match values {
                    Values::$variant(v) => Some(v),
                    _ => None,
                }
            }
        }
    };
}

scalar!(f64, Real, real);
scalar!(i32, Integer, integer);
scalar!(bool, Boolean, boolean);
scalar!(String, String, string);

/// The exposed variables of one type, in the order of the exposure (the order in which the
/// host returns their values).
#[derive(Debug)]
pub(super) struct Typed<T> {
    vrs: Vec<u32>,
    /// The last values returned; meaningful where `fresh`.
    values: Vec<T>,
    /// Whether the value is what a get would return now.
    fresh: Vec<bool>,
    /// The position of each value reference.
    index: HashMap<u32, usize>,
}

impl<T> Default for Typed<T> {
    fn default() -> Self {
        Typed {
            vrs: Vec::new(),
            values: Vec::new(),
            fresh: Vec::new(),
            index: HashMap::new(),
        }
    }
}

impl<T: Clone> Typed<T> {
    /// Each of `vrs` into `out`, if all are exposed and fresh.
    fn lookup(&self, vrs: &[u32], out: &mut [T]) -> bool {
        let fresh = |vr: &u32| self.index.get(vr).is_some_and(|&i| self.fresh[i]);
        if !vrs.iter().all(fresh) {
            return false;
        }
        for (o, vr) in out.iter_mut().zip(vrs) {
            o.clone_from(&self.values[self.index[vr]]);
        }
        true
    }

    /// The new values of every exposed variable: of this type and as many.
    fn store(&mut self, values: Values) -> Result<(), String>
    where
        T: Scalar,
    {
        let found = (values.value_type(), values.len());
        match T::from_values(values) {
            Some(v) if v.len() == self.vrs.len() => {
                self.values = v;
                self.fresh.fill(true);
                Ok(())
            }
            _ => Err(format!(
                "{} {} values returned for {} exposed {} variables",
                found.1,
                found.0,
                self.vrs.len(),
                T::TYPE
            )),
        }
    }
}

impl<T: Default> Typed<T> {
    /// Exposes `vr` (stale until the host returns its value); whether it is new.
    fn add(&mut self, vr: u32) -> bool {
        if self.index.contains_key(&vr) {
            return false;
        }
        self.index.insert(vr, self.vrs.len());
        self.vrs.push(vr);
        self.values.push(T::default());
        self.fresh.push(false);
        true
    }
}

/// What the master reads of one isolated FMU ([`crate::Slave::expose_for_getting`], and
/// whatever it read without saying so), with the values the host returned with the last
/// step or refreshing get.
///
/// A value stays fresh until a call changes what the FMU would answer: any call other than
/// a get or set makes every value stale; a set of an input makes stale the outputs that
/// depend on it directly, as the FMU declares in `<ModelStructure><Outputs>` (all inputs
/// when it declares no dependencies), and every exposed variable that is not an output; a
/// set of anything else makes every value stale. So a get answered from here returns what
/// the in-process FMU would return.
#[derive(Debug, Default)]
pub(super) struct Exposed {
    real: Typed<f64>,
    integer: Typed<i32>,
    boolean: Typed<bool>,
    string: Typed<String>,
    /// For each input of the FMU: the exposed variables (type and position) a set of it
    /// makes stale.
    stale_after: HashMap<ValueRef, Vec<(ValueType, usize)>>,
}

impl Exposed {
    /// Exposes `refs` too; whether any is new.
    pub(super) fn add(&mut self, refs: &[ValueRef], variables: &[VariableInfo]) -> bool {
        let mut new = false;
        for &(ty, vr) in refs {
            new |= match ty {
                ValueType::Real => self.real.add(vr),
                ValueType::Integer => self.integer.add(vr),
                ValueType::Boolean => self.boolean.add(vr),
                ValueType::String => self.string.add(vr),
            };
        }
        if new {
            self.plan_staleness(variables);
        }
        new
    }

    /// [`Exposed::stale_after`] for the variables exposed now.
    fn plan_staleness(&mut self, variables: &[VariableInfo]) {
        let exposed: Vec<(ValueType, usize, u32)> = [
            (ValueType::Real, &self.real.vrs),
            (ValueType::Integer, &self.integer.vrs),
            (ValueType::Boolean, &self.boolean.vrs),
            (ValueType::String, &self.string.vrs),
        ]
        .into_iter()
        .flat_map(|(ty, vrs)| vrs.iter().enumerate().map(move |(i, vr)| (ty, i, *vr)))
        .collect();
        self.stale_after = variables
            .iter()
            .filter(|v| v.causality == Causality::Input)
            .map(|input| {
                let stale = exposed
                    .iter()
                    .filter(|&&(ty, _, vr)| depends_on(variables, ty, vr, &input.name))
                    .map(|&(ty, i, _)| (ty, i))
                    .collect();
                ((input.value_type, input.value_reference), stale)
            })
            .collect();
    }

    /// The exposure as the host takes it: one list per type that has any.
    pub(super) fn groups(&self) -> Vec<(ValueType, Vec<u32>)> {
        [
            (ValueType::Real, &self.real.vrs),
            (ValueType::Integer, &self.integer.vrs),
            (ValueType::Boolean, &self.boolean.vrs),
            (ValueType::String, &self.string.vrs),
        ]
        .into_iter()
        .filter(|(_, vrs)| !vrs.is_empty())
        .map(|(ty, vrs)| (ty, vrs.clone()))
        .collect()
    }

    /// Each of `vrs` into `out`, if all are exposed and fresh.
    pub(super) fn lookup<T: Scalar>(&self, vrs: &[u32], out: &mut [T]) -> bool {
        T::typed(self).lookup(vrs, out)
    }

    /// Whether every exposed value is fresh.
    pub(super) fn all_fresh(&self) -> bool {
        [
            &self.real.fresh,
            &self.integer.fresh,
            &self.boolean.fresh,
            &self.string.fresh,
        ]
        .iter()
        .all(|f| f.iter().all(|x| *x))
    }

    /// After a call that may change anything: every value is stale.
    pub(super) fn forget(&mut self) {
        self.real.fresh.fill(false);
        self.integer.fresh.fill(false);
        self.boolean.fresh.fill(false);
        self.string.fresh.fill(false);
    }

    /// After a set of `vrs` of type `ty`.
    pub(super) fn after_set(&mut self, ty: ValueType, vrs: &[u32]) {
        for vr in vrs {
            let Some(stale) = self.stale_after.get(&(ty, *vr)) else {
                self.forget();
                return;
            };
            for &(ty, i) in stale {
                let fresh = match ty {
                    ValueType::Real => &mut self.real.fresh,
                    ValueType::Integer => &mut self.integer.fresh,
                    ValueType::Boolean => &mut self.boolean.fresh,
                    ValueType::String => &mut self.string.fresh,
                };
                fresh[i] = false;
            }
        }
    }

    /// The values the host returned for [`Exposed::groups`], in that order: all fresh.
    pub(super) fn store(&mut self, values: Vec<Values>) -> Result<(), String> {
        let groups = self.groups();
        if values.len() != groups.len() {
            return Err(format!(
                "{} lists of values returned for {} types exposed",
                values.len(),
                groups.len()
            ));
        }
        for ((ty, _), v) in groups.iter().zip(values) {
            match ty {
                ValueType::Real => self.real.store(v)?,
                ValueType::Integer => self.integer.store(v)?,
                ValueType::Boolean => self.boolean.store(v)?,
                ValueType::String => self.string.store(v)?,
            }
        }
        Ok(())
    }
}

/// Whether a set of the input `input` may change the variable `(ty, vr)`: yes unless every
/// variable of that value reference is an output that does not depend on it directly.
fn depends_on(variables: &[VariableInfo], ty: ValueType, vr: u32, input: &str) -> bool {
    let mut found = false;
    for v in variables
        .iter()
        .filter(|v| v.value_type == ty && v.value_reference == vr)
    {
        if v.causality != Causality::Output || v.feedthrough.iter().any(|i| i == input) {
            return true;
        }
        found = true;
    }
    !found
}

#[cfg(test)]
mod tests {
    use super::*;

    fn variables() -> Vec<VariableInfo> {
        vec![
            VariableInfo::new("u", 0, ValueType::Real, Causality::Input),
            VariableInfo::new("y", 1, ValueType::Real, Causality::Output),
            VariableInfo::new("z", 6, ValueType::Real, Causality::Output).with_feedthrough(&["u"]),
            VariableInfo::new("k", 2, ValueType::Real, Causality::Parameter),
            VariableInfo::new("steps", 0, ValueType::Integer, Causality::Output),
        ]
    }

    #[test]
    fn a_set_makes_stale_what_it_can_change() {
        let vars = variables();
        let mut e = Exposed::default();
        let refs = [
            (ValueType::Real, 1),
            (ValueType::Real, 6),
            (ValueType::Real, 0),
            (ValueType::Integer, 0),
        ];
        assert!(e.add(&refs, &vars));
        assert!(!e.add(&refs[..2], &vars));
        assert_eq!(
            e.groups(),
            [
                (ValueType::Real, vec![1, 6, 0]),
                (ValueType::Integer, vec![0])
            ]
        );
        let mut out = [0.0; 2];
        assert!(!e.lookup(&[1, 6], &mut out));
        e.store(vec![
            Values::Real(vec![1.5, 2.5, 3.5]),
            Values::Integer(vec![7]),
        ])
        .unwrap();
        assert!(e.all_fresh());
        assert!(e.lookup(&[6, 1], &mut out));
        assert_eq!(out, [2.5, 1.5]);
        // u feeds z through, and u itself was set: y and steps stay.
        e.after_set(ValueType::Real, &[0]);
        assert!(!e.lookup(&[6], &mut out[..1]));
        assert!(!e.lookup(&[0], &mut out[..1]));
        assert!(e.lookup(&[1], &mut out[..1]));
        let mut steps = [0];
        assert!(e.lookup(&[0], &mut steps));
        assert!(!e.all_fresh());
        // A parameter: anything may change.
        e.after_set(ValueType::Real, &[2]);
        assert!(!e.lookup(&[1], &mut out[..1]));
        assert!(!e.lookup(&[0], &mut steps));
        // The host's answer must have the exposure's shape.
        assert!(e.store(vec![Values::Real(vec![1.0; 3])]).is_err());
        assert!(
            e.store(vec![Values::Real(vec![1.0; 2]), Values::Integer(vec![1])])
                .is_err()
        );
        assert!(
            e.store(vec![Values::Integer(vec![1; 3]), Values::Integer(vec![1])])
                .is_err()
        );
    }
}
