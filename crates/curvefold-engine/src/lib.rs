//! # curvefold-engine
//!
//! The pure geometry engine of curvefold: curved-crease origami after Watanabe & Mitani,
//! *Interactive Modelling of Curved Folds with Multiple Creases Considering Folding Motions*
//! (CAD&A 16(3), 2019). No GUI and no file formats live here: a [`Design`] goes in, a
//! [`Model`] (crease pattern + folded mesh + diagnostics) comes out.
//!
//! Units: mm, 1/mm and radians throughout. The sheet's coordinates have their origin at the
//! top-left corner, x to the right and y downwards.

#![warn(missing_docs)]

pub mod adjust;
pub mod bspline;
pub mod collide;
pub mod crease;
pub mod darboux;
pub mod design;
pub mod fasthash;
pub mod metrics;
pub mod model;
pub mod motion;
pub mod overlap;
pub mod par;
pub mod rebuild;
pub mod region;
pub mod rigid;
pub mod sheet;
pub mod spline;
pub mod trim;

pub use crease::Side;
pub use design::{ControlMode, ControlPoint, Design, DesignError, Param, PrimaryCrease, Sheet};
pub use glam::{DMat3, DVec2, DVec3};
pub use metrics::Metrics;
pub use model::{BuildError, Model, Prepared, build};
pub use rebuild::Rebuilder;

/// Helpers shared by the modules' unit tests.
#[cfg(test)]
pub(crate) mod test_util {
    /// The repository's example design `examples/NAME.json`.
    pub fn example(name: &str) -> crate::Design {
        let path = format!("{}/../../examples/{name}.json", env!("CARGO_MANIFEST_DIR"));
        serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap()
    }
}
