//! Certified-region maps: the certificate of [`certify_run`] — Proposition
//! 2.5 with (2.63), (3.2) for the linear controller, the hull checks
//! (4.26)–(4.27) and (5.40) for the adaptive designs — at every node of an
//! `n × n` grid over two parameters of a configuration ([`fields`]),
//! everything else as configured. Every number is a **bound**, not a
//! simulation. A map is computed coarse-to-fine ([`levels`]) on several
//! threads and streamed as [`RegionEvent`]s; each node is exactly the
//! answer `aerobat certify` gives for that configuration (the same call),
//! and the certified boundary is drawn between nodes ([`contour`]).

pub mod contour;
pub mod fields;
pub mod levels;
pub mod table;

pub use contour::Segment;
pub use fields::{INERTIA_SCALE, INERTIA_SCALE_RANGE, RegionField, region_fields};

use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::mpsc;
use std::time::{Duration, Instant};

use aerobat_sim::{FieldError, FieldResult, ResolvedConfig};
use serde::{Deserialize, Serialize};
use serde_json::Value;

use crate::certificates::{CertifyOptions, certify_run};
use fields::Target;

/// What every number of a map is.
pub const KIND: &str = "bound";
/// Nodes per axis: at least, at most, by default.
pub const MIN_N: usize = 2;
pub const MAX_N: usize = 100;
pub const DEFAULT_N: usize = 50;
/// Cells per streamed batch, at most.
const BATCH_CELLS: usize = 64;
/// A batch is sent at least this often while cells arrive.
const BATCH_EVERY: Duration = Duration::from_millis(50);

/// Spacing of an axis's nodes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(rename_all = "snake_case")]
pub enum AxisScale {
    /// Evenly spaced from `lo` to `hi`.
    #[default]
    Linear,
    /// Evenly spaced in `log10` (`lo > 0`).
    Log,
}

/// How a map treats γ, the rescaling of the filter state in Proposition 2.5
/// (an analysis freedom, not a gain; the hull checks have none).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(rename_all = "snake_case")]
pub enum GammaMode {
    /// Every node at the γ `certify` picks for the configured gains (one
    /// SDP per node and sub-rotation): the map shows how far that
    /// certificate reaches.
    #[default]
    Configured,
    /// Every node at its own best γ over the Table 3.1 values, exactly as
    /// `certify` (13 SDPs per node and sub-rotation).
    Best,
    /// Every node at the request's `gamma_per_s`.
    Fixed,
}

impl GammaMode {
    /// Every mode with its label and what it costs, for the forms.
    pub const CHOICES: [(GammaMode, &'static str, &'static str); 3] = [
        (
            GammaMode::Configured,
            "γ of the configured gains",
            "every node at the γ certify picks for the configured gains: one SDP per node, how far that certificate reaches",
        ),
        (
            GammaMode::Best,
            "best γ per node",
            "every node at its own best γ of 110…230 1/s, exactly as certify: 13 SDPs per node",
        ),
        (
            GammaMode::Fixed,
            "fixed γ",
            "every node at the γ given in gamma_per_s (1/s)",
        ),
    ];
}

/// One axis of a map as requested.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct AxisSpec {
    /// A field of [`region_fields`], e.g. `controller.lambda_per_s`.
    pub field: String,
    /// First node, in the field's unit.
    pub lo: f64,
    /// Last node, in the field's unit (greater than `lo`).
    pub hi: f64,
    #[serde(default)]
    pub scale: AxisScale,
}

/// One axis of a computed map.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct RegionAxis {
    pub field: String,
    pub label: String,
    pub unit: String,
    pub lo: f64,
    pub hi: f64,
    pub scale: AxisScale,
    /// The `n` node values, `lo` first and `hi` last.
    pub values: Vec<f64>,
}

impl RegionAxis {
    /// The value at fractional node index `u` (`0 ↦ lo`, `n − 1 ↦ hi`).
    pub fn at(&self, u: f64) -> f64 {
        let last = (self.values.len().max(2) - 1) as f64;
        let t = u / last;
        match self.scale {
            AxisScale::Linear => self.lo + (self.hi - self.lo) * t,
            AxisScale::Log => 10f64.powf(self.lo.log10() + (self.hi.log10() - self.lo.log10()) * t),
        }
    }
}

/// One node of a map: what [`certify_run`] answers for the configuration
/// with the two fields set to `(x, y)`.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct RegionCell {
    pub ix: usize,
    pub iy: usize,
    pub x: f64,
    pub y: f64,
    /// Every sub-rotation certified (Proposition 2.5) or its hull check holds.
    pub certified: bool,
    /// Guaranteed decay rate `ρ3/(2ρ2)` of (2.63) of the worst sub-rotation,
    /// 1/s (certified linear nodes).
    pub decay_rate_per_s: Option<f64>,
    /// `ρ_bound` (3.2), rad (certified linear nodes).
    pub rho_bound_rad: Option<f64>,
    /// Diagnosis margin `t` (uncertified linear nodes) or the hull check's
    /// relative margin (hull designs).
    pub margin: Option<f64>,
    /// The block (or hull vertex) that binds, where not certified.
    pub binding_block: Option<String>,
    /// Why this node has no answer (a configuration the setting ranges allow
    /// but the maneuver or certificate refuses).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub error: Option<String>,
    /// Refinement level the node was computed in (0 = coarsest).
    pub level: usize,
}

/// The configured values of the two fields, and their certificate.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct RegionCurrent {
    pub x: f64,
    pub y: f64,
    pub certified: bool,
    pub decay_rate_per_s: Option<f64>,
}

/// The γ of a map's certificates.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct RegionGamma {
    pub mode: GammaMode,
    /// The γ of every node, 1/s (`None`: each node's best, or no γ for a hull check).
    pub gamma_per_s: Option<f64>,
}

/// Node counts of a map.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct RegionCounts {
    pub cells: usize,
    pub certified: usize,
    pub errors: usize,
}

/// A finished map.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct RegionMap {
    /// Always [`KIND`]: bounds, not simulations.
    pub kind: String,
    pub controller: String,
    /// `proposition_2_5`, `hull_4_26_4_27` or `hull_5_40`.
    pub method: String,
    pub x: RegionAxis,
    pub y: RegionAxis,
    pub n: usize,
    pub gamma: RegionGamma,
    pub current: RegionCurrent,
    /// `n × n` nodes, row-major: index `iy · n + ix`.
    pub cells: Vec<RegionCell>,
    /// The certified boundary ([`contour`]).
    #[cfg_attr(feature = "openapi", schema(value_type = Vec<Vec<Vec<f64>>>))]
    pub contour: Vec<Segment>,
    pub counts: RegionCounts,
    /// `|e_ω(t0)|` of the bounds, rad/s.
    pub e0_rad_s: f64,
    /// Wall time of the computation, ms.
    pub elapsed_ms: f64,
}

/// What a map announces before its first node.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct RegionStart {
    pub kind: String,
    pub controller: String,
    pub method: String,
    pub x: RegionAxis,
    pub y: RegionAxis,
    pub n: usize,
    pub gamma: RegionGamma,
    pub current: RegionCurrent,
    pub total_cells: usize,
    /// Strides of the refinement levels, coarsest first ([`levels`]).
    pub levels: Vec<usize>,
}

/// A batch of computed nodes.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct RegionCells {
    pub level: usize,
    pub stride: usize,
    pub cells: Vec<RegionCell>,
    pub done_cells: usize,
    pub total_cells: usize,
}

/// A refinement level is complete: the boundary on its subgrid.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct RegionLevel {
    pub level: usize,
    pub stride: usize,
    #[cfg_attr(feature = "openapi", schema(value_type = Vec<Vec<Vec<f64>>>))]
    pub contour: Vec<Segment>,
}

/// The progress of a map, in order: `start`, then `cells` batches and a
/// `level` after each level, then `done` with the whole map.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(tag = "type", rename_all = "snake_case")]
pub enum RegionEvent {
    Start(Box<RegionStart>),
    Cells(RegionCells),
    Level(RegionLevel),
    Done(Box<RegionMap>),
}

/// What a map is asked for, beside its configuration.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct RegionSpec {
    pub x: AxisSpec,
    pub y: AxisSpec,
    /// Nodes per axis, [`MIN_N`] to [`MAX_N`].
    #[serde(default = "default_n")]
    pub n: usize,
    /// `|e_ω(t0)|` of the bounds, rad/s.
    #[serde(default = "default_e0")]
    pub e0_rad_s: f64,
    #[serde(default)]
    pub gamma: GammaMode,
    /// γ of [`GammaMode::Fixed`], 1/s.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub gamma_per_s: Option<f64>,
}

fn default_n() -> usize {
    DEFAULT_N
}

fn default_e0() -> f64 {
    CertifyOptions::default().e_omega0_rad_s
}

/// A map ready to compute: validated axes over a resolved configuration.
pub struct Region {
    base: ResolvedConfig,
    doc: Value,
    axes: [(RegionAxis, Target); 2],
    n: usize,
    opts: CertifyOptions,
    current: RegionCurrent,
    method: String,
    gamma: RegionGamma,
}

impl Region {
    /// Checks the request against `r` (fields named `x.field`, `x.lo`,
    /// `x.hi`, `x.scale`, the same for `y`, `n`, `e0_rad_s`,
    /// `gamma_per_s`) and certifies the configured point.
    pub fn new(r: &ResolvedConfig, req: &RegionSpec) -> FieldResult<Region> {
        let RegionSpec {
            x,
            y,
            n,
            e0_rad_s,
            gamma,
            gamma_per_s,
        } = req;
        let (n, e0_rad_s) = (*n, *e0_rad_s);
        if !(MIN_N..=MAX_N).contains(&n) {
            return Err(FieldError::new(
                "n",
                n,
                format!("{MIN_N} to {MAX_N} nodes per axis"),
            ));
        }
        let opts = CertifyOptions {
            e_omega0_rad_s: e0_rad_s,
            samples: 2,
            sdp_threads: 1,
            ..CertifyOptions::default()
        };
        opts.validate("e0_rad_s")?;
        if x.field == y.field {
            return Err(FieldError::new(
                "y.field",
                &y.field,
                "a field other than x.field",
            ));
        }
        let doc = fields::base_document(r)?;
        let all = fields::fields_in(r, &doc);
        let ax = axis(r, &all, x, n, "x")?;
        let ay = axis(r, &all, y, n, "y")?;
        let mut region = Region {
            base: r.clone(),
            doc,
            axes: [ax, ay],
            n,
            opts,
            current: RegionCurrent {
                x: 0.0,
                y: 0.0,
                certified: false,
                decay_rate_per_s: None,
            },
            method: String::new(),
            gamma: RegionGamma {
                mode: *gamma,
                gamma_per_s: None,
            },
        };
        // The configured point: its values and certificate (the method too),
        // at the γ the map uses.
        let cx = region.value_of(0);
        let cy = region.value_of(1);
        if *gamma == GammaMode::Fixed {
            let g = gamma_per_s.ok_or_else(|| {
                FieldError::new(
                    "gamma_per_s",
                    "missing",
                    "a γ in 1/s when gamma is \"fixed\"",
                )
            })?;
            region.opts.gamma_per_s = Some(g);
            region.opts.validate("e0_rad_s")?;
        }
        let mut rep = certify_run(r, &region.opts, "e0_rad_s")?;
        if *gamma == GammaMode::Configured {
            let worst = rep.worst_segment.unwrap_or(0);
            let g = rep.segments.get(worst).and_then(|s| s.gamma_per_s);
            region.opts.gamma_per_s = g;
            if g.is_some() {
                // the configured point at that one γ: the same certificate
                // for one sub-rotation, the worst one's γ for several
                rep = certify_run(r, &region.opts, "e0_rad_s")?;
            }
        }
        region.gamma.gamma_per_s = region.opts.gamma_per_s;
        region.method = rep.method.clone().unwrap_or_default();
        region.current = RegionCurrent {
            x: cx,
            y: cy,
            certified: rep.certified == Some(true),
            decay_rate_per_s: rep.decay_rate_per_s,
        };
        // The corners: a range the settings allow but the configuration
        // refuses (a relation between fields) is an error of that end.
        for (k, name) in [(0usize, "x"), (1, "y")] {
            for (end, u) in [("lo", 0.0), ("hi", (n - 1) as f64)] {
                let v = region.axes[k].0.at(u);
                let mut at = [cx, cy];
                at[k] = v;
                region.configure(at[0], at[1]).map_err(|e| {
                    FieldError::new(
                        format!("{name}.{end}"),
                        v,
                        format!("{} ({})", e.allowed, e.field),
                    )
                })?;
            }
        }
        Ok(region)
    }

    /// The configured value of axis `k`.
    fn value_of(&self, k: usize) -> f64 {
        match &self.axes[k].1 {
            Target::InertiaScale => 1.0,
            Target::Doc(steps) => fields::get(&self.doc, steps).unwrap_or(f64::NAN),
        }
    }

    /// The configuration with the two fields set to `(x, y)`, resolved.
    fn configure(&self, x: f64, y: f64) -> FieldResult<ResolvedConfig> {
        let mut doc = self.doc.clone();
        let mut scale = 1.0;
        for (k, v) in [(0, x), (1, y)] {
            match &self.axes[k].1 {
                Target::InertiaScale => scale = v,
                Target::Doc(steps) => {
                    if !fields::set(&mut doc, steps, v) {
                        return Err(FieldError::new(&self.axes[k].0.field, v, "a number"));
                    }
                }
            }
        }
        let mut r = crate::config::load(doc)?;
        if scale != 1.0 {
            r.vehicle.inertia_kg_m2 = r.vehicle.inertia_kg_m2.map(|j| j * scale);
        }
        Ok(r)
    }

    /// The nodes per axis.
    pub fn n(&self) -> usize {
        self.n
    }

    /// The certificate SDPs the whole map solves at most: per node, one per
    /// distinct sub-rotation and γ tried (13 for [`GammaMode::Best`]), and
    /// one more where it fails (the diagnosis); 0 for the hull checks,
    /// which are eigenvalue checks.
    pub fn sdp_count(&self) -> usize {
        if self.method != "proposition_2_5" {
            return 0;
        }
        let mut distinct: Vec<([f64; 3], f64)> = Vec::new();
        if let Ok(plan) = self.base.config.maneuver.plan() {
            for s in &plan.segments {
                let key = (s.axis, s.profile.omega_max);
                if !distinct.contains(&key) {
                    distinct.push(key);
                }
            }
        }
        let gammas = if self.opts.gamma_per_s.is_some() {
            1
        } else {
            crate::certificates::gamma_values().count()
        };
        self.n * self.n * distinct.len().max(1) * gammas * 2
    }

    /// The announcement of this map.
    pub fn start(&self) -> RegionStart {
        RegionStart {
            kind: KIND.into(),
            controller: self.base.controller.kind().into(),
            method: self.method.clone(),
            x: self.axes[0].0.clone(),
            y: self.axes[1].0.clone(),
            n: self.n,
            gamma: self.gamma,
            current: self.current.clone(),
            total_cells: self.n * self.n,
            levels: levels::strides(self.n),
        }
    }

    /// The node `(ix, iy)`: [`certify_run`] of its configuration.
    pub fn cell(&self, ix: usize, iy: usize, level: usize) -> RegionCell {
        let x = self.axes[0].0.values[ix];
        let y = self.axes[1].0.values[iy];
        let mut cell = RegionCell {
            ix,
            iy,
            x,
            y,
            certified: false,
            decay_rate_per_s: None,
            rho_bound_rad: None,
            margin: None,
            binding_block: None,
            error: None,
            level,
        };
        let report = self
            .configure(x, y)
            .and_then(|r| certify_run(&r, &self.opts, "e0_rad_s"));
        match report {
            Ok(rep) => {
                cell.certified = rep.certified == Some(true);
                cell.decay_rate_per_s = rep.decay_rate_per_s;
                cell.rho_bound_rad = rep.rho_bound_rad;
                cell.margin = rep.margin;
                cell.binding_block = rep.binding_block;
            }
            Err(e) => cell.error = Some(e.to_string()),
        }
        cell
    }

    /// The boundary over the subgrid of stride `s` of the nodes in `cells`.
    fn contour(&self, cells: &[Option<RegionCell>], s: usize) -> Vec<Segment> {
        let n = self.n;
        let inside = |ix: usize, iy: usize| cells[iy * n + ix].as_ref().map(|c| c.certified);
        let (ax, ay) = (&self.axes[0].0, &self.axes[1].0);
        contour::boundary(n, s, &inside, &|u| ax.at(u), &|v| ay.at(v))
    }

    /// Computes the map on `threads` threads, coarse to fine, calling
    /// `emit` with every event (on the calling thread); `None` when `cancel`
    /// was set before the end.
    pub fn run(
        &self,
        threads: usize,
        cancel: &AtomicBool,
        emit: &mut dyn FnMut(RegionEvent),
    ) -> Option<RegionMap> {
        let started = Instant::now();
        let n = self.n;
        let strides = levels::strides(n);
        let total = n * n;
        emit(RegionEvent::Start(Box::new(self.start())));
        let mut cells: Vec<Option<RegionCell>> = vec![None; total];
        let mut done = 0usize;
        for (level, &stride) in strides.iter().enumerate() {
            let nodes = levels::nodes(n, &strides, level);
            let next = AtomicUsize::new(0);
            let (tx, rx) = mpsc::channel::<RegionCell>();
            let workers = threads.clamp(1, nodes.len().max(1));
            std::thread::scope(|s| {
                for _ in 0..workers {
                    let tx = tx.clone();
                    let (next, nodes) = (&next, &nodes);
                    s.spawn(move || {
                        while !cancel.load(Ordering::Relaxed) {
                            let Some(&(ix, iy)) = nodes.get(next.fetch_add(1, Ordering::Relaxed))
                            else {
                                break;
                            };
                            if tx.send(self.cell(ix, iy, level)).is_err() {
                                break;
                            }
                        }
                    });
                }
                drop(tx);
                let mut batch = Vec::new();
                let mut last = Instant::now();
                let mut flush = |batch: &mut Vec<RegionCell>, done: usize| {
                    if !batch.is_empty() {
                        emit(RegionEvent::Cells(RegionCells {
                            level,
                            stride,
                            cells: std::mem::take(batch),
                            done_cells: done,
                            total_cells: total,
                        }));
                    }
                };
                for cell in rx {
                    done += 1;
                    let i = cell.iy * n + cell.ix;
                    batch.push(cell.clone());
                    cells[i] = Some(cell);
                    if batch.len() >= BATCH_CELLS || last.elapsed() >= BATCH_EVERY {
                        flush(&mut batch, done);
                        last = Instant::now();
                    }
                }
                flush(&mut batch, done);
            });
            if cancel.load(Ordering::Relaxed) {
                return None;
            }
            emit(RegionEvent::Level(RegionLevel {
                level,
                stride,
                contour: self.contour(&cells, stride),
            }));
        }
        let contour = self.contour(&cells, 1);
        let cells: Vec<RegionCell> = cells.into_iter().flatten().collect();
        if cells.len() != total {
            return None;
        }
        let counts = RegionCounts {
            cells: total,
            certified: cells.iter().filter(|c| c.certified).count(),
            errors: cells.iter().filter(|c| c.error.is_some()).count(),
        };
        let map = RegionMap {
            kind: KIND.into(),
            controller: self.base.controller.kind().into(),
            method: self.method.clone(),
            x: self.axes[0].0.clone(),
            y: self.axes[1].0.clone(),
            n,
            gamma: self.gamma,
            current: self.current.clone(),
            cells,
            contour,
            counts,
            e0_rad_s: self.opts.e_omega0_rad_s,
            elapsed_ms: started.elapsed().as_secs_f64() * 1e3,
        };
        emit(RegionEvent::Done(Box::new(map.clone())));
        Some(map)
    }

    /// The whole map without progress events (`None` only if cancelled).
    pub fn compute(&self, threads: usize, cancel: &AtomicBool) -> Option<RegionMap> {
        self.run(threads, cancel, &mut |_| {})
    }
}

/// Validates one axis request against the field's setting.
fn axis(
    r: &ResolvedConfig,
    fields: &[RegionField],
    spec: &AxisSpec,
    n: usize,
    name: &str,
) -> FieldResult<(RegionAxis, Target)> {
    let (f, target) = fields::lookup(r, fields, &spec.field, &format!("{name}.field"))?;
    let range = aerobat_sim::settings::range_text(f.min, f.max, f.min_exclusive, &f.unit);
    let ok =
        |v: f64| v.is_finite() && v <= f.max && (v > f.min || (!f.min_exclusive && v == f.min));
    if !ok(spec.lo) {
        return Err(FieldError::new(
            format!("{name}.lo"),
            spec.lo,
            format!("{range} ({})", f.field),
        ));
    }
    if !ok(spec.hi) || spec.hi <= spec.lo {
        return Err(FieldError::new(
            format!("{name}.hi"),
            spec.hi,
            format!(
                "greater than {name}.lo = {} and within {range} ({})",
                spec.lo, f.field
            ),
        ));
    }
    if spec.scale == AxisScale::Log && spec.lo <= 0.0 {
        return Err(FieldError::new(
            format!("{name}.lo"),
            spec.lo,
            format!("greater than 0 on a log axis ({})", f.field),
        ));
    }
    let mut out = RegionAxis {
        field: f.field.clone(),
        label: f.label.clone(),
        unit: f.unit.clone(),
        lo: spec.lo,
        hi: spec.hi,
        scale: spec.scale,
        values: vec![0.0; n],
    };
    let values: Vec<f64> = (0..n).map(|k| out.at(k as f64)).collect();
    out.values = values;
    // exact ends, free of rounding in the log mapping
    out.values[0] = spec.lo;
    out.values[n - 1] = spec.hi;
    Ok((out, target))
}
