//! Figures of merit of a run (MODEL.md §4): ρ (2.75)/(4.48), its RMS form
//! (4.49), the attitude error Θ (2.64)–(2.70), altitude lost, saturation time
//! and time to settle back to hover. All values are simulation results.

use serde::{Deserialize, Serialize};

use crate::maneuver::ManeuverTimes;
use crate::settings::{Choice, Described, Setting};

/// The window ρ (2.75), its discrete form (4.48) and RMS form (4.49)
/// integrate over, per maneuver.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(rename_all = "snake_case")]
pub enum RhoWindow {
    /// From the start to the end of the maneuver, t0 and tf of (2.75): the
    /// seed's definition.
    #[default]
    Maneuver,
    /// From the start of the maneuver to the end of DR-1 (ω_d = 0 after
    /// the maneuver): a deviation from the seed, kept as an option.
    ManeuverDr1,
}

impl RhoWindow {
    /// The options of `metrics.rho_window`, as the catalogue serves them.
    pub const CHOICES: &'static [Choice] = &[
        Choice {
            value: "maneuver",
            label: "maneuver",
            doc: "from the start to the end of the maneuver, t0 and tf of (2.75) (the seed's definition)",
        },
        Choice {
            value: "maneuver_dr1",
            label: "maneuver + DR-1",
            doc: "from the start of the maneuver to the end of DR-1 (not the seed's definition)",
        },
    ];

    /// The value as written in the JSON.
    pub fn value(self) -> &'static str {
        match self {
            RhoWindow::Maneuver => "maneuver",
            RhoWindow::ManeuverDr1 => "maneuver_dr1",
        }
    }

    /// The label of the window, for tables and plot labels.
    pub fn label(self) -> &'static str {
        match self {
            RhoWindow::Maneuver => "maneuver",
            RhoWindow::ManeuverDr1 => "maneuver + DR-1",
        }
    }

    /// The end of the window of the maneuver with phase boundaries `m`, s.
    pub fn end_s(self, m: &ManeuverTimes) -> f64 {
        match self {
            RhoWindow::Maneuver => m.maneuver_end,
            RhoWindow::ManeuverDr1 => m.dr1_end,
        }
    }
}

/// How the figures of merit are defined (`metrics` of a run configuration).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct MetricsSettings {
    /// The window of ρ (2.75), (4.48) and (4.49), per maneuver; default the
    /// maneuver itself.
    #[serde(default)]
    pub rho_window: RhoWindow,
}

impl Described for MetricsSettings {
    const SETTINGS: &'static [Setting] =
        &[
            Setting::choice("rho_window", "ρ window", RhoWindow::CHOICES)
                .doc("the span of each maneuver that ρ, its discrete form and RMS ρ integrate over")
                .eq("(2.75), (4.48), (4.49)"),
        ];
}

/// Figures of one maneuver of a run. ρ and its forms integrate over the
/// window `[t0_s, tf_s]` ([`RhoWindow`]: the maneuver by default, or the
/// maneuver and DR-1); the peaks |e_ω| and Θ are taken over the aerobatic
/// phases (maneuver and DR-1) whatever the window.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct ManeuverMetrics {
    pub index: u32,
    /// Start of the maneuver phase, s: the start of the ρ window.
    pub t0_s: f64,
    /// End of the ρ window, s: the end of the maneuver, or of DR-1 with
    /// `rho_window: "maneuver_dr1"`.
    pub tf_s: f64,
    /// ρ = ∫|e_ω|₂ dt over the window (2.75), rad — integrated at the physics step.
    pub rho_rad: f64,
    /// Discrete form (4.48): Σ_k |e_ω(k)|₂ T_c over the control samples, using the
    /// gyro-independent true ω, rad.
    pub rho_discrete_rad: f64,
    /// RMS form (4.49): (∫|e_ω|₂² dt)^{1/2}, rad·s^{-1/2}.
    pub rho_rms: f64,
    /// max |e_ω|₂ over the maneuver and DR-1, rad/s.
    pub e_omega_max_rad_s: f64,
    /// max Θ over the maneuver and DR-1 (2.70), rad.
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

/// How the per-axis saturation time is defined.
pub const AXIS_SATURATION_DEFINITION: &str = "an axis (f, tau1, tau2, tau3) is saturated on a control tick \
when the wrench of the allocation clipped to [0, T_max] differs from the command on that axis by more than \
1e-9 of max(|command|, the axis's authority: 4 T_max, 2 d T_max, 2 d T_max, 2 k_m T_max) and the truth \
is limited by the rotors (plant.saturate, always with the rotor-level truth)";

/// The window of a stored run that names none: the one every run used
/// before `metrics.rho_window` existed.
fn legacy_rho_window() -> RhoWindow {
    RhoWindow::ManeuverDr1
}

/// Figures of a whole run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct Metrics {
    /// Always `"simulation"`.
    pub kind: String,
    /// The window ρ and its forms integrate over (`metrics.rho_window` of
    /// the configuration). A run written before the field existed was
    /// integrated over the maneuver and DR-1, and reads so.
    #[serde(default = "legacy_rho_window")]
    pub rho_window: RhoWindow,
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
    /// Time each axis [f, τ1, τ2, τ3] of the wrench acting on the body
    /// missed the command because of the rotor limits, s: the control
    /// ticks on which the clipped allocation's wrench differs from the
    /// command on that axis ([`AXIS_SATURATION_DEFINITION`]). All zero
    /// with `plant.saturate: false`. A run written before the field existed
    /// reads zeros.
    #[serde(default)]
    pub axis_saturated_s: [f64; 4],
    /// Simulated time, s.
    pub duration_s: f64,
}

impl Metrics {
    /// Aggregates per-maneuver figures into the run's summary.
    pub fn summarise(
        rho_window: RhoWindow,
        maneuvers: Vec<ManeuverMetrics>,
        crashed: bool,
        motor_saturated_s: [f64; 4],
        axis_saturated_s: [f64; 4],
        min_altitude_m: f64,
        duration_s: f64,
    ) -> Metrics {
        let n = maneuvers.len().max(1) as f64;
        let mean = |f: fn(&ManeuverMetrics) -> f64| maneuvers.iter().map(f).sum::<f64>() / n;
        let max = |f: fn(&ManeuverMetrics) -> f64| maneuvers.iter().map(f).fold(0.0, f64::max);
        Metrics {
            kind: "simulation".into(),
            rho_window,
            rho_rad: mean(|m| m.rho_rad),
            rho_rms: mean(|m| m.rho_rms),
            rho_discrete_rad: mean(|m| m.rho_discrete_rad),
            theta_max_rad: max(|m| m.theta_max_rad),
            e_omega_max_rad_s: max(|m| m.e_omega_max_rad_s),
            altitude_lost_m: max(|m| m.altitude_lost_m),
            min_altitude_m,
            crashed,
            motor_saturated_s,
            axis_saturated_s,
            duration_s,
            maneuvers,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_axis_saturation_definition_states_the_tolerance_in_use() {
        let tol = format!("{:e}", crate::vehicle::AXIS_SATURATION_RTOL);
        assert!(AXIS_SATURATION_DEFINITION.contains(&tol), "{tol}");
    }
}
