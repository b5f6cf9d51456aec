//! File operations: loading designs, exports, autosave and the clean-exit marker.

use anyhow::{Context as _, Result};
use curvefold_engine::{Design, Model};
use std::path::{Path, PathBuf};
use std::time::SystemTime;

/// Reads a design from a design JSON file, a FOLD file written by curvefold, the original
/// system's `P.txt`, or a folder of its files (`P.txt` and `bspline.txt`):
/// `curvefold_formats::read_design`.
pub fn load_design(path: &Path) -> Result<Design> {
    Ok(curvefold_formats::read_design(path)?)
}

/// [`load_design`] with the additional creases replaced by those of the original system's
/// `bspline.txt` at `creases`, when given (as `curvefold import P.txt bspline.txt`), and
/// the folding position T a FOLD export was written at, where the file says
/// (`curvefold_formats::read_design_and_fold`).
pub fn load_design_with(
    path: &Path,
    creases: Option<&Path>,
) -> Result<(Design, curvefold_formats::fold::WrittenAt)> {
    let (d, fold) = curvefold_formats::read_design_and_fold(path)?;
    Ok(match creases {
        Some(b) => (curvefold_formats::with_bspline(d, b)?, fold),
        None => (d, fold),
    })
}

/// Whether Save may write the design back to `path`, the file it was read from: only to a
/// `.json` design (a design read from a FOLD export, a P.txt, a folder of the original's
/// files, or a file of another extension whatever its content, is saved with Save As, so
/// the export or the original's files are never written over).
pub fn saves_back(path: &Path) -> bool {
    curvefold_formats::design_file(path) == Some(curvefold_formats::DesignFile::Json)
}

/// The folder and file stem a save dialog suggests for a document read from `from`: its
/// folder and stem; for the original system's `P.txt`, or a folder of its files, the
/// folder's name (`fig10d/P.txt` → `fig10d`); `design` with no file.
pub fn suggested_name(from: Option<&Path>) -> (Option<PathBuf>, String) {
    let Some(p) = from else {
        return (None, "design".into());
    };
    let name = |q: &Path| q.file_name().map(|n| n.to_string_lossy().into_owned());
    let is_p_txt = p
        .file_name()
        .is_some_and(|n| n.eq_ignore_ascii_case("P.txt"));
    let (dir, stem) = if p.is_dir() {
        (p.parent(), name(p))
    } else if is_p_txt {
        let dir = p.parent();
        (dir, dir.and_then(name))
    } else {
        (
            p.parent(),
            p.file_stem().map(|s| s.to_string_lossy().into_owned()),
        )
    };
    let dir = dir
        .filter(|d| !d.as_os_str().is_empty())
        .map(Path::to_path_buf);
    (
        dir,
        stem.filter(|s| !s.is_empty())
            .unwrap_or_else(|| "design".into()),
    )
}

pub use curvefold_formats::original::OriginalFile;

/// What the original system's text file at `path` holds
/// (`curvefold_formats::original::original_kind`).
pub fn original_kind(path: &Path) -> Result<OriginalFile, curvefold_formats::FormatError> {
    let text = curvefold_formats::read_text(path)?;
    curvefold_formats::original::original_kind(&path.display().to_string(), &text)
}

/// Writes a design as JSON, atomically.
pub fn save_design(path: &Path, design: &Design) -> Result<()> {
    let text = curvefold_formats::design_json::to_string(design);
    curvefold_formats::write_atomic(path, text.as_bytes())
        .with_context(|| format!("cannot write {}", path.display()))
}

/// The export formats: [`curvefold_formats::export::Format`], shared with the CLI's
/// `export` (extensions, names, what each writes).
pub use curvefold_formats::export::Format as ExportKind;

/// The Export menu's items.
pub trait ExportItem {
    /// Menu label ("SVG crease pattern…"). The PNG is the render of `curvefold render
    /// --view both` (the window's screenshot is an item of its own).
    fn label(self) -> &'static str;
}

impl ExportItem for ExportKind {
    fn label(self) -> &'static str {
        match self {
            ExportKind::Fold => "FOLD…",
            ExportKind::Svg => "SVG crease pattern…",
            ExportKind::Dxf => "DXF crease pattern…",
            ExportKind::Obj => "OBJ mesh…",
            ExportKind::Stl => "STL mesh…",
            ExportKind::Gltf => "glTF mesh…",
            ExportKind::Png => "PNG picture (crease pattern and folded form)…",
        }
    }
}

/// Options of the crease-pattern exports (SVG, DXF), as the CLI's `--no-rulings` and
/// `--dash`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ExportOptions {
    /// Write the rulings (SVG and DXF); off, a laser cutter gets only what it cuts and
    /// scores.
    pub rulings: bool,
    /// SVG: dashed creases ([`DASH`]): valleys dashed, mountains dash-dot, told apart in
    /// black and white.
    pub dashed: bool,
    /// Paper thickness, mm (as the CLI's `--thickness`): 0 writes the sheet as a surface;
    /// more writes OBJ, STL and glTF as a closed solid this thick
    /// (`curvefold_formats::mesh::solid`).
    pub thickness_mm: f64,
    /// SVG: line width, mm (as the CLI's `--stroke`).
    pub stroke_mm: f64,
}

impl Default for ExportOptions {
    fn default() -> Self {
        Self {
            rulings: true,
            dashed: false,
            thickness_mm: 0.0,
            stroke_mm: curvefold_formats::export::ExportOptions::default().stroke_mm,
        }
    }
}

/// Dash and gap of [`ExportOptions::dashed`], mm (as the CLI's `--dash 3,2`).
pub const DASH: (f64, f64) = (3.0, 2.0);

impl ExportOptions {
    /// The options as the exports take them.
    pub fn formats(&self) -> curvefold_formats::export::ExportOptions {
        curvefold_formats::export::ExportOptions {
            rulings: self.rulings,
            dash: self.dashed.then_some(DASH),
            thickness_mm: self.thickness_mm,
            stroke_mm: self.stroke_mm,
        }
    }
}

/// Writes a model export (PNG: the pattern and the folded form side by side, as
/// `curvefold export` writes it); returns what the file's notes
/// say (a thick solid that is not closed, …) and, as the CLI's `export` does, why the
/// model's position is not a valid folded form where it is not (the sheet is then written
/// torn or crossing itself: the GUI said nothing).
pub fn export(
    kind: ExportKind,
    path: &Path,
    design: &Design,
    model: &Model,
    options: &ExportOptions,
) -> Result<Vec<String>> {
    let exported = curvefold_formats::export::to_bytes(kind, design, model, &options.formats())?;
    curvefold_formats::write_atomic(path, &exported.bytes)
        .with_context(|| format!("cannot write {}", path.display()))?;
    let mut notes = Vec::new();
    if let Err(limit) = curvefold_engine::motion::validate(model, model.fold) {
        notes.push(format!("{NOT_VALID_EXPORT}: {}", limit.describe()));
    }
    notes.extend(exported.notes);
    Ok(notes)
}

/// How an export's message begins its note where the model is not a valid folded form.
pub const NOT_VALID_EXPORT: &str = "the exported position is not a valid folded form (the sheet is written torn or crossing itself)";

/// The path recorded in `file` by [`Autosave::write`] (`None` for none, or an unreadable
/// record).
fn recorded_path(file: &Path) -> Option<PathBuf> {
    let text = String::from_utf8(std::fs::read(file).ok()?).ok()?;
    (!text.is_empty()).then(|| PathBuf::from(text))
}

/// Saves an RGBA screenshot as PNG.
pub fn save_png(path: &Path, image: &egui::ColorImage) -> Result<()> {
    let [w, h] = image.size;
    let bytes: Vec<u8> = image.pixels.iter().flat_map(|c| c.to_array()).collect();
    let img = image::RgbaImage::from_raw(w as u32, h as u32, bytes)
        .context("screenshot has an inconsistent size")?;
    let mut png = Vec::new();
    img.write_to(&mut std::io::Cursor::new(&mut png), image::ImageFormat::Png)
        .context("cannot encode the PNG")?;
    curvefold_formats::write_atomic(path, &png)
        .with_context(|| format!("cannot write {}", path.display()))
}

/// Where autosaves live: `$XDG_STATE_HOME/curvefold`, else `~/.local/state/curvefold`.
pub fn state_dir() -> Option<PathBuf> {
    if let Some(d) = std::env::var_os("XDG_STATE_HOME").filter(|d| !d.is_empty()) {
        return Some(PathBuf::from(d).join("curvefold"));
    }
    std::env::var_os("HOME")
        .filter(|d| !d.is_empty())
        .map(|h| PathBuf::from(h).join(".local/state/curvefold"))
}

/// Autosave file and clean-exit marker in a state directory, in one of its slots: each
/// running app holds a slot of its own ([`Autosave::claim`]), so that two windows neither
/// overwrite each other's autosave nor offer a live window's work for recovery.
#[derive(Clone, Debug)]
pub struct Autosave {
    /// The directory.
    pub dir: PathBuf,
    /// The slot: 0 for the first app running (its files have the plain names), 1, 2, … for
    /// more at the same time.
    pub slot: usize,
}

/// Slots tried for apps running at the same time.
const SLOTS: usize = 16;

impl Autosave {
    /// Slot 0 of `dir` (without holding it).
    pub fn new(dir: PathBuf) -> Self {
        Self { dir, slot: 0 }
    }

    /// The first slot of `dir` that no running app holds, and its lock (held while the file
    /// stays open: the operating system releases it when the app ends, even in a crash).
    /// Slot 0 without a lock where the directory cannot hold lock files.
    pub fn claim(dir: PathBuf) -> (Self, Option<std::fs::File>) {
        if std::fs::create_dir_all(&dir).is_ok() {
            for slot in 0..SLOTS {
                match Self::lock(&dir, slot) {
                    Ok(Some(f)) => return (Self { dir, slot }, Some(f)),
                    Ok(None) => {}
                    Err(_) => break,
                }
            }
        }
        (Self::new(dir), None)
    }

    /// Slot `slot` of `dir` and its lock, if no running app holds it (a window started to
    /// recover that slot's work: [`Autosave::orphans`]); else [`Autosave::claim`]'s slot.
    pub fn claim_slot(dir: PathBuf, slot: usize) -> (Self, Option<std::fs::File>) {
        if slot < SLOTS
            && std::fs::create_dir_all(&dir).is_ok()
            && let Ok(Some(f)) = Self::lock(&dir, slot)
        {
            return (Self { dir, slot }, Some(f));
        }
        Self::claim(dir)
    }

    /// The lock of slot `slot` of `dir` if no running app holds it (`Ok(None)` if one does).
    fn lock(dir: &Path, slot: usize) -> std::io::Result<Option<std::fs::File>> {
        let f = std::fs::OpenOptions::new()
            .create(true)
            .truncate(false)
            .write(true)
            .open(dir.join(format!("slot-{slot}.lock")))?;
        Ok(f.try_lock().is_ok().then_some(f))
    }

    /// The other slots of this directory whose app is not running (no lock held) and whose
    /// autosave is newer than their last clean exit: work of other windows that did not
    /// close cleanly (after a crash with two windows open, restarting one offered only its
    /// own slot's work, and the other's waited unseen until a second window was started).
    /// Each with its lock, held until it is dealt with: a window started meanwhile takes
    /// another slot, and does not offer the same work as its own.
    pub fn orphans(&self) -> Vec<(Autosave, std::fs::File)> {
        (0..SLOTS)
            .filter(|&slot| slot != self.slot)
            .map(|slot| Autosave {
                dir: self.dir.clone(),
                slot,
            })
            // A slot without an autosave gets no lock file made for it.
            .filter(|a| a.recoverable().is_some())
            .filter_map(|a| match Self::lock(&a.dir, a.slot) {
                Ok(Some(lock)) => Some((a, lock)),
                _ => None,
            })
            .collect()
    }

    fn name(&self, stem: &str, ext: &str) -> PathBuf {
        match self.slot {
            0 => self.dir.join(format!("{stem}{ext}")),
            k => self.dir.join(format!("{stem}-{k}{ext}")),
        }
    }

    /// The autosave file.
    pub fn file(&self) -> PathBuf {
        self.name("autosave", ".json")
    }

    /// The marker touched on every clean exit and every save.
    pub fn marker(&self) -> PathBuf {
        self.name("clean-exit", "")
    }

    /// The file beside the autosave naming the document it is the work of (the design JSON
    /// Save writes to), if it has one.
    pub fn document_file(&self) -> PathBuf {
        self.name("autosave", ".document")
    }

    /// The file beside the autosave naming the file an imported document (with no file of
    /// its own) was read from: a FOLD export or the original system's files.
    pub fn source_file(&self) -> PathBuf {
        self.name("autosave", ".source")
    }

    /// Writes the design to the autosave file (atomically), and beside it the path of the
    /// document it is the work of (`document`: the file Save writes to), so that recovered
    /// work is saved back to its file, or else of the file it was imported from (`source`),
    /// so that it is recovered under that name (it came back "untitled").
    pub fn write(
        &self,
        design: &Design,
        document: Option<&Path>,
        source: Option<&Path>,
    ) -> Result<()> {
        std::fs::create_dir_all(&self.dir)
            .with_context(|| format!("cannot create {}", self.dir.display()))?;
        let source = if document.is_some() { None } else { source };
        for (side, path) in [
            (self.document_file(), document),
            (self.source_file(), source),
        ] {
            match path {
                // Absolute: the app may be started again from another folder.
                Some(p) => {
                    let p = std::path::absolute(p).unwrap_or_else(|_| p.to_path_buf());
                    curvefold_formats::write_atomic(&side, p.as_os_str().as_encoded_bytes())
                        .with_context(|| format!("cannot write {}", side.display()))?
                }
                None => {
                    let _ = std::fs::remove_file(&side);
                }
            }
        }
        save_design(&self.file(), design)
    }

    /// The file the autosave's imported document was read from, as [`Autosave::write`]
    /// recorded it (`None` where it has a document, or none was recorded).
    pub fn source(&self) -> Option<PathBuf> {
        recorded_path(&self.source_file())
    }

    /// The document the autosave is the work of, as [`Autosave::write`] recorded it (`None`
    /// for untitled work, or an unreadable record).
    pub fn document(&self) -> Option<PathBuf> {
        recorded_path(&self.document_file())
    }

    /// Records a clean exit.
    pub fn mark_clean_exit(&self) -> Result<()> {
        std::fs::create_dir_all(&self.dir)
            .with_context(|| format!("cannot create {}", self.dir.display()))?;
        curvefold_formats::write_atomic(&self.marker(), b"clean exit\n")
            .with_context(|| format!("cannot write {}", self.marker().display()))
    }

    /// The autosave file if it is newer than the last clean exit.
    pub fn recoverable(&self) -> Option<PathBuf> {
        let file = self.file();
        let saved = mtime(&file)?;
        match mtime(&self.marker()) {
            Some(clean) if clean >= saved => None,
            _ => Some(file),
        }
    }
}

fn mtime(p: &Path) -> Option<SystemTime> {
    std::fs::metadata(p).and_then(|m| m.modified()).ok()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn save_as_suggests_the_opened_files_name() {
        let tmp = std::env::temp_dir();
        let dir = tmp.join(format!("cf-suggest-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("dir");
        let cases = [
            (None, (None, "design")),
            (Some(Path::new("/a/b/model.fold")), (Some("/a/b"), "model")),
            (
                Some(Path::new("/a/fig10d/P.txt")),
                (Some("/a/fig10d"), "fig10d"),
            ),
            (Some(Path::new("d.json")), (None, "d")),
        ];
        for (from, (want_dir, want_stem)) in cases {
            let got = suggested_name(from);
            assert_eq!(
                got,
                (want_dir.map(PathBuf::from), want_stem.to_string()),
                "{from:?}"
            );
        }
        let (d, stem) = suggested_name(Some(&dir));
        assert_eq!(d.as_deref(), Some(tmp.as_path()));
        assert_eq!(stem, dir.file_name().unwrap().to_string_lossy());
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn autosave_recovery_follows_the_clean_exit_marker() {
        let dir = std::env::temp_dir().join(format!("cf-gui-files-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        let a = Autosave::new(dir.clone());
        assert!(a.recoverable().is_none(), "nothing saved yet");
        a.write(&Design::default(), None, None).expect("write");
        assert_eq!(a.recoverable(), Some(a.file()));
        a.mark_clean_exit().expect("marker");
        assert!(a.recoverable().is_none());
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn exports_write_files() {
        let dir = std::env::temp_dir().join(format!("cf-gui-export-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("dir");
        let d = crate::state::default_design();
        let m = curvefold_engine::build(&d, 0.3).expect("model");
        for kind in ExportKind::ALL {
            let p = dir.join(format!("x.{}", kind.extension()));
            export(kind, &p, &d, &m, &ExportOptions::default()).expect("export");
            assert!(std::fs::metadata(&p).expect("file").len() > 100);
        }
        // The PNG is a picture of the model, not of the window.
        let png = std::fs::read(dir.join("x.png")).expect("png");
        assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
        let img = image::load_from_memory(&png).expect("decodes");
        assert_eq!(img.width(), 1600);
        let img = egui::ColorImage::new([4, 3], vec![egui::Color32::RED; 12]);
        save_png(&dir.join("x.png"), &img).expect("png");
        let back = image::open(dir.join("x.png")).expect("decode").to_rgba8();
        assert_eq!(back.dimensions(), (4, 3));
        let _ = std::fs::remove_dir_all(&dir);
    }

    /// The autosave's document is recorded absolute (a relative one, as typed, made Save
    /// after a recovery started elsewhere write a new file in that folder).
    #[test]
    fn the_autosave_records_its_document_as_an_absolute_path() {
        let dir = std::env::temp_dir().join(format!("cf-autosave-doc-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        let a = Autosave::new(dir.clone());
        // A document opened by a relative path (the app started in its folder): the record
        // must not depend on the folder the next start is made in.
        a.write(&Design::default(), Some(Path::new("work.json")), None)
            .expect("write");
        let doc = a.document().expect("recorded");
        assert!(doc.is_absolute(), "{}", doc.display());
        assert_eq!(doc, std::env::current_dir().unwrap().join("work.json"));
        a.write(&Design::default(), None, None).expect("write");
        assert_eq!(a.document(), None, "untitled work records no document");
        let _ = std::fs::remove_dir_all(&dir);
    }

    /// Two apps at once take two slots (the second does not write over the first's autosave
    /// nor see it as recoverable); a slot is free again once its app is gone.
    #[test]
    fn running_apps_take_slots_of_their_own() {
        let dir = std::env::temp_dir().join(format!("cf-gui-slots-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        let (a, lock_a) = Autosave::claim(dir.clone());
        let (b, lock_b) = Autosave::claim(dir.clone());
        assert!(lock_a.is_some() && lock_b.is_some());
        assert_eq!((a.slot, b.slot), (0, 1));
        assert_ne!(a.file(), b.file());
        assert_ne!(a.marker(), b.marker());
        a.write(&Design::default(), None, None).expect("write");
        assert!(b.recoverable().is_none(), "not the other app's work");
        drop(lock_a);
        let (c, _lock_c) = Autosave::claim(dir.clone());
        assert_eq!(c.slot, 0, "free again");
        assert_eq!(c.recoverable(), Some(a.file()));
        drop(lock_b);
        let _ = std::fs::remove_dir_all(&dir);
    }
}
