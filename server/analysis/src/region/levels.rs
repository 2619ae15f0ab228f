//! Progressive refinement of an `n × n` map: level `k` computes the nodes
//! on the subgrid of stride `STRIDES[k]` that coarser levels have not, so
//! the first picture (stride 16: at most 7 × 7 nodes of a 100 × 100 map)
//! comes after a handful of certificates and every node is computed once.

/// Subgrid strides, coarsest first; a map uses those below its `n`.
pub const STRIDES: [usize; 5] = [16, 8, 4, 2, 1];

/// The strides a map of `n` nodes per axis refines through.
pub fn strides(n: usize) -> Vec<usize> {
    STRIDES
        .iter()
        .copied()
        .filter(|&s| s == 1 || s < n)
        .collect()
}

/// The nodes `(ix, iy)` level `level` computes (row by row).
pub fn nodes(n: usize, strides: &[usize], level: usize) -> Vec<(usize, usize)> {
    let s = strides[level];
    let coarser = &strides[..level];
    let on = |i: usize, t: usize| i.is_multiple_of(t);
    let mut out = Vec::new();
    for iy in (0..n).step_by(s) {
        for ix in (0..n).step_by(s) {
            if !coarser.iter().any(|&t| on(ix, t) && on(iy, t)) {
                out.push((ix, iy));
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_node_is_computed_exactly_once() {
        for n in [2, 3, 8, 17, 50, 100] {
            let st = strides(n);
            assert_eq!(st.last(), Some(&1));
            let mut seen = vec![0u32; n * n];
            for level in 0..st.len() {
                for (ix, iy) in nodes(n, &st, level) {
                    assert!(ix.is_multiple_of(st[level]) && iy.is_multiple_of(st[level]));
                    seen[iy * n + ix] += 1;
                }
            }
            assert!(seen.iter().all(|&c| c == 1), "n = {n}");
        }
        let st = strides(50);
        assert_eq!(st, vec![16, 8, 4, 2, 1]);
        assert_eq!(nodes(50, &st, 0).len(), 16);
        assert_eq!(strides(8), vec![4, 2, 1]);
    }
}
