//! Heat map figures (`Renderer::render_heatmap`): pixel checks on the
//! synthetic figure of `common::heatmap_figure` (left half of the columns
//! in the mask, a vertical contour between the halves, a marker), the
//! colour bar, the axes, and validation errors. (The picture as a whole is
//! a snapshot in `snapshots.rs`.)

// Helpers outside #[test] fns may unwrap too: a panic is a test failure.
#![allow(clippy::unwrap_used)]

mod common;

use std::sync::OnceLock;

use aerobat_render::{
    CameraPreset, FrameRequest, HeatmapFigure, HeatmapLayout, ImageSize, RenderError,
    RenderOptions, Renderer, RgbaImage,
};
use common::{HEATMAP_NX, HEATMAP_NY, heatmap_figure};

fn renderer() -> &'static Renderer {
    static R: OnceLock<Renderer> = OnceLock::new();
    R.get_or_init(|| Renderer::new(RenderOptions::default()).unwrap())
}

const SIZES: [(u32, u32); 2] = [(1200, 900), (600, 450)];

fn render(fig: &HeatmapFigure) -> (RgbaImage, HeatmapLayout) {
    (
        renderer().render_heatmap(fig).unwrap(),
        fig.layout().unwrap(),
    )
}

fn px(img: &RgbaImage, x: f64, y: f64) -> [u8; 4] {
    img.pixel(x as u32, y as u32)
        .unwrap_or_else(|| panic!("({x}, {y}) is outside the image"))
}

fn is_grey(p: [u8; 4], level: u8) -> bool {
    p[..3].iter().all(|&c| c.abs_diff(level) <= 2)
}

/// Black ink (the contour, text): no viridis colour is this dark in every channel.
fn is_ink(p: [u8; 4]) -> bool {
    p[..3].iter().all(|&c| c < 60)
}

fn is_red(p: [u8; 4]) -> bool {
    p[0] > 150 && p[1] < 90 && p[2] < 90
}

/// Relative luminance (linear), 0..=1.
fn luminance(p: [u8; 4]) -> f64 {
    let lin = |c: u8| {
        let c = f64::from(c) / 255.0;
        if c <= 0.04045 {
            c / 12.92
        } else {
            ((c + 0.055) / 1.055).powf(2.4)
        }
    };
    0.2126 * lin(p[0]) + 0.7152 * lin(p[1]) + 0.0722 * lin(p[2])
}

/// Whether (x, y) is near the marker or its label (drawn over the cells).
fn near_marker(fig: &HeatmapFigure, l: &HeatmapLayout, x: f64, y: f64) -> bool {
    let ([mx, my], label) = fig.marker.as_ref().map(|(a, s)| (*a, s.as_str())).unwrap();
    let [cx, cy] = l.pixel_of(mx, my);
    let label_w = 6.0 * l.px * label.chars().count() as f64;
    let p = l.px;
    (cx - 10.0 * p..=cx + 10.0 * p + label_w).contains(&x)
        && (cy - 22.0 * p..=cy + 10.0 * p).contains(&y)
}

#[test]
fn cells_in_the_mask_are_coloured_the_others_grey() {
    for (w, h) in SIZES {
        let fig = heatmap_figure(ImageSize::new(w, h));
        let (img, l) = render(&fig);
        let mut coloured = 0;
        for iy in 0..HEATMAP_NY {
            let mut last_lum = -1.0;
            for ix in 0..HEATMAP_NX {
                // The contour's casing covers the columns beside the boundary.
                if (HEATMAP_NX / 2 - 1..=HEATMAP_NX / 2).contains(&ix) {
                    continue;
                }
                let [x0, y0, x1, y1] = l.cell_rect(ix, iy);
                let (x, y) = (0.5 * (x0 + x1), 0.5 * (y0 + y1));
                if near_marker(&fig, &l, x, y) {
                    last_lum = -1.0;
                    continue;
                }
                let p = px(&img, x, y);
                if ix < HEATMAP_NX / 2 {
                    let chroma = p[..3].iter().max().unwrap() - p[..3].iter().min().unwrap();
                    assert!(
                        chroma > 40,
                        "{w}x{h} cell ({ix},{iy}) at ({x},{y}) not coloured: {p:?}"
                    );
                    // The value rises to the right along a row; viridis brightens with it.
                    let lum = luminance(p);
                    assert!(
                        lum >= last_lum - 0.005,
                        "{w}x{h} row {iy}: luminance falls at {ix}"
                    );
                    last_lum = lum;
                    coloured += 1;
                } else {
                    // Out of the mask (these cells have values too): grey.
                    assert!(
                        is_grey(p, 190),
                        "{w}x{h} cell ({ix},{iy}) at ({x},{y}) not grey: {p:?}"
                    );
                }
            }
        }
        assert!(coloured > HEATMAP_NX / 2 * HEATMAP_NY * 3 / 4, "{coloured}");
        // White paper in the corners.
        for (x, y) in [(0, 0), (w - 1, 0), (0, h - 1), (w - 1, h - 1)] {
            assert_eq!(img.pixel(x, y), Some([255; 4]), "{w}x{h} corner ({x},{y})");
        }
    }
}

#[test]
fn contour_is_drawn_on_the_boundary_between_the_halves() {
    for (w, h) in SIZES {
        let fig = heatmap_figure(ImageSize::new(w, h));
        let (img, l) = render(&fig);
        let xb = fig.contour[0][0][0];
        let [bx, _] = l.pixel_of(xb, 1.0);
        let [x0, y0, x1, y1] = l.plot;
        let mut rows = 0;
        let mut y = y0 + 2.0;
        while y < y1 - 2.0 {
            if near_marker(&fig, &l, bx, y) {
                y += 1.0;
                continue;
            }
            // (The marker's label is ink too.)
            let ink: Vec<f64> = (x0 as u32..x1 as u32)
                .map(f64::from)
                .filter(|&x| is_ink(px(&img, x, y)) && !near_marker(&fig, &l, x, y))
                .collect();
            assert!(!ink.is_empty(), "{w}x{h}: no contour on row {y}");
            for &x in &ink {
                assert!(
                    (x + 0.5 - bx).abs() <= 1.5 * l.px + 2.0,
                    "{w}x{h}: ink at ({x},{y}), boundary at {bx}"
                );
            }
            // The white casing beside the line.
            let right = ink.iter().copied().fold(0.0, f64::max) + 2.0;
            let c = px(&img, right, y);
            assert!(
                c[..3].iter().all(|&v| v > 200),
                "{w}x{h}: casing at ({right},{y}) = {c:?}"
            );
            rows += 1;
            y += 1.0;
        }
        assert!(f64::from(rows) > 0.6 * (y1 - y0), "{rows} rows");
    }
}

#[test]
fn marker_cross_is_at_its_pixel() {
    for (w, h) in SIZES {
        let fig = heatmap_figure(ImageSize::new(w, h));
        let (img, l) = render(&fig);
        let ([mx, my], _) = fig.marker.clone().unwrap();
        let [cx, cy] = l.pixel_of(mx, my);
        let arm = 5.0 * l.px;
        for (dx, dy) in [(0.0, 0.0), (0.7, 0.0), (-0.7, 0.0), (0.0, 0.7), (0.0, -0.7)] {
            let p = px(&img, cx + dx * arm, cy + dy * arm);
            assert!(
                is_red(p),
                "{w}x{h}: not red at marker offset ({dx},{dy}): {p:?}"
            );
        }
        // Not a filled square: the corners between the arms are not red.
        let p = px(&img, cx + 0.7 * arm, cy + 0.7 * arm);
        assert!(!is_red(p), "{w}x{h}: {p:?}");
        // Red only there.
        for y in 0..h {
            for x in 0..w {
                if is_red(img.pixel(x, y).unwrap()) {
                    let (x, y) = (f64::from(x) + 0.5, f64::from(y) + 0.5);
                    assert!(
                        (x - cx).abs() <= arm + 2.0 * l.px && (y - cy).abs() <= arm + 2.0 * l.px,
                        "{w}x{h}: red at ({x},{y})"
                    );
                }
            }
        }
    }
}

#[test]
fn color_bar_is_a_monotone_gradient_with_ticks() {
    for (w, h) in SIZES {
        let fig = heatmap_figure(ImageSize::new(w, h));
        let (img, l) = render(&fig);
        let [bx0, by0, bx1, by1] = l.color_bar;
        let x = 0.5 * (bx0 + bx1);
        let mut last = -1.0;
        for y in (by0 as u32..by1 as u32).rev() {
            let lum = luminance(px(&img, x, f64::from(y)));
            assert!(
                lum >= last - 0.002,
                "{w}x{h}: bar luminance falls at row {y}"
            );
            last = lum;
        }
        let (bottom, top) = (px(&img, x, by1 - 1.0), px(&img, x, by0));
        // viridis(0) ≈ #440154, viridis(1) ≈ #fde725.
        for (got, want) in bottom.iter().zip([0x44u8, 0x01, 0x54]) {
            assert!(got.abs_diff(want) <= 10, "{w}x{h}: bottom {bottom:?}");
        }
        for (got, want) in top.iter().zip([0xfdu8, 0xe7, 0x25]) {
            assert!(got.abs_diff(want) <= 12, "{w}x{h}: top {top:?}");
        }
        // The coloured cell of the largest value matches the bar's top,
        // the smallest its bottom.
        let (lo, hi) = l.value_range;
        let mut ends = [(f64::INFINITY, 0, 0), (f64::NEG_INFINITY, 0, 0)];
        for iy in 0..HEATMAP_NY {
            for ix in 0..HEATMAP_NX / 2 {
                let v = fig.values[iy * HEATMAP_NX + ix].unwrap();
                if v < ends[0].0 {
                    ends[0] = (v, ix, iy);
                }
                if v > ends[1].0 {
                    ends[1] = (v, ix, iy);
                }
            }
        }
        assert_eq!((ends[0].0, ends[1].0), (lo, hi));
        for ((_, ix, iy), bar) in ends.into_iter().zip([bottom, top]) {
            let [x0, y0, x1, y1] = l.cell_rect(ix, iy);
            let p = px(&img, 0.5 * (x0 + x1), 0.5 * (y0 + y1));
            for (a, b) in p.iter().zip(bar) {
                assert!(
                    a.abs_diff(b) <= 8,
                    "{w}x{h}: cell ({ix},{iy}) {p:?} vs bar {bar:?}"
                );
            }
        }
        assert!(l.bar_y(hi) <= l.bar_y(lo) && l.bar_y(lo) == by1);
        // Tick labels to the right of the bar.
        let ink = count_ink(&img, [bx1 + 1.0, by0, f64::from(w), by1]);
        assert!(ink > 50, "{w}x{h}: {ink} ink pixels right of the bar");
    }
}

fn count_ink(img: &RgbaImage, r: [f64; 4]) -> usize {
    let mut n = 0;
    for y in r[1] as u32..(r[3] as u32).min(img.height()) {
        for x in r[0] as u32..(r[2] as u32).min(img.width()) {
            n += usize::from(is_ink(img.pixel(x, y).unwrap()));
        }
    }
    n
}

#[test]
fn axes_titles_and_legend_are_drawn_around_the_plot() {
    for (w, h) in SIZES {
        let fig = heatmap_figure(ImageSize::new(w, h));
        let (img, l) = render(&fig);
        let [x0, y0, x1, y1] = l.plot;
        let (wf, hf) = (f64::from(w), f64::from(h));
        // The plot takes most of the image.
        assert!(
            (x1 - x0) > 0.6 * wf && (y1 - y0) > 0.55 * hf,
            "{:?}",
            l.plot
        );
        // The frame: ink just outside the plot's edges.
        let mid = (0.5 * (x0 + x1), 0.5 * (y0 + y1));
        for (x, y) in [
            (x0 - 1.0, mid.1),
            (x1, mid.1),
            (mid.0, y0 - 1.0),
            (mid.0, y1),
        ] {
            assert!(is_ink(px(&img, x, y)), "{w}x{h}: no frame at ({x},{y})");
        }
        let regions = [
            ("title", [0.0, 0.0, wf, y0 - 2.0]),
            ("y ticks and label", [0.0, y0, x0 - 2.0, y1]),
            ("x ticks and label", [x0, y1 + 2.0, x1, y1 + 30.0 * l.px]),
            ("legend", [0.0, y1 + 30.0 * l.px, wf, hf]),
        ];
        for (what, r) in regions {
            let n = count_ink(&img, r);
            assert!(n > 100, "{w}x{h}: {n} ink pixels for the {what} in {r:?}");
        }
        // Without them, the same regions are blank.
        let bare = HeatmapFigure {
            title: String::new(),
            legend: Vec::new(),
            ..fig.clone()
        };
        let (img, lb) = render(&bare);
        assert!(
            lb.plot[1] < y0 && lb.plot[3] > y1,
            "the plot grows into the space"
        );
        // (The top y tick label reaches above the plot: left of it.)
        assert_eq!(count_ink(&img, [lb.plot[0], 0.0, wf, lb.plot[1] - 2.0]), 0);
        assert_eq!(count_ink(&img, [0.0, lb.plot[3] + 30.0 * l.px, wf, hf]), 0);
    }
}

#[test]
fn log_axis_cells_are_even_and_centred_on_their_nodes() {
    let fig = heatmap_figure(ImageSize::new(1200, 900));
    let l = fig.layout().unwrap();
    let heights: Vec<f64> = (1..HEATMAP_NY - 1)
        .map(|iy| {
            let r = l.cell_rect(0, iy);
            r[3] - r[1]
        })
        .collect();
    let (min, max) = heights
        .iter()
        .fold((f64::INFINITY, 0.0f64), |(a, b), &v| (a.min(v), b.max(v)));
    assert!(max - min <= 1.0, "row heights {min}..{max}");
    // Edge cells are clipped to the range: half as tall.
    let edge = l.cell_rect(0, 0);
    assert!((edge[3] - edge[1] - 0.5 * min).abs() <= 1.0);
    assert_eq!(edge[3], l.plot[3]);
    for iy in 0..HEATMAP_NY {
        for ix in [0, 7, HEATMAP_NX - 1] {
            let [x, y] = l.pixel_of(fig.x.node(ix, fig.nx), fig.y.node(iy, fig.ny));
            let r = l.cell_rect(ix, iy);
            assert!(
                r[0] <= x && x <= r[2] && r[1] <= y && y <= r[3],
                "node ({ix},{iy})"
            );
        }
    }
}

#[test]
fn figures_render_deterministically_after_frames() {
    let fig = heatmap_figure(ImageSize::new(600, 450));
    let a = renderer().render_heatmap(&fig).unwrap();
    // A frame with meshes in between must leave nothing behind.
    let run = common::flip_run();
    renderer()
        .render_frame(&run, &FrameRequest::thumbnail(CameraPreset::Oblique))
        .unwrap();
    let b = renderer().render_heatmap(&fig).unwrap();
    assert_eq!(a, b);
    assert_eq!(&b.to_png().unwrap()[1..4], b"PNG");
}

#[test]
fn edge_cases_render() {
    let base = heatmap_figure(ImageSize::new(600, 450));
    // Nothing in the mask, no values, a marker outside the ranges.
    let empty = HeatmapFigure {
        values: vec![None; base.values.len()],
        mask: vec![false; base.mask.len()],
        contour: Vec::new(),
        marker: Some(([1e3, 1e3], "outside".into())),
        ..base.clone()
    };
    let (img, l) = render(&empty);
    assert_eq!(l.value_range, (0.0, 1.0));
    let [x0, y0, x1, y1] = l.plot;
    assert!(is_grey(px(&img, 0.5 * (x0 + x1), 0.5 * (y0 + y1)), 190));
    assert!(
        !img.as_bytes()
            .chunks_exact(4)
            .any(|p| is_red([p[0], p[1], p[2], p[3]]))
    );
    // All equal values; the largest and smallest grids; tiny ranges.
    let flat = HeatmapFigure {
        values: vec![Some(2.5); base.values.len()],
        ..base.clone()
    };
    render(&flat);
    for n in [2, 100] {
        let fig = HeatmapFigure {
            nx: n,
            ny: n,
            values: (0..n * n).map(|k| Some(k as f64)).collect(),
            mask: (0..n * n).map(|k| k % 3 != 0).collect(),
            ..base.clone()
        };
        let (img, _) = render(&fig);
        assert_eq!((img.width(), img.height()), (600, 450));
    }
    let mut tiny = base.clone();
    tiny.x.lo = 1.0;
    tiny.x.hi = 1.0 + 1e-9;
    tiny.y.lo = 1e-12;
    tiny.y.hi = 1e12;
    render(&tiny);
    let mut small = heatmap_figure(ImageSize::new(320, 180));
    small.legend.clear();
    render(&small);
}

fn field_of(r: Result<RgbaImage, RenderError>) -> &'static str {
    match r {
        Err(RenderError::BadField { field, .. }) => field,
        Err(other) => panic!("expected BadField, got {other}"),
        Ok(_) => panic!("expected BadField, got an image"),
    }
}

#[test]
fn invalid_figures_name_the_field() {
    let base = heatmap_figure(ImageSize::new(600, 450));
    let bad = |edit: &dyn Fn(&mut HeatmapFigure)| {
        let mut f = base.clone();
        edit(&mut f);
        let from_validate = match f.validate() {
            Err(RenderError::BadField { field, .. }) => field,
            other => panic!("expected BadField from validate, got {other:?}"),
        };
        let field = field_of(renderer().render_heatmap(&f));
        assert_eq!(field, from_validate);
        field
    };
    assert_eq!(bad(&|f| f.nx = 1), "nx");
    assert_eq!(bad(&|f| f.ny = 101), "ny");
    assert_eq!(bad(&|f| f.values.pop().map(|_| ()).unwrap()), "values");
    assert_eq!(bad(&|f| f.values[7] = Some(f64::NAN)), "values");
    assert_eq!(bad(&|f| f.mask.push(true)), "mask");
    assert_eq!(bad(&|f| f.x.lo = f64::NAN), "x.lo");
    assert_eq!(bad(&|f| f.x.hi = f.x.lo), "x.hi");
    assert_eq!(bad(&|f| f.y.lo = 0.0), "y.lo");
    assert_eq!(bad(&|f| f.y.lo = -1.0), "y.lo");
    assert_eq!(bad(&|f| f.y.hi = f64::INFINITY), "y.hi");
    assert_eq!(bad(&|f| f.contour[3][1][0] = f64::NAN), "contour");
    assert_eq!(
        bad(&|f| f.marker = Some(([f64::INFINITY, 0.5], "m".into()))),
        "marker"
    );
    assert_eq!(bad(&|f| f.size = ImageSize::new(100, 450)), "size.width");
    assert_eq!(bad(&|f| f.size = ImageSize::new(600, 5000)), "size.height");
    // A log axis is not validated as linear: lo ≤ 0 is fine there.
    let mut lin = base.clone();
    lin.y.log = false;
    lin.y.lo = -1.0;
    lin.validate().unwrap();
    // Labels that leave no room for a plot.
    let e = renderer()
        .render_heatmap(&HeatmapFigure {
            legend: vec!["a long legend line".into(); 40],
            ..base.clone()
        })
        .unwrap_err();
    assert!(e.to_string().contains("size.height"), "{e}");
    let mut f = base.clone();
    f.nx = 0;
    f.values.clear();
    let e = renderer().render_heatmap(&f).unwrap_err();
    assert!(e.to_string().contains("2..=100"), "{e}");
}
