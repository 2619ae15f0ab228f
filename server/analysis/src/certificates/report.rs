//! What a certificate request asks ([`CertifyOptions`]) and what it answers
//! ([`CertifyReport`], one [`SegmentCertificate`] per sub-rotation, the
//! chained [`Envelope`]): the shapes of `aerobat certify --summary json` and
//! `POST /api/certify`.

use aerobat_lmi::{Certificate, HullCheck};
use aerobat_sim::{FieldError, FieldResult};
use serde::Serialize;

/// Always `"bound"`: computed guarantees, not simulations.
pub const KIND: &str = "bound";

/// Legend of the drawn bounds.
pub const LEGEND: &str = "bound (Prop. 2.5)";

/// Largest fixed γ accepted, 1/s (Table 3.1 spans 110 to 230).
pub const MAX_GAMMA_PER_S: f64 = 1e5;

/// Most envelope samples per answer.
pub const MAX_SAMPLES: usize = 5000;

/// Initial conditions, window and sampling of the bounds.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CertifyOptions {
    /// `|e_ω(t0)|`, rad/s (field `e0_rad_s`).
    pub e_omega0_rad_s: f64,
    /// `Θ(t0)`, rad (field `theta0_rad`).
    pub theta0_rad: f64,
    /// Start of the bounds from the run start, s (field `t0_s`); default the
    /// first maneuver's start. Must lie in a maneuver window (maneuver + DR-1).
    pub t0_s: Option<f64>,
    /// Window from `t0`, s (field `horizon_s`); default to the end of that
    /// maneuver's DR-1 phase, while the aerobatic controller flies.
    pub horizon_s: Option<f64>,
    /// Envelope samples (field `samples`).
    pub samples: usize,
    /// Threads the certificate SDPs of one call may use (the calling one
    /// included); 1 where the caller already runs calls in parallel (a
    /// region map).
    pub sdp_threads: usize,
    /// The rescaling γ of the filter state, 1/s (field `gamma_per_s`):
    /// `None` takes the best certificate over the Table 3.1 values
    /// ([`gamma_values`](super::gamma_values)); a value certifies at that γ only.
    pub gamma_per_s: Option<f64>,
}

impl Default for CertifyOptions {
    fn default() -> Self {
        CertifyOptions {
            e_omega0_rad_s: 1.0,
            theta0_rad: 0.0,
            t0_s: None,
            horizon_s: None,
            samples: 200,
            sdp_threads: 2,
            gamma_per_s: None,
        }
    }
}

impl CertifyOptions {
    /// Checks the options; `e0_field` names `e_omega0_rad_s` (the CLI calls it `e0`).
    pub fn validate(&self, e0_field: &str) -> FieldResult<()> {
        aerobat_sim::check_range(e0_field, self.e_omega0_rad_s, 0.0, 100.0, "rad/s")?;
        aerobat_sim::check_range(
            "theta0_rad",
            self.theta0_rad,
            0.0,
            std::f64::consts::PI,
            "rad",
        )?;
        if let Some(g) = self.gamma_per_s {
            aerobat_sim::check_positive("gamma_per_s", g, MAX_GAMMA_PER_S, "1/s")?;
        }
        if !(2..=MAX_SAMPLES).contains(&self.samples) {
            return Err(FieldError::new(
                "samples",
                self.samples,
                format!("2 to {MAX_SAMPLES}"),
            ));
        }
        Ok(())
    }
}

/// The certificate (or check) of one sub-rotation.
#[derive(Debug, Clone, Serialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct SegmentCertificate {
    pub segment: usize,
    /// Unit flip axis in B.
    pub axis: [f64; 3],
    pub omega_max_rad_s: f64,
    /// Start relative to the maneuver start, s.
    pub start_s: f64,
    /// Duration covered by this sub-rotation's bounds (the last one includes DR-1), s.
    pub horizon_s: f64,
    pub certified: bool,
    /// γ of the best certificate, 1/s (linear).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub gamma_per_s: Option<f64>,
    /// The Proposition 2.5 certificate (linear): `rhos`, `decay_rate_per_s`,
    /// `overshoot`, `P_z`, `B_z`, `B_e`, `verification`, `diagnosis`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub certificate: Option<Certificate>,
    /// (3.2) over this sub-rotation from `|e_ω| = e0_rad_s`, rad (linear, certified).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rho_bound_rad: Option<f64>,
    /// (2.72) at the end of this sub-rotation from `Θ = theta0_rad`, rad (linear, certified).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub attitude_bound_rad: Option<f64>,
    /// The hull check (4.26)–(4.27) or (5.40): both vertices' eigenvalue ranges.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub hull: Option<HullCheck>,
    /// The diagonal `Q1` used by the hull check.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub q1: Option<[f64; 3]>,
    /// The failing (linear: binding) block, or the hull vertex with the smaller margin.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub binding_block: Option<String>,
    /// Linear, not certified: the diagnosis margin `t` (dimensionless, > 0 iff feasible).
    /// Hull checks: `λ_min/|λ_max|` at the worse vertex (> 0 iff positive definite).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub margin: Option<f64>,
}

/// Sampled bounds over the maneuver window, on the run's time axis.
#[derive(Debug, Clone, Serialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct Envelope {
    /// `"bound (Prop. 2.5)"`.
    pub label: String,
    /// Time from the run start, s (from `t0`).
    pub t_s: Vec<f64>,
    /// (2.63), chained across sub-rotations, rad/s.
    pub e_omega_bound_rad_s: Vec<f64>,
    /// (2.72), chained across sub-rotations, rad.
    pub attitude_bound_rad: Vec<f64>,
}

/// The certificates of a configuration.
#[derive(Debug, Clone, Serialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct CertifyReport {
    /// Always `"bound"`.
    pub kind: String,
    /// `controller.kind` of the configuration.
    pub controller: String,
    /// `proposition_2_5`, `hull_4_26_4_27`, `hull_5_40`, or null (no certificate).
    pub method: Option<String>,
    /// Every sub-rotation certified; null when the controller has no certificate.
    pub certified: Option<bool>,
    /// Why there is no certificate (`certified: null`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub reason: Option<String>,
    pub e_omega0_rad_s: f64,
    pub theta0_rad: f64,
    /// Start of the maneuver whose window holds `t0`, from the run start, s.
    pub maneuver_start_s: f64,
    /// Which maneuver of the series (0-based) the bounds cover.
    pub maneuver_index: usize,
    /// Start of the bounds (`t0`), from the run start, s.
    pub t0_s: f64,
    /// Window of the bounds from t0, s.
    pub horizon_s: f64,
    /// The sub-rotation that decides the answer (smallest decay or margin, or the first failure).
    pub worst_segment: Option<usize>,
    /// Smallest guaranteed decay rate `ρ3/(2ρ2)` over the sub-rotations, 1/s (linear, certified).
    pub decay_rate_per_s: Option<f64>,
    /// Largest overshoot `√(ρ2/ρ1)`, (linear, certified).
    pub overshoot: Option<f64>,
    /// (3.2) over the window, chained, rad (linear, certified).
    pub rho_bound_rad: Option<f64>,
    /// (2.72) at the end of the window, chained, rad (linear, certified).
    pub attitude_bound_rad: Option<f64>,
    /// The failing block of the worst sub-rotation (or its binding hull vertex).
    pub binding_block: Option<String>,
    /// Its margin (see `SegmentCertificate.margin`).
    pub margin: Option<f64>,
    pub segments: Vec<SegmentCertificate>,
    /// Sampled bounds, when every sub-rotation is certified (linear).
    pub envelope: Option<Envelope>,
}
