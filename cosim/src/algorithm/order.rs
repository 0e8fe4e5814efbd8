//! The order in which Gauss-Seidel resolves connections at a communication point, from the
//! direct-feedthrough dependencies the slaves declare.
//!
//! The graph's nodes are the connected variables. A connection adds source -> target; a
//! slave whose output depends directly on one of its inputs adds input -> output. A
//! connection may be resolved (its source read) once every input its source depends on has
//! been set, i.e. in topological order of the sources. A cycle is an algebraic loop.

use std::collections::HashMap;

use crate::error::{Error, Result};
use crate::system::{System, VarRef};

/// The connection indices in an order where each source is read after every input it
/// feeds through from has been set; ties keep the declaration order. An algebraic loop is
/// an error naming the variables of one cycle.
pub fn exchange_order(system: &System) -> Result<Vec<usize>> {
    let mut nodes: Vec<VarRef> = Vec::new();
    let mut index: HashMap<VarRef, usize> = HashMap::new();
    let mut node = |v: &VarRef, nodes: &mut Vec<VarRef>| -> usize {
        *index.entry(v.clone()).or_insert_with(|| {
            nodes.push(v.clone());
            nodes.len() - 1
        })
    };
    let mut edges: Vec<(usize, usize)> = Vec::new();
    let connections = system.connections();
    let ends: Vec<(usize, usize)> = connections
        .iter()
        .map(|c| (node(&c.source, &mut nodes), node(&c.target, &mut nodes)))
        .collect();
    edges.extend(ends.iter().copied());
    // input -> output inside each slave, for connected outputs fed by connected inputs.
    for &(src, _) in &ends {
        let out = &nodes[src];
        let slave = &system.slaves()[out.slave];
        let Some((component, variable)) = out.name.split_once('.') else {
            continue;
        };
        let Some(info) = slave.variable(variable) else {
            continue;
        };
        for input in &info.feedthrough {
            let input_name = format!("{component}.{input}");
            if let Some(i) = nodes
                .iter()
                .position(|n| n.slave == out.slave && n.name == input_name)
            {
                if !edges.contains(&(i, src)) {
                    edges.push((i, src));
                }
            }
        }
    }
    let rank = topological_rank(nodes.len(), &edges).map_err(|cycle| Error::AlgebraicLoop {
        cycle: cycle.into_iter().map(|i| nodes[i].name.clone()).collect(),
    })?;
    let mut order: Vec<usize> = (0..connections.len()).collect();
    order.sort_by_key(|&c| rank[ends[c].0]);
    Ok(order)
}

/// Kahn's algorithm: each node's position in a topological order (lowest index first among
/// ready nodes), or one cycle (first node repeated at the end) if there is none.
fn topological_rank(n: usize, edges: &[(usize, usize)]) -> Result<Vec<usize>, Vec<usize>> {
    let mut indegree = vec![0usize; n];
    for &(_, b) in edges {
        indegree[b] += 1;
    }
    let mut rank = vec![usize::MAX; n];
    let mut ready: std::collections::BTreeSet<usize> =
        (0..n).filter(|&i| indegree[i] == 0).collect();
    let mut next = 0;
    while let Some(i) = ready.pop_first() {
        rank[i] = next;
        next += 1;
        for &(a, b) in edges {
            if a == i {
                indegree[b] -= 1;
                if indegree[b] == 0 {
                    ready.insert(b);
                }
            }
        }
    }
    if next == n {
        return Ok(rank);
    }
    // Every node left has a predecessor that is also left: walk predecessors until one
    // repeats; the walk between the repeats, reversed, is a cycle.
    let left = |i: usize| rank[i] == usize::MAX;
    let start = (0..n).find(|&i| left(i)).unwrap_or(0);
    let mut walk = vec![start];
    loop {
        let current = walk[walk.len() - 1];
        let Some(&(pred, _)) = edges.iter().find(|&&(a, b)| b == current && left(a)) else {
            return Err(walk);
        };
        if let Some(pos) = walk.iter().position(|&w| w == pred) {
            let mut cycle: Vec<usize> = walk[pos..].to_vec();
            cycle.reverse();
            // Start at the first-declared node, so the message does not depend on the walk.
            let first = (0..cycle.len()).min_by_key(|&i| cycle[i]).unwrap_or(0);
            cycle.rotate_left(first);
            cycle.push(cycle[0]);
            return Err(cycle);
        }
        walk.push(pred);
    }
}

#[cfg(test)]
mod tests {
    use super::topological_rank;

    #[test]
    fn ranks_a_chain_and_finds_a_cycle() {
        assert_eq!(topological_rank(3, &[(2, 1), (1, 0)]), Ok(vec![2, 1, 0]));
        let cycle = topological_rank(4, &[(0, 1), (1, 2), (2, 3), (3, 1)]).unwrap_err();
        assert_eq!(cycle, vec![1, 2, 3, 1]);
    }
}
