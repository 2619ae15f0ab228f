//! The boundary between certified and uncertified nodes of a map, as line
//! segments in axis-value coordinates. Each node is drawn as the block of
//! half a grid step around it (clipped to the axis ranges); wherever two
//! neighbouring nodes differ, the edge their blocks share is a boundary
//! segment. The staircase separates the two sets exactly at the map's
//! resolution; it claims nothing between nodes.

/// A boundary segment `[[x0, y0], [x1, y1]]`, axis values.
pub type Segment = [[f64; 2]; 2];

/// The boundary of `inside` over the subgrid of stride `s` of an `n × n`
/// node grid (`inside[iy * n + ix]`; nodes off the subgrid are ignored),
/// with `to_x`, `to_y` mapping fractional node indices to axis values.
pub fn boundary(
    n: usize,
    s: usize,
    inside: &dyn Fn(usize, usize) -> Option<bool>,
    to_x: &dyn Fn(f64) -> f64,
    to_y: &dyn Fn(f64) -> f64,
) -> Vec<Segment> {
    let last = (n - 1) as f64;
    let half = s as f64 / 2.0;
    let clip = |u: f64| u.clamp(0.0, last);
    let mut out = Vec::new();
    for iy in (0..n).step_by(s) {
        for ix in (0..n).step_by(s) {
            let Some(here) = inside(ix, iy) else { continue };
            // neighbour to the right: a vertical edge at ix + s/2
            if ix + s < n && inside(ix + s, iy).is_some_and(|right| right != here) {
                let u = ix as f64 + half;
                let (v0, v1) = (clip(iy as f64 - half), clip(iy as f64 + half));
                out.push([[to_x(u), to_y(v0)], [to_x(u), to_y(v1)]]);
            }
            // neighbour above: a horizontal edge at iy + s/2
            if iy + s < n && inside(ix, iy + s).is_some_and(|up| up != here) {
                let v = iy as f64 + half;
                let (u0, u1) = (clip(ix as f64 - half), clip(ix as f64 + half));
                out.push([[to_x(u0), to_y(v)], [to_x(u1), to_y(v)]]);
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_half_plane_has_one_straight_boundary() {
        let n = 6;
        let inside = |ix: usize, _iy: usize| Some(ix < 3);
        let id = |u: f64| u;
        let segs = boundary(n, 1, &inside, &id, &id);
        assert_eq!(segs.len(), n);
        for s in &segs {
            assert_eq!(s[0][0], 2.5);
            assert_eq!(s[1][0], 2.5);
        }
        let total: f64 = segs.iter().map(|s| (s[1][1] - s[0][1]).abs()).sum();
        assert!((total - 5.0).abs() < 1e-12, "{total}");
        // a uniform map has no boundary
        assert!(boundary(n, 1, &|_, _| Some(true), &id, &id).is_empty());
        // stride 2: edges between subgrid nodes only
        let segs = boundary(n, 2, &inside, &id, &id);
        assert!(
            segs.iter().all(|s| s[0][0] == 3.0 && s[1][0] == 3.0),
            "{segs:?}"
        );
    }
}
