//! `aerobat reproduce`: docs/reproduction.md is what the command prints
//! today (regenerated with the runs the file records), and bad `--runs` exits
//! with code 2 naming the option.
#![allow(clippy::unwrap_used)]

use std::process::Command;

fn aerobat() -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_aerobat"));
    c.current_dir(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."));
    c
}

/// The `--runs N` the checked-in report says it was generated with.
fn recorded_runs(doc: &str) -> u32 {
    let key = "aerobat reproduce --runs ";
    let at = doc.find(key).expect("the report records its command") + key.len();
    doc[at..]
        .split_whitespace()
        .next()
        .and_then(|n| n.parse().ok())
        .expect("a number of runs")
}

#[test]
fn the_checked_in_reproduction_report_is_current() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../docs/reproduction.md");
    let doc = std::fs::read_to_string(path).unwrap();
    let runs = recorded_runs(&doc);
    let o = aerobat()
        .args([
            "reproduce",
            "--runs",
            &runs.to_string(),
            "--summary",
            "markdown",
        ])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let now = String::from_utf8(o.stdout).unwrap();
    assert!(
        now == doc,
        "docs/reproduction.md is stale: regenerate it with `{}`",
        aerobat_analysis::reproduction::doc_command(runs)
    );
}

#[test]
fn bad_runs_exit_2_naming_the_option() {
    for bad in ["0", "21"] {
        let o = aerobat()
            .args(["reproduce", "--runs", bad])
            .output()
            .unwrap();
        assert_eq!(o.status.code(), Some(2));
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains("--runs") && err.contains("1 to 20"), "{err}");
    }
}
