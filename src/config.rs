//! YAML input files → validated model types.
//!
//! Every input file (standards, tracks, vehicles, cases, studies, sites) is
//! read through [`load_yaml`] or [`parse_yaml`]: unknown fields are refused
//! (each type is `#[serde(deny_unknown_fields)]`), and every error names the
//! file, the YAML path of the offending field (`track.ballast.stiffness`) and
//! what is allowed. Ranges are checked after parsing with a [`Checker`], whose
//! messages have the same shape, so a user sees one kind of error.
//!
//! Files can be given as a path or as the name of a built-in file shipped in
//! the binary (see [`crate::embedded`]).

use serde::de::DeserializeOwned;
use std::fmt;
use std::path::Path;

/// A bad input file: which file, which field, what is wrong and what is allowed.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub struct ConfigError {
    /// The file (path or built-in name).
    pub file: String,
    /// The YAML path of the field (`.` for the whole document).
    pub path: String,
    /// What is wrong, and what is allowed.
    pub message: String,
}

impl fmt::Display for ConfigError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let (file, message) = (excerpt(&self.file), excerpt(&self.message));
        if self.path.is_empty() || self.path == "." {
            write!(f, "{file}: {message}")
        } else {
            write!(f, "{file}: field `{}`: {message}", excerpt(&self.path))
        }
    }
}

/// The most characters of one part of an error message that are shown.
pub const MAX_EXCERPT: usize = 400;

/// `s`, or when it is longer than [`MAX_EXCERPT`] characters its start
/// and how long it is: a message quotes a short excerpt of what it is
/// about, never a whole 100 kB value.
pub fn excerpt(s: &str) -> String {
    let n = s.chars().count();
    if n <= MAX_EXCERPT {
        s.to_string()
    } else {
        let head: String = s.chars().take(MAX_EXCERPT / 2).collect();
        format!("{head}… ({n} characters in all)")
    }
}

/// The longest one-line title of a study or site, characters.
pub const MAX_TITLE_LEN: usize = 200;

/// Checks a one-line `title`: at most [`MAX_TITLE_LEN`] characters, no
/// line break (it is copied into every report heading).
pub fn check_title(title: &str) -> Result<(), String> {
    let n = title.chars().count();
    if n > MAX_TITLE_LEN {
        Err(format!(
            "{n} characters; a title is one line of at most {MAX_TITLE_LEN} characters"
        ))
    } else if title.contains('\n') || title.contains('\r') {
        Err("a title is one line (no line break)".to_string())
    } else {
        Ok(())
    }
}

/// The longest free-text description of a study, characters (it is
/// copied into the report and `study.json`).
pub const MAX_DESCRIPTION_LEN: usize = 4000;

/// Checks a free-text `description`: at most [`MAX_DESCRIPTION_LEN`]
/// characters.
pub fn check_description(text: &str) -> Result<(), String> {
    let n = text.chars().count();
    if n > MAX_DESCRIPTION_LEN {
        Err(format!(
            "{n} characters; a description is at most {MAX_DESCRIPTION_LEN} characters"
        ))
    } else {
        Ok(())
    }
}

impl ConfigError {
    /// An error about field `path` of `file`.
    pub fn new(
        file: impl Into<String>,
        path: impl Into<String>,
        message: impl Into<String>,
    ) -> Self {
        ConfigError {
            file: file.into(),
            path: path.into(),
            message: message.into(),
        }
    }
}

/// The case fields that hold a name (a built-in name or a file), as a
/// study's `case:` and `matrix:`, a site's `case:` and a route's `defaults`
/// hold them: see [`check_names_as_written`].
pub const CASE_NAME_FIELDS: [&str; 8] = [
    "name",
    "vehicle",
    "track",
    "layout",
    "irregularity",
    "lateral_irregularity",
    "wheel_profile",
    "rail_profile",
];

/// Checks that the name fields `keys` of a YAML mapping read from `origin`
/// (at YAML path `at`, empty for the top level) hold text, not a number or
/// a boolean.
///
/// YAML reads an unquoted `60e1` (the built-in rail profile's name) as the
/// number 600, `1e3` as 1000 and `true` as a boolean. A field typed as text
/// keeps what was written, but a mapping that is copied into the case
/// (a study's `case:` and matrix, a site's `case:`, a route's defaults)
/// holds the number, and its name would be `600.0`: a profile or file
/// nobody wrote. Such a value is refused with the field named and the
/// quoted form to write instead. A matrix value that is a list is checked
/// element by element.
pub fn check_names_as_written(
    map: &serde_yaml::Mapping,
    keys: &[&str],
    origin: &str,
    at: &str,
) -> Result<(), ConfigError> {
    use serde_yaml::Value;
    let field = |k: &str| {
        if at.is_empty() {
            k.to_string()
        } else {
            format!("{at}.{k}")
        }
    };
    let bad = |path: String, key: &str, v: &Value| -> Option<ConfigError> {
        let read = match v {
            Value::Number(n) => format!("the number {n}"),
            Value::Bool(b) => format!("the boolean {b}"),
            _ => return None,
        };
        Some(ConfigError::new(
            origin,
            path,
            format!(
                "a name is expected, and YAML reads this unquoted value as {read} (an unquoted 60e1 is 600, 1e3 is 1000): quote the name as written, e.g. {key}: \"60e1\""
            ),
        ))
    };
    for key in keys {
        let Some(v) = map.get(*key) else { continue };
        if let Value::Sequence(items) = v {
            for (i, item) in items.iter().enumerate() {
                if let Some(e) = bad(format!("{}[{i}]", field(key)), key, item) {
                    return Err(e);
                }
            }
        } else if let Some(e) = bad(field(key), key, v) {
            return Err(e);
        }
    }
    Ok(())
}

/// Parses YAML text from `origin` (a file name for messages) into `T`.
pub fn parse_yaml<T: DeserializeOwned>(text: &str, origin: &str) -> Result<T, ConfigError> {
    if text.trim().is_empty() {
        return Err(ConfigError::new(origin, ".", "the file is empty"));
    }
    let de = serde_yaml::Deserializer::from_str(text);
    serde_path_to_error::deserialize(de).map_err(|e| {
        // A text that is not YAML at all is that error, not the first
        // field the typed reader happened to meet before the syntax error
        // (a study with a YAML error is not "unknown field `study`").
        if let Err(syntax) = serde_yaml::from_str::<serde_yaml::Value>(text)
            && !syntax.to_string().starts_with("duplicate")
        {
            return ConfigError::new(origin, ".", format!("not valid YAML: {syntax}"));
        }
        let mut path = e.path().to_string();
        let inner = e.into_inner();
        let mut message = inner.to_string();
        // serde_yaml appends " at line L column C" to its messages; keep it,
        // it helps, but make the unknown-field message read as a sentence.
        if message.starts_with("unknown field") {
            message = message.replace(", expected", "; allowed fields are");
            // A key that is no field name is a line of some other file
            // (`track: /etc/shadow`): it is not quoted.
            let key = path.rsplit('.').next().unwrap_or_default();
            let plausible = key.len() <= MAX_NAME_LEN
                && key
                    .chars()
                    .all(|c| c.is_ascii_alphanumeric() || "_-[]".contains(c));
            if !plausible {
                let allowed = message
                    .split_once("; allowed fields are")
                    .map_or(String::new(), |(_, a)| format!("; allowed fields are{a}"));
                path = path.rsplit_once('.').map_or(".".into(), |(p, _)| p.to_string());
                message = format!(
                    "a key that is no field name (not shown: is this the right kind of file?){allowed}"
                );
            }
        } else if path == "." && message.starts_with("invalid type: string") {
            // The whole document is one string: a file of another kind,
            // whose text is not quoted.
            let expected = message
                .split_once(", expected")
                .map_or(String::new(), |(_, x)| format!(", expected{x}"));
            message = format!(
                "the file is text, not YAML fields (not shown: is this the right kind of file?){expected}"
            );
        }
        ConfigError::new(origin, path, message)
    })
}

/// The longest name that becomes part of a file or folder name (a study,
/// a site, a layout), in characters.
pub const MAX_NAME_LEN: usize = 64;

/// Checks a name that becomes part of a path (a study names its report
/// folder, a layout its figures, a site its temporary results folder):
/// letters, digits, `-` and `_`, 1 to [`MAX_NAME_LEN`] characters, so
/// that it can never leave its folder (`../x`) or name a hidden file.
/// `what` is the kind of name and `why` the path it names, for the message.
pub fn check_name(name: &str, what: &str, why: &str) -> Result<(), String> {
    let ok = !name.is_empty()
        && name.len() <= MAX_NAME_LEN
        && name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '-' || c == '_');
    if ok {
        Ok(())
    } else {
        let shown: String = name.chars().take(MAX_NAME_LEN + 8).collect();
        let more = if name.chars().count() > MAX_NAME_LEN + 8 {
            "…"
        } else {
            ""
        };
        Err(format!(
            "`{shown}{more}`: a {what} name is letters, digits, `-` and `_`, 1 to {MAX_NAME_LEN} characters ({why})"
        ))
    }
}

/// True when YAML `text` is a mapping with the top-level key `key`: how a
/// study or site file is told from a case file.
pub(crate) fn top_level_key(text: &str, key: &str) -> bool {
    matches!(serde_yaml::from_str::<serde_yaml::Value>(text), Ok(serde_yaml::Value::Mapping(m)) if m.contains_key(key))
}

/// Reads and parses a YAML file.
pub fn load_yaml<T: DeserializeOwned>(path: &Path) -> Result<T, ConfigError> {
    let text = crate::fsio::read_input(path).map_err(|e| {
        ConfigError::new(
            path.display().to_string(),
            ".",
            format!("cannot read: {}", e.error),
        )
    })?;
    parse_yaml(&text, &path.display().to_string())
}

/// Collects range errors of one file with their YAML paths.
///
/// ```
/// # use voidtrack::config::Checker;
/// let mut c = Checker::new("track.yaml");
/// c.positive("rail.young_modulus", 210e9, "Pa");
/// c.in_range("rail.poisson", 0.7, 0.0, 0.5, "");
/// assert!(c.finish().is_err());
/// ```
#[derive(Debug)]
pub struct Checker {
    file: String,
    errors: Vec<ConfigError>,
}

impl Checker {
    /// A checker for `file`.
    pub fn new(file: impl Into<String>) -> Self {
        Checker {
            file: file.into(),
            errors: Vec::new(),
        }
    }

    /// The file name.
    pub fn file(&self) -> &str {
        &self.file
    }

    /// Records an error at `path`.
    pub fn fail(&mut self, path: &str, message: impl Into<String>) {
        self.errors
            .push(ConfigError::new(&self.file, path, message));
    }

    /// `value` must be finite and > 0.
    pub fn positive(&mut self, path: &str, value: f64, unit: &str) {
        if !(value.is_finite() && value > 0.0) {
            self.fail(path, format!("must be > 0 {unit}; got {value} {unit}"));
        }
    }

    /// `value` must be finite and >= 0.
    pub fn non_negative(&mut self, path: &str, value: f64, unit: &str) {
        if !(value.is_finite() && value >= 0.0) {
            self.fail(path, format!("must be >= 0 {unit}; got {value} {unit}"));
        }
    }

    /// `value` (SI) must lie in `range` ([`crate::ranges`]); `shown` is
    /// the value as the message quotes it, with its unit.
    pub fn range(&mut self, path: &str, range: &crate::ranges::Range, value: f64, shown: &str) {
        if !range.contains(value) {
            self.fail(path, range.message(shown));
        }
    }

    /// `value` must lie in the closed range [lo, hi].
    pub fn in_range(&mut self, path: &str, value: f64, lo: f64, hi: f64, unit: &str) {
        if !(value.is_finite() && value >= lo && value <= hi) {
            self.fail(
                path,
                format!("must be between {lo} and {hi} {unit}; got {value} {unit}"),
            );
        }
    }

    /// Ok when no error was recorded, else the first error (all of them are
    /// joined into its message when there are several).
    pub fn finish(self) -> Result<(), ConfigError> {
        match self.errors.len() {
            0 => Ok(()),
            1 => Err(self.errors.into_iter().next().expect("one error")),
            _ => {
                let mut first = self.errors[0].clone();
                let rest: Vec<String> = self.errors[1..]
                    .iter()
                    .map(|e| format!("field `{}`: {}", e.path, e.message))
                    .collect();
                first.message = format!("{}; and {}", first.message, rest.join("; "));
                Err(first)
            }
        }
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn long_values_are_quoted_as_an_excerpt_and_titles_are_bounded() {
        let long = "v".repeat(100_000);
        let e = ConfigError::new("case.yaml", "vehicle", format!("{long}: no such vehicle"))
            .to_string();
        assert!(
            e.len() < 1000 && e.contains("100017 characters in all"),
            "{}",
            e.len()
        );
        assert!(e.starts_with("case.yaml: field `vehicle`: vvv"));
        assert!(check_title(&"t".repeat(MAX_TITLE_LEN)).is_ok());
        assert!(check_title(&"t".repeat(MAX_TITLE_LEN + 1)).is_err());
        assert!(check_title("two\nlines").is_err());
        assert!(check_description(&"d".repeat(MAX_DESCRIPTION_LEN)).is_ok());
        assert!(check_description(&"d".repeat(MAX_DESCRIPTION_LEN + 1)).is_err());
    }

    use super::*;

    #[test]
    fn a_name_in_a_path_cannot_leave_its_folder() {
        for ok in ["seed-tangent", "a_1", &"x".repeat(MAX_NAME_LEN)] {
            assert!(check_name(ok, "study", "it names the report folder").is_ok());
        }
        for bad in [
            "",
            "../x",
            "a/b",
            ".hidden",
            "a b",
            "x.svg",
            &"x".repeat(MAX_NAME_LEN + 1),
        ] {
            let e = check_name(bad, "layout", "it names the layout's figures").unwrap_err();
            assert!(e.contains("a layout name is letters, digits"), "{e}");
        }
        // A long name is not copied whole into the message.
        let e = check_name(&"y".repeat(1 << 20), "site", "its folder").unwrap_err();
        assert!(e.len() < 300, "{}", e.len());
    }
    use crate::units::Length;
    use serde::Deserialize;

    #[derive(Debug, Deserialize)]
    #[serde(deny_unknown_fields)]
    #[allow(dead_code)]
    struct Inner {
        spacing: Length,
    }
    #[derive(Debug, Deserialize)]
    #[serde(deny_unknown_fields)]
    #[allow(dead_code)]
    struct Outer {
        sleepers: Inner,
    }

    #[test]
    fn errors_name_file_and_path() {
        let e = parse_yaml::<Outer>("sleepers:\n  spacing: 7 kg\n", "t.yaml").unwrap_err();
        assert_eq!(e.file, "t.yaml");
        assert_eq!(e.path, "sleepers.spacing");
        assert!(e.message.contains("mass"), "{e}");
        let e =
            parse_yaml::<Outer>("sleepers:\n  spacing: 1\n  colour: red\n", "t.yaml").unwrap_err();
        assert!(e.message.contains("colour"), "{e}");
        assert!(e.message.contains("spacing"), "{e}");
        let e = parse_yaml::<Outer>("  \n", "t.yaml").unwrap_err();
        assert!(e.message.contains("empty"));
        let e = parse_yaml::<Outer>("sleepers: [1, 2\n", "t.yaml").unwrap_err();
        assert_eq!(e.file, "t.yaml");
    }

    #[test]
    fn checker_collects() {
        let mut c = Checker::new("x.yaml");
        c.positive("a", -1.0, "N");
        c.in_range("b", 2.0, 0.0, 1.0, "");
        let e = c.finish().unwrap_err();
        assert_eq!(e.path, "a");
        assert!(e.message.contains("field `b`"));
        let mut c = Checker::new("x.yaml");
        c.non_negative("a", 0.0, "m");
        assert!(c.finish().is_ok());
    }
}
