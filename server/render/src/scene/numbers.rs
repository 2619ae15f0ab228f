//! Round numbers: grid spacing, vehicle scale, tick steps, and label text.

/// `raw` (at least 1e-6) rounded to 1, 2, 5 or 10 × 10^k (cut at 1.5, 3.5, 7.5).
pub(crate) fn nice_step(raw: f64) -> f64 {
    let raw = raw.max(1e-6);
    let p = 10f64.powf(raw.log10().floor());
    let m = raw / p;
    let k = if m < 1.5 {
        1.0
    } else if m < 3.5 {
        2.0
    } else if m < 7.5 {
        5.0
    } else {
        10.0
    };
    k * p
}

/// Largest of 1, 1.5, 2, 3, 4, 5, 6, 8 × 10^k not above `raw` (at least 1).
pub(super) fn nice_scale(raw: f64) -> f64 {
    if !raw.is_finite() || raw <= 1.0 {
        return 1.0;
    }
    let p = 10f64.powf(raw.log10().floor());
    let m = raw / p;
    let k = [8.0, 6.0, 5.0, 4.0, 3.0, 2.0, 1.5, 1.0]
        .into_iter()
        .find(|&k| k <= m + 1e-9)
        .unwrap_or(1.0);
    k * p
}

/// Formats `v` with as many decimals as `step` needs.
pub(crate) fn format_number(v: f64, step: f64) -> String {
    let decimals = if step >= 1.0 {
        0
    } else {
        (-step.log10().floor()) as usize
    };
    let v = if v.abs() < step * 1e-6 { 0.0 } else { v };
    format!("{v:.decimals$}")
}

/// A tick label of `v` on a scale of step `step`: as [`format_number`],
/// or `2.5E-4` style when the step is below 0.001 or `v` reaches 10^5.
pub(crate) fn format_tick(v: f64, step: f64) -> String {
    if v.abs() < step * 1e-6 {
        return if step >= 1e-3 {
            format_number(0.0, step)
        } else {
            "0".into()
        };
    }
    if step >= 1e-3 && v.abs() < 1e5 {
        return format_number(v, step);
    }
    let e = v.abs().log10().floor();
    let decimals = (e - step.log10().floor()).clamp(0.0, 4.0) as usize;
    let m = v / 10f64.powf(e);
    // Rounding may carry the mantissa to 10 (9.96 → "10.0").
    let (m, e) = if format!("{:.decimals$}", m.abs()).starts_with("10") {
        (m / 10.0, e + 1.0)
    } else {
        (m, e)
    };
    format!("{m:.decimals$}E{e}")
}

/// The label of `m` · 10^`k` on a log axis: plain from 0.01 to 1000
/// (`0.2`, `50`), else `1E-6` style (`2E-6`).
pub(crate) fn format_decade(m: u32, k: i32) -> String {
    if (-2..=3).contains(&k) {
        format_number(f64::from(m) * 10f64.powi(k), 10f64.powi(k))
    } else {
        format!("{m}E{k}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nice_numbers() {
        assert_eq!(nice_step(0.43), 0.5);
        assert_eq!(nice_step(0.12), 0.1);
        assert_eq!(nice_step(2.6), 2.0);
        assert_eq!(nice_scale(0.4), 1.0);
        assert_eq!(nice_scale(2.7), 2.0);
        assert_eq!(nice_scale(13.0), 10.0);
        assert_eq!(format_number(1.5, 0.5), "1.5");
        assert_eq!(format_number(-0.0, 0.5), "0.0");
        assert_eq!(format_number(2.0, 1.0), "2");
        assert_eq!(format_tick(0.25, 0.05), "0.25");
        assert_eq!(format_tick(2.5e-4, 5e-5), "2.5E-4");
        assert_eq!(format_tick(-3e-6, 1e-6), "-3E-6");
        assert_eq!(format_tick(200_000.0, 50_000.0), "2.0E5");
        assert_eq!(format_tick(0.0, 1e-6), "0");
        assert_eq!(format_tick(9.96e-4, 1e-5), "1.0E-3");
        assert_eq!(format_decade(1, -6), "1E-6");
        assert_eq!(format_decade(1, -2), "0.01");
        assert_eq!(format_decade(5, 2), "500");
        assert_eq!(format_decade(2, 4), "2E4");
    }
}
