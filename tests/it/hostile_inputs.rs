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
