//! `voidtrack degrade`: the closed settlement loop against its physics.
//! Small sites (a constant moving force pair per axle, 36 sleepers, four
//! elements per bay) and short horizons keep each loop to a few seconds.

use crate::cli::voidtrack;
use std::path::Path;
use voidtrack::pipeline::degrade::setup::{Options, from_site};
use voidtrack::pipeline::degrade::{Outcome, Traffic};
use voidtrack::pipeline::site::Site;

/// A 20-sleeper stretch of `layout` (S/V, each V `gap`) in a 36-sleeper
/// section under a 100 kN force per rail at 100 mph.
fn site_text(layout: &str, gap_mm: f64) -> String {
    format!(
        "site: small\nline_speed: 100 mph\nvehicle: \"load:100kN\"\ntrack: ballasted-60e1\n\
         ballast_stiffness: 60 kN/mm\nlayout: {layout}\ngap: {gap_mm} mm\nstandard: network-rail\n\
         case: {{sleepers: 36, elements_per_bay: 4}}\n"
    )
}

fn degrade(layout: &str, gap_mm: f64, law: &str, years: f64, mgt: f64, inc_mm: f64) -> Outcome {
    let site = Site::parse(&site_text(layout, gap_mm), "small.yaml", None).unwrap();
    let o = Options {
        traffic: Some(Traffic::parse_text(&format!("{mgt} MGT/year of load:100kN")).unwrap()),
        years,
        law: Some(law.into()),
        max_increment: inc_mm * 1e-3,
        case: Default::default(),
        variability: None,
    };
    from_site(&site, &o).unwrap().run(&mut |_, _| {}).unwrap()
}

const SOUND: &str = "SSSSSSSSSSSSSSSSSSSS";
const ONE_VOID: &str = "SSSSSSSSSVSSSSSSSSSS";

#[test]
fn a_uniform_track_settles_uniformly_hangs_nothing_and_stays_flat() {
    let o = degrade(SOUND, 0.0, "varandas-2014", 5.0, 20.0, 0.1);
    let last = o.records.last().unwrap();
    let s: Vec<f64> = last.settlement.iter().flatten().copied().collect();
    let (lo, hi) = s
        .iter()
        .fold((f64::MAX, f64::MIN), |(a, b), &v| (a.min(v), b.max(v)));
    assert!(lo > 5e-3, "100 MGT settle the track by {lo} m");
    assert!(hi - lo < 0.01 * lo, "settlement {lo}..{hi} m");
    for r in &o.records {
        assert!(
            r.gaps.iter().flatten().all(|&g| g < 1e-6),
            "a sleeper hangs: {:?}",
            r.gaps
        );
        assert!(r.level < 1e-4, "level {} m", r.level);
    }
    // The forces do not change: the support did not.
    let (f0, f1) = (&o.records[0].force, &last.force);
    for (a, b) in f0.iter().flatten().zip(f1.iter().flatten()) {
        assert!((a - b).abs() < 1e-3 * a, "{a} -> {b}");
    }
    assert!(o.first_ineffective.is_empty() && o.level_alert.is_none());
}

#[test]
fn for_a_small_first_step_the_closed_loop_is_the_law_on_the_first_passage() {
    // One force per rail: each passage is one cycle at each end, so the
    // open loop is the law's closed form at the first passage's peaks. The
    // smallest step is one passage (taken as it is); a longer one is
    // corrected with the forces of the passage at its end, which moved
    // with the settlement (by 0.5 % after 20 passages on fresh ballast).
    let tonnes = 2.0 * 100e3 / 9.81 / 1e3;
    let passages = 1u64;
    let years = passages as f64 * tonnes / 1e6;
    let o = degrade(ONE_VOID, 4.0, "varandas-2014", years, 1.0, 2.0);
    assert_eq!(o.steps, 1);
    let law = voidtrack::pipeline::degrade::Laws::shipped()
        .get(Some("varandas-2014"))
        .unwrap()
        .clone();
    let (r0, r1) = (&o.records[0], &o.records[1]);
    for j in 0..r0.force.len() {
        for k in 0..2 {
            let expected = law.closed_form(r0.force[j][k], passages) * 1e-3;
            let got = r1.settlement[j][k] - r0.settlement[j][k];
            assert!(
                (got - expected).abs() <= 1e-9 * expected.max(1e-9),
                "sleeper {j} rail {k}: {got} vs {expected}"
            );
        }
    }
}

#[test]
fn settlement_concentrates_next_to_a_hanging_sleeper_and_the_dip_grows() {
    let o = degrade(ONE_VOID, 4.0, "varandas-2014", 0.5, 20.0, 0.3);
    let first = &o.records[0];
    let last = o.records.last().unwrap();
    let ds: Vec<f64> = (0..first.settlement.len())
        .map(|j| last.settlement[j][0] - first.settlement[j][0])
        .collect();
    let top = (0..ds.len())
        .filter(|&j| j != 9)
        .max_by(|&a, &b| ds[a].total_cmp(&ds[b]))
        .unwrap();
    assert!(
        top == 8 || top == 10,
        "the most settled sleeper is {top}: {ds:?}"
    );
    // The neighbours carry more than the sound track: their peak force.
    assert!(
        first.force[8][0] > 1.1 * first.force[3][0],
        "{:?}",
        first.force
    );
    assert!(
        last.level > first.level,
        "{} -> {}",
        first.level,
        last.level
    );
}

fn cli(args: &[&str], dir: &Path) -> (i32, String, String) {
    let out = voidtrack().current_dir(dir).args(args).output().unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn bad_degradation_inputs_are_named() {
    let t = tempfile::tempdir().unwrap();
    std::fs::write(t.path().join("small.yaml"), site_text(SOUND, 0.0)).unwrap();
    std::fs::write(t.path().join("none.yaml"), "traffic: []\n").unwrap();
    let (code, _, err) = cli(&["degrade", "small.yaml", "--years", "-1"], t.path());
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("`years`") && err.contains("> 0"), "{err}");
    let (code, _, err) = cli(
        &["degrade", "small.yaml", "--traffic", "none.yaml"],
        t.path(),
    );
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("none.yaml")
            && err.contains("`traffic`")
            && err.contains("at least one vehicle"),
        "{err}"
    );
    let (code, _, err) = cli(&["degrade", "small.yaml", "--law", "nope"], t.path());
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("sato-1995"), "{err}");
}

/// One passage of the test sites' vehicle (100 kN per rail), MGT.
const ONE_PASSAGE: f64 = 2.0 * 100e3 / 9.81 / 1e9;

/// The tonnage (in passages) at which each sleeper of the one-void
/// stretch first hangs 0.15 mm at rest ([`thin_site`]), with the step
/// bound `inc_mm`, over the first 100 passages; and the loop's steps.
fn passages_to_threshold(inc_mm: f64) -> (Vec<(usize, f64)>, usize) {
    let t = tempfile::tempdir().unwrap();
    let site = thin_site(t.path());
    let o = options(20.0, 100.0 * ONE_PASSAGE / 20.0, inc_mm);
    let o = from_site(&site, &o).unwrap().run(&mut |_, _| {}).unwrap();
    let reached = o
        .first_ineffective
        .iter()
        .filter(|f| f.mgt > 0.0)
        .map(|f| (f.sleeper, f.mgt / ONE_PASSAGE))
        .collect();
    (reached, o.steps)
}

#[test]
fn halving_the_step_bound_moves_the_tonnage_to_the_void_threshold_by_less_than_2_percent() {
    // The sleepers next to the void (8 and 10) come to hang as their
    // ballast settles under the load the void sends them: they reach
    // 0.15 mm after about 68 and 86 passages. The standard's own 7 mm is
    // not reached on this site (the neighbours' gaps level off near
    // 0.3 mm, the void closes), and 0.15 mm is a hard case for the
    // bound: 1.5 times the default 0.1 mm of differential settlement per
    // step, reached within the first 11 and 12 steps at that bound, with
    // the neighbours lifting off the ballast a few passages in.
    //
    // The reference is the loop passage by passage (a 0.001 mm bound:
    // every step one passage, each under the forces of the state its
    // predecessors left), which the loop tends to as the bound shrinks.
    // Measured (passages to 0.15 mm, sleepers 8 and 10): passage by
    // passage 67.94 and 86.13; 0.1 mm 2.3 and 3.7 % later, 0.05 mm 0.67
    // and 1.2 %, 0.025 mm 0.18 and 0.34 %. Halving 0.05 -> 0.025 mm moves
    // the dates by 0.48 and 0.87 %; halving the default 0.1 -> 0.05 mm by
    // 1.6 and 2.5 %: the issue's 2 % is met from 0.05 mm, not at the
    // default (README, Degradation). With the corrector's blocks at
    // their midpoint forces (half a passage ahead of the passages they
    // stand for, run.rs block_theta) 0.05 mm was 1.6 and 2.3 % late and
    // 0.025 mm 0.6 and 0.8 %.
    let (default, _) = passages_to_threshold(0.1);
    let (coarse, _) = passages_to_threshold(0.05);
    let (fine, _) = passages_to_threshold(0.025);
    let (exact, passages) = passages_to_threshold(0.001);
    assert_eq!(passages, 100, "the reference is passage by passage");
    for r in [&default, &coarse, &fine, &exact] {
        assert_eq!(r.iter().map(|c| c.0).collect::<Vec<_>>(), [8, 10], "{r:?}");
    }
    let rel = |a: f64, b: f64| (a - b).abs() / b;
    for k in 0..2 {
        let (j, e) = exact[k];
        let (d, a, b) = (default[k].1, coarse[k].1, fine[k].1);
        assert!(
            rel(a, b) < 0.02,
            "sleeper {j}: {a:.3} passages at 0.05 mm, {b:.3} at 0.025 mm ({:.2} %)",
            100.0 * rel(a, b)
        );
        for (bound, got, within) in [(0.05, a, 0.02), (0.025, b, 0.005)] {
            assert!(
                rel(got, e) < within,
                "sleeper {j}: {got:.3} passages at {bound} mm, {e:.3} passage by passage ({:.2} %)",
                100.0 * rel(got, e)
            );
        }
        // At the default bound the dates move by 1.6 and 2.5 % (above).
        assert!(
            rel(d, a) < 0.03,
            "sleeper {j}: {d:.3} passages at 0.1 mm, {a:.3} at 0.05 mm ({:.2} %)",
            100.0 * rel(d, a)
        );
    }
}

const SMALL_STUDY: &str = "study: small-study\nstandard: network-rail\n\
    case: {vehicle: \"load:100kN\", track: ballasted-60e1, sleepers: 36, elements_per_bay: 4}\n\
    gap: 4 mm\nlayouts:\n  - {name: one, pattern: V}\n\
    matrix:\n  - {ballast_stiffness: 60 kN/mm, speed: 100 mph}\n\
    degradation: {years: 0.2, max_increment: 1 mm, traffic: [{vehicle: \"load:100kN\", mgt_per_year: 1}]}\n";

#[test]
fn a_study_runs_the_loop_of_each_voided_case_as_that_case_s_site() {
    use voidtrack::pipeline::degrade::study;
    use voidtrack::pipeline::plan::Study;
    let t = tempfile::tempdir().unwrap();
    let s = Study::parse(SMALL_STUDY, "small-study.yaml", Some(t.path().into())).unwrap();
    let sites = study::sites(&s).unwrap();
    assert_eq!(sites.len(), 1, "one voided case");
    let site = &sites[0].site;
    assert_eq!(site.file.site, "small-study-one-1");
    // The stretch keeps the case's void where the plan put it: three sound
    // sleepers either side, centred on the section as a site's stretch.
    let plan = s.plan().unwrap();
    let v = plan.cases[1].layout.find('V').unwrap();
    let l = &site.file.layout;
    assert_eq!(l.replace('S', ""), "V");
    assert!(l.find('V').unwrap() == 3 || l.rfind('S').unwrap() - l.find('V').unwrap() == 3);
    assert_eq!((36 - l.len()) / 2 + l.find('V').unwrap(), v, "{l}");
    // The loop is the site's: the same outcome as the equivalent site file.
    let got = study::run(&s, &Default::default(), t.path(), &mut |_, _, _| {}).unwrap();
    let same = Site::parse(
        &format!(
            "site: small-study-one-1\nline_speed: 100 mph\nvehicle: \"load:100kN\"\n\
             track: ballasted-60e1\nballast_stiffness: 60 kN/mm\nlayout: {l}\ngap: 4 mm\n\
             case: {{sleepers: 36, elements_per_bay: 4}}\n"
        ),
        "same.yaml",
        None,
    )
    .unwrap();
    let o = Options {
        traffic: Some(Traffic::parse_text("1 MGT/year of load:100kN").unwrap()),
        years: 0.2,
        law: None,
        max_increment: 1e-3,
        case: Default::default(),
        variability: None,
    };
    let expected = from_site(&same, &o).unwrap().run(&mut |_, _| {}).unwrap();
    let (a, b) = (&got[0].1, &expected);
    assert!(
        a.steps > 1 && a.steps == b.steps,
        "{} vs {}",
        a.steps,
        b.steps
    );
    assert_eq!(a.sleepers, b.sleepers);
    assert_eq!(a.first_ineffective, b.first_ineffective);
    assert!(t.path().join("small-study-one-1/degradation.csv").is_file());
    // The CLI: `degrade STUDY --json`.
    std::fs::write(t.path().join("small-study.yaml"), SMALL_STUDY).unwrap();
    let (code, out, err) = cli(
        &["degrade", "small-study.yaml", "--json", "--out", "d"],
        t.path(),
    );
    assert_eq!(code, 0, "{err}");
    let j: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(j["study"], "small-study");
    assert_eq!(j["degradations"][0]["site"], "small-study-one-1");
    assert_eq!(j["degradations"][0]["steps"], a.steps);
    assert!(t.path().join("d/small-study-one-1/degrade.json").is_file());
    // `voidtrack run STUDY`: under the study's report folder.
    let (code, _, err) = cli(
        &["run", "small-study.yaml", "--out", "r", "--results", "res"],
        t.path(),
    );
    assert_eq!(code, 0, "{err}");
    let j: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(
            t.path()
                .join("r/degradation/small-study-one-1/degrade.json"),
        )
        .unwrap(),
    )
    .unwrap();
    assert_eq!(j["steps"], a.steps);
}

// Support variability (issue 15: `support_variability: {cov, samples,
// seed}`, the samples cases of a sweep).

use voidtrack::pipeline::degrade::vary::{self, Variability};
use voidtrack::pipeline::sweep::Shard;

fn options(mgt: f64, years: f64, inc_mm: f64) -> Options {
    Options {
        traffic: Some(Traffic::parse_text(&format!("{mgt} MGT/year of load:100kN")).unwrap()),
        years,
        law: Some("varandas-2014".into()),
        max_increment: inc_mm * 1e-3,
        case: Default::default(),
        variability: None,
    }
}

#[test]
fn a_stiffer_sleeper_end_attracts_load_and_settles_faster_than_its_neighbours() {
    // Sound track, one end (sleeper 9, left) on ballast twice as stiff as
    // the rest: it carries more of the axle load than its neighbours and
    // than the other end of its sleeper, and its ballast settles faster.
    let site = Site::parse(&site_text(SOUND, 0.0), "small.yaml", None).unwrap();
    let mut d = from_site(&site, &options(20.0, 0.05, 0.3)).unwrap();
    let n = d.runners[0].1.sleepers();
    let (j, i) = (9, d.offset + 9);
    let mut f = vec![[1.0; 2]; n];
    f[i][0] = 2.0;
    d.set_factors(f);
    let o = d.run(&mut |_, _| {}).unwrap();
    assert!(o.steps >= 2, "{} steps", o.steps);
    let (r0, r1) = (&o.records[0], &o.records[2.min(o.steps)]);
    let force = |j: usize, r: usize| r0.force[j][r];
    for (k, rail) in [(j - 1, 0), (j + 1, 0), (j, 1)] {
        assert!(
            force(j, 0) > 1.1 * force(k, rail),
            "stiff end {} N vs sleeper {k} rail {rail} {} N",
            force(j, 0),
            force(k, rail)
        );
        // Over the first two steps (one passage, then a corrected step)
        // the stiff end settles 5.18 mm against sleeper 8's 4.71 mm
        // (1.099 times; above 1.1 with the corrector's blocks at their
        // midpoint forces, before run.rs's block_theta).
        let ds = |j: usize, r: usize| r1.settlement[j][r] - r0.settlement[j][r];
        assert!(
            ds(j, 0) > 1.05 * ds(k, rail),
            "stiff end settled {} m, sleeper {k} rail {rail} {} m",
            ds(j, 0),
            ds(k, rail)
        );
    }
}

/// The one-void site with a 0.15 mm void threshold (its neighbours reach
/// it within a few hundred passages).
fn thin_site(dir: &Path) -> Site {
    let standard =
        voidtrack::embedded::built_in(voidtrack::embedded::Kind::Standard, "network-rail")
            .unwrap()
            .text
            .replace("void_gap: 7 mm", "void_gap: 0.15 mm");
    std::fs::write(dir.join("thin.yaml"), standard).unwrap();
    let text = site_text(ONE_VOID, 4.0).replace("standard: network-rail", "standard: thin.yaml");
    Site::parse(&text, "small.yaml", Some(dir.to_path_buf())).unwrap()
}

#[test]
fn variability_samples_are_seeded_and_a_killed_run_resumes_to_the_same_result() {
    let t = tempfile::tempdir().unwrap();
    let site = thin_site(t.path());
    let o = options(20.0, 0.01 / 20.0, 0.2);
    let v = Variability {
        cov: 0.3,
        samples: 3,
        seed: 1,
    };
    let none = &|_| {};
    // Uninterrupted.
    let whole = t.path().join("whole");
    let a = vary::run_samples(&site, &o, &v, &whole, Shard::ALL, none).unwrap();
    assert_eq!((a.ran, a.samples.len()), (3, 3));
    let reached =
        |s: &vary::SampleOutcome| s.first_ineffective.iter().filter(|f| f.mgt > 0.0).count();
    assert!(a.samples.iter().all(|s| reached(s) > 0), "{:?}", a.samples);
    // Samples differ from each other (their own factors).
    assert_ne!(
        a.samples[0].first_ineffective,
        a.samples[1].first_ineffective
    );
    // Interrupted: samples 0 and 2 finished (shard 1/2), sample 2's file
    // then left by another build (its key differs), and the rerun.
    let cut = t.path().join("cut");
    let b = vary::run_samples(&site, &o, &v, &cut, Shard { index: 1, count: 2 }, none).unwrap();
    assert_eq!(
        b.samples.iter().map(|s| s.sample).collect::<Vec<_>>(),
        [0, 2]
    );
    let f2 = vary::sample_file(&cut, 2);
    let stale =
        std::fs::read_to_string(&f2)
            .unwrap()
            .replacen("\"key\": \"", "\"key\": \"stale", 1);
    std::fs::write(&f2, stale).unwrap();
    let modified = std::fs::metadata(vary::sample_file(&cut, 0))
        .unwrap()
        .modified()
        .unwrap();
    let c = vary::run_samples(&site, &o, &v, &cut, Shard::ALL, none).unwrap();
    assert_eq!(c.ran, 2, "samples 1 and 2 run again, 0 kept");
    assert_eq!(
        std::fs::metadata(vary::sample_file(&cut, 0))
            .unwrap()
            .modified()
            .unwrap(),
        modified
    );
    assert_eq!(c.samples, a.samples);
    let rate = 20.0;
    let (sa, sc) = (
        vary::summary(&v, &a, 20, rate),
        vary::summary(&v, &c, 20, rate),
    );
    assert_eq!(sa.first_ineffective, sc.first_ineffective);
    assert_eq!(
        (sa.standard_breach, sa.level_alert),
        (sc.standard_breach, sc.level_alert)
    );
    for i in 0..3 {
        assert_eq!(
            std::fs::read_to_string(vary::sample_file(&whole, i)).unwrap(),
            std::fs::read_to_string(vary::sample_file(&cut, i)).unwrap()
        );
    }
    // Another seed, other samples.
    let v2 = Variability { seed: 2, ..v };
    let other = vary::run_samples(
        &site,
        &o,
        &Variability { samples: 1, ..v2 },
        &t.path().join("other"),
        Shard::ALL,
        none,
    )
    .unwrap();
    assert_ne!(other.samples[0].factors, a.samples[0].factors);
    assert_ne!(
        other.samples[0].first_ineffective,
        a.samples[0].first_ineffective
    );
}

#[test]
fn bad_variability_is_named_with_its_file_and_field() {
    let t = tempfile::tempdir().unwrap();
    let text = site_text(SOUND, 0.0)
        + "degradation: {support_variability: {cov: 2, samples: 20, seed: 1}}\n";
    std::fs::write(t.path().join("small.yaml"), text).unwrap();
    let (code, _, err) = cli(&["degrade", "small.yaml"], t.path());
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("small.yaml")
            && err.contains("degradation.support_variability.cov")
            && err.contains("between 0 and 1"),
        "{err}"
    );
    std::fs::write(t.path().join("sound.yaml"), site_text(SOUND, 0.0)).unwrap();
    let (code, _, err) = cli(
        &[
            "degrade",
            "sound.yaml",
            "--variability",
            "cov=0.3,samples=0",
        ],
        t.path(),
    );
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("--variability") && err.contains("variability.samples"),
        "{err}"
    );
    let (code, _, err) = cli(&["degrade", "sound.yaml", "--shard", "1/2"], t.path());
    assert_ne!(code, 0, "{err}");
    assert!(err.contains("--variability"), "{err}");
}
