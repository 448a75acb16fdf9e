//! The contracts that scripts and CI around the tool rely on: command
//! names and flags, the fields of every JSON the tool writes or prints, the
//! columns of every Parquet and CSV file, and the files a results or report
//! folder holds. Each test lists them as they are; a rename fails here.
//! Add to a list when a field is added; never take one away.

use crate::cli::voidtrack;
use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// Runs the binary; panics with its output unless the exit code is in `ok`.
fn run(args: &[&str], ok: &[i32]) -> String {
    let out = voidtrack().current_dir(root()).args(args).output().unwrap();
    let code = out.status.code().unwrap_or(-1);
    let stdout = String::from_utf8_lossy(&out.stdout).into_owned();
    assert!(
        ok.contains(&code),
        "voidtrack {args:?} exited {code}:\n{stdout}{}",
        String::from_utf8_lossy(&out.stderr)
    );
    stdout
}

fn same(what: &str, actual: BTreeSet<String>, expected: &[&str]) {
    let expected: BTreeSet<String> = expected.iter().map(|s| s.to_string()).collect();
    let missing: Vec<_> = expected.difference(&actual).collect();
    let added: Vec<_> = actual.difference(&expected).collect();
    assert!(
        missing.is_empty() && added.is_empty(),
        "{what}: missing {missing:?}, not in the contract list {added:?}"
    );
}

/// Every key path of a JSON value (`a.b`, `list[].c`).
fn key_paths(v: &serde_json::Value, prefix: &str, out: &mut BTreeSet<String>) {
    match v {
        serde_json::Value::Object(m) => {
            for (k, x) in m {
                let p = if prefix.is_empty() {
                    k.clone()
                } else {
                    format!("{prefix}.{k}")
                };
                out.insert(p.clone());
                key_paths(x, &p, out);
            }
        }
        serde_json::Value::Array(a) => {
            for x in a {
                key_paths(x, &format!("{prefix}[]"), out);
            }
        }
        _ => {}
    }
}

fn json_keys(text: &str) -> BTreeSet<String> {
    let v: serde_json::Value = serde_json::from_str(text).unwrap();
    let mut out = BTreeSet::new();
    key_paths(&v, "", &mut out);
    out
}

fn file_keys(path: &Path) -> BTreeSet<String> {
    json_keys(&std::fs::read_to_string(path).unwrap())
}

fn parquet_columns(path: &Path) -> BTreeSet<String> {
    voidtrack::table::read_parquet(path)
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
        .get_column_names()
        .iter()
        .map(|s| s.to_string())
        .collect()
}

fn csv_columns(path: &Path) -> BTreeSet<String> {
    csv::Reader::from_path(path)
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
        .headers()
        .unwrap()
        .iter()
        .map(String::from)
        .collect()
}

/// The flags and positional arguments of `voidtrack ARGS --help`.
fn flags(args: &[&str]) -> BTreeSet<String> {
    let mut a = args.to_vec();
    a.push("--help");
    let help = run(&a, &[0]);
    let mut out = BTreeSet::new();
    for line in help.lines() {
        let t = line.trim_start();
        if !line.starts_with("  ") {
            continue;
        }
        let first = t.split_whitespace().next().unwrap_or("");
        let first = first.trim_end_matches(',');
        if first.starts_with("--") {
            out.insert(first.to_string());
        } else if first.starts_with('-') {
            if let Some(long) = t.split_whitespace().nth(1)
                && long.starts_with("--")
            {
                out.insert(long.to_string());
            }
        } else if (first.starts_with('<') || first.starts_with('['))
            && first.chars().nth(1).is_some_and(|c| c.is_ascii_uppercase())
        {
            out.insert(first.to_string());
        }
    }
    out
}

#[test]
fn every_command_keeps_its_name_and_flags() {
    let table: &[(&[&str], &[&str])] = &[
        (&["files"], &["[NAME]", "--help"]),
        (
            &["static"],
            &[
                "--track",
                "--sleepers",
                "--elements-per-bay",
                "--ballast-stiffness",
                "--load",
                "--lateral-load",
                "--rail",
                "--void",
                "--layout",
                "--gap",
                "--no-gravity",
                "--json",
                "--help",
            ],
        ),
        (
            &["receptance"],
            &[
                "--track",
                "--sleepers",
                "--elements-per-bay",
                "--ballast-stiffness",
                "--direction",
                "--at",
                "--rail",
                "--from",
                "--to",
                "--step",
                "--out",
                "--max-work",
                "--help",
            ],
        ),
        (
            &["simulate"],
            &[
                "[FILE]",
                "--vehicle",
                "--track",
                "--speed",
                "--ballast-stiffness",
                "--layout",
                "--void",
                "--gap",
                "--sleepers",
                "--elements-per-bay",
                "--dt",
                "--contact",
                "--track-model",
                "--rail-ends",
                "--irregularity",
                "--mode",
                "--radius",
                "--cant",
                "--transition",
                "--curve-direction",
                "--friction",
                "--wheel-profile",
                "--rail-profile",
                "--lateral-irregularity",
                "--lead-in",
                "--no-histories",
                "--max-work",
                "--out",
                "--shard",
                "--help",
            ],
        ),
        (
            &["hunting"],
            &[
                "--vehicle",
                "--track",
                "--wheel",
                "--rail",
                "--friction",
                "--from",
                "--to",
                "--help",
                "--step",
                "--json",
                "--out",
            ],
        ),
        (
            &["check"],
            &[
                "--standard",
                "--layout",
                "--line-speed",
                "--track-class",
                "--radius",
                "--turnout",
                "--spacing",
                "--void-gap",
                "--json",
                "--help",
            ],
        ),
        (
            &["layouts"],
            &[
                "--standard",
                "--line-speed",
                "--track-class",
                "--radius",
                "--turnout",
                "--sleepers",
                "--violate",
                "--count",
                "--seed",
                "--spacing",
                "--void-gap",
                "--out",
                "--help",
            ],
        ),
        (&["contact"], &["--help"]),
        (
            &["contact", "geometry"],
            &[
                "--wheel",
                "--rail",
                "--inclination",
                "--gauge",
                "--back-to-back",
                "--wheel-radius",
                "--shift",
                "--step",
                "--amplitude",
                "--out",
                "--help",
            ],
        ),
        (
            &["contact", "hertz"],
            &[
                "--wheel-radius",
                "--rail-radius",
                "--wheel-lateral-radius",
                "--load",
                "--young",
                "--poisson",
                "--json",
                "--help",
            ],
        ),
        (
            &["contact", "creep"],
            &[
                "--a",
                "--b",
                "--load",
                "--mu",
                "--poisson",
                "--shear-modulus",
                "--xi",
                "--eta",
                "--spin",
                "--method",
                "--grid",
                "--json",
                "--help",
            ],
        ),
        (&["reduce"], &["<DIRS>...", "--out", "--help"]),
        (&["report"], &["<DIR>", "--out", "--help"]),
        (&["run"], &["[STUDY]", "--out", "--results", "--help"]),
        (
            &["assess"],
            &["<SITE>", "--json", "--out", "--traffic", "--help"],
        ),
        (
            &["assess-route"],
            &["<ROUTE>", "--out", "--shard", "--json", "--help"],
        ),
        (
            &["slurm"],
            &[
                "<TARGET>",
                "--tasks",
                "--out",
                "--partition",
                "--time",
                "--cpus-per-task",
                "--submit",
                "--help",
            ],
        ),
        (
            &["degrade"],
            &[
                "<SITE>",
                "--traffic",
                "--years",
                "--law",
                "--max-increment",
                "--out",
                "--json",
                "--help",
                "--variability",
                "--shard",
            ],
        ),
    ];
    for (args, expected) in table {
        let mut f = flags(args);
        f.remove("--version");
        same(&format!("voidtrack {}", args.join(" ")), f, expected);
    }
}

const MAX_FIELDS: &[&str] = &["position_m", "rail", "time_s", "value"];

fn summary_expected(full: bool) -> BTreeSet<String> {
    let mut v: BTreeSet<String> = [
        "ballast_stiffness_kn_per_mm",
        "cant_deficiency_mm",
        "cant_mm",
        "case",
        "characteristic_length_m",
        "contact",
        "dofs",
        "dt_s",
        "elements_per_bay",
        "end_zone_m",
        "max",
        "mode",
        "monitored_zone_m",
        "newton_iterations",
        "program",
        "radius_m",
        "rails",
        "rails.left",
        "rails.right",
        "sleepers",
        "sleepers[].index",
        "sleepers[].max_ballast_force_kn",
        "sleepers[].max_pad_force_kn",
        "sleepers[].max_rail_foot_stress_mpa",
        "sleepers[].position_m",
        "sleepers_count",
        "speed_kmh",
        "speed_mph",
        "steps",
        "track",
        "track_dofs",
        "track_model",
        "vehicle",
        "vehicle_dofs",
        "voids",
        "voids[].gap_mm",
        "voids[].sleeper",
        "wall_time_s",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    let mut wheel = vec!["wheel_rail_force_kn"];
    let mut sleeper = vec!["ballast_force_kn", "pad_force_kn", "rail_foot_stress_mpa"];
    if full {
        wheel.extend([
            "y_over_q",
            "lateral_force_kn",
            "y_over_q_peak",
            "contact_pressure_mpa",
        ]);
        sleeper.extend([
            "lateral_ballast_force_kn",
            "lateral_pad_force_kn",
            "rail_lateral_stress_mpa",
        ]);
        for s in [
            "sleepers[].max_lateral_ballast_force_kn",
            "sleepers[].max_lateral_pad_force_kn",
            "sleepers[].max_rail_lateral_stress_mpa",
        ] {
            v.insert(s.into());
        }
    }
    for (names, extra) in [
        (wheel, &["wheel", "wheelset"][..]),
        (sleeper, &["sleeper"][..]),
    ] {
        for q in names {
            v.insert(format!("max.{q}"));
            for f in MAX_FIELDS.iter().chain(extra) {
                v.insert(format!("max.{q}.{f}"));
            }
        }
    }
    // The rail stresses are maxima along the whole rail: their bay.
    v.insert("max.rail_foot_stress_mpa.bay".into());
    if full {
        v.insert("max.rail_lateral_stress_mpa.bay".into());
    }
    v
}

/// One vertical and one full 3D case simulated from flags.
fn cases() -> &'static (tempfile::TempDir, PathBuf, PathBuf) {
    static DIR: OnceLock<(tempfile::TempDir, PathBuf, PathBuf)> = OnceLock::new();
    DIR.get_or_init(|| {
        let t = tempfile::tempdir().unwrap();
        let (v, f) = (t.path().join("v"), t.path().join("f"));
        let (vs, fs) = (v.display().to_string(), f.display().to_string());
        run(
            &[
                "simulate",
                "--vehicle",
                "class91",
                "--speed",
                "100mph",
                "--void",
                "25:7mm",
                "--out",
                &vs,
            ],
            &[0],
        );
        run(
            &[
                "simulate",
                "--vehicle",
                "class91",
                "--speed",
                "125mph",
                "--radius",
                "1200m",
                "--cant",
                "150mm",
                "--void",
                "25:7mm",
                "--out",
                &fs,
            ],
            &[0],
        );
        (t, v, f)
    })
}

#[test]
fn a_case_folder_keeps_its_summary_fields_and_history_columns() {
    let (_, v, f) = cases();
    for (dir, full) in [(v, false), (f, true)] {
        let actual = file_keys(&dir.join("summary.json"));
        let expected = summary_expected(full);
        let e: Vec<&str> = expected.iter().map(String::as_str).collect();
        same(&format!("summary.json (full: {full})"), actual, &e);
        let mut wheels = vec![
            "time_s",
            "wheel",
            "wheelset",
            "rail",
            "position_m",
            "contact_force_kn",
        ];
        let mut sleepers = vec![
            "time_s",
            "sleeper",
            "position_m",
            "rail",
            "pad_force_kn",
            "ballast_force_kn",
            "rail_foot_stress_mpa",
        ];
        if full {
            wheels.extend(["lateral_force_kn", "y_over_q", "contact_pressure_mpa"]);
            sleepers.extend([
                "lateral_pad_force_kn",
                "lateral_ballast_force_kn",
                "rail_lateral_stress_mpa",
            ]);
        }
        same(
            "wheels.parquet",
            parquet_columns(&dir.join("wheels.parquet")),
            &wheels,
        );
        same(
            "sleepers.parquet",
            parquet_columns(&dir.join("sleepers.parquet")),
            &sleepers,
        );
    }
}

fn files_in(dir: &Path) -> BTreeSet<String> {
    std::fs::read_dir(dir)
        .unwrap()
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .collect()
}

#[test]
fn a_study_keeps_its_folders_tables_and_report_files() {
    let t = tempfile::tempdir().unwrap();
    let (rep, res) = (t.path().join("report"), t.path().join("results"));
    run(
        &[
            "run",
            "quick",
            "--out",
            &rep.display().to_string(),
            "--results",
            &res.display().to_string(),
        ],
        &[0, 1],
    );
    same(
        "results folder",
        files_in(&res),
        &[
            "cases",
            "cases.csv",
            "cases.parquet",
            "study.json",
            "tables",
        ],
    );
    for f in ["cases.parquet", "cases.csv"] {
        let p = res.join(f);
        let cols = if f.ends_with(".csv") {
            csv_columns(&p)
        } else {
            parquet_columns(&p)
        };
        same(
            &format!("results/{f} (the case list)"),
            cols,
            CASE_LIST_COLUMNS,
        );
    }
    same(
        "study.json",
        file_keys(&res.join("study.json")),
        STUDY_JSON_KEYS,
    );
    let cases = files_in(&res.join("cases"));
    assert!(
        cases.iter().all(|n| n.ends_with(".parquet")) && cases.len() == 2,
        "{cases:?}"
    );
    for c in &cases {
        same(
            "cases/*.parquet",
            parquet_columns(&res.join("cases").join(c)),
            CASE_RESULT_COLUMNS,
        );
    }
    let tables = res.join("tables");
    for (name, cols) in TABLES {
        same(
            &format!("tables/{name}.parquet"),
            parquet_columns(&tables.join(format!("{name}.parquet"))),
            cols,
        );
        same(
            &format!("tables/{name}.csv"),
            csv_columns(&tables.join(format!("{name}.csv"))),
            cols,
        );
    }
    same(
        "tables/study.json",
        file_keys(&tables.join("study.json")),
        STUDY_JSON_KEYS,
    );
    same("report folder", files_in(&rep), REPORT_FILES);
    same(
        "limit-checks.csv",
        csv_columns(&rep.join("limit-checks.csv")),
        LIMIT_CHECK_COLUMNS,
    );
    same(
        "compliance.csv",
        csv_columns(&rep.join("compliance.csv")),
        COMPLIANCE_COLUMNS,
    );
    same(
        "receptance.csv",
        csv_columns(&rep.join("receptance.csv")),
        RECEPTANCE_COLUMNS,
    );
}

#[test]
fn json_printed_by_commands_keeps_its_fields() {
    let assess = run(&["assess", "example-site", "--json"], &[0, 1]);
    same("assess --json", json_keys(&assess), ASSESS_JSON_KEYS);
    let check = run(
        &[
            "check",
            "--standard",
            "network-rail",
            "--layout",
            "SSVSVSS",
            "--line-speed",
            "90mph",
            "--radius",
            "tangent",
            "--json",
        ],
        &[1],
    );
    same("check --json", json_keys(&check), CHECK_JSON_KEYS);
    let stat = run(
        &[
            "static",
            "--load",
            "107.5kN@16.25m",
            "--void",
            "25:7mm",
            "--json",
        ],
        &[0],
    );
    same("static --json", json_keys(&stat), STATIC_JSON_KEYS);
    let hertz = run(
        &[
            "contact",
            "hertz",
            "--wheel-radius",
            "0.46m",
            "--rail-radius",
            "0.3m",
            "--load",
            "100kN",
            "--json",
        ],
        &[0],
    );
    same("contact hertz --json", json_keys(&hertz), HERTZ_JSON_KEYS);
    let creep = run(
        &[
            "contact", "creep", "--a", "6mm", "--b", "4mm", "--load", "100kN", "--mu", "0.3",
            "--xi", "0.001", "--json",
        ],
        &[0],
    );
    same("contact creep --json", json_keys(&creep), CREEP_JSON_KEYS);
}

#[test]
fn files_written_by_out_keep_their_columns() {
    let t = tempfile::tempdir().unwrap();
    let rec = t.path().join("rec.csv");
    run(
        &[
            "receptance",
            "--step",
            "50Hz",
            "--out",
            &rec.display().to_string(),
        ],
        &[0],
    );
    same(
        "receptance --out",
        csv_columns(&rec),
        RECEPTANCE_OUT_COLUMNS,
    );
    let geo = t.path().join("geo.csv");
    run(
        &[
            "contact",
            "geometry",
            "--wheel",
            "s1002",
            "--rail",
            "60e1",
            "--shift=-5mm..5mm",
            "--step",
            "1mm",
            "--out",
            &geo.display().to_string(),
        ],
        &[0],
    );
    same(
        "contact geometry --out",
        csv_columns(&geo),
        GEOMETRY_COLUMNS,
    );
    let lay = t.path().join("layouts.yaml");
    run(
        &[
            "layouts",
            "--standard",
            "network-rail",
            "--line-speed",
            "125mph",
            "--radius",
            "tangent",
            "--sleepers",
            "50",
            "--violate",
            "in_length",
            "--count",
            "2",
            "--out",
            &lay.display().to_string(),
        ],
        &[0],
    );
    let v: serde_json::Value =
        serde_yaml::from_str(&std::fs::read_to_string(&lay).unwrap()).unwrap();
    let mut keys = BTreeSet::new();
    key_paths(&v, "", &mut keys);
    same("layouts --out", keys, LAYOUTS_KEYS);
}

const STUDY_JSON_KEYS: &[&str] = &[
    "base_dir",
    "cases",
    "description",
    "elements_per_bay",
    "layouts",
    "layouts[].checked",
    "layouts[].checked.gaps_mm",
    "layouts[].checked.marked",
    "layouts[].checked.positions_m",
    "layouts[].name",
    "layouts[].source",
    "layouts[].voided",
    "limits",
    "origin",
    "program",
    "radius",
    "sleepers",
    "standard",
    "study",
    "study_sha256",
    "title",
    "track",
];

const CASE_RESULT_COLUMNS: &[&str] = &[
    "ballast_stiffness_kn_per_mm",
    "build",
    "cant_deficiency_mm",
    "cant_mm",
    "case_id",
    "case_json",
    "case_name",
    "error",
    "gap_mm",
    "layout",
    "layout_name",
    "max_value",
    "nominal_case_id",
    "position_m",
    "program",
    "quantity",
    "radius_m",
    "rail",
    "scope",
    "sleeper",
    "sleeper_gap_mm",
    "speed_kmh",
    "speed_mph",
    "status",
    "time_s",
    "track",
    "unit",
    "vehicle",
    "voided",
    "wall_time_s",
    "wheel",
    "wheelset",
];

const TABLES: &[(&str, &[&str])] = &[
    (
        "cases",
        &[
            "ballast_stiffness_kn_per_mm",
            "cant_deficiency_mm",
            "cant_mm",
            "case_id",
            "case_index",
            "case_json",
            "case_name",
            "error",
            "gap_mm",
            "layout",
            "layout_name",
            "nominal_case_id",
            "program",
            "radius_m",
            "speed_kmh",
            "speed_mph",
            "status",
            "track",
            "vehicle",
            "voided",
            "wall_time_s",
        ],
    ),
    (
        "distribution",
        &[
            "ballast_stiffness_kn_per_mm",
            "cant_deficiency_mm",
            "cant_mm",
            "case_id",
            "case_index",
            "case_name",
            "change",
            "gap_mm",
            "increase_note",
            "increase_pct",
            "layout_name",
            "max_value",
            "nominal_case_id",
            "nominal_max_value",
            "offset",
            "program",
            "quantity",
            "radius_m",
            "rail",
            "sleeper",
            "speed_kmh",
            "speed_mph",
            "track",
            "unit",
            "vehicle",
            "void_gap_mm",
            "void_sleeper",
            "voided",
        ],
    ),
    (
        "maxima",
        &[
            "ballast_stiffness_kn_per_mm",
            "cant_deficiency_mm",
            "cant_mm",
            "case_id",
            "case_index",
            "case_name",
            "change",
            "gap_mm",
            "increase_note",
            "increase_pct",
            "layout_name",
            "max_value",
            "nominal_case_id",
            "nominal_max_value",
            "position_m",
            "program",
            "quantity",
            "radius_m",
            "rail",
            "sleeper",
            "speed_kmh",
            "speed_mph",
            "time_s",
            "track",
            "unit",
            "vehicle",
            "voided",
            "wheel",
            "wheelset",
        ],
    ),
    (
        "rail_maxima",
        &[
            "ballast_stiffness_kn_per_mm",
            "cant_deficiency_mm",
            "cant_mm",
            "case_id",
            "case_index",
            "case_name",
            "change",
            "gap_mm",
            "increase_note",
            "increase_pct",
            "layout_name",
            "max_value",
            "nominal_case_id",
            "nominal_max_value",
            "position_m",
            "program",
            "quantity",
            "radius_m",
            "rail",
            "sleeper",
            "speed_kmh",
            "speed_mph",
            "time_s",
            "track",
            "unit",
            "vehicle",
            "voided",
            "wheel",
            "wheelset",
        ],
    ),
    (
        "trace_stats",
        &[
            "cant_deficiency_mm",
            "case_id",
            "case_index",
            "case_name",
            "layout_name",
            "max_diff_pct",
            "max_value",
            "mean_value",
            "min_value",
            "radius_m",
            "rail",
            "reference_case_id",
            "reference_max_value",
            "reference_rms_value",
            "rms_diff_pct",
            "rms_value",
            "samples",
            "speed_kmh",
            "speed_mph",
            "std_value",
            "trace",
        ],
    ),
    (
        "traces",
        &[
            "ballast_stiffness_kn_per_mm",
            "cant_deficiency_mm",
            "cant_mm",
            "case_id",
            "case_index",
            "case_name",
            "gap_mm",
            "in_zone",
            "layout_name",
            "nominal_case_id",
            "position_m",
            "program",
            "radius_m",
            "rail",
            "speed_kmh",
            "speed_mph",
            "time_s",
            "trace",
            "track",
            "value",
            "vehicle",
            "voided",
            "wheelset",
        ],
    ),
    (
        "trends",
        &[
            "a_pct",
            "b_per_kmh",
            "law",
            "layout_name",
            "n",
            "quantity",
            "r2",
            "seed_law",
            "speed_max_kmh",
            "speed_min_kmh",
        ],
    ),
];

const REPORT_FILES: &[&str] = &[
    "cases.csv",
    "compliance.csv",
    "distribution.csv",
    "fig-distribution-ballast-force-one-void.svg",
    "fig-distribution-pad-force-one-void.svg",
    "fig-increase-vs-speed.svg",
    "fig-rail-stress-increase.svg",
    "fig-rail-stress-vs-stiffness.svg",
    "fig-receptance.svg",
    "index.html",
    "limit-checks.csv",
    "maxima.csv",
    "rail_maxima.csv",
    "receptance.csv",
    "report.md",
    "trends.csv",
];

const LIMIT_CHECK_COLUMNS: &[&str] = &[
    "ballast_stiffness_kn_per_mm",
    "cant_deficiency_mm",
    "case_id",
    "case_index",
    "case_name",
    "layout_name",
    "limit_id",
    "limit_name",
    "limit_unit",
    "limit_value",
    "max_value",
    "pass",
    "program",
    "quantity",
    "radius_m",
    "speed_kmh",
    "speed_mph",
    "unit",
    "utilisation_pct",
    "voided",
];

const COMPLIANCE_COLUMNS: &[&str] = &[
    "complies",
    "curvature_band",
    "layout_name",
    "speed_band",
    "violations",
];

const RECEPTANCE_COLUMNS: &[&str] = &[
    "ballast_stiffness_kn_per_mm",
    "freq_hz",
    "phase_deg",
    "position",
    "receptance_m_per_n",
];

const ASSESS_JSON_KEYS: &[&str] = &[
    "ballast_stiffness_kn_per_mm",
    "cant_mm",
    "cases_run",
    "fine_at_line_speed",
    "gaps_mm",
    "ineffective",
    "limits",
    "line_speed_kmh",
    "line_speed_mph",
    "origin",
    "placed_at",
    "radius",
    "reasons",
    "recommendation",
    "recommended_speed_kmh",
    "recommended_speed_mph",
    "simulation_wall_time_s",
    "site",
    "sleepers",
    "speeds",
    "speeds[].cant_deficiency_mm",
    "speeds[].complies",
    "speeds[].errors",
    "speeds[].limits",
    "speeds[].limits[].id",
    "speeds[].limits[].limit",
    "speeds[].limits[].name",
    "speeds[].limits[].pass",
    "speeds[].limits[].unit",
    "speeds[].limits[].value",
    "speeds[].maxima",
    "speeds[].maxima[].change",
    "speeds[].maxima[].increase_pct",
    "speeds[].maxima[].nominal",
    "speeds[].maxima[].quantity",
    "speeds[].maxima[].sleeper",
    "speeds[].maxima[].unit",
    "speeds[].maxima[].value",
    "speeds[].ok",
    "speeds[].speed_band",
    "speeds[].speed_kmh",
    "speeds[].speed_mph",
    "speeds[].violations",
    "standard",
    "title",
    "vehicle",
];

const CHECK_JSON_KEYS: &[&str] = &[
    "compliant",
    "max_compliant_speed_mph",
    "standard",
    "violations",
    "violations[].message",
    "violations[].rule",
    "violations[].sleepers",
];

const STATIC_JSON_KEYS: &[&str] = &[
    "ballast_stiffness_kn_per_mm",
    "characteristic_length_m",
    "dofs",
    "elements_per_bay",
    "end_zone_m",
    "gap_iterations",
    "gravity",
    "max_rail_deflection_mm",
    "max_rail_foot_edge_stress_mpa",
    "max_rail_foot_stress_mpa",
    "sleepers",
    "sleepers[].ballast_force_kn",
    "sleepers[].displacement_mm",
    "sleepers[].index",
    "sleepers[].lateral_ballast_force_kn",
    "sleepers[].lateral_pad_force_kn",
    "sleepers[].pad_force_kn",
    "sleepers[].position_m",
    "sleepers_count",
    "track",
];

const HERTZ_JSON_KEYS: &[&str] = &["a_mm", "approach_mm", "b_mm", "c_h_n_per_m1p5", "p0_mpa"];

const CREEP_JSON_KEYS: &[&str] = &["fx_n", "fy_n", "mz_nm"];

const RECEPTANCE_OUT_COLUMNS: &[&str] = &["freq_hz", "phase_deg", "receptance_m_per_n"];

const GEOMETRY_COLUMNS: &[&str] = &[
    "delta_r_mm",
    "left_angle_deg",
    "left_c_h_n_per_m1p5",
    "left_contact",
    "left_curv_a_per_m",
    "left_curv_b_per_m",
    "left_radius_mm",
    "left_rail_curv_per_m",
    "left_rail_y_mm",
    "left_second_angle_deg",
    "left_second_clearance_mm",
    "left_second_contact",
    "left_second_wheel_y_mm",
    "left_wheel_curv_per_m",
    "left_wheel_y_mm",
    "right_angle_deg",
    "right_c_h_n_per_m1p5",
    "right_contact",
    "right_curv_a_per_m",
    "right_curv_b_per_m",
    "right_radius_mm",
    "right_rail_curv_per_m",
    "right_rail_y_mm",
    "right_second_angle_deg",
    "right_second_clearance_mm",
    "right_second_contact",
    "right_second_wheel_y_mm",
    "right_wheel_curv_per_m",
    "right_wheel_y_mm",
    "roll_mrad",
    "shift_mm",
    "vertical_mm",
];

const LAYOUTS_KEYS: &[&str] = &[
    "context",
    "context.curvature_band",
    "context.line_speed_mph",
    "context.radius",
    "context.sleepers",
    "context.spacing_m",
    "context.speed_band",
    "context.track_class",
    "context.turnout",
    "context.violate",
    "context.void_gap_mm",
    "layouts",
    "layouts[].ineffective",
    "layouts[].layout",
    "layouts[].name",
    "layouts[].violates",
    "program",
    "seed",
    "standard",
    "standard_file",
];

const CASE_LIST_COLUMNS: &[&str] = &[
    "ballast_stiffness_kn_per_mm",
    "cant_deficiency_mm",
    "cant_mm",
    "case_id",
    "case_index",
    "case_json",
    "case_name",
    "gap_mm",
    "layout",
    "layout_name",
    "nominal_case_id",
    "program",
    "radius_m",
    "speed_kmh",
    "speed_mph",
    "track",
    "vehicle",
    "voided",
];

/// The top-level fields of `assess-route --json`; each entry of `sites` is
/// `assess --json`'s object plus `urgency`.
const ROUTE_JSON_KEYS: &[&str] = &[
    "route",
    "title",
    "sites_read",
    "assessed",
    "not_assessed",
    "not_assessed[].site",
    "not_assessed[].reason",
    "restrictions",
    "cases",
    "site_cases",
    "sites",
];

const ROUTE_COLUMNS: &[&str] = &[
    "urgency",
    "site",
    "title",
    "position_km",
    "line_speed_mph",
    "verdict",
    "recommended_speed_mph",
    "recommended_speed_kmh",
    "governing_reason",
    "governing_limit",
    "utilisation",
];

#[test]
fn assess_route_keeps_its_json_fields_table_columns_and_files() {
    let t = tempfile::tempdir().unwrap();
    let d = t.path();
    std::fs::write(
        d.join("sites.csv"),
        "site,title,position_km,line_speed,radius,cant,ballast_stiffness,vehicle,track,standard,limits,gap\n\
         ok,,1.0,,,,,,,,,\nbad,,2.0,,,,,,,,,\n",
    )
    .unwrap();
    let mut r = String::from("site,sleeper,position_m,gap_mm,status\n");
    for i in 0..6 {
        r += &format!(
            "ok,{i},{:.2},{},sound\n",
            i as f64 * 0.65,
            if i == 3 { 8 } else { 0 }
        );
        r += &format!(
            "bad,{i},{:.2},{},\n",
            i as f64 * 0.65,
            if i == 3 { -2 } else { 0 }
        );
    }
    std::fs::write(d.join("readings.csv"), r).unwrap();
    std::fs::write(
        d.join("route.yaml"),
        "route: contract\nsites: sites.csv\nreadings: readings.csv\ndefaults:\n  line_speed: 60 mph\n  vehicle: class91\n  ballast_stiffness: 60 kN/mm\n  case: {sleepers: 20, elements_per_bay: 2, outputs: {histories: false}}\n",
    )
    .unwrap();
    let out = d.join("out");
    let text = run(
        &[
            "assess-route",
            d.join("route.yaml").to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--json",
        ],
        &[1],
    );
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    let mut top = BTreeSet::new();
    for (k, x) in v.as_object().unwrap() {
        top.insert(k.clone());
        if k == "not_assessed" {
            for e in x.as_array().unwrap() {
                for f in e.as_object().unwrap().keys() {
                    top.insert(format!("not_assessed[].{f}"));
                }
            }
        }
    }
    same("assess-route --json", top, ROUTE_JSON_KEYS);
    let entry = serde_json::to_string(&v["sites"][0]).unwrap();
    let mut expected: Vec<&str> = ASSESS_JSON_KEYS.to_vec();
    expected.push("urgency");
    same("assess-route --json sites[]", json_keys(&entry), &expected);
    same(
        "route.csv",
        csv_columns(&out.join("route.csv")),
        ROUTE_COLUMNS,
    );
    same(
        "route.parquet",
        parquet_columns(&out.join("route.parquet")),
        ROUTE_COLUMNS,
    );
    for f in [
        "route.json",
        "sites/ok.yaml",
        "sites/ok-voids.csv",
        "results/cases.parquet",
        "report/index.html",
        "report/report.md",
        "report/fig-route-strip.svg",
    ] {
        assert!(out.join(f).is_file(), "{f}");
    }
}

/// The fields `degrade --json` prints (issue 15), each event `{years, mgt,
/// reason}` or null.
const DEGRADE_JSON_KEYS: &[&str] = &[
    "site",
    "law",
    "traffic",
    "horizon_years",
    "steps",
    "sleepers",
    "sleepers[].index",
    "sleepers[].settlement_mm",
    "sleepers[].gap_mm",
    "first_ineffective",
    "standard_breach",
    "limit_exceeded",
    "level_alert",
];

/// What `assess --traffic` adds to `assess --json` (issue 15: the time to
/// the next restriction; `years` and `mgt` null when none within the
/// horizon).
const ASSESS_TRAFFIC_JSON_KEYS: &[&str] = &[
    "time_to_next_restriction",
    "time_to_next_restriction.traffic",
    "time_to_next_restriction.law",
    "time_to_next_restriction.horizon_years",
    "time_to_next_restriction.steps",
    "time_to_next_restriction.years",
    "time_to_next_restriction.mgt",
    "time_to_next_restriction.reason",
];

#[test]
fn assess_with_a_traffic_adds_the_time_to_the_next_restriction() {
    let t = tempfile::tempdir().unwrap();
    let site = t.path().join("small.yaml");
    std::fs::write(
        &site,
        "site: small\nline_speed: 100 mph\nvehicle: \"load:100kN\"\nballast_stiffness: 60 kN/mm\n\
         layout: SSSSSSSSSVSSSSSSSSSS\ngap: 8 mm\ncase: {sleepers: 36, elements_per_bay: 4}\n\
         degradation: {years: 0.2, max_increment: 1 mm}\n",
    )
    .unwrap();
    let text = run(
        &[
            "assess",
            &site.display().to_string(),
            "--traffic",
            "20 MGT/year of load:100kN",
            "--json",
        ],
        &[0, 1],
    );
    let keys = json_keys(&text);
    for k in ASSESS_JSON_KEYS.iter().chain(ASSESS_TRAFFIC_JSON_KEYS) {
        assert!(
            keys.contains(*k),
            "assess --traffic --json lacks `{k}`: {keys:?}"
        );
    }
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    let r = &v["time_to_next_restriction"];
    assert!(r["reason"].is_string() && r["steps"].is_number(), "{r}");
    assert_eq!(r["years"].is_null(), r["mgt"].is_null(), "{r}");
    let printed = run(
        &[
            "assess",
            &site.display().to_string(),
            "--traffic",
            "20 MGT/year of load:100kN",
        ],
        &[0, 1],
    );
    assert!(printed.contains("time to next restriction"), "{printed}");
}

/// The columns of `degradation.parquet` and `degradation.csv`.
const DEGRADATION_COLUMNS: &[&str] = &[
    "step",
    "mgt",
    "years",
    "sleeper",
    "rail",
    "position_m",
    "settlement_mm",
    "gap_mm",
    "ballast_force_kn",
    "level_mm",
];

#[test]
fn degrade_keeps_its_json_fields_files_and_columns() {
    let t = tempfile::tempdir().unwrap();
    let site = t.path().join("small.yaml");
    std::fs::write(
        &site,
        "site: small\nline_speed: 100 mph\nvehicle: \"load:100kN\"\nballast_stiffness: 60 kN/mm\n\
         layout: SSSSSSSSSVSSSSSSSSSS\ngap: 8 mm\ncase: {sleepers: 36, elements_per_bay: 4}\n",
    )
    .unwrap();
    let out = t.path().join("out");
    let text = run(
        &[
            "degrade",
            &site.display().to_string(),
            "--traffic",
            "20 MGT/year of load:100kN",
            "--years",
            "0.5",
            "--max-increment",
            "0.5mm",
            "--out",
            &out.display().to_string(),
            "--json",
        ],
        &[0],
    );
    let keys = json_keys(&text);
    for k in DEGRADE_JSON_KEYS {
        assert!(keys.contains(*k), "degrade --json lacks `{k}`: {keys:?}");
    }
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    for e in ["standard_breach", "limit_exceeded", "level_alert"] {
        let x = &v[e];
        assert!(
            x.is_null()
                || (x["years"].is_number() && x["mgt"].is_number() && x["reason"].is_string()),
            "{e}: {x}"
        );
    }
    // The 8 mm void is ineffective from the start: the fields are filled.
    assert!(v["first_ineffective"][0]["sleeper"].is_number(), "{text}");
    assert!(
        v["first_ineffective"][0]["years"].is_number()
            && v["first_ineffective"][0]["mgt"].is_number()
    );
    same(
        "degradation.csv",
        csv_columns(&out.join("degradation.csv")),
        DEGRADATION_COLUMNS,
    );
    same(
        "degradation.parquet",
        parquet_columns(&out.join("degradation.parquet")),
        DEGRADATION_COLUMNS,
    );
    for f in ["degrade.json", "degradation.svg"] {
        assert!(out.join(f).is_file(), "{f}");
    }
}

/// What `degrade --variability` (or `support_variability:`) adds to
/// `degrade --json` (issue 15: the times to intervention as P10/P50/P90 over
/// the samples; each percentile `{years, mgt}` or null beyond the horizon).
const DEGRADE_VARIABILITY_JSON_KEYS: &[&str] = &[
    "variability",
    "variability.cov",
    "variability.samples",
    "variability.seed",
    "variability.ran",
    "variability.percentile_rule",
    "variability.first_ineffective",
    "variability.standard_breach.p10",
    "variability.standard_breach.p50",
    "variability.standard_breach.p90",
    "variability.standard_breach.reached",
    "variability.limit_exceeded.p10",
    "variability.limit_exceeded.p50",
    "variability.limit_exceeded.p90",
    "variability.level_alert.p10",
    "variability.level_alert.p50",
    "variability.level_alert.p90",
];

/// The columns of `variability.parquet` and `variability.csv` (one row per
/// sample and event).
const VARIABILITY_COLUMNS: &[&str] = &["sample", "steps", "event", "sleeper", "years", "mgt"];

#[test]
fn degrade_with_variability_adds_percentiles_and_the_sample_table() {
    let t = tempfile::tempdir().unwrap();
    let site = t.path().join("small.yaml");
    std::fs::write(
        &site,
        "site: small\nline_speed: 100 mph\nvehicle: \"load:100kN\"\nballast_stiffness: 60 kN/mm\n\
         layout: SSSSSSSSSVSSSSSSSSSS\ngap: 8 mm\ncase: {sleepers: 36, elements_per_bay: 4}\n",
    )
    .unwrap();
    let out = t.path().join("out");
    let text = run(
        &[
            "degrade",
            &site.display().to_string(),
            "--traffic",
            "20 MGT/year of load:100kN",
            "--years",
            "0.05",
            "--max-increment",
            "1mm",
            "--variability",
            "cov=0.3,samples=2,seed=1",
            "--out",
            &out.display().to_string(),
            "--json",
        ],
        &[0],
    );
    let keys = json_keys(&text);
    for k in DEGRADE_JSON_KEYS
        .iter()
        .chain(DEGRADE_VARIABILITY_JSON_KEYS)
    {
        assert!(
            keys.contains(*k),
            "degrade --variability --json lacks `{k}`: {keys:?}"
        );
    }
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    assert_eq!(v["variability"]["samples"], 2, "{text}");
    same(
        "variability.csv",
        csv_columns(&out.join("variability.csv")),
        VARIABILITY_COLUMNS,
    );
    same(
        "variability.parquet",
        parquet_columns(&out.join("variability.parquet")),
        VARIABILITY_COLUMNS,
    );
    for i in 0..2 {
        let f = out.join(format!("samples/sample-000{i}.json"));
        assert!(f.is_file(), "{}", f.display());
    }
}

#[test]
fn hunting_keeps_its_json_fields_csv_columns_and_figures() {
    let t = tempfile::tempdir().unwrap();
    let out = t.path().join("hunting");
    let json = run(
        &[
            "hunting",
            "--vehicle",
            "single-wheelset",
            "--from",
            "100km/h",
            "--to",
            "140km/h",
            "--step",
            "40km/h",
            "--json",
            "--out",
            &out.display().to_string(),
        ],
        &[0],
    );
    same("hunting --json", json_keys(&json), HUNTING_JSON_KEYS);
    same(
        "hunting.csv",
        csv_columns(&out.join("hunting.csv")),
        HUNTING_COLUMNS,
    );
    same(
        "hunting --out",
        files_in(&out),
        &["hunting.csv", "hunting-amplitude.svg", "hunting-sum-y.svg"],
    );
}

const HUNTING_JSON_KEYS: &[&str] = &[
    "vehicle",
    "wheel",
    "rail",
    "rail_inclination",
    "conicity",
    "conicity[].amplitude_mm",
    "conicity[].conicity",
    "flange_contact_mm",
    "small_offset_mm",
    "limit_kn",
    "linear_critical_speed_kmh",
    "critical_speed_kmh",
    "runs",
    "runs[].speed_kmh",
    "runs[].offset_mm",
    "runs[].amplitude_mm",
    "runs[].sum_y_rms_kn",
    "runs[].limit_kn",
    "runs[].frequency_hz",
    "runs[].growth",
    "runs[].decays",
    "runs[].stable",
];

const HUNTING_COLUMNS: &[&str] = &[
    "speed_kmh",
    "offset_mm",
    "amplitude_mm",
    "sum_y_rms_kn",
    "limit_kn",
    "frequency_hz",
    "growth",
    "decays",
    "stable",
];

/// A study file may carry a `degradation:` section like a site's (issue
/// 15), with the same fields; `degrade STUDY --json` prints `{study,
/// degradations: [...]}`, each entry the fields of `degrade --json`
/// (tests/it/degrade.rs runs it).
#[test]
fn a_study_accepts_the_degradation_section_of_a_site() {
    let text = "study: s\ncase: {vehicle: class91}\nlayouts: [{name: one, pattern: V}]\n\
                matrix: [{ballast_stiffness: 60 kN/mm, speed: 100 mph}]\n\
                degradation:\n  traffic: [{vehicle: class91, mgt_per_year: 25}]\n  years: 10\n  \
                law: varandas-2014\n  max_increment: 0.1 mm\n  case: {elements_per_bay: 4}\n";
    let s = voidtrack::pipeline::plan::Study::parse(text, "s.yaml", None).unwrap();
    let d = s.file.degradation.expect("the section");
    assert_eq!(d.years, Some(10.0));
    assert_eq!(d.law.as_deref(), Some("varandas-2014"));
    let e = voidtrack::pipeline::plan::Study::parse(
        &text.replace("  years: 10\n", "  horizon: 10\n"),
        "s.yaml",
        None,
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("degradation") && e.contains("horizon"), "{e}");
}
