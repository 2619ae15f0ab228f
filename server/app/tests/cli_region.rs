//! `aerobat region`: a map to CSV, Parquet, JSON and PNG; a node of the CSV
//! agrees with `aerobat certify --gamma` of the same gains; the Parquet file
//! holds the CSV's rows; bad options exit with code 2 naming the option.
#![allow(clippy::unwrap_used)]

use std::path::Path;
use std::process::Command;

use parquet::file::reader::{FileReader, SerializedFileReader};
use parquet::record::Field;
use serde_json::Value;

fn aerobat() -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_aerobat"));
    c.current_dir(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."));
    c
}

fn out_dir() -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("aerobat-cli-region-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

const X: &str = "controller.k_p[1]=1e-6:1:log";
const Y: &str = "controller.k_i[1]=1e-8:1e-2:log";

/// The CSV's rows as maps from column to text.
fn rows(csv: &str) -> Vec<Vec<String>> {
    csv.lines()
        .skip(2)
        .map(|l| l.split(',').map(str::to_string).collect())
        .collect()
}

#[test]
fn a_map_is_written_in_every_format_and_agrees_with_certify() {
    let d = out_dir();
    let (csv, pq, json, png) = (
        d.join("m.csv"),
        d.join("m.parquet"),
        d.join("m.json"),
        d.join("m.png"),
    );
    let o = aerobat()
        .args([
            "region",
            "assets/presets/triple-flip.json",
            "--x",
            X,
            "--y",
            Y,
            "--n",
            "6",
        ])
        .args(["--size", "600x450", "--out"])
        .arg(&csv)
        .arg("--out")
        .arg(&pq)
        .arg("--out")
        .arg(&json)
        .arg("--out")
        .arg(&png)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let summary = String::from_utf8_lossy(&o.stdout);
    assert!(summary.contains("bounds, not simulations"), "{summary}");

    let text = std::fs::read_to_string(&csv).unwrap();
    assert!(
        text.starts_with("# aerobat region map, kind = bound"),
        "{text}"
    );
    assert_eq!(
        text.lines().nth(1),
        Some("ix,iy,x,y,certified,decay_rate_per_s,rho_bound_rad,margin,binding_block,error,level")
    );
    let rows = rows(&text);
    assert_eq!(rows.len(), 36);
    let certified: Vec<bool> = rows.iter().map(|r| r[4] == "true").collect();
    assert!(certified.iter().any(|&c| c) && !certified.iter().all(|&c| c));

    let map: Value = serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    assert_eq!(map["kind"], "bound");
    let gamma = map["gamma"]["gamma_per_s"].as_f64().unwrap();

    // one certified and one uncertified node against `aerobat certify`
    let preset: Value = serde_json::from_str(
        &std::fs::read_to_string("../../assets/presets/triple-flip.json")
            .or_else(|_| {
                std::fs::read_to_string(concat!(
                    env!("CARGO_MANIFEST_DIR"),
                    "/../../assets/presets/triple-flip.json"
                ))
            })
            .unwrap(),
    )
    .unwrap();
    for want in [true, false] {
        let k = certified.iter().position(|&c| c == want).unwrap();
        let r = &rows[k];
        let (kp, ki): (f64, f64) = (r[2].parse().unwrap(), r[3].parse().unwrap());
        let mut cfg = preset.clone();
        cfg["controller"] = map_controller(&map, kp, ki);
        let file = d.join(format!("node-{k}.json"));
        std::fs::write(&file, cfg.to_string()).unwrap();
        let o = aerobat()
            .args([
                "certify",
                "--summary",
                "json",
                "--gamma",
                &gamma.to_string(),
            ])
            .arg(&file)
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let rep: Value = serde_json::from_slice(&o.stdout).unwrap();
        assert_eq!(rep["certified"], want, "{r:?}");
        let num = |s: &str| (!s.is_empty()).then(|| s.parse::<f64>().unwrap());
        assert_eq!(rep["decay_rate_per_s"].as_f64(), num(&r[5]), "{r:?}");
        assert_eq!(rep["rho_bound_rad"].as_f64(), num(&r[6]), "{r:?}");
        assert_eq!(rep["margin"].as_f64(), num(&r[7]), "{r:?}");
    }

    // the Parquet file holds the CSV's rows
    let reader = SerializedFileReader::new(std::fs::File::open(&pq).unwrap()).unwrap();
    let meta = reader.metadata().file_metadata();
    assert!(
        meta.key_value_metadata()
            .unwrap()
            .iter()
            .any(|kv| kv.key == "aerobat.region"
                && kv.value.as_deref().unwrap_or("").contains("kind = bound"))
    );
    let got: Vec<(i64, i64, f64, Option<bool>)> = reader
        .get_row_iter(None)
        .unwrap()
        .map(|row| {
            let row = row.unwrap();
            let f: Vec<&Field> = row.get_column_iter().map(|(_, f)| f).collect();
            match (f[0], f[1], f[2], f[4]) {
                (Field::Long(ix), Field::Long(iy), Field::Double(x), c) => (
                    *ix,
                    *iy,
                    *x,
                    match c {
                        Field::Bool(b) => Some(*b),
                        _ => None,
                    },
                ),
                other => panic!("{other:?}"),
            }
        })
        .collect();
    assert_eq!(got.len(), 36);
    for (g, r) in got.iter().zip(&rows) {
        assert_eq!(g.0.to_string(), r[0]);
        assert_eq!(g.1.to_string(), r[1]);
        assert_eq!(g.2, r[2].parse::<f64>().unwrap());
        assert_eq!(g.3, Some(r[4] == "true"));
    }

    // the PNG is the requested size and not blank
    let img = aerobat_render::RgbaImage::from_png(&std::fs::read(&png).unwrap()).unwrap();
    assert_eq!((img.width(), img.height()), (600, 450));
    let colours: std::collections::HashSet<[u8; 4]> = (0..600)
        .step_by(7)
        .flat_map(|x| (0..450).step_by(7).map(move |y| (x, y)))
        .filter_map(|(x, y)| img.pixel(x, y))
        .collect();
    assert!(colours.len() > 10, "{} colours", colours.len());
}

/// The triple flip's linear gains with `K_P,2`, `K_I,2` set.
fn map_controller(map: &Value, kp: f64, ki: f64) -> Value {
    assert_eq!(map["controller"], "linear");
    let v = aerobat_sim::vehicle::builtin("crazyflie2").unwrap();
    let mut g = aerobat_sim::control::LinearGains::default_for(&v);
    g.k_p[1] = kp;
    g.k_i[1] = ki;
    serde_json::to_value(aerobat_sim::control::ControllerConfig::Linear(g)).unwrap()
}

#[test]
fn bad_options_name_the_option() {
    let d = out_dir();
    let out = d.join("bad.csv").display().to_string();
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (
            vec!["--x", "controller.nope=1:2", "--y", Y, "--out", &out],
            "--x: x.field",
        ),
        (
            vec![
                "--x",
                "controller.k_p[1]=1:2:cubic",
                "--y",
                Y,
                "--out",
                &out,
            ],
            "--x",
        ),
        (
            vec!["--x", "controller.k_p[1]", "--y", Y, "--out", &out],
            "--x",
        ),
        (
            vec![
                "--x",
                X,
                "--y",
                "controller.k_i[1]=1e-8:0.5:log",
                "--out",
                &out,
            ],
            "--y: y.hi",
        ),
        (vec!["--x", X, "--y", Y, "--n", "101", "--out", &out], "--n"),
        (
            vec!["--x", X, "--y", Y, "--gamma", "fast", "--out", &out],
            "--gamma",
        ),
        (
            vec!["--x", X, "--y", Y, "--gamma=-5", "--out", &out],
            "--gamma",
        ),
        (vec!["--x", X, "--y", Y, "--out", "map.txt"], "--out"),
        (vec!["--x", X, "--y", Y], "--out"),
        (
            vec!["--x", X, "--y", Y, "--size", "big", "--out", &out],
            "--size",
        ),
    ];
    for (args, want) in cases {
        let o = aerobat()
            .args(["region", "assets/presets/triple-flip.json"])
            .args(&args)
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(want), "{args:?}: expected {want:?} in {err}");
    }
    assert!(!Path::new(&out).exists(), "no file written on bad input");
    // the fields list names units and ranges
    let o = aerobat()
        .args(["region", "assets/presets/triple-flip.json", "--list-fields"])
        .output()
        .unwrap();
    assert!(o.status.success());
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(text.contains("controller.lambda_per_s  λ [1/s]"), "{text}");
}
