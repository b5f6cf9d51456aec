//! The original system's input files (Watanabe & Mitani's program): `P.txt`, the primary
//! crease's control values, and `bspline.txt`, the additional creases.
//!
//! `P.txt` (file type 10): line 1 `10 MODE # comment`, line 2 the number of control
//! points, then one row per control point: `k τ α k2D` (1/mm, 1/mm, radians, 1/mm). MODE 0
//! derives k2D, 1 derives k, 2 derives α (eq. 3.3); the derived column is informative and is
//! recomputed. The original's crease starts at (0, 0) heading +x, is 195 mm long and is
//! sampled every 5 mm on a 200 × 200 mm sheet; the imported design says the same.

use crate::FormatError;
use curvefold_engine::design::{ControlMode, ControlPoint, Design, PrimaryCrease, limits};

fn tokens(line: &str) -> Vec<&str> {
    let body = line.split('#').next().unwrap_or("");
    let body = body.split("//").next().unwrap_or("");
    body.split_whitespace().collect()
}

fn number(file: &str, line: usize, what: &str, tok: Option<&&str>) -> Result<f64, FormatError> {
    let loc = format!("line {line}");
    let t = tok.ok_or_else(|| FormatError::new(file, &loc, format!("missing {what}")))?;
    let v: f64 = t
        .parse()
        .map_err(|_| FormatError::new(file, &loc, format!("{what} {t:?} is not a number")))?;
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
        .ok_or_else(|| FormatError::new(file, "", "empty file; expected `10 MODE` on line 1"))?;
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
        cps.push(ControlPoint { k, k2d, tau, alpha });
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
    design
        .validate()
        .map_err(|e| FormatError::new(file, format!("control point ({})", e.field), e.reason))?;
    Ok(design)
}

/// Parses a `bspline.txt`. This build supports no additional creases yet: a file listing
/// creases is an error that says so; `0 0` is accepted.
pub fn check_bspline_txt(file: &str, text: &str) -> Result<(), FormatError> {
    let (ln, first) = text
        .lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l))
        .find(|(_, l)| !tokens(l).is_empty())
        .ok_or_else(|| {
            FormatError::new(file, "", "empty file; expected the crease counts on line 1")
        })?;
    let t = tokens(first);
    let left = number(file, ln, "left crease count", t.first())?;
    let right = number(file, ln, "right crease count", t.get(1))?;
    if left != 0.0 || right != 0.0 {
        return Err(FormatError::new(
            file,
            format!("line {ln}"),
            format!(
                "lists {left} + {right} additional creases; additional creases are not supported by this build yet (import P.txt alone)"
            ),
        ));
    }
    Ok(())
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
        let e = check_bspline_txt("b.txt", "1 1// lcrcnt rcrcnt\n").unwrap_err();
        assert!(e.to_string().contains("not supported"));
        check_bspline_txt("b.txt", "0 0\n").unwrap();
    }
}
