//! Figures for papers drawn by the renderer: a 2D heat map of a quantity
//! over a grid of two parameters, with a mask (cells in or out of a region,
//! out drawn grey), the region's boundary as a contour, a marker, axes with
//! units (linear or log10), a colour bar and a legend. Plain data: it knows
//! nothing of what the cells mean (the caller names the axes and the colour
//! scale). Validated by [`HeatmapFigure::validate`], drawn by
//! [`crate::Renderer::render_heatmap`]; see `docs/render.md`.

mod layout;
mod ticks;

use serde::{Deserialize, Serialize};

use crate::error::{RenderError, RenderResult};
use crate::request::ImageSize;

pub use self::layout::HeatmapLayout;
pub(crate) use self::layout::text_w;
pub(crate) use self::ticks::{Tick, axis_ticks, bar_ticks};

/// Accepted range of [`HeatmapFigure::nx`] and [`HeatmapFigure::ny`].
pub const HEATMAP_CELLS_RANGE: std::ops::RangeInclusive<usize> = 2..=100;

/// One axis of a figure: its label (with the unit, e.g. `"λ, 1/s"`) and
/// the range of the grid nodes, linear or evenly spaced in log10.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FigureAxis {
    pub label: String,
    pub lo: f64,
    pub hi: f64,
    pub log: bool,
}

impl FigureAxis {
    /// Where `v` lies on the axis: 0 at `lo`, 1 at `hi` (in log10 on a log
    /// axis); outside 0..=1 beyond the range, NaN for v ≤ 0 on a log axis.
    pub fn fraction(&self, v: f64) -> f64 {
        if self.log {
            (v.log10() - self.lo.log10()) / (self.hi.log10() - self.lo.log10())
        } else {
            (v - self.lo) / (self.hi - self.lo)
        }
    }

    /// The value of grid node `k` of `n` (node 0 at `lo`, node n−1 at
    /// `hi`; evenly spaced in log10 on a log axis).
    pub fn node(&self, k: usize, n: usize) -> f64 {
        let s = k as f64 / (n.max(2) - 1) as f64;
        if self.log {
            10f64.powf(self.lo.log10() + s * (self.hi.log10() - self.lo.log10()))
        } else {
            self.lo + s * (self.hi - self.lo)
        }
    }

    fn validate(&self, lo: &'static str, hi: &'static str) -> RenderResult<()> {
        let min = if self.log { "> 0 (log axis)" } else { "finite" };
        if !self.lo.is_finite() || (self.log && self.lo <= 0.0) {
            return Err(RenderError::bad_field(lo, self.lo, min));
        }
        if !self.hi.is_finite() || self.hi <= self.lo {
            return Err(RenderError::bad_field(
                hi,
                self.hi,
                format!("finite, > {lo} = {}", self.lo),
            ));
        }
        Ok(())
    }
}

/// A heat map figure: `nx` × `ny` cells over two axes.
///
/// Cells: row-major, `values[iy * nx + ix]`, `iy = 0` at the bottom. The
/// cell centres are the grid nodes ([`FigureAxis::node`]); a cell reaches
/// half a node step either side of its node, clipped to `lo..=hi` (so the
/// plot spans exactly the axes' ranges and the edge cells are half as
/// wide). A cell with `mask` true and a value is coloured by the value
/// (viridis, from the smallest to the largest such value, shown by the
/// colour bar); `mask` false is drawn neutral grey whatever its value;
/// `mask` true without a value light grey.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct HeatmapFigure {
    /// Above the plot, e.g. `"Certified region (bound), triple flip b1"`.
    pub title: String,
    pub x: FigureAxis,
    pub y: FigureAxis,
    pub nx: usize,
    pub ny: usize,
    /// The coloured quantity per cell (`None`: no value).
    pub values: Vec<Option<f64>>,
    /// `true`: in the region (coloured); `false`: grey.
    pub mask: Vec<bool>,
    /// Label of the colour scale, with its unit.
    pub color_label: String,
    /// Line segments in axis values (x, y), drawn as one black line with a
    /// white casing (the region's boundary); clipped to the plot.
    pub contour: Vec<[[f64; 2]; 2]>,
    /// A point in axis values drawn as a cross, with its label (not drawn
    /// when outside the axes' ranges).
    pub marker: Option<([f64; 2], String)>,
    /// Legend lines under the plot, e.g. `"grey: not certified"`.
    pub legend: Vec<String>,
    pub size: ImageSize,
}

impl HeatmapFigure {
    /// Checks the figure: `size` as for frames, `nx` and `ny` in
    /// [`HEATMAP_CELLS_RANGE`], `values` and `mask` of `nx · ny` cells,
    /// finite values, finite axis ranges with `lo < hi` (and `lo > 0` on a
    /// log axis), finite contour and marker points.
    ///
    /// # Errors
    /// [`RenderError::BadField`] naming the field (`size.width`, `nx`,
    /// `values`, `x.lo`, `contour`, …) and what is allowed.
    pub fn validate(&self) -> RenderResult<()> {
        self.size.validate()?;
        let cells = format!(
            "{}..={}",
            HEATMAP_CELLS_RANGE.start(),
            HEATMAP_CELLS_RANGE.end()
        );
        if !HEATMAP_CELLS_RANGE.contains(&self.nx) {
            return Err(RenderError::bad_field("nx", self.nx, cells));
        }
        if !HEATMAP_CELLS_RANGE.contains(&self.ny) {
            return Err(RenderError::bad_field("ny", self.ny, cells));
        }
        let n = self.nx * self.ny;
        if self.values.len() != n {
            return Err(RenderError::bad_field(
                "values",
                format!("{} cells", self.values.len()),
                format!("nx · ny = {n} cells"),
            ));
        }
        if let Some(k) = self
            .values
            .iter()
            .position(|v| v.is_some_and(|v| !v.is_finite()))
        {
            return Err(RenderError::bad_field(
                "values",
                format!("cell {k} = {:?}", self.values[k]),
                "finite values or none",
            ));
        }
        if self.mask.len() != n {
            return Err(RenderError::bad_field(
                "mask",
                format!("{} cells", self.mask.len()),
                format!("nx · ny = {n} cells"),
            ));
        }
        self.x.validate("x.lo", "x.hi")?;
        self.y.validate("y.lo", "y.hi")?;
        let finite = |p: &[f64; 2]| p.iter().all(|c| c.is_finite());
        if let Some(k) = self.contour.iter().position(|s| !s.iter().all(finite)) {
            return Err(RenderError::bad_field(
                "contour",
                format!("segment {k} = {:?}", self.contour[k]),
                "finite points",
            ));
        }
        if let Some((p, _)) = &self.marker
            && !finite(p)
        {
            return Err(RenderError::bad_field(
                "marker",
                format!("{p:?}"),
                "a finite point",
            ));
        }
        Ok(())
    }

    /// Where the parts of the figure go in the image (validates first).
    ///
    /// # Errors
    /// As [`HeatmapFigure::validate`]; `size` when the image is too small
    /// for the labels to leave a plot.
    pub fn layout(&self) -> RenderResult<HeatmapLayout> {
        self.validate()?;
        HeatmapLayout::new(self)
    }

    /// The range of the colour scale: the smallest and largest value of the
    /// cells in the mask (widened when they are equal; 0..1 without any).
    pub fn value_range(&self) -> (f64, f64) {
        let (lo, hi) = self
            .values
            .iter()
            .zip(&self.mask)
            .filter_map(|(v, &m)| v.filter(|_| m))
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
                (lo.min(v), hi.max(v))
            });
        if lo > hi {
            (0.0, 1.0)
        } else if lo == hi {
            let d = (lo.abs() * 0.05).max(1e-9);
            (lo - d, hi + d)
        } else {
            (lo, hi)
        }
    }
}
