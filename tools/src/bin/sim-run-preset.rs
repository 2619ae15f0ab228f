//! Runs a preset file N times and prints its metrics: a quick way to
//! profile (`valgrind --tool=callgrind`, `perf stat`) or compare settings
//! without the app.
//! Usage: `target/release/sim-run-preset <preset.json> [times] [plant] [sensors] [settle_s] [controller]`;
//! `CONTROLLER_JSON` (a `controller` object) overrides the controller.

fn main() -> Result<(), String> {
    let args: Vec<String> = std::env::args().collect();
    let path = args
        .get(1)
        .map(String::as_str)
        .unwrap_or("assets/presets/triple-flip.json");
    let times: usize = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(1);
    let text = std::fs::read_to_string(path).map_err(|e| format!("{path}: {e}"))?;
    let mut cfg = aerobat_sim::RunConfig::from_json(&text).map_err(|e| format!("{path}: {e:?}"))?;
    if let Some(p) = args.get(3) {
        let v = cfg
            .vehicle
            .resolve()
            .map_err(|e| format!("vehicle: {e:?}"))?;
        cfg.plant.actuator = aerobat_sim::ActuatorConfig::default_named(p, &v)
            .map_err(|e| format!("plant {p}: {e:?}"))?;
    }
    if let Some(s) = args.get(4) {
        cfg.sensors.mode = if s == "ideal" {
            aerobat_sim::sensing::SensorMode::Ideal
        } else {
            aerobat_sim::sensing::SensorMode::Real
        };
    }
    if let Some(s) = args.get(5).and_then(|s| s.parse().ok()) {
        cfg.flight.settle_s = s;
    }
    if let Some(c) = args.get(6) {
        let v = cfg
            .vehicle
            .resolve()
            .map_err(|e| format!("vehicle: {e:?}"))?;
        cfg.controller = Some(
            aerobat_sim::control::ControllerConfig::default_named(c, &v)
                .map_err(|e| format!("controller {c}: {e:?}"))?,
        );
    }
    if let Ok(json) = std::env::var("CONTROLLER_JSON") {
        cfg.controller =
            Some(serde_json::from_str(&json).map_err(|e| format!("CONTROLLER_JSON: {e}"))?);
    }
    let mut last = None;
    for _ in 0..times {
        last = Some(aerobat_sim::simulate(&cfg).map_err(|e| format!("simulate: {e:?}"))?);
    }
    if let Some(run) = last {
        let m = &run.metrics;
        println!(
            "rho={:.4} rms={:.4} theta_max={:.2}deg emax={:.3} lost={:.3} crash={} samples={}",
            m.rho_rad,
            m.rho_rms,
            m.theta_max_rad.to_degrees(),
            m.e_omega_max_rad_s,
            m.altitude_lost_m,
            m.crashed,
            run.telemetry.len()
        );
    }
    Ok(())
}
