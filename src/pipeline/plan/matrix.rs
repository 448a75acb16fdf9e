//! The run matrix expanded: each row's cartesian product.
//!
//! For each matrix row, for each point of the cartesian product of its
//! lists (the first key varies slowest), the plan makes the nominal twin
//! (when asked) and then one case per layout. A matrix row may set any
//! case-file field, so fields added to case files later (curves) need no
//! change here. A point's label (its values in row order, `30 kN/mm, 65
//! mph`) names its cases.

use serde_yaml::{Mapping, Value};

/// One point of a row: (key, value) in the row's key order.
pub(super) type Point = Vec<(Value, Value)>;

/// A matrix key as text (for messages).
pub(super) fn key_name(k: &Value) -> String {
    match k {
        Value::String(s) => s.clone(),
        other => serde_yaml::to_string(other)
            .unwrap_or_default()
            .trim()
            .to_string(),
    }
}

fn value_text(v: &Value) -> String {
    match v {
        Value::String(s) => s.clone(),
        Value::Number(n) => n.to_string(),
        Value::Bool(b) => b.to_string(),
        other => serde_yaml::to_string(other)
            .unwrap_or_default()
            .trim()
            .replace('\n', " "),
    }
}

/// The point's values, joined: `30 kN/mm, 65 mph`.
pub(super) fn point_label(point: &[(Value, Value)]) -> String {
    point
        .iter()
        .map(|(_, v)| value_text(v))
        .collect::<Vec<_>>()
        .join(", ")
}

/// The cartesian product of a row: each list is swept, a scalar kept; the
/// first key varies slowest.
pub(super) fn product(row: &Mapping) -> Vec<Point> {
    let mut out: Vec<Point> = vec![Vec::new()];
    for (k, v) in row {
        let values: Vec<Value> = match v {
            Value::Sequence(s) => s.clone(),
            other => vec![other.clone()],
        };
        out = out
            .into_iter()
            .flat_map(|p| {
                values.iter().map(move |x| {
                    let mut q = p.clone();
                    q.push((k.clone(), x.clone()));
                    q
                })
            })
            .collect();
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_first_key_varies_slowest() {
        let row: Mapping = serde_yaml::from_str("{a: [1, 2], b: x, c: [true, false]}").unwrap();
        let labels: Vec<String> = product(&row).iter().map(|p| point_label(p)).collect();
        assert_eq!(
            labels,
            ["1, x, true", "1, x, false", "2, x, true", "2, x, false"]
        );
    }
}
