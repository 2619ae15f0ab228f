//! `aerobat certify <preset> [--summary table|json]`: the Proposition 2.5
//! certificate (aerobat-lmi) of a preset's linear-controller gains, for
//! every sub-rotation of its maneuver, with the bounds (2.63), (2.72) and
//! (3.2). These numbers are **bounds**, not simulations.
//!
//! γ (the rescaling K = (γJ)⁻¹ of the filter state) is an analysis freedom,
//! not a gain: the best certificate over the Table 3.1 values γ = 110…230 s⁻¹
//! (step 10) is reported, with the γ that gave it.

use std::path::PathBuf;

use aerobat_lmi::{BoundsQuery, Certificate, CertificateInput, CertifySettings, certify};
use aerobat_sim::controller::{ControllerConfig, LinearGains};
use aerobat_sim::{FieldError, RunConfig};
use serde::Serialize;

use crate::cli::{CliError, SummaryArg, load_config};

#[derive(Debug, clap::Args)]
pub struct CertifyArgs {
    /// Run configuration (preset) file with a linear controller (or none: defaults).
    pub preset: PathBuf,
    /// |e_ω(t0)| for the bounds, rad/s.
    #[arg(long, default_value_t = 1.0)]
    pub e0: f64,
    #[arg(long, value_enum, default_value = "table")]
    pub summary: SummaryArg,
}

/// The certificate of one sub-rotation.
#[derive(Debug, Clone, Serialize)]
pub struct SegmentCertificate {
    pub segment: usize,
    pub axis: [f64; 3],
    pub omega_max_rad_s: f64,
    pub gamma_per_s: f64,
    pub horizon_s: f64,
    pub certificate: Certificate,
    pub rho_bound_rad: Option<f64>,
    pub attitude_bound_rad: Option<f64>,
}

/// The certificates of a preset.
#[derive(Debug, Clone, Serialize)]
pub struct PresetCertificate {
    /// Always `"bound"`: computed guarantees, not simulations.
    pub kind: &'static str,
    pub certified: bool,
    pub e_omega0_rad_s: f64,
    pub segments: Vec<SegmentCertificate>,
}

/// The Table 3.1 values of γ.
pub fn gamma_values() -> impl Iterator<Item = f64> {
    (0..13).map(|k| 110.0 + 10.0 * f64::from(k))
}

/// Certifies every sub-rotation of `cfg`'s maneuver for its linear gains.
pub fn certify_config(cfg: &RunConfig, e0: f64) -> Result<PresetCertificate, CliError> {
    if !(e0.is_finite() && (0.0..=100.0).contains(&e0)) {
        return Err(FieldError::new("e0", e0, "0 to 100 rad/s").into());
    }
    let r = cfg.resolve()?;
    let gains: LinearGains = match &r.controller {
        ControllerConfig::Linear(g) => g.clone(),
        other => {
            return Err(CliError::Input(format!(
                "controller.kind: {:?} has no Proposition 2.5 certificate (allowed: linear)",
                other.kind()
            )));
        }
    };
    let plan = cfg.maneuver.plan()?;
    let mut segments = Vec::new();
    for (i, s) in plan.segments.iter().enumerate() {
        let horizon = s.profile.duration()
            + if i + 1 == plan.segments.len() {
                cfg.flight.dr1_s
            } else {
                0.0
            };
        let mut best: Option<(f64, Certificate)> = None;
        for gamma in gamma_values() {
            let input = CertificateInput {
                inertia_kg_m2: r.vehicle.inertia_kg_m2,
                flip_axis: s.axis,
                k_p: gains.kp,
                k_i: gains.ki,
                lambda_per_s: gains.lambda,
                gamma_per_s: gamma,
                omega_max_rad_s: s.profile.omega_max,
                omega_min_rad_s: 0.0,
            };
            let c = certify(&input, &CertifySettings::default())
                .map_err(|e| CliError::Input(e.to_string()))?;
            let better = match &best {
                None => true,
                Some((_, b)) => match (c.certified, b.certified) {
                    (true, false) => true,
                    (true, true) => {
                        c.decay_rate_per_s.unwrap_or(0.0) > b.decay_rate_per_s.unwrap_or(0.0)
                    }
                    (false, false) => {
                        let m = |x: &Certificate| {
                            x.diagnosis.as_ref().map_or(f64::NEG_INFINITY, |d| d.margin)
                        };
                        m(&c) > m(b)
                    }
                    (false, true) => false,
                },
            };
            if better {
                best = Some((gamma, c));
            }
        }
        let Some((gamma, certificate)) = best else {
            continue;
        };
        let q = BoundsQuery {
            e_omega0_rad_s: e0,
            theta0_rad: 0.0,
            horizon_s: horizon,
        };
        let bounds = certificate.bounds(&q);
        segments.push(SegmentCertificate {
            segment: i,
            axis: s.axis,
            omega_max_rad_s: s.profile.omega_max,
            gamma_per_s: gamma,
            horizon_s: horizon,
            rho_bound_rad: bounds.map(|b| b.rho_bound_rad),
            attitude_bound_rad: bounds.map(|b| b.attitude_bound_rad),
            certificate,
        });
    }
    Ok(PresetCertificate {
        kind: "bound",
        certified: segments.iter().all(|s| s.certificate.certified),
        e_omega0_rad_s: e0,
        segments,
    })
}

pub fn run(a: &CertifyArgs) -> Result<(), CliError> {
    let cfg = load_config(&a.preset)?;
    let pc = certify_config(&cfg, a.e0)?;
    match a.summary {
        SummaryArg::Json => println!(
            "{}",
            serde_json::to_string_pretty(&pc).map_err(|e| CliError::Failure(e.to_string()))?
        ),
        SummaryArg::Table => {
            println!(
                "Proposition 2.5 certificate (bounds, not simulations); |e_ω(t0)| = {} rad/s",
                pc.e_omega0_rad_s
            );
            for s in &pc.segments {
                let c = &s.certificate;
                if c.certified {
                    let r = c.rhos.expect("a certified certificate has its rhos");
                    println!(
                        "segment {} axis {:?} ω_max {:.1} rad/s: CERTIFIED (γ = {} 1/s) decay {:.2} 1/s, overshoot {:.3}, ρ1 {:.3e} ρ2 {:.3e} ρ3 {:.3e}, ρ_bound (3.2) {:.4} rad, Θ bound (2.72) {:.2} deg over {:.3} s",
                        s.segment,
                        s.axis,
                        s.omega_max_rad_s,
                        s.gamma_per_s,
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
                    println!(
                        "segment {} axis {:?}: NOT CERTIFIED — the {block} block fails by margin {margin:.3e} (solver: {})",
                        s.segment, s.axis, c.solver_status
                    );
                }
            }
            println!(
                "overall: {}",
                if pc.certified {
                    "certified"
                } else {
                    "not certified"
                }
            );
        }
    }
    Ok(())
}
