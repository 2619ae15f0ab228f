//! Where the parts of a heat map figure go: the plot (the cells), the axes'
//! ticks and labels, the colour bar, the title and the legend, sized from
//! the image height and the texts' widths (see `docs/render.md`).

use super::{FigureAxis, HeatmapFigure, Tick, axis_ticks, bar_ticks};
use crate::error::{RenderError, RenderResult};
use crate::font;

/// Smallest plot, px per axis, that a figure's labels must leave.
const MIN_PLOT_PX: f64 = 40.0;

/// A text's place: its font pixel size and its lines, each with its
/// anchor (px): the top-left corner of horizontal text; the bottom-left
/// corner of the box of turned text ([`HeatmapLayout::y_label`], the
/// colour label).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Label {
    pub px: f64,
    pub lines: Vec<(String, [f64; 2])>,
}

/// Space between the lines of a wrapped label, in font pixels.
const LINE_GAP: f64 = 3.0;

/// The figure's geometry in image pixels (origin top-left, y down).
#[derive(Debug, Clone, PartialEq)]
pub struct HeatmapLayout {
    /// Font pixel size of the tick labels and the legend, px.
    pub px: f64,
    /// The plot (the cells' area, inside the axes' frame): x0, y0, x1, y1, px.
    pub plot: [f64; 4],
    /// The colour bar: x0, y0, x1, y1, px (its bottom is the lowest value).
    pub color_bar: [f64; 4],
    /// The colour scale's range (see [`HeatmapFigure::value_range`]).
    pub value_range: (f64, f64),
    x: FigureAxis,
    y: FigureAxis,
    nx: usize,
    ny: usize,
    pub(crate) x_ticks: Vec<Tick>,
    pub(crate) y_ticks: Vec<Tick>,
    pub(crate) bar_ticks: Vec<Tick>,
    /// Major tick length and the frame's line width, px.
    pub(crate) tick_len: f64,
    pub(crate) line_w: f64,
    pub(crate) title: Label,
    pub(crate) x_label: Label,
    pub(crate) y_label: Label,
    pub(crate) color_label: Label,
    /// The legend lines and their top-left corners.
    pub(crate) legend: Label,
}

/// Width of `s` at font pixel size `px`, px.
pub(crate) fn text_w(s: &str, px: f64) -> f64 {
    f64::from(font::text_width(s)) * px
}

/// The largest font pixel size up to `max` at which `s` is at most
/// `avail` px long (1 when none is).
fn fit_px(s: &str, avail: f64, max: f64) -> f64 {
    let mut q = max.max(1.0);
    while q > 1.0 && text_w(s, q) > avail {
        q -= 1.0;
    }
    q
}

/// `s` as the lines it is drawn in and their font pixel size: one line at
/// `max` if it fits `avail` px, else two (split at the space that makes the
/// longer the shortest) if they fit, else one line at the largest size that
/// fits (at least 1).
fn wrap(s: &str, avail: f64, max: f64) -> (Vec<String>, f64) {
    if text_w(s, max) <= avail {
        return (vec![s.to_owned()], max);
    }
    let split = s
        .char_indices()
        .filter(|&(_, c)| c == ' ')
        .map(|(i, _)| (s[..i].trim_end(), s[i..].trim_start()))
        .filter(|(a, b)| !a.is_empty() && !b.is_empty())
        .min_by_key(|(a, b)| font::text_width(a).max(font::text_width(b)));
    match split {
        Some((a, b)) if text_w(a, max).max(text_w(b, max)) <= avail => {
            (vec![a.to_owned(), b.to_owned()], max)
        }
        _ => (vec![s.to_owned()], fit_px(s, avail, max)),
    }
}

/// The thickness of `n` lines of text at font pixel size `q`, px (0 for none).
fn block(n: usize, q: f64) -> f64 {
    if n == 0 {
        0.0
    } else {
        n as f64 * f64::from(font::GLYPH_H) * q + (n - 1) as f64 * LINE_GAP * q
    }
}

/// The lines of `text` wrapped to `avail` px at most `max`, the text empty
/// of lines when `text` is.
fn wrapped(text: &str, avail: f64, max: f64) -> (Vec<String>, f64) {
    if text.is_empty() {
        (Vec::new(), max)
    } else {
        wrap(text, avail, max)
    }
}

impl HeatmapLayout {
    /// The layout of a validated `fig`.
    pub(super) fn new(fig: &HeatmapFigure) -> RenderResult<HeatmapLayout> {
        let (w, h) = (f64::from(fig.size.width), f64::from(fig.size.height));
        // 2 at 600×450, 3 at 1200×900.
        let p = (h / 300.0).min(w / 400.0).round().max(1.0);
        let gh = f64::from(font::GLYPH_H);
        let pad = 6.0 * p;
        let tick_len = 3.0 * p;
        let line_w = (0.5 * p).round().max(1.0);
        let bar_w = 6.0 * p;

        // The title one size up where it fits on one line.
        let (title, title_px) = if text_w(&fig.title, p + 1.0) <= w - 2.0 * pad {
            wrapped(&fig.title, w - 2.0 * pad, p + 1.0)
        } else {
            wrapped(&fig.title, w - 2.0 * pad, p)
        };
        let plot_y0 = if title.is_empty() {
            pad
        } else {
            pad + block(title.len(), title_px) + 5.0 * p
        }
        .round();

        // The legend in rows at the bottom, wrapped at the image's width.
        let row_h = gh * p + 4.0 * p;
        let mut rows: Vec<Vec<(f64, &str)>> = Vec::new();
        let mut x_at = f64::INFINITY;
        for l in fig.legend.iter().filter(|l| !l.is_empty()) {
            let lw = text_w(l, p);
            if x_at + lw > w - pad {
                rows.push(Vec::new());
                x_at = pad;
            }
            if let Some(row) = rows.last_mut() {
                row.push((x_at, l));
            }
            x_at += lw + 12.0 * p;
        }
        // Rows and the space above them.
        let legend_h = if rows.is_empty() {
            0.0
        } else {
            rows.len() as f64 * row_h - 4.0 * p + 6.0 * p
        };
        let (x_label, x_label_px) = wrapped(&fig.x.label, w - 2.0 * pad, p);
        let x_label_y = tick_len + 2.0 * p + gh * p + 4.0 * p;
        let below = x_label_y + block(x_label.len(), x_label_px);
        let plot_y1 = (h - pad - legend_h - below).round();
        let plot_h = plot_y1 - plot_y0;
        if plot_h < MIN_PLOT_PX {
            return Err(too_small(fig, "height"));
        }

        let tall = |_: &str| gh * p;
        let y_ticks = axis_ticks(&fig.y, plot_h, 2.0 * p, &tall);
        let value_range = fig.value_range();
        let bar = bar_ticks(value_range.0, value_range.1, plot_h, 2.0 * p, &tall);
        let widest = |t: &[Tick]| {
            t.iter()
                .filter_map(|t| t.label.as_deref())
                .map(|l| text_w(l, p))
                .fold(0.0, f64::max)
        };
        let (y_label, y_label_px) = wrapped(&fig.y.label, plot_h, p);
        let (color_label, color_label_px) = wrapped(&fig.color_label, plot_h, p);
        let y_label_w = block(y_label.len(), y_label_px);
        let color_label_w = block(color_label.len(), color_label_px);
        let plot_x0 = (pad + y_label_w + 4.0 * p + widest(&y_ticks) + 2.0 * p + tick_len).round();
        let right =
            6.0 * p + bar_w + tick_len + 2.0 * p + widest(&bar) + 4.0 * p + color_label_w + pad;
        let plot_x1 = (w - right).round();
        let plot_w = plot_x1 - plot_x0;
        if plot_w < MIN_PLOT_PX {
            return Err(too_small(fig, "width"));
        }
        let x_ticks = axis_ticks(&fig.x, plot_w, 3.0 * p, &|s| text_w(s, p));

        let mid_x = 0.5 * (plot_x0 + plot_x1);
        let mid_y = 0.5 * (plot_y0 + plot_y1);
        // Horizontal lines centred on the plot (kept inside the image),
        // from `y0` down; turned lines centred on the plot's middle, from
        // `x0` to the right.
        let across = |lines: Vec<String>, q: f64, y0: f64| Label {
            px: q,
            lines: lines
                .into_iter()
                .enumerate()
                .map(|(i, l)| {
                    let tw = text_w(&l, q);
                    let lo = pad.min(w - tw);
                    let x = (mid_x - 0.5 * tw).clamp(lo, (w - pad - tw).max(lo));
                    let y = y0 + i as f64 * (gh + LINE_GAP) * q;
                    (l, [x.round(), y.round()])
                })
                .collect(),
        };
        let up = |lines: Vec<String>, q: f64, x0: f64| Label {
            px: q,
            lines: lines
                .into_iter()
                .enumerate()
                .map(|(i, l)| {
                    let x = x0 + i as f64 * (gh + LINE_GAP) * q;
                    let y = mid_y + 0.5 * text_w(&l, q);
                    (l, [x.round(), y.round()])
                })
                .collect(),
        };
        let bar_x0 = plot_x1 + 6.0 * p;
        let color_label_x = bar_x0 + bar_w + tick_len + 2.0 * p + widest(&bar) + 4.0 * p;
        let color_bar = [bar_x0, plot_y0, bar_x0 + bar_w, plot_y1];
        let legend_y0 = h - pad - (legend_h - 6.0 * p).max(0.0);
        Ok(HeatmapLayout {
            px: p,
            plot: [plot_x0, plot_y0, plot_x1, plot_y1],
            color_bar,
            value_range,
            x: fig.x.clone(),
            y: fig.y.clone(),
            nx: fig.nx,
            ny: fig.ny,
            x_ticks,
            y_ticks,
            bar_ticks: bar,
            tick_len,
            line_w,
            title: across(title, title_px, pad),
            x_label: across(x_label, x_label_px, plot_y1 + x_label_y),
            y_label: up(y_label, y_label_px, pad),
            color_label: up(color_label, color_label_px, color_label_x),
            legend: Label {
                px: p,
                lines: rows
                    .iter()
                    .enumerate()
                    .flat_map(|(r, row)| {
                        row.iter().map(move |&(x, l)| {
                            (
                                l.to_owned(),
                                [x.round(), (legend_y0 + r as f64 * row_h).round()],
                            )
                        })
                    })
                    .collect(),
            },
        })
    }

    /// The pixel of the point (`x`, `y`) in axis values (log-aware);
    /// outside [`HeatmapLayout::plot`] beyond the axes' ranges.
    pub fn pixel_of(&self, x: f64, y: f64) -> [f64; 2] {
        let [x0, y0, x1, y1] = self.plot;
        [
            x0 + self.x.fraction(x) * (x1 - x0),
            y1 - self.y.fraction(y) * (y1 - y0),
        ]
    }

    /// The pixel rectangle of cell (`ix`, `iy`) (`iy = 0` at the bottom):
    /// x0, y0, x1, y1 on whole pixels, half a node step either side of its
    /// node, clipped to the plot. Neighbours share their edges.
    pub fn cell_rect(&self, ix: usize, iy: usize) -> [f64; 4] {
        let [x0, y0, x1, y1] = self.plot;
        let edge = |k: usize, n: usize| ((k as f64 - 0.5) / (n - 1) as f64).clamp(0.0, 1.0);
        let px = |k: usize| (x0 + edge(k, self.nx) * (x1 - x0)).round();
        let py = |k: usize| (y1 - edge(k, self.ny) * (y1 - y0)).round();
        [px(ix), py(iy + 1), px(ix + 1), py(iy)]
    }

    /// The row of the colour bar where value `v` lies (clamped to the bar).
    pub fn bar_y(&self, v: f64) -> f64 {
        let (lo, hi) = self.value_range;
        let s = ((v - lo) / (hi - lo)).clamp(0.0, 1.0);
        self.color_bar[3] - s * (self.color_bar[3] - self.color_bar[1])
    }

    /// Where a value lies on the colour scale, 0..=1.
    pub(crate) fn color_fraction(&self, v: f64) -> f64 {
        let (lo, hi) = self.value_range;
        ((v - lo) / (hi - lo)).clamp(0.0, 1.0)
    }
}

fn too_small(fig: &HeatmapFigure, axis: &str) -> RenderError {
    RenderError::bad_field(
        if axis == "width" {
            "size.width"
        } else {
            "size.height"
        },
        fig.size,
        format!(
            "an image whose {axis} leaves a plot of at least {MIN_PLOT_PX} px beside the labels"
        ),
    )
}
