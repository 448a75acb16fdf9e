//! Hostile input (issue 13): mutations of a valid case file and of command
//! flags, generated here, each of which must be refused as an input error
//! (exit 2) that names the field, quickly, with no NaN printed and nothing
//! written outside the output folder; and property tests: random valid
//! cases parse, random out-of-range values are refused.

use crate::cli::voidtrack;
use proptest::prelude::*;
use std::path::Path;
use std::time::{Duration, Instant};
use voidtrack::case::CaseFile;

/// A valid case: a short vertical run that the mutations break one field
/// at a time.
const BASE: &str = "vehicle: class91\nspeed: 100 mph\nsleepers: 30\n";

/// (field or flag the message must name, YAML line or override).
fn case_mutations() -> Vec<(&'static str, String)> {
    let mut m: Vec<(&'static str, String)> = Vec::new();
    let bad_numbers = ["-1", "1e308", ".nan", ".inf", "-.inf"];
    for (field, unit) in [
        ("dt", "s"),
        ("duration", "s"),
        ("gap", "mm"),
        ("ballast_stiffness", "kN/mm"),
        ("radius", "m"),
        ("cant", "mm"),
        ("friction", ""),
        ("transition", "m"),
        ("lead_in", "m"),
        ("initial_offset", "mm"),
    ] {
        for v in bad_numbers {
            // -1 mm is a valid lateral offset: -11 mm is not.
            let v = if field == "initial_offset" && v == "-1" {
                "-11"
            } else {
                v
            };
            let value = if unit.is_empty() || v.starts_with('.') || v.starts_with("-.") {
                v.to_string()
            } else {
                format!("{v} {unit}")
            };
            m.push((field, format!("{field}: {value}")));
        }
    }
    // Out of the physical range, each field once.
    for (field, line) in [
        ("speed", "speed: 1e6 km/h"),
        ("speed", "speed: -3 km/h"),
        ("dt", "dt: 1e-7 s"),
        ("dt", "dt: 1 s"),
        ("gap", "gap: 300 mm"),
        ("radius", "radius: 1 m"),
        ("sleepers", "sleepers: 0"),
        ("sleepers", "sleepers: 100000"),
        ("elements_per_bay", "elements_per_bay: 0"),
        ("elements_per_bay", "elements_per_bay: 1000"),
        ("cant", "radius: 1200 m\ncant: 900 mm"),
        ("max_work", "max_work: 0"),
        ("voids[0].gap", "voids: [{sleeper: 12, gap: 1 m}]"),
        (
            "voids[1]",
            "voids: [{sleeper: 12, gap: 7 mm}, {sleeper: 12, gap: 3 mm}]",
        ),
        (
            "voids",
            "track_model: moving\nvoids: [{sleeper: 12, gap: 7 mm}]",
        ),
        ("vehicle", "vehicle: \"load:-5kN\""),
        ("start_position", "start_position: -1e9 m"),
        ("start_position", "start_position: 1e6 m"),
        // Work without end: a crawl over the whole section.
        ("max_work", "speed: 1e-9 km/h"),
        ("unknown field", "no_such_field: 3"),
        ("speed", "speed: fast"),
    ] {
        m.push((field, line.to_string()));
    }
    m
}

/// Writes `BASE` with `line` (a later key of the same name wins: serde
/// rejects a duplicate, which is also an input error naming it) into a
/// case file.
fn mutated(dir: &Path, k: usize, line: &str) -> std::path::PathBuf {
    let mut text = String::new();
    let keys: Vec<&str> = line.lines().filter_map(|l| l.split(':').next()).collect();
    for l in BASE.lines() {
        if !keys.iter().any(|k| l.starts_with(&format!("{k}:"))) {
            text.push_str(l);
            text.push('\n');
        }
    }
    text.push_str(line);
    text.push('\n');
    let p = dir.join(format!("case-{k}.yaml"));
    std::fs::write(&p, text).unwrap();
    p
}

/// Runs `args`, asserting an input error: exit 2, the message naming
/// `field`, no NaN or inf, done within a few seconds.
fn refused(args: &[&str], field: &str, what: &str) -> String {
    let start = Instant::now();
    let out = voidtrack().args(args).output().unwrap();
    let took = start.elapsed();
    let err = String::from_utf8_lossy(&out.stderr);
    let all = format!("{err}{}", String::from_utf8_lossy(&out.stdout));
    assert_eq!(
        out.status.code(),
        Some(2),
        "{what}: exit {:?}\n{all}",
        out.status
    );
    assert!(
        err.contains(field),
        "{what}: the message does not name `{field}`:\n{err}"
    );
    // A short excerpt of what was wrong, never a whole 100 kB value.
    assert!(err.len() < 3000, "{what}: a message of {} bytes", err.len());
    // No NaN or infinity of our own making (quoting one that was given is
    // fine).
    let given = what.to_lowercase();
    if !given.contains("nan") && !given.contains("inf") {
        assert!(
            !all.contains("NaN") && !all.contains("inf "),
            "{what}: {all}"
        );
    }
    assert!(
        took < Duration::from_secs(20),
        "{what}: took {took:?} to refuse"
    );
    err.into_owned()
}

#[test]
fn mutated_case_files_are_refused_naming_the_field() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let cases = case_mutations();
    assert!(cases.len() >= 60, "{} mutations", cases.len());
    for (k, (field, line)) in cases.iter().enumerate() {
        let p = mutated(dir.path(), k, line);
        let field = if *field == "unknown field" {
            "no_such_field"
        } else {
            field
        };
        refused(
            &[
                "simulate",
                &p.display().to_string(),
                "--out",
                &out.display().to_string(),
            ],
            field,
            line,
        );
    }
    // Nothing was written: not the output folder, nothing beside the inputs.
    assert!(!out.join("summary.json").exists());
    let written: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| !n.starts_with("case-") && n != "out")
        .collect();
    assert!(written.is_empty(), "{written:?}");
}

#[test]
fn hostile_flags_and_special_files_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out").display().to_string();
    let long = "x".repeat(100_000);
    let flags: Vec<(Vec<String>, &str)> = vec![
        (
            vec![
                "contact", "creep", "--a", "6mm", "--b", "4mm", "--load", "100kN", "--mu", "0.3",
                "--xi", "1e300",
            ],
            "xi",
        ),
        (
            vec![
                "contact", "creep", "--a", "6mm", "--b", "4mm", "--load", "100kN", "--mu", "0.3",
                "--spin", "1e6/m",
            ],
            "spin",
        ),
        (
            vec![
                "hunting",
                "--vehicle",
                "single-wheelset",
                "--from",
                "300km/h",
                "--to",
                "100km/h",
            ],
            "--from",
        ),
        (
            vec!["hunting", "--vehicle", "single-wheelset", "--from", "0km/h"],
            "--from",
        ),
        (
            vec![
                "check",
                "--standard",
                "network-rail",
                "--layout",
                "SSVSS",
                "--line-speed",
                "90mph",
                "--radius",
                "1m",
            ],
            "radius",
        ),
        (
            vec![
                "check",
                "--standard",
                "network-rail",
                "--layout",
                "SSVSS",
                "--line-speed",
                "90mph",
                "--radius",
                "tangent",
                "--void-gap",
                "300mm",
            ],
            "gap",
        ),
        (
            vec![
                "check",
                "--standard",
                "network-rail",
                "--layout",
                "/dev/zero",
                "--line-speed",
                "90mph",
                "--radius",
                "tangent",
            ],
            "/dev/zero",
        ),
        (
            vec![
                "simulate",
                "--vehicle",
                "load:-107.5kN",
                "--speed",
                "10km/h",
                "--out",
                &out,
            ],
            "vehicle",
        ),
        (
            vec![
                "simulate",
                "--vehicle",
                "class91",
                "--speed",
                "100mph",
                "--max-work",
                "1000",
                "--out",
                &out,
            ],
            "max_work",
        ),
        (
            vec![
                "simulate",
                "--vehicle",
                "class91",
                "--speed",
                "100mph",
                "--dt",
                "1e-7s",
                "--out",
                &out,
            ],
            "dt",
        ),
        (
            vec![
                "simulate",
                "--vehicle",
                &long,
                "--speed",
                "100mph",
                "--out",
                &out,
            ],
            "vehicle",
        ),
        (
            vec![
                "receptance",
                "--step",
                "1e-9Hz",
                "--out",
                &format!("{out}.csv"),
            ],
            "--max-work",
        ),
        (
            vec![
                "receptance",
                "--to",
                "1e9Hz",
                "--out",
                &format!("{out}.csv"),
            ],
            "--to",
        ),
    ]
    .into_iter()
    .map(|(a, f)| (a.into_iter().map(String::from).collect(), f))
    .collect();
    for (args, field) in &flags {
        let a: Vec<&str> = args.iter().map(String::as_str).collect();
        let what = format!("{:?}", &a[..a.len().min(6)]);
        refused(&a, field, &what);
    }
}

/// A track file whose rail inclination is `1:0` is refused, not read as
/// upright.
#[test]
fn an_inclination_of_one_in_zero_is_an_error() {
    let e = "1:0".parse::<voidtrack::units::Inclination>().unwrap_err();
    assert!(e.contains("n must be > 0"), "{e}");
    let ok = "0:1".parse::<voidtrack::units::Inclination>().unwrap();
    assert_eq!(ok.0, 0.0);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// Any speed, time step and gap inside their documented ranges parses
    /// and validates; any outside is refused naming the field.
    #[test]
    fn documented_ranges_are_the_validation(
        kmh in 0.0f64..540.0,
        dt in 1e-6f64..1e-3,
        gap_mm in 0.0f64..100.0,
        bad in prop_oneof![1e-12f64..9e-7, 1.001e-3f64..1.0],
    ) {
        let ok = format!("vehicle: class91\nspeed: {kmh} km/h\ndt: {dt} s\ngap: {gap_mm} mm\nduration: 0.1 s\n");
        prop_assert!(CaseFile::from_yaml(&ok, "p.yaml").is_ok(), "{}", ok);
        let bad_dt = format!("vehicle: class91\nspeed: {kmh} km/h\ndt: {bad} s\n");
        let e = CaseFile::from_yaml(&bad_dt, "p.yaml").unwrap_err().to_string();
        prop_assert!(e.contains("p.yaml") && e.contains("dt"), "{}", e);
        let bad_gap = format!("vehicle: class91\nspeed: {kmh} km/h\ngap: {} mm\n", 100.0 + gap_mm + 0.01);
        let e = CaseFile::from_yaml(&bad_gap, "p.yaml").unwrap_err().to_string();
        prop_assert!(e.contains("gap") && !e.contains("NaN"), "{}", e);
    }
}

#[test]
fn a_bad_reference_or_output_folder_stops_a_study_before_it_simulates() {
    // A bad `limits:`, vehicle or track is found in the plan stage, and a
    // report `--out` that is a file before the run: exit 2, no case run.
    let dir = tempfile::tempdir().unwrap();
    let file_out = dir.path().join("a-file");
    std::fs::write(&file_out, "x").unwrap();
    let good_out = dir.path().join("report");
    for (k, (extra, field, out)) in [
        ("limits: no-such-limits\n", "no-such-limits", &good_out),
        (
            "case: {vehicle: no-such-vehicle}\n",
            "no-such-vehicle",
            &good_out,
        ),
        (
            "case: {vehicle: class91, track: no-such-track}\n",
            "no-such-track",
            &good_out,
        ),
        ("", "not a folder", &file_out),
    ]
    .into_iter()
    .enumerate()
    {
        let study = dir.path().join(format!("s{k}.yaml"));
        let case = if extra.starts_with("case:") {
            String::new()
        } else {
            "case: {vehicle: class91}\n".to_string()
        };
        std::fs::write(
            &study,
            format!(
                "study: s{k}\n{case}{extra}layouts: [{{name: one, pattern: SSVSS}}]\nmatrix:\n  - {{speed: 100 mph}}\n"
            ),
        )
        .unwrap();
        let results = dir.path().join(format!("results-{k}"));
        let start = Instant::now();
        let run = voidtrack()
            .arg("run")
            .arg(&study)
            .arg("--out")
            .arg(out)
            .arg("--results")
            .arg(&results)
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&run.stderr);
        let said = String::from_utf8_lossy(&run.stdout);
        assert_eq!(run.status.code(), Some(2), "{extra}: {said}{err}");
        assert!(err.contains(field), "{extra}: {err}");
        assert!(
            !said.contains("stage 2"),
            "{extra}: simulated first: {said}"
        );
        assert!(start.elapsed() < Duration::from_secs(20));
        let cases = results.join("cases");
        let ran = std::fs::read_dir(&cases).map_or(0, |d| d.count());
        assert_eq!(ran, 0, "{extra}: {ran} case files written");
    }
}

/// A negative value of a flag reaches the flag's parser, whose message
/// names the flag and what is allowed (clap alone would call `-1` an
/// unexpected argument).
#[test]
fn a_negative_flag_value_is_refused_by_its_parser() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out").display().to_string();
    let study = "scenarios/studies/seed-tangent.yaml";
    for (args, field) in [
        (
            vec!["receptance", "--from", "-1Hz", "--out", &out],
            "--from",
        ),
        (
            vec!["slurm", study, "--tasks", "-1", "--out", &out],
            "--tasks",
        ),
        (
            vec![
                "simulate",
                "--vehicle",
                "class91",
                "--speed",
                "-5km/h",
                "--out",
                &out,
            ],
            "speed",
        ),
    ] {
        refused(&args, field, &args.join(" "));
        let err =
            String::from_utf8_lossy(&voidtrack().args(&args).output().unwrap().stderr).into_owned();
        assert!(!err.contains("unexpected argument"), "{err}");
    }
}

/// An edge-case study (a sound layout equal to its nominal twin, the
/// stiffest ballast at a walking pace and at 201 km/h, a 1 N moving load)
/// writes no NaN and no infinity in any output a user reads: JSON, CSV,
/// Markdown, HTML and SVG as text, Parquet column by column.
#[test]
fn edge_case_runs_write_no_nan_or_infinity_in_any_format() {
    let dir = tempfile::tempdir().unwrap();
    let study = dir.path().join("edge.yaml");
    std::fs::write(
        &study,
        "study: edge\ntitle: edge cases\nstandard: network-rail\nlimits: limits\nradius: tangent\n\
         case: {vehicle: class91, track: ballasted-60e1, sleepers: 16, elements_per_bay: 2, dt: 1e-3 s, outputs: {histories: false}}\n\
         gap: 7 mm\n\
         layouts:\n  - {name: sound, pattern: SSSSSSSSSSSSSSSS}\n  - {name: one-void, pattern: SSSSSSSVSSSSSSSS}\n\
         matrix:\n  - {ballast_stiffness: 1000 kN/mm, speed: [20 mph, 125 mph]}\n  - {ballast_stiffness: 60 kN/mm, speed: [50 mph], vehicle: \"load:1N\"}\n\
         nominal_twins: true\n",
    )
    .unwrap();
    let (rep, res) = (dir.path().join("rep"), dir.path().join("res"));
    let out = voidtrack()
        .args(["run", study.to_str().unwrap(), "--out"])
        .arg(&rep)
        .arg("--results")
        .arg(&res)
        .output()
        .unwrap();
    assert!(
        out.status.code().is_some_and(|c| c < 2),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let mut files = Vec::new();
    let mut stack = vec![rep, res];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                stack.push(p)
            } else {
                files.push(p)
            }
        }
    }
    let token = |t: &str| {
        let t = t.trim_matches(|c: char| !c.is_ascii_alphanumeric() && c != '-');
        matches!(
            t.to_ascii_lowercase().as_str(),
            "nan" | "inf" | "-inf" | "infinity" | "-infinity"
        )
    };
    let (mut texts, mut tables) = (0, 0);
    for p in &files {
        let ext = p.extension().and_then(|e| e.to_str()).unwrap_or("");
        if ext == "parquet" {
            let df = voidtrack::table::read_parquet(p).unwrap();
            for name in df.get_column_names_owned() {
                let col = df.column(&name).unwrap();
                if let Ok(v) = col.f64() {
                    let bad = v.iter().flatten().filter(|x| !x.is_finite()).count();
                    assert_eq!(
                        bad,
                        0,
                        "{}: column {name} has {bad} non-finite values",
                        p.display()
                    );
                }
            }
            tables += 1;
        } else {
            let text = std::fs::read_to_string(p).unwrap();
            let bad: Vec<&str> = text
                .split(|c: char| c.is_whitespace() || ",:;<>\"'()[]{}|=".contains(c))
                .filter(|t| token(t))
                .collect();
            assert!(bad.is_empty(), "{}: {bad:?}", p.display());
            texts += 1;
        }
    }
    println!("scanned {texts} text files and {tables} Parquet tables");
    assert!(
        texts > 20 && tables > 5,
        "{texts} text files, {tables} tables"
    );
}

/// An error found while the case is built (after its fields were read)
/// names the case file, not a pseudo-file `case`.
#[test]
fn a_case_build_error_names_the_case_file() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("beyond.yaml");
    std::fs::write(
        &file,
        "vehicle: class91\nspeed: 100 km/h\nstart_position: 100 m\n",
    )
    .unwrap();
    let out = dir.path().join("out").display().to_string();
    let args = ["simulate", file.to_str().unwrap(), "--out", &out];
    refused(&args, "start_position", "a start beyond the end of the run");
    let err =
        String::from_utf8_lossy(&voidtrack().args(args).output().unwrap().stderr).into_owned();
    assert!(err.contains("beyond.yaml"), "{err}");
    assert!(!err.contains("case: field"), "{err}");
}

/// The shipped input files whose every numeric field has a range
/// (`voidtrack::ranges::every`), with the kind of file (the ranges'
/// `input`), and the EN 13848-5 level limits (`levels`: their `*_mm`
/// bounds are in mm, as the file writes them). The settlement laws carry
/// their ranges in their own file.
fn shipped_files() -> Vec<(&'static str, std::path::PathBuf)> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut files = Vec::new();
    for (kind, dir) in [
        ("vehicle", "scenarios/vehicles"),
        ("track", "scenarios/tracks"),
    ] {
        let mut in_dir: Vec<_> = std::fs::read_dir(root.join(dir))
            .unwrap()
            .map(|e| e.unwrap().path())
            .filter(|p| p.extension().is_some_and(|x| x == "yaml"))
            .collect();
        in_dir.sort();
        files.extend(in_dir.into_iter().map(|p| (kind, p)));
    }
    for f in [
        "network-rail-ineffective-sleepers.yaml",
        "fra-213-109-crossties.yaml",
    ] {
        files.push(("standard", root.join("standards").join(f)));
    }
    files.push(("limits", root.join("standards/limits.yaml")));
    files.push(("levels", root.join("standards/en13848-5.yaml")));
    files
}

/// Every numeric leaf of a YAML document: its path as the errors write it
/// (`bodies[1].inertia.roll`) and its value. A leaf is numeric when it is a
/// number or a string `NUMBER UNIT` (`2.6 MN/m`).
fn numeric_leaves(v: &serde_yaml::Value, path: &str, out: &mut Vec<String>) {
    use serde_yaml::Value;
    match v {
        Value::Mapping(m) => {
            for (k, x) in m {
                let k = k.as_str().unwrap_or_default();
                let p = if path.is_empty() {
                    k.to_string()
                } else {
                    format!("{path}.{k}")
                };
                numeric_leaves(x, &p, out);
            }
        }
        Value::Sequence(s) => {
            for (i, x) in s.iter().enumerate() {
                numeric_leaves(x, &format!("{path}[{i}]"), out);
            }
        }
        // A rail section's name (`60E1`) reads as a YAML number.
        Value::Number(_) if !path.ends_with("rail.section") => out.push(path.to_string()),
        Value::String(s) => {
            if let Some((n, unit)) = s.trim().split_once(' ')
                && n.parse::<f64>().is_ok()
                && !unit.trim().is_empty()
                && unit.len() <= 10
            {
                out.push(path.to_string());
            }
        }
        _ => {}
    }
}

/// `path` as the ranges write fields: an index followed by a field is
/// `[]` (`bodies[1].mass` -> `bodies[].mass`); a coordinate's index stays.
fn field_of(path: &str) -> String {
    let mut out = String::new();
    let mut rest = path;
    while let Some(i) = rest.find('[') {
        let j = rest[i..].find(']').unwrap() + i;
        out.push_str(&rest[..i]);
        if rest[j + 1..].starts_with('.') {
            out.push_str("[]");
        } else {
            out.push_str(&rest[i..=j]);
        }
        rest = &rest[j + 1..];
    }
    out.push_str(rest);
    out
}

/// Whether `field` matches `pattern`, where `*` is any run of characters
/// without a `.`.
fn glob(pattern: &str, field: &str) -> bool {
    match pattern.split_once('*') {
        None => pattern == field,
        Some((head, tail)) => {
            field.starts_with(head)
                && (head.len()..=field.len())
                    .any(|k| !field[head.len()..k].contains('.') && glob(tail, &field[k..]))
        }
    }
}

/// The ranges of `kind`'s files that hold field `path`.
fn ranges_of(kind: &str, path: &str) -> Vec<&'static voidtrack::ranges::Range> {
    let field = field_of(path);
    voidtrack::ranges::every()
        .filter(|r| r.input.split(", ").any(|i| i == kind))
        .filter(|r| {
            let fields = r.field.split(" (").next().unwrap();
            fields.split(", ").any(|p| glob(p, &field))
        })
        .collect()
}

/// Values just outside the union of `ranges` (SI): below and above.
fn outside(ranges: &[&voidtrack::ranges::Range]) -> [f64; 2] {
    let lo = ranges.iter().map(|r| r.min).fold(f64::INFINITY, f64::min);
    let hi = ranges
        .iter()
        .map(|r| r.max)
        .fold(f64::NEG_INFINITY, f64::max);
    let below = if lo > 0.0 {
        lo / 2.0
    } else {
        lo - 1.0_f64.max(lo.abs())
    };
    let above = if hi > 0.0 {
        2.0 * hi + 1.0
    } else {
        hi + 1.0_f64.max(hi.abs())
    };
    [below, above]
}

/// `doc` with the leaf at `path` set to `value`.
fn set_leaf(doc: &mut serde_yaml::Value, path: &str, value: serde_yaml::Value) {
    let mut v = doc;
    for part in path.split('.') {
        let (key, idx) = match part.find('[') {
            Some(i) => (&part[..i], &part[i..]),
            None => (part, ""),
        };
        v = v.get_mut(key).unwrap();
        for n in idx.split(['[', ']']).filter(|s| !s.is_empty()) {
            v = v.get_mut(n.parse::<usize>().unwrap()).unwrap();
        }
    }
    *v = value;
}

/// Parses input text of `kind` as the program does; the error's text.
fn parse_input(kind: &str, text: &str, origin: &str) -> Result<(), String> {
    match kind {
        "vehicle" => voidtrack::vehicle::Vehicle::from_yaml(text, origin)
            .map(drop)
            .map_err(|e| e.to_string()),
        "track" => voidtrack::track::TrackParams::from_yaml(text, origin)
            .map(drop)
            .map_err(|e| e.to_string()),
        "standard" => voidtrack::standards::Standard::parse(text, origin)
            .map(drop)
            .map_err(|e| e.to_string()),
        "levels" => voidtrack::pipeline::degrade::level::parse_levels(text, origin)
            .map(drop)
            .map_err(|e| e.to_string()),
        _ => voidtrack::verdict::Limits::parse(text, origin)
            .map(drop)
            .map_err(|e| e.to_string()),
    }
}

/// A mutated shipped file: (kind, field path, value, YAML text).
type Mutation = (&'static str, String, f64, String);

/// Every numeric field of every shipped vehicle, track, standard and
/// limits file set just below and just above its documented range.
fn file_mutations() -> Vec<Mutation> {
    let mut out = Vec::new();
    for (kind, file) in shipped_files() {
        let text = std::fs::read_to_string(&file).unwrap();
        let name = file.display().to_string();
        // The shipped file itself is valid.
        parse_input(kind, &text, &name).unwrap_or_else(|e| panic!("{e}"));
        let doc: serde_yaml::Value = serde_yaml::from_str(&text).unwrap();
        let mut leaves = Vec::new();
        numeric_leaves(&doc, "", &mut leaves);
        for path in leaves {
            let ranges = ranges_of(kind, &path);
            assert!(
                !ranges.is_empty(),
                "{name}: field `{path}` has no documented range in src/ranges/"
            );
            for v in outside(&ranges) {
                let mut d = doc.clone();
                let value = if v.fract() == 0.0 && v.abs() < 1e15 {
                    serde_yaml::Value::from(v as i64)
                } else {
                    serde_yaml::Value::from(v)
                };
                set_leaf(&mut d, &path, value);
                out.push((kind, path.clone(), v, serde_yaml::to_string(&d).unwrap()));
            }
        }
    }
    out
}

#[test]
fn every_numeric_field_of_every_shipped_file_is_refused_outside_its_range() {
    let t0 = Instant::now();
    let mutations = file_mutations();
    assert!(mutations.len() >= 500, "{} mutations", mutations.len());
    for (kind, path, v, text) in &mutations {
        let e = parse_input(kind, text, "mutated.yaml")
            .expect_err(&format!("{kind} field `{path}` = {v} (SI) was accepted"));
        assert!(
            e.contains("mutated.yaml") && e.contains(&format!("`{path}`")),
            "{kind} `{path}` = {v}: the message does not name the file and field: {e}"
        );
        assert!(
            !e.contains("NaN") && !e.contains("inf "),
            "{kind} `{path}`: {e}"
        );
    }
    assert!(t0.elapsed() < Duration::from_secs(20), "{:?}", t0.elapsed());
    eprintln!(
        "{} mutated shipped files refused in-process in {:?}",
        mutations.len(),
        t0.elapsed()
    );
}

/// The command and files that read a file of `kind` at `file` (written in
/// `dir`): a case, a study or a check that stops at once on a bad input,
/// and cannot run long on a good one (`max_work: 1`).
fn reading_command(dir: &Path, kind: &str, file: &Path, k: usize) -> Vec<String> {
    let f = file.display().to_string();
    let out = dir.join(format!("out-{k}")).display().to_string();
    let case = |field: &str| {
        let p = dir.join(format!("case-{k}.yaml"));
        std::fs::write(
            &p,
            format!(
                "{}speed: 100 mph\nsleepers: 30\nmax_work: 1\n{field}: {f}\n",
                if field == "vehicle" {
                    ""
                } else {
                    "vehicle: class91\n"
                }
            ),
        )
        .unwrap();
        vec![
            "simulate".to_string(),
            p.display().to_string(),
            "--out".into(),
            out.clone(),
        ]
    };
    match kind {
        "vehicle" => case("vehicle"),
        "track" => case("track"),
        "standard" => [
            "check",
            "--standard",
            &f,
            "--layout",
            "SSVSS",
            "--line-speed",
            "90mph",
            "--radius",
            "tangent",
        ]
        .map(String::from)
        .to_vec(),
        _ => {
            let p = dir.join(format!("study-{k}.yaml"));
            std::fs::write(
                &p,
                format!(
                    "study: s{k}\nlimits: {f}\ncase: {{vehicle: class91, max_work: 1}}\nlayouts: [{{name: one, pattern: SSVSS}}]\nmatrix:\n  - {{speed: 100 mph}}\n"
                ),
            )
            .unwrap();
            vec![
                "run".to_string(),
                p.display().to_string(),
                "--out".into(),
                out.clone(),
                "--results".into(),
                format!("{out}-results"),
            ]
        }
    }
}

#[test]
fn a_shipped_file_out_of_range_is_refused_by_the_commands_naming_file_and_field() {
    // One mutation per field and direction through the binary: exit 2,
    // the message naming the mutated file and the field, nothing written.
    let dir = tempfile::tempdir().unwrap();
    let mut seen = std::collections::HashSet::new();
    let t0 = Instant::now();
    let mut n = 0;
    for (k, (kind, path, v, text)) in file_mutations().into_iter().enumerate() {
        // The level limits are built in: no command reads a user's.
        if kind == "levels" || !seen.insert((kind, field_of(&path), v > 0.0)) {
            continue;
        }
        let file = dir.path().join(format!("{kind}-{k}.yaml"));
        std::fs::write(&file, &text).unwrap();
        let args = reading_command(dir.path(), kind, &file, k);
        let a: Vec<&str> = args.iter().map(String::as_str).collect();
        let what = format!("{kind} `{path}` = {v}");
        let err = refused(&a, &format!("`{path}`"), &what);
        assert!(err.contains(&file.display().to_string()), "{what}: {err}");
        n += 1;
    }
    assert!(n >= 80, "{n} commands");
    let written: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|f| f.starts_with("out-"))
        .collect();
    assert!(written.is_empty(), "{written:?}");
    eprintln!(
        "{n} mutated shipped files refused by the commands in {:?}",
        t0.elapsed()
    );
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// Any field of the shipped track set anywhere inside its documented
    /// range is accepted; anywhere outside, refused naming it.
    #[test]
    fn a_track_file_is_valid_exactly_inside_its_ranges(
        pick in 0usize..1000,
        f in 0.0f64..1.0,
        far in 1.0f64..1e6,
    ) {
        let text = std::fs::read_to_string(
            Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/tracks/ballasted-60e1.yaml"),
        ).unwrap();
        let doc: serde_yaml::Value = serde_yaml::from_str(&text).unwrap();
        let mut leaves = Vec::new();
        numeric_leaves(&doc, "", &mut leaves);
        let path = &leaves[pick % leaves.len()];
        let r = ranges_of("track", path)[0];
        let counts = path.starts_with("flexible.");
        // Inside: log-uniform over a wide range, else uniform; above 0 where the
        // range starts at 0 (the roll spring must hold the rail).
        let inside = if r.min > 0.0 && r.max / r.min > 100.0 {
            r.min * (r.max / r.min).powf(f)
        } else {
            r.min + (r.max - r.min) * f.max(1e-3)
        };
        let inside = if counts { inside.round() } else { inside };
        let mut d = doc.clone();
        let value = if counts { serde_yaml::Value::from(inside as i64) } else { serde_yaml::Value::from(inside) };
        set_leaf(&mut d, path, value);
        let ok = parse_input("track", &serde_yaml::to_string(&d).unwrap(), "p.yaml");
        prop_assert!(ok.is_ok(), "`{}` = {}: {:?}", path, inside, ok);
        let beyond = if f < 0.5 { r.min - far * r.min.abs().max(1e-3) } else { r.max + far * r.max.abs() };
        let beyond = if counts { beyond.round() } else { beyond };
        let mut d = doc.clone();
        let value = if counts { serde_yaml::Value::from(beyond as i64) } else { serde_yaml::Value::from(beyond) };
        set_leaf(&mut d, path, value);
        let e = parse_input("track", &serde_yaml::to_string(&d).unwrap(), "p.yaml").unwrap_err();
        prop_assert!(e.contains("p.yaml") && e.contains(&format!("`{}`", path)), "{}", e);
    }
}

#[test]
fn a_bad_reference_stops_assess_and_assess_route_before_they_simulate() {
    // A bad limits or vehicle reference of a site, or of a route's
    // defaults, and an --out that is a file: exit 2 at once, nothing
    // written.
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let a_file = d.join("a-file");
    std::fs::write(&a_file, "x").unwrap();
    let class91 = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/vehicles/class91.yaml"),
    )
    .unwrap();
    // A vehicle whose wheels are 3 m in radius.
    std::fs::write(
        d.join("big-wheels.yaml"),
        class91.replace("wheel_radius: 0.485 m", "wheel_radius: 3 m"),
    )
    .unwrap();
    let site = "site: s\nline_speed: 125 mph\nvehicle: class91\nballast_stiffness: 60 kN/mm\nlayout: SSVSS\nlimits: limits\n";
    let route_sites = "site,title,position_km\ns1,one,1.0\n";
    let readings = "site,sleeper,position_m,gap_mm,status\n".to_string()
        + &(0..5)
            .map(|i| format!("s1,{i},{}.0,{},\n", i, if i == 2 { 9.0 } else { 0.0 }))
            .collect::<String>();
    std::fs::write(d.join("sites.csv"), route_sites).unwrap();
    std::fs::write(d.join("readings.csv"), readings).unwrap();
    let route = "route: r\nsites: sites.csv\nreadings: readings.csv\ndefaults:\n  line_speed: 125 mph\n  ballast_stiffness: 60 kN/mm\n  vehicle: class91\n  limits: limits\n";
    let cases: [(&str, &str, &str, &str, bool); 7] = [
        (
            "assess",
            "limits: limits",
            "limits: no-such-limits",
            "no-such-limits",
            false,
        ),
        (
            "assess",
            "vehicle: class91",
            "vehicle: no-such-vehicle",
            "no-such-vehicle",
            false,
        ),
        (
            "assess",
            "vehicle: class91",
            "vehicle: big-wheels.yaml",
            "wheel_radius",
            false,
        ),
        ("assess", "", "", "not a folder", true),
        (
            "assess-route",
            "limits: limits",
            "limits: no-such-limits",
            "defaults.limits",
            false,
        ),
        (
            "assess-route",
            "vehicle: class91",
            "vehicle: big-wheels.yaml",
            "wheel_radius",
            false,
        ),
        ("assess-route", "", "", "not a folder", true),
    ];
    for (k, (command, from, to, named, onto_file)) in cases.into_iter().enumerate() {
        let (base, ext) = if command == "assess" {
            (site, "site")
        } else {
            (route, "route")
        };
        let input = d.join(format!("{ext}-{k}.yaml"));
        std::fs::write(
            &input,
            if from.is_empty() {
                base.to_string()
            } else {
                base.replace(from, to)
            },
        )
        .unwrap();
        let out = if onto_file {
            a_file.clone()
        } else {
            d.join(format!("out-{k}"))
        };
        let start = Instant::now();
        let run = voidtrack()
            .arg(command)
            .arg(&input)
            .arg("--out")
            .arg(&out)
            .output()
            .unwrap();
        let took = start.elapsed();
        let err = String::from_utf8_lossy(&run.stderr);
        let what = format!("{command} with {to:?}");
        assert_eq!(run.status.code(), Some(2), "{what}: {err}");
        assert!(err.contains(named), "{what}: {err}");
        // Well under a second alone; a margin for a loaded machine.
        assert!(took < Duration::from_secs(3), "{what}: {took:?}");
        eprintln!("{what}: refused in {took:?}");
        if !onto_file {
            assert!(!out.exists(), "{what}: wrote {}", out.display());
        }
    }
    assert_eq!(std::fs::read_to_string(&a_file).unwrap(), "x");
}

/// Issue 13, classes 3 and 5, swept again over the flags: each numeric
/// flag that sets a field with a documented range (`voidtrack::ranges`) is
/// refused just outside it, and NaN, naming the flag (`static` and
/// `receptance` took any sleeper count, element count and ballast
/// stiffness, 1e12 kN/mm or 3 sleepers with a negative monitored zone;
/// `hunting --friction 5` searched for minutes; `check --spacing 1e9m`
/// judged a layout a million km long); a negative value of a `contact`
/// flag reaches its parser (it was "unexpected argument '-1'"); a Slurm
/// partition that would end its `#SBATCH` line and start a command in the
/// job script is refused, nothing written.
#[test]
fn flags_with_a_documented_range_are_refused_outside_it_naming_the_flag() {
    use voidtrack::ranges::{BALLAST_STIFFNESS, ELEMENTS_PER_BAY, FRICTION, SLEEPERS, track};
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let csv = d.join("r.csv").display().to_string();
    let sl = d.join("sl");
    let mut runs: Vec<(Vec<String>, &str)> = Vec::new();
    let s = |v: &[&str]| v.iter().map(|x| x.to_string()).collect::<Vec<_>>();
    let below_above = |r: &voidtrack::ranges::Range, scale: f64| {
        [r.min * scale * 0.5 - 1.0, r.max * scale * 2.0 + 1.0]
    };
    for cmd in [s(&["static"]), s(&["receptance", "--out", &csv])] {
        for v in below_above(&SLEEPERS, 1.0) {
            let mut a = cmd.clone();
            a.extend(s(&[
                "--sleepers",
                &format!("{}", v.max(0.0).round() as usize),
            ]));
            runs.push((a, "--sleepers"));
        }
        for v in [0.0, ELEMENTS_PER_BAY.max * 2.0] {
            let mut a = cmd.clone();
            a.extend(s(&["--elements-per-bay", &format!("{}", v as usize)]));
            runs.push((a, "--elements-per-bay"));
        }
        for v in below_above(&BALLAST_STIFFNESS, 1e-6)
            .map(|k| format!("{k}kN/mm"))
            .into_iter()
            .chain(["1e12kN/mm".to_string(), "nan kN/mm".to_string()])
        {
            let mut a = cmd.clone();
            a.push(format!("--ballast-stiffness={v}"));
            runs.push((a, "--ballast-stiffness"));
        }
    }
    for v in [-0.1, FRICTION.max + 0.5, f64::NAN] {
        runs.push((
            s(&[
                "hunting",
                "--vehicle",
                "single-wheelset",
                &format!("--friction={v}"),
            ]),
            "--friction",
        ));
    }
    let spacing = &track::SLEEPER_SPACING;
    for v in [spacing.min * 0.5, spacing.max * 2.0, 1e9] {
        runs.push((
            s(&[
                "check",
                "--standard",
                "network-rail",
                "--layout",
                "SSVSS",
                "--line-speed",
                "90mph",
                "--radius",
                "tangent",
                "--spacing",
                &format!("{v}m"),
            ]),
            "--spacing",
        ));
        runs.push((
            s(&[
                "layouts",
                "--standard",
                "network-rail",
                "--line-speed",
                "90mph",
                "--radius",
                "tangent",
                "--sleepers",
                "20",
                "--spacing",
                &format!("{v}m"),
                "--out",
                &csv,
            ]),
            "--spacing",
        ));
    }
    for (flag, field) in [("--mu", "mu"), ("--xi", "xi"), ("--poisson", "poisson")] {
        runs.push((
            s(&[
                "contact", "creep", "--a", "6mm", "--b", "4mm", "--load", "100kN", "--mu", "0.3",
                flag, "-2",
            ]),
            field,
        ));
    }
    runs.push((
        s(&[
            "contact",
            "hertz",
            "--wheel-radius",
            "0.46m",
            "--rail-radius",
            "0.3m",
            "--load",
            "100kN",
            "--poisson",
            "-2",
        ]),
        "poisson",
    ));
    for p in ["a'\nrm -rf /\n#", "a;rm -rf /", "short\nlong", "", "a b"] {
        let mut a = s(&["slurm", "quick", "--tasks", "2", "--out"]);
        a.push(sl.display().to_string());
        a.push(format!("--partition={p}"));
        runs.push((a, "--partition"));
    }
    for (args, field) in &runs {
        let a: Vec<&str> = args.iter().map(String::as_str).collect();
        let what = format!("{a:?}");
        refused(&a, field, &what);
    }
    assert!(!sl.exists() && !Path::new(&csv).exists());
    assert_eq!(runs.len(), 34);
}
