//! `voidtrack check` and `voidtrack layouts`: glue over
//! [`voidtrack::standards`] (parse, call the library, print).

use super::Verdict;
use anyhow::{Context as _, bail};
use std::path::{Path, PathBuf};
use voidtrack::fsio;
use voidtrack::standards::layout::is_pattern;
use voidtrack::standards::{
    Context, GenerateRequest, Layout, LayoutFile, Radius, RuleKind, Selector, Site, Standard,
    check, generate,
};
use voidtrack::units::{Length, Speed};

/// Where and how fast: the flags that choose the rule set.
#[derive(clap::Args)]
pub struct ContextArgs {
    /// Permissible line speed, e.g. `90 mph`, `145 km/h`
    #[arg(
        long,
        required_unless_present = "track_class",
        conflicts_with = "track_class"
    )]
    pub line_speed: Option<Speed>,
    /// Track class instead of a line speed (FRA: 1-5)
    #[arg(long)]
    pub track_class: Option<u32>,
    /// Track radius, e.g. `800 m`, or `tangent`
    #[arg(long)]
    pub radius: Radius,
    /// The layout lies in a turnout (standards with a turnout band: FRA)
    #[arg(long)]
    pub turnout: bool,
}

impl ContextArgs {
    fn context(&self) -> Context {
        Context {
            selector: match (self.line_speed, self.track_class) {
                (Some(v), _) => Selector::LineSpeed(v),
                (None, Some(c)) => Selector::TrackClass(c),
                // clap requires one of the two.
                (None, None) => Selector::LineSpeed(Speed(0.0)),
            },
            site: Site {
                radius: self.radius,
                turnout: self.turnout,
            },
        }
    }
}

/// Arguments of `voidtrack check`.
#[derive(clap::Args)]
pub struct CheckArgs {
    /// Standard: a built-in name (`network-rail`, `fra-213-109`) or a YAML file
    #[arg(long)]
    pub standard: String,
    /// Layout: a string of S (sound) and V (ineffective) sleepers, or a CSV file
    /// with columns sleeper,position_m,gap_mm[,status]
    #[arg(long)]
    pub layout: String,
    #[command(flatten)]
    pub context: ContextArgs,
    /// Sleeper spacing of an S/V layout [default: 0.65 m]
    #[arg(long)]
    pub spacing: Option<Length>,
    /// Void gap of each V of an S/V layout [default: the standard's threshold]
    #[arg(long)]
    pub void_gap: Option<Length>,
    /// Print one JSON object instead of the readable verdict
    #[arg(long)]
    pub json: bool,
}

/// Arguments of `voidtrack layouts`.
#[derive(clap::Args)]
pub struct LayoutsArgs {
    /// Standard: a built-in name (`network-rail`, `fra-213-109`) or a YAML file
    #[arg(long)]
    pub standard: String,
    #[command(flatten)]
    pub context: ContextArgs,
    /// Sleepers per layout
    #[arg(long)]
    pub sleepers: usize,
    /// Break exactly this rule by the smallest margin: in_length, consecutive,
    /// separation, min_effective (default: layouts that comply)
    #[arg(long)]
    pub violate: Option<RuleKind>,
    /// Most layouts to write (the named ones first, then random ones)
    #[arg(long, default_value_t = 6)]
    pub count: usize,
    /// Seed of the random layouts (same seed, same file)
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Sleeper spacing
    #[arg(long, default_value = "0.65 m")]
    pub spacing: Length,
    /// Void gap of each V [default: the standard's threshold]
    #[arg(long)]
    pub void_gap: Option<Length>,
    /// The YAML file to write
    #[arg(long)]
    pub out: PathBuf,
}

/// `--spacing` within the range of a track file's sleeper spacing.
fn check_spacing(spacing: Option<Length>) -> anyhow::Result<()> {
    let r = &voidtrack::ranges::track::SLEEPER_SPACING;
    match spacing {
        Some(s) if !r.contains(s.0) => {
            bail!(
                "--spacing {}",
                r.message(&voidtrack::ranges::shown(s.0, "m"))
            )
        }
        _ => Ok(()),
    }
}

/// An S/V string, or a CSV file.
fn read_layout(
    standard: &Standard,
    arg: &str,
    spacing: Option<Length>,
    void_gap: Option<Length>,
) -> anyhow::Result<Layout> {
    let path = Path::new(arg);
    if path.is_file() {
        if spacing.is_some() || void_gap.is_some() {
            bail!(
                "--spacing and --void-gap apply to S/V layout strings; the CSV layout {arg} gives measured positions and gaps"
            );
        }
        return Ok(Layout::load_csv(path)?);
    }
    if arg.trim().is_empty() || is_pattern(arg) {
        check_spacing(spacing)?;
        return Ok(standard.layout_from_pattern(arg, spacing.unwrap_or(Length(0.65)), void_gap)?);
    }
    bail!(
        "--layout `{arg}`: no such file, and not a layout string (a layout string holds only S for sound and V for ineffective sleepers, e.g. SSVSS)"
    )
}

fn mph(v: Speed) -> serde_json::Value {
    let m = (v.mph() * 1e6).round() / 1e6;
    if m.fract() == 0.0 && m.abs() < 1e15 {
        serde_json::json!(m as i64)
    } else {
        serde_json::json!(m)
    }
}

/// The `--json` object, fields in the documented order.
#[derive(serde::Serialize)]
struct JsonVerdict<'a> {
    standard: &'a str,
    compliant: bool,
    violations: Vec<JsonViolation<'a>>,
    max_compliant_speed_mph: Option<serde_json::Value>,
}

#[derive(serde::Serialize)]
struct JsonViolation<'a> {
    rule: &'static str,
    sleepers: &'a [usize],
    message: &'a str,
}

/// Runs `voidtrack check`.
pub fn check(a: CheckArgs) -> anyhow::Result<Verdict> {
    let standard = Standard::resolve(&a.standard)?;
    let context = a.context.context();
    let layout = read_layout(&standard, &a.layout, a.spacing, a.void_gap)?;
    let verdict = standard.check(&layout, &context)?;
    let fastest = standard.fastest_compliant_band(&layout, context.site)?;
    let max_speed = fastest.map(|s| standard.speed_bands[s].up_to);
    if a.json {
        let out = JsonVerdict {
            standard: &standard.name,
            compliant: verdict.compliant,
            violations: verdict
                .violations
                .iter()
                .map(|v| JsonViolation {
                    rule: v.rule.name(),
                    sleepers: &v.sleepers,
                    message: &v.message,
                })
                .collect(),
            max_compliant_speed_mph: max_speed.map(mph),
        };
        println!("{}", serde_json::to_string_pretty(&out)?);
    } else {
        print_verdict(&standard, &layout, &context, &verdict, fastest);
    }
    Ok(Verdict::from_ok(verdict.compliant))
}

fn print_verdict(
    standard: &Standard,
    layout: &Layout,
    context: &Context,
    verdict: &check::Verdict,
    fastest: Option<usize>,
) {
    let threshold = standard.ineffective.void_gap;
    let flags = layout.ineffective(threshold);
    let ineffective: Vec<usize> = (0..flags.len()).filter(|&i| flags[i]).collect();
    let selector = match context.selector {
        Selector::LineSpeed(v) => format!("line speed {} mph", mph(v)),
        Selector::TrackClass(c) => format!("track class {c}"),
    };
    let site = match (context.site.turnout, context.site.radius) {
        (true, r) => format!("turnout, radius {r}"),
        (false, Radius::Tangent) => "tangent track".to_string(),
        (false, r) => format!("radius {r}"),
    };
    println!("standard:  {} ({})", standard.name, standard.title);
    println!(
        "rules:     {selector} -> {}; {site} -> {}",
        verdict.speed_band, verdict.curvature_band
    );
    println!(
        "layout:    {} sleepers, {} ineffective{} (void threshold {} mm)",
        layout.len(),
        ineffective.len(),
        if ineffective.is_empty() {
            String::new()
        } else {
            format!(": {}", check::ranges(&ineffective))
        },
        threshold.mm()
    );
    println!("           {}", layout.pattern(threshold));
    if verdict.compliant {
        println!("verdict:   COMPLIANT");
    } else {
        println!(
            "verdict:   NOT COMPLIANT, {} violation{}",
            verdict.violations.len(),
            if verdict.violations.len() == 1 {
                ""
            } else {
                "s"
            }
        );
        for v in &verdict.violations {
            println!("  {}: {}", v.rule, v.message);
        }
    }
    match fastest {
        Some(s) => {
            let b = &standard.speed_bands[s];
            println!(
                "max compliant line speed here: {} mph (band {})",
                mph(b.up_to),
                b.label()
            );
        }
        None => println!("max compliant line speed here: none (no speed band's rules are met)"),
    }
}

/// Runs `voidtrack layouts`.
pub fn layouts(a: LayoutsArgs) -> anyhow::Result<Verdict> {
    let standard = Standard::resolve(&a.standard)?;
    check_spacing(Some(a.spacing))?;
    let request = GenerateRequest {
        context: a.context.context(),
        sleepers: a.sleepers,
        spacing: a.spacing,
        void_gap: a.void_gap,
        violate: a.violate,
        count: a.count,
        seed: a.seed,
    };
    let layouts = generate(&standard, &request)?;
    let file = LayoutFile::new(&standard, &request, &layouts)?;
    let text = format!(
        "# Void layouts written by `voidtrack layouts`; every layout was verified by the checker.\n{}",
        file.to_yaml()
    );
    fsio::write_bytes_atomic(&a.out, text.as_bytes())
        .with_context(|| format!("writing {}", a.out.display()))?;
    println!(
        "{} layout{} for {} ({} x {}) written to {}",
        layouts.len(),
        if layouts.len() == 1 { "" } else { "s" },
        standard.name,
        file.context.speed_band,
        file.context.curvature_band,
        a.out.display()
    );
    if layouts.len() < a.count {
        println!(
            "(asked for {}; only {} distinct layouts were found)",
            a.count,
            layouts.len()
        );
    }
    let width = file.layouts.iter().map(|l| l.name.len()).max().unwrap_or(0);
    for l in &file.layouts {
        println!(
            "  {:<width$}  {:<13}  {}",
            l.name,
            l.violates.map_or("complies", |k| k.name()),
            l.layout
        );
    }
    Ok(Verdict::Pass)
}
