//! Run summaries for the terminal: a table and a JSON object. Every figure
//! is a simulation result and is labelled so.

use aerobat_sim::{Run, RunConfig};
use serde_json::{Value, json};

/// The summary as a plain-text table.
pub fn table(cfg: &RunConfig, run: &Run) -> String {
    let m = &run.metrics;
    let mut s = String::new();
    s.push_str(&format!(
        "{} — {} maneuver(s), plant {}{}, sensors {:?}, seed {} (simulation)\n",
        if cfg.title.is_empty() {
            &cfg.maneuver.name
        } else {
            &cfg.title
        },
        m.maneuvers.len(),
        cfg.plant.actuator.short_name(),
        if cfg.plant.saturate {
            ""
        } else {
            " (unsaturated)"
        },
        cfg.sensors.mode,
        cfg.seed
    ));
    s.push_str(&format!("{:<44}{:>14}\n", "metric", "value"));
    let row = |s: &mut String, k: &str, v: String| s.push_str(&format!("{k:<44}{v:>14}\n"));
    let window = m.rho_window.label();
    row(
        &mut s,
        &format!("rho (2.75), {window} [rad]"),
        format!("{:.4}", m.rho_rad),
    );
    row(
        &mut s,
        &format!("RMS rho (4.49), {window} [rad/s^0.5]"),
        format!("{:.4}", m.rho_rms),
    );
    row(
        &mut s,
        &format!("rho discrete (4.48), {window} [rad]"),
        format!("{:.4}", m.rho_discrete_rad),
    );
    row(
        &mut s,
        "Theta max [deg]",
        format!("{:.2}", m.theta_max_rad.to_degrees()),
    );
    row(
        &mut s,
        "max |e_omega| [rad/s]",
        format!("{:.3}", m.e_omega_max_rad_s),
    );
    row(
        &mut s,
        "altitude lost [m]",
        format!("{:.3}", m.altitude_lost_m),
    );
    row(
        &mut s,
        "min altitude [m]",
        format!("{:.3}", m.min_altitude_m),
    );
    row(
        &mut s,
        "crash",
        if m.crashed { "YES".into() } else { "no".into() },
    );
    let sat: f64 = m.motor_saturated_s.iter().sum();
    row(&mut s, "motor saturation [s, sum]", format!("{sat:.3}"));
    for (axis, t) in ["f", "tau1", "tau2", "tau3"].iter().zip(m.axis_saturated_s) {
        row(
            &mut s,
            &format!("axis saturation {axis} [s]"),
            format!("{t:.3}"),
        );
    }
    if m.maneuvers.len() > 1 {
        s.push_str(&format!("per maneuver: rho (2.75), {window} [rad]\n"));
        for x in &m.maneuvers {
            s.push_str(&format!("  #{:<3} {:.4}\n", x.index + 1, x.rho_rad));
        }
    }
    for w in &run.warnings {
        s.push_str(&format!("warning: {w}\n"));
    }
    s
}

/// The summary as JSON.
pub fn json(cfg: &RunConfig, run: &Run) -> Value {
    json!({
        "kind": "simulation",
        "title": cfg.title,
        "plant": cfg.plant.actuator.short_name(),
        "saturate": cfg.plant.saturate,
        "sensors": cfg.sensors.mode,
        "seed": cfg.seed,
        "exit": run.exit,
        "crash": run.crash,
        "metrics": run.metrics,
        "warnings": run.warnings,
    })
}

/// A flapping-wing run's summary as a plain-text table.
pub fn flapper_table(run: &aerobat_sim::flapping::FlapperRun) -> String {
    let m = &run.metrics;
    let cfg = &run.config;
    let mut s = String::new();
    s.push_str(&format!(
        "{} — {}, controller {}, physics {} Hz, seed {} (simulation)\n",
        if cfg.title.is_empty() {
            "flapping-wing run"
        } else {
            &cfg.title
        },
        run.vehicle.name,
        run.controller,
        run.physics_rate_hz,
        cfg.seed
    ));
    s.push_str(&format!("{:<44}{:>14}\n", "metric", "value"));
    let row = |s: &mut String, k: &str, v: String| s.push_str(&format!("{k:<44}{v:>14}\n"));
    row(&mut s, "exit", run.exit.status.clone());
    row(&mut s, "hold window [s]", format!("{:.2}", m.hold_s));
    for (i, axis) in ["n1", "n2", "n3 (altitude)"].iter().enumerate() {
        row(
            &mut s,
            &format!("position RMS error {axis} [m]"),
            format!("{:.4}", m.position_rms_m[i]),
        );
    }
    row(
        &mut s,
        "position RMS error |r - r_d| [m]",
        format!("{:.4}", m.position_rms_norm_m),
    );
    row(&mut s, "roll peak [deg]", format!("{:.2}", m.roll_peak_deg));
    row(
        &mut s,
        "pitch peak [deg]",
        format!("{:.2}", m.pitch_peak_deg),
    );
    row(&mut s, "tilt RMS [deg]", format!("{:.2}", m.tilt_rms_deg));
    row(
        &mut s,
        "pitch at the flapping frequency [deg]",
        format!("{:.2}", m.flapping_pitch_amplitude_deg),
    );
    row(
        &mut s,
        "drive saturated (any channel) [s]",
        format!("{:.3}", m.any_saturation_s),
    );
    row(&mut s, "yaw drift [deg]", format!("{:.2}", m.yaw_drift_deg));
    row(
        &mut s,
        "max altitude [m]",
        format!("{:.3}", m.max_altitude_m),
    );
    for f in &m.flips {
        row(
            &mut s,
            &format!("flip (segment {}) turned [rad]", f.segment),
            format!("{:.3} / {:.3}", f.achieved_angle_rad, f.target_angle_rad),
        );
        row(&mut s, "flip recovered", f.recovered.to_string());
    }
    s.push_str(&format!(
        "feasibility (estimate): {}\n",
        run.feasibility
            .first_failure
            .as_deref()
            .unwrap_or("every check passes")
    ));
    s.push_str(&format!("{}\n", run.exit.reason));
    s
}

/// A flapping-wing run's summary as JSON (every figure a simulation result,
/// the feasibility an estimate).
pub fn flapper_json(run: &aerobat_sim::flapping::FlapperRun) -> Value {
    json!({
        "kind": "simulation",
        "title": run.config.title,
        "vehicle": run.vehicle.id,
        "controller": run.controller,
        "physics_rate_hz": run.physics_rate_hz,
        "seed": run.config.seed,
        "exit": run.exit,
        "metrics": run.metrics,
        "feasibility": run.feasibility,
    })
}
