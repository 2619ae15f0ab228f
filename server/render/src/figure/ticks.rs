//! Axis and colour-bar ticks: round linear steps (1, 2, 5 × 10^k) or, on
//! a log10 axis, decades with unlabelled minor ticks at 2…9 × 10^k; as
//! many labels as fit the axis's length.

use super::FigureAxis;
use crate::scene::numbers::{format_decade, format_tick, nice_step};

/// One tick: where it lies on its axis (0 at `lo`, 1 at `hi`), its label
/// (none on minor ticks), and whether it is major (drawn longer).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Tick {
    pub frac: f64,
    pub label: Option<String>,
    pub major: bool,
}

/// Slack at the ends of an axis, as a share of its length: a tick this
/// close beyond `lo` or `hi` still counts (rounding of the nodes).
const END_SLACK: f64 = 1e-9;

/// The ticks of `axis` drawn `span_px` long: labels at least `gap_px`
/// apart, `extent(label)` their size along the axis, px.
pub(crate) fn axis_ticks(
    axis: &FigureAxis,
    span_px: f64,
    gap_px: f64,
    extent: &dyn Fn(&str) -> f64,
) -> Vec<Tick> {
    if axis.log {
        log_ticks(axis, span_px, gap_px, extent)
    } else {
        linear_ticks(axis.lo, axis.hi, span_px, gap_px, extent)
    }
}

/// The ticks of a colour bar of values `lo..=hi` drawn `span_px` long
/// (linear; the ends labelled when fewer than two round values fall inside).
pub(crate) fn bar_ticks(
    lo: f64,
    hi: f64,
    span_px: f64,
    gap_px: f64,
    extent: &dyn Fn(&str) -> f64,
) -> Vec<Tick> {
    let ticks = linear_ticks(lo, hi, span_px, gap_px, extent);
    if ticks.iter().filter(|t| t.label.is_some()).count() >= 2 {
        return ticks;
    }
    let step = (hi - lo) / 10.0;
    [(0.0, lo), (1.0, hi)]
        .into_iter()
        .map(|(frac, v)| Tick {
            frac,
            label: Some(format_tick(v, step)),
            major: true,
        })
        .collect()
}

/// Multiples of the smallest round step from `(hi − lo) / 6` up whose
/// labels fit with `gap_px` between them.
fn linear_ticks(
    lo: f64,
    hi: f64,
    span_px: f64,
    gap_px: f64,
    extent: &dyn Fn(&str) -> f64,
) -> Vec<Tick> {
    let range = hi - lo;
    let mut best = Vec::new();
    for n in (1..=6).rev() {
        let step = nice_step(range / f64::from(n));
        let k0 = (lo / step - END_SLACK * range / step).ceil() as i64;
        let k1 = (hi / step + END_SLACK * range / step).floor() as i64;
        let ticks: Vec<Tick> = (k0..=k1)
            .map(|k| {
                let v = k as f64 * step;
                Tick {
                    frac: ((v - lo) / range).clamp(0.0, 1.0),
                    label: Some(format_tick(v, step)),
                    major: true,
                }
            })
            .collect();
        let fits = labels_fit(&ticks, span_px, gap_px, extent);
        best = ticks;
        if fits {
            break;
        }
    }
    best
}

/// Decades (every first, second, third … labelled, as many as fit) and
/// minor ticks; within less than two decades the minor ticks at 2 and 5 ×
/// 10^k are labelled too.
fn log_ticks(
    axis: &FigureAxis,
    span_px: f64,
    gap_px: f64,
    extent: &dyn Fn(&str) -> f64,
) -> Vec<Tick> {
    let (l0, l1) = (axis.lo.log10(), axis.hi.log10());
    let slack = END_SLACK * (l1 - l0);
    let k0 = (l0 - slack).floor() as i32;
    let k1 = (l1 + slack).ceil() as i32;
    let mut ticks = Vec::new();
    for k in k0..=k1 {
        for m in 1..=9u32 {
            let lv = (f64::from(m) * 10f64.powi(k)).log10();
            if lv < l0 - slack || lv > l1 + slack {
                continue;
            }
            ticks.push((
                m,
                k,
                Tick {
                    frac: ((lv - l0) / (l1 - l0)).clamp(0.0, 1.0),
                    label: None,
                    major: m == 1,
                },
            ));
        }
    }
    let decades = ticks.iter().filter(|t| t.0 == 1).count();
    let labelled = |m: u32| {
        if decades >= 2 {
            m == 1
        } else {
            matches!(m, 1 | 2 | 5)
        }
    };
    for stride in [1, 2, 3, 4, 5, 10, 20] {
        let mut n = 0;
        for (m, k, t) in &mut ticks {
            t.label = None;
            if labelled(*m) {
                if n % stride == 0 {
                    t.label = Some(format_decade(*m, *k));
                }
                n += 1;
            }
        }
        let plain: Vec<Tick> = ticks.iter().map(|t| t.2.clone()).collect();
        if labels_fit(&plain, span_px, gap_px, extent) {
            break;
        }
    }
    ticks.into_iter().map(|t| t.2).collect()
}

/// Whether consecutive labels, centred on their ticks, leave `gap_px`
/// between them.
fn labels_fit(ticks: &[Tick], span_px: f64, gap_px: f64, extent: &dyn Fn(&str) -> f64) -> bool {
    let placed: Vec<(f64, f64)> = ticks
        .iter()
        .filter_map(|t| t.label.as_deref().map(|l| (t.frac * span_px, extent(l))))
        .collect();
    placed
        .windows(2)
        .all(|w| (w[1].0 - w[0].0) >= 0.5 * (w[0].1 + w[1].1) + gap_px)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn axis(lo: f64, hi: f64, log: bool) -> FigureAxis {
        FigureAxis {
            label: String::new(),
            lo,
            hi,
            log,
        }
    }

    fn labels(t: &[Tick]) -> Vec<&str> {
        t.iter().filter_map(|t| t.label.as_deref()).collect()
    }

    /// Six pixels per character, as the font at one pixel.
    fn width(s: &str) -> f64 {
        6.0 * s.chars().count() as f64
    }

    #[test]
    fn linear_ticks_are_round_and_fit() {
        let t = axis_ticks(&axis(0.0, 10.0, false), 600.0, 12.0, &width);
        assert_eq!(labels(&t), ["0", "2", "4", "6", "8", "10"]);
        assert!((t[1].frac - 0.2).abs() < 1e-12);
        // Short axis: fewer labels, none overlapping.
        let t = axis_ticks(&axis(0.0, 10.0, false), 60.0, 12.0, &width);
        assert!(labels(&t).len() <= 3, "{:?}", labels(&t));
        assert!(labels_fit(&t, 60.0, 12.0, &width));
        // Ranges not starting on a step: ticks inside only.
        let t = axis_ticks(&axis(0.13, 0.87, false), 600.0, 12.0, &width);
        assert_eq!(
            labels(&t),
            ["0.2", "0.3", "0.4", "0.5", "0.6", "0.7", "0.8"]
        );
        assert!(t.iter().all(|t| (0.0..=1.0).contains(&t.frac)));
    }

    #[test]
    fn log_ticks_are_decades_with_minor_ticks() {
        let t = axis_ticks(&axis(1e-6, 1e-2, true), 600.0, 12.0, &width);
        assert_eq!(labels(&t), ["1E-6", "1E-5", "1E-4", "1E-3", "0.01"]);
        assert_eq!(t.iter().filter(|t| t.major).count(), 5);
        assert_eq!(t.len(), 4 * 9 + 1);
        assert!((t[1].frac - 2f64.log10() / 4.0).abs() < 1e-12);
        // Crowded: every other decade.
        let t = axis_ticks(&axis(1e-6, 1e2, true), 120.0, 6.0, &width);
        let l = labels(&t);
        assert!(l.len() < 9 && l[0] == "1E-6", "{l:?}");
        // Under two decades: 1, 2, 5 labelled.
        let t = axis_ticks(&axis(2.0, 40.0, true), 600.0, 12.0, &width);
        assert_eq!(labels(&t), ["2", "5", "10", "20"]);
    }

    #[test]
    fn bar_ticks_label_the_ends_of_a_narrow_range() {
        let t = bar_ticks(0.5, 0.51, 300.0, 4.0, &|_| 7.0);
        assert!(labels(&t).len() >= 2);
        let t = bar_ticks(1.011, 1.019, 20.0, 4.0, &|_| 7.0);
        assert_eq!(labels(&t).len(), 2, "{:?}", labels(&t));
        assert_eq!((t[0].frac, t[1].frac), (0.0, 1.0));
    }
}
