//! Evaluates controller configurations the way docs/adaptive.md §8 tunes
//! them: each configuration (one JSON object per line of the input file, a
//! full `controller` of a run config) is flown on the rotor plant with real
//! sensors on the triple flip, the cobra and the mixed flip, and screened on
//! the LTV-4 and LTV-5 plants (triple flip, ideal sensors, unsaturated
//! (`plant.saturate: false`, the theory's plants), no crash and ρ < 0.5 rad). One JSON line per configuration goes to stdout, in the
//! input's order:
//! `{"i": .., "rho": [triple, cobra, mixed], "mean": .., "admissible": .., "ltv": [ltv4, ltv5]}`.
//!
//! Usage: `sim-tune <configs.jsonl> [seeds] [threads]`; `sim-tune --defaults` prints
//! the catalogue's default configurations for the Crazyflie 2.0, one JSON
//! line each (the starting points of a grid). With `seeds` = 1 (the
//! default) the rotor figures are seed 1's, as the §8 grids use; with
//! `seeds` = N they are the means over seeds 1..=N (the bake-off's
//! statistic) and the screen is unchanged. Grids are written as JSON lines by
//! any script (the keys are those of the presets under assets/presets/gains/).

use aerobat_sim::ActuatorConfig;
use aerobat_sim::RunConfig;
use aerobat_sim::control::ControllerConfig;
use aerobat_sim::sensing::SensorMode;

const MANEUVERS: [&str; 3] = ["triple-flip", "cobra", "mixed-flip"];

fn preset(name: &str) -> Result<RunConfig, String> {
    let p = format!(
        "{}/../assets/presets/{name}.json",
        env!("CARGO_MANIFEST_DIR")
    );
    let text = std::fs::read_to_string(&p).map_err(|e| format!("{p}: {e}"))?;
    RunConfig::from_json(&text).map_err(|e| format!("{p}: {e:?}"))
}

/// ρ of one run, +∞ for a crash or a non-finite ρ.
fn rho(cfg: &RunConfig) -> f64 {
    match aerobat_sim::simulate(cfg) {
        Ok(run)
            if !run.metrics.crashed
                && run.metrics.rho_rad.is_finite()
                && run.metrics.rho_rad <= std::f64::consts::TAU =>
        {
            run.metrics.rho_rad
        }
        _ => f64::INFINITY,
    }
}

fn evaluate(
    c: &ControllerConfig,
    rotor: &[RunConfig],
    ltv: &[RunConfig],
    seeds: u64,
) -> (Vec<f64>, Vec<f64>) {
    let mut r = Vec::new();
    for base in rotor {
        let mut sum = 0.0;
        for s in 1..=seeds {
            let mut cfg = base.clone();
            cfg.seed = s;
            cfg.controller = Some(c.clone());
            sum += rho(&cfg);
        }
        r.push(sum / seeds as f64);
    }
    let l = ltv
        .iter()
        .map(|base| {
            let mut cfg = base.clone();
            cfg.controller = Some(c.clone());
            rho(&cfg)
        })
        .collect();
    (r, l)
}

fn num(x: f64) -> String {
    if x.is_finite() {
        format!("{x:.5}")
    } else {
        "null".into()
    }
}

fn main() -> Result<(), String> {
    let args: Vec<String> = std::env::args().collect();
    let path = args
        .get(1)
        .ok_or("usage: sim-tune <configs.jsonl> [seeds] [threads]")?;
    if path == "--defaults" {
        let v = aerobat_sim::vehicle::builtin("crazyflie2").map_err(|e| format!("{e:?}"))?;
        for c in ControllerConfig::defaults_for(&v) {
            println!("{}", serde_json::to_string(&c).map_err(|e| e.to_string())?);
        }
        return Ok(());
    }
    let seeds: u64 = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(1);
    let threads: usize = args.get(3).and_then(|s| s.parse().ok()).unwrap_or(1).max(1);
    let text = std::fs::read_to_string(path).map_err(|e| format!("{path}: {e}"))?;
    let configs: Vec<ControllerConfig> = text
        .lines()
        .filter(|l| !l.trim().is_empty())
        .map(|l| serde_json::from_str(l).map_err(|e| format!("{e}: {l}")))
        .collect::<Result<_, _>>()?;
    let mut rotor = Vec::new();
    for m in MANEUVERS {
        let mut cfg = preset(m)?;
        let v = cfg.vehicle.resolve().map_err(|e| format!("{e:?}"))?;
        cfg.plant.actuator =
            ActuatorConfig::default_named("rotor", &v).map_err(|e| format!("{e:?}"))?;
        cfg.sensors.mode = SensorMode::Real;
        rotor.push(cfg);
    }
    let mut ltv = Vec::new();
    for p in ["ltv4", "ltv5"] {
        let mut cfg = preset("triple-flip")?;
        let v = cfg.vehicle.resolve().map_err(|e| format!("{e:?}"))?;
        cfg.plant.actuator = ActuatorConfig::default_named(p, &v).map_err(|e| format!("{e:?}"))?;
        cfg.sensors.mode = SensorMode::Ideal;
        // The screen is the theory's: the Chapter 4–5 lag plants driven by the
        // command unsaturated, as `observer_based_designs_fly_the_ltv_plants`
        // flies them; the rotor plant above carries the rotor limits.
        cfg.plant.saturate = false;
        ltv.push(cfg);
    }
    let results = std::sync::Mutex::new(vec![None; configs.len()]);
    let next = std::sync::atomic::AtomicUsize::new(0);
    std::thread::scope(|s| {
        for _ in 0..threads {
            s.spawn(|| {
                loop {
                    let i = next.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                    let Some(c) = configs.get(i) else { break };
                    let out = evaluate(c, &rotor, &ltv, seeds);
                    if let Ok(mut r) = results.lock() {
                        r[i] = Some(out);
                    }
                }
            });
        }
    });
    let results = results.into_inner().map_err(|e| e.to_string())?;
    for (i, r) in results.into_iter().enumerate() {
        let Some((r, l)) = r else { continue };
        let mean = r.iter().sum::<f64>() / 3.0;
        let admissible = mean.is_finite() && l.iter().all(|&x| x < 0.5);
        println!(
            "{{\"i\": {i}, \"rho\": [{}], \"mean\": {}, \"admissible\": {admissible}, \"ltv\": [{}]}}",
            r.iter().map(|&x| num(x)).collect::<Vec<_>>().join(", "),
            num(mean),
            l.iter().map(|&x| num(x)).collect::<Vec<_>>().join(", "),
        );
    }
    Ok(())
}
