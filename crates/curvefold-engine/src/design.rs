//! The design document: everything the user decides, nothing the engine derives.
//!
//! Units everywhere inside curvefold: lengths in **mm**, curvatures and torsion in **1/mm**,
//! angles in **radians**. The sheet's coordinate system is the original system's and SVG's:
//! origin at the top-left corner, x to the right, **y downwards**.
//!
//! The document is data only; reading and writing it as JSON (with its format name and
//! version) lives in `curvefold-formats`.

use serde::{Deserialize, Serialize};

/// The format name written into every design file.
pub const FORMAT_NAME: &str = "curvefold-design";
/// The current version of the design document.
pub const FORMAT_VERSION: u32 = 1;

/// Hard limits that keep a hostile or mistaken document from exhausting memory or time.
pub mod limits {
    /// Most control points on the primary crease.
    pub const MAX_CONTROL_POINTS: usize = 1000;
    /// Most crease vertices the sampling may produce.
    pub const MAX_CREASE_VERTICES: usize = 20_000;
    /// Finest sampling spacing, mm: a tenth of a millimetre, about the paper's thickness.
    /// Finer, fig10d's far sides no longer close (from 0.04 mm) and a build with its
    /// measures took 52 s at 0.02 mm and 297 s at 0.01 mm (the exact union of crossed
    /// faces, the fold-angle smoothing's window of 2000 points), which froze the GUI;
    /// at 0.1 mm it takes under 2 s.
    pub const MIN_SPACING_MM: f64 = 0.1;
    /// Widest smoothing window for α′ of additional creases, mm.
    pub const MAX_SMOOTHING_MM: f64 = 1000.0;
    /// Largest sheet side, mm (100 m).
    pub const MAX_SHEET_MM: f64 = 100_000.0;
    /// Smallest sheet side, mm: ten of the finest sampling spacing (a sheet of 1e-6 mm met
    /// the engine's absolute tolerances, and its messages printed its bounds as 0).
    pub const MIN_SHEET_MM: f64 = 1.0;
    /// Largest |curvature| or |torsion|, 1/mm (a radius of 1 µm).
    pub const MAX_CURVATURE: f64 = 1000.0;
    /// Largest |start direction|, radians (beyond, an angle has lost its precision: 1e308
    /// rad is no direction at all).
    pub const MAX_DIRECTION_RAD: f64 = 1e6;
    /// Longest primary crease, mm (its flat curve is integrated in steps of at most 2.5 mm:
    /// 10⁵ steps). A fuzzed 4.9 km crease took 0.5 s to integrate.
    pub const MAX_CREASE_LENGTH_MM: f64 = 250_000.0;
    /// Most additional creases.
    pub const MAX_CREASES: usize = 32;
    /// Most trim curves.
    pub const MAX_TRIMS: usize = 8;
}

/// A complete curved-fold design.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Design {
    /// Always [`FORMAT_NAME`].
    pub format: String,
    /// Document version, [`FORMAT_VERSION`] when written by this build.
    pub version: u32,
    /// The paper sheet (required, like the primary crease: a document without them is not
    /// a design, and a misspelt key must not silently become the default).
    pub sheet: Sheet,
    /// The primary crease (paper §3.2.1).
    pub primary: PrimaryCrease,
    /// How finely the creases are sampled.
    #[serde(default)]
    pub sampling: Sampling,
    /// Additional creases (§3.1.2), processed per side in this order, from the primary
    /// crease outwards.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub creases: Vec<AdditionalCrease>,
    /// Trim curves (§3.2.3, Fig. 8), applied in order: each removes the part of the sheet on
    /// the far side of the curve from the primary crease's middle.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub trims: Vec<Trim>,
}

/// A trim curve: a clamped cubic B-spline like an additional crease, from edge to edge.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Trim {
    /// Control points, mm.
    pub control_points: [[f64; 2]; crate::bspline::CONTROL_POINTS],
}

/// An additional crease drawn on the sheet: a clamped cubic B-spline with six control
/// points and knots {0,0,0,0,1,2,3,3,3,3} ([`crate::bspline`]), running from the sheet's
/// edge to its edge on one side of the primary crease.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AdditionalCrease {
    /// Identifier: `L1`, `L2`, … on the left, `R1`, … on the right, by convention.
    pub id: String,
    /// Side of the primary crease it lies on.
    pub side: crate::crease::Side,
    /// Control points, mm (they may lie outside the sheet; the ends are the curve's ends).
    pub control_points: [[f64; 2]; crate::bspline::CONTROL_POINTS],
}

/// A rectangular sheet `[0, width] × [0, height]`, mm, origin top-left, y down.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Sheet {
    /// Width along x, mm.
    pub width: f64,
    /// Height along y (downwards), mm.
    pub height: f64,
}

impl Default for Sheet {
    fn default() -> Self {
        Self {
            width: 200.0,
            height: 200.0,
        }
    }
}

/// Which of k, k2D, α is derived from the other two by eq. 3.3 (`k2D = k cos α`): the
/// paper's "CONTROL MODE". τ is always given.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ControlMode {
    /// k, τ, α given → k2D = k cos α ("3D + ANGLE → 2D", the original's mode 0).
    #[default]
    DeriveK2d,
    /// k2D, τ, α given → k = k2D / cos α ("2D + ANGLE → 3D", mode 1).
    DeriveK,
    /// k, k2D, τ given → α = acos(k2D / k) ("2D + 3D → ANGLE", mode 2).
    DeriveAlpha,
}

impl ControlMode {
    /// All modes, in the original's numbering order.
    pub const ALL: [ControlMode; 3] = [Self::DeriveK2d, Self::DeriveK, Self::DeriveAlpha];

    /// The parameter this mode derives.
    pub fn derived(self) -> Param {
        match self {
            Self::DeriveK2d => Param::K2d,
            Self::DeriveK => Param::K,
            Self::DeriveAlpha => Param::Alpha,
        }
    }
}

/// One of the four control values of a primary-crease control point.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Param {
    /// 3D curvature k, 1/mm.
    K,
    /// 2D (crease-pattern) curvature k2D, 1/mm.
    K2d,
    /// Torsion τ, 1/mm.
    Tau,
    /// Fold angle α, radians.
    Alpha,
}

impl Param {
    /// All parameters.
    pub const ALL: [Param; 4] = [Self::K, Self::K2d, Self::Tau, Self::Alpha];
}

/// Control values at one control point. All four are stored; the one the control mode
/// derives is informative and is recomputed by [`PrimaryCrease::normalize`].
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ControlPoint {
    /// 3D curvature, 1/mm (eq. 3.1: `|X''|`).
    pub k: f64,
    /// Curvature of the crease in the crease pattern, 1/mm; positive bends towards +N2d
    /// (the start direction turned +90°, i.e. towards +y for a crease heading +x).
    pub k2d: f64,
    /// Torsion τ of the folded crease, 1/mm (eq. 3.2).
    pub tau: f64,
    /// Fold angle α, radians (angle between the osculating plane and the rulings projected
    /// onto the normal plane, Fig. 4).
    pub alpha: f64,
}

impl ControlPoint {
    /// Value of one parameter.
    pub fn get(&self, p: Param) -> f64 {
        match p {
            Param::K => self.k,
            Param::K2d => self.k2d,
            Param::Tau => self.tau,
            Param::Alpha => self.alpha,
        }
    }

    /// Sets one parameter.
    pub fn set(&mut self, p: Param, v: f64) {
        match p {
            Param::K => self.k = v,
            Param::K2d => self.k2d = v,
            Param::Tau => self.tau = v,
            Param::Alpha => self.alpha = v,
        }
    }
}

/// The primary crease: a curve of given length leaving `start` in direction `direction`,
/// described by control values at control points evenly spaced in arc length (the first at
/// s = 0, the last at s = `length`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PrimaryCrease {
    /// Start point on the sheet, mm.
    pub start: [f64; 2],
    /// Start direction: angle of the 2D tangent from +x towards +y, radians.
    pub direction: f64,
    /// Arc length of the crease, mm (the same in 2D and 3D).
    pub length: f64,
    /// Which parameter eq. 3.3 derives.
    pub control_mode: ControlMode,
    /// Control values, evenly spaced in arc length over `[0, length]`.
    pub control_points: Vec<ControlPoint>,
}

impl Default for PrimaryCrease {
    /// The original system's default-like start: a gentle crease from the top-left corner,
    /// heading 10° off the top edge. (Heading along the edge, its cone's apex — the centre
    /// of its circle, where the rulings on its concave side meet — lay exactly on the
    /// sheet's left edge, at (0, 113.9) mm: valid, but small edits there made the rulings
    /// cross or the sheet pass through itself.)
    fn default() -> Self {
        let alpha = 0.5_f64;
        let k = 0.01;
        Self {
            start: [0.0, 0.0],
            direction: 10f64.to_radians(),
            length: 195.0,
            control_mode: ControlMode::DeriveK2d,
            control_points: vec![
                ControlPoint {
                    k,
                    k2d: k * alpha.cos(),
                    tau: 0.0,
                    alpha,
                };
                7
            ],
        }
    }
}

impl PrimaryCrease {
    /// Arc-length position of control point `i`, mm.
    pub fn control_s(&self, i: usize) -> f64 {
        let n = self.control_points.len();
        if n < 2 {
            0.0
        } else {
            self.length * i as f64 / (n - 1) as f64
        }
    }

    /// Recomputes the derived parameter of every control point from the other two
    /// (eq. 3.3), so that the stored values are consistent. Singular cases follow the
    /// same fallbacks as the engine (see [`crate::crease`]).
    pub fn normalize(&mut self) {
        let mode = self.control_mode;
        for cp in &mut self.control_points {
            let (k, k2d, alpha) = crate::crease::derive_eq33(mode, cp.k, cp.k2d, cp.alpha);
            cp.k = k;
            cp.k2d = k2d;
            cp.alpha = alpha;
        }
    }
}

/// Sampling of the creases.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Sampling {
    /// Largest distance in arc length between two crease vertices, mm. The original
    /// system uses 5 mm.
    pub spacing: f64,
    /// Half-width of the window, mm, over which an additional crease's fold-angle rate α′
    /// is taken for its far rulings (see [`crate::darboux`]): the creases are cubic
    /// B-splines whose exact far rulings jump at the knots, which paper spreads over a few
    /// millimetres. 0 takes the exact derivative.
    #[serde(default = "default_smoothing")]
    pub smoothing: f64,
    /// Sample the primary crease more densely where an additional crease lies in a fan of
    /// rulings (its vertices more than 2 spacings apart), so that it folds as a finer polygon.
    /// Off by default: measured on fig10d it raises the far rulings' departure from eqs
    /// 3.4–3.5 from 1.8° to 4.3° and makes L1 cross (68 mm²), where uniform refinement does
    /// not; see `model::build`. Where the uniform sampling gives a valid folded form and the
    /// refined one would not, the uniform one is kept (diagnostic `refinement_not_applied`).
    #[serde(default)]
    pub refine: bool,
}

fn default_smoothing() -> f64 {
    crate::darboux::SMOOTHING_MM
}

impl Default for Sampling {
    fn default() -> Self {
        Self {
            spacing: 5.0,
            smoothing: default_smoothing(),
            refine: false,
        }
    }
}

/// A problem with a design, naming the field (a JSON path such as
/// `primary.control_points[3].alpha`) and the reason.
#[derive(Clone, Debug, PartialEq)]
pub struct DesignError {
    /// Path of the offending field.
    pub field: String,
    /// Why it is wrong.
    pub reason: String,
}

impl std::fmt::Display for DesignError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}: {}", self.field, self.reason)
    }
}

impl std::error::Error for DesignError {}

fn err(field: impl Into<String>, reason: impl Into<String>) -> DesignError {
    DesignError {
        field: field.into(),
        reason: reason.into(),
    }
}

fn finite(field: &str, v: f64) -> Result<(), DesignError> {
    finite_at(|| field.to_string(), v)
}

/// [`finite`] with the field's name made only when it is needed (validation runs at every
/// model build).
fn finite_at(field: impl FnOnce() -> String, v: f64) -> Result<(), DesignError> {
    if v.is_finite() {
        Ok(())
    } else {
        Err(err(
            field(),
            format!("must be a finite number, got {}", shown(v)),
        ))
    }
}

impl Default for Design {
    fn default() -> Self {
        Self {
            format: FORMAT_NAME.to_string(),
            version: FORMAT_VERSION,
            sheet: Sheet::default(),
            primary: PrimaryCrease::default(),
            sampling: Sampling::default(),
            creases: Vec::new(),
            trims: Vec::new(),
        }
    }
}

/// `v` as written, or in scientific notation when that is shorter than 12 characters would
/// not be (an error line stays one short line: 1e300 written out is 301 digits).
pub fn short(v: f64) -> String {
    let plain = format!("{v}");
    if plain.len() > 12 || !v.is_finite() {
        format!("{v:.3e}")
    } else {
        plain
    }
}

impl Design {
    /// The first id of the convention for `side` (`L1`, `L2`, … on the left, `R1`, … on the
    /// right) that no crease of the design has and for which `taken` is false (ids the
    /// caller keeps for creases it may bring back).
    pub fn fresh_crease_id(
        &self,
        side: crate::crease::Side,
        taken: impl Fn(&str) -> bool,
    ) -> String {
        let prefix = side.letter();
        (1u32..)
            .map(|n| format!("{prefix}{n}"))
            .find(|id| !taken(id) && self.creases.iter().all(|c| &c.id != id))
            .unwrap_or_default()
    }

    /// Checks every field the engine relies on; the first problem is returned.
    pub fn validate(&self) -> Result<(), DesignError> {
        let s = &self.sheet;
        for (name, v) in [("sheet.width", s.width), ("sheet.height", s.height)] {
            finite(name, v)?;
            if !(limits::MIN_SHEET_MM..=limits::MAX_SHEET_MM).contains(&v) {
                return Err(err(
                    name,
                    format!(
                        "must be in [{}, {}] mm, got {}",
                        limits::MIN_SHEET_MM,
                        limits::MAX_SHEET_MM,
                        shown(v)
                    ),
                ));
            }
        }
        let p = &self.primary;
        finite("primary.start[0]", p.start[0])?;
        finite("primary.start[1]", p.start[1])?;
        if p.start[0] < -1e-9
            || p.start[1] < -1e-9
            || p.start[0] > s.width + 1e-9
            || p.start[1] > s.height + 1e-9
        {
            return Err(err(
                "primary.start",
                format!(
                    "({}, {}) is outside the {} × {} mm sheet",
                    short(p.start[0]),
                    short(p.start[1]),
                    s.width,
                    s.height
                ),
            ));
        }
        finite("primary.direction", p.direction)?;
        if p.direction.abs() > limits::MAX_DIRECTION_RAD {
            return Err(err(
                "primary.direction",
                format!(
                    "{} rad is beyond ±{} rad: give the angle modulo 2π",
                    short(p.direction),
                    limits::MAX_DIRECTION_RAD
                ),
            ));
        }
        finite("primary.length", p.length)?;
        let diag = (s.width * s.width + s.height * s.height).sqrt();
        let longest = (10.0 * diag).min(limits::MAX_CREASE_LENGTH_MM);
        if p.length <= 0.0 || p.length > longest {
            return Err(err(
                "primary.length",
                format!(
                    "must be in (0, {}] mm (10 sheet diagonals, at most {} m), got {}",
                    short(longest),
                    limits::MAX_CREASE_LENGTH_MM / 1000.0,
                    shown(p.length)
                ),
            ));
        }
        let n = p.control_points.len();
        if !(2..=limits::MAX_CONTROL_POINTS).contains(&n) {
            return Err(err(
                "primary.control_points",
                format!(
                    "needs 2 to {} control points, got {n}",
                    limits::MAX_CONTROL_POINTS
                ),
            ));
        }
        for (i, cp) in p.control_points.iter().enumerate() {
            for param in Param::ALL {
                let name = match param {
                    Param::K => "k",
                    Param::K2d => "k2d",
                    Param::Tau => "tau",
                    Param::Alpha => "alpha",
                };
                let field = || format!("primary.control_points[{i}].{name}");
                let v = cp.get(param);
                finite_at(field, v)?;
                let bound = if param == Param::Alpha {
                    std::f64::consts::FRAC_PI_2
                } else {
                    limits::MAX_CURVATURE
                };
                if v.abs() > bound {
                    let why = if param == Param::Alpha {
                        let deg = v.to_degrees();
                        // (Degrees to two decimals, as the GUI shows them: 91.67°, not
                        // 9.167e1°.)
                        let deg = if deg.abs() < 1e6 {
                            format!(" ({deg:.2}°)")
                        } else if deg.is_finite() {
                            format!(" ({}°)", short(deg))
                        } else {
                            String::new()
                        };
                        format!(
                            "{} rad{deg} is beyond ±90°: the fold angle is at most π/2 (folded flat)",
                            short(v)
                        )
                    } else {
                        format!("{} is beyond ±{bound} 1/mm (the limit)", short(v))
                    };
                    return Err(err(field(), why));
                }
            }
            // eq. 3.3 where k is derived: k = k2D / cos α within the curvature limit.
            if p.control_mode == ControlMode::DeriveK
                && (cp.k2d / cp.alpha.cos()).abs() > limits::MAX_CURVATURE
            {
                return Err(err(
                    format!("primary.control_points[{i}].alpha"),
                    format!(
                        "{:.4}° is too close to 90° for k2D = {}: k = k2D / cos α exceeds {} 1/mm",
                        cp.alpha.to_degrees(),
                        short(cp.k2d),
                        limits::MAX_CURVATURE
                    ),
                ));
            }
            // eq. 3.3, k2D = k cos α, must have a fold angle where α is derived.
            if p.control_mode == ControlMode::DeriveAlpha && cp.k.abs() >= 1e-12 {
                let r = cp.k2d / cp.k;
                let why = if r > 1.0 + 1e-9 {
                    Some("exceeds")
                } else if r < 0.0 {
                    Some("has the other sign than")
                } else {
                    None
                };
                if let Some(why) = why {
                    return Err(err(
                        format!("primary.control_points[{i}].k2d"),
                        format!(
                            "{} {why} k = {}: no fold angle in [−90°, 90°] has k2D = k·cos α",
                            short(cp.k2d),
                            short(cp.k)
                        ),
                    ));
                }
            }
        }
        if self.creases.len() > limits::MAX_CREASES {
            return Err(err(
                "creases",
                format!(
                    "{} additional creases, more than the limit {}",
                    self.creases.len(),
                    limits::MAX_CREASES
                ),
            ));
        }
        let reach = 10.0 * s.width.max(s.height);
        for (i, c) in self.creases.iter().enumerate() {
            // Ids are echoed in messages, file names and exports: letters, digits, `-`, `_`
            // and `.` only (a newline or an escape sequence in one broke the one-line
            // errors and wrote control characters to the terminal).
            let plain = (c.id.chars()).all(|ch| ch.is_alphanumeric() || "-_.".contains(ch));
            if c.id.is_empty() || c.id.chars().count() > 32 || c.id == "P" || !plain {
                return Err(err(
                    format!("creases[{i}].id"),
                    format!(
                        "{:?} is not a valid crease id (1 to 32 letters, digits, '-', '_' or '.', not \"P\")",
                        c.id
                    ),
                ));
            }
            if self.creases[..i].iter().any(|o| o.id == c.id) {
                return Err(err(
                    format!("creases[{i}].id"),
                    format!("{:?} is used twice", c.id),
                ));
            }
            // An id of the form L<n> / R<n> names its side (as the GUI, the CLI and the
            // original's files give them); one that says the other side is a mistake in a
            // hand-edited file, and labels the exports wrongly.
            let named = match c.id.split_at_checked(1) {
                Some(("L", n)) if !n.is_empty() && n.bytes().all(|b| b.is_ascii_digit()) => {
                    Some(crate::crease::Side::Left)
                }
                Some(("R", n)) if !n.is_empty() && n.bytes().all(|b| b.is_ascii_digit()) => {
                    Some(crate::crease::Side::Right)
                }
                _ => None,
            };
            if let Some(named) = named
                && named != c.side
            {
                return Err(err(
                    format!("creases[{i}].side"),
                    format!(
                        "is {:?}, but its id {:?} names a crease on the {:?} side (change one of them)",
                        c.side, c.id, named
                    ),
                ));
            }
            for (k, p) in c.control_points.iter().enumerate() {
                for (a, v) in p.iter().enumerate() {
                    let f = || format!("creases[{i}].control_points[{k}][{a}]");
                    finite_at(f, *v)?;
                    if v.abs() > reach {
                        return Err(err(
                            f(),
                            format!("{} mm is too far from the sheet", short(*v)),
                        ));
                    }
                }
            }
            let a = c.control_points[0];
            let b = c.control_points[crate::bspline::CONTROL_POINTS - 1];
            if (a[0] - b[0]).hypot(a[1] - b[1]) < 1e-6 {
                return Err(err(
                    format!("creases[{i}].control_points"),
                    "the crease starts and ends at the same point",
                ));
            }
            // The same control points (in either order) are the same curve: a crease on top
            // of another has no strip between them to fold in.
            let same = |o: &AdditionalCrease| {
                let close = |p: &[f64; 2], q: &[f64; 2]| (p[0] - q[0]).hypot(p[1] - q[1]) < 1e-6;
                let (cp, op) = (&c.control_points, &o.control_points);
                cp.iter().zip(op).all(|(p, q)| close(p, q))
                    || cp.iter().zip(op.iter().rev()).all(|(p, q)| close(p, q))
            };
            if let Some(j) = self.creases[..i].iter().position(same) {
                return Err(err(
                    format!("creases[{i}].control_points"),
                    format!(
                        "the crease lies on creases[{j}] ({}): they have the same control points",
                        self.creases[j].id
                    ),
                ));
            }
        }
        if self.trims.len() > limits::MAX_TRIMS {
            return Err(err(
                "trims",
                format!(
                    "{} trims, more than the limit {}",
                    self.trims.len(),
                    limits::MAX_TRIMS
                ),
            ));
        }
        for (i, t) in self.trims.iter().enumerate() {
            for (k, p) in t.control_points.iter().enumerate() {
                for (a, v) in p.iter().enumerate() {
                    let f = || format!("trims[{i}].control_points[{k}][{a}]");
                    finite_at(f, *v)?;
                    if v.abs() > reach {
                        return Err(err(
                            f(),
                            format!("{} mm is too far from the sheet", short(*v)),
                        ));
                    }
                }
            }
        }
        let sp = self.sampling.spacing;
        finite("sampling.spacing", sp)?;
        if sp < limits::MIN_SPACING_MM {
            return Err(err(
                "sampling.spacing",
                format!("must be at least {} mm, got {sp}", limits::MIN_SPACING_MM),
            ));
        }
        let sm = self.sampling.smoothing;
        finite("sampling.smoothing", sm)?;
        if !(0.0..=limits::MAX_SMOOTHING_MM).contains(&sm) {
            return Err(err(
                "sampling.smoothing",
                format!(
                    "must be between 0 and {} mm, got {sm}",
                    limits::MAX_SMOOTHING_MM
                ),
            ));
        }
        let vertices = (p.length / sp).ceil() + 1.0;
        if vertices > limits::MAX_CREASE_VERTICES as f64 {
            return Err(err(
                "sampling.spacing",
                format!(
                    "{sp} mm over a {} mm crease gives {vertices:.0} vertices, more than the limit {}",
                    p.length,
                    limits::MAX_CREASE_VERTICES
                ),
            ));
        }
        Ok(())
    }
}

/// A value as an error message shows it: in full up to 1e6 in magnitude, else in scientific
/// notation (`1e300`, not 301 digits).
fn shown(v: f64) -> String {
    if v.is_finite() && v.abs() > 1e6 {
        format!("{v:e}")
    } else {
        format!("{v}")
    }
}
