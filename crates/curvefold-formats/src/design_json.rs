//! The design document as JSON: `{"format": "curvefold-design", "version": 1, ...}`.
//!
//! Schema (units: mm, 1/mm, radians):
//! ```json
//! {
//!   "format": "curvefold-design", "version": 1,
//!   "sheet": {"width": 200.0, "height": 200.0},
//!   "primary": {
//!     "start": [0.0, 0.0],          // mm, origin top-left, y down
//!     "direction": 0.0,             // radians from +x towards +y
//!     "length": 195.0,              // mm
//!     "control_mode": "derive_k2d", // or "derive_k", "derive_alpha" (eq. 3.3)
//!     "control_points": [{"k": 0.01, "k2d": 0.0079, "tau": 0.001, "alpha": 0.698}, ...]
//!   },
//!   "sampling": {"spacing": 5.0,    // mm between crease vertices
//!                "smoothing": 20.0} // mm window for α′ of additional creases (optional)
//! }
//! ```

use crate::FormatError;
use curvefold_engine::design::{Design, FORMAT_NAME, FORMAT_VERSION};

/// Parses and validates a design. `file` names the source in errors.
pub fn from_str(file: &str, text: &str) -> Result<Design, FormatError> {
    if text.trim().is_empty() {
        // ("line 1 column 0: EOF while parsing a value" said it less plainly.)
        return Err(FormatError::new(
            file,
            "",
            "empty file; a design file is a JSON object starting with \"format\": \"curvefold-design\"",
        ));
    }
    // Not JSON at all: an export saved as .json says what it is, as it does under any other
    // name ([`crate::export_kind_of_text`]), and prose that it is not JSON (both said "line
    // 1 column 1: expected value").
    if !text.trim_start().starts_with(['{', '['])
        && let Some(kind) = crate::export_kind_of_text(text)
    {
        return Err(FormatError::new(file, "", crate::not_a_design(kind)));
    }
    let first = text.trim_start().chars().next();
    if !matches!(
        first,
        Some('{' | '[' | '"' | '-' | '0'..='9' | 't' | 'f' | 'n' | 'N' | 'I')
    ) {
        return Err(FormatError::new(
            file,
            "",
            "not a design: this is not JSON; a design file is a JSON object starting with \"format\": \"curvefold-design\"",
        ));
    }
    let value: serde_json::Value = serde_json::from_str(text).map_err(|e| {
        // The field being read where the text stops being JSON (a NaN, a number out of
        // range), as the design's own reading sees it: the line alone named no field.
        let field = serde_path_to_error::deserialize::<_, Design>(
            &mut serde_json::Deserializer::from_str(text),
        )
        .err()
        // Only where that reading stops at the same place (an unknown field before it
        // would stop it there, and be named instead).
        .filter(|pe| pe.inner().line() == e.line() && pe.inner().column() == e.column())
        .map(|pe| pe.path().to_string())
        // A path ending in a field not yet named (the text ends after "sheet": {…, "?")
        // names the object it is in; "(field ?)" named nothing.
        .map(|p| {
            let p = p.strip_suffix("?").unwrap_or(&p);
            p.strip_suffix('.').unwrap_or(p).to_string()
        })
        .filter(|p| p != "." && !p.is_empty());
        let at = format!("line {} column {}", e.line(), e.column());
        FormatError::new(
            file,
            match field {
                Some(f) => format!("{at} (field {f})"),
                None => at,
            },
            crate::json_reason(&e, text),
        )
    })?;
    let obj = value
        .as_object()
        .ok_or_else(|| FormatError::new(file, "", "the top level is not a JSON object"))?;
    match obj.get("format").and_then(|v| v.as_str()) {
        Some(FORMAT_NAME) => {}
        Some(other) => {
            return Err(FormatError::new(
                file,
                "field format",
                format!("is {other:?}, expected {FORMAT_NAME:?}"),
            ));
        }
        // A FOLD file (curvefold's own exports carry the design) named .json.
        None if obj.contains_key("curvefold:design") => {
            return Err(FormatError::new(
                file,
                "field format",
                "missing: this is a FOLD file curvefold wrote, not a design JSON; name it .fold to open it as one",
            ));
        }
        None if obj.contains_key("file_spec") || obj.contains_key("vertices_coords") => {
            return Err(FormatError::new(
                file,
                "field format",
                "missing: this is a FOLD file of another program (it has no curvefold:design), not a design JSON; curvefold opens the FOLD files it writes, which keep their design",
            ));
        }
        None if obj.get("asset").is_some_and(|a| a.get("version").is_some()) => {
            return Err(FormatError::new(
                file,
                "",
                crate::not_a_design("a glTF file"),
            ));
        }
        None => {
            return Err(FormatError::new(
                file,
                "field format",
                format!("missing; a design file starts with \"format\": \"{FORMAT_NAME}\""),
            ));
        }
    }
    match obj.get("version").and_then(|v| v.as_u64()) {
        Some(v) if v as u32 == FORMAT_VERSION => {}
        Some(v) => {
            return Err(FormatError::new(
                file,
                "field version",
                format!("version {v} is not supported (this build reads version {FORMAT_VERSION})"),
            ));
        }
        None => {
            return Err(FormatError::new(
                file,
                "field version",
                "missing or not a whole number",
            ));
        }
    }
    // A control point is an object of named values: serde would also read an array by
    // position ([k, k2d, tau, alpha]), an order the file format does not promise.
    let cps = value
        .pointer("/primary/control_points")
        .and_then(|v| v.as_array());
    if let Some(i) = cps.and_then(|c| c.iter().position(|p| p.is_array())) {
        return Err(FormatError::new(
            file,
            format!("field primary.control_points[{i}]"),
            "is an array; a control point is an object: {\"k\": …, \"k2d\": …, \"tau\": …, \"alpha\": …}",
        ));
    }
    // From the text, not from `value`: a JSON object that names a field twice is parsed
    // into a map that keeps the last one, silently; the design's fields refuse it.
    let mut de = serde_json::Deserializer::from_str(text);
    let design: Design = serde_path_to_error::deserialize(&mut de).map_err(|e| {
        let path = e.path().to_string();
        let mut inner = e.into_inner().to_string();
        // serde_json's words for an array longer than its fixed size (a point of three
        // numbers, a crease of seven control points).
        if let Some(rest) = inner.strip_prefix("trailing characters") {
            inner = format!("has more elements than it takes{rest}");
        }
        // A field missing at the top level has the path ".": name the document instead.
        let at = if path == "." {
            "the design".to_string()
        } else {
            format!("field {path}")
        };
        FormatError::new(file, at, inner)
    })?;
    design
        .validate()
        .map_err(|e| FormatError::new(file, format!("field {}", e.field), e.reason))?;
    Ok(design)
}

/// Reads a design file.
pub fn read(path: &std::path::Path) -> Result<Design, FormatError> {
    let text = crate::read_text(path)?;
    from_str(&path.display().to_string(), &text)
}

/// Serialises a design, pretty-printed.
pub fn to_string(design: &Design) -> String {
    let mut s = serde_json::to_string_pretty(design).unwrap_or_default();
    s.push('\n');
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    /// An empty (or blank) file says so.
    #[test]
    fn an_empty_file_says_so() {
        for text in ["", "  \n"] {
            let e = from_str("d.json", text).unwrap_err();
            assert!(e.reason.starts_with("empty file"), "{e}");
        }
    }

    /// A file cut short inside an object names that object, not "(field ?)".
    /// Prose saved as .json is not JSON, and says so ("line 1 column 1: expected value").
    #[test]
    fn a_file_that_is_not_json_says_so() {
        for text in ["hello world\nsome notes", "# a comment"] {
            let e = from_str("prose.json", text).unwrap_err();
            assert_eq!(e.location, "", "{e}");
            assert!(
                e.reason.starts_with("not a design: this is not JSON"),
                "{e}"
            );
        }
        // An export says what it is, as under its own name.
        for (text, kind) in [("<svg>", "an SVG"), ("0\nSECTION\n", "a DXF file")] {
            let e = from_str("x.json", text).unwrap_err();
            assert_eq!(e.location, "", "{e}");
            assert!(
                e.reason.starts_with(&format!("this is {kind}"))
                    && e.reason.contains("which curvefold writes as an export"),
                "{e}"
            );
        }
        // JSON that starts otherwise keeps its own error (a bare number, NaN).
        let e = from_str("n.json", "12").unwrap_err();
        assert!(!e.reason.contains("this is not JSON"), "{e}");
    }

    #[test]
    fn a_truncated_file_names_the_object_it_stops_in() {
        let e = from_str(
            "d.json",
            r#"{"format": "curvefold-design", "version": 1, "sheet": {"width": 200"#,
        )
        .unwrap_err();
        assert_eq!(e.location, "line 1 column 67 (field sheet)", "{e}");
    }

    #[test]
    fn round_trips() {
        let d = Design::default();
        let back = from_str("x.json", &to_string(&d)).unwrap();
        assert_eq!(d, back);
    }

    /// A field given twice is refused (parsed into a map first, the last one was kept).
    #[test]
    fn a_field_given_twice_is_refused() {
        let text = to_string(&Design::default()).replacen(
            "\"width\": 200.0,",
            "\"width\": 200.0, \"width\": 100.0,",
            1,
        );
        assert!(text.contains("\"width\": 100.0"), "premise: {text}");
        let e = from_str("d.json", &text).unwrap_err();
        assert_eq!(e.location, "field sheet");
        assert!(e.to_string().contains("duplicate field `width`"), "{e}");
    }

    /// A value JSON cannot hold (NaN, 1e999) and an array longer than its fixed size name
    /// the field as well as the line.
    #[test]
    fn syntax_errors_and_long_arrays_name_the_field() {
        let text = to_string(&Design::default());
        let nan = text.replacen("\"alpha\": 0.5", "\"alpha\": NaN", 1);
        assert_ne!(nan, text, "premise");
        let e = from_str("d.json", &nan).unwrap_err();
        assert!(e.location.starts_with("line "), "{e}");
        assert!(
            e.location
                .contains("(field primary.control_points[0].alpha)"),
            "{e}"
        );
        // And why ("expected value" said nothing of it); Python's json.dump writes these.
        assert_eq!(
            e.reason,
            "NaN is not a number JSON can hold (its numbers are finite)"
        );
        for word in ["Infinity", "-Infinity"] {
            let t = text.replacen("\"length\": 195.0", &format!("\"length\": {word}"), 1);
            assert_ne!(t, text, "premise");
            let e = from_str("d.json", &t).unwrap_err();
            assert!(e.location.contains("(field primary.length)"), "{e}");
            assert!(
                e.reason.starts_with(&format!("{word} is not a number")),
                "{e}"
            );
        }
        let mut v: serde_json::Value = serde_json::from_str(&text).unwrap();
        v["primary"]["start"] = serde_json::json!([0.0, 0.0, 0.0]);
        let e = from_str("d.json", &v.to_string()).unwrap_err();
        assert_eq!(e.location, "field primary.start");
        assert!(
            e.to_string().contains("has more elements than it takes"),
            "{e}"
        );
    }

    #[test]
    fn errors_name_the_field() {
        let mut v: serde_json::Value =
            serde_json::from_str(&to_string(&Design::default())).unwrap();
        v["primary"]["control_points"][2]["alpha"] = serde_json::json!(9.0);
        let e = from_str("d.json", &v.to_string()).unwrap_err();
        assert_eq!(e.location, "field primary.control_points[2].alpha");
        let e = from_str(
            "d.json",
            "{\"format\": \"curvefold-design\", \"version\": 7}",
        )
        .unwrap_err();
        assert!(e.to_string().contains("version 7 is not supported"), "{e}");
        let e = from_str("d.json", "{\n\"format\": ").unwrap_err();
        assert!(e.location.starts_with("line 2"), "{e}");
        let e = from_str(
            "d.json",
            "{\"format\": \"curvefold-design\", \"version\": 1, \"sheet\": {\"width\": \"wide\"}}",
        )
        .unwrap_err();
        assert!(e.reason.contains("invalid type"), "{e}");
    }
}
