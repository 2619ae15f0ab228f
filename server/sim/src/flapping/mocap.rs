//! Sensing as in the seed's flapping-wing experiments (Chapter 6.3.1): a
//! motion-capture system measures position and attitude at 500 Hz with a
//! latency and noise; the controller, at 2 kHz, holds the latest sample and
//! estimates ω with the low-pass derivative filter (6.14),
//! [0, ω̂] = 2 q⁻¹ ⊗ (μ s/(s+μ))[q], and the velocity with the same filter
//! on the position.

use rand::SeedableRng;
use rand_pcg::Pcg64Mcg;
use serde::{Deserialize, Serialize};

use crate::math::{Quat, Vec3};
use crate::sensing::Gauss;
use crate::settings::{Described, Setting};

/// Motion-capture and estimation settings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct MocapConfig {
    /// Sample rate of the motion capture, Hz.
    #[serde(default = "d_rate")]
    pub rate_hz: f64,
    /// From the pose to the controller's sample, s.
    #[serde(default = "d_latency")]
    pub latency_s: f64,
    /// Position noise per sample and axis, m.
    #[serde(default = "d_pos_noise")]
    pub position_noise_m: f64,
    /// Attitude noise per sample and axis (small rotation), rad.
    #[serde(default = "d_att_noise")]
    pub attitude_noise_rad: f64,
    /// μ of the angular-velocity filter (6.14), rad/s.
    #[serde(default = "d_mu")]
    pub mu_rad_s: f64,
    /// μ of the velocity filter (the same form on the position), rad/s.
    #[serde(default = "d_mu_v")]
    pub mu_velocity_rad_s: f64,
    /// Perfect sensing: the true pose and rates, no latency (analysis runs).
    #[serde(default)]
    pub ideal: bool,
}

fn d_rate() -> f64 {
    500.0
}
fn d_latency() -> f64 {
    0.004
}
fn d_pos_noise() -> f64 {
    1.0e-4
}
fn d_att_noise() -> f64 {
    3.0e-3
}
fn d_mu() -> f64 {
    150.0
}
fn d_mu_v() -> f64 {
    60.0
}

impl Default for MocapConfig {
    fn default() -> Self {
        MocapConfig {
            rate_hz: d_rate(),
            latency_s: d_latency(),
            position_noise_m: d_pos_noise(),
            attitude_noise_rad: d_att_noise(),
            mu_rad_s: d_mu(),
            mu_velocity_rad_s: d_mu_v(),
            ideal: false,
        }
    }
}

impl Described for MocapConfig {
    const SETTINGS: &'static [Setting] = &[
        Setting::real("rate_hz", "motion-capture rate", "Hz", 1.0, 10000.0)
            .log()
            .doc("the seed's Vicon system: 500 Hz; must divide the physics rate")
            .eq("Chapter 6.3.1"),
        Setting::real("latency_s", "motion-capture latency", "s", 0.0, 0.1)
            .doc("assumed 4 ms (Vicon-class latency; the seed gives none); rounded to whole physics steps"),
        Setting::real("position_noise_m", "position noise", "m", 0.0, 0.1)
            .doc("assumed 0.1 mm per sample and axis"),
        Setting::real("attitude_noise_rad", "attitude noise", "rad", 0.0, 0.5)
            .doc("assumed 3 mrad (0.17°) per sample and axis: marker spacing of a few mm on a 3 cm robot"),
        Setting::real("mu_rad_s", "ω filter μ", "rad/s", 0.0, 1e5)
            .exclusive_min()
            .log()
            .doc("low-pass derivative μ s/(s+μ) on the quaternion; tuned on the simulator (150 rad/s)")
            .eq("(6.14)"),
        Setting::real("mu_velocity_rad_s", "velocity filter μ", "rad/s", 0.0, 1e5)
            .exclusive_min()
            .log()
            .doc("the same filter on the position; tuned on the simulator (60 rad/s)")
            .eq("Chapter 6.3.1"),
        Setting::flag("ideal", "ideal sensing")
            .doc("the controller sees the true pose, velocity and ω (no latency, noise or filter)"),
    ];
}

/// The low-pass derivative μ s/(s+μ) = s · μ/(s+μ) of (6.14) on N
/// channels at period T: the backward difference d_k = (x_k − x_{k−1})/T,
/// then the exact (zero-order-hold) low-pass y_k = y_{k−1} + α (d_k − y_{k−1})
/// with α = 1 − e^{−μT}. A ramp's slope comes out exactly; below Nyquist
/// the response is H(e^{jωT}) = ((1 − e^{−jωT})/T) · α/(1 − (1 − α) e^{−jωT}).
#[derive(Debug, Clone)]
pub struct DerivativeFilter<const N: usize> {
    inv_period: f64,
    alpha: f64,
    last: [f64; N],
    y: [f64; N],
    started: bool,
}

impl<const N: usize> DerivativeFilter<N> {
    pub fn new(mu_rad_s: f64, period_s: f64) -> Self {
        DerivativeFilter {
            inv_period: 1.0 / period_s,
            alpha: 1.0 - (-mu_rad_s * period_s).exp(),
            last: [0.0; N],
            y: [0.0; N],
            started: false,
        }
    }

    /// Filters one sample; the first sample only initialises (output zero).
    pub fn update(&mut self, x: [f64; N]) -> [f64; N] {
        if !self.started {
            self.last = x;
            self.started = true;
        }
        for i in 0..N {
            let d = (x[i] - self.last[i]) * self.inv_period;
            self.y[i] += self.alpha * (d - self.y[i]);
        }
        self.last = x;
        self.y
    }

    /// The discrete response H(e^{jωT}) at `omega_rad_s`: (gain, phase rad).
    pub fn response(&self, omega_rad_s: f64) -> (f64, f64) {
        let wt = omega_rad_s / self.inv_period;
        // (1 − e^{−jωT}) / T
        let (c, s) = (wt.cos(), wt.sin());
        let num = ((1.0 - c) * self.inv_period, s * self.inv_period);
        // α / (1 − (1 − α) e^{−jωT})
        let b = 1.0 - self.alpha;
        let den = (1.0 - b * c, b * s);
        let den2 = den.0 * den.0 + den.1 * den.1;
        let lp = (self.alpha * den.0 / den2, -self.alpha * den.1 / den2);
        let re = num.0 * lp.0 - num.1 * lp.1;
        let im = num.0 * lp.1 + num.1 * lp.0;
        ((re * re + im * im).sqrt(), im.atan2(re))
    }
}

/// A pose as the controller sees it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PoseEstimate {
    pub pos_m: Vec3,
    pub vel_m_s: Vec3,
    pub q: Quat,
    /// ω̂ in B, rad/s (6.14).
    pub omega_rad_s: Vec3,
}

/// One motion-capture sample.
#[derive(Debug, Clone, Copy)]
struct Sample {
    available_s: f64,
    pos: Vec3,
    q: Quat,
}

/// The motion capture with its latency line and the controller-side
/// filters.
#[derive(Debug, Clone)]
pub struct Mocap {
    cfg: MocapConfig,
    rng: Pcg64Mcg,
    gauss: Gauss,
    pending: std::collections::VecDeque<Sample>,
    held: Option<Sample>,
    omega_filter: DerivativeFilter<4>,
    vel_filter: DerivativeFilter<3>,
    last_q: Quat,
}

impl Mocap {
    /// Motion capture under `cfg`, filters at the control period, noise from `seed`.
    pub fn new(cfg: &MocapConfig, control_period_s: f64, seed: u64) -> Mocap {
        Mocap {
            cfg: cfg.clone(),
            rng: Pcg64Mcg::seed_from_u64(seed),
            gauss: Gauss::default(),
            pending: std::collections::VecDeque::new(),
            held: None,
            omega_filter: DerivativeFilter::new(cfg.mu_rad_s, control_period_s),
            vel_filter: DerivativeFilter::new(cfg.mu_velocity_rad_s, control_period_s),
            last_q: Quat::IDENTITY,
        }
    }

    /// Takes a sample of the true pose at `t_s` (call at the mocap rate).
    pub fn capture(&mut self, t_s: f64, pos: Vec3, q: Quat) {
        let g = self.gauss;
        let sp = self.cfg.position_noise_m;
        let sa = self.cfg.attitude_noise_rad;
        let pos = [
            pos[0] + sp * g.draw(&mut self.rng),
            pos[1] + sp * g.draw(&mut self.rng),
            pos[2] + sp * g.draw(&mut self.rng),
        ];
        let e = [
            sa * g.draw(&mut self.rng),
            sa * g.draw(&mut self.rng),
            sa * g.draw(&mut self.rng),
        ];
        let q = q.integrate_body_rate(e, 1.0);
        self.pending.push_back(Sample {
            available_s: t_s + self.cfg.latency_s,
            pos,
            q,
        });
    }

    /// The estimate at control time `t_s`: the latest sample available by
    /// then, its velocity and ω̂ through the filters (one call per control
    /// tick). `truth` is (position, velocity, attitude, ω) for ideal sensing.
    pub fn estimate(&mut self, t_s: f64, truth: (Vec3, Vec3, Quat, Vec3)) -> PoseEstimate {
        if self.cfg.ideal {
            return PoseEstimate {
                pos_m: truth.0,
                vel_m_s: truth.1,
                q: truth.2,
                omega_rad_s: truth.3,
            };
        }
        while let Some(s) = self.pending.front() {
            if s.available_s <= t_s + 1e-12 {
                self.held = self.pending.pop_front();
            } else {
                break;
            }
        }
        let Some(s) = self.held else {
            // Nothing measured yet: the controller knows the start pose.
            return PoseEstimate {
                pos_m: truth.0,
                vel_m_s: [0.0; 3],
                q: truth.2,
                omega_rad_s: [0.0; 3],
            };
        };
        // q and −q are the same attitude: keep the sign continuous for the filter.
        let mut q = s.q;
        let dot: f64 = (0..4).map(|i| q.0[i] * self.last_q.0[i]).sum();
        if dot < 0.0 {
            q = Quat(q.0.map(|x| -x));
        }
        self.last_q = q;
        let q_dot = Quat(self.omega_filter.update(q.0));
        // (6.14): [0, ω̂] = 2 q⁻¹ ⊗ q̇
        let p = q.conj().hamilton(q_dot);
        let vel = self.vel_filter.update(s.pos);
        PoseEstimate {
            pos_m: s.pos,
            vel_m_s: vel,
            q,
            omega_rad_s: [2.0 * p.0[1], 2.0 * p.0[2], 2.0 * p.0[3]],
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::norm;

    #[test]
    fn filter_matches_its_transfer_function() {
        // Measured steady-state response to a sine: equal to the discrete
        // closed form H(e^{jωT}), and within O(ωT) of the continuous
        // μ s/(s+μ) of (6.14): |H| = μω/√(ω² + μ²), ∠H = π/2 − atan(ω/μ).
        let (mu, period) = (150.0, 5e-4);
        for w in [20.0, 150.0, 600.0] {
            let mut f = DerivativeFilter::<1>::new(mu, period);
            // Whole cycles: settle for 20 cycles, measure over 20.
            let cycle = (2.0 * std::f64::consts::PI / (w * period)).round() as usize;
            let w = 2.0 * std::f64::consts::PI / (cycle as f64 * period);
            let n = 20 * cycle;
            let (mut c, mut s) = (0.0, 0.0);
            for k in 0..2 * n {
                let t = k as f64 * period;
                let y = f.update([(w * t).sin()])[0];
                if k >= n {
                    c += y * (w * t).cos();
                    s += y * (w * t).sin();
                }
            }
            let (c, s) = (2.0 * c / n as f64, 2.0 * s / n as f64);
            let gain = (c * c + s * s).sqrt();
            let phase = c.atan2(s);
            let (dg, dp) = f.response(w);
            assert!((gain / dg - 1.0).abs() < 1e-6, "ω {w}: {gain} vs {dg}");
            assert!((phase - dp).abs() < 1e-6, "ω {w}: {phase} vs {dp}");
            let cg = mu * w / (w * w + mu * mu).sqrt();
            let cp = std::f64::consts::FRAC_PI_2 - (w / mu).atan();
            let wt = w * period;
            assert!((gain / cg - 1.0).abs() < wt, "ω {w}: {gain} vs {cg}");
            assert!((phase - cp).abs() < wt, "ω {w}: {phase} vs {cp}");
        }
    }

    #[test]
    fn omega_from_a_steady_rotation() {
        // A constant rate about an axis: after the filter settles ω̂ = ω.
        let cfg = MocapConfig {
            position_noise_m: 0.0,
            attitude_noise_rad: 0.0,
            latency_s: 0.0,
            ..Default::default()
        };
        let mut m = Mocap::new(&cfg, 5e-4, 1);
        let w = [0.0, 2.0, 1.0];
        let mut q = Quat::IDENTITY;
        let mut mean = [0.0; 3];
        for k in 0..4000 {
            let t = k as f64 * 5e-4;
            if k % 4 == 0 {
                m.capture(t, [0.0; 3], q);
            }
            let e = m.estimate(t, ([0.0; 3], [0.0; 3], q, w)).omega_rad_s;
            if k >= 3996 {
                for i in 0..3 {
                    mean[i] += e[i] / 4.0;
                }
            }
            q = q.integrate_body_rate(w, 5e-4);
        }
        // Held 2 ms samples make the output ripple within each sample
        // period; its mean over one period is ω.
        for i in 0..3 {
            assert!((mean[i] - w[i]).abs() < 0.01 * norm(w), "{mean:?}");
        }
    }

    #[test]
    fn latency_delays_the_sample() {
        let cfg = MocapConfig {
            position_noise_m: 0.0,
            attitude_noise_rad: 0.0,
            latency_s: 0.004,
            ..Default::default()
        };
        let mut m = Mocap::new(&cfg, 5e-4, 1);
        let truth = ([0.0; 3], [0.0; 3], Quat::IDENTITY, [0.0; 3]);
        m.capture(0.0, [1.0, 0.0, 0.0], Quat::IDENTITY);
        assert_eq!(m.estimate(0.0035, truth).pos_m[0], 0.0);
        assert_eq!(m.estimate(0.004, truth).pos_m[0], 1.0);
    }
}
