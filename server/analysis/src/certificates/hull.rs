//! The hull checks of the adaptive designs: (4.26)–(4.27) of `G(t) ≻ 0`
//! for backstepping, adaptive (4.31)–(4.46) and Lyapunov-adaptive
//! (5.15)–(5.27, also (5.17)) with the best diagonal `Q1` (closed form,
//! docs/lmi.md), and `H(t) ≻ 0` of (5.40) for the modular design
//! (5.34)–(5.48) with that `Q1` and the controller's `q3`, `K4`.

use aerobat_lmi::{
    BacksteppingInput, ModularWeights, best_q1, certify_backstepping, check_modular,
};
use aerobat_sim::maneuver::ManeuverPlan;
use aerobat_sim::{FieldResult, ResolvedConfig};

use super::{CertifyReport, SegmentCertificate, lmi_error};

/// The gains a hull check reads: `K1`, `K2`, `λ` and, for the modular
/// design, its weights `q3`, `K4`.
#[derive(Debug, Clone)]
pub struct HullGains {
    pub k1: [f64; 3],
    pub k2: [f64; 3],
    pub lambda: f64,
    pub modular: Option<ModularWeights>,
}

impl HullGains {
    pub fn new(k1: [f64; 3], k2: [f64; 3], lambda: f64, modular: Option<ModularWeights>) -> Self {
        HullGains {
            k1,
            k2,
            lambda,
            modular,
        }
    }
}

/// Checks every sub-rotation of `plan` and fills `report` (method, segments,
/// worst segment, binding vertex, margin, certified).
pub(super) fn check_hulls(
    r: &ResolvedConfig,
    gains: &HullGains,
    plan: &ManeuverPlan,
    horizons: &[f64],
    report: &mut CertifyReport,
) -> FieldResult<()> {
    let HullGains {
        k1,
        k2,
        lambda,
        modular,
    } = gains;
    report.method = Some(
        if modular.is_some() {
            "hull_5_40"
        } else {
            "hull_4_26_4_27"
        }
        .into(),
    );
    let names: [&str; 2] = if modular.is_some() {
        ["H(ω_min) (5.40)", "H(ω_max) (5.40)"]
    } else {
        ["G(ω_min) (4.26)", "G(ω_max) (4.27)"]
    };
    for (i, s) in plan.segments.iter().enumerate() {
        let mut inp = BacksteppingInput {
            inertia_kg_m2: r.vehicle.inertia_kg_m2,
            flip_axis: s.axis,
            k1: *k1,
            k2: *k2,
            q1: [1.0; 3],
            lambda_per_s: *lambda,
            omega_max_rad_s: s.profile.omega_max,
            omega_min_rad_s: 0.0,
        };
        let (q1, hull) = match modular {
            None => certify_backstepping(&inp).map_err(lmi_error)?,
            Some(mw) => {
                inp.q1 = best_q1(&inp);
                (inp.q1, check_modular(&inp, mw).map_err(lmi_error)?)
            }
        };
        let rel = hull
            .vertices
            .map(|v| v.min_eig / v.max_eig.abs().max(f64::MIN_POSITIVE));
        let k = usize::from(rel[1] < rel[0]);
        let binding = hull
            .detail
            .clone()
            .filter(|d| d.contains("must be"))
            .unwrap_or_else(|| names[k].to_string());
        report.segments.push(SegmentCertificate {
            segment: i,
            axis: s.axis,
            omega_max_rad_s: s.profile.omega_max,
            start_s: s.start_s,
            horizon_s: horizons[i],
            certified: hull.certified,
            gamma_per_s: None,
            certificate: None,
            rho_bound_rad: None,
            attitude_bound_rad: None,
            q1: Some(q1),
            binding_block: Some(binding),
            margin: Some(rel[k]),
            hull: Some(hull),
        });
    }
    let worst = report
        .segments
        .iter()
        .min_by(|a, b| a.margin.unwrap_or(0.0).total_cmp(&b.margin.unwrap_or(0.0)));
    if let Some(w) = worst {
        report.worst_segment = Some(w.segment);
        report.binding_block = w.binding_block.clone();
        report.margin = w.margin;
    }
    report.certified = Some(report.segments.iter().all(|s| s.certified));
    Ok(())
}
