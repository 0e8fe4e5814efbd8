//! [`VrIndex`]: the variable table by value reference, built once per instance, so that
//! every `fmi2Get*`/`fmi2Set*` finds its variables in O(1) instead of searching the table
//! (FMI 2.0 section 2.1.7: a value reference identifies a variable within one base type's
//! get/set family, Enumerations travelling through the Integer functions).

use std::collections::HashMap;

use model_description::BaseType;

use crate::variables::Variable;

/// No variable at this value reference (in the dense form).
const NONE: u32 = u32::MAX;

/// Value references up to this many times the table's length (plus a small margin) are
/// indexed densely; tables with a sparser numbering use a hash map (still O(1)).
const DENSE_FACTOR: usize = 8;
const DENSE_MARGIN: usize = 256;

/// One family's value references to table positions.
#[derive(Debug, Clone)]
enum Family {
    /// `slots[vr]` is the table position, or [`NONE`].
    Dense(Vec<u32>),
    Sparse(HashMap<u32, u32>),
}

impl Family {
    fn build(table: &[Variable], base: BaseType) -> Family {
        let members = || {
            table
                .iter()
                .enumerate()
                .filter(move |(_, v)| v.access_type() == base)
        };
        let max = members().map(|(_, v)| v.value_reference).max();
        let dense_limit = DENSE_FACTOR * table.len() + DENSE_MARGIN;
        match max {
            Some(max) if (max as usize) < dense_limit => {
                let mut slots = vec![NONE; max as usize + 1];
                for (i, v) in members() {
                    // The first declaration wins, as in a search from the table's start.
                    let slot = &mut slots[v.value_reference as usize];
                    if *slot == NONE {
                        *slot = position(i);
                    }
                }
                Family::Dense(slots)
            }
            _ => {
                let mut map = HashMap::new();
                for (i, v) in members() {
                    map.entry(v.value_reference).or_insert(position(i));
                }
                Family::Sparse(map)
            }
        }
    }

    fn get(&self, vr: u32) -> Option<usize> {
        let i = match self {
            Family::Dense(slots) => *slots.get(vr as usize)?,
            Family::Sparse(map) => *map.get(&vr)?,
        };
        (i != NONE).then_some(i as usize)
    }
}

/// A table position as stored; tables have far fewer than `u32::MAX` variables.
fn position(i: usize) -> u32 {
    u32::try_from(i).unwrap_or(NONE)
}

/// The variables of a table by family and value reference.
#[derive(Debug, Clone)]
pub(crate) struct VrIndex {
    table: &'static [Variable],
    /// Real, Integer (with Enumerations), Boolean, String.
    families: [Family; 4],
}

impl VrIndex {
    pub(crate) fn new(table: &'static [Variable]) -> VrIndex {
        let families = [
            BaseType::Real,
            BaseType::Integer,
            BaseType::Boolean,
            BaseType::String,
        ]
        .map(|base| Family::build(table, base));
        VrIndex { table, families }
    }

    /// The variable that the `base` family's functions reach with `vr` and its table
    /// position (`base` is an access type: Enumerations are found under
    /// [`BaseType::Integer`]).
    pub(crate) fn find(&self, base: BaseType, vr: u32) -> Option<(usize, &'static Variable)> {
        let family = match base {
            BaseType::Real => &self.families[0],
            BaseType::Integer => &self.families[1],
            BaseType::Boolean => &self.families[2],
            BaseType::String => &self.families[3],
            BaseType::Enumeration => return None,
        };
        let table = self.table;
        family.get(vr).map(|i| (i, &table[i]))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::EnumType;
    use model_description::{Causality, Variability};

    static MODE: EnumType = EnumType {
        name: "Mode",
        description: "",
        items: &[("a", ""), ("b", "")],
    };

    static TABLE: &[Variable] = &[
        Variable::real("x", 0, Causality::Output, Variability::Continuous),
        Variable::real("k", 3, Causality::Parameter, Variability::Fixed),
        Variable::integer("n", 0, Causality::Parameter, Variability::Fixed),
        Variable::enumeration("mode", 1, Causality::Parameter, Variability::Fixed, &MODE),
        Variable::boolean("on", 7, Causality::Input, Variability::Discrete),
        Variable::string("file", 2, Causality::Parameter, Variability::Fixed),
        // A second Real at vr 3: the first declaration is the one found.
        Variable::real("k_again", 3, Causality::Local, Variability::Continuous),
    ];

    /// The search the index replaces.
    fn linear(base: BaseType, vr: u32) -> Option<&'static Variable> {
        TABLE
            .iter()
            .find(|v| v.value_reference == vr && v.access_type() == base)
    }

    #[test]
    fn finds_what_a_search_of_the_table_finds() {
        let index = VrIndex::new(TABLE);
        for base in [
            BaseType::Real,
            BaseType::Integer,
            BaseType::Boolean,
            BaseType::String,
        ] {
            for vr in 0..20 {
                assert_eq!(
                    index.find(base, vr).map(|(_, v)| v.name),
                    linear(base, vr).map(|v| v.name),
                    "{base:?} {vr}"
                );
            }
            assert!(index.find(base, u32::MAX).is_none());
        }
        assert_eq!(index.find(BaseType::Real, 3).unwrap().1.name, "k");
        assert_eq!(index.find(BaseType::Integer, 1).unwrap().1.name, "mode");
        assert_eq!(index.find(BaseType::Boolean, 7).unwrap().1.name, "on");
        assert!(index.find(BaseType::Real, 1).is_none());
        assert_eq!(index.find(BaseType::Integer, 1).unwrap().0, 3);
    }

    static SPARSE: &[Variable] = &[
        Variable::real(
            "far",
            4_000_000_000,
            Causality::Output,
            Variability::Continuous,
        ),
        Variable::real("near", 5, Causality::Input, Variability::Continuous),
    ];

    #[test]
    fn sparse_numbering_uses_a_map() {
        let index = VrIndex::new(SPARSE);
        assert!(matches!(index.families[0], Family::Sparse(_)));
        assert_eq!(
            index.find(BaseType::Real, 4_000_000_000).unwrap().1.name,
            "far"
        );
        assert_eq!(index.find(BaseType::Real, 5).unwrap().1.name, "near");
        assert!(index.find(BaseType::Real, 6).is_none());
        assert!(matches!(VrIndex::new(TABLE).families[0], Family::Dense(_)));
    }
}
