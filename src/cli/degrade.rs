//! `voidtrack degrade`: the closed settlement loop of an inspected site.

use super::Verdict;
use std::path::{Path, PathBuf};
use voidtrack::pipeline::degrade::setup::{Options, from_site};
use voidtrack::pipeline::degrade::study::{self, Flags};
use voidtrack::pipeline::degrade::vary::{self, Variability};
use voidtrack::pipeline::degrade::{NextRestriction, Outcome, Traffic, output};
use voidtrack::pipeline::plan::Study;
use voidtrack::pipeline::site::Site;
use voidtrack::pipeline::sweep::Shard;
use voidtrack::units::Length;

/// Arguments of `voidtrack degrade`.
#[derive(clap::Args)]
pub struct DegradeArgs {
    /// An inspected site (YAML) or a built-in site name, or a study with a `degradation:` section
    /// (the loop of each voided case, each in `OUT/<site>`)
    pub site: String,
    /// The traffic: a YAML file (`traffic: [{vehicle, mgt_per_year | passages_per_day}]`) or
    /// text such as "25 MGT/year of class91" (default: the site's vehicle at 20 MGT/year)
    #[arg(long)]
    pub traffic: Option<String>,
    /// Horizon in years
    #[arg(long, allow_negative_numbers = true)]
    pub years: Option<f64>,
    /// Settlement law (standards/settlement-laws.yaml): varandas-2014, sato-1995, shenton-1985
    #[arg(long)]
    pub law: Option<String>,
    /// Bound on a step's differential settlement increment (default 0.1mm)
    #[arg(long)]
    pub max_increment: Option<String>,
    /// Output folder (default: degrade-SITE)
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Random ballast stiffness per sleeper end, e.g. cov=0.3,samples=20,seed=1 (over the
    /// section's `support_variability`): the times to intervention as P10/P50/P90
    #[arg(long)]
    pub variability: Option<String>,
    /// Run only the variability samples of shard K/N (i mod N = K-1) into OUT/samples; a rerun
    /// without --shard runs what is left and reports
    #[arg(long)]
    pub shard: Option<String>,
    /// Print one JSON object instead of the readable summary
    #[arg(long)]
    pub json: bool,
}

/// A `--traffic`: a YAML file or a text.
fn traffic(t: &str) -> anyhow::Result<Traffic> {
    let p = std::path::Path::new(t);
    Ok(if p.is_file() {
        let text = std::fs::read_to_string(p)?;
        Traffic::parse_file(&text, &p.display().to_string())?
    } else {
        Traffic::parse_text(t)?
    })
}

/// `assess --traffic`: the degradation loop of `site` under `t` (its
/// `degradation:` settings otherwise), the first restriction at line speed.
pub fn next_restriction(site: &Site, t: &str) -> anyhow::Result<NextRestriction> {
    let options = Options::merge(
        site.file.degradation.as_ref(),
        &site.origin,
        site.base_dir.as_deref(),
        Some(traffic(t)?),
        None,
        None,
        None,
        None,
    )?;
    let mut d = from_site(site, &options)?;
    let o = d.run(&mut |step, mgt| {
        eprintln!(
            "assess {}: degradation step {step} at {mgt:.2} MGT",
            site.file.site
        );
    })?;
    Ok(NextRestriction::of(&o))
}

/// `--max-increment` in metres.
fn max_increment(a: &DegradeArgs) -> anyhow::Result<Option<f64>> {
    Ok(match &a.max_increment {
        Some(text) => {
            let l: Length = text
                .replace("mm", " mm")
                .replace("  ", " ")
                .parse()
                .map_err(|e| anyhow::anyhow!("--max-increment `{text}`: {e}"))?;
            Some(l.0)
        }
        None => None,
    })
}

/// The degradation loops of a study's voided cases (its `degradation:`
/// section), written into `out/<site>`; one line per loop when `print`.
pub fn run_study(
    study: &Study,
    flags: &Flags,
    out: &Path,
    print: bool,
) -> anyhow::Result<Vec<Outcome>> {
    if study.file.degradation.is_none() {
        anyhow::bail!(
            "{}: the study has no `degradation:` section (e.g. `degradation: {{years: 10}}`)",
            study.origin
        );
    }
    let started = std::time::Instant::now();
    let done = study::run(study, flags, out, &mut |site, step, mgt| {
        eprintln!(
            "degrade {site}: step {step} at {mgt:.2} MGT ({:.1} s)",
            started.elapsed().as_secs_f64()
        );
    })?;
    for (s, o) in done.iter().filter(|_| print) {
        say!(
            "degradation of {} ({}): {} steps; tables and plot in {}",
            s.case_name,
            o.site,
            o.steps,
            out.join(&o.site).display()
        );
    }
    Ok(done.into_iter().map(|(_, o)| o).collect())
}

/// Runs `voidtrack degrade`.
pub fn run(a: DegradeArgs) -> anyhow::Result<Verdict> {
    let traffic = a.traffic.as_deref().map(traffic).transpose()?;
    let inc = max_increment(&a)?;
    let variability = a
        .variability
        .as_deref()
        .map(Variability::parse_flag)
        .transpose()?;
    let shard: Option<Shard> = a
        .shard
        .as_deref()
        .map(|s| {
            s.parse()
                .map_err(|e: String| anyhow::anyhow!("--shard: {e}"))
        })
        .transpose()?;
    if let Some(study) = Study::from_argument(Path::new(&a.site))? {
        let out = a
            .out
            .clone()
            .unwrap_or_else(|| PathBuf::from(format!("degrade-{}", study.file.study)));
        let flags = Flags {
            traffic,
            years: a.years,
            law: a.law.clone(),
            max_increment: inc,
            variability,
        };
        if shard.is_some() {
            anyhow::bail!("--shard applies to a site's variability samples, not to a study");
        }
        voidtrack::pipeline::stages::check_study_names(&study)?;
        let outcomes = run_study(&study, &flags, &out, !a.json)?;
        if a.json {
            let v = serde_json::json!({"study": study.file.study, "degradations": outcomes});
            say!("{}", serde_json::to_string_pretty(&v)?);
        }
        return Ok(Verdict::Pass);
    }
    let site = Site::resolve(&a.site)?;
    // The name fields of its `case:` as written (a degradation site may be
    // sound: its gap is not an assessment's).
    voidtrack::config::check_names_as_written(
        &site.file.case,
        &voidtrack::config::CASE_NAME_FIELDS,
        &site.origin,
        "case",
    )?;
    let options = Options::merge(
        site.file.degradation.as_ref(),
        &site.origin,
        site.base_dir.as_deref(),
        traffic,
        a.years,
        a.law.clone(),
        inc,
        variability,
    )?;
    let out = a
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from(format!("degrade-{}", site.file.site)));
    if let Some(shard) = shard {
        return run_shard(&site, &options, &out, shard, a.json);
    }
    let mut d = from_site(&site, &options)?;
    let started = std::time::Instant::now();
    let mut o = d.run(&mut |step, mgt| {
        eprintln!(
            "degrade {}: step {step} at {mgt:.2} MGT ({:.1} s)",
            site.file.site,
            started.elapsed().as_secs_f64()
        );
    })?;
    vary::attach(&site, &options, &d, &mut o, &out, &|i| {
        eprintln!(
            "degrade {}: variability sample {i} done ({:.1} s)",
            site.file.site,
            started.elapsed().as_secs_f64()
        );
    })?;
    let positions: Vec<f64> = d.stretch.positions();
    output::write(&out, &o, &positions)?;
    if a.json {
        say!("{}", serde_json::to_string_pretty(&o)?);
    } else {
        print(&o, &out);
    }
    Ok(Verdict::Pass)
}

/// `degrade --shard K/N`: the shard's variability samples only.
fn run_shard(
    site: &Site,
    options: &Options,
    out: &Path,
    shard: Shard,
    json: bool,
) -> anyhow::Result<Verdict> {
    let Some(v) = &options.variability else {
        anyhow::bail!(
            "--shard runs the support variability samples: give --variability (e.g. cov=0.3,samples=20,seed=1) or `support_variability:` in the site's `degradation:` section"
        );
    };
    let started = std::time::Instant::now();
    let r = vary::run_samples(site, options, v, out, shard, &|i| {
        eprintln!(
            "degrade {}: variability sample {i} done ({:.1} s)",
            site.file.site,
            started.elapsed().as_secs_f64()
        );
    })?;
    let finished: Vec<usize> = r.samples.iter().map(|s| s.sample).collect();
    if json {
        let v = serde_json::json!({"site": site.file.site, "shard": shard.to_string(),
            "samples": v.samples, "ran": r.ran, "finished": finished});
        say!("{}", serde_json::to_string_pretty(&v)?);
    } else {
        say!(
            "site {}: shard {shard} of the {} variability samples: {} finished ({} run now) in {}; rerun without --shard to collect them",
            site.file.site,
            v.samples,
            finished.len(),
            r.ran,
            out.join(vary::SAMPLES_DIR).display()
        );
    }
    Ok(Verdict::Pass)
}

fn when(p: &Option<vary::When>) -> String {
    p.map_or_else(
        || "beyond the horizon".into(),
        |w| format!("{:.2} y ({:.1} MGT)", w.years, w.mgt),
    )
}

fn print_variability(v: &vary::VariabilitySummary) {
    say!(
        "support variability: ballast stiffness cov {} per sleeper end, {} samples (seed {}; {} run now); P10 / P50 / P90:",
        v.cov,
        v.samples,
        v.seed,
        v.ran
    );
    let line = |what: &str, p: &vary::Percentiles| {
        say!(
            "  {what}: {} / {} / {} ({} of {} samples within the horizon)",
            when(&p.p10),
            when(&p.p50),
            when(&p.p90),
            p.reached,
            v.samples
        );
    };
    for s in &v.first_ineffective {
        line(
            &format!("sleeper {} at the void threshold", s.sleeper),
            &s.percentiles,
        );
    }
    line("standard breached at line speed", &v.standard_breach);
    line("engineering limit exceeded", &v.limit_exceeded);
    line("longitudinal level alert", &v.level_alert);
}

fn date(e: &Option<voidtrack::pipeline::degrade::Event>) -> String {
    match e {
        Some(e) => format!(
            "after {:.2} years ({:.1} MGT): {}",
            e.years, e.mgt, e.reason
        ),
        None => "not within the horizon".into(),
    }
}

fn print(o: &Outcome, out: &std::path::Path) {
    say!(
        "site {}: {} over {} years, law {}",
        o.site,
        o.traffic,
        o.horizon_years,
        o.law
    );
    say!(
        "{} loop steps (differential increment <= {} mm per step)",
        o.steps,
        o.max_increment_mm
    );
    for f in &o.first_ineffective {
        say!(
            "sleeper {} at the {} mm void threshold after {:.2} years ({:.1} MGT)",
            f.sleeper,
            o.void_threshold_mm,
            f.years,
            f.mgt
        );
    }
    say!(
        "standard breached at line speed: {}",
        date(&o.standard_breach)
    );
    say!("engineering limit exceeded: {}", date(&o.limit_exceeded));
    say!(
        "longitudinal level {:.2} -> {:.2} mm; alert limit {} mm: {}",
        o.level_mm[0],
        o.level_mm[1],
        o.level_alert_limit_mm,
        date(&o.level_alert)
    );
    if let Some(v) = &o.variability {
        print_variability(v);
    }
    say!("tables and plot in {}", out.display());
}
