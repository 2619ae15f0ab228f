//! Sensors (Chapter 2.3.1, 4.3.1): a 3-axis gyro clipped at its range with
//! white noise and a bias random walk, an accelerometer (specific force in
//! B), a barometer, sampled and held at the control rate with an optional
//! latency. All randomness comes from one seeded generator. The "ideal"
//! mode returns the truth exactly (no noise, clipping or latency) for
//! analysis runs.

use rand_pcg::Pcg64Mcg;
use serde::{Deserialize, Serialize};

use super::noise::Gauss;
use crate::error::FieldResult;
use crate::math::Vec3;
use crate::settings::{Choice, Described, Setting, validate};

/// Ideal or realistic sensors.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(rename_all = "snake_case")]
pub enum SensorMode {
    Ideal,
    Real,
}

/// Sensor settings. Noise figures are standard deviations per sample at the
/// control rate.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct SensorConfig {
    #[serde(default = "default_mode")]
    pub mode: SensorMode,
    /// Gyro white noise per sample, rad/s (includes frame vibration).
    #[serde(default = "default_gyro_noise")]
    pub gyro_noise_rad_s: f64,
    /// Gyro bias random walk, rad/s/√s.
    #[serde(default = "default_gyro_bias_walk")]
    pub gyro_bias_walk_rad_s_sqrt_s: f64,
    /// Standard deviation of the initial gyro bias, rad/s.
    #[serde(default = "default_gyro_bias_init")]
    pub gyro_bias_init_rad_s: f64,
    /// Accelerometer white noise per sample, m/s².
    #[serde(default = "default_accel_noise")]
    pub accel_noise_m_s2: f64,
    /// Barometer white noise per sample, m.
    #[serde(default = "default_baro_noise")]
    pub baro_noise_m: f64,
    /// Delay from the physical quantity to the controller's sample, s
    /// (rounded to whole physics steps).
    #[serde(default)]
    pub latency_s: f64,
    /// A horizontal position fix (n1, n2) each control period. It stands in
    /// for the pilot of the seed's experiments, who held position in the
    /// n1–n2 plane by hand (Chapter 2.3.1): without it, horizontal drift is
    /// unobservable from the IMU and barometer.
    #[serde(default = "default_position_fix")]
    pub position_fix: bool,
    /// White noise of the position fix per sample, m.
    #[serde(default = "default_position_noise")]
    pub position_noise_m: f64,
}

fn default_position_fix() -> bool {
    true
}
fn default_position_noise() -> f64 {
    0.02
}

fn default_mode() -> SensorMode {
    SensorMode::Real
}
fn default_gyro_noise() -> f64 {
    0.02
}
fn default_gyro_bias_walk() -> f64 {
    2e-4
}
fn default_gyro_bias_init() -> f64 {
    0.005
}
fn default_accel_noise() -> f64 {
    0.08
}
fn default_baro_noise() -> f64 {
    0.05
}

impl Described for SensorConfig {
    const SETTINGS: &'static [Setting] = &[
        Setting::choice(
            "mode",
            "sensors",
            &[
                Choice {
                    value: "real",
                    label: "real",
                    doc: "noise, gyro clipping at its range, bias walk, latency",
                },
                Choice {
                    value: "ideal",
                    label: "ideal",
                    doc: "the truth exactly (analysis runs)",
                },
            ],
        ),
        Setting::real("gyro_noise_rad_s", "gyro noise", "rad/s", 0.0, 10.0)
            .doc("gyro white noise per sample (includes frame vibration)"),
        Setting::real(
            "gyro_bias_walk_rad_s_sqrt_s",
            "gyro bias walk",
            "rad/s/sqrt(s)",
            0.0,
            1.0,
        )
        .doc("gyro bias random walk"),
        Setting::real("gyro_bias_init_rad_s", "initial gyro bias σ", "rad/s", 0.0, 1.0)
            .doc("standard deviation of the initial gyro bias"),
        Setting::real("accel_noise_m_s2", "accelerometer noise", "m/s^2", 0.0, 50.0)
            .doc("accelerometer white noise per sample"),
        Setting::real("baro_noise_m", "barometer noise", "m", 0.0, 10.0)
            .doc("barometer white noise per sample"),
        Setting::real("latency_s", "latency", "s", 0.0, 0.05)
            .doc("delay from the physical quantity to the controller's sample (whole physics steps)"),
        Setting::flag("position_fix", "horizontal position fix").doc(
            "a horizontal position fix each control period, standing in for the pilot of the seed's experiments (Chapter 2.3.1)",
        ),
        Setting::real("position_noise_m", "position-fix noise", "m", 0.0, 10.0)
            .doc("white noise of the position fix per sample"),
    ];
}

impl Default for SensorConfig {
    fn default() -> Self {
        SensorConfig {
            mode: default_mode(),
            gyro_noise_rad_s: default_gyro_noise(),
            gyro_bias_walk_rad_s_sqrt_s: default_gyro_bias_walk(),
            gyro_bias_init_rad_s: default_gyro_bias_init(),
            accel_noise_m_s2: default_accel_noise(),
            baro_noise_m: default_baro_noise(),
            latency_s: 0.0,
            position_fix: default_position_fix(),
            position_noise_m: default_position_noise(),
        }
    }
}

impl SensorConfig {
    /// Ideal sensors.
    pub fn ideal() -> Self {
        SensorConfig {
            mode: SensorMode::Ideal,
            ..Default::default()
        }
    }

    pub fn validate(&self) -> FieldResult<()> {
        validate(self)
    }
}

/// The physical quantities the sensors respond to, at one physics step.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SensedTruth {
    pub omega_body_rad_s: Vec3,
    /// Specific force (acceleration minus gravity) in B, m/s².
    pub specific_force_body_m_s2: Vec3,
    pub altitude_m: f64,
    /// Horizontal position in N, m.
    pub horizontal_m: [f64; 2],
}

/// One sample as the controller sees it.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SensorReading {
    /// Gyro, rad/s, clipped at the range.
    pub gyro_rad_s: Vec3,
    /// Accelerometer, m/s² (specific force in B).
    pub accel_m_s2: Vec3,
    /// Barometric altitude, m.
    pub baro_altitude_m: f64,
    /// True when any gyro axis was clipped.
    pub gyro_clipped: bool,
    /// Horizontal position fix in N, m (when configured).
    pub position_m: Option<[f64; 2]>,
}

/// Sensor suite with a latency buffer at physics resolution.
#[derive(Debug, Clone)]
pub struct Sensors {
    cfg: SensorConfig,
    gyro_range: f64,
    bias: Vec3,
    rng: Pcg64Mcg,
    gauss: Gauss,
    ring: Vec<SensedTruth>,
    head: usize,
    filled: usize,
    delay_steps: usize,
}

impl Sensors {
    /// `physics_dt_s` sets the latency resolution; the buffer is allocated once.
    pub fn new(
        cfg: &SensorConfig,
        gyro_range_rad_s: f64,
        physics_dt_s: f64,
        mut rng: Pcg64Mcg,
    ) -> Sensors {
        let ideal = cfg.mode == SensorMode::Ideal;
        let gauss = Gauss::default();
        let delay_steps = if ideal {
            0
        } else {
            (cfg.latency_s / physics_dt_s).round() as usize
        };
        let bias = if ideal {
            [0.0; 3]
        } else {
            let s = cfg.gyro_bias_init_rad_s;
            [
                s * gauss.draw(&mut rng),
                s * gauss.draw(&mut rng),
                s * gauss.draw(&mut rng),
            ]
        };
        Sensors {
            cfg: cfg.clone(),
            gyro_range: gyro_range_rad_s,
            bias,
            rng,
            gauss,
            ring: vec![SensedTruth::default(); delay_steps + 1],
            head: 0,
            filled: 0,
            delay_steps,
        }
    }

    /// Records the truth at one physics step (call every step when
    /// [`Sensors::records_every_step`], otherwise at least at every sample).
    #[inline]
    pub fn record(&mut self, truth: SensedTruth) {
        // Wrap by comparison: a `%` is a 64-bit division.
        self.head += 1;
        if self.head == self.ring.len() {
            self.head = 0;
        }
        self.ring[self.head] = truth;
        self.filled = (self.filled + 1).min(self.ring.len());
    }

    /// Samples all sensors (call at the control rate); `dt` is the control period.
    pub fn sample(&mut self, dt: f64) -> SensorReading {
        let lag = self.delay_steps.min(self.filled.saturating_sub(1));
        // head − lag wrapped into the ring by comparison (lag < ring.len()).
        let idx = if self.head >= lag {
            self.head - lag
        } else {
            self.head + self.ring.len() - lag
        };
        let t = self.ring[idx];
        if self.cfg.mode == SensorMode::Ideal {
            return SensorReading {
                gyro_rad_s: t.omega_body_rad_s,
                accel_m_s2: t.specific_force_body_m_s2,
                baro_altitude_m: t.altitude_m,
                gyro_clipped: false,
                position_m: Some(t.horizontal_m),
            };
        }
        let g = self.gauss;
        let walk = self.cfg.gyro_bias_walk_rad_s_sqrt_s * dt.sqrt();
        let mut gyro = [0.0; 3];
        let mut clipped = false;
        for i in 0..3 {
            self.bias[i] += walk * g.draw(&mut self.rng);
            let raw = t.omega_body_rad_s[i]
                + self.bias[i]
                + self.cfg.gyro_noise_rad_s * g.draw(&mut self.rng);
            gyro[i] = raw.clamp(-self.gyro_range, self.gyro_range);
            clipped |= gyro[i] != raw;
        }
        let mut accel = t.specific_force_body_m_s2;
        for a in &mut accel {
            *a += self.cfg.accel_noise_m_s2 * g.draw(&mut self.rng);
        }
        let baro = t.altitude_m + self.cfg.baro_noise_m * g.draw(&mut self.rng);
        let position_m = self.cfg.position_fix.then(|| {
            let n = self.cfg.position_noise_m;
            [
                t.horizontal_m[0] + n * g.draw(&mut self.rng),
                t.horizontal_m[1] + n * g.draw(&mut self.rng),
            ]
        });
        SensorReading {
            gyro_rad_s: gyro,
            accel_m_s2: accel,
            baro_altitude_m: baro,
            gyro_clipped: clipped,
            position_m,
        }
    }

    /// True when samples are delayed, so the truth must be recorded at every
    /// physics step (otherwise only the latest record is ever read).
    pub fn records_every_step(&self) -> bool {
        self.delay_steps > 0
    }

    pub fn is_ideal(&self) -> bool {
        self.cfg.mode == SensorMode::Ideal
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    #[test]
    fn gyro_clips_at_range_and_latency_delays() {
        let cfg = SensorConfig {
            gyro_noise_rad_s: 0.0,
            gyro_bias_init_rad_s: 0.0,
            gyro_bias_walk_rad_s_sqrt_s: 0.0,
            latency_s: 0.002,
            ..Default::default()
        };
        let range = 2000f64.to_radians();
        let mut s = Sensors::new(&cfg, range, 0.0005, Pcg64Mcg::seed_from_u64(1));
        for k in 0..10 {
            s.record(SensedTruth {
                omega_body_rad_s: [k as f64 * 10.0, 0.0, 0.0],
                ..Default::default()
            });
        }
        // Four physics steps of latency: the sample is the value recorded at k = 5.
        let r = s.sample(0.002);
        assert_eq!(r.gyro_rad_s[0], range.min(50.0));
        s.record(SensedTruth {
            omega_body_rad_s: [100.0, 0.0, 0.0],
            ..Default::default()
        });
        for _ in 0..4 {
            s.record(SensedTruth {
                omega_body_rad_s: [100.0, 0.0, 0.0],
                ..Default::default()
            });
        }
        let r = s.sample(0.002);
        assert_eq!(r.gyro_rad_s[0], range);
        assert!(r.gyro_clipped);
    }

    #[test]
    fn same_seed_same_noise() {
        let cfg = SensorConfig::default();
        let mut a = Sensors::new(&cfg, 35.0, 0.0005, Pcg64Mcg::seed_from_u64(7));
        let mut b = Sensors::new(&cfg, 35.0, 0.0005, Pcg64Mcg::seed_from_u64(7));
        for _ in 0..100 {
            a.record(SensedTruth::default());
            b.record(SensedTruth::default());
            assert_eq!(a.sample(0.002), b.sample(0.002));
        }
    }
}
