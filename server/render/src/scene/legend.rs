//! The legend panel: the colour scale (or the phases), grid spacing, crash
//! or divergence, and the vehicle scale.

use aerobat_sim::{ExitStatus, Run};

use super::numbers::{format_number, nice_step};
use super::{SceneBuilder, SceneSpec, time_range};
use crate::color::{phase_style, plasma, srgb8, viridis};
use crate::font;
use crate::request::ColorBy;

impl SceneBuilder {
    /// Draws the legend panel; returns its box (x0, y0, x1, y1) in pixels.
    pub(super) fn legend(
        &mut self,
        run: &Run,
        spec: &SceneSpec,
        step: f64,
        scale: f64,
        px: f64,
    ) -> (f64, f64, f64, f64) {
        let tel = &run.telemetry;
        let (t0, t1) = time_range(run);
        let ink = srgb8(30, 32, 38, 1.0);
        let line_h = f64::from(font::GLYPH_H + 4) * px;
        let pad = 4.0 * px;
        let bar_w = 96.0 * px;
        let bar_h = 6.0 * px;
        let mut lines: Vec<String> = Vec::new();
        let mut phases: Vec<u8> = Vec::new();
        let (title, lo, hi) = match spec.color_by {
            ColorBy::Time => ("time [s]", t0, t1),
            ColorBy::EOmega => {
                let e = tel
                    .e_omega_norm_rad_s
                    .iter()
                    .copied()
                    .filter(|e| e.is_finite())
                    .fold(0.0, f64::max);
                ("|eω| [rad/s]", 0.0, e)
            }
            ColorBy::Phase => {
                for &p in &tel.phase {
                    if !phases.contains(&p) {
                        phases.push(p);
                    }
                }
                phases.sort_unstable();
                ("phase", 0.0, 0.0)
            }
        };
        lines.push(format!("grid {} m", format_number(step, step)));
        match (run.exit, &run.crash) {
            (ExitStatus::Crashed, Some(c)) => lines.push(format!("crash (×) t={:.2} s", c.t_s)),
            (ExitStatus::Crashed, None) => lines.push("crashed".into()),
            (ExitStatus::Diverged, _) => lines.push("diverged".into()),
            (ExitStatus::Completed, _) => {}
        }
        if (scale - 1.0).abs() > 1e-9 {
            lines.push(format!(
                "vehicle ×{}",
                format_number(scale, if scale.fract() == 0.0 { 1.0 } else { 0.1 })
            ));
        }
        let tick_step = nice_step((hi - lo).abs().max(1e-6) / 4.0);
        let tick = |v: f64| format_number(v, tick_step);
        let (lo_s, hi_s) = (tick(lo), tick(hi));
        // Layout, top to bottom.
        let mut height = line_h; // title
        let mut width = f64::from(font::text_width(title)) * px;
        if phases.is_empty() {
            height += bar_h + px + line_h;
            width = width.max(bar_w);
        } else {
            for &p in &phases {
                height += line_h;
                width = width.max(line_h + f64::from(font::text_width(phase_style(p).1)) * px);
            }
        }
        for l in &lines {
            height += line_h;
            width = width.max(f64::from(font::text_width(l)) * px);
        }
        let (x0, y0) = (6.0 * px, 6.0 * px);
        let panel = [1.0, 1.0, 1.0, 0.82];
        let panel_box = (
            x0,
            y0,
            x0 + width + 2.0 * pad,
            y0 + height + 2.0 * pad - 3.0 * px,
        );
        self.rect(
            panel_box.0,
            panel_box.1,
            panel_box.2,
            panel_box.3,
            panel,
            panel,
        );
        let (x, mut y) = (x0 + pad, y0 + pad);
        self.text(title, x, y, px, ink);
        y += line_h;
        if phases.is_empty() {
            const SEGMENTS: u32 = 32;
            let map = |s: f64| match spec.color_by {
                ColorBy::EOmega => plasma(s),
                _ => viridis(s),
            };
            for i in 0..SEGMENTS {
                let (s0, s1) = (
                    f64::from(i) / f64::from(SEGMENTS),
                    f64::from(i + 1) / f64::from(SEGMENTS),
                );
                self.rect(
                    x + bar_w * s0,
                    y,
                    x + bar_w * s1,
                    y + bar_h,
                    map(s0),
                    map(s1),
                );
            }
            y += bar_h + px;
            self.text(&lo_s, x, y, px, ink);
            let hw = f64::from(font::text_width(&hi_s)) * px;
            self.text(&hi_s, x + bar_w - hw, y, px, ink);
            y += line_h;
        } else {
            for &p in &phases {
                let (c, label) = phase_style(p);
                let sw = f64::from(font::GLYPH_H) * px;
                self.rect(x, y, x + sw, y + sw, c, c);
                self.text(label, x + line_h, y, px, ink);
                y += line_h;
            }
        }
        for l in &lines {
            self.text(l, x, y, px, ink);
            y += line_h;
        }
        panel_box
    }
}
