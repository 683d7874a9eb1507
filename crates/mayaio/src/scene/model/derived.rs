//! The indexes derived from the model's tables (DAG children, connections by node), made
//! on first use after a change: counting sorts into CSR form.

use super::{ConnData, Derived, Model, NodeId, CONN_DELETED, DAG};

/// Counting sort of (key, value) pairs into CSR form over `keys` keys.
fn csr(keys: usize, pairs: impl Iterator<Item = (usize, u32)> + Clone) -> (Vec<u32>, Vec<u32>) {
    let mut start = vec![0u32; keys + 1];
    let mut total = 0usize;
    for (k, _) in pairs.clone() {
        start[k + 1] += 1;
        total += 1;
    }
    for i in 0..keys {
        start[i + 1] += start[i];
    }
    let mut fill = start.clone();
    let mut ids = vec![0u32; total];
    for (k, v) in pairs {
        ids[fill[k] as usize] = v;
        fill[k] += 1;
    }
    (start, ids)
}

pub(crate) fn derive(m: &Model) -> Derived {
    let n = m.nodes.len();
    let world = n;
    let child_pairs = (0..n as NodeId).filter(|&c| m.live(c)).flat_map(move |c| {
        let data = &m.nodes[c as usize];
        let mut ps: Vec<usize> = m.parents(c).into_iter().map(|p| p as usize).collect();
        if data.has(DAG) && m.under_world(c) {
            ps.push(world);
        }
        ps.into_iter().map(move |p| (p, c))
    });
    let (child_start, child_ids) = csr(n + 1, child_pairs);
    let live = |c: &&ConnData| c.flags & CONN_DELETED == 0;
    let out = m
        .connections
        .iter()
        .enumerate()
        .filter(|(_, c)| live(c))
        .map(|(i, c)| (c.src as usize, i as u32));
    let (out_start, out_ids) = csr(n, out);
    let inc = m
        .connections
        .iter()
        .enumerate()
        .filter(|(_, c)| live(c))
        .map(|(i, c)| (c.dst as usize, i as u32));
    let (in_start, in_ids) = csr(n, inc);
    Derived {
        child_start,
        child_ids,
        out_start,
        out_ids,
        in_start,
        in_ids,
    }
}
