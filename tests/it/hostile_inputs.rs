//! Hostile input (issue 13), the degradation's and the profiles' inputs
//! and a route's site rows: the traffic, the horizon and the step bound
//! just outside their documented ranges (`voidtrack::ranges::degrade`),
//! the EN 13848-5 level file's structure, measured profile files with
//! meaningless points (`voidtrack::ranges::profile`), and a route whose
//! site row names a missing or bad file: each refused as an input error
//! naming the file and the field, quickly, with nothing written.

use crate::cli::voidtrack;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};
use voidtrack::contact::profile::{ProfileKind, ReadOptions, parse_profile, read_profile};
use voidtrack::pipeline::degrade::Traffic;
use voidtrack::pipeline::degrade::level::{LEVEL_FILE, parse_levels};
use voidtrack::ranges::{Range, degrade, shown};

/// Values just outside `r` (in its own unit), and meaningless ones.
fn beyond(r: &Range) -> Vec<String> {
    let below = if r.min > 0.0 {
        r.min / 2.0
    } else {
        r.min - 1.0
    };
    let above = 2.0 * r.max + 1.0;
    let mut v: Vec<String> = [below, above, -1.0, 0.0, 1e308]
        .iter()
        .filter(|x| !r.contains(**x))
        .map(|x| x.to_string())
        .collect();
    v.extend([".nan", ".inf", "-.inf"].map(String::from));
    v
}

#[test]
fn a_traffic_outside_its_range_is_refused_naming_the_entry_and_field() {
    let mut n = 0;
    for (field, r, unit) in [
        ("mgt_per_year", &degrade::MGT_PER_YEAR, "MGT/year"),
        (
            "passages_per_day",
            &degrade::PASSAGES_PER_DAY,
            "passages/day",
        ),
    ] {
        // Both ends of the range are accepted.
        for v in [r.min, r.max] {
            let file = format!("traffic: [{{vehicle: class91, {field}: {v}}}]\n");
            Traffic::parse_file(&file, "t.yaml").unwrap_or_else(|e| panic!("{field} {v}: {e}"));
            Traffic::parse_text(&format!("{v} {unit} of class91"))
                .unwrap_or_else(|e| panic!("{field} {v}: {e}"));
        }
        for v in beyond(r) {
            // The second entry, so that the index is named too.
            let file = format!(
                "traffic:\n  - {{vehicle: class91, mgt_per_year: 20}}\n  - {{vehicle: class91, {field}: {v}}}\n"
            );
            let e = Traffic::parse_file(&file, "t.yaml")
                .expect_err(&format!("{field}: {v} was accepted"))
                .to_string();
            assert!(
                e.contains("t.yaml") && e.contains(&format!("`traffic[1].{field}`")),
                "{field} {v}: {e}"
            );
            assert!(!e.contains("NaN") && !e.contains("inf"), "{field} {v}: {e}");
            n += 1;
            let number = v.trim_start_matches('.').replace("-.", "-");
            if let Ok(e) = Traffic::parse_text(&format!("{number} {unit} of class91")) {
                panic!("--traffic {number} {unit}: accepted: {e:?}");
            }
            n += 1;
        }
    }
    assert!(n >= 24, "{n} traffic mutations");
}

/// Runs `degrade` with `args` on the example site into a fresh folder:
/// exit 2 within a few seconds, the message naming `field`, nothing
/// written.
fn degrade_refused(args: &[&str], field: &str) {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let t0 = Instant::now();
    let run = voidtrack()
        .arg("degrade")
        .arg("example-site")
        .args(args)
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    let took = t0.elapsed();
    let err = String::from_utf8_lossy(&run.stderr);
    assert_eq!(run.status.code(), Some(2), "{args:?}: {err}");
    assert!(err.contains(field), "{args:?}: no `{field}` in: {err}");
    assert!(
        !err.contains("NaN") && !err.contains("inf "),
        "{args:?}: {err}"
    );
    assert!(took < Duration::from_secs(10), "{args:?}: {took:?}");
    assert!(!out.exists(), "{args:?}: wrote {}", out.display());
}

#[test]
fn degrade_refuses_a_traffic_horizon_or_step_bound_outside_its_range_at_once() {
    for (args, field) in [
        (vec!["--traffic", "1e9 MGT/year of class91"], "mgt_per_year"),
        (
            vec!["--traffic", "0 passages/day of class91"],
            "passages_per_day",
        ),
        (vec!["--traffic", "NaN MGT/year of class91"], "mgt_per_year"),
        (vec!["--years", "1000"], "years"),
        (vec!["--years", "1e-12"], "years"),
        (vec!["--years", "-1"], "years"),
        (vec!["--max-increment", "10mm"], "max_increment"),
        (vec!["--max-increment", "0.0001mm"], "max_increment"),
    ] {
        degrade_refused(&args, field);
    }
    // The range's own ends are what the messages say.
    let e = voidtrack::pipeline::degrade::setup::Options::merge(
        None,
        "s.yaml",
        None,
        None,
        Some(degrade::YEARS.max * 1.01),
        None,
        None,
        None,
    )
    .unwrap()
    .validate()
    .unwrap_err()
    .to_string();
    assert!(e.contains(degrade::YEARS.text), "{e}");
}

/// The shipped level file with `from` replaced by `to` (once).
fn levels_with(from: &str, to: &str) -> String {
    let text = LEVEL_FILE.1;
    assert!(text.contains(from), "{from}");
    text.replacen(from, to, 1)
}

#[test]
fn a_level_file_with_its_limits_out_of_order_is_refused_naming_the_band() {
    parse_levels(LEVEL_FILE.1, "l.yaml").unwrap();
    for (from, to, field) in [
        // The alert limit outside its own range.
        (
            "alert_mm: 12, alert_range_mm: [12, 18]",
            "alert_mm: 20, alert_range_mm: [12, 18]",
            "bands[0].alert_mm",
        ),
        // A range high to low.
        (
            "intervention_range_mm: [17, 21]",
            "intervention_range_mm: [21, 17]",
            "bands[0].intervention_range_mm",
        ),
        // The intervention range above the immediate action limit.
        (
            "intervention_range_mm: [10, 17], immediate_action_mm: 26",
            "intervention_range_mm: [10, 17], immediate_action_mm: 16",
            "bands[1].intervention_range_mm",
        ),
        // The bands out of order.
        ("{up_to: 120 km/h", "{up_to: 60 km/h", "bands[1].up_to"),
    ] {
        let e = parse_levels(&levels_with(from, to), "l.yaml")
            .expect_err(&format!("{to} was accepted"))
            .to_string();
        assert!(e.contains("l.yaml") && e.contains(field), "{to}: {e}");
    }
    let e = parse_levels(
        &levels_with("bands:\n", "bands: []\nx:\n")
            .lines()
            .filter(|l| !l.starts_with("x:") && !l.starts_with("  - "))
            .collect::<Vec<_>>()
            .join("\n"),
        "l.yaml",
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("`bands`") && e.contains("at least one"), "{e}");
}

// ------------------------------------------------------------ profiles

/// A valid rail head: a 300 mm crown arc, 61 points 1 mm apart (mm).
fn rail_points() -> Vec<[f64; 2]> {
    (0..=60)
        .map(|i| {
            let e = -30.0 + i as f64;
            [e, 300.0 - (300.0f64 * 300.0 - e * e).sqrt()]
        })
        .collect()
}

/// `points` written as a file of format `ext` (the texts of the points,
/// so that a mutation can put any token in), and the line of point 0.
fn profile_text(ext: &str, points: &[[String; 2]]) -> (String, usize) {
    let body: String = points
        .iter()
        .map(|p| format!("{} {}\n", p[0], p[1]))
        .collect();
    match ext {
        "prr" => (
            format!(
                "header.begin\n  type = 0\nheader.end\nspline.begin\n  point.begin\n{body}  point.end\nspline.end\n"
            ),
            6,
        ),
        // MiniProf X points to the track centre: any sign reads.
        "ban" => (format!("Foo=1\nColumnDef=X,Y\n{body}"), 3),
        _ => (format!("lateral vertical\n{body}"), 2),
    }
}

fn as_text(points: &[[f64; 2]]) -> Vec<[String; 2]> {
    points
        .iter()
        .map(|p| [p[0].to_string(), p[1].to_string()])
        .collect()
}

#[test]
fn a_profile_with_meaningless_points_is_refused_naming_the_file_line_and_point() {
    let opts = ReadOptions::default();
    let good = rail_points();
    let t0 = Instant::now();
    let mut n = 0;
    for ext in ["csv", "prr", "ban"] {
        let origin = format!("rail.{ext}");
        let (text, _) = profile_text(ext, &as_text(&good));
        let p = parse_profile(&text, &origin, ext, ProfileKind::Rail, &opts)
            .unwrap_or_else(|e| panic!("{e}"));
        // The same points in reverse order are the same profile.
        let mut rev = good.clone();
        rev.reverse();
        let (text, _) = profile_text(ext, &as_text(&rev));
        let r = parse_profile(&text, &origin, ext, ProfileKind::Rail, &opts).unwrap();
        assert_eq!(p.points.len(), r.points.len());
        for (a, b) in p.points.iter().zip(&r.points) {
            assert!((a.lateral - b.lateral).abs() < 1e-12, "{ext}");
            assert!((a.vertical - b.vertical).abs() < 1e-12, "{ext}");
        }
        // A coordinate that is no number, or out of range, on the first
        // point (which a CSV would otherwise take for a header), a middle
        // one and the last.
        for k in [0, 30, 60] {
            for (c, name) in ["lateral", "vertical"].iter().enumerate() {
                for bad in [
                    "NaN", "nan", "inf", "-inf", "1e309", "1e308", "-1e308", "600",
                ] {
                    let mut pts = as_text(&good);
                    pts[k][c] = bad.to_string();
                    let (text, first) = profile_text(ext, &pts);
                    let e = parse_profile(&text, &origin, ext, ProfileKind::Rail, &opts)
                        .expect_err(&format!("{ext} point {k} {name} = {bad} accepted"));
                    let msg = e.to_string();
                    let line = format!("line {}", first + k);
                    assert!(
                        msg.starts_with(&origin) && msg.contains(&line) && msg.contains(name),
                        "{ext} point {k} {name} = {bad}: {msg}"
                    );
                    assert!(
                        msg.contains("-500 to 500 mm"),
                        "{ext} point {k} {name} = {bad}: {msg}"
                    );
                    assert!(!msg.contains("NaN") && !msg.contains("inf"), "{msg}");
                    n += 1;
                }
            }
        }
        // A file in µm read as mm.
        let um: Vec<[f64; 2]> = good.iter().map(|p| [p[0] * 1e3, p[1] * 1e3]).collect();
        let (text, _) = profile_text(ext, &as_text(&um));
        let e = parse_profile(&text, &origin, ext, ProfileKind::Rail, &opts).unwrap_err();
        assert!(e.to_string().contains("point 1 (lateral)"), "{e}");
        // A jump: one point moved 40 mm away (a hole, or out of order).
        let mut pts = good.clone();
        pts[20][0] += 40.0;
        let (text, first) = profile_text(ext, &as_text(&pts));
        let e = parse_profile(&text, &origin, ext, ProfileKind::Rail, &opts).unwrap_err();
        assert_eq!(e.line, Some(first + 20), "{e}");
        assert!(
            e.message
                .contains("point 21 (distance from the point before)")
                && e.message.contains("at most 20 mm"),
            "{e}"
        );
        // Too few points: 1, or 4, or 61 copies of one point.
        for pts in [good[..1].to_vec(), good[..4].to_vec(), vec![good[3]; 61]] {
            let (text, _) = profile_text(ext, &as_text(&pts));
            let e = parse_profile(&text, &origin, ext, ProfileKind::Rail, &opts).unwrap_err();
            assert!(
                e.message.contains("points (their number)")
                    && e.message.contains("5 to 20000 points"),
                "{ext}, {} points: {e}",
                pts.len()
            );
        }
        n += 6;
    }
    assert!(n >= 150, "{n} profile mutations");
    assert!(t0.elapsed() < Duration::from_secs(10), "{:?}", t0.elapsed());
    eprintln!("{n} mutated profiles refused in {:?}", t0.elapsed());
}

#[test]
fn a_profile_file_beyond_the_point_or_size_limit_is_refused_by_the_commands() {
    let dir = tempfile::tempdir().unwrap();
    // 25 000 points 5 µm apart (under the size limit): refused by count,
    // at the first point beyond the limit.
    let many: Vec<[f64; 2]> = (0..25_000)
        .map(|i| {
            let e = -30.0 + i as f64 * 0.005;
            [e, 1e-4 * e * e]
        })
        .collect();
    let (text, first) = profile_text("csv", &as_text(&many));
    let file = dir.path().join("many.csv");
    std::fs::write(&file, &text).unwrap();
    let e = read_profile(&file, ProfileKind::Rail, &ReadOptions::default()).unwrap_err();
    assert_eq!(e.line, Some(first + 20_000), "{e}");
    assert!(e.message.contains("5 to 20000"), "{e}");
    // 10⁶ points: beyond the input size limit, refused before reading.
    let huge: String = (0..1_000_000)
        .map(|i| format!("{:.6},{:.6}\n", -30.0 + i as f64 * 6e-5, 0.0))
        .collect();
    let big = dir.path().join("huge.csv");
    std::fs::write(&big, huge).unwrap();
    for (f, named) in [(&file, "5 to 20000"), (&big, "MiB")] {
        let t0 = Instant::now();
        let run = voidtrack()
            .args(["contact", "geometry", "--wheel", "s1002", "--rail"])
            .arg(f)
            .args(["--shift", "0mm..1mm", "--step", "1mm", "--out"])
            .arg(dir.path().join("g.csv"))
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&run.stderr);
        assert_eq!(run.status.code(), Some(2), "{err}");
        assert!(
            err.contains(&f.display().to_string()) && err.contains(named),
            "{err}"
        );
        assert!(t0.elapsed() < Duration::from_secs(10), "{:?}", t0.elapsed());
        assert!(!dir.path().join("g.csv").exists());
    }
}

// --------------------------------------------------------------- routes

#[test]
fn a_site_row_naming_a_missing_or_bad_file_stops_the_route_before_anything_is_written() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let class91 = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/vehicles/class91.yaml"),
    )
    .unwrap();
    std::fs::write(
        d.join("big-wheels.yaml"),
        class91.replace("wheel_radius: 0.485 m", "wheel_radius: 3 m"),
    )
    .unwrap();
    let readings = "site,sleeper,position_m,gap_mm,status\n".to_string()
        + &["s1", "s2"]
            .iter()
            .flat_map(|s| {
                (0..5).map(move |i| format!("{s},{i},{i}.0,{},\n", if i == 2 { 9.0 } else { 0.0 }))
            })
            .collect::<String>();
    std::fs::write(d.join("readings.csv"), readings).unwrap();
    let route = "route: r\nsites: sites.csv\nreadings: readings.csv\ndefaults:\n  line_speed: 125 mph\n  ballast_stiffness: 60 kN/mm\n  vehicle: class91\n";
    std::fs::write(d.join("route.yaml"), route).unwrap();
    let cases: [(&str, &str, &str); 5] = [
        ("vehicle", "no-such-vehicle", "no-such-vehicle"),
        ("vehicle", "big-wheels.yaml", "wheel_radius"),
        ("track", "no-such-track.yaml", "no-such-track"),
        ("standard", "no-such-standard", "no-such-standard"),
        ("limits", "../no-such-limits.yaml", "no-such-limits"),
    ];
    for (k, (column, value, named)) in cases.into_iter().enumerate() {
        // The bad cell on the second row: the first site is fine.
        std::fs::write(
            d.join("sites.csv"),
            format!("site,title,position_km,{column}\ns1,one,1.0,\ns2,two,2.0,{value}\n"),
        )
        .unwrap();
        let out: PathBuf = d.join(format!("out-{k}"));
        let t0 = Instant::now();
        let run = voidtrack()
            .arg("assess-route")
            .arg(d.join("route.yaml"))
            .arg("--out")
            .arg(&out)
            .output()
            .unwrap();
        let took = t0.elapsed();
        let err = String::from_utf8_lossy(&run.stderr);
        let what = format!("{column}: {value}");
        assert_eq!(run.status.code(), Some(2), "{what}: {err}");
        for part in [
            "route.yaml",
            &format!("`sites[s2].{column}`"),
            "sites.csv, line 3, column 4",
            named,
        ] {
            assert!(err.contains(part), "{what}: no {part:?} in: {err}");
        }
        assert!(took < Duration::from_secs(5), "{what}: {took:?}");
        assert!(!out.exists(), "{what}: wrote {}", out.display());
    }
}

// ------------------------------------------------------- class 5, again

/// Runs `args` in `dir`: (exit code, stderr).
fn run_in(dir: &Path, args: &[&str]) -> (Option<i32>, String) {
    let out = voidtrack().current_dir(dir).args(args).output().unwrap();
    (
        out.status.code(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn the_class_5_examples_of_issue_13_say_what_happened() {
    // Each example of the issue's class 5 ("errors that say what
    // happened") through the binary: exit 2, the file and field named,
    // nothing misleading, no line of a file that is not an input quoted.
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let base = "vehicle: class91\nspeed: 100 mph\nsleepers: 30\nmax_work: 1e9\n";
    let write = |name: &str, text: &str| std::fs::write(d.join(name), text).unwrap();
    // A password-file-like text and a plain text given as a track.
    write(
        "shadow",
        "root:$6$SECRETHASH:19000:0:99999:7:::\ndaemon:*:19000:0:99999:7:::\n",
    );
    write("notes.txt", "SECRETLINE of some notes\nand another\n");
    write("a-file", "x");
    let cases: Vec<(&str, String, Vec<&str>, Vec<&str>)> = vec![
        // (what, case text, must contain, must not contain)
        (
            "a track that is a password file",
            format!("{base}track: shadow\n"),
            vec!["shadow", "not shown"],
            vec!["SECRETHASH", "root:"],
        ),
        (
            "a track that is a text file",
            format!("{base}track: notes.txt\n"),
            vec!["notes.txt", "not shown"],
            vec!["SECRETLINE"],
        ),
        (
            "sleepers: 0",
            base.replace("sleepers: 30", "sleepers: 0"),
            vec!["`sleepers`", "5 to 2000"],
            vec!["18446744073709551615", "does not exist"],
        ),
        (
            "a bare ballast stiffness",
            format!("{base}ballast_stiffness: 60\n"),
            vec![
                "`ballast_stiffness`",
                "1 to 1000 kN/mm",
                "got 0.00006 kN/mm",
            ],
            vec!["`sleepers`", "0.0000599999"],
        ),
    ];
    for (k, (what, text, must, must_not)) in cases.iter().enumerate() {
        let name = format!("case-{k}.yaml");
        write(&name, text);
        let (code, err) = run_in(d, &["simulate", &name, "--out", &format!("out-{k}")]);
        assert_eq!(code, Some(2), "{what}: {err}");
        // The file at fault: the case, or the track it names.
        if !what.starts_with("a track") {
            assert!(err.contains(&name), "{what}: {err}");
        }
        for m in must {
            assert!(err.contains(m), "{what}: no {m:?} in {err}");
        }
        for m in must_not {
            assert!(!err.contains(m), "{what}: {m:?} in {err}");
        }
        assert!(!d.join(format!("out-{k}")).exists(), "{what}");
    }
    // A study with a YAML error is that error, not "unknown field `study`".
    write(
        "study.yaml",
        "study: s\ncase: {vehicle: class91\nlayouts: [{name: a, pattern: SVS}]\n",
    );
    let (code, err) = run_in(d, &["simulate", "study.yaml", "--out", "o"]);
    assert_eq!(code, Some(2), "{err}");
    assert!(
        err.contains("study.yaml") && err.contains("not valid YAML"),
        "{err}"
    );
    assert!(!err.contains("unknown field"), "{err}");
    // A 100 mm gap is inside the 0 to 100 mm the message gives.
    let check = |gap: &str| {
        run_in(
            d,
            &[
                "check",
                "--standard",
                "network-rail",
                "--layout",
                "SSVSS",
                "--radius",
                "tangent",
                "--line-speed",
                "90mph",
                "--void-gap",
                gap,
            ],
        )
    };
    assert_eq!(check("100mm").0, Some(0));
    let (code, err) = check("100.001mm");
    assert_eq!(code, Some(2), "{err}");
    assert!(
        err.contains("0 to 100 mm") && err.contains("got 100.001 mm"),
        "{err}"
    );
    // --out onto a file: refused before the run, "File exists" once at most.
    write("case-ok.yaml", base);
    let t0 = Instant::now();
    let (code, err) = run_in(d, &["simulate", "case-ok.yaml", "--out", "a-file"]);
    assert_eq!(code, Some(2), "{err}");
    assert!(
        err.contains("a-file") && err.contains("not a folder"),
        "{err}"
    );
    assert!(err.matches("File exists").count() <= 1, "{err}");
    assert!(
        t0.elapsed() < Duration::from_secs(3),
        "ran first: {:?}",
        t0.elapsed()
    );
    assert_eq!(std::fs::read_to_string(d.join("a-file")).unwrap(), "x");
}

#[test]
fn a_negative_damping_is_one_message() {
    let class91 = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/vehicles/class91.yaml"),
    )
    .unwrap();
    for bad in ["-50 kNs/m", "0 kNs/m"] {
        let text = class91.replacen("damping: 50 kNs/m", &format!("damping: {bad}"), 1);
        let e = voidtrack::vehicle::Vehicle::from_yaml(&text, "v.yaml")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("v.yaml") && e.contains(".damping`"),
            "{bad}: {e}"
        );
        assert!(e.contains("> 0 for a damper"), "{bad}: {e}");
        // One message: not "must be > 0 ...; and field ...: must be 0 to ...".
        assert_eq!(e.matches("must").count(), 1, "{bad}: {e}");
        assert!(!e.contains("; and "), "{bad}: {e}");
    }
}

/// The README's table of the shipped settlement laws' parameters with
/// their documented ranges (`standards/settlement-laws.yaml`).
fn law_table() -> String {
    let laws = voidtrack::pipeline::degrade::Laws::shipped();
    let mut out = String::from("| law | parameter | value | allowed |\n|---|---|---|---|\n");
    for law in &laws.laws {
        for (name, p) in &law.parameters {
            let unit = if p.unit == "-" { "" } else { p.unit.as_str() };
            let [lo, hi] = p.range;
            out.push_str(&format!(
                "| `{}` | `{name}` | {} | {} to {} |\n",
                law.name,
                shown(p.value, unit),
                shown(lo, ""),
                shown(hi, unit)
            ));
        }
    }
    out
}

#[test]
fn every_settlement_law_parameter_is_listed_and_refused_outside_its_range() {
    let readme = include_str!("../../README.md");
    assert!(
        readme.contains(&law_table()),
        "README.md's table of settlement-law parameters differs from standards/settlement-laws.yaml; put this table there:\n{}",
        law_table()
    );
    let (origin, text) = voidtrack::pipeline::degrade::law::LAWS_FILE;
    let doc: serde_yaml::Value = serde_yaml::from_str(text).unwrap();
    let laws = voidtrack::pipeline::degrade::Laws::shipped();
    let mut n = 0;
    for (i, law) in laws.laws.iter().enumerate() {
        for (name, p) in &law.parameters {
            let span = (p.range[1] - p.range[0]).max(p.range[1].abs()).max(1e-12);
            for v in [p.range[0] - 0.5 * span, p.range[1] + 0.5 * span, f64::NAN] {
                let mut d = doc.clone();
                d["laws"][i]["parameters"][name.as_str()]["value"] = serde_yaml::Value::from(v);
                let e = voidtrack::pipeline::degrade::Laws::parse(
                    &serde_yaml::to_string(&d).unwrap(),
                    "laws.yaml",
                )
                .expect_err(&format!("{origin}: {} {name} = {v} accepted", law.name))
                .to_string();
                let field = format!("`laws[{i}].parameters.{name}.value`");
                assert!(e.contains("laws.yaml") && e.contains(&field), "{e}");
                n += 1;
            }
        }
    }
    assert!(n >= 45, "{n} law mutations");
}

/// Issue 13, class 5: "a legal `dt: 1e-3 s` fails on a default the user
/// never wrote". The documented range of `dt` holds 1 ms, so a case that
/// asks for it runs, at that step, through the binary (exit 0).
#[test]
fn a_legal_coarse_time_step_is_honoured() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    std::fs::write(
        d.join("coarse.yaml"),
        "vehicle: class91\nspeed: 100 mph\nsleepers: 30\ndt: 1e-3 s\n",
    )
    .unwrap();
    let (code, err) = run_in(d, &["simulate", "coarse.yaml", "--out", "o"]);
    assert_eq!(code, Some(0), "{err}");
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(d.join("o/summary.json")).unwrap()).unwrap();
    assert_eq!(summary["dt_s"].as_f64(), Some(1e-3), "{summary}");
}

// ------------------------------------------------ a study that judges nothing

/// An irregularity file whose positions go backwards: it is read when a
/// case runs, so every case that names it fails at the simulate stage.
const BAD_IRREGULARITY: &str = "position_m,vertical_mm\n0,0\n2,0.1\n1,0\n";

/// Runs `args` in `dir`: (exit code, stdout, stderr).
fn run_out(dir: &Path, args: &[&str]) -> (Option<i32>, String, String) {
    let out = voidtrack().current_dir(dir).args(args).output().unwrap();
    (
        out.status.code(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// Issue 13, class 5: "a study whose every case fails exits 2 (an error),
/// not 1 (a verdict), and its report does not say '0 of 0 checks fail'".
/// Every command that sweeps cases (`run`, `simulate`, `reduce`, `report`,
/// `assess`, `assess-route` with and without `--shard`) exits 2 with all N
/// cases failed and the first failure named; the report says that no case
/// finished, lists the failures and holds no figure, table or verdict; a
/// site is not told to "repair before traffic" from failed runs.
#[test]
fn a_study_site_or_route_none_of_whose_cases_finish_is_an_error() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    std::fs::write(d.join("bad.csv"), BAD_IRREGULARITY).unwrap();
    std::fs::write(
        d.join("s.yaml"),
        "study: all-fail\ncase: {vehicle: class91, sleepers: 30, outputs: {histories: false}, irregularity: bad.csv}\nlayouts: [{name: one-void, pattern: V}]\nmatrix:\n  - {speed: [60 mph, 100 mph]}\n",
    )
    .unwrap();
    let first = "the first, `nominal, 60 mph`";
    let why = "bad.csv: field `line 4`: positions must increase";
    let (code, out, err) = run_out(d, &["run", "s.yaml", "--out", "rep", "--results", "res"]);
    assert_eq!(code, Some(2), "{out}{err}");
    for part in ["all 4 cases failed", first, why, "no verdict"] {
        assert!(err.contains(part), "no {part:?} in: {err}");
    }
    let md = std::fs::read_to_string(d.join("rep/report.md")).unwrap();
    let html = std::fs::read_to_string(d.join("rep/index.html")).unwrap();
    for page in [&md, &html] {
        assert!(
            page.contains("No case finished") && page.contains("positions must increase"),
            "{page}"
        );
        for verdict in [
            "checks fail",
            "complies",
            "Maxima",
            "<svg",
            "Engineering limits",
        ] {
            assert!(!page.contains(verdict), "{verdict:?} in: {page}");
        }
    }
    let mut files: Vec<String> = std::fs::read_dir(d.join("rep"))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    files.sort();
    assert_eq!(files, ["cases.csv", "index.html", "report.md"]);
    for args in [
        &["simulate", "s.yaml", "--out", "res2"][..],
        &["reduce", "res"],
        &["report", "res", "--out", "rep2"],
    ] {
        let (code, out, err) = run_out(d, args);
        assert_eq!(code, Some(2), "{args:?}: {out}{err}");
        assert!(err.contains(first) && err.contains(why), "{args:?}: {err}");
    }
    // A site: every case fails, so no recommendation (it would be "repair").
    std::fs::write(
        d.join("site.yaml"),
        "site: all-fail\nline_speed: 125 mph\nradius: tangent\nvehicle: class91\ntrack: ballasted-60e1\nballast_stiffness: 60 kN/mm\nlayout: SSSVSSS\ncase: {sleepers: 30, irregularity: bad.csv}\n",
    )
    .unwrap();
    for args in [
        &["assess", "site.yaml"][..],
        &["assess", "site.yaml", "--json"],
    ] {
        let (code, out, err) = run_out(d, args);
        assert_eq!(code, Some(2), "{args:?}: {out}{err}");
        assert!(
            err.contains("no case of the site all-fail finished: all 6 cases failed")
                && err.contains(why),
            "{err}"
        );
        assert!(!out.contains("repair"), "{out}");
    }
    // A route of two such sites, in one sweep and as a shard.
    std::fs::write(
        d.join("sites.csv"),
        "site,title,position_km\nsa,a,1.0\nsb,b,2.0\n",
    )
    .unwrap();
    let mut readings = "site,sleeper,position_m,gap_mm,status\n".to_string();
    for s in ["sa", "sb"] {
        for i in 0..7 {
            let gap = if i == 3 { 8.0 } else { 0.0 };
            readings.push_str(&format!("{s},{i},{:.2},{gap},sound\n", 0.65 * i as f64));
        }
    }
    std::fs::write(d.join("readings.csv"), readings).unwrap();
    let route = "route: all-fail\nsites: sites.csv\nreadings: readings.csv\ndefaults:\n  line_speed: 125 mph\n  radius: tangent\n  vehicle: class91\n  ballast_stiffness: 60 kN/mm\n";
    std::fs::write(
        d.join("route.yaml"),
        format!("{route}  case: {{sleepers: 30, irregularity: bad.csv}}\n"),
    )
    .unwrap();
    for args in [
        &["assess-route", "route.yaml", "--out", "r1"][..],
        &["assess-route", "route.yaml", "--out", "r1", "--json"],
        &[
            "assess-route",
            "route.yaml",
            "--out",
            "r2",
            "--shard",
            "1/1",
        ],
    ] {
        let (code, out, err) = run_out(d, args);
        assert_eq!(code, Some(2), "{args:?}: {out}{err}");
        assert!(
            err.contains("no case of the route all-fail") && err.contains("all 6 cases failed"),
            "{args:?}: {err}"
        );
        assert!(!out.contains("\"sites\""), "{args:?}: {out}");
    }
    // A route none of whose sites could be assessed judges nothing either.
    std::fs::write(
        d.join("route2.yaml"),
        route.replace("  ballast_stiffness: 60 kN/mm\n", ""),
    )
    .unwrap();
    let (code, out, err) = run_out(d, &["assess-route", "route2.yaml", "--out", "r3"]);
    assert_eq!(code, Some(2), "{out}{err}");
    assert!(
        err.contains("no site of the route all-fail could be assessed: all 2 sites")
            && err.contains("the first, sa: sites.csv, line 2")
            && err.contains("ballast_stiffness"),
        "{err}"
    );
}

/// A study SOME of whose cases fail is a verdict (exit 1), as before: its
/// report lists the failed cases and says that the limit checks are over
/// the finished cases only.
#[test]
fn a_study_some_of_whose_cases_fail_is_a_verdict_that_says_so() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    std::fs::write(d.join("bad.csv"), BAD_IRREGULARITY).unwrap();
    std::fs::write(
        d.join("s.yaml"),
        "study: some-fail\ncase: {vehicle: class91, sleepers: 30, outputs: {histories: false}}\nlayouts: [{name: one-void, pattern: V}]\nmatrix:\n  - {speed: 100 mph}\n  - {speed: 60 mph, irregularity: bad.csv}\n",
    )
    .unwrap();
    let (code, out, err) = run_out(d, &["run", "s.yaml", "--out", "rep", "--results", "res"]);
    assert_eq!(code, Some(1), "{out}{err}");
    let md = std::fs::read_to_string(d.join("rep/report.md")).unwrap();
    assert!(
        md.contains("## Failed cases") && md.contains("positions must increase"),
        "{md}"
    );
    assert!(
        md.contains(
            "checks fail (of the finished cases: the 2 cases that did not finish are not checked)"
        ),
        "{md}"
    );
    assert!(!md.contains("No case finished"), "{md}");
}

/// YAML reads an unquoted `60e1` (the built-in rail profile's name) as the
/// number 600. A case file's text field keeps what was written; a study's
/// `case:` and matrix, a site's `case:` and a route's defaults, which are
/// copied into the cases, would have run profile `600.0`: each is refused
/// naming the field and the quoted form. Quoted, the name is honoured.
#[test]
fn an_unquoted_name_that_yaml_reads_as_a_number_is_refused_naming_the_field() {
    use voidtrack::pipeline::plan::Study;
    // Honoured where the field is text.
    let c = voidtrack::case::CaseFile::from_yaml(
        "vehicle: class91\nspeed: 100 mph\nrail_profile: 60e1\n",
        "c.yaml",
    )
    .unwrap();
    assert_eq!(c.rail_profile, "60e1");
    let quoted = "study: q\ncase: {vehicle: class91, rail_profile: \"60e1\"}\nlayouts: [{name: v, pattern: V}]\nmatrix:\n  - {speed: 100 mph, wheel_profile: \"1e3\"}\n";
    let plan = Study::parse(quoted, "q.yaml", None)
        .unwrap()
        .plan()
        .unwrap();
    assert!(
        plan.cases
            .iter()
            .all(|c| c.case.rail_profile == "60e1" && c.case.wheel_profile == "1e3")
    );
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let study = |case: &str, row: &str| {
        format!(
            "study: n\ncase: {{vehicle: class91, sleepers: 30{case}}}\nlayouts: [{{name: v, pattern: V}}]\nmatrix:\n  - {{speed: 100 mph{row}}}\n"
        )
    };
    let mut runs: Vec<(String, Vec<&str>, &str)> = Vec::new();
    for (k, (case, row, field)) in [
        (", rail_profile: 60e1", "", "case.rail_profile"),
        (", wheel_profile: 1e3", "", "case.wheel_profile"),
        (", track: 1E2", "", "case.track"),
        (
            "",
            ", rail_profile: [uic60, 60e1]",
            "matrix[0].rail_profile[1]",
        ),
        ("", ", vehicle: true", "matrix[0].vehicle"),
        ("", ", irregularity: 12", "matrix[0].irregularity"),
    ]
    .into_iter()
    .enumerate()
    {
        let f = format!("s{k}.yaml");
        std::fs::write(d.join(&f), study(case, row)).unwrap();
        runs.push((
            f.clone(),
            vec!["run", "--out", "rep", "--results", "res"],
            field,
        ));
        runs.push((f.clone(), vec!["simulate", "--out", "res"], field));
        runs.push((f, vec!["slurm", "--tasks", "2", "--out", "sl"], field));
    }
    std::fs::write(
        d.join("site.yaml"),
        "site: n\nline_speed: 125 mph\nradius: tangent\nvehicle: class91\ntrack: ballasted-60e1\nballast_stiffness: 60 kN/mm\nlayout: SSVSS\ncase: {rail_profile: 60e1}\n",
    )
    .unwrap();
    runs.push(("site.yaml".into(), vec!["assess"], "case.rail_profile"));
    runs.push((
        "site.yaml".into(),
        vec!["degrade", "--out", "res"],
        "case.rail_profile",
    ));
    runs.push((
        "s0.yaml".into(),
        vec!["degrade", "--out", "res"],
        "case.rail_profile",
    ));
    std::fs::write(d.join("sites.csv"), "site,title,position_km\nsa,a,1.0\n").unwrap();
    std::fs::write(
        d.join("readings.csv"),
        "site,sleeper,position_m,gap_mm,status\nsa,0,0,0,sound\nsa,1,0.65,8,sound\nsa,2,1.3,0,sound\n",
    )
    .unwrap();
    let route = "route: n\nsites: sites.csv\nreadings: readings.csv\ndefaults:\n  line_speed: 125 mph\n  radius: tangent\n  ballast_stiffness: 60 kN/mm\n";
    for (k, (extra, field)) in [
        (
            "  vehicle: class91\n  case: {rail_profile: 60e1}\n",
            "defaults.case.rail_profile",
        ),
        ("  vehicle: 60e1\n", "defaults.vehicle"),
    ]
    .into_iter()
    .enumerate()
    {
        let f = format!("route{k}.yaml");
        std::fs::write(d.join(&f), format!("{route}{extra}")).unwrap();
        runs.push((f.clone(), vec!["assess-route", "--out", "ro"], field));
        runs.push((f, vec!["slurm", "--tasks", "2", "--out", "sl"], field));
    }
    // A route's sites_dir site file.
    std::fs::create_dir(d.join("sd")).unwrap();
    std::fs::copy(d.join("site.yaml"), d.join("sd/n.yaml")).unwrap();
    std::fs::write(d.join("route-dir.yaml"), "route: n\nsites_dir: sd\n").unwrap();
    let (code, out, err) = run_out(d, &["assess-route", "route-dir.yaml", "--out", "ro"]);
    assert_eq!(code, Some(2), "{out}{err}");
    assert!(
        err.contains("n.yaml") && err.contains("field `case.rail_profile`"),
        "{err}"
    );
    assert!(!d.join("ro").exists());
    for (file, args, field) in &runs {
        let mut a = vec![args[0], file.as_str()];
        a.extend(&args[1..]);
        let t0 = Instant::now();
        let (code, out, err) = run_out(d, &a);
        assert_eq!(code, Some(2), "{a:?}: {out}{err}");
        for part in [file.as_str(), &format!("field `{field}`"), "quote the name"] {
            assert!(err.contains(part), "{a:?}: no {part:?} in: {err}");
        }
        assert!(t0.elapsed() < Duration::from_secs(5), "{a:?}");
        for written in ["rep", "res", "sl", "ro"] {
            assert!(!d.join(written).exists(), "{a:?} wrote {written}");
        }
    }
}

/// A site's `gap` (of each V of its S/V layout) outside the range its
/// study has for it was refused by the standard as "void gap must be 0 to
/// 100 mm", naming neither the site file nor the field: now the file and
/// `gap`, before anything runs.
#[test]
fn a_site_gap_out_of_range_names_the_site_file_and_field() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    for (k, gap) in ["300 mm", "0 mm", "-1 mm", "1e308 mm"]
        .into_iter()
        .enumerate()
    {
        let f = format!("site{k}.yaml");
        std::fs::write(
            d.join(&f),
            format!("site: g\nline_speed: 125 mph\nradius: tangent\nvehicle: class91\ntrack: ballasted-60e1\nballast_stiffness: 60 kN/mm\nlayout: SSVSS\ngap: {gap}\n"),
        )
        .unwrap();
        let t0 = Instant::now();
        let (code, out, err) = run_out(d, &["assess", &f, "--out", "o"]);
        assert_eq!(code, Some(2), "{gap}: {out}{err}");
        assert!(
            err.contains(&format!(
                "{f}: field `gap`: must be > 0 mm and at most 100 mm"
            )),
            "{gap}: {err}"
        );
        assert!(
            t0.elapsed() < Duration::from_secs(5) && !d.join("o").exists(),
            "{gap}"
        );
    }
}

/// Class 2 for studies: the number of cases is counted from the matrix
/// before any case is made, and a study beyond `max_cases` (5000 unless
/// raised) is refused with the count, the limit and the field that raises
/// it: 3 lists of 30 values (27,000 points × 2 cases) were planned for
/// minutes before. At the limit exactly the study is accepted.
#[test]
fn a_study_beyond_its_case_limit_is_refused_before_it_is_planned() {
    use voidtrack::pipeline::plan::Study;
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let list = |unit: &str, from: usize| {
        (0..30)
            .map(|i| format!("{} {unit}", from + i))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let big = format!(
        "study: big\ncase: {{vehicle: class91}}\nlayouts:\n  - {{name: one, pattern: V}}\n\
         matrix:\n  - {{speed: [{}], ballast_stiffness: [{}], gap: [{}]}}\n",
        list("km/h", 60),
        list("kN/mm", 40),
        list("mm", 1)
    );
    std::fs::write(d.join("big.yaml"), &big).unwrap();
    let t0 = Instant::now();
    let (code, out, err) = run_out(d, &["run", "big.yaml", "--out", "o"]);
    assert_eq!(code, Some(2), "{out}{err}");
    assert!(
        err.contains("big.yaml")
            && err.contains("54000 cases")
            && err.contains("limit of 5000")
            && err.contains("max_cases"),
        "{err}"
    );
    assert!(t0.elapsed() < Duration::from_secs(5) && !d.join("o").exists());
    let small = "study: small\ncase: {vehicle: class91}\nlayouts:\n  - {name: one, pattern: V}\n\
                 matrix:\n  - {speed: [100 km/h, 120 km/h, 140 km/h]}\n";
    for (limit, ok) in [(5, false), (6, true), (0, false)] {
        let text = format!("{small}max_cases: {limit}\n");
        let got = Study::parse(&text, "small.yaml", None);
        assert_eq!(got.is_ok(), ok, "{limit}: {:?}", got.err());
    }
}

/// Class 5: a contact parameter far out of range is quoted short (`1e300`,
/// not its 301 digits).
#[test]
fn a_huge_contact_parameter_is_quoted_short() {
    let dir = tempfile::tempdir().unwrap();
    let base = [
        "contact", "creep", "--a", "6mm", "--b", "4mm", "--load", "100kN", "--mu", "0.3",
    ];
    for (flag, value) in [
        ("--eta", "1e300"),
        ("--xi", "-1e300"),
        ("--poisson", "1e300"),
    ] {
        let args: Vec<&str> = base.iter().copied().chain([flag, value]).collect();
        let (code, out, err) = run_out(dir.path(), &args);
        assert_eq!(code, Some(2), "{flag}: {out}{err}");
        assert!(err.contains(value) && err.len() < 200, "{flag}: {err}");
    }
}
