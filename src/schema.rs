//! Names shared by the pipeline's stages: what stage 1 writes and stages 3
//! and 4 read.

/// The layout name of the nominal twins in the case list and the tables.
pub const NOMINAL_LAYOUT: &str = "nominal";
