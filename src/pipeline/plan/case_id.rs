//! Case ids: stable names derived from a case's inputs.
//!
//! A case id is the first 16 hex digits of the SHA-256 of the program
//! version, the case's canonical JSON (the [`CaseFile`] serialised with
//! sorted keys, without its display name) and the text of the vehicle,
//! track and irregularity files it refers to. The same inputs give the same
//! id on any machine and in any study; changing a referenced file changes
//! the id. The build fingerprint is not part of it (see [`super::BUILD`]).

use super::meta::PROGRAM;
use crate::case::CaseFile;
use crate::config::ConfigError;
use crate::embedded::{Kind, resolve_in};
use sha2::{Digest, Sha256};
use std::path::{Path, PathBuf};

/// Lower-case hex of `bytes`.
pub(crate) fn hex(bytes: &[u8]) -> String {
    bytes.iter().map(|b| format!("{b:02x}")).collect()
}

/// The canonical JSON of a case (keys sorted; the display name is left to
/// the caller to clear).
pub(super) fn canonical_json(case: &CaseFile) -> String {
    serde_json::to_string(&serde_json::to_value(case).expect("a case file serialises"))
        .expect("JSON serialises")
}

/// The id of `case` with canonical JSON `case_json`: its files resolved from
/// `base` (the study's folder); `origin` names the study in errors.
pub(super) fn case_id(
    case: &CaseFile,
    case_json: &str,
    base: Option<&Path>,
    origin: &str,
) -> Result<String, ConfigError> {
    let mut h = Sha256::new();
    h.update(PROGRAM.as_bytes());
    h.update(b"\n");
    h.update(case_json.as_bytes());
    if !case.vehicle.starts_with("load:") {
        h.update(
            resolve_in(Kind::Vehicle, &case.vehicle, base)?
                .text
                .as_bytes(),
        );
    }
    h.update(resolve_in(Kind::Track, &case.track, base)?.text.as_bytes());
    if let Some(irr) = &case.irregularity {
        let p = match base {
            Some(b) if b.join(irr).is_file() => b.join(irr),
            _ => PathBuf::from(irr),
        };
        let bytes = std::fs::read(&p).map_err(|e| {
            ConfigError::new(origin, "case.irregularity", format!("{}: {e}", p.display()))
        })?;
        h.update(&bytes);
    }
    Ok(hex(&h.finalize())[..16].to_string())
}
