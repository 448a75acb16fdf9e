//! Wheel–rail contact: generated profiles against the reference files, the
//! geometry from files against the geometry from definitions, and the
//! `voidtrack contact` commands.
//!
//! The reference files (the Manchester benchmark's S1002 and UIC60
//! profiles) are read from the shared data beside the repository
//! ([`REFERENCE_PROFILES`]), never copied into it. Where they are missing,
//! the tests that need them print "skipped" and pass on a developer's
//! machine, and fail under `CI=true` with a message that names the missing
//! files and the folder searched.

use std::path::{Path, PathBuf};
use voidtrack::contact::profile::{Profile, ProfileKind, ReadOptions, read_profile};
use voidtrack::contact::{rail60e1, s1002};

/// The reference profiles (the Manchester benchmark files), read from the
/// shared data beside the repository: they are not copied into it.
const REFERENCE_PROFILES: &str = "../shared/data/profiles";

/// The files of [`REFERENCE_PROFILES`] the tests read.
const REFERENCE_FILES: [&str; 3] = [
    "MBench_S1002_v3.prw",
    "MBench_UIC60_v3.prr",
    "MBench_UIC60_v3.ban",
];

/// Whether the tests run under CI (`CI=true`, as CI services set it; `1`
/// too), where missing reference data is a failure, not a skip.
fn under_ci() -> bool {
    std::env::var("CI").is_ok_and(|v| v.eq_ignore_ascii_case("true") || v == "1")
}

/// `dir` when it holds every one of `files`; otherwise what is missing and
/// where it was looked for: an error under CI, else None after a
/// "skipped" message.
fn locate(dir: &Path, files: &[&str], ci: bool) -> Result<Option<PathBuf>, String> {
    let missing: Vec<&str> = files
        .iter()
        .copied()
        .filter(|f| !dir.join(f).is_file())
        .collect();
    if missing.is_empty() {
        return Ok(Some(dir.to_path_buf()));
    }
    let what = format!(
        "reference profiles missing: {} not found in {} (the shared data beside the repository, {REFERENCE_PROFILES})",
        missing.join(", "),
        dir.display()
    );
    if ci {
        Err(format!(
            "{what}; under CI=true the reference data is required, so this test fails instead of skipping"
        ))
    } else {
        eprintln!("skipped: {what}");
        Ok(None)
    }
}

/// The reference profiles folder; None (with a "skipped" message) when it
/// is absent, a panic saying what is missing under CI.
fn reference_dir() -> Option<PathBuf> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(REFERENCE_PROFILES);
    locate(&dir, &REFERENCE_FILES, under_ci()).unwrap_or_else(|e| panic!("{e}"))
}

/// Missing reference data skips on a developer's machine and fails under
/// CI, naming the missing files and the folder searched.
#[test]
fn missing_reference_data_fails_under_ci() {
    let nowhere = tempfile::tempdir().unwrap();
    let dir = nowhere.path().join("profiles");
    assert_eq!(locate(&dir, &REFERENCE_FILES, false), Ok(None));
    let e = locate(&dir, &REFERENCE_FILES, true).unwrap_err();
    assert!(
        e.contains("MBench_S1002_v3.prw, MBench_UIC60_v3.prr, MBench_UIC60_v3.ban")
            && e.contains(&dir.display().to_string())
            && e.contains("CI=true"),
        "{e}"
    );
    // One file missing is named alone.
    std::fs::create_dir(&dir).unwrap();
    for f in &REFERENCE_FILES[..2] {
        std::fs::write(dir.join(f), "").unwrap();
    }
    let e = locate(&dir, &REFERENCE_FILES, true).unwrap_err();
    assert!(e.contains("missing: MBench_UIC60_v3.ban not found"), "{e}");
    std::fs::write(dir.join(REFERENCE_FILES[2]), "").unwrap();
    assert_eq!(locate(&dir, &REFERENCE_FILES, true), Ok(Some(dir.clone())));
}

/// Largest distance (m) from each point of `reference` within `range` (η) to
/// the polyline of `generated`, after translating `reference` by `shift`.
fn max_normal_distance(
    generated: &Profile,
    reference: &Profile,
    shift: [f64; 2],
    range: (f64, f64),
) -> (f64, f64) {
    let g = generated.xy();
    let mut worst: f64 = 0.0;
    let mut sum2 = 0.0;
    let mut n = 0;
    for p in reference.xy() {
        let q = [p[0] + shift[0], p[1] + shift[1]];
        if q[0] < range.0 || q[0] > range.1 {
            continue;
        }
        let d = distance_to_polyline(&g, q);
        if !d.is_finite() {
            continue;
        }
        worst = worst.max(d);
        sum2 += d * d;
        n += 1;
    }
    (worst, (sum2 / n as f64).sqrt())
}

fn closest_on_polyline(g: &[[f64; 2]], q: [f64; 2]) -> [f64; 2] {
    let k = g.partition_point(|p| p[0] < q[0] - 0.003);
    let mut best = [f64::INFINITY, f64::INFINITY];
    let mut bd = f64::INFINITY;
    for w in g[k.saturating_sub(1)..].windows(2) {
        if w[0][0] > q[0] + 0.003 {
            break;
        }
        let (a, b) = (w[0], w[1]);
        let (dx, dz) = (b[0] - a[0], b[1] - a[1]);
        let t = (((q[0] - a[0]) * dx + (q[1] - a[1]) * dz) / (dx * dx + dz * dz)).clamp(0.0, 1.0);
        let c = [a[0] + t * dx, a[1] + t * dz];
        let d = (c[0] - q[0]).hypot(c[1] - q[1]);
        if d < bd {
            bd = d;
            best = c;
        }
    }
    best
}

fn distance_to_polyline(g: &[[f64; 2]], q: [f64; 2]) -> f64 {
    let c = closest_on_polyline(g, q);
    (c[0] - q[0]).hypot(c[1] - q[1])
}

/// The translation that best fits `reference` onto `generated` (iterated
/// closest points, translation only).
fn fit_translation(generated: &Profile, reference: &Profile, range: (f64, f64)) -> [f64; 2] {
    let g = generated.xy();
    // Start by matching the highest points.
    let top = |p: &Profile| *p.xy().iter().min_by(|a, b| a[1].total_cmp(&b[1])).unwrap();
    let (tg, tr) = (top(generated), top(reference));
    let mut t = [tg[0] - tr[0], tg[1] - tr[1]];
    for _ in 0..200 {
        let (mut sx, mut sz, mut n) = (0.0, 0.0, 0.0);
        for p in reference.xy() {
            let q = [p[0] + t[0], p[1] + t[1]];
            if q[0] < range.0 || q[0] > range.1 {
                continue;
            }
            let c = closest_on_polyline(&g, q);
            if !c[0].is_finite() {
                continue;
            }
            sx += c[0] - q[0];
            sz += c[1] - q[1];
            n += 1.0;
        }
        t[0] += sx / n;
        t[1] += sz / n;
        if (sx / n).hypot(sz / n) < 1e-10 {
            break;
        }
    }
    t
}

/// The generated S1002 (EN 13715 definition) lies on the Manchester
/// benchmark's SIMPACK file to within 2 µm over the whole file.
#[test]
fn generated_s1002_matches_reference_file() {
    let Some(dir) = reference_dir() else { return };
    let file = read_profile(
        &dir.join("MBench_S1002_v3.prw"),
        ProfileKind::Wheel,
        &ReadOptions::default(),
    )
    .unwrap();
    let (lo, hi) = file.lateral_range();
    assert!(
        lo < -0.069 && hi > 0.059,
        "the file covers the profile: {lo} {hi}"
    );
    let (worst, rms) = max_normal_distance(&s1002::profile(), &file, [0.0, 0.0], (lo, hi));
    assert!(worst < 2e-6, "max normal distance {} mm", worst * 1e3);
    assert!(rms < 0.5e-6, "rms {} mm", rms * 1e3);
}

/// The generated 60E1 (EN 13674-1 arcs) inclined at 1 in 40 lies on the
/// benchmark's UIC60 files (SIMPACK and MiniProf, the same points) to within
/// 0.03 mm over the running surface (down to 30 mm below the top), once the
/// files' origin is matched: it is the top of the inclined rail (their header
/// says "reference point not SIMPACK standard"), which the fit finds.
#[test]
fn generated_60e1_matches_reference_files() {
    let Some(dir) = reference_dir() else { return };
    let opts = ReadOptions::default();
    let prr = read_profile(&dir.join("MBench_UIC60_v3.prr"), ProfileKind::Rail, &opts).unwrap();
    let ban = read_profile(&dir.join("MBench_UIC60_v3.ban"), ProfileKind::Rail, &opts).unwrap();
    assert_eq!(prr.points.len(), ban.points.len());
    for (a, b) in prr.points.iter().zip(&ban.points) {
        assert!((a.lateral - b.lateral).abs() < 1e-9 && (a.vertical - b.vertical).abs() < 1e-9);
    }
    let alpha = (1.0f64 / 40.0).atan();
    let generated = rail60e1::profile().rotated(-alpha);
    let (lo, hi) = generated.lateral_range();
    let shallow = Profile {
        points: prr
            .points
            .iter()
            .filter(|p| p.vertical < 0.030)
            .copied()
            .collect(),
        ..prr.clone()
    };
    let t = fit_translation(&generated, &shallow, (lo, hi));
    let top = [
        rail60e1::CROWN_RADIUS * alpha.sin(),
        -rail60e1::CROWN_RADIUS * (1.0 - alpha.cos()),
    ];
    assert!(
        (t[0] - top[0]).abs() < 0.05e-3 && (t[1] - top[1]).abs() < 0.05e-3,
        "fitted origin {t:?}, top {top:?}"
    );
    let (worst, rms) = max_normal_distance(&generated, &shallow, t, (lo, hi));
    assert!(worst < 0.03e-3, "max normal distance {} mm", worst * 1e3);
    assert!(rms < 0.02e-3, "rms {} mm", rms * 1e3);
}

/// The wheelset geometry from the benchmark files (rail already inclined)
/// agrees with the one from the generated profiles: flange contact from the
/// same shift, rolling radius difference within 0.3 % in flange contact, and
/// the equivalent conicity at 3 mm within 5 % (the tread contact of S1002 on
/// a 1:40 rail is nearly conformal, so the files' 0.01–0.02 mm differences
/// in the rail show there).
#[test]
fn geometry_from_files_matches_generated() {
    use voidtrack::contact::geometry::{
        GeometryConfig, Slot, TrackLayout, WheelsetGeometry, equivalent_conicity,
    };
    let Some(dir) = reference_dir() else { return };
    let opts = ReadOptions::default();
    let w = read_profile(&dir.join("MBench_S1002_v3.prw"), ProfileKind::Wheel, &opts).unwrap();
    let r = read_profile(&dir.join("MBench_UIC60_v3.prr"), ProfileKind::Rail, &opts).unwrap();
    let cfg = GeometryConfig::default();
    let generated =
        WheelsetGeometry::symmetric(&s1002::profile(), &rail60e1::profile(), &cfg).unwrap();
    let already_inclined = GeometryConfig {
        track: TrackLayout {
            inclination: 0.0,
            ..cfg.track
        },
        ..cfg
    };
    let file = WheelsetGeometry::symmetric(&w, &r, &already_inclined).unwrap();
    let a = generated.rigid_table(-0.012, 0.012, 1e-4).unwrap();
    let b = file.rigid_table(-0.012, 0.012, 1e-4).unwrap();
    let onset = |rows: &[voidtrack::contact::WheelsetRow]| {
        rows.iter()
            .find(|r| r.shift > 0.0 && r.right.closest().unwrap().slot == Slot::Flange)
            .unwrap()
            .shift
    };
    assert!(
        (onset(&a) - onset(&b)).abs() < 0.15e-3,
        "flange contact from {} vs {} mm",
        onset(&a) * 1e3,
        onset(&b) * 1e3
    );
    for (x, y) in a.iter().zip(&b).filter(|(x, _)| x.shift.abs() >= 0.007) {
        let (dx, dy) = (
            x.rolling_radius_difference().unwrap(),
            y.rolling_radius_difference().unwrap(),
        );
        assert!(
            (dx - dy).abs() < 3e-3 * dx.abs(),
            "Δr at {} mm: {} vs {} mm",
            x.shift * 1e3,
            dx * 1e3,
            dy * 1e3
        );
    }
    let (la, lb) = (
        equivalent_conicity(&a, 0.003).unwrap(),
        equivalent_conicity(&b, 0.003).unwrap(),
    );
    assert!((la - lb).abs() < 0.05 * la, "λ(3 mm) {la} vs {lb}");
}

// ------------------------------------------------------------------ CLI

use crate::cli::voidtrack;

fn json(out: &std::process::Output) -> serde_json::Value {
    assert!(
        out.status.success(),
        "stderr: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout)
        .unwrap_or_else(|e| panic!("not JSON ({e}): {}", String::from_utf8_lossy(&out.stdout)))
}

/// `contact hertz --json` prints exactly the fields, with its
/// reference values.
#[test]
fn cli_hertz_reference_case() {
    let out = voidtrack()
        .args([
            "contact",
            "hertz",
            "--wheel-radius",
            "0.46m",
            "--rail-radius",
            "0.3m",
            "--load",
            "100kN",
            "--json",
        ])
        .output()
        .unwrap();
    let v = json(&out);
    let keys: Vec<&str> = v.as_object().unwrap().keys().map(|k| k.as_str()).collect();
    assert_eq!(keys.len(), 5);
    for k in ["a_mm", "b_mm", "approach_mm", "p0_mpa", "c_h_n_per_m1p5"] {
        assert!(keys.contains(&k), "missing {k} in {keys:?}");
    }
    assert!((v["a_mm"].as_f64().unwrap() - 7.16).abs() < 0.005);
    assert!((v["b_mm"].as_f64().unwrap() - 5.39).abs() < 0.005);
    assert!((v["approach_mm"].as_f64().unwrap() - 0.104).abs() < 0.0005);
    assert!((v["c_h_n_per_m1p5"].as_f64().unwrap() / 9.41e10 - 1.0).abs() < 1e-3);
    let out = voidtrack()
        .args([
            "contact",
            "hertz",
            "--wheel-radius",
            "0.5m",
            "--rail-radius",
            "300mm",
            "--wheel-lateral-radius",
            "flat",
            "--load",
            "100kN",
            "--young",
            "210GPa",
            "--poisson",
            "0.3",
            "--json",
        ])
        .output()
        .unwrap();
    assert!((json(&out)["c_h_n_per_m1p5"].as_f64().unwrap() / 9.63e10 - 1.0).abs() < 1e-3);
    // A concave wheel tighter than the rail is refused, exit code 2.
    let out = voidtrack()
        .args([
            "contact",
            "hertz",
            "--wheel-radius",
            "0.5m",
            "--rail-radius",
            "0.3m",
            "--wheel-lateral-radius",
            "-0.2m",
            "--load",
            "100kN",
        ])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("concave"));
}

/// `contact creep --json` prints the fields; the linear method is
/// FASTSIM's small-creepage limit; a bad grid is an error.
#[test]
fn cli_creep() {
    let base = [
        "contact",
        "creep",
        "--a",
        "7.26mm",
        "--b",
        "5.16mm",
        "--load",
        "90kN",
        "--mu",
        "0.3",
        "--poisson",
        "0.28",
        "--shear-modulus",
        "82GPa",
    ];
    let run = |extra: &[&str]| {
        let mut args: Vec<&str> = base.to_vec();
        args.extend_from_slice(extra);
        voidtrack().args(&args).output().unwrap()
    };
    let v = json(&run(&[
        "--xi", "0.002", "--eta", "0.003", "--spin", "0.1/m", "--json",
    ]));
    let keys: Vec<&str> = v.as_object().unwrap().keys().map(|k| k.as_str()).collect();
    assert_eq!(keys, vec!["fx_n", "fy_n", "mz_nm"]);
    let (fx, fy) = (v["fx_n"].as_f64().unwrap(), v["fy_n"].as_f64().unwrap());
    assert!(fx < 0.0 && fy < 0.0, "forces oppose the creepages");
    assert!(fx.hypot(fy) <= 0.3 * 90e3 * 1.001, "bounded by μN");
    let fine = json(&run(&[
        "--xi", "0.002", "--eta", "0.003", "--spin", "0.1/m", "--grid", "400x100", "--json",
    ]));
    assert!((fine["fx_n"].as_f64().unwrap() / fx - 1.0).abs() < 0.01);
    let small = [
        "--xi", "1e-7", "--eta", "-2e-7", "--spin", "1e-5/m", "--json",
    ];
    let f = json(&run(&[&small[..], &["--grid", "400x400"]].concat()));
    let l = json(&run(&[&small[..], &["--method", "linear"]].concat()));
    for k in ["fx_n", "fy_n", "mz_nm"] {
        let (a, b) = (f[k].as_f64().unwrap(), l[k].as_f64().unwrap());
        assert!(
            (a - b).abs() <= 2e-3 * b.abs(),
            "{k}: fastsim {a} linear {b}"
        );
    }
    let out = run(&["--xi", "0.001", "--grid", "40"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("NXxNY"));
}

/// `contact geometry` writes one CSV row per shift with snake_case,
/// unit-suffixed columns, antisymmetric Δr, and prints the conicity; the
/// same from the benchmark's profile files.
#[test]
fn cli_geometry() {
    let dir = tempfile::tempdir().unwrap();
    let csv_path = dir.path().join("G.csv");
    let out = voidtrack()
        .args([
            "contact",
            "geometry",
            "--wheel",
            "s1002",
            "--rail",
            "60e1",
            "--inclination",
            "1:40",
            "--gauge",
            "1435mm",
            "--shift",
            "-15mm..15mm",
            "--step",
            "0.5mm",
            "--out",
        ])
        .arg(&csv_path)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let stdout = String::from_utf8_lossy(&out.stdout);
    let line = stdout
        .lines()
        .find(|l| l.contains("equivalent conicity at 3.0 mm"))
        .expect("conicity printed");
    let lambda: f64 = line.rsplit(' ').next().unwrap().parse().unwrap();
    assert!(lambda > 0.1 && lambda < 0.3, "{line}");
    let mut rdr = csv::Reader::from_path(&csv_path).unwrap();
    let header: Vec<String> = rdr.headers().unwrap().iter().map(String::from).collect();
    for col in [
        "shift_mm",
        "roll_mrad",
        "vertical_mm",
        "delta_r_mm",
        "left_radius_mm",
        "right_angle_deg",
        "right_c_h_n_per_m1p5",
        "right_second_clearance_mm",
    ] {
        assert!(header.iter().any(|h| h == col), "missing column {col}");
    }
    let rows: Vec<csv::StringRecord> = rdr.records().map(|r| r.unwrap()).collect();
    assert_eq!(rows.len(), 61);
    let col = |name: &str| header.iter().position(|h| h == name).unwrap();
    let dr = |r: &csv::StringRecord| r[col("delta_r_mm")].parse::<f64>().unwrap();
    for i in 0..rows.len() {
        let j = rows.len() - 1 - i;
        assert!(
            (dr(&rows[i]) + dr(&rows[j])).abs() < 1e-5,
            "Δr antisymmetric"
        );
    }
    // From the benchmark files (rail already inclined).
    if let Some(refs) = reference_dir() {
        let out = voidtrack()
            .args(["contact", "geometry", "--wheel"])
            .arg(refs.join("MBench_S1002_v3.prw"))
            .arg("--rail")
            .arg(refs.join("MBench_UIC60_v3.ban"))
            .args([
                "--inclination",
                "0",
                "--shift",
                "-10mm..10mm",
                "--step",
                "1mm",
                "--out",
            ])
            .arg(dir.path().join("F.csv"))
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
    // A broken file: the error names the file and the line, exit code 2.
    let bad = dir.path().join("bad.csv");
    std::fs::write(&bad, "y,z\n0,0\n1,0.01\n2,zero\n").unwrap();
    let out = voidtrack()
        .args(["contact", "geometry", "--wheel", "s1002", "--rail"])
        .arg(&bad)
        .args(["--shift", "0mm..1mm", "--step", "1mm", "--out"])
        .arg(dir.path().join("X.csv"))
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("bad.csv") && err.contains("line 4"), "{err}");
}
