//! The original system's input files (Watanabe & Mitani's program): `P.txt`, the primary
//! crease's control values, and `bspline.txt`, the additional creases.
//!
//! `P.txt` (file type 10): line 1 `10 MODE # comment`, line 2 the number of control
//! points, then one row per control point: `k τ α k2D` (1/mm, 1/mm, radians, 1/mm). MODE 0
//! derives k2D, 1 derives k, 2 derives α (eq. 3.3); the derived column is informative and is
//! recomputed. The original's crease starts at (0, 0) heading +x, is 195 mm long and is
//! sampled every 5 mm on a 200 × 200 mm sheet; the imported design says the same.

use crate::FormatError;
use curvefold_engine::bspline::CONTROL_POINTS;
use curvefold_engine::crease::Side;
use curvefold_engine::design::{
    AdditionalCrease, ControlMode, ControlPoint, Design, PrimaryCrease, limits,
};

fn tokens(line: &str) -> Vec<&str> {
    let body = line.split('#').next().unwrap_or("");
    let body = body.split("//").next().unwrap_or("");
    body.split_whitespace().collect()
}

/// The first word of `text` as the original's readers see it: comments (`#`, `//`) and
/// lines without words skipped.
pub(crate) fn first_token(text: &str) -> Option<&str> {
    text.lines().find_map(|l| tokens(l).first().copied())
}

/// What a text file of the original system holds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum OriginalFile {
    /// `P.txt`: the primary crease (a whole design).
    PrimaryCrease,
    /// `bspline.txt`: additional creases (added to a design).
    Creases,
}

/// Tells a `P.txt` from a `bspline.txt`: the one whose reader accepts `text`; when neither
/// does, the error of the reader it was meant for (a `P.txt` begins with its file type, 10,
/// and its second line is a single count; a `bspline.txt` with the two crease counts, then
/// a crease's three-number header).
pub fn original_kind(file: &str, text: &str) -> Result<OriginalFile, FormatError> {
    let p_err = match parse_p_txt(file, text) {
        Ok(_) => return Ok(OriginalFile::PrimaryCrease),
        Err(e) => e,
    };
    let b_err = match parse_bspline_txt(file, text) {
        Ok(_) => return Ok(OriginalFile::Creases),
        Err(e) => e,
    };
    let mut lines = text.lines().map(tokens).filter(|t| !t.is_empty());
    let first_is_ten = lines.next().is_some_and(|t| t[0] == "10");
    let second_is_single = lines.next().is_some_and(|t| t.len() == 1);
    Err(if first_is_ten && second_is_single {
        p_err
    } else {
        b_err
    })
}

fn number(file: &str, line: usize, what: &str, tok: Option<&&str>) -> Result<f64, FormatError> {
    let loc = format!("line {line}");
    let t = tok.ok_or_else(|| FormatError::new(file, &loc, format!("missing {what}")))?;
    let v: f64 = t.parse().map_err(|_| {
        // (A quoted token stays short: a one-line JSON file is one token.)
        let shown: String = t.chars().take(24).collect();
        let more = if shown.len() < t.len() { "…" } else { "" };
        FormatError::new(
            file,
            &loc,
            format!("{what} {shown:?}{more} is not a number"),
        )
    })?;
    if !v.is_finite() {
        return Err(FormatError::new(
            file,
            &loc,
            format!("{what} is {v}, not a finite number"),
        ));
    }
    Ok(v)
}

/// Parses a `P.txt` into a design with the original's sheet, start and length.
pub fn parse_p_txt(file: &str, text: &str) -> Result<Design, FormatError> {
    let mut lines = text
        .lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l))
        .filter(|(_, l)| !tokens(l).is_empty());
    let (ln, l1) = lines
        .next()
        .ok_or_else(|| {
            FormatError::new(
                file,
                "",
                "empty file; expected `10 MODE` on line 1 of a P.txt (or a design JSON, or a FOLD file curvefold wrote)",
            )
        })?;
    let t = tokens(l1);
    let ftype = number(file, ln, "file type", t.first())?;
    if ftype != 10.0 {
        return Err(FormatError::new(
            file,
            format!("line {ln}"),
            format!("file type {ftype} is not supported (only type 10: k, τ, α, k2D rows)"),
        ));
    }
    let mode = number(file, ln, "control mode", t.get(1))?;
    let control_mode = match mode as i64 {
        0 if mode == 0.0 => ControlMode::DeriveK2d,
        1 if mode == 1.0 => ControlMode::DeriveK,
        2 if mode == 2.0 => ControlMode::DeriveAlpha,
        _ => {
            return Err(FormatError::new(
                file,
                format!("line {ln}"),
                format!("control mode {mode} is not 0, 1 or 2"),
            ));
        }
    };
    let (ln2, l2) = lines
        .next()
        .ok_or_else(|| FormatError::new(file, "line 2", "missing the number of control points"))?;
    let count = number(file, ln2, "control-point count", tokens(l2).first())?;
    if count.fract() != 0.0 || count < 2.0 || count > limits::MAX_CONTROL_POINTS as f64 {
        return Err(FormatError::new(
            file,
            format!("line {ln2}"),
            format!(
                "control-point count {count} must be a whole number from 2 to {}",
                limits::MAX_CONTROL_POINTS
            ),
        ));
    }
    let count = count as usize;
    let mut cps = Vec::with_capacity(count);
    // The line of each control-point row, for the errors of the design's check.
    let mut rows = Vec::with_capacity(count);
    for i in 0..count {
        let (ln, l) = lines.next().ok_or_else(|| {
            FormatError::new(
                file,
                "",
                format!("ends after {i} control-point rows; line 2 announced {count}"),
            )
        })?;
        let t = tokens(l);
        let k = number(file, ln, "k", t.first())?;
        let tau = number(file, ln, "tau", t.get(1))?;
        let alpha = number(file, ln, "alpha", t.get(2))?;
        let k2d = number(file, ln, "k2D", t.get(3))?;
        if let Some(extra) = t.get(4) {
            let shown: String = extra.chars().take(24).collect();
            return Err(FormatError::new(
                file,
                format!("line {ln}"),
                format!("{shown:?} after k, τ, α and k2D: a row has four numbers"),
            ));
        }
        cps.push(ControlPoint { k, k2d, tau, alpha });
        rows.push(ln);
    }
    if let Some((ln, _)) = lines.next() {
        return Err(FormatError::new(
            file,
            format!("line {ln}"),
            format!("unexpected content after the {count} control-point rows"),
        ));
    }
    let mut primary = PrimaryCrease {
        start: [0.0, 0.0],
        direction: 0.0,
        length: 195.0,
        control_mode,
        control_points: cps,
    };
    primary.normalize();
    let design = Design {
        primary,
        ..Design::default()
    };
    design.validate().map_err(|e| {
        // primary.control_points[i].x is the row on line rows[i].
        let row = (e.field.strip_prefix("primary.control_points["))
            .and_then(|r| r.split_once(']'))
            .and_then(|(i, rest)| Some((rows.get(i.parse::<usize>().ok()?)?, rest)));
        let at = match row {
            Some((ln, rest)) => format!("line {ln} ({})", rest.trim_start_matches('.')),
            None => format!("control point ({})", e.field),
        };
        FormatError::new(file, at, e.reason)
    })?;
    Ok(design)
}

/// Largest |coordinate| of a B-spline control point the reader accepts, mm (1 km).
pub const MAX_COORD_MM: f64 = 1e6;

/// Parses a `bspline.txt`: line 1 the number of creases on the original's left and right
/// sides, then per crease a header line (`flag side index`) and six `x y` control-point
/// lines, left creases first, each side ordered from the primary crease outwards.
///
/// The original's "left" is the side towards +N2d, which curvefold also calls
/// [`Side::Left`]; the creases get the ids `L1`, `L2`, … and `R1`, `R2`, … in file order.
pub fn parse_bspline_txt(file: &str, text: &str) -> Result<Vec<AdditionalCrease>, FormatError> {
    Ok(parse_bspline_txt_lines(file, text)?
        .into_iter()
        .map(|(c, _)| c)
        .collect())
}

/// Where a crease of a `bspline.txt` is written: the lines (from 1) of its header and of
/// its six control points.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct CreaseLines {
    /// The header line `flag side index`.
    pub header: usize,
    /// The control points' lines.
    pub control_points: [usize; CONTROL_POINTS],
}

/// [`parse_bspline_txt`] with the lines each crease is written on.
pub fn parse_bspline_txt_lines(
    file: &str,
    text: &str,
) -> Result<Vec<(AdditionalCrease, CreaseLines)>, FormatError> {
    let mut lines = text
        .lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l))
        .filter(|(_, l)| !tokens(l).is_empty());
    let (ln, first) = lines.next().ok_or_else(|| {
        FormatError::new(file, "", "empty file; expected the crease counts on line 1")
    })?;
    let t = tokens(first);
    let count = |v: f64, what: &str| -> Result<usize, FormatError> {
        if v.fract() != 0.0 || !(0.0..=limits::MAX_CREASES as f64).contains(&v) {
            return Err(FormatError::new(
                file,
                format!("line {ln}"),
                format!(
                    "{what} {v} must be a whole number from 0 to {}",
                    limits::MAX_CREASES
                ),
            ));
        }
        Ok(v as usize)
    };
    let left = count(
        number(file, ln, "left crease count", t.first())?,
        "left crease count",
    )?;
    let right = count(
        number(file, ln, "right crease count", t.get(1))?,
        "right crease count",
    )?;
    if left + right > limits::MAX_CREASES {
        return Err(FormatError::new(
            file,
            format!("line {ln}"),
            format!(
                "{} creases, more than the limit {}",
                left + right,
                limits::MAX_CREASES
            ),
        ));
    }
    let mut out = Vec::with_capacity(left + right);
    for k in 0..left + right {
        let (side, n) = if k < left {
            (Side::Left, k + 1)
        } else {
            (Side::Right, k - left + 1)
        };
        let id = format!("{}{n}", side.letter());
        let (hl, header) = lines.next().ok_or_else(|| {
            FormatError::new(
                file,
                "",
                format!("ends before crease {id}; line 1 announced {left} + {right}"),
            )
        })?;
        let h = tokens(header);
        if h.len() < 2 {
            return Err(FormatError::new(
                file,
                format!("line {hl}"),
                format!("crease {id}: expected a header `flag side index`, got {header:?}"),
            ));
        }
        // The header's side (−1 the original's left, +1 its right) must be the block's place
        // (the left creases' blocks come first).
        let said = number(file, hl, "side", h.get(1))?;
        let want = if side == Side::Left { -1.0 } else { 1.0 };
        if said != want {
            return Err(FormatError::new(
                file,
                format!("line {hl}"),
                format!(
                    "crease {id}: its header says side {said}, but line 1's counts ({left} left, {right} right) put this block on the {} side ({want})",
                    side.word()
                ),
            ));
        }
        let mut pts = [[0.0; 2]; CONTROL_POINTS];
        let mut at = CreaseLines {
            header: hl,
            control_points: [0; CONTROL_POINTS],
        };
        for (i, p) in pts.iter_mut().enumerate() {
            let (pl, l) = lines.next().ok_or_else(|| {
                FormatError::new(
                    file,
                    "",
                    format!("crease {id} has {i} control points; a crease needs {CONTROL_POINTS}"),
                )
            })?;
            let t = tokens(l);
            if t.len() != 2 {
                return Err(FormatError::new(
                    file,
                    format!("line {pl}"),
                    format!(
                        "crease {id} control point {i}: expected `x y`, got {l:?} (a crease needs {CONTROL_POINTS} control points)"
                    ),
                ));
            }
            at.control_points[i] = pl;
            p[0] = number(file, pl, "x", t.first())?;
            p[1] = number(file, pl, "y", t.get(1))?;
            if p[0].abs() > MAX_COORD_MM || p[1].abs() > MAX_COORD_MM {
                return Err(FormatError::new(
                    file,
                    format!("line {pl}"),
                    format!(
                        "crease {id} control point {i} ({}, {}) is more than {MAX_COORD_MM} mm from the sheet",
                        curvefold_engine::design::short(p[0]),
                        curvefold_engine::design::short(p[1])
                    ),
                ));
            }
        }
        out.push((
            AdditionalCrease {
                id,
                side,
                control_points: pts,
            },
            at,
        ));
    }
    if let Some((ln, _)) = lines.next() {
        return Err(FormatError::new(
            file,
            format!("line {ln}"),
            format!("unexpected content after the {} creases", left + right),
        ));
    }
    Ok(out)
}

/// An error of the additional crease `creases[k]` of a design whose creases were read from
/// the `bspline.txt` named `file` (`creases`: what [`parse_bspline_txt_lines`] read),
/// placed on the crease's line there: `message` is a build error or a design field as the
/// engine words them ("creases[0] (L1): reason", "creases[0].control_points[2][1]: reason",
/// or the field alone with `reason` given). `None` when it is not about one of these creases.
pub fn crease_error(
    file: &str,
    creases: &[(AdditionalCrease, CreaseLines)],
    message: &str,
) -> Option<FormatError> {
    let rest = message.strip_prefix("creases[")?;
    let (k, rest) = rest.split_once(']')?;
    let (crease, at) = creases.get(k.parse::<usize>().ok()?)?;
    let id = &crease.id;
    // The control point a field names: ".control_points[i]" (and perhaps "[axis]").
    let point = rest
        .strip_prefix(".control_points[")
        .and_then(|r| r.split_once(']'))
        .and_then(|(i, r)| Some((i.parse::<usize>().ok()?, r)))
        .filter(|(i, _)| *i < CONTROL_POINTS);
    let reason = match rest.split_once(": ") {
        Some((_, reason)) => reason,
        None => return None,
    };
    Some(match point {
        Some((i, axis)) => FormatError::new(
            file,
            format!("line {}", at.control_points[i]),
            match axis.split(": ").next() {
                Some("[0]") => format!("crease {id} control point {i} x: {reason}"),
                Some("[1]") => format!("crease {id} control point {i} y: {reason}"),
                _ => format!("crease {id} control point {i}: {reason}"),
            },
        ),
        None => FormatError::new(
            file,
            format!("line {}", at.header),
            format!("crease {id}: {reason}"),
        ),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    const FIG10D: &str = "10 0 # file type, mode\n7 # plot count\n0.010000\t0.001000\t0.698132\t0.007906\n0.010000\t0.002000\t0.610865\t0.008216\n0.010000\t0.003000\t0.523599\t0.008637\n0.010000\t0.004000\t0.436332\t0.009062\n0.010000\t0.005000\t0.349066\t0.009410\n0.010000\t0.006000\t0.261799\t0.009645\n0.010000\t0.007000\t0.174533\t0.009741\n";

    #[test]
    fn reads_fig10d() {
        let d = parse_p_txt("P.txt", FIG10D).unwrap();
        assert_eq!(d.primary.control_points.len(), 7);
        assert_eq!(d.primary.control_mode, ControlMode::DeriveK2d);
        let cp = d.primary.control_points[3];
        assert_eq!((cp.k, cp.tau, cp.alpha), (0.01, 0.004, 0.436332));
        assert!((cp.k2d - 0.01 * 0.436332f64.cos()).abs() < 1e-15);
    }

    #[test]
    fn reads_fig10d_creases_with_the_original_side_names() {
        let text = "1 1// lcrcnt rcrcnt\n1 -1 0 // c0/CP rl org_c0_idx\n68.235258 200.000000\n72.797919 181.046499\n77.710633 138.565608\n59.553091 91.717353\n22.724742 86.290662\n-5.691032 93.744955\n1 1 1 // c0/CP rl org_c0_idx\n122.153337 -10.645766\n134.534020 10.472560\n152.259426 57.069233\n155.409092 131.062085\n140.904226 178.225447\n129.738726 200.000000\n";
        let c = parse_bspline_txt("bspline.txt", text).unwrap();
        assert_eq!(c.len(), 2);
        assert_eq!((c[0].id.as_str(), c[0].side), ("L1", Side::Left));
        assert_eq!((c[1].id.as_str(), c[1].side), ("R1", Side::Right));
        assert_eq!(c[1].control_points[5], [129.738726, 200.0]);
    }

    #[test]
    fn bad_files_get_one_line_errors() {
        let cases = [
            ("", "empty file"),
            ("11 0\n", "file type 11"),
            ("10 5\n", "control mode 5"),
            ("10 0\n1\n", "control-point count 1"),
            (
                "10 0\n3\n0.01 0 0.5 0.008\n",
                "ends after 1 control-point rows",
            ),
            (
                "10 0\n2\n0.01 0 0.5 0.008\n0.01 x 0.5 0.008\n",
                "line 4: tau \"x\" is not a number",
            ),
            (
                "10 0\n2\n0.01 0 0.5 0.008\n0.01 0 NaN 0.008\n",
                "line 4: alpha is NaN",
            ),
            (
                "10 0\n2\n0.01 0 0.5 0.008\n0.01 0 0.5 0.008\n1 2 3 4\n",
                "line 5: unexpected content",
            ),
            ("10 0\n1e9\n", "control-point count 1000000000"),
        ];
        for (text, want) in cases {
            let e = parse_p_txt("P.txt", text).unwrap_err().to_string();
            assert!(e.contains(want), "{text:?}: {e}");
            assert!(!e.contains('\n'));
            assert!(e.starts_with("P.txt"));
        }
        let bad = [
            ("", "empty file"),
            (
                "1 0\n1 -1 0\n1 2\n3 4\n5 6\n7 8\n9 10\n",
                "crease L1 has 5 control points",
            ),
            (
                "0 1\n1 1 1\n1 2\n3 4\n5 6\n7 nan\n9 10\n11 12\n",
                "line 6: y is NaN",
            ),
            (
                "0 1\n1 1 1\n1 2\n3 4\n5\n7 8\n9 10\n11 12\n",
                "line 5: crease R1 control point 2",
            ),
            ("-1 0\n", "left crease count -1"),
            ("0 0\n5\n", "line 2: unexpected content"),
            (
                "0 1\n1 1 1\n1 2\n3 4\n68.23E258 6\n7 8\n9 10\n11 12\n",
                "line 5: crease R1 control point 2",
            ),
        ];
        for (text, want) in bad {
            let e = parse_bspline_txt("b.txt", text).unwrap_err().to_string();
            assert!(e.contains(want), "{text:?}: {e}");
            assert!(!e.contains('\n'));
        }
        assert!(parse_bspline_txt("b.txt", "0 0\n").unwrap().is_empty());
    }
}
