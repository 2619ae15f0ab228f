//! `CompactRun`: a run downsampled to what a plot can show, column by column
//! as named by `Telemetry::columns()`. Downsampling keeps the first and last
//! samples, every phase boundary, and in each window the samples with the
//! smallest and largest |e_ω|, so peaks survive. Columns other than `t_s` go
//! out as `f32` (plots need no more) and flags as integers.
//!
//! The controller's internal signals (`Run.internals`, recorded at the
//! telemetry rate during the aerobatic phases) go along downsampled to the
//! same instants, and the persistent-excitation figures (4.50)–(4.52) of the
//! run ([`crate::excitation`]) are computed from the full-rate record before
//! downsampling.

use aerobat_sim::analysis::AxisExcitation;
use aerobat_sim::{Crash, ExitStatus, Internals, Metrics, PhaseSpan, Run, Telemetry};
use serde::Serialize;
use serde::ser::{SerializeMap, Serializer};

use crate::excitation::{PE_T0_S, excitation};

/// A run with downsampled columns: the `run` of the live protocol's
/// `result` message (docs/API.md).
#[derive(Debug, Clone, Serialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct CompactRun {
    pub kind: String,
    pub exit: ExitStatus,
    pub crash: Option<Crash>,
    pub metrics: Metrics,
    pub phases: Vec<PhaseSpan>,
    pub warnings: Vec<String>,
    /// The truth's deviations from the nominal vehicle (absent: none).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub truth: Vec<aerobat_sim::plant::TruthDeviation>,
    pub telemetry_rate_hz: f64,
    /// Samples of the full run (before downsampling).
    pub samples_full: usize,
    /// Samples in each column here.
    pub samples: usize,
    /// Every telemetry column by name: its values in a JSON text frame, its
    /// place in the data section in a binary frame.
    #[cfg_attr(feature = "openapi", schema(value_type = std::collections::BTreeMap<String, ColumnWire>))]
    pub columns: Columns,
    /// The controller's internals at the kept instants of the aerobatic
    /// phases (absent for controllers that expose none).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub internals: Option<CompactInternals>,
    /// PE figures (4.50)–(4.52) per body axis (controllers with a regressor only).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub excitation: Vec<AxisExcitation>,
}

/// `Run.internals` with its series rounded to `f32` (`t_s` at full precision).
#[derive(Debug, Clone, Serialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct CompactInternals {
    pub controller: String,
    pub names: Vec<String>,
    pub t_s: Vec<f64>,
    pub values: Vec<Vec<f32>>,
}

impl From<&Internals> for CompactInternals {
    fn from(i: &Internals) -> Self {
        CompactInternals {
            controller: i.controller.clone(),
            names: i.names.clone(),
            t_s: i.t_s.clone(),
            values: i
                .values
                .iter()
                .map(|c| c.iter().map(|x| *x as f32).collect())
                .collect(),
        }
    }
}

/// The internals at the instants of the kept telemetry samples `idx` (the
/// internals share the telemetry's sample times); every sample when the
/// telemetry is whole.
pub fn internals_at(int: &Internals, tel: &Telemetry, idx: &[usize]) -> Internals {
    if idx.len() == tel.len() {
        return int.clone();
    }
    let mut keep = Vec::new();
    let mut j = 0;
    for &k in idx {
        let Some(&t) = tel.t_s.get(k) else { continue };
        while j < int.t_s.len() && int.t_s[j] < t {
            j += 1;
        }
        if j < int.t_s.len() && int.t_s[j] == t {
            keep.push(j);
        }
    }
    Internals {
        controller: int.controller.clone(),
        names: int.names.clone(),
        t_s: keep.iter().map(|&j| int.t_s[j]).collect(),
        values: int
            .values
            .iter()
            .map(|c| keep.iter().filter_map(|&j| c.get(j).copied()).collect())
            .collect(),
    }
}

/// Column name → values, in `Telemetry::columns()` order.
#[derive(Debug, Clone, Default)]
pub struct Columns {
    names: Vec<&'static str>,
    values: Vec<Vec<f64>>,
    /// Serialise the binary frame's layout instead of the values
    /// ([`Columns::layout`], docs/API.md "Binary results").
    layout_only: bool,
}

/// How a column goes on the wire: time in full precision, flags and phase
/// codes as bytes, every other signal as `f32`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ColumnType {
    F64,
    F32,
    U8,
}

impl ColumnType {
    pub fn of(name: &str) -> ColumnType {
        if name == "t_s" {
            ColumnType::F64
        } else if name == "phase" || name.ends_with("_saturated") {
            ColumnType::U8
        } else {
            ColumnType::F32
        }
    }

    /// Name used in the binary frame's layout (docs/API.md).
    pub fn label(self) -> &'static str {
        match self {
            ColumnType::F64 => "f64",
            ColumnType::F32 => "f32",
            ColumnType::U8 => "u8",
        }
    }

    /// Bytes per value.
    pub fn size(self) -> usize {
        match self {
            ColumnType::F64 => 8,
            ColumnType::F32 => 4,
            ColumnType::U8 => 1,
        }
    }
}

impl Columns {
    /// (name, values) in order.
    pub fn iter(&self) -> impl Iterator<Item = (&'static str, &[f64])> {
        self.names
            .iter()
            .copied()
            .zip(self.values.iter().map(Vec::as_slice))
    }

    /// (name, type, byte offset in the data section, values) in order: each
    /// column starts at a multiple of 8 bytes.
    pub fn layout(&self) -> impl Iterator<Item = (&'static str, ColumnType, usize, &[f64])> {
        let mut off = 0usize;
        self.iter().map(move |(name, vals)| {
            let ty = ColumnType::of(name);
            let at = off.div_ceil(8) * 8;
            off = at + vals.len() * ty.size();
            (name, ty, at, vals)
        })
    }

    /// From now on, serialise as the binary layout (`{name: {type, offset,
    /// len}}`) instead of the values.
    pub fn serialize_layout_only(&mut self) {
        self.layout_only = true;
    }
}

/// One column as [`Columns`] serialises it (the schema of the wire form;
/// the columns themselves are never built from it).
#[cfg(feature = "openapi")]
#[derive(Serialize, utoipa::ToSchema)]
#[allow(dead_code)]
#[serde(untagged)]
pub enum ColumnWire {
    /// The values (JSON text frames): `t_s` in full precision, flags and
    /// phase codes as integers, every other signal rounded to `f32`.
    Values(Vec<f64>),
    /// Where the values lie in a binary frame's data section.
    Layout(ColumnLayout),
}

/// A column's place in a binary frame (docs/API.md, "Binary results").
#[cfg(feature = "openapi")]
#[derive(Serialize, utoipa::ToSchema)]
#[allow(dead_code)]
pub struct ColumnLayout {
    /// The values' type (little-endian).
    #[serde(rename = "type")]
    ty: ColumnTypeName,
    /// Byte offset from the start of the data section (a multiple of 8).
    offset: usize,
    /// Number of values.
    len: usize,
}

/// The element types of a binary column.
#[cfg(feature = "openapi")]
#[derive(Serialize, utoipa::ToSchema)]
#[allow(dead_code)]
#[serde(rename_all = "lowercase")]
pub enum ColumnTypeName {
    F64,
    F32,
    U8,
}

impl Serialize for Columns {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut m = s.serialize_map(Some(self.names.len()))?;
        if self.layout_only {
            #[derive(Serialize)]
            struct Entry {
                #[serde(rename = "type")]
                ty: &'static str,
                offset: usize,
                len: usize,
            }
            for (name, ty, offset, vals) in self.layout() {
                let e = Entry {
                    ty: ty.label(),
                    offset,
                    len: vals.len(),
                };
                m.serialize_entry(name, &e)?;
            }
            return m.end();
        }
        for (name, vals) in self.iter() {
            match ColumnType::of(name) {
                ColumnType::F64 => m.serialize_entry(name, vals)?,
                ColumnType::U8 => {
                    let v: Vec<u8> = vals.iter().map(|x| *x as u8).collect();
                    m.serialize_entry(name, &v)?;
                }
                ColumnType::F32 => {
                    let v: Vec<f32> = vals.iter().map(|x| *x as f32).collect();
                    m.serialize_entry(name, &v)?;
                }
            }
        }
        m.end()
    }
}

/// Indices of the samples kept when `tel` is cut to at most `max_points`
/// (sorted, unique; every sample when it already fits).
pub fn downsample_indices(tel: &Telemetry, max_points: usize) -> Vec<usize> {
    let n = tel.len();
    let max_points = max_points.max(2);
    if n <= max_points {
        return (0..n).collect();
    }
    let mut keep: Vec<usize> = vec![0, n - 1];
    for k in 1..n {
        if tel.phase[k] != tel.phase[k - 1] {
            keep.push(k);
        }
    }
    keep.sort_unstable();
    keep.dedup();
    if keep.len() >= max_points {
        // More boundaries than room: keep an even subset of them.
        let m = keep.len();
        let mut out: Vec<usize> = (0..max_points)
            .map(|i| keep[i * (m - 1) / (max_points - 1)])
            .collect();
        out.dedup();
        return out;
    }
    let windows = ((max_points - keep.len()) / 2).max(1);
    let e = &tel.e_omega_norm_rad_s;
    for w in 0..windows {
        let lo = w * n / windows;
        let hi = ((w + 1) * n / windows).min(n);
        if lo >= hi {
            continue;
        }
        let (mut imin, mut imax) = (lo, lo);
        for k in lo..hi {
            if e[k] < e[imin] {
                imin = k;
            }
            if e[k] > e[imax] {
                imax = k;
            }
        }
        keep.push(imin);
        keep.push(imax);
    }
    keep.sort_unstable();
    keep.dedup();
    keep.truncate(max_points);
    keep
}

/// The compact form of `run` with at most `max_points` samples per column.
pub fn compact(run: &Run, max_points: usize) -> CompactRun {
    let tel = &run.telemetry;
    let idx = downsample_indices(tel, max_points);
    let names: Vec<&'static str> = Telemetry::columns().iter().map(|c| c.name).collect();
    let mut values: Vec<Vec<f64>> = names
        .iter()
        .map(|_| Vec::with_capacity(idx.len()))
        .collect();
    let mut row = Vec::with_capacity(names.len());
    for &k in &idx {
        tel.row(k, &mut row);
        for (col, v) in values.iter_mut().zip(&row) {
            col.push(*v);
        }
    }
    CompactRun {
        kind: run.kind.clone(),
        exit: run.exit,
        crash: run.crash,
        metrics: run.metrics.clone(),
        phases: run.phases.clone(),
        warnings: run.warnings.clone(),
        truth: run.truth.clone(),
        telemetry_rate_hz: run.telemetry_rate_hz,
        samples_full: tel.len(),
        samples: idx.len(),
        columns: Columns {
            names,
            values,
            layout_only: false,
        },
        internals: run
            .internals
            .as_ref()
            .map(|i| CompactInternals::from(&internals_at(i, tel, &idx))),
        excitation: excitation(run, PE_T0_S),
    }
}

/// The telemetry at the given sample indices (for `POST /api/simulate`
/// with `max_points`).
pub fn subset(tel: &Telemetry, idx: &[usize]) -> Telemetry {
    fn pick<T: Copy>(v: &[T], idx: &[usize]) -> Vec<T> {
        idx.iter().filter_map(|&i| v.get(i).copied()).collect()
    }
    fn pick_n<T: Copy, const N: usize>(v: &[Vec<T>; N], idx: &[usize]) -> [Vec<T>; N] {
        std::array::from_fn(|i| pick(&v[i], idx))
    }
    Telemetry {
        t_s: pick(&tel.t_s, idx),
        pos_world_m: pick_n(&tel.pos_world_m, idx),
        vel_world_m_s: pick_n(&tel.vel_world_m_s, idx),
        q_world_from_body: pick_n(&tel.q_world_from_body, idx),
        omega_body_rad_s: pick_n(&tel.omega_body_rad_s, idx),
        gyro_body_rad_s: pick_n(&tel.gyro_body_rad_s, idx),
        omega_d_body_rad_s: pick_n(&tel.omega_d_body_rad_s, idx),
        e_omega_norm_rad_s: pick(&tel.e_omega_norm_rad_s, idx),
        flip_angle_rad: pick(&tel.flip_angle_rad, idx),
        attitude_error_rad: pick(&tel.attitude_error_rad, idx),
        torque_cmd_body_nm: pick_n(&tel.torque_cmd_body_nm, idx),
        torque_applied_body_nm: pick_n(&tel.torque_applied_body_nm, idx),
        thrust_cmd_n: pick(&tel.thrust_cmd_n, idx),
        thrust_applied_n: pick(&tel.thrust_applied_n, idx),
        rotor_thrust_n: pick_n(&tel.rotor_thrust_n, idx),
        rotor_saturated: pick_n(&tel.rotor_saturated, idx),
        phase: pick(&tel.phase, idx),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn downsampling_keeps_bounds_boundaries_and_peaks() {
        let text = include_str!("../../../assets/presets/flip1-b1.json");
        let cfg = aerobat_sim::RunConfig::from_json(text).unwrap();
        let run = aerobat_sim::simulate(&cfg).unwrap();
        let tel = &run.telemetry;
        let idx = downsample_indices(tel, 300);
        assert!(idx.len() <= 300 && idx.len() > 100, "{}", idx.len());
        assert_eq!(idx[0], 0);
        assert_eq!(*idx.last().unwrap(), tel.len() - 1);
        for k in 1..tel.len() {
            if tel.phase[k] != tel.phase[k - 1] {
                assert!(idx.contains(&k), "boundary {k} lost");
            }
        }
        let peak = (0..tel.len())
            .max_by(|a, b| tel.e_omega_norm_rad_s[*a].total_cmp(&tel.e_omega_norm_rad_s[*b]))
            .unwrap();
        assert!(idx.contains(&peak));
        let c = compact(&run, 300);
        assert_eq!(c.samples, idx.len());
        let v = serde_json::to_value(&c).unwrap();
        for col in Telemetry::columns() {
            assert_eq!(v["columns"][col.name].as_array().unwrap().len(), idx.len());
        }
        let s = subset(tel, &idx);
        assert_eq!(s.len(), idx.len());
    }

    #[test]
    fn internals_follow_the_kept_samples_and_carry_pe_figures() {
        let text = include_str!("../../../assets/presets/gains/adaptive.json");
        let cfg = aerobat_sim::RunConfig::from_json(text).unwrap();
        let run = aerobat_sim::simulate(&cfg).unwrap();
        let int = run.internals.as_ref().unwrap();
        let c = compact(&run, 300);
        let ci = c.internals.as_ref().unwrap();
        assert_eq!(ci.names, int.names);
        assert!(!ci.t_s.is_empty() && ci.t_s.len() < int.t_s.len());
        // Every kept internal sample is at a kept telemetry instant, with
        // the full-rate value (rounded to f32).
        let tt = &c.columns.values[0];
        for (k, t) in ci.t_s.iter().enumerate() {
            assert!(tt.contains(t), "{t} not a kept telemetry time");
            let j = int.t_s.iter().position(|x| x == t).unwrap();
            assert_eq!(ci.values[3][k], int.values[3][j] as f32);
        }
        for v in &ci.values {
            assert_eq!(v.len(), ci.t_s.len());
        }
        // PE figures of the flip axis b1, from the full-rate record.
        let b1 = c.excitation.iter().find(|e| e.axis == "b1").unwrap();
        assert!(
            b1.rho1 <= b1.rho2 && b1.rho2 > 0.0 && b1.windows > 0,
            "{b1:?}"
        );
        assert_eq!(b1.t0_s, PE_T0_S);
        // The linear controller has no regressor: no figures.
        let mut lin = cfg.clone();
        lin.controller = None;
        let run = aerobat_sim::simulate(&lin).unwrap();
        assert!(compact(&run, 300).excitation.is_empty());
    }
}
