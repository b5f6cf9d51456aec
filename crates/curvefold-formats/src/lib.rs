//! # curvefold-formats
//!
//! Reading and writing curvefold's files: the design document (JSON), the original
//! system's `P.txt` / `bspline.txt`, and the exports (FOLD 1.2, SVG, DXF, OBJ, STL, glTF). Every reader
//! reports a bad file as one [`FormatError`] naming the file, the line or field, and the
//! reason; nothing here panics on input. Every writer writes atomically ([`write_atomic`]).

#![warn(missing_docs)]

pub mod design_json;
pub mod dxf;
pub mod export;
pub mod fold;
pub mod gltf;
pub mod mesh;
pub mod original;
pub mod render;
pub mod svg;

use curvefold_engine::bspline::BSpline;
use curvefold_engine::{DVec2, Design, Model};
use std::path::{Path, PathBuf};

/// Largest input file any reader accepts, bytes (64 MiB).
pub const MAX_INPUT_BYTES: u64 = 64 << 20;

/// A bad input: which file, where in it, and why.
#[derive(Clone, Debug, PartialEq)]
pub struct FormatError {
    /// The file (or `-` / a label when not read from a file).
    pub file: String,
    /// Where: `line 3`, `field primary.length`, … (empty when the whole file is at fault).
    pub location: String,
    /// Why.
    pub reason: String,
}

impl FormatError {
    /// A new error.
    pub fn new(
        file: impl Into<String>,
        location: impl Into<String>,
        reason: impl Into<String>,
    ) -> Self {
        Self {
            file: file.into(),
            location: location.into(),
            reason: reason.into(),
        }
    }
}

impl std::fmt::Display for FormatError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        if self.location.is_empty() {
            write!(f, "{}: {}", self.file, self.reason)
        } else {
            write!(f, "{}: {}: {}", self.file, self.location, self.reason)
        }
    }
}

impl std::error::Error for FormatError {}

/// Reads a text file with the size limit, as one error line on failure. The file is read
/// once, and at most [`MAX_INPUT_BYTES`] + 1 bytes of it (a pipe or a device reports no
/// size); a leading UTF-8 byte order mark (as some editors write) is dropped.
pub fn read_text(path: &Path) -> Result<String, FormatError> {
    use std::io::Read as _;
    let name = path.display().to_string();
    let err = |e: std::io::Error| FormatError::new(&name, "", e.to_string());
    let meta = std::fs::metadata(path).map_err(err)?;
    if meta.len() > MAX_INPUT_BYTES {
        return Err(FormatError::new(
            &name,
            "",
            format!(
                "file is {} bytes, larger than the {MAX_INPUT_BYTES} byte limit",
                meta.len()
            ),
        ));
    }
    let mut bytes = Vec::with_capacity(meta.len() as usize);
    std::fs::File::open(path)
        .and_then(|f| f.take(MAX_INPUT_BYTES + 1).read_to_end(&mut bytes))
        .map_err(err)?;
    if bytes.len() as u64 > MAX_INPUT_BYTES {
        return Err(FormatError::new(
            &name,
            "",
            format!("more than the {MAX_INPUT_BYTES} byte limit"),
        ));
    }
    let text = String::from_utf8(bytes).map_err(|e| {
        // A binary STL (an 80-byte header, a triangle count, 50 bytes a triangle): one of
        // curvefold's exports opened as a design.
        let b = e.as_bytes();
        let triangles = b
            .get(80..84)
            .map(|c| u32::from_le_bytes([c[0], c[1], c[2], c[3]]) as usize);
        if triangles.is_some_and(|n| b.len() == 84 + 50 * n) {
            return FormatError::new(&name, "", not_a_design("a binary STL file"));
        }
        if b.starts_with(b"\x89PNG\r\n\x1a\n") {
            return FormatError::new(&name, "", not_a_design("a PNG image"));
        }
        FormatError::new(
            &name,
            "",
            format!("not UTF-8 text (byte {})", e.utf8_error().valid_up_to()),
        )
    })?;
    Ok(match text.strip_prefix('\u{feff}') {
        Some(rest) => rest.to_string(),
        None => text,
    })
}

/// Which of the files curvefold exports (and does not read back as a design) `text` is,
/// from its first lines: an SVG (or other XML), a DXF, an ASCII STL or an OBJ.
pub(crate) fn export_kind_of_text(text: &str) -> Option<&'static str> {
    let mut lines = text.lines().map(str::trim).filter(|l| !l.is_empty());
    let first = lines.next()?;
    if first.starts_with('<') {
        return Some("an SVG (XML) file");
    }
    if first == "0" && lines.next() == Some("SECTION") {
        return Some("a DXF file");
    }
    if first.starts_with("solid") {
        return Some("an STL file");
    }
    let starts = |p: &str| text.lines().any(|l| l.trim_start().starts_with(p));
    if starts("v ") && starts("f ") {
        return Some("an OBJ file");
    }
    None
}

/// The reason given for an export (`kind`: "an SVG file", …) opened as a design.
pub(crate) fn not_a_design(kind: &str) -> String {
    format!(
        "this is {kind}, which curvefold writes as an export and does not read back: open the design (.json), a FOLD file curvefold wrote, or the original system's P.txt / bspline.txt"
    )
}

/// serde_json's message for `e` without its " at line L column C" (the caller names the
/// place in [`FormatError::location`]).
pub(crate) fn json_reason(e: &serde_json::Error, text: &str) -> String {
    if let Some(word) = non_finite_at(text, e.line(), e.column()) {
        // ("expected value" said nothing of why: Python's json.dump writes NaN.)
        return format!("{word} is not a number JSON can hold (its numbers are finite)");
    }
    let full = e.to_string();
    let place = format!(" at line {} column {}", e.line(), e.column());
    match full.strip_suffix(&place) {
        Some(reason) => reason.to_string(),
        None => full,
    }
}

/// The word of `text` at `line` and `column` (1-based, in bytes, as serde_json counts) where
/// it is one of the non-finite numbers some writers put in JSON (NaN, Infinity, -Infinity,
/// …). (The word is ASCII: scanning bytes finds it whatever precedes it on the line.)
fn non_finite_at(text: &str, line: usize, column: usize) -> Option<String> {
    let l = text.lines().nth(line.checked_sub(1)?)?.as_bytes();
    let in_word = |c: u8| c.is_ascii_alphanumeric() || matches!(c, b'-' | b'+' | b'.');
    // serde_json's column is at or just after the word's first byte.
    let at = [column.checked_sub(1)?, column]
        .into_iter()
        .find(|&i| i >= 1 && l.get(i - 1).is_some_and(|&c| in_word(c)))?
        - 1;
    let start = (0..=at).rev().take_while(|&i| in_word(l[i])).last()?;
    let end = (at..l.len()).take_while(|&i| in_word(l[i])).last()? + 1;
    let word = std::str::from_utf8(&l[start..end]).ok()?;
    let bare = word.trim_start_matches(['-', '+']).to_ascii_lowercase();
    matches!(bare.as_str(), "nan" | "infinity" | "inf").then(|| word.to_string())
}

/// The sheet's flat outline after its trims (`curvefold_engine::trim::outline`): what a
/// cutter cuts, made from the design, not from the model's boundary edges (where the model's
/// faces leave part of the sheet uncovered, as fig12's L2 does, those edges miss a corner;
/// where the mesh tears they run twice). `None` where a trim cuts the part the others keep
/// into several pieces (see there): the SVG and DXF cut layers then fall back to the
/// model's boundary edges.
pub fn cut_outline(design: &Design, model: &Model) -> Option<Vec<DVec2>> {
    let p = &model.primary.points_2d;
    let keep = *p.get(p.len() / 2)?;
    let trims: Vec<BSpline> = design
        .trims
        .iter()
        .map(|t| BSpline::new(t.control_points.map(DVec2::from)))
        .collect();
    curvefold_engine::trim::outline(&model.sheet, &trims, keep)
        .ok()
        .flatten()
}

/// The note that the model's faces leave part of the sheet uncovered, when they leave more
/// than 0.1 % of it (as the GUI warns; a trim's cut follows its curve by chords, which
/// leaves a few mm²), naming the area in mm².
pub fn gap_note(design: &Design, model: &Model) -> Option<String> {
    let sheet = design.sheet.width * design.sheet.height;
    // (Not measured where rulings cross nearly everywhere: the notes say they cross.)
    let gap = curvefold_engine::metrics::uncovered_area(model)?;
    (gap > 1e-3 * sheet).then(|| {
        format!(
            "the model's faces leave {gap:.1} mm² of the sheet uncovered (a hole where rulings cross): the folded form has no surface there; the cut outline (SVG, DXF) is the whole sheet minus its trims"
        )
    })
}

/// With two or more trims that cannot be intersected (a trim cuts the part the others keep
/// into several pieces), where the cut layer falls back to the model's boundary edges
/// ([`cut_outline`]) and the uncovered area is not measured (the kept region's area is not
/// either): the note that the faces leave a hole, from the boundary edges that lie neither
/// on the sheet's edge nor on a trim curve (within 1e-6 mm), with their length.
pub fn hole_note(design: &Design, model: &Model) -> Option<String> {
    use curvefold_engine::model::EdgeKind;
    if design.trims.len() < 2 || model.kept_area_of_outline {
        return None;
    }
    let p = &model.primary.points_2d;
    let keep = *p.get(p.len() / 2)?;
    let lines: Vec<Vec<DVec2>> = (design.trims.iter())
        .filter_map(|t| {
            let curve = BSpline::new(t.control_points.map(DVec2::from));
            curvefold_engine::trim::kept_region(&curve, &model.sheet, keep)
                .ok()
                .map(|(_, line)| line)
        })
        .collect();
    let (w, h) = (model.sheet.w, model.sheet.h);
    let tol = 1e-6;
    let on_edge = |q: DVec2| {
        q.x.abs() < tol || q.y.abs() < tol || (q.x - w).abs() < tol || (q.y - h).abs() < tol
    };
    let on_trim = |q: DVec2, l: &[DVec2]| {
        (l.windows(2)).any(|s| curvefold_engine::trim::segment_distance(q, s[0], s[1]) < tol)
    };
    let v = &model.vertices_2d;
    // A boundary edge belongs to the outline if it runs along the sheet's edge, or cuts a
    // face along a trim (a chord: both ends on that trim's curve, or one on it and one on
    // the sheet's edge where the trim leaves the sheet).
    let inside: f64 = (model.edges.iter())
        .filter(|e| e.kind == EdgeKind::Boundary)
        .filter_map(|e| {
            let (a, b) = (v[e.v[0] as usize], v[e.v[1] as usize]);
            let along_edge = on_edge(0.5 * (a + b));
            let cut = lines.iter().any(|l| {
                (on_trim(a, l) || on_edge(a))
                    && (on_trim(b, l) || on_edge(b))
                    && (on_trim(a, l) || on_trim(b, l))
            });
            (!along_edge && !cut).then(|| (b - a).length())
        })
        .sum();
    (inside > 1e-3).then(|| {
        format!(
            "the model's faces leave a hole in the sheet (boundary edges {inside:.1} mm long inside it): the folded form has no surface there; with two or more trims the cut outline (SVG, DXF) follows the faces"
        )
    })
}

/// What is wrong with `model` as a folded form, one note each (empty for a valid one): why
/// it is not valid (`curvefold_engine::motion::validate`: rulings cross, a tear, an open
/// far side, no folded form, the sheet passing through itself) and a sheet its faces
/// leave uncovered ([`gap_note`]). The FOLD export's `curvefold:notes`.
pub fn model_notes(design: &Design, model: &Model) -> Vec<String> {
    let mut notes = Vec::new();
    if let Err(l) = curvefold_engine::motion::validate(model, model.fold) {
        notes.push(format!("not a valid folded form: {}", l.describe()));
    }
    notes.extend(gap_note(design, model));
    notes.extend(hole_note(design, model));
    notes
}

/// Reads a design from a file: a folder as the original system's sample folders are laid
/// out (its `P.txt`, with the additional creases of its `bspline.txt` when there is one);
/// by the extension `.json` the design JSON, `.fold` a FOLD file written by curvefold (its
/// `curvefold:design`), `.txt` the original system's `P.txt` (the primary crease only;
/// [`with_bspline`] adds its `bspline.txt`) unless it holds JSON; a file with any other
/// extension, or none, by its content ([`design_file_of_text`]). The file is read once (it may be a pipe).
pub fn read_design(path: &Path) -> Result<Design, FormatError> {
    read_design_and_fold(path).map(|(d, _)| d)
}

/// [`read_design`], with where the file says its model was folded (a FOLD export's
/// `curvefold:fold`, or an animation's frames' positions; [`fold::WrittenAt::Nowhere`] for
/// a design JSON and the original system's files, which hold a design only).
pub fn read_design_and_fold(path: &Path) -> Result<(Design, fold::WrittenAt), FormatError> {
    let name = path.display().to_string();
    match design_file(path) {
        Some(DesignFile::Folder) => {
            read_original_folder(path).map(|d| (d, fold::WrittenAt::Nowhere))
        }
        // A `.txt` is a P.txt unless it holds JSON (a design or FOLD file saved under
        // another name): no P.txt starts with `{` or `[`.
        Some(DesignFile::PTxt) | None => {
            let text = read_text(path)?;
            read_design_text(design_file_of_text(&text), &name, &text)
        }
        Some(kind) => read_design_text(kind, &name, &read_text(path)?),
    }
}

/// A design from the text of a file of kind `kind` (not a folder) named `name`, with the
/// folding position it was written at where it says ([`read_design_and_fold`]).
fn read_design_text(
    kind: DesignFile,
    name: &str,
    text: &str,
) -> Result<(Design, fold::WrittenAt), FormatError> {
    let design = match kind {
        DesignFile::Fold => return fold::design_and_fold_from_str(name, text),
        DesignFile::PTxt => original::parse_p_txt(name, text).map_err(|e| {
            if let Some(kind) = export_kind_of_text(text) {
                // ("line 1: file type "<svg" is not a number" said nothing of what it is.)
                FormatError::new(name, "", not_a_design(kind))
            } else if original::parse_bspline_txt(name, text).is_ok() {
                FormatError::new(
                    name,
                    "",
                    "this is the original system's bspline.txt (additional creases), not a design: it needs its P.txt (`curvefold import P.txt bspline.txt -o design.json`, or give the folder holding both)",
                )
            } else if original::first_token(text).is_some_and(|w| w.parse::<f64>().is_err()) {
                // Prose, or any other file that is not a P.txt at all: ("line 1: file type
                // "hello" is not a number" read as a P.txt that went wrong).
                FormatError::new(
                    name,
                    "",
                    "not a design: curvefold opens a design JSON (.json), a FOLD file it wrote (.fold), or the original system's P.txt, whose first line starts with its file type (10)",
                )
            } else {
                e
            }
        }),
        DesignFile::Json | DesignFile::Folder => design_json::from_str(name, text),
    };
    design.map(|d| (d, fold::WrittenAt::Nowhere))
}

/// What [`read_design`] reads a path as.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DesignFile {
    /// A design JSON.
    Json,
    /// A FOLD file written by curvefold.
    Fold,
    /// The original system's `P.txt`.
    PTxt,
    /// A folder holding the original system's `P.txt` and perhaps `bspline.txt`.
    Folder,
}

/// What [`read_design`] reads `path` as, from the path alone: a folder, or by the extension
/// `.json`, `.fold` or `.txt` (any case); `None` for a file that is read by its content.
pub fn design_file(path: &Path) -> Option<DesignFile> {
    if path.is_dir() {
        return Some(DesignFile::Folder);
    }
    let ext = path
        .extension()
        .map(|e| e.to_string_lossy().to_ascii_lowercase());
    match ext.as_deref() {
        Some("fold") => Some(DesignFile::Fold),
        Some("txt") => Some(DesignFile::PTxt),
        Some("json") => Some(DesignFile::Json),
        _ => None,
    }
}

/// What a design file of no known extension is, by its text: text that does not start with
/// `{` or `[` is a `P.txt` (the original system's files need not be named so), a JSON object
/// with a `file_spec` or a `curvefold:design` and no `format` is a FOLD file, anything else
/// a design JSON (whose reader then names what is wrong with it).
pub fn design_file_of_text(text: &str) -> DesignFile {
    if !text.trim_start().starts_with(['{', '[']) {
        return DesignFile::PTxt;
    }
    match serde_json::from_str::<serde_json::Value>(text) {
        Ok(v)
            if v.get("format").is_none()
                && (v.get("file_spec").is_some() || v.get("curvefold:design").is_some()) =>
        {
            DesignFile::Fold
        }
        _ => DesignFile::Json,
    }
}

/// A folder laid out as the original system's samples: its `P.txt`, with the creases of its
/// `bspline.txt` when there is one (names in any case: the original ran on Windows, whose
/// file names ignore it, so `p.txt` or `BSPLINE.TXT` may arrive).
fn read_original_folder(path: &Path) -> Result<Design, FormatError> {
    let Some(p) = file_named(path, "P.txt") else {
        return Err(FormatError::new(
            path.display().to_string(),
            "",
            "a folder must hold the original system's P.txt (and optionally bspline.txt)",
        ));
    };
    let design = original::parse_p_txt(&p.display().to_string(), &read_text(&p)?)?;
    match file_named(path, "bspline.txt") {
        Some(b) => with_bspline(design, &b),
        None => Ok(design),
    }
}

/// The file `name` in folder `dir`: exactly so named, or else the one file whose name
/// differs from it in case only (`None` where there is none, or several).
pub fn file_named(dir: &Path, name: &str) -> Option<std::path::PathBuf> {
    let exact = dir.join(name);
    if exact.is_file() {
        return Some(exact);
    }
    let mut found = std::fs::read_dir(dir)
        .ok()?
        .filter_map(|e| e.ok())
        .filter(|e| e.file_name().to_string_lossy().eq_ignore_ascii_case(name))
        .map(|e| e.path())
        .filter(|p| p.is_file());
    let first = found.next()?;
    found.next().is_none().then_some(first)
}

/// `design` with its additional creases replaced by those of the original system's
/// `bspline.txt` at `path` (ids `L1`, `L2`, … and `R1`, `R2`, …), checked against the
/// design's sheet and limits. On any error the file is named and nothing is changed.
///
/// A crease that is wrong is named with its line in the `bspline.txt` (not as a field of the
/// design, which the file does not have).
pub fn with_bspline(mut design: Design, path: &Path) -> Result<Design, FormatError> {
    let name = path.display().to_string();
    let creases = original::parse_bspline_txt_lines(&name, &read_text(path)?)?;
    design.creases = creases.iter().map(|(c, _)| c.clone()).collect();
    design.validate().map_err(|e| {
        original::crease_error(&name, &creases, &e.to_string())
            .unwrap_or_else(|| FormatError::new(&name, format!("field {}", e.field), e.reason))
    })?;
    Ok(design)
}

/// The original system's `bspline.txt` that [`read_design`] takes the additional creases of
/// a design at `path` from: a folder's `bspline.txt`, when it has one.
pub fn bspline_of(path: &Path) -> Option<PathBuf> {
    let b = path.join("bspline.txt");
    (path.is_dir() && b.is_file()).then_some(b)
}

/// An error about an additional crease (`message` as the engine words it: "creases[0]
/// (L1): reason" or "creases[0].control_points[2][1]: reason") of a design whose creases
/// were read from the `bspline.txt` at `bspline`, placed on that crease's line there. `None`
/// when the message is not about one of its creases or the file no longer reads.
pub fn bspline_error(bspline: &Path, message: &str) -> Option<FormatError> {
    let name = bspline.display().to_string();
    let creases = original::parse_bspline_txt_lines(&name, &read_text(bspline).ok()?).ok()?;
    original::crease_error(&name, &creases, message)
}

/// Writes `bytes` to `path` atomically: into a temporary file in the same folder, flushed
/// to disk, then renamed over `path`. An interrupted write leaves the old file intact.
///
/// A `path` that is a symbolic link is written through: the file it points to (followed
/// link by link, [`resolve_links`]) is replaced and the link is kept, the temporary file
/// being made in that file's folder. An existing file keeps its permissions (a file of mode
/// 600 stays 600; a new file gets the usual mode under the umask).
///
/// A `path` that is (or links to) something other than a regular file or a folder, a
/// named pipe or a device such as `/dev/stdout`, is written into as it is: renaming a
/// file over it would replace the pipe or the device with that file. (A file with other
/// hard links is replaced like any other: the other links keep the old content.)
pub fn write_atomic(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    stage(path, bytes)?.commit()
}

/// A file written by [`stage`] beside the one it replaces, not yet in its place:
/// [`Staged::commit`] renames it over that file; dropped uncommitted, it is removed and the
/// old file stays as it was.
#[derive(Debug)]
pub struct Staged {
    /// The temporary file and the file it replaces; `None` once committed (or where the
    /// bytes went straight into a pipe or a device).
    files: Option<(PathBuf, PathBuf)>,
}

impl Staged {
    /// Renames the staged file over the one it replaces.
    pub fn commit(mut self) -> std::io::Result<()> {
        match self.files.take() {
            Some((tmp, path)) => std::fs::rename(&tmp, &path).inspect_err(|_| {
                let _ = std::fs::remove_file(&tmp);
            }),
            None => Ok(()),
        }
    }
}

impl Drop for Staged {
    fn drop(&mut self) {
        if let Some((tmp, _)) = self.files.take() {
            let _ = std::fs::remove_file(tmp);
        }
    }
}

/// The first half of [`write_atomic`]: `bytes` written to a temporary file beside `path`
/// (the file a link at `path` reaches) and flushed to disk, for a caller that writes several
/// files and replaces them only once all are written (a folder of motion frames, where a
/// disk that filled up half-way left frames of two runs). A pipe or a device is written
/// into at once, as by [`write_atomic`].
pub fn stage(path: &Path, bytes: &[u8]) -> std::io::Result<Staged> {
    use std::io::Write;
    let path = resolve_links(path)?;
    // What is there now (followed through links, but `path` is resolved anyway).
    let meta = std::fs::metadata(&path).ok();
    if meta.as_ref().is_some_and(|m| m.is_dir()) {
        return Err(std::io::Error::new(
            std::io::ErrorKind::IsADirectory,
            "is a folder: name a file",
        ));
    }
    if meta.as_ref().is_some_and(|m| !m.is_file()) {
        let mut f = std::fs::OpenOptions::new().write(true).open(&path)?;
        f.write_all(bytes)?;
        f.flush()?;
        return Ok(Staged { files: None });
    }
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "out".into());
    // The permissions of the file replaced.
    let permissions = meta.map(|m| m.permissions());
    // A file made read-only (no write permission for anyone, or none for this user) is not
    // replaced, though the folder would let a rename do it. Opening it for writing, without
    // truncating, changes nothing in it.
    let denied = |p: &std::fs::Permissions| {
        p.readonly()
            || std::fs::OpenOptions::new()
                .write(true)
                .open(&path)
                .is_err_and(|e| e.kind() == std::io::ErrorKind::PermissionDenied)
    };
    if permissions.as_ref().is_some_and(denied) {
        return Err(std::io::Error::new(
            std::io::ErrorKind::PermissionDenied,
            "the file is read-only (or not writable by this user): it is left as it is",
        ));
    }
    // The process's own, and one per file staged (two stages of one file, as a batch
    // given `fold,fold`, took each other's).
    static STAGED: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(0);
    let nth = STAGED.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let tmp = dir.join(format!(".{name}.tmp-{}-{nth}", std::process::id()));
    let result = (|| {
        let mut f = create_temporary(&tmp, permissions.as_ref())?;
        f.write_all(bytes)?;
        if let Some(p) = &permissions {
            // Exactly the old mode: the umask may have taken bits off at creation.
            f.set_permissions(p.clone())?;
        }
        f.sync_all()
    })();
    if let Err(e) = result {
        let _ = std::fs::remove_file(&tmp);
        return Err(e);
    }
    Ok(Staged {
        files: Some((tmp, path)),
    })
}

/// The temporary file of [`write_atomic`], new (an old one of a crashed run with the same
/// process id is removed first; a link planted at its name is not followed). On unix it is
/// created with the mode of the file it replaces, so its content is never more readable
/// than the old file's.
fn create_temporary(
    tmp: &Path,
    permissions: Option<&std::fs::Permissions>,
) -> std::io::Result<std::fs::File> {
    let open = || {
        let mut o = std::fs::OpenOptions::new();
        o.write(true).create_new(true);
        #[cfg(unix)]
        if let Some(p) = permissions {
            use std::os::unix::fs::{OpenOptionsExt, PermissionsExt};
            o.mode(p.mode() & 0o7777);
        }
        #[cfg(not(unix))]
        let _ = permissions;
        o.open(tmp)
    };
    match open() {
        Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => {
            std::fs::remove_file(tmp)?;
            open()
        }
        r => r,
    }
}

/// `path` with every symbolic link at its end followed: the file a write to `path` reaches
/// (which need not exist yet: a dangling link gives its target). A relative link target is
/// taken from the link's folder. Links in the folders above are left as they are (a rename
/// within a linked folder is fine). More than 40 links in a row is an error, as for the
/// system (a loop).
pub fn resolve_links(path: &Path) -> std::io::Result<PathBuf> {
    let mut p = path.to_path_buf();
    for _ in 0..40 {
        match std::fs::symlink_metadata(&p) {
            Ok(m) if m.file_type().is_symlink() => {
                let target = std::fs::read_link(&p)?;
                p = match p.parent() {
                    Some(dir) if target.is_relative() => dir.join(target),
                    _ => target,
                };
            }
            _ => return Ok(p),
        }
    }
    Err(std::io::Error::other(format!(
        "{}: too many levels of symbolic links",
        path.display()
    )))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The non-finite word where serde_json stops, whatever precedes it on the line (its
    /// columns count bytes: "ττ" is four), and nothing for other words or out of range.
    #[test]
    fn non_finite_numbers_are_found_where_json_stops() {
        for (text, want) in [
            ("{\"x\": NaN}", Some("NaN")),
            ("{\"id\": \"ττ\", \"x\": -Infinity}", Some("-Infinity")),
            ("{\"x\": [1, inf]}", Some("inf")),
            ("{\"x\": tru}", None),
            ("{\"x\": 1.5e999}", None),
        ] {
            let e = serde_json::from_str::<serde_json::Value>(text).unwrap_err();
            let got = non_finite_at(text, e.line(), e.column());
            assert_eq!(got.as_deref(), want, "{text}: {e}");
        }
        assert_eq!(non_finite_at("NaN", 1, 0), None);
        assert_eq!(non_finite_at("NaN", 1, 99), None);
        assert_eq!(non_finite_at("NaN", 2, 1), None);
        assert_eq!(non_finite_at("", 0, 0), None);
    }

    #[test]
    fn a_file_without_a_known_extension_is_told_by_its_content() {
        let design = r#"{"format": "curvefold-design", "version": 1}"#;
        assert_eq!(design_file_of_text(design), DesignFile::Json);
        assert_eq!(design_file_of_text("  \n{ broken"), DesignFile::Json);
        let fold = r#"{"file_spec": 1.2, "curvefold:design": {"format": "curvefold-design"}}"#;
        assert_eq!(design_file_of_text(fold), DesignFile::Fold);
        assert_eq!(
            design_file_of_text("10 0 # file type, mode\n7\n"),
            DesignFile::PTxt
        );
        assert_eq!(design_file_of_text(""), DesignFile::PTxt);
        assert_eq!(design_file_of_text("[1, 2]"), DesignFile::Json);
    }

    #[test]
    fn text_is_read_once_within_the_limit_without_a_byte_order_mark() {
        let dir = std::env::temp_dir().join(format!("cf-read-text-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let p = dir.join("bom");
        std::fs::write(&p, "\u{feff}10 0\n").unwrap();
        assert_eq!(read_text(&p).unwrap(), "10 0\n");
        // A device reports no size: it is read up to the limit, not until memory runs out.
        let e = read_text(Path::new("/dev/zero")).unwrap_err();
        assert!(e.reason.contains("byte limit"), "{e}");
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn atomic_write_replaces_and_leaves_no_temporary() {
        let dir = std::env::temp_dir().join(format!("cf-atomic-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let p = dir.join("a.json");
        write_atomic(&p, b"one").unwrap();
        write_atomic(&p, b"two").unwrap();
        assert_eq!(std::fs::read(&p).unwrap(), b"two");
        let left: Vec<_> = std::fs::read_dir(&dir).unwrap().collect();
        assert_eq!(left.len(), 1);
        std::fs::remove_dir_all(&dir).unwrap();
    }

    const P_TXT: &str = "10 0\n2\n0.01 0.001 0.6 0.008\n0.01 0.002 0.5 0.0088\n";

    /// A bspline.txt given where a design is expected is named as such, with what to do.
    #[test]
    fn a_bspline_txt_as_the_design_is_told_to_need_its_p_txt() {
        let dir = std::env::temp_dir().join(format!("cf-bspline-design-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let b = dir.join("bspline.txt");
        std::fs::write(&b, "0 0\n").unwrap();
        let e = read_design(&b).unwrap_err();
        assert!(
            e.reason
                .contains("bspline.txt (additional creases), not a design")
                && e.reason.contains("import P.txt bspline.txt")
                && !e.reason.contains("file type"),
            "{e}"
        );
        // Without an extension (read by its content) too; a broken P.txt keeps its error.
        let c = dir.join("creases");
        std::fs::write(&c, "0 0\n").unwrap();
        assert!(
            read_design(&c)
                .unwrap_err()
                .reason
                .contains("needs its P.txt")
        );
        let p = dir.join("P.txt");
        std::fs::write(&p, "11 0\n").unwrap();
        assert!(read_design(&p).unwrap_err().reason.contains("file type 11"));
        std::fs::remove_dir_all(&dir).unwrap();
    }

    /// A crease of a bspline.txt that the design refuses is named by its line there (the
    /// file has no fields).
    #[test]
    fn a_bad_bspline_crease_is_named_by_its_line() {
        let dir = std::env::temp_dir().join(format!("cf-bspline-line-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let b = dir.join("bspline.txt");
        let text = "# creases\n0 1\n1 1 1\n1 2\n3 4\n-2e5 6\n7 8\n9 10\n11 12\n";
        std::fs::write(&b, text).unwrap();
        let d = original::parse_p_txt("P.txt", P_TXT).unwrap();
        let e = with_bspline(d, &b).unwrap_err();
        assert_eq!(e.file, b.display().to_string());
        assert_eq!(e.location, "line 6", "{e}");
        assert!(e.reason.starts_with("crease R1 control point 2 x: "), "{e}");
        // A build error of that crease, as the engine words it, lands on its header line.
        let e = bspline_error(&b, "creases[0] (R1): it meets 0 ruling(s)").unwrap();
        assert_eq!(
            e.to_string(),
            format!("{}: line 3: crease R1: it meets 0 ruling(s)", b.display())
        );
        assert_eq!(bspline_error(&b, "creases[1] (R2): x"), None);
        assert_eq!(bspline_error(&b, "trims[0]: x"), None);
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[cfg(unix)]
    #[test]
    fn atomic_write_goes_through_a_symbolic_link() {
        let dir = std::env::temp_dir().join(format!("cf-atomic-link-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(dir.join("real")).unwrap();
        let target = dir.join("real/design.json");
        std::fs::write(&target, "old").unwrap();
        // A relative link to a link to the file, in another folder than the file.
        let hop = dir.join("hop.json");
        std::os::unix::fs::symlink("real/design.json", &hop).unwrap();
        let link = dir.join("link.json");
        std::os::unix::fs::symlink(&hop, &link).unwrap();
        write_atomic(&link, b"new").unwrap();
        assert!(
            std::fs::symlink_metadata(&link)
                .unwrap()
                .file_type()
                .is_symlink()
        );
        assert!(
            std::fs::symlink_metadata(&hop)
                .unwrap()
                .file_type()
                .is_symlink()
        );
        assert_eq!(std::fs::read(&target).unwrap(), b"new");
        // No temporary left beside the link or the file.
        assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 3);
        assert_eq!(std::fs::read_dir(dir.join("real")).unwrap().count(), 1);
        // A dangling link: its target is created.
        let dangling = dir.join("dangling.json");
        std::os::unix::fs::symlink("real/new.json", &dangling).unwrap();
        write_atomic(&dangling, b"made").unwrap();
        assert_eq!(std::fs::read(dir.join("real/new.json")).unwrap(), b"made");
        assert!(
            std::fs::symlink_metadata(&dangling)
                .unwrap()
                .file_type()
                .is_symlink()
        );
        // A loop is an error, not a hang, and writes nothing.
        let (a, b) = (dir.join("a"), dir.join("b"));
        std::os::unix::fs::symlink(&b, &a).unwrap();
        std::os::unix::fs::symlink(&a, &b).unwrap();
        assert!(write_atomic(&a, b"x").is_err());
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[cfg(unix)]
    #[test]
    fn atomic_write_into_a_named_pipe_keeps_the_pipe() {
        use std::os::unix::fs::FileTypeExt;
        let dir = std::env::temp_dir().join(format!("cf-atomic-fifo-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        let fifo = dir.join("out.svg");
        let made = std::process::Command::new("mkfifo").arg(&fifo).status();
        if !made.is_ok_and(|s| s.success()) {
            eprintln!("skipped: no mkfifo here");
            return;
        }
        // Written through a link too, as `-o link.svg` with the link pointing at the pipe.
        let link = dir.join("link.svg");
        std::os::unix::fs::symlink(&fifo, &link).unwrap();
        let reader = {
            let fifo = fifo.clone();
            std::thread::spawn(move || std::fs::read(fifo).unwrap())
        };
        write_atomic(&link, b"<svg/>").unwrap();
        let kind = std::fs::symlink_metadata(&fifo).unwrap().file_type();
        assert!(kind.is_fifo(), "the pipe was replaced by a {kind:?}");
        assert_eq!(reader.join().unwrap(), b"<svg/>");
        // Nothing else made beside it (no temporary).
        assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 2);
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[cfg(unix)]
    #[test]
    fn atomic_write_keeps_the_permissions_of_the_file_it_replaces() {
        use std::os::unix::fs::PermissionsExt;
        let dir = std::env::temp_dir().join(format!("cf-atomic-mode-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        let mode = |p: &Path| std::fs::metadata(p).unwrap().permissions().mode() & 0o7777;
        for m in [0o600, 0o640, 0o666, 0o755] {
            let p = dir.join(format!("f{m:o}"));
            std::fs::write(&p, "old").unwrap();
            std::fs::set_permissions(&p, std::fs::Permissions::from_mode(m)).unwrap();
            write_atomic(&p, b"new").unwrap();
            assert_eq!(std::fs::read(&p).unwrap(), b"new");
            assert_eq!(mode(&p), m, "{}", p.display());
        }
        // Through a link, the file's mode is kept (not the link's).
        let link = dir.join("link");
        std::os::unix::fs::symlink(dir.join("f600"), &link).unwrap();
        write_atomic(&link, b"again").unwrap();
        assert_eq!(mode(&dir.join("f600")), 0o600);
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
