//! The Monte Carlo bake-off: N truth vehicles drawn from an uncertainty set
//! with a seeded generator (the same seed gives the same draws), every
//! controller flying the same N truths with the same sensor seeds, and per
//! controller the mean and the 5th, 50th and 95th percentiles of ρ (2.75)
//! over the flights that did not crash, and the crash rate. Every figure is
//! a simulation on model truths, not a flight experiment.

use rand::SeedableRng;
use rand_pcg::Pcg64Mcg;
use serde::Serialize;

use super::RhoWindow;
use crate::config::RunConfig;
use crate::control::{ControllerConfig, provenance};
use crate::error::{FieldError, FieldResult};
use crate::plant::{TruthConfig, UncertaintySet};
use crate::simulation::simulate;

/// Most truth vehicles drawn in one Monte Carlo bake-off.
pub const MAX_DRAWS: u32 = 1000;
/// Most flights (draws × controllers) in one Monte Carlo bake-off.
pub const MAX_FLIGHTS: u64 = 6000;

/// Mean and percentiles of one figure over a sample.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct Quantiles {
    pub mean: f64,
    pub p5: f64,
    pub p50: f64,
    pub p95: f64,
}

/// The `p`-quantile (0 ≤ p ≤ 1) of an ascending sample, linear between the
/// closest ranks: x[⌊h⌋] + (h − ⌊h⌋)(x[⌊h⌋+1] − x[⌊h⌋]), h = (n − 1) p
/// (Hyndman and Fan's type 7, numpy's default). `None` for an empty sample.
pub fn quantile(sorted: &[f64], p: f64) -> Option<f64> {
    let n = sorted.len();
    if n == 0 {
        return None;
    }
    let h = (n - 1) as f64 * p.clamp(0.0, 1.0);
    let lo = h.floor() as usize;
    let hi = (lo + 1).min(n - 1);
    Some(sorted[lo] + (h - lo as f64) * (sorted[hi] - sorted[lo]))
}

impl Quantiles {
    /// Of a sample in any order; `None` when it is empty.
    pub fn of(x: &[f64]) -> Option<Quantiles> {
        let mut s = x.to_vec();
        s.sort_by(f64::total_cmp);
        Some(Quantiles {
            mean: s.iter().sum::<f64>() / s.len().max(1) as f64,
            p5: quantile(&s, 0.05)?,
            p50: quantile(&s, 0.5)?,
            p95: quantile(&s, 0.95)?,
        })
    }
}

/// One controller over the N truths.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct MonteCarloResult {
    pub controller: String,
    /// The gain set flown, as the bake-off's `gains` (control/gain_sets.rs).
    pub gains: String,
    /// Where those gains come from, as the bake-off's `gains_source`.
    pub gains_source: String,
    pub flights: u32,
    /// Flights that ended on the ground.
    pub crashes: u32,
    /// crashes / flights.
    pub crash_rate: f64,
    /// ρ (2.75) over the flights that did not crash, rad (absent when all crashed).
    pub rho_rad: Option<Quantiles>,
    /// ρ of every flight in draw order, rad (`null` for a crashed one): the
    /// distribution the plots show.
    pub rho_samples_rad: Vec<Option<f64>>,
}

/// The Monte Carlo table.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct MonteCarlo {
    /// Always `"simulation"`: model truths drawn from an uncertainty set.
    pub kind: &'static str,
    pub maneuver: String,
    pub plant: String,
    /// The window ρ integrates over (`metrics.rho_window`).
    pub rho_window: RhoWindow,
    /// Title of the uncertainty set drawn from.
    pub uncertainty: String,
    /// Seed of the truth draws; draw k flies with sensor seed `seed + k`.
    pub seed: u64,
    pub draws: u32,
    /// The truths drawn, in order.
    pub truths: Vec<TruthConfig>,
    pub results: Vec<MonteCarloResult>,
}

/// Checks N and the total number of flights; errors name `field`.
pub fn check_draws(draws: u32, controllers: usize, field: &str) -> FieldResult<()> {
    if draws == 0 || draws > MAX_DRAWS {
        return Err(FieldError::new(field, draws, format!("1 to {MAX_DRAWS}")));
    }
    let flights = u64::from(draws) * controllers as u64;
    if flights > MAX_FLIGHTS {
        return Err(FieldError::new(
            field,
            draws,
            format!(
                "at most {} draws for {controllers} controllers ({MAX_FLIGHTS} flights in all)",
                MAX_FLIGHTS / controllers.max(1) as u64
            ),
        ));
    }
    Ok(())
}

/// Draws `draws` truths from `set` (generator seeded with `seed`) and flies
/// every controller of `controllers` on each, draw k with sensor seed
/// `seed + k`. `base`'s own `truth` is replaced by the draws.
pub fn monte_carlo(
    base: &RunConfig,
    controllers: &[ControllerConfig],
    set: &UncertaintySet,
    draws: u32,
    seed: u64,
) -> FieldResult<MonteCarlo> {
    check_draws(draws, controllers.len(), "randomize")?;
    if controllers.is_empty() {
        return Err(FieldError::new(
            "controllers",
            "(none)",
            "at least one controller",
        ));
    }
    let mut rng = Pcg64Mcg::seed_from_u64(seed);
    let truths = (0..draws)
        .map(|_| set.draw(&mut rng))
        .collect::<FieldResult<Vec<_>>>()
        .map_err(|e| e.within("uncertainty"))?;
    let vehicle = base.vehicle.resolve()?;
    let mut results = Vec::with_capacity(controllers.len());
    for c in controllers {
        let (gains, gains_source) = provenance(c, &vehicle);
        let mut samples = Vec::with_capacity(truths.len());
        for (k, t) in truths.iter().enumerate() {
            let mut cfg = base.clone();
            cfg.seed = seed.wrapping_add(k as u64);
            cfg.truth = t.clone();
            cfg.controller = Some(c.clone());
            let m = simulate(&cfg)
                .map_err(|e| e.within(&format!("draw {k}")))?
                .metrics;
            samples.push((!m.crashed).then_some(m.rho_rad));
        }
        let flown: Vec<f64> = samples.iter().flatten().copied().collect();
        let crashes = (samples.len() - flown.len()) as u32;
        results.push(MonteCarloResult {
            controller: c.kind().to_string(),
            gains,
            gains_source,
            flights: draws,
            crashes,
            crash_rate: f64::from(crashes) / f64::from(draws),
            rho_rad: Quantiles::of(&flown),
            rho_samples_rad: samples,
        });
    }
    Ok(MonteCarlo {
        kind: "simulation",
        maneuver: base.maneuver.name.clone(),
        plant: base.plant.actuator.short_name().to_string(),
        rho_window: base.metrics.rho_window,
        uncertainty: set.title.clone(),
        seed,
        draws,
        truths,
        results,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn percentiles_match_a_hand_computation() {
        // Sorted: 1 2 4 7 11 (n = 5). p5: h = 0.2 → 1 + 0.2·1 = 1.2;
        // p50: h = 2 → 4; p95: h = 3.8 → 7 + 0.8·4 = 10.2; mean 5.
        let q = Quantiles::of(&[7.0, 1.0, 11.0, 4.0, 2.0]).unwrap();
        assert!((q.p5 - 1.2).abs() < 1e-12, "{q:?}");
        assert_eq!(q.p50, 4.0);
        assert!((q.p95 - 10.2).abs() < 1e-12, "{q:?}");
        assert_eq!(q.mean, 5.0);
        assert_eq!(Quantiles::of(&[]), None);
        let one = Quantiles::of(&[3.0]).unwrap();
        assert_eq!((one.p5, one.p50, one.p95), (3.0, 3.0, 3.0));
    }

    #[test]
    fn draw_limits_are_refused_by_name() {
        assert_eq!(
            check_draws(0, 3, "randomize").unwrap_err().field,
            "randomize"
        );
        assert!(check_draws(MAX_DRAWS + 1, 1, "randomize").is_err());
        let e = check_draws(MAX_DRAWS, 7, "randomize").unwrap_err();
        assert!(e.allowed.contains("flights"), "{e:?}");
        check_draws(50, 3, "randomize").unwrap();
    }
}
