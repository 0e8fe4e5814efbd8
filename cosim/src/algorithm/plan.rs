//! The exchange of a communication point as planned once, in `prepare`: connections in
//! [`Stage`]s, each reading connected outputs of one slave in one get call (a vector of
//! value references, resolved when the connections were made) and setting them with one
//! set call per target slave. A step then searches nothing and allocates nothing.

use std::ops::Range;

use crate::buffer::Buffer;
use crate::error::Result;
use crate::system::{Connection, System};

/// Where a stage's values go: values `range` of the stage's buffer to `vrs` of `slave`.
#[derive(Debug, Clone, PartialEq)]
struct Target {
    slave: usize,
    vrs: Vec<u32>,
    range: Range<usize>,
}

/// Connections from outputs of one slave, of one type, read together.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Stage {
    source: Buffer,
    targets: Vec<Target>,
}

impl Stage {
    /// A stage of `connections` (all from one slave, of one type), their values grouped by
    /// target slave in the order each target first appears.
    fn new(connections: &[&Connection]) -> Stage {
        let mut by_target: Vec<(usize, Vec<&Connection>)> = Vec::new();
        for &c in connections {
            match by_target.iter_mut().find(|(s, _)| *s == c.target.slave) {
                Some((_, list)) => list.push(c),
                None => by_target.push((c.target.slave, vec![c])),
            }
        }
        let mut vrs = Vec::new();
        let mut targets = Vec::new();
        for (slave, list) in by_target {
            let start = vrs.len();
            vrs.extend(list.iter().map(|c| c.source.value_reference));
            targets.push(Target {
                slave,
                vrs: list.iter().map(|c| c.target.value_reference).collect(),
                range: start..vrs.len(),
            });
        }
        let first = connections[0];
        Stage {
            source: Buffer::new(first.source.slave, first.source.value_type, vrs),
            targets,
        }
    }

    /// Reads the connected outputs.
    pub(crate) fn read(&mut self, system: &mut System) -> Result<()> {
        let slave = self.source.slave;
        self.source.read(system.slaves_mut()[slave].as_mut())
    }

    /// Sets the connected inputs to what [`Stage::read`] read.
    pub(crate) fn write(&self, system: &mut System) -> Result<()> {
        for t in &self.targets {
            let slave = system.slaves_mut()[t.slave].as_mut();
            self.source.write(t.range.clone(), slave, &t.vrs)?;
        }
        Ok(())
    }
}

/// Gauss-Seidel's stages: runs of consecutive connections of `order` from the same slave
/// and of the same type. Reading a run at once gives what reading each connection just
/// before its set gives, since the sets in between go to other slaves, whose inputs
/// cannot change the source's outputs before the step; a connection back into its own
/// source slave ends its run (a later output of the run might feed through from it).
pub(crate) fn gauss_seidel_stages(system: &System, order: &[usize]) -> Vec<Stage> {
    let connections = system.connections();
    let mut stages = Vec::new();
    let mut run: Vec<&Connection> = Vec::new();
    for &i in order {
        let c = &connections[i];
        if let Some(last) = run.last() {
            let joins = last.source.slave == c.source.slave
                && last.source.value_type == c.source.value_type
                && last.target.slave != last.source.slave;
            if !joins {
                stages.push(Stage::new(&run));
                run.clear();
            }
        }
        run.push(c);
    }
    if !run.is_empty() {
        stages.push(Stage::new(&run));
    }
    stages
}

/// Jacobi's stages: every connection from one slave and of one type in one stage (all are
/// read before any is set, so the grouping changes nothing).
pub(crate) fn jacobi_stages(system: &System) -> Vec<Stage> {
    let mut groups: Vec<Vec<&Connection>> = Vec::new();
    for c in system.connections() {
        let key = (c.source.slave, c.source.value_type);
        match groups
            .iter_mut()
            .find(|g| (g[0].source.slave, g[0].source.value_type) == key)
        {
            Some(g) => g.push(c),
            None => groups.push(vec![c]),
        }
    }
    groups.iter().map(|g| Stage::new(g)).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::system::VarRef;
    use crate::value::ValueType;

    fn connection(from: (usize, u32), to: (usize, u32)) -> Connection {
        let var = |(slave, vr): (usize, u32)| VarRef {
            slave,
            value_reference: vr,
            value_type: ValueType::Real,
            name: format!("s{slave}.v{vr}"),
        };
        Connection {
            source: var(from),
            target: var(to),
        }
    }

    #[test]
    fn a_stage_reads_one_slave_at_once_and_sets_each_target_once() {
        let cs = [
            connection((0, 5), (1, 0)),
            connection((0, 6), (2, 3)),
            connection((0, 7), (1, 1)),
        ];
        let refs: Vec<&Connection> = cs.iter().collect();
        let stage = Stage::new(&refs);
        assert_eq!(stage.source.slave, 0);
        assert_eq!(stage.source.vrs, [5, 7, 6]);
        assert_eq!(
            stage.targets,
            [
                Target {
                    slave: 1,
                    vrs: vec![0, 1],
                    range: 0..2
                },
                Target {
                    slave: 2,
                    vrs: vec![3],
                    range: 2..3
                },
            ]
        );
    }
}
