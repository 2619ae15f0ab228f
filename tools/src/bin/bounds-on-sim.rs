//! The bounds (2.63) and (2.72) against the full simulator, as a reported
//! figure: random (seeded) gain sets that Proposition 2.5 certifies, triple
//! flips about b1 and about the 45° axis, ideal sensors, each flown on the
//! ideal actuator (the loop the certificate is for; the test
//! `server/analysis/tests/bounds_full_sim.rs` asserts the bounds there) and
//! on the rotor plant (a bound for a model, not the truth: how often and by
//! how much it is exceeded). See `aerobat_analysis::bounds_flight`.
//!
//! `target/release/bounds-on-sim [CASES] [SEED]` (default 40 cases, seed 1);
//! prints one line per flight and a JSON summary.

use aerobat_analysis::bounds_flight::{BoundFlight, certified_rhos, fly_against_bounds};
use aerobat_sim::control::LinearGains;
use aerobat_sim::{ActuatorConfig, RunConfig, SensorMode};

/// A small seeded generator (SplitMix64), so the tool needs no `rand`.
struct SplitMix(u64);

impl SplitMix {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 53) as f64
    }
    fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next()
    }
}

fn preset(text: &str, actuator: ActuatorConfig) -> Result<RunConfig, Box<dyn std::error::Error>> {
    let mut cfg = aerobat_analysis::config::parse_text(text)?;
    cfg.plant.actuator = actuator;
    // The ideal actuator is the certificate's loop, unsaturated; the rotor
    // plant's limits are physical (it refuses `saturate: false`).
    cfg.plant.saturate = cfg.plant.actuator == ActuatorConfig::Rotor;
    cfg.sensors.mode = SensorMode::Ideal;
    cfg.flight.settle_s = 0.2;
    Ok(cfg)
}

#[derive(Default, serde::Serialize)]
struct Tally {
    flights: usize,
    crashed: usize,
    flights_envelope_exceeded: usize,
    flights_attitude_exceeded: usize,
    samples: usize,
    samples_envelope_exceeded: usize,
    samples_attitude_exceeded: usize,
    worst_envelope_ratio: f64,
    worst_attitude_ratio: f64,
    median_worst_envelope_ratio: f64,
    median_worst_attitude_ratio: f64,
}

fn tally(v: &[BoundFlight]) -> Tally {
    let med = |mut x: Vec<f64>| {
        x.sort_by(f64::total_cmp);
        x.get(x.len() / 2).copied().unwrap_or(f64::NAN)
    };
    Tally {
        flights: v.len(),
        crashed: v.iter().filter(|f| f.crashed).count(),
        flights_envelope_exceeded: v.iter().filter(|f| f.envelope_exceeded > 0).count(),
        flights_attitude_exceeded: v.iter().filter(|f| f.attitude_exceeded > 0).count(),
        samples: v.iter().map(|f| f.samples).sum(),
        samples_envelope_exceeded: v.iter().map(|f| f.envelope_exceeded).sum(),
        samples_attitude_exceeded: v.iter().map(|f| f.attitude_exceeded).sum(),
        worst_envelope_ratio: v.iter().map(|f| f.worst_envelope_ratio).fold(0.0, f64::max),
        worst_attitude_ratio: v.iter().map(|f| f.worst_attitude_ratio).fold(0.0, f64::max),
        median_worst_envelope_ratio: med(v.iter().map(|f| f.worst_envelope_ratio).collect()),
        median_worst_attitude_ratio: med(v.iter().map(|f| f.worst_attitude_ratio).collect()),
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let cases: usize = args.next().map_or(Ok(40), |a| a.parse())?;
    let seed: u64 = args.next().map_or(Ok(1), |a| a.parse())?;
    let texts = [
        ("b1", include_str!("../../../assets/presets/flip3-b1.json")),
        (
            "45deg",
            include_str!("../../../assets/presets/flip3-45.json"),
        ),
    ];
    let mut rng = SplitMix(seed);
    let (mut ideal, mut rotor) = (Vec::new(), Vec::new());
    let mut case = 0;
    let mut tried = 0;
    while case < cases && tried < cases * 20 {
        tried += 1;
        let (name, text) = texts[case % 2];
        let gains = LinearGains {
            k_p: [0, 1, 2].map(|_| rng.range(4e-4, 3e-3)),
            k_i: [0, 1, 2].map(|_| rng.range(4e-6, 6e-5)),
            lambda_per_s: rng.range(30.0, 330.0),
        };
        let gamma = rng.range(110.0, 230.0);
        let dir = [0, 1, 2].map(|_| rng.range(-1.0, 1.0));
        let n = dir.iter().map(|x| x * x).sum::<f64>().sqrt();
        let kick = dir.map(|x| x / n * rng.range(0.5, 3.0));
        let cfg_ideal = preset(text, ActuatorConfig::Ideal)?;
        let Some(rhos) = certified_rhos(&cfg_ideal, &gains, gamma)? else {
            continue;
        };
        let a = fly_against_bounds(&cfg_ideal, &gains, &rhos, kick)?;
        let b = fly_against_bounds(&preset(text, ActuatorConfig::Rotor)?, &gains, &rhos, kick)?;
        println!(
            "case {case:2} {name:5} decay {:6.1}/s |e(t1)| ideal {:.3} rotor {:.3} rad/s | worst |e|/(2.63): ideal {:.3} rotor {:8.3} ({:3} of {} samples over) | worst Θ/(2.72): ideal {:.3} rotor {:7.3} ({:3} over){}",
            a.decay_rate_per_s,
            a.e_omega0_rad_s,
            b.e_omega0_rad_s,
            a.worst_envelope_ratio,
            b.worst_envelope_ratio,
            b.envelope_exceeded,
            b.samples,
            a.worst_attitude_ratio,
            b.worst_attitude_ratio,
            b.attitude_exceeded,
            if b.crashed {
                " (rotor flight crashed)"
            } else {
                ""
            }
        );
        ideal.push(a);
        rotor.push(b);
        case += 1;
    }
    let out = serde_json::json!({
        "kind": "simulation against a bound",
        "cases": case,
        "seed": seed,
        "ideal_actuator": tally(&ideal),
        "rotor_plant": tally(&rotor),
    });
    println!("{}", serde_json::to_string_pretty(&out)?);
    Ok(())
}
