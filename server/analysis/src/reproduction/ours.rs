//! "Ours" for every seed figure: flown (or solved) when the report is made,
//! never stored. Flight-experiment figures of the seed are set against the
//! rotor plant with real sensors (our closest stand-in for flight); the
//! seed's simulation figures against the nominal model (ideal actuator,
//! ideal sensors), as the seed simulated.

use std::collections::HashMap;

use aerobat_lmi::{Grid, Method, solve_subproblem, spearman};
use aerobat_sim::control::{ControllerConfig, LinearGains, choose, provenance};
use aerobat_sim::vehicle::Vehicle;
use aerobat_sim::{
    ActuatorConfig, FieldError, FieldResult, Metrics, RhoWindow, RunConfig, SensorMode, simulate,
};

use super::figures::SeedFigure;
use crate::sweep::SimulateHook;

/// One computed figure.
#[derive(Debug, Clone, PartialEq)]
pub struct Ours {
    pub value: Option<f64>,
    /// `"simulation"`, `"bound"` or `"model input"`.
    pub kind: &'static str,
    pub conditions: String,
    /// For a `claim` figure: whether the statement holds in ours.
    pub claim: Option<bool>,
}

/// The shipped presets the report flies.
fn preset(name: &str) -> FieldResult<RunConfig> {
    let text = match name {
        "triple-flip" => include_str!("../../../../assets/presets/triple-flip.json"),
        "cobra" => include_str!("../../../../assets/presets/cobra.json"),
        "mixed-flip" => include_str!("../../../../assets/presets/mixed-flip.json"),
        "flip1-b1" => include_str!("../../../../assets/presets/flip1-b1.json"),
        "flip2-b1" => include_str!("../../../../assets/presets/flip2-b1.json"),
        "flip3-b1" => include_str!("../../../../assets/presets/flip3-b1.json"),
        "flip1-45" => include_str!("../../../../assets/presets/flip1-45.json"),
        "flip2-45" => include_str!("../../../../assets/presets/flip2-45.json"),
        "flip3-45" => include_str!("../../../../assets/presets/flip3-45.json"),
        other => return Err(FieldError::new("preset", other, "a shipped preset")),
    };
    let cfg = crate::config::parse_text(text)
        .map_err(|e| FieldError::new("preset", name, e.to_string()))?;
    // The definitions state one window for every row.
    if cfg.metrics.rho_window != RhoWindow::default() {
        return Err(FieldError::new(
            "preset",
            name,
            format!("metrics.rho_window \"{}\"", RhoWindow::default().value()),
        ));
    }
    Ok(cfg)
}

/// `cfg` on the `plant` truth model with `sensors`.
fn on(mut cfg: RunConfig, plant: &str, sensors: SensorMode) -> FieldResult<RunConfig> {
    let v = cfg.vehicle.resolve()?;
    cfg.plant.actuator = ActuatorConfig::default_named(plant, &v)?;
    cfg.sensors.mode = sensors;
    Ok(cfg)
}

/// The metrics of `cfg` flown by `c` for seeds 1..=runs.
fn fly(cfg: &RunConfig, c: &ControllerConfig, runs: u32) -> FieldResult<Vec<Metrics>> {
    (1..=u64::from(runs))
        .map(|s| {
            let mut k = cfg.clone();
            k.seed = s;
            k.controller = Some(c.clone());
            simulate(&k).map(|r| r.metrics)
        })
        .collect()
}

fn mean(x: impl Iterator<Item = f64>) -> f64 {
    let (s, n) = x.fold((0.0, 0usize), |(s, n), v| (s + v, n + 1));
    s / n.max(1) as f64
}

/// "linear (default: tuned by …)" — the controller and its gain set, short.
/// "kind (set gains)": the controller and the gain set it flies on `v`.
fn gains_label(c: &ControllerConfig, v: &Vehicle) -> String {
    format!("{} ({} gains)", c.kind(), provenance(c, v).0)
}

fn sim(value: f64, conditions: String) -> Ours {
    Ours {
        value: Some(value),
        kind: "simulation",
        conditions,
        claim: None,
    }
}

/// Chapter 2.3: the six flips on the nominal model.
fn six_flips(out: &mut HashMap<String, Ours>) -> FieldResult<()> {
    let mut worst: f64 = 0.0;
    let mut crashes = 0;
    let mut label = String::new();
    for p in [
        "flip1-b1", "flip2-b1", "flip3-b1", "flip1-45", "flip2-45", "flip3-45",
    ] {
        let cfg = on(preset(p)?, "ideal", SensorMode::Ideal)?;
        let v = cfg.vehicle.resolve()?;
        let c = choose("linear", &v, "controller")?;
        label = gains_label(&c, &v);
        let m = fly(&cfg, &c, 1)?;
        worst = worst.max(m[0].rho_rad);
        crashes += usize::from(m[0].crashed);
    }
    let mut o = sim(
        worst,
        format!(
            "presets flip1/2/3-b1, flip1/2/3-45 (Crazyflie 1.0), ideal actuator, ideal sensors, {label}, seed 1; \
             the claim holds if none of the six crashes ({crashes} crashed)"
        ),
    );
    o.claim = Some(crashes == 0 && worst.is_finite());
    out.insert("ch2.six-flips-tracked".into(), o);
    Ok(())
}

/// Chapter 2.3.5: 13 consecutive triple flips, linear vs geometric.
fn consecutive(out: &mut HashMap<String, Ours>, runs: u32) -> FieldResult<()> {
    const FLIPS: u32 = 13;
    let mut cfg = on(preset("flip3-b1")?, "rotor", SensorMode::Real)?;
    cfg.flight.consecutive = FLIPS;
    let v = cfg.vehicle.resolve()?;
    // Each run is 13 maneuvers long: at most 3 seeds.
    let seeds = runs.min(3);
    for kind in ["linear", "geometric"] {
        let c = choose(kind, &v, "controller")?;
        let ms = fly(&cfg, &c, seeds)?;
        // A flip is completed when its window ended before the run did.
        let done = mean(ms.iter().map(|m| {
            if m.crashed {
                m.maneuvers.iter().filter(|x| x.tf_s < m.duration_s).count() as f64
            } else {
                m.maneuvers.len() as f64
            }
        }));
        let crashed = ms.iter().filter(|m| m.crashed).count();
        let cond = format!(
            "preset flip3-b1 (Crazyflie 1.0) ×{FLIPS} in a row, rotor plant, real sensors, {}, seeds 1–{seeds}; {crashed}/{seeds} runs crashed",
            gains_label(&c, &v)
        );
        out.insert(
            format!("ch2.consecutive.{kind}.flips"),
            sim(done, cond.clone()),
        );
        out.insert(
            format!("ch2.consecutive.{kind}.pfm"),
            sim(
                mean(ms.iter().map(|m| m.rho_rad)),
                format!("{cond}; mean over the flips flown"),
            ),
        );
    }
    Ok(())
}

/// Chapter 3.2: the optimizer (3.8) on the shipped Table 3.1 slice, its
/// optimal points flown; the best point against the seed-style gains.
fn chapter3(out: &mut HashMap<String, Ours>, runs: u32) -> FieldResult<()> {
    let grid = Grid::from_toml_str(include_str!(
        "../../../../assets/grids/table-3-1-slice.toml"
    ))
    .map_err(|e| FieldError::new("grid", "table-3-1-slice", e.to_string()))?;
    let mut base = on(preset("flip3-b1")?, "ideal", SensorMode::Ideal)?;
    base.seed = 1;
    let hook = SimulateHook::new(base.clone(), false);
    // Every 54th point of the 6,480: 120 sub-problems, a cheap sample across the grid.
    const STRIDE: u64 = 54;
    let (mut rho_sim, mut r31, mut r12, mut best) = (Vec::new(), Vec::new(), Vec::new(), None);
    let mut index = 0;
    while index < grid.len() {
        let point = grid.point(index);
        let sol = solve_subproblem(
            &grid.file.plant,
            &point,
            &grid.file.subproblem,
            Method::CharnesCooper,
        )
        .map_err(|e| FieldError::new("grid", index, e.to_string()))?;
        if let (Some(kp), Some(rh), Some(f0)) = (sol.k_p, sol.rhos, sol.f0) {
            let run = simulate(&hook.config_for(&point, kp))?;
            if !run.metrics.crashed && run.metrics.rho_rad.is_finite() {
                rho_sim.push(run.metrics.rho_rad);
                r31.push(rh.rho3 / rh.rho2);
                r12.push(rh.rho1 / rh.rho2);
            }
            if best.as_ref().is_none_or(|(b, _, _)| f0 < *b) {
                best = Some((f0, point, kp));
            }
        }
        index += STRIDE;
    }
    let n = rho_sim.len();
    let cond = format!(
        "{n} optimal points of (3.8) (every {STRIDE}th of the Table 3.1 slice, assets/grids/table-3-1-slice.toml), \
         each flown on flip3-b1 (Crazyflie 1.0), ideal actuator, ideal sensors, seed 1; the claim holds if the correlation is negative"
    );
    for (id, x) in [("ch3.trend.rho3", &r31), ("ch3.trend.rho1", &r12)] {
        let s = spearman(&rho_sim, x);
        out.insert(
            id.into(),
            Ours {
                value: s,
                kind: "simulation",
                conditions: cond.clone(),
                claim: Some(s.is_some_and(|s| s < 0.0)),
            },
        );
    }
    let flight = on(preset("flip3-b1")?, "rotor", SensorMode::Real)?;
    let v = flight.vehicle.resolve()?;
    let heuristic = choose("linear:seed-style", &v, "controller")?;
    let h = fly(&flight, &heuristic, runs)?;
    let fl = format!("flip3-b1 (Crazyflie 1.0), rotor plant, real sensors, seeds 1–{runs}");
    out.insert(
        "ch3.heuristic.pfm".into(),
        sim(
            mean(h.iter().map(|m| m.rho_rad)),
            format!("{fl}, linear (seed-style gains)"),
        ),
    );
    if let Some((f0, point, kp)) = best {
        let c = ControllerConfig::Linear(LinearGains {
            k_p: kp,
            k_i: point.k_i,
            lambda_per_s: point.lambda_per_s,
        });
        let o = fly(&flight, &c, runs)?;
        out.insert(
            "ch3.optimal.pfm".into(),
            sim(
                mean(o.iter().map(|m| m.rho_rad)),
                format!(
                    "{fl}, linear with the least f0 = {f0:.4} of those points (K_P = {:.3e}, K_I = {:.1e}, λ = {} 1/s, γ = {} 1/s)",
                    kp[0], point.k_i[0], point.lambda_per_s, point.gamma_per_s
                ),
            ),
        );
    }
    Ok(())
}

/// Chapters 4.3 and 5.3: the three Chapter 4 maneuvers, every design.
fn chapters_4_5(out: &mut HashMap<String, Ours>, runs: u32) -> FieldResult<()> {
    for (preset_name, key) in [
        ("triple-flip", "triple"),
        ("cobra", "cobra"),
        ("mixed-flip", "mixed"),
    ] {
        let cfg = on(preset(preset_name)?, "rotor", SensorMode::Real)?;
        let v = cfg.vehicle.resolve()?;
        let mut by: HashMap<&str, (Vec<Metrics>, String)> = HashMap::new();
        for kind in ["linear", "backstepping", "adaptive", "lyapunov", "modular"] {
            let c = choose(kind, &v, "controller")?;
            by.insert(kind, (fly(&cfg, &c, runs)?, gains_label(&c, &v)));
        }
        let cond = |kind: &str, what: &str| {
            format!(
                "preset {preset_name} (Crazyflie 2.0), rotor plant, real sensors, {}, seeds 1–{runs}, {what}",
                by[kind].1
            )
        };
        let discrete = |kind: &str| mean(by[kind].0.iter().map(|m| m.rho_discrete_rad));
        let rms = |kind: &str| mean(by[kind].0.iter().map(|m| m.rho_rms));
        for kind in ["linear", "lyapunov", "modular"] {
            out.insert(
                format!("ch5.{key}.{kind}"),
                sim(discrete(kind), cond(kind, "mean of (4.48)")),
            );
        }
        for kind in ["linear", "adaptive"] {
            out.insert(
                format!("ch4.maneuvers.{key}.{kind}"),
                sim(rms(kind), cond(kind, "mean of (4.49)")),
            );
        }
        if key == "triple" {
            for kind in ["linear", "backstepping", "adaptive"] {
                out.insert(
                    format!("ch4.triple.{kind}"),
                    sim(discrete(kind), cond(kind, "mean of (4.48)")),
                );
            }
            for kind in ["backstepping", "adaptive"] {
                let pct = 100.0 * (discrete(kind) - discrete("linear")) / discrete("linear");
                out.insert(
                    format!("ch4.average.{kind}"),
                    sim(
                        pct,
                        format!(
                            "{} against {}",
                            cond(kind, "means of (4.48)"),
                            by["linear"].1
                        ),
                    ),
                );
            }
        }
    }
    Ok(())
}

fn vehicles(out: &mut HashMap<String, Ours>) -> FieldResult<()> {
    for (id, key) in [("crazyflie1", "cf1"), ("crazyflie2", "cf2")] {
        let v = aerobat_sim::vehicle::builtin(id)?;
        let input = |value: f64, what: &str| Ours {
            value: Some(value),
            kind: "model input",
            conditions: format!("assets/vehicles/{id}.toml, {what}"),
            claim: None,
        };
        out.insert(format!("vehicle.{key}.mass"), input(v.mass_kg, "mass"));
        out.insert(
            format!("vehicle.{key}.thrust-to-weight"),
            input(
                v.max_thrust_n(9.8) / (v.mass_kg * 9.8),
                "4 rotors' maximum thrust / weight at g = 9.8 m/s²",
            ),
        );
        if key == "cf2" {
            out.insert(
                format!("vehicle.{key}.control-rate"),
                input(v.control_rate_hz, "control rate"),
            );
        }
    }
    Ok(())
}

/// Ours for every figure id this module knows, with `runs` seeds per
/// stochastic figure.
pub fn compute(runs: u32) -> FieldResult<HashMap<String, Ours>> {
    let mut out = HashMap::new();
    six_flips(&mut out)?;
    consecutive(&mut out, runs)?;
    chapter3(&mut out, runs)?;
    chapters_4_5(&mut out, runs)?;
    vehicles(&mut out)?;
    Ok(out)
}

/// The figures of `figs` that [`compute`] gave no value for (a data-file
/// row without code behind it).
pub fn missing<'a>(figs: &'a [SeedFigure], ours: &HashMap<String, Ours>) -> Vec<&'a str> {
    figs.iter()
        .filter(|f| !ours.contains_key(&f.id))
        .map(|f| f.id.as_str())
        .collect()
}
