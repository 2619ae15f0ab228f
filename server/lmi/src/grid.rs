//! Grid files: the discretised `(k_I, λ, γ)` space of Chapter 3 step (i)
//! (Table 3.1) plus everything else a sweep needs (plant, constants of (3.8),
//! bound settings), read from TOML and validated with errors that name the
//! field and its allowed range.

use crate::certificate::BoundsQuery;
use crate::error::{LmiError, LmiResult};
use crate::optimizer::{GainPoint, Plant, SubproblemSettings};
use serde::{Deserialize, Serialize};

/// An evenly spaced range `start, start + step, …, stop` (inclusive), or an
/// explicit list of values.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(untagged)]
pub enum Axis {
    /// `start ≤ stop`, `step > 0`, `stop − start` a whole number of steps.
    Range {
        /// First value.
        start: f64,
        /// Last value (inclusive).
        stop: f64,
        /// Spacing.
        step: f64,
    },
    /// Explicit values, strictly increasing.
    Values {
        /// The values.
        values: Vec<f64>,
    },
}

/// Largest number of points on one axis.
pub const MAX_AXIS_POINTS: usize = 100_000;

impl Axis {
    /// The points of the axis, validated: all inside `(lo, hi]`.
    pub fn points(&self, field: &'static str, lo: f64, hi: f64) -> LmiResult<Vec<f64>> {
        let bad = |reason: String| Err(LmiError::BadInput { field, reason });
        let pts = match self {
            Axis::Range { start, stop, step } => {
                if !(step.is_finite() && *step > 0.0) {
                    return bad(format!("step must be > 0, got {step}"));
                }
                if !(start.is_finite() && stop.is_finite() && start <= stop) {
                    return bad(format!("need finite start ≤ stop, got {start} and {stop}"));
                }
                let n = ((stop - start) / step).round();
                if n + 1.0 > MAX_AXIS_POINTS as f64 {
                    return bad(format!("at most {MAX_AXIS_POINTS} points"));
                }
                let n = n as usize;
                let last = start + n as f64 * step;
                if (last - stop).abs() > 1e-9 * stop.abs().max(step.abs()) {
                    return bad(format!(
                        "stop {stop} is not start {start} plus a whole number of steps {step}"
                    ));
                }
                (0..=n)
                    .map(|i| {
                        if i == n {
                            *stop
                        } else {
                            round12(start + i as f64 * step)
                        }
                    })
                    .collect()
            }
            Axis::Values { values } => {
                if values.is_empty() || values.len() > MAX_AXIS_POINTS {
                    return bad(format!("need 1 to {MAX_AXIS_POINTS} values"));
                }
                if values
                    .windows(2)
                    .any(|w| w[0].partial_cmp(&w[1]) != Some(std::cmp::Ordering::Less))
                {
                    return bad("values must be strictly increasing".into());
                }
                values.clone()
            }
        };
        if let Some(v) = pts
            .iter()
            .find(|v| !(v.is_finite() && **v > lo && **v <= hi))
        {
            return bad(format!("value {v} outside the allowed range ({lo}, {hi}]"));
        }
        Ok(pts)
    }
}

/// The swept axes: `k_I` (each of the three components over the same axis),
/// `λ`, `γ`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct GridAxes {
    /// `k_I,i`, N·m·s²/rad (kg·m²), each component.
    pub k_i: Axis,
    /// `λ`, 1/s.
    pub lambda_per_s: Axis,
    /// `γ`, 1/s.
    pub gamma_per_s: Axis,
}

/// Settings for the bounds written per point.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct BoundsSettings {
    /// `|e_ω(t0)|` used for `ρ_bound` (3.2), rad/s.
    pub e_omega0_rad_s: f64,
    /// `t_f − t0` of the maneuver, s.
    pub horizon_s: f64,
}

/// Vehicle data the constants of (3.8) were derived from (informational;
/// [`VehicleInfo::roll_pitch_torque_max_n_m`] recomputes `τ_max`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct VehicleInfo {
    /// Mass, kg.
    pub mass_kg: f64,
    /// Maximum thrust over weight.
    pub thrust_to_weight: f64,
    /// Moment arm of each rotor about the roll and pitch axes, m.
    pub arm_moment_m: f64,
    /// Gravity, m/s².
    pub gravity_m_s2: f64,
    /// Collective thrust during the maneuver as a fraction of the maximum.
    pub maneuver_thrust_fraction: f64,
}

impl VehicleInfo {
    /// Largest roll/pitch torque with the collective at
    /// `maneuver_thrust_fraction`: each rotor can move by
    /// `min(f, 1 − f)·T_max` with `T_max = (T/W)·m·g/4`, four rotors, moment
    /// arm `d`: `4·min(f, 1 − f)·T_max·d`, N·m.
    pub fn roll_pitch_torque_max_n_m(&self) -> f64 {
        let t_max = self.thrust_to_weight * self.mass_kg * self.gravity_m_s2 / 4.0;
        let f = self.maneuver_thrust_fraction;
        4.0 * f.min(1.0 - f) * t_max * self.arm_moment_m
    }
}

/// A grid file, as written.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct GridFile {
    /// Short name.
    pub name: String,
    /// Free text: where the numbers come from.
    #[serde(default)]
    pub description: String,
    /// The swept axes.
    pub grid: GridAxes,
    /// Vehicle inertia and maneuver axis.
    pub plant: Plant,
    /// Where `τ_max` comes from (optional, informational).
    #[serde(default)]
    pub vehicle: Option<VehicleInfo>,
    /// Constants of (3.8).
    pub subproblem: SubproblemSettings,
    /// Bound settings.
    pub bounds: BoundsSettings,
}

/// A validated grid, ready to enumerate.
#[derive(Debug, Clone, PartialEq)]
pub struct Grid {
    /// The file it came from.
    pub file: GridFile,
    /// `k_I` values (each component).
    pub k_i: Vec<f64>,
    /// `λ` values.
    pub lambda: Vec<f64>,
    /// `γ` values.
    pub gamma: Vec<f64>,
}

/// Where a grid point sits on each axis (indices into the axis values).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct GridCoords {
    /// Indices of the three `k_I` components.
    pub k_i: [usize; 3],
    /// Index of `λ`.
    pub lambda: usize,
    /// Index of `γ`.
    pub gamma: usize,
}

impl Grid {
    /// Parses and validates TOML text.
    pub fn from_toml_str(text: &str) -> LmiResult<Self> {
        let file: GridFile =
            toml::from_str(text).map_err(|e| LmiError::GridParse(e.to_string()))?;
        Self::new(file)
    }

    /// Reads, parses and validates a grid file.
    pub fn from_path(path: &std::path::Path) -> LmiResult<Self> {
        let text = std::fs::read_to_string(path).map_err(|source| LmiError::Io {
            path: path.display().to_string(),
            source,
        })?;
        Self::from_toml_str(&text)
    }

    /// Validates a parsed file.
    pub fn new(file: GridFile) -> LmiResult<Self> {
        let k_i = file.grid.k_i.points("grid.k_i", 0.0, 1e-2)?;
        let lambda = file
            .grid
            .lambda_per_s
            .points("grid.lambda_per_s", 0.0, 1e5)?;
        let gamma = file.grid.gamma_per_s.points("grid.gamma_per_s", 0.0, 1e6)?;
        let total = (k_i.len() as u128).pow(3) * lambda.len() as u128 * gamma.len() as u128;
        if total > u64::MAX as u128 / 2 {
            return Err(LmiError::BadInput {
                field: "grid",
                reason: "too many points".into(),
            });
        }
        let p = &file.plant;
        for (i, j) in p.inertia_kg_m2.iter().enumerate() {
            if !(j.is_finite() && *j > 0.0 && *j < 1e3) {
                return Err(LmiError::BadInput {
                    field: "plant.inertia_kg_m2",
                    reason: format!("axis {i}: {j} outside (0, 1e3) kg·m²"),
                });
            }
        }
        crate::model::unit_axis(p.flip_axis).map_err(|_| LmiError::BadInput {
            field: "plant.flip_axis",
            reason: "must be a finite nonzero vector".into(),
        })?;
        if !(p.omega_min_rad_s.is_finite()
            && p.omega_min_rad_s <= file.subproblem.omega_max_hi_rad_s)
        {
            return Err(LmiError::BadInput {
                field: "plant.omega_min_rad_s",
                reason: "must be finite and ≤ subproblem.omega_max_hi_rad_s".into(),
            });
        }
        file.subproblem.validate().map_err(|e| match e {
            LmiError::BadInput { field, reason } => LmiError::BadInput {
                field: subproblem_field(field),
                reason,
            },
            other => other,
        })?;
        let b = &file.bounds;
        if !(b.e_omega0_rad_s.is_finite() && b.e_omega0_rad_s >= 0.0) {
            return Err(LmiError::BadInput {
                field: "bounds.e_omega0_rad_s",
                reason: "must be ≥ 0".into(),
            });
        }
        if !(b.horizon_s.is_finite() && b.horizon_s > 0.0) {
            return Err(LmiError::BadInput {
                field: "bounds.horizon_s",
                reason: "must be > 0 s".into(),
            });
        }
        Ok(Self {
            file,
            k_i,
            lambda,
            gamma,
        })
    }

    /// Number of grid points.
    pub fn len(&self) -> u64 {
        (self.k_i.len() as u64).pow(3) * self.lambda.len() as u64 * self.gamma.len() as u64
    }

    /// Never true for a validated grid (every axis has a point).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Axis indices of point `index` (`γ` fastest, then `λ`, then `k_I,3`,
    /// `k_I,2`, `k_I,1`).
    pub fn coords(&self, index: u64) -> GridCoords {
        let (nk, nl, ng) = (
            self.k_i.len() as u64,
            self.lambda.len() as u64,
            self.gamma.len() as u64,
        );
        let mut r = index;
        let gamma = (r % ng) as usize;
        r /= ng;
        let lambda = (r % nl) as usize;
        r /= nl;
        let k3 = (r % nk) as usize;
        r /= nk;
        let k2 = (r % nk) as usize;
        r /= nk;
        let k1 = (r % nk) as usize;
        GridCoords {
            k_i: [k1, k2, k3],
            lambda,
            gamma,
        }
    }

    /// Index step between two points that differ only by one step of
    /// `k_I,axis` (see [`Grid::coords`] for the order).
    pub fn k_i_stride(&self, axis: usize) -> u64 {
        let (nk, nl, ng) = (
            self.k_i.len() as u64,
            self.lambda.len() as u64,
            self.gamma.len() as u64,
        );
        ng * nl * nk.pow(2 - axis.min(2) as u32)
    }

    /// The gains of point `index`.
    pub fn point(&self, index: u64) -> GainPoint {
        let c = self.coords(index);
        GainPoint {
            k_i: c.k_i.map(|i| self.k_i[i]),
            lambda_per_s: self.lambda[c.lambda],
            gamma_per_s: self.gamma[c.gamma],
        }
    }

    /// Which axes of point `index` are at the first or last value of their
    /// range, e.g. `["k_i_1=min", "gamma_per_s=max"]`. Empty when interior.
    pub fn edges(&self, index: u64) -> Vec<String> {
        let c = self.coords(index);
        let mut out = Vec::new();
        let mut side = |name: &str, i: usize, n: usize| {
            if n > 1 && i == 0 {
                out.push(format!("{name}=min"));
            } else if n > 1 && i + 1 == n {
                out.push(format!("{name}=max"));
            }
        };
        for (k, &i) in c.k_i.iter().enumerate() {
            side(["k_i_1", "k_i_2", "k_i_3"][k], i, self.k_i.len());
        }
        side("lambda_per_s", c.lambda, self.lambda.len());
        side("gamma_per_s", c.gamma, self.gamma.len());
        out
    }

    /// [`Grid::edges`] of point `index`, each with the index of its inward
    /// neighbour along that axis (one step off the edge).
    pub fn edges_inward(&self, index: u64) -> Vec<(String, u64)> {
        let c = self.coords(index);
        let ng = self.gamma.len() as u64;
        let mut out = Vec::new();
        let mut side = |name: &str, i: usize, n: usize, stride: u64| {
            if n > 1 && i == 0 {
                out.push((format!("{name}=min"), index + stride));
            } else if n > 1 && i + 1 == n {
                out.push((format!("{name}=max"), index - stride));
            }
        };
        for (k, &i) in c.k_i.iter().enumerate() {
            side(
                ["k_i_1", "k_i_2", "k_i_3"][k],
                i,
                self.k_i.len(),
                self.k_i_stride(k),
            );
        }
        side("lambda_per_s", c.lambda, self.lambda.len(), ng);
        side("gamma_per_s", c.gamma, self.gamma.len(), 1);
        out
    }

    /// The bound query of the grid's bound settings (`Θ(t0) = 0`).
    pub fn bounds_query(&self) -> BoundsQuery {
        BoundsQuery {
            e_omega0_rad_s: self.file.bounds.e_omega0_rad_s,
            theta0_rad: 0.0,
            horizon_s: self.file.bounds.horizon_s,
        }
    }

    /// A fingerprint of everything that determines the rows (FNV-1a of the
    /// canonical JSON of the file), written into the output so a resumed
    /// sweep can refuse output from another grid.
    pub fn fingerprint(&self) -> String {
        let json = serde_json::to_string(&self.file).unwrap_or_default();
        let mut h: u64 = 0xcbf2_9ce4_8422_2325;
        for b in json.bytes() {
            h ^= u64::from(b);
            h = h.wrapping_mul(0x0100_0000_01b3);
        }
        format!("{h:016x}")
    }
}

fn subproblem_field(field: &'static str) -> &'static str {
    match field {
        "gamma0_s" => "subproblem.gamma0_s",
        "b_s" => "subproblem.b_s",
        "k_p_min" => "subproblem.k_p_min",
        "tau_max_n_m" => "subproblem.tau_max_n_m",
        "omega_max_lo_rad_s" => "subproblem.omega_max_lo_rad_s",
        "e_omega_max_rad_s" => "subproblem.e_omega_max_rad_s",
        "e_alpha_max_rad_s2" => "subproblem.e_alpha_max_rad_s2",
        "rho3_min_kg_m2_s" => "subproblem.rho3_min_kg_m2_s",
        other => other,
    }
}

/// Rounds to 12 significant digits, so that `8e-6 + 10·4e-6` is `4.8e-5`
/// and not `4.7999999999999994e-5` (grid values are decimal by intent).
fn round12(x: f64) -> f64 {
    format!("{x:.11e}").parse().unwrap_or(x)
}
