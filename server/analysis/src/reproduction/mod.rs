//! The reproduction report (`aerobat reproduce`, `GET /api/reproduce`,
//! docs/reproduction.md): every figure of MODEL.md §6 — the seed's number
//! from `assets/reproduction/seed-figures.toml` — next to ours, computed
//! when the report is made under the same definitions, with the ratio and
//! whether the seed's ordering holds. The seed's column says whether its
//! figure is a flight experiment, a simulation or vehicle data; ours are
//! simulations (or model inputs for the vehicle rows).

mod figures;
mod ours;

pub use figures::{Check, SEED_FIGURES_TOML, SeedFigure, parse_figures, seed_figures};
pub use ours::{Ours, compute, missing};

use serde::Serialize;

use aerobat_sim::{FieldError, FieldResult, RhoWindow};

/// Most seeds per stochastic figure in one report.
pub const MAX_RUNS: u32 = 20;

/// Whether the seed's ordering holds in ours.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(rename_all = "snake_case")]
pub enum Ordering {
    Holds,
    Fails,
    /// The group's reference (or an input): nothing to order.
    Reference,
    /// Not decidable (a value missing, or the seed's two figures equal).
    Undecided,
}

impl Ordering {
    pub fn label(self) -> &'static str {
        match self {
            Ordering::Holds => "holds",
            Ordering::Fails => "fails",
            Ordering::Reference => "reference",
            Ordering::Undecided => "undecided",
        }
    }
}

/// One row of the report.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct ReproductionRow {
    pub id: String,
    pub model_ref: String,
    pub quantity: String,
    pub unit: String,
    /// How ours was computed (maneuver, vehicle, plant, sensors, gains, seeds).
    pub conditions: String,
    pub ours: Option<f64>,
    /// `"simulation"` or `"model input"`.
    pub ours_kind: String,
    pub seed: Option<f64>,
    /// `"flight experiment"`, `"simulation"` or `"vehicle data"`.
    pub seed_kind: String,
    /// ours / seed's.
    pub ratio: Option<f64>,
    pub ordering: Ordering,
    /// What was ordered against what (the reference figure, the sign, the claim).
    pub ordering_basis: String,
}

/// The whole report.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct Reproduction {
    /// Seeds per stochastic figure (1..=runs).
    pub runs: u32,
    /// The definitions ours uses (ρ window, plants), one sentence each.
    pub definitions: Vec<String>,
    pub rows: Vec<ReproductionRow>,
}

fn sign(x: f64) -> i8 {
    if x > 0.0 {
        1
    } else if x < 0.0 {
        -1
    } else {
        0
    }
}

/// The ordering flag of `f` given ours for it and (for `vs_reference`) the
/// reference figure with ours for that one.
pub fn ordering(
    f: &SeedFigure,
    ours: Option<&Ours>,
    reference: Option<(&SeedFigure, Option<&Ours>)>,
) -> (Ordering, String) {
    let value = ours.and_then(|o| o.value);
    match f.check {
        Check::None => (Ordering::Reference, "—".into()),
        Check::Claim => match ours.and_then(|o| o.claim) {
            Some(true) => (Ordering::Holds, "the seed's statement".into()),
            Some(false) => (Ordering::Fails, "the seed's statement".into()),
            None => (Ordering::Undecided, "the seed's statement".into()),
        },
        Check::Sign => match (value, f.seed) {
            (Some(o), Some(s)) if sign(s) != 0 => {
                let basis = if s < 0.0 {
                    "below 0 (a reduction)"
                } else {
                    "above 0 (an increase)"
                };
                let holds = sign(o) == sign(s);
                (
                    if holds {
                        Ordering::Holds
                    } else {
                        Ordering::Fails
                    },
                    basis.into(),
                )
            }
            _ => (Ordering::Undecided, "sign".into()),
        },
        Check::VsReference => {
            let Some((r, r_ours)) = reference else {
                return (Ordering::Undecided, "no reference".into());
            };
            let (Some(s), Some(rs)) = (f.seed, r.seed) else {
                return (Ordering::Undecided, format!("vs {}", r.id));
            };
            let want = sign(s - rs);
            let basis = format!("{} {} {}", f.id, if want < 0 { "<" } else { ">" }, r.id);
            match (value, r_ours.and_then(|o| o.value)) {
                (Some(o), Some(ro)) if want != 0 => {
                    let holds = sign(o - ro) == want;
                    (
                        if holds {
                            Ordering::Holds
                        } else {
                            Ordering::Fails
                        },
                        basis,
                    )
                }
                _ => (Ordering::Undecided, basis),
            }
        }
    }
}

/// The rows for `figs` from computed `ours` (pure: the synthetic tests call it).
pub fn rows(
    figs: &[SeedFigure],
    ours: &std::collections::HashMap<String, Ours>,
) -> Vec<ReproductionRow> {
    figs.iter()
        .map(|f| {
            let o = ours.get(&f.id);
            let reference = f
                .reference
                .as_ref()
                .and_then(|r| figs.iter().find(|g| &g.id == r))
                .map(|g| (g, ours.get(&g.id)));
            let (ordering, basis) = ordering(f, o, reference);
            let value = o.and_then(|o| o.value);
            ReproductionRow {
                id: f.id.clone(),
                model_ref: f.model_ref.clone(),
                quantity: f.quantity.clone(),
                unit: f.unit.clone(),
                conditions: o.map(|o| o.conditions.clone()).unwrap_or_default(),
                ours: value,
                ours_kind: o.map_or("not computed", |o| o.kind).to_string(),
                seed: f.seed,
                seed_kind: f.seed_kind.clone(),
                ratio: match (value, f.seed) {
                    (Some(v), Some(s)) if s != 0.0 => Some(v / s),
                    _ => None,
                },
                ordering,
                ordering_basis: basis,
            }
        })
        .collect()
}

/// The definitions every "ours" uses.
pub fn definitions() -> Vec<String> {
    vec![
        format!(
            "ρ (2.75) integrates |e_ω|₂ at the physics step over each maneuver's window; (4.48) is its sum over the control samples, (4.49) the RMS form. The window is `metrics.rho_window` = \"{}\" in every run: {} (docs/simulator.md, Metrics).",
            RhoWindow::default().value(),
            RhoWindow::CHOICES
                .iter()
                .find(|c| c.value == RhoWindow::default().value())
                .map_or("", |c| c.doc)
        ),
        "The seed's flight experiments are set against the rotor plant (aerodynamics (4.13), motors (4.12)) with real sensors, mean over seeds 1–runs; its simulations against the nominal model (ideal actuator, ideal sensors).".into(),
        "Controllers fly their catalogue defaults (control/gain_sets.rs) unless a row names another set; every row's conditions name the set.".into(),
        "The seed's single flights (Figs. 4.6, 5.1–5.3) are set against our means over seeds; the ratio is ours / seed's.".into(),
    ]
}

/// The report with `runs` seeds per stochastic figure (1..=[`MAX_RUNS`]).
pub fn reproduce(runs: u32) -> FieldResult<Reproduction> {
    if !(1..=MAX_RUNS).contains(&runs) {
        return Err(FieldError::new("runs", runs, format!("1 to {MAX_RUNS}")));
    }
    let figs = seed_figures().map_err(|e| FieldError::new("seed-figures.toml", "(file)", e))?;
    let ours = compute(runs)?;
    let gap = missing(&figs, &ours);
    if !gap.is_empty() {
        return Err(FieldError::new(
            "seed-figures.toml",
            gap.join(", "),
            "figures the reproduction computes",
        ));
    }
    Ok(Reproduction {
        runs,
        definitions: definitions(),
        rows: rows(&figs, &ours),
    })
}

fn num(x: Option<f64>) -> String {
    match x {
        Some(v) if v.is_finite() && (v.abs() >= 1e4 || (v != 0.0 && v.abs() < 1e-3)) => {
            format!("{v:.3e}")
        }
        Some(v) if v.is_finite() => format!("{v:.4}"),
        Some(v) => format!("{v}"),
        None => "—".into(),
    }
}

/// The command that writes docs/reproduction.md for `runs`.
pub fn doc_command(runs: u32) -> String {
    format!("aerobat reproduce --runs {runs} --summary markdown > docs/reproduction.md")
}

/// The report as the Markdown of docs/reproduction.md.
pub fn to_markdown(r: &Reproduction) -> String {
    let mut s = String::new();
    s.push_str("# Reproduction report\n\n");
    s.push_str(&format!(
        "Generated by `{}` (seeds 1–{} per stochastic figure); \
         `cargo test -p aerobat --release --test cli_reproduce` fails when this file is stale. \
         Every figure of MODEL.md §6 (the seed's, from `assets/reproduction/seed-figures.toml`) next to ours, \
         computed when the command runs. The seed's column says what its figure is; ours are simulations \
         (or model inputs for the vehicle rows). A simulator reproduces the seed's ordering and trends, \
         not its flight numbers: the ratio column is for scale, the ordering column is the test.\n\n",
        doc_command(r.runs),
        r.runs
    ));
    s.push_str("Definitions:\n\n");
    for d in &r.definitions {
        s.push_str(&format!("- {d}\n"));
    }
    s.push_str("\n| figure | MODEL.md | quantity | ours | ours is | seed's | seed's is | ratio | ordering | conditions |\n");
    s.push_str("|---|---|---|---|---|---|---|---|---|---|\n");
    for row in &r.rows {
        let esc = |t: &str| t.replace('|', "\\|");
        s.push_str(&format!(
            "| `{}` | {} | {} ({}) | {} | {} | {} | {} | {} | {} ({}) | {} |\n",
            row.id,
            esc(&row.model_ref),
            esc(&row.quantity),
            esc(&row.unit),
            num(row.ours),
            row.ours_kind,
            num(row.seed),
            row.seed_kind,
            num(row.ratio),
            row.ordering.label(),
            esc(&row.ordering_basis),
            esc(&row.conditions),
        ));
    }
    let holds = r
        .rows
        .iter()
        .filter(|x| x.ordering == Ordering::Holds)
        .count();
    let fails = r
        .rows
        .iter()
        .filter(|x| x.ordering == Ordering::Fails)
        .count();
    s.push_str(&format!(
        "\nOrderings: {holds} hold, {fails} fail, {} undecided, of {} rows ({} references or inputs).\n",
        r.rows.iter().filter(|x| x.ordering == Ordering::Undecided).count(),
        r.rows.len(),
        r.rows.iter().filter(|x| x.ordering == Ordering::Reference).count(),
    ));
    s
}

/// The report as a plain-text table (the CLI's default summary).
pub fn to_table(r: &Reproduction) -> String {
    let mut s = format!(
        "reproduction of MODEL.md §6: seeds 1–{} per stochastic figure; ours computed now, the seed's from assets/reproduction/seed-figures.toml\n",
        r.runs
    );
    s.push_str(&format!(
        "{:<34}{:>12}  {:<12}{:>10}  {:<18}{:>9}  {:<10}\n",
        "figure", "ours", "ours is", "seed's", "seed's is", "ratio", "ordering"
    ));
    for row in &r.rows {
        s.push_str(&format!(
            "{:<34}{:>12}  {:<12}{:>10}  {:<18}{:>9}  {:<10}\n",
            row.id,
            num(row.ours),
            row.ours_kind,
            num(row.seed),
            row.seed_kind,
            num(row.ratio),
            row.ordering.label()
        ));
    }
    s.push_str("conditions:\n");
    for row in &r.rows {
        s.push_str(&format!(
            "  {}: {} [{}]\n",
            row.id, row.conditions, row.ordering_basis
        ));
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::HashMap;

    fn fig(id: &str, seed: Option<f64>, check: Check, reference: Option<&str>) -> SeedFigure {
        SeedFigure {
            id: id.into(),
            model_ref: "MODEL.md §6".into(),
            quantity: id.into(),
            seed,
            unit: "rad".into(),
            seed_kind: "flight experiment".into(),
            group: "g".into(),
            reference: reference.map(Into::into),
            check,
        }
    }

    fn val(v: f64) -> Ours {
        Ours {
            value: Some(v),
            kind: "simulation",
            conditions: String::new(),
            claim: None,
        }
    }

    /// A synthetic group: the seed has b < a and c > a; ours b < a (holds)
    /// and c < a (fails); a percent change with the seed's sign and one
    /// without; a claim either way; a missing value.
    #[test]
    fn ordering_flags_on_a_synthetic_case() {
        let figs = vec![
            fig("a", Some(1.0), Check::None, None),
            fig("b", Some(0.5), Check::VsReference, Some("a")),
            fig("c", Some(2.0), Check::VsReference, Some("a")),
            fig("d", Some(-17.0), Check::Sign, None),
            fig("e", Some(-17.0), Check::Sign, None),
            fig("f", None, Check::Claim, None),
            fig("g", None, Check::Claim, None),
            fig("h", Some(0.7), Check::VsReference, Some("a")),
        ];
        let mut ours = HashMap::new();
        ours.insert("a".to_string(), val(0.2));
        ours.insert("b".to_string(), val(0.1));
        ours.insert("c".to_string(), val(0.15));
        ours.insert("d".to_string(), val(-80.0));
        ours.insert("e".to_string(), val(3.0));
        ours.insert(
            "f".to_string(),
            Ours {
                claim: Some(true),
                ..val(1.0)
            },
        );
        ours.insert(
            "g".to_string(),
            Ours {
                claim: Some(false),
                ..val(1.0)
            },
        );
        let r = rows(&figs, &ours);
        let flag = |id: &str| r.iter().find(|x| x.id == id).map(|x| x.ordering);
        assert_eq!(flag("a"), Some(Ordering::Reference));
        assert_eq!(flag("b"), Some(Ordering::Holds));
        assert_eq!(flag("c"), Some(Ordering::Fails));
        assert_eq!(flag("d"), Some(Ordering::Holds));
        assert_eq!(flag("e"), Some(Ordering::Fails));
        assert_eq!(flag("f"), Some(Ordering::Holds));
        assert_eq!(flag("g"), Some(Ordering::Fails));
        assert_eq!(flag("h"), Some(Ordering::Undecided));
        let b = r.iter().find(|x| x.id == "b").expect("row");
        assert_eq!(b.ratio, Some(0.1 / 0.5));
        assert_eq!(b.ordering_basis, "b < a");
        assert_eq!(missing(&figs, &ours), vec!["h"]);
    }

    #[test]
    fn runs_out_of_range_are_refused_naming_the_field() {
        for bad in [0, MAX_RUNS + 1] {
            let e = reproduce(bad).expect_err("refused");
            assert_eq!(e.field, "runs");
        }
    }
}
