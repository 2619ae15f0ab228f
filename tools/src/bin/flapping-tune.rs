//! Tunes the flapping-wing controller defaults (docs/flapping.md,
//! "Tuning"): a grid over the closed-loop design — attitude ω_n and ζ on the
//! small-angle model τ ≈ −(K1/2) θ − K2 ω (K1 = 2ω_n² J, K2 = 2ζω_n J),
//! position ω_n and ζ (K_p = ω_n² m, K_d = 2ζω_n m) and the integral as a
//! ratio r (K_i = r ω_n K_p) — in units of each robot's J and m, so both
//! robots share one design. Each point flies every shipped flapping-wing
//! preset that uses the default controller (assets/presets/flapping/: the
//! RoboBee and Bee+ position holds and the Bee+ flip attempt) at 4 ms and
//! 6 ms of motion-capture latency; its cost is the sum of the position RMS
//! figures over the hold phases, plus 1 m for a run that crashes, does not
//! hold for 95 % of its planned hold time or does not recover from a flip. Prints the 10 best points and
//! the winner as the constants of server/sim/src/flapping/control.rs.
//!
//! Usage: `flapping-tune` (about 90 s on one core).

use aerobat_sim::flapping::{
    FlapperConfig, FlapperControllerConfig, PositionGains, YawMode, simulate_flapper,
};

const PRESETS: [&str; 3] = [
    "robobee-position-hold",
    "beeplus-position-hold",
    "beeplus-flip-attempt",
];
const LATENCIES_S: [f64; 2] = [0.004, 0.006];

fn preset(name: &str) -> Result<FlapperConfig, String> {
    let p = format!(
        "{}/../assets/presets/flapping/{name}.json",
        env!("CARGO_MANIFEST_DIR")
    );
    let text = std::fs::read_to_string(&p).map_err(|e| format!("{p}: {e}"))?;
    serde_json::from_str(&text).map_err(|e| format!("{p}: {e}"))
}

/// Design point: attitude ω_n, ζ; position ω_n, ζ; integral ratio.
type Point = [f64; 5];

fn cost(cfgs: &[FlapperConfig], p: Point) -> Result<(f64, Vec<f64>), String> {
    let [wa, za, wp, zp, ri] = p;
    let mut parts = Vec::new();
    for c in cfgs {
        let v = c.vehicle.resolve().map_err(|e| e.to_string())?;
        let (j, m) = (v.inertia_kg_m2, v.mass_kg);
        let gains = PositionGains {
            k1_nm: j.map(|x| 2.0 * wa * wa * x),
            k2_nm_s: j.map(|x| 2.0 * za * wa * x),
            kp_n_m: [m * wp * wp; 3],
            kd_n_s_m: [2.0 * zp * wp * m; 3],
            ki_n_m_s: [ri * wp * m * wp * wp; 3],
            yaw: YawMode::Measured,
        };
        for lat in LATENCIES_S {
            let mut c = c.clone();
            c.sensors.latency_s = lat;
            c.controller = Some(FlapperControllerConfig::Position(gains.clone()));
            let r = simulate_flapper(&c).map_err(|e| e.to_string())?;
            let planned: f64 = r
                .phases
                .iter()
                .filter(|s| s.phase.is_hold())
                .map(|s| s.end_s - s.start_s)
                .sum();
            let failed = matches!(r.exit.status.as_str(), "crashed" | "diverged")
                || r.metrics.hold_s < 0.95 * planned
                || r.metrics.flips.iter().any(|f| !f.recovered);
            parts.push(r.metrics.position_rms_norm_m + if failed { 1.0 } else { 0.0 });
        }
    }
    Ok((parts.iter().sum(), parts))
}

fn main() -> Result<(), String> {
    let cfgs = PRESETS
        .iter()
        .map(|p| preset(p))
        .collect::<Result<Vec<_>, _>>()?;
    let mut rows = Vec::new();
    for wa in [30.0, 40.0, 50.0, 60.0, 70.0, 80.0] {
        for za in [0.4, 0.5, 0.6, 0.8] {
            for wp in [4.0, 8.0, 12.0, 16.0, 20.0, 24.0] {
                for zp in [0.6, 0.7, 0.9] {
                    for ri in [0.0, 0.25, 0.5] {
                        let p = [wa, za, wp, zp, ri];
                        let (c, parts) = cost(&cfgs, p)?;
                        rows.push((c, p, parts));
                    }
                }
            }
        }
    }
    rows.sort_by(|a, b| a.0.total_cmp(&b.0));
    println!(
        "cost_m  attitude_wn  attitude_zeta  position_wn  position_zeta  integral_ratio  [robobee 4, 6 ms; bee+ 4, 6 ms; flip 4, 6 ms]"
    );
    for (c, p, parts) in rows.iter().take(10) {
        println!(
            "{c:.5}  {:>4}  {:.2}  {:>4}  {:.2}  {:.2}  {:.5?}",
            p[0], p[1], p[2], p[3], p[4], parts
        );
    }
    let (_, [wa, za, wp, zp, ri], _) = rows[0];
    println!(
        "TUNED_ATTITUDE_K1_PER_J = {}; TUNED_ATTITUDE_K2_PER_J = {}; TUNED_POSITION_KP_PER_M = {}; TUNED_POSITION_KD_PER_M = {}; TUNED_POSITION_KI_PER_M = {}",
        2.0 * wa * wa,
        2.0 * za * wa,
        wp * wp,
        2.0 * zp * wp,
        ri * wp * wp * wp
    );
    Ok(())
}
