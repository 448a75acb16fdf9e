//! The committed reference reports are what this program produces: each of
//! `reports/seed-tangent`, `reports/seed-curved` and `reports/seed-fig5` is
//! regenerated from its study and every CSV table is compared cell by cell
//! with the committed one (`wall_time_s` aside, the one column that varies
//! from run to run).
//!
//! Numbers agree within a relative tolerance: 1e-6 for the vertical study
//! (its Newton iteration converges to 1e-9 of the wheel load, so only the
//! last digits of a different CPU's floating-point path can move), 1e-3 for
//! the full 3D studies (their Newton tolerance is 1e-4 of the wheel load, so
//! one iterate more or less on another CPU moves a maximum by that order).
//! `VOIDTRACK_REFERENCE_RTOL=1e-9` makes the check as strict as a refactor
//! on one machine needs. When a change is meant to move the numbers,
//! regenerate the report with the command in `reports/README.md` and commit
//! it with the change.

use crate::cli::voidtrack;
use std::path::{Path, PathBuf};

fn rtol(default: f64) -> f64 {
    std::env::var("VOIDTRACK_REFERENCE_RTOL")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(default)
}

fn read(path: &Path) -> (Vec<String>, Vec<Vec<String>>) {
    let mut rdr = csv::Reader::from_path(path)
        .unwrap_or_else(|e| panic!("{}: cannot read: {e}", path.display()));
    let headers = rdr
        .headers()
        .unwrap()
        .iter()
        .map(String::from)
        .collect::<Vec<_>>();
    let rows = rdr
        .records()
        .map(|r| r.unwrap().iter().map(String::from).collect())
        .collect();
    (headers, rows)
}

/// The cells of `new` that differ from `old` beyond `tol` (relative), as
/// messages; empty when the tables agree.
fn differences(name: &str, old: &Path, new: &Path, tol: f64) -> Vec<String> {
    let (ho, ro) = read(old);
    let (hn, rn) = read(new);
    if ho != hn {
        return vec![format!("{name}: columns {ho:?} became {hn:?}")];
    }
    if ro.len() != rn.len() {
        return vec![format!("{name}: {} rows became {}", ro.len(), rn.len())];
    }
    let mut out = Vec::new();
    for (i, (a, b)) in ro.iter().zip(&rn).enumerate() {
        for (j, col) in ho.iter().enumerate() {
            if col == "wall_time_s" || a[j] == b[j] {
                continue;
            }
            let same = match (a[j].parse::<f64>(), b[j].parse::<f64>()) {
                (Ok(x), Ok(y)) => {
                    (x - y).abs() <= tol * x.abs().max(y.abs()) || (x.is_nan() && y.is_nan())
                }
                _ => false,
            };
            if !same {
                out.push(format!(
                    "{name} row {} column {col}: {} became {}",
                    i + 1,
                    a[j],
                    b[j]
                ));
            }
        }
    }
    out
}

fn csv_files(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".csv"))
        .collect();
    v.sort();
    v
}

/// Regenerates `reports/STUDY` into a temporary folder and compares its tables.
fn regenerates_unchanged(study: &str, default_tol: f64) {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let committed = root.join("reports").join(study);
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("report");
    let status = voidtrack()
        .current_dir(&root)
        .arg("run")
        .arg(format!("scenarios/studies/{study}.yaml"))
        .arg("--out")
        .arg(&out)
        .arg("--results")
        .arg(tmp.path().join("results"))
        .output()
        .unwrap();
    assert_eq!(
        status.status.code(),
        Some(0),
        "{}{}",
        String::from_utf8_lossy(&status.stdout),
        String::from_utf8_lossy(&status.stderr)
    );
    let old = csv_files(&committed);
    assert!(!old.is_empty(), "{} holds no tables", committed.display());
    assert_eq!(old, csv_files(&out), "the set of tables of {study} changed");
    let tol = rtol(default_tol);
    let diffs: Vec<String> = old
        .iter()
        .flat_map(|f| differences(f, &committed.join(f), &out.join(f), tol))
        .collect();
    assert!(
        diffs.is_empty(),
        "reports/{study} no longer regenerates within {tol:e} relative ({} cells differ); if the change is meant, regenerate it with `cargo run --release -- run scenarios/studies/{study}.yaml --out reports/{study}`:\n{}",
        diffs.len(),
        diffs
            .iter()
            .take(20)
            .cloned()
            .collect::<Vec<_>>()
            .join("\n")
    );
}

#[test]
fn the_comparison_finds_a_changed_cell() {
    let tmp = tempfile::tempdir().unwrap();
    let (a, b) = (tmp.path().join("a.csv"), tmp.path().join("b.csv"));
    std::fs::write(&a, "x,wall_time_s,name\n1.0,3,v\n").unwrap();
    std::fs::write(&b, "x,wall_time_s,name\n1.0000001,4,v\n").unwrap();
    assert!(differences("t", &a, &b, 1e-9).len() == 1);
    assert!(differences("t", &a, &b, 1e-6).is_empty());
    std::fs::write(&b, "x,wall_time_s,name\n1.0,4,w\n").unwrap();
    assert!(differences("t", &a, &b, 1.0).len() == 1);
}

#[test]
fn seed_tangent_report_regenerates_unchanged() {
    regenerates_unchanged("seed-tangent", 1e-6);
}

#[test]
fn seed_curved_report_regenerates_unchanged() {
    regenerates_unchanged("seed-curved", 1e-3);
}

#[test]
fn seed_fig5_report_regenerates_unchanged() {
    regenerates_unchanged("seed-fig5", 1e-3);
}
