//! The seed's figures (`assets/reproduction/seed-figures.toml`): one entry
//! per figure of MODEL.md §6, with its section, its number, what kind of
//! result it is and how its ordering is checked.

use serde::{Deserialize, Serialize};

/// The data file, compiled in.
pub const SEED_FIGURES_TOML: &str =
    include_str!("../../../../assets/reproduction/seed-figures.toml");

/// How "the ordering holds" is decided for one figure.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(rename_all = "snake_case")]
pub enum Check {
    /// sign(ours − ours of the reference) equals sign(seed − seed of the reference).
    VsReference,
    /// ours has the seed's sign (a percent change).
    Sign,
    /// The qualitative statement holds in ours (computed with the figure).
    Claim,
    /// A reference or an input: nothing to order.
    None,
}

/// One figure of the seed.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct SeedFigure {
    pub id: String,
    /// Where MODEL.md §6 lists it (and the seed's chapter and figure).
    pub model_ref: String,
    pub quantity: String,
    /// The seed's number; absent for a qualitative statement.
    #[serde(default)]
    pub seed: Option<f64>,
    pub unit: String,
    /// `"flight experiment"`, `"simulation"` or `"vehicle data"`.
    pub seed_kind: String,
    pub group: String,
    #[serde(default)]
    pub reference: Option<String>,
    pub check: Check,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct FiguresFile {
    figure: Vec<SeedFigure>,
}

const SEED_KINDS: [&str; 3] = ["flight experiment", "simulation", "vehicle data"];

/// Parses and checks a figures file: unique ids, a known kind, references
/// to a figure of the same group, a seed number wherever one is compared.
pub fn parse_figures(text: &str) -> Result<Vec<SeedFigure>, String> {
    let file: FiguresFile = toml::from_str(text).map_err(|e| e.to_string())?;
    let figs = file.figure;
    for (i, f) in figs.iter().enumerate() {
        if figs[..i].iter().any(|g| g.id == f.id) {
            return Err(format!("figure {:?}: the id is used twice", f.id));
        }
        if !SEED_KINDS.contains(&f.seed_kind.as_str()) {
            return Err(format!(
                "figure {:?}: seed_kind {:?} is not one of {}",
                f.id,
                f.seed_kind,
                SEED_KINDS.join(", ")
            ));
        }
        match (&f.reference, f.check) {
            (Some(r), Check::VsReference) => {
                let Some(g) = figs.iter().find(|g| &g.id == r) else {
                    return Err(format!(
                        "figure {:?}: reference {r:?} is not a figure",
                        f.id
                    ));
                };
                if g.group != f.group {
                    return Err(format!(
                        "figure {:?}: reference {r:?} is in group {:?}, not {:?}",
                        f.id, g.group, f.group
                    ));
                }
                if f.seed.is_none() || g.seed.is_none() {
                    return Err(format!(
                        "figure {:?}: an ordering against {r:?} needs both seed numbers",
                        f.id
                    ));
                }
            }
            (None, Check::VsReference) => {
                return Err(format!(
                    "figure {:?}: check vs_reference needs a reference",
                    f.id
                ));
            }
            (Some(_), _) => {
                return Err(format!(
                    "figure {:?}: a reference is only read by check vs_reference",
                    f.id
                ));
            }
            (None, Check::Sign) if f.seed.is_none() => {
                return Err(format!(
                    "figure {:?}: check sign needs the seed's number",
                    f.id
                ));
            }
            _ => {}
        }
    }
    Ok(figs)
}

/// The shipped figures.
pub fn seed_figures() -> Result<Vec<SeedFigure>, String> {
    parse_figures(SEED_FIGURES_TOML)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_shipped_file_parses_and_names_model_md_section_6_on_every_row() {
        let figs = seed_figures().expect("the shipped file is valid");
        assert!(figs.len() >= 30);
        for f in &figs {
            assert!(f.model_ref.starts_with("MODEL.md §6"), "{}", f.id);
        }
    }

    #[test]
    fn bad_files_are_refused_with_the_figure_named() {
        let one = |extra: &str| {
            format!(
                "[[figure]]\nid = \"a\"\nmodel_ref = \"MODEL.md §6\"\nquantity = \"q\"\nseed = 1.0\nunit = \"rad\"\n\
                 seed_kind = \"flight experiment\"\ngroup = \"g\"\n{extra}"
            )
        };
        assert!(parse_figures(&one("check = \"none\"\n")).is_ok());
        let e = parse_figures(&one("check = \"vs_reference\"\nreference = \"b\"\n")).unwrap_err();
        assert!(e.contains("\"a\"") && e.contains("\"b\""), "{e}");
        let e = parse_figures(&format!("{0}{0}", one("check = \"none\"\n"))).unwrap_err();
        assert!(e.contains("twice"), "{e}");
        let e = parse_figures(&one("check = \"none\"\n").replace("flight experiment", "guess"))
            .unwrap_err();
        assert!(e.contains("seed_kind"), "{e}");
    }
}
