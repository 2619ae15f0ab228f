//! A region map as a figure of the renderer ([`aerobat_render::HeatmapFigure`]):
//! certified nodes coloured by the guaranteed decay rate (Proposition 2.5)
//! or the hull margin, the others grey, the certified boundary, the
//! configured gains as a marker, axes with units, the legend saying these
//! are bounds.

use aerobat_analysis::region::{AxisScale, RegionAxis, RegionMap};
use aerobat_render::{FigureAxis, HeatmapFigure, ImageSize, RenderOptions, Renderer};

use super::CliError;

fn axis(a: &RegionAxis) -> FigureAxis {
    FigureAxis {
        label: if a.unit.is_empty() {
            a.label.clone()
        } else {
            // the units as printed: N·m·s/rad, kg·m²
            format!(
                "{}, {}",
                a.label,
                a.unit.replace('*', "·").replace("^2", "²")
            )
        },
        lo: a.lo,
        hi: a.hi,
        log: a.scale == AxisScale::Log,
    }
}

/// The figure of `map`, titled `title`.
pub fn figure(map: &RegionMap, title: &str, size: ImageSize) -> HeatmapFigure {
    let decay = map.method == "proposition_2_5";
    let values = map
        .cells
        .iter()
        .map(|c| if decay { c.decay_rate_per_s } else { c.margin })
        .collect();
    let gamma = match map.gamma.gamma_per_s {
        Some(g) if decay => format!("γ = {g} 1/s at every node"),
        None if decay => "γ: each node's best of 110..230 1/s".to_string(),
        _ => "hull check: no γ".to_string(),
    };
    HeatmapFigure {
        title: format!("Certified region (bound): {title}"),
        x: axis(&map.x),
        y: axis(&map.y),
        nx: map.n,
        ny: map.n,
        values,
        mask: map.cells.iter().map(|c| c.certified).collect(),
        color_label: if decay {
            "guaranteed decay ρ3/(2ρ2) (2.63), 1/s".into()
        } else {
            "hull margin (relative)".into()
        },
        contour: map.contour.clone(),
        marker: Some((
            [map.current.x, map.current.y],
            format!(
                "configured gains ({})",
                if map.current.certified {
                    "certified"
                } else {
                    "not certified"
                }
            ),
        )),
        legend: vec![
            format!(
                "{}: bounds, not simulations. {} of {} nodes certified",
                map.method.replace('_', " "),
                map.counts.certified,
                map.counts.cells
            ),
            gamma,
            "grey: not certified. line: certified boundary".into(),
        ],
        size,
    }
}

/// The PNG bytes of `map`'s figure, drawn by the renderer.
pub fn png(map: &RegionMap, title: &str, size: ImageSize) -> Result<Vec<u8>, CliError> {
    let renderer = Renderer::new(RenderOptions::default())?;
    let image = renderer.render_heatmap(&figure(map, title, size))?;
    Ok(image.to_png()?)
}
