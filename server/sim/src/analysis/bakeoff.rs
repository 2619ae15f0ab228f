//! The controller bake-off: every controller flies the same maneuver on the
//! same plant with the same seeds, and the figures of merit are summarised
//! (mean, standard deviation, min, max). All results are simulations.

use serde::Serialize;

use super::RhoWindow;
use crate::config::RunConfig;
use crate::control::{ControllerConfig, provenance};
use crate::error::{FieldError, FieldResult};
use crate::simulation::simulate;

/// Most runs per controller in one bake-off.
pub const MAX_RUNS: u32 = 1000;

/// mean, sample standard deviation, min and max of one figure.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct Stats {
    pub mean: f64,
    pub std: f64,
    pub min: f64,
    pub max: f64,
}

impl Stats {
    /// Statistics of a non-empty sample (std is the unbiased sample value, 0 for one run).
    pub fn of(x: &[f64]) -> Stats {
        let n = x.len().max(1) as f64;
        let mean = x.iter().sum::<f64>() / n;
        let var = if x.len() > 1 {
            x.iter().map(|v| (v - mean) * (v - mean)).sum::<f64>() / (n - 1.0)
        } else {
            0.0
        };
        Stats {
            mean,
            std: var.sqrt(),
            min: x.iter().copied().fold(f64::INFINITY, f64::min),
            max: x.iter().copied().fold(f64::NEG_INFINITY, f64::max),
        }
    }
}

/// One controller's results over all seeds.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct ControllerResult {
    pub controller: String,
    /// The gain set flown: `"default"`, a named set (`"seed-style"`,
    /// `"formula"`) or `"custom"` (control/gain_sets.rs).
    pub gains: String,
    /// Where those gains come from (tuned by which method, seed-style, formula).
    pub gains_source: String,
    pub runs: u32,
    /// ρ (2.75) over the table's window, averaged over the maneuvers of each run, rad.
    pub rho_rad: Stats,
    /// RMS form (4.49).
    pub rho_rms: Stats,
    pub theta_max_deg: Stats,
    pub altitude_lost_m: Stats,
    /// Runs that ended on the ground.
    pub crashes: u32,
    /// Change of mean ρ against the first controller of the list, %.
    pub rho_change_pct: f64,
}

/// The whole table.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct BakeOff {
    /// Always `"simulation"`.
    pub kind: &'static str,
    pub maneuver: String,
    pub plant: String,
    /// The window ρ and RMS ρ integrate over (`metrics.rho_window`).
    pub rho_window: RhoWindow,
    pub seeds: Vec<u64>,
    pub results: Vec<ControllerResult>,
}

/// Runs `controllers` on `base` for seeds `seed .. seed + runs`.
pub fn bake_off(
    base: &RunConfig,
    controllers: &[ControllerConfig],
    runs: u32,
    seed: u64,
) -> FieldResult<BakeOff> {
    if runs == 0 || runs > MAX_RUNS {
        return Err(FieldError::new("runs", runs, format!("1 to {MAX_RUNS}")));
    }
    if controllers.is_empty() {
        return Err(FieldError::new(
            "controllers",
            "(none)",
            "at least one controller",
        ));
    }
    let seeds: Vec<u64> = (0..u64::from(runs)).map(|k| seed.wrapping_add(k)).collect();
    let vehicle = base.vehicle.resolve()?;
    let mut results = Vec::with_capacity(controllers.len());
    for c in controllers {
        let mut rho = Vec::new();
        let mut rms = Vec::new();
        let mut theta = Vec::new();
        let mut lost = Vec::new();
        let mut crashes = 0;
        for &s in &seeds {
            let mut cfg = base.clone();
            cfg.seed = s;
            cfg.controller = Some(c.clone());
            let run = simulate(&cfg)?;
            let m = &run.metrics;
            rho.push(m.rho_rad);
            rms.push(m.rho_rms);
            theta.push(m.theta_max_rad.to_degrees());
            lost.push(m.altitude_lost_m);
            crashes += u32::from(m.crashed);
        }
        let (gains, gains_source) = provenance(c, &vehicle);
        results.push(ControllerResult {
            controller: c.kind().to_string(),
            gains,
            gains_source,
            runs,
            rho_rad: Stats::of(&rho),
            rho_rms: Stats::of(&rms),
            theta_max_deg: Stats::of(&theta),
            altitude_lost_m: Stats::of(&lost),
            crashes,
            rho_change_pct: 0.0,
        });
    }
    let base_rho = results[0].rho_rad.mean;
    for r in &mut results {
        r.rho_change_pct = 100.0 * (r.rho_rad.mean - base_rho) / base_rho;
    }
    Ok(BakeOff {
        kind: "simulation",
        maneuver: base.maneuver.name.clone(),
        plant: base.plant.actuator.short_name().to_string(),
        rho_window: base.metrics.rho_window,
        seeds,
        results,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stats_match_hand_values() {
        let s = Stats::of(&[1.0, 2.0, 3.0, 4.0]);
        assert_eq!(s.mean, 2.5);
        assert!((s.std - (5.0f64 / 3.0).sqrt()).abs() < 1e-15);
        assert_eq!((s.min, s.max), (1.0, 4.0));
    }
}
