//! `aerobat region PRESET --x FIELD=LO:HI[:log] --y FIELD=LO:HI[:log]
//! [--n 50] [--gamma configured|best|G] --out region.csv|region.parquet|region.png|region.json`:
//! the certified-region map of [`aerobat_analysis::region`] over two fields
//! of a preset (bounds, not simulations), written to every `--out` by its
//! extension. The PNG is drawn by the renderer, with axes, units and legend.

use std::path::{Path, PathBuf};
use std::sync::atomic::AtomicBool;

use aerobat_analysis::region::{
    AxisScale, AxisSpec, DEFAULT_N, GammaMode, Region, RegionMap, RegionSpec, table,
};

use aerobat_render::ImageSize;

use super::{CliError, load_config};

#[derive(Debug, clap::Args)]
pub struct RegionArgs {
    /// Run configuration (preset) file.
    pub preset: PathBuf,
    /// Horizontal axis, FIELD=LO:HI or FIELD=LO:HI:log (fields: `--list-fields`).
    #[arg(long, required_unless_present = "list_fields")]
    pub x: Option<String>,
    /// Vertical axis, FIELD=LO:HI or FIELD=LO:HI:log.
    #[arg(long, required_unless_present = "list_fields")]
    pub y: Option<String>,
    /// Nodes per axis, 2 to 100.
    #[arg(long, default_value_t = DEFAULT_N)]
    pub n: usize,
    /// γ of the certificates: `configured` (the preset's best γ, one SDP per
    /// node), `best` (each node's best over 110..230 1/s, as `certify`) or a
    /// value in 1/s.
    #[arg(long, default_value = "configured")]
    pub gamma: String,
    /// |e_ω(t0)| for the bounds, rad/s.
    #[arg(long, default_value_t = 1.0)]
    pub e0: f64,
    /// Output files: .csv, .parquet, .png, .json (any number).
    #[arg(long)]
    pub out: Vec<PathBuf>,
    /// PNG size, WIDTHxHEIGHT pixels.
    #[arg(long, default_value = "1200x900")]
    pub size: String,
    /// Print the fields a map of this preset can vary, and exit.
    #[arg(long)]
    pub list_fields: bool,
    /// Worker threads (default: all cores).
    #[arg(long)]
    pub threads: Option<usize>,
}

/// `FIELD=LO:HI[:log]` → an axis; errors name the option.
pub fn parse_axis(opt: &str, text: &str) -> Result<AxisSpec, CliError> {
    let bad = |why: &str| {
        CliError::Input(format!(
            "--{opt}: {text:?} {why} (allowed: FIELD=LO:HI or FIELD=LO:HI:log, e.g. controller.lambda_per_s=50:500:log)"
        ))
    };
    let (field, range) = text.split_once('=').ok_or_else(|| bad("has no '='"))?;
    let parts: Vec<&str> = range.split(':').collect();
    let scale = match parts.as_slice() {
        [_, _] => AxisScale::Linear,
        [_, _, "log"] => AxisScale::Log,
        [_, _, "linear"] => AxisScale::Linear,
        _ => return Err(bad("is not LO:HI[:log]")),
    };
    let num = |s: &str| {
        s.trim()
            .parse::<f64>()
            .map_err(|_| bad("has a bound that is not a number"))
    };
    Ok(AxisSpec {
        field: field.trim().to_string(),
        lo: num(parts[0])?,
        hi: num(parts[1])?,
        scale,
    })
}

fn parse_gamma(text: &str) -> Result<(GammaMode, Option<f64>), CliError> {
    match text {
        "configured" => Ok((GammaMode::Configured, None)),
        "best" => Ok((GammaMode::Best, None)),
        v => v
            .parse::<f64>()
            .map(|g| (GammaMode::Fixed, Some(g)))
            .map_err(|_| {
                CliError::Input(format!(
                    "--gamma: {v:?} (allowed: configured, best, or a value in 1/s)"
                ))
            }),
    }
}

fn write(path: &Path, bytes: &[u8]) -> Result<(), CliError> {
    std::fs::write(path, bytes)
        .map_err(|e| CliError::Failure(format!("writing {}: {e}", path.display())))
}

/// Writes `map` to `path` by its extension.
fn write_out(map: &RegionMap, path: &Path, title: &str, size: ImageSize) -> Result<(), CliError> {
    let ext = path.extension().and_then(|e| e.to_str()).unwrap_or("");
    match ext {
        "csv" => write(path, table::csv(map).as_bytes()),
        "json" => write(
            path,
            &serde_json::to_vec_pretty(map).map_err(|e| CliError::Failure(e.to_string()))?,
        ),
        "parquet" => aerobat_lmi::write_table(
            path,
            "aerobat_region",
            "aerobat region",
            vec![(table::METADATA_KEY.to_string(), table::describe(map))],
            &table::schema(),
            [table::columns(map)],
        )
        .map_err(|e| CliError::Failure(e.to_string())),
        "png" => write(path, &super::region_png::png(map, title, size)?),
        other => Err(CliError::Input(format!(
            "--out: {}: unknown extension {other:?} (allowed: csv, parquet, png, json)",
            path.display()
        ))),
    }
}

pub fn run(a: &RegionArgs) -> Result<(), CliError> {
    let cfg = load_config(&a.preset)?;
    let r = cfg.resolve()?;
    if a.list_fields {
        let mut out = String::new();
        for f in aerobat_analysis::region::region_fields(&r)? {
            out.push_str(&format!(
                "{}  {} [{}]  {} to {}  (configured {}{})\n",
                f.field,
                f.label,
                f.unit,
                f.min,
                f.max,
                f.value,
                if f.log { ", log" } else { "" }
            ));
        }
        return super::emit(&out);
    }
    let (Some(x), Some(y)) = (&a.x, &a.y) else {
        return Err(CliError::Input("--x and --y are required".into()));
    };
    if a.out.is_empty() {
        return Err(CliError::Input(
            "--out: missing (allowed: one or more .csv, .parquet, .png, .json files)".into(),
        ));
    }
    let size: ImageSize = a
        .size
        .parse()
        .map_err(|e| CliError::Input(format!("--size: {e}")))?;
    for p in &a.out {
        let ext = p.extension().and_then(|e| e.to_str()).unwrap_or("");
        if !["csv", "parquet", "png", "json"].contains(&ext) {
            return Err(CliError::Input(format!(
                "--out: {}: unknown extension {ext:?} (allowed: csv, parquet, png, json)",
                p.display()
            )));
        }
    }
    let (gamma, gamma_per_s) = parse_gamma(&a.gamma)?;
    let spec = RegionSpec {
        x: parse_axis("x", x)?,
        y: parse_axis("y", y)?,
        n: a.n,
        e0_rad_s: a.e0,
        gamma,
        gamma_per_s,
    };
    let region = Region::new(&r, &spec).map_err(|e| {
        // the command line's names for the request's fields
        let opt = match e.field.split('.').next().unwrap_or("") {
            "x" => "--x",
            "y" => "--y",
            "n" => "--n",
            "e0_rad_s" => "--e0",
            "gamma_per_s" => "--gamma",
            _ => "",
        };
        CliError::Input(if opt.is_empty() {
            e.to_string()
        } else {
            format!("{opt}: {e}")
        })
    })?;
    let threads = a
        .threads
        .unwrap_or_else(crate::server::routes::region::map_threads)
        .max(1);
    let title = if cfg.title.is_empty() {
        a.preset.display().to_string()
    } else {
        cfg.title.clone()
    };
    let map = region
        .compute(threads, &AtomicBool::new(false))
        .ok_or_else(|| CliError::Failure("the map stopped before its end".into()))?;
    for p in &a.out {
        write_out(&map, p, &title, size)?;
    }
    let gamma = map
        .gamma
        .gamma_per_s
        .map_or("each node's best".to_string(), |g| format!("{g} 1/s"));
    super::emit(&format!(
        "certified-region map (bounds, not simulations): {} × {} nodes, {} certified, {} without an answer; {} over {}; γ {gamma}; configured point {} ({}, {}); {:.0} ms\n",
        map.n,
        map.n,
        map.counts.certified,
        map.counts.errors,
        map.x.field,
        map.y.field,
        if map.current.certified {
            "certified"
        } else {
            "not certified"
        },
        map.current.x,
        map.current.y,
        map.elapsed_ms
    ))
}
