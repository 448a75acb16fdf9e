//! Names shared by the pipeline's stages: what stage 1 writes and stages 3
//! and 4 read.

/// The layout name of the nominal twins in the case list and the tables.
pub const NOMINAL_LAYOUT: &str = "nominal";

/// The columns of the case list (`cases.parquet` of a results folder), in
/// the order stage 1 writes them.
pub const CASE_LIST_COLUMNS: [&str; 18] = [
    "case_index",
    "case_id",
    "case_name",
    "layout_name",
    "layout",
    "voided",
    "nominal_case_id",
    "vehicle",
    "track",
    "speed_kmh",
    "speed_mph",
    "ballast_stiffness_kn_per_mm",
    "gap_mm",
    "radius_m",
    "cant_mm",
    "cant_deficiency_mm",
    "case_json",
    "program",
];

/// The case-describing columns the reduced tables carry (the case list's
/// columns but the layout pattern and the case's JSON), in their order.
pub const CASE_COLUMNS: [&str; 16] = [
    "case_index",
    "case_id",
    "case_name",
    "layout_name",
    "voided",
    "nominal_case_id",
    "vehicle",
    "track",
    "speed_kmh",
    "speed_mph",
    "ballast_stiffness_kn_per_mm",
    "gap_mm",
    "radius_m",
    "cant_mm",
    "cant_deficiency_mm",
    "program",
];

/// The columns of the raw traces read from the per-case histories:
/// `case_id, trace, wheelset, rail, time_s, position_m, value, in_zone`.
pub const TRACE_COLUMNS: [&str; 8] = [
    "case_id",
    "trace",
    "wheelset",
    "rail",
    "time_s",
    "position_m",
    "value",
    "in_zone",
];

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_reduced_case_columns_are_the_case_list_in_its_order() {
        let kept: Vec<&str> = CASE_LIST_COLUMNS
            .into_iter()
            .filter(|c| !["layout", "case_json"].contains(c))
            .collect();
        assert_eq!(kept, CASE_COLUMNS);
    }
}
