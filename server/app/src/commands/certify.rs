//! `aerobat certify <preset> [--summary table|json]`: the Proposition 2.5
//! certificate (aerobat-lmi) of a preset's linear-controller gains, for
//! every sub-rotation of its maneuver, with the bounds (2.63), (2.72) and
//! (3.2). These numbers are **bounds**, not simulations. The mapping from a
//! configuration to its certificates is [`aerobat_analysis::certificates`],
//! shared with `POST /api/certify`.

use std::path::PathBuf;

use aerobat_sim::RunConfig;
use aerobat_sim::control::ControllerConfig;

use aerobat_analysis::certificates::{CertifyOptions, CertifyReport, certify_run};

use super::{CliError, SummaryArg, load_config};

#[derive(Debug, clap::Args)]
pub struct CertifyArgs {
    /// Run configuration (preset) file with a linear controller (or none: defaults).
    pub preset: PathBuf,
    /// |e_ω(t0)| for the bounds, rad/s.
    #[arg(long, default_value_t = 1.0)]
    pub e0: f64,
    /// Certify at this γ only, 1/s (default: the best over the Table 3.1
    /// values 110 to 230, as a region map's `--gamma best`).
    #[arg(long)]
    pub gamma: Option<f64>,
    #[arg(long, value_enum, default_value = "table")]
    pub summary: SummaryArg,
}

/// Certifies every sub-rotation of `cfg`'s maneuver for its linear gains.
pub fn certify_config(
    cfg: &RunConfig,
    e0: f64,
    gamma_per_s: Option<f64>,
) -> Result<CertifyReport, CliError> {
    let opts = CertifyOptions {
        e_omega0_rad_s: e0,
        gamma_per_s,
        ..CertifyOptions::default()
    };
    opts.validate("e0")?;
    let r = cfg.resolve()?;
    if !matches!(r.controller, ControllerConfig::Linear(_)) {
        return Err(CliError::Input(format!(
            "controller.kind: {:?} has no Proposition 2.5 certificate (allowed: linear)",
            r.controller.kind()
        )));
    }
    Ok(certify_run(&r, &opts, "e0")?)
}

pub fn run(a: &CertifyArgs) -> Result<(), CliError> {
    let cfg = load_config(&a.preset)?;
    let pc = certify_config(&cfg, a.e0, a.gamma)?;
    match a.summary {
        SummaryArg::Json => outln!(
            "{}",
            serde_json::to_string_pretty(&pc).map_err(|e| CliError::Failure(e.to_string()))?
        ),
        SummaryArg::Table => {
            outln!(
                "Proposition 2.5 certificate (bounds, not simulations); |e_ω(t0)| = {} rad/s",
                pc.e_omega0_rad_s
            );
            for s in &pc.segments {
                let Some(c) = &s.certificate else { continue };
                if c.certified {
                    let r = c.rhos.expect("a certified certificate has its rhos");
                    outln!(
                        "segment {} axis {:?} ω_max {:.1} rad/s: CERTIFIED (γ = {} 1/s) decay {:.2} 1/s, overshoot {:.3}, ρ1 {:.3e} ρ2 {:.3e} ρ3 {:.3e}, ρ_bound (3.2) {:.4} rad, Θ bound (2.72) {:.2} deg over {:.3} s",
                        s.segment,
                        s.axis,
                        s.omega_max_rad_s,
                        s.gamma_per_s.unwrap_or(f64::NAN),
                        c.decay_rate_per_s.unwrap_or(0.0),
                        c.overshoot.unwrap_or(0.0),
                        r.rho1,
                        r.rho2,
                        r.rho3,
                        s.rho_bound_rad.unwrap_or(f64::NAN),
                        s.attitude_bound_rad.unwrap_or(f64::NAN).to_degrees(),
                        s.horizon_s
                    );
                } else {
                    let (margin, block) = c
                        .diagnosis
                        .as_ref()
                        .map_or((f64::NAN, "?".to_string()), |d| {
                            (d.margin, d.binding_block.clone())
                        });
                    outln!(
                        "segment {} axis {:?}: NOT CERTIFIED — the {block} block fails by margin {margin:.3e} (solver: {})",
                        s.segment,
                        s.axis,
                        c.solver_status
                    );
                }
            }
            outln!(
                "overall: {}",
                if pc.certified == Some(true) {
                    "certified"
                } else {
                    "not certified"
                }
            );
        }
    }
    Ok(())
}
