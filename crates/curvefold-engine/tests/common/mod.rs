//! Designs shared by the engine's test suites.

use curvefold_engine::design::{ControlPoint, Design};

/// A primary crease at constant k, τ and α (k2D = k cos α), 150 mm from (0, 20) heading +x,
/// sampled every `spacing` mm: a circle (a cone pair) when τ = 0.
pub fn constant_design(k: f64, tau: f64, alpha: f64, spacing: f64) -> Design {
    let mut d = Design::default();
    // From (0, 20) along +x, whatever the default design's heading.
    d.primary.start = [0.0, 20.0];
    d.primary.direction = 0.0;
    d.primary.length = 150.0;
    d.primary.control_points = vec![
        ControlPoint {
            k,
            k2d: k * alpha.cos(),
            tau,
            alpha,
        };
        7
    ];
    d.sampling.spacing = spacing;
    d
}
