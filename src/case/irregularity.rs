//! The rail irregularity CSV readers of a case (`irregularity`,
//! `lateral_irregularity`): a column of positions and a column of values
//! in millimetres, for both rails or per rail.
//!
//! ```text
//! position_m,vertical_mm          position_m,left_mm,right_mm
//! 0.0,0.12                        0.0,0.12,-0.05
//! 0.25,0.31                       0.25,0.31,0.02
//! ```
//!
//! Lines starting with `#` are comments; positions must increase strictly;
//! at least two rows. Values are stored in metres (vertical: down
//! positive; alignment: positive to the right).

use crate::config::ConfigError;
use crate::solver::problem::Irregularity;
use std::path::Path;

/// Reads an irregularity CSV: `position_m` and `vertical_mm` (both rails) or
/// `left_mm` and `right_mm`; positions strictly increasing.
pub fn read_irregularity(path: &Path) -> Result<Irregularity, ConfigError> {
    read_irregularity_column(path, "vertical_mm")
}

/// As [`read_irregularity`], with the both-rails column named `column`
/// (`vertical_mm` for the vertical profile, `lateral_mm` for alignment).
pub fn read_irregularity_column(path: &Path, column: &str) -> Result<Irregularity, ConfigError> {
    let origin = path.display().to_string();
    let err = |line: u64, msg: String| ConfigError::new(&origin, format!("line {line}"), msg);
    let mut rdr = csv::ReaderBuilder::new()
        .comment(Some(b'#'))
        .trim(csv::Trim::All)
        .from_path(path)
        .map_err(|e| ConfigError::new(&origin, ".", format!("cannot read: {e}")))?;
    let headers = rdr
        .headers()
        .map_err(|e| ConfigError::new(&origin, "line 1", e.to_string()))?
        .clone();
    let col = |name: &str| headers.iter().position(|h| h == name);
    let xcol = col("position_m").ok_or_else(|| {
        err(1, format!("the header needs a `position_m` column and `{column}` (both rails) or `left_mm` and `right_mm`"))
    })?;
    let (lcol, rcol) = match (col(column), col("left_mm"), col("right_mm")) {
        (Some(v), _, _) => (v, v),
        (None, Some(l), Some(r)) => (l, r),
        _ => {
            return Err(err(
                1,
                format!("the header needs `{column}`, or both `left_mm` and `right_mm`"),
            ));
        }
    };
    let mut x = Vec::new();
    let mut z = [Vec::new(), Vec::new()];
    for rec in rdr.records() {
        let rec = rec.map_err(|e| err(e.position().map_or(0, |p| p.line()), e.to_string()))?;
        let line = rec.position().map_or(0, |p| p.line());
        let num = |c: usize, name: &str| -> Result<f64, ConfigError> {
            let t = rec.get(c).unwrap_or("");
            t.parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| err(line, format!("column `{name}`: `{t}` is not a number")))
        };
        let xi = num(xcol, "position_m")?;
        if let Some(&last) = x.last()
            && xi <= last
        {
            return Err(err(
                line,
                format!("positions must increase; {xi} m follows {last} m"),
            ));
        }
        x.push(xi);
        z[0].push(num(lcol, &headers[lcol])? * 1e-3);
        z[1].push(num(rcol, &headers[rcol])? * 1e-3);
    }
    if x.len() < 2 {
        return Err(ConfigError::new(
            &origin,
            ".",
            "an irregularity needs at least two rows",
        ));
    }
    Ok(Irregularity { x, z })
}
