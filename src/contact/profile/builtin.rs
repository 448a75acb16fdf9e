//! The built-in profiles, and the profile argument of cases and commands:
//! an existing file, or the name of a profile generated from its standard.
//!
//! | name | kind | profile |
//! |---|---|---|
//! | `s1002` | wheel | [`s1002`](super::s1002): EN 13715 / UIC 510-2 |
//! | `60e1`, `uic60` | rail | [`rail60e1`](super::rail60e1): EN 13674-1 |

use super::read::{ReadOptions, read_profile};
use super::{Profile, ProfileError, ProfileKind, rail60e1, s1002};
use std::path::Path;

/// A profile argument: an existing file of `kind`, or the name of a
/// built-in profile (`s1002` for wheels; `60e1` or `uic60` for rails).
pub fn resolve_profile(arg: &str, kind: ProfileKind) -> Result<Profile, ProfileError> {
    let path = Path::new(arg);
    if path.is_file() {
        return read_profile(path, kind, &ReadOptions::default());
    }
    match (kind, arg.to_ascii_lowercase().as_str()) {
        (ProfileKind::Wheel, crate::embedded::DEFAULT_WHEEL_PROFILE) => Ok(s1002::profile()),
        (ProfileKind::Rail, crate::embedded::DEFAULT_RAIL_PROFILE | "uic60") => {
            Ok(rail60e1::profile())
        }
        (ProfileKind::Wheel, _) => Err(ProfileError::new(
            arg,
            None,
            "no such file, and not a built-in wheel profile (built-in: s1002)",
        )),
        (ProfileKind::Rail, _) => Err(ProfileError::new(
            arg,
            None,
            "no such file, and not a built-in rail profile (built-in: 60e1)",
        )),
    }
}
