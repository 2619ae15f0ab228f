//! Colours. Everything the shaders receive is *linear* RGB; sRGB values
//! (palette entries, colour maps, which are defined in sRGB) go through
//! [`srgb_to_linear`] once, and the sRGB render target encodes on write.

/// Linear RGBA.
pub(crate) type Rgba = [f32; 4];

/// IEC 61966-2-1 sRGB decoding of one channel in [0, 1].
pub(crate) fn srgb_to_linear(c: f64) -> f64 {
    let c = c.clamp(0.0, 1.0);
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

/// Linear RGBA from 8-bit sRGB and a linear alpha.
pub(crate) fn srgb8(r: u8, g: u8, b: u8, a: f32) -> Rgba {
    let f = |c: u8| srgb_to_linear(f64::from(c) / 255.0) as f32;
    [f(r), f(g), f(b), a]
}

fn poly6(c: &[[f64; 3]; 7], t: f64) -> Rgba {
    let t = if t.is_finite() {
        t.clamp(0.0, 1.0)
    } else {
        0.0
    };
    let mut out = [0.0f32; 4];
    for (k, o) in out.iter_mut().take(3).enumerate() {
        let mut acc = c[6][k];
        for j in (0..6).rev() {
            acc = c[j][k] + t * acc;
        }
        *o = srgb_to_linear(acc) as f32;
    }
    out[3] = 1.0;
    out
}

/// Viridis (matplotlib), sRGB polynomial fit by Matt Zucker (CC0), returned linear.
pub(crate) fn viridis(t: f64) -> Rgba {
    const C: [[f64; 3]; 7] = [
        [
            0.277_727_327_223_417_7,
            0.005_407_344_544_966_578,
            0.334_099_805_335_306_1,
        ],
        [
            0.105_093_043_108_577_4,
            1.404_613_529_898_575,
            1.384_590_162_594_685,
        ],
        [
            -0.330_861_828_725_556_3,
            0.214_847_559_468_213,
            0.095_095_163_028_236_59,
        ],
        [
            -4.634_230_498_983_486,
            -5.799_100_973_351_585,
            -19.332_440_956_279_87,
        ],
        [
            6.228_269_936_347_081,
            14.179_933_366_805_09,
            56.690_552_600_681_05,
        ],
        [
            4.776_384_997_670_288,
            -13.745_145_377_746_01,
            -65.353_032_633_372_34,
        ],
        [
            -5.435_455_855_934_631,
            4.645_852_612_178_535,
            26.312_435_249_583_2,
        ],
    ];
    poly6(&C, t)
}

/// Plasma (matplotlib), sRGB polynomial fit by Matt Zucker (CC0), returned linear.
pub(crate) fn plasma(t: f64) -> Rgba {
    const C: [[f64; 3]; 7] = [
        [
            0.058_732_343_923_997_02,
            0.023_336_708_925_656_64,
            0.543_340_182_674_875_4,
        ],
        [
            2.176_514_634_195_958,
            0.238_383_417_126_018_2,
            0.753_960_459_978_403_6,
        ],
        [
            -2.689_460_476_458_034,
            -7.455_851_135_738_909,
            3.110_799_939_717_086,
        ],
        [
            6.130_348_345_893_603,
            42.346_188_147_722_7,
            -28.518_854_653_321_58,
        ],
        [
            -11.107_436_190_622_71,
            -82.666_311_094_280_45,
            60.139_847_674_182_63,
        ],
        [
            10.023_065_576_470_65,
            71.413_617_700_953_5,
            -54.072_186_555_600_67,
        ],
        [
            -3.658_713_842_777_788,
            -22.931_534_654_611_49,
            18.191_907_785_398_28,
        ],
    ];
    poly6(&C, t)
}

/// Colour and label of a phase code (`Telemetry::phase`): 0 hover, 1 climb,
/// 2 maneuver, 3 DR-1, 4 DR-2, 5 settle; anything else grey "other".
pub(crate) fn phase_style(code: u8) -> (Rgba, &'static str) {
    match code {
        0 => (srgb8(127, 127, 127, 1.0), "hover"),
        1 => (srgb8(31, 119, 180, 1.0), "climb"),
        2 => (srgb8(214, 39, 40, 1.0), "maneuver"),
        3 => (srgb8(255, 127, 14, 1.0), "DR-1"),
        4 => (srgb8(44, 160, 44, 1.0), "DR-2"),
        5 => (srgb8(148, 103, 189, 1.0), "settle"),
        _ => (srgb8(90, 90, 90, 1.0), "other"),
    }
}

/// Colour of a named mesh part (`usemtl` in the OBJ files).
pub(crate) fn part_color(name: &str) -> Rgba {
    match name {
        "body" => srgb8(60, 64, 72, 1.0),
        "arm" => srgb8(40, 42, 48, 1.0),
        "motor" => srgb8(150, 150, 160, 1.0),
        "rotor_front" => srgb8(230, 85, 40, 1.0),
        "rotor_rear" => srgb8(120, 170, 220, 1.0),
        "nose" => srgb8(250, 200, 30, 1.0),
        _ => srgb8(200, 200, 200, 1.0),
    }
}

/// Background, linear.
pub(crate) fn background() -> Rgba {
    srgb8(246, 247, 250, 1.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn srgb_decoding_matches_reference_points() {
        assert_eq!(srgb_to_linear(0.0), 0.0);
        assert!((srgb_to_linear(1.0) - 1.0).abs() < 1e-12);
        // sRGB 0.5 is about 21.4 % linear.
        assert!((srgb_to_linear(0.5) - 0.214_041).abs() < 1e-5);
    }

    #[test]
    fn colour_maps_hit_their_end_colours() {
        // viridis(0) ≈ #440154, viridis(1) ≈ #fde725 (sRGB).
        let lin = |c: u8| srgb_to_linear(f64::from(c) / 255.0) as f32;
        let v0 = viridis(0.0);
        let v1 = viridis(1.0);
        assert!((v0[0] - lin(0x44)).abs() < 0.01 && (v0[2] - lin(0x54)).abs() < 0.02);
        assert!((v1[0] - lin(0xfd)).abs() < 0.03 && (v1[1] - lin(0xe7)).abs() < 0.03);
        assert_eq!(viridis(f64::NAN), viridis(0.0));
        let p1 = plasma(1.0);
        assert!(p1[1] > 0.7 && p1[2] < 0.1, "{p1:?}");
    }
}
