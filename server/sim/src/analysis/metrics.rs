//! Figures of merit of a run (MODEL.md §4): ρ (2.75)/(4.48), its RMS form
//! (4.49), the attitude error Θ (2.64)–(2.70), altitude lost, saturation time
//! and time to settle back to hover. All values are simulation results.

use serde::{Deserialize, Serialize};

/// Figures of one maneuver of a run. The evaluation window `[t0_s, tf_s]`
/// is the maneuver phase plus DR-1: the span where the aerobatic controller
/// tracks ω_d (ω_d = 0 in DR-1).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct ManeuverMetrics {
    pub index: u32,
    /// Start of the maneuver phase, s.
    pub t0_s: f64,
    /// End of DR-1, s.
    pub tf_s: f64,
    /// ρ = ∫|e_ω|₂ dt over the window (2.75), rad — integrated at the physics step.
    pub rho_rad: f64,
    /// Discrete form (4.48): Σ_k |e_ω(k)|₂ T_c over the control samples, using the
    /// gyro-independent true ω, rad.
    pub rho_discrete_rad: f64,
    /// RMS form (4.49): (∫|e_ω|₂² dt)^{1/2}, rad·s^{-1/2}.
    pub rho_rms: f64,
    /// max |e_ω|₂ over the window, rad/s.
    pub e_omega_max_rad_s: f64,
    /// max Θ over the window (2.70), rad.
    pub theta_max_rad: f64,
    /// Altitude at the start of the maneuver minus the lowest altitude before
    /// the vehicle climbs again in DR-2, m.
    pub altitude_lost_m: f64,
    /// Lowest altitude from the maneuver start to the end of DR-2, m.
    pub min_altitude_m: f64,
    /// Time from the start of DR-2 until the vehicle is back in hover
    /// (see [`SETTLE_DEFINITION`]), s; `None` if it never settled.
    pub settle_time_s: Option<f64>,
}

/// How "settled back to hover" is defined.
pub const SETTLE_DEFINITION: &str = "settled: |altitude - hover target| < 0.1 m, |vertical speed| < 0.1 m/s, \
tilt < 5 deg and |omega| < 0.5 rad/s, all held for 0.25 s; the settle time is measured from the start of DR-2 \
to the start of that 0.25 s window";

/// Figures of a whole run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct Metrics {
    /// Always `"simulation"`.
    pub kind: String,
    pub maneuvers: Vec<ManeuverMetrics>,
    /// Mean over the maneuvers flown of ρ (2.75), rad.
    pub rho_rad: f64,
    /// Mean over the maneuvers flown of the RMS form (4.49).
    pub rho_rms: f64,
    /// Mean of the discrete form (4.48), rad.
    pub rho_discrete_rad: f64,
    /// Largest Θ of any maneuver, rad.
    pub theta_max_rad: f64,
    /// Largest |e_ω| of any maneuver, rad/s.
    pub e_omega_max_rad_s: f64,
    /// Largest altitude lost in any maneuver, m.
    pub altitude_lost_m: f64,
    /// Lowest altitude of the whole run, m.
    pub min_altitude_m: f64,
    pub crashed: bool,
    /// Time each rotor's command was clipped by the allocator, s.
    pub motor_saturated_s: [f64; 4],
    /// Simulated time, s.
    pub duration_s: f64,
}

impl Metrics {
    /// Aggregates per-maneuver figures into the run's summary.
    pub fn summarise(
        maneuvers: Vec<ManeuverMetrics>,
        crashed: bool,
        motor_saturated_s: [f64; 4],
        min_altitude_m: f64,
        duration_s: f64,
    ) -> Metrics {
        let n = maneuvers.len().max(1) as f64;
        let mean = |f: fn(&ManeuverMetrics) -> f64| maneuvers.iter().map(f).sum::<f64>() / n;
        let max = |f: fn(&ManeuverMetrics) -> f64| maneuvers.iter().map(f).fold(0.0, f64::max);
        Metrics {
            kind: "simulation".into(),
            rho_rad: mean(|m| m.rho_rad),
            rho_rms: mean(|m| m.rho_rms),
            rho_discrete_rad: mean(|m| m.rho_discrete_rad),
            theta_max_rad: max(|m| m.theta_max_rad),
            e_omega_max_rad_s: max(|m| m.e_omega_max_rad_s),
            altitude_lost_m: max(|m| m.altitude_lost_m),
            min_altitude_m,
            crashed,
            motor_saturated_s,
            duration_s,
            maneuvers,
        }
    }
}
