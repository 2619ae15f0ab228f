//! Round numbers: grid spacing, vehicle scale, and label text.

/// `raw` (at least 1e-6) rounded to 1, 2, 5 or 10 × 10^k (cut at 1.5, 3.5, 7.5).
pub(super) fn nice_step(raw: f64) -> f64 {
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
pub(super) fn format_number(v: f64, step: f64) -> String {
    let decimals = if step >= 1.0 {
        0
    } else {
        (-step.log10().floor()) as usize
    };
    let v = if v.abs() < step * 1e-6 { 0.0 } else { v };
    format!("{v:.decimals$}")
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
    }
}
