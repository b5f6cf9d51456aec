//! `curvefold`: the command-line tool. Every subcommand reads a design (or the original
//! system's files), builds the model with `curvefold-engine` and writes or prints a result.
//! Exit status 0 on success, 2 on bad input (one line on stderr: file, line or field,
//! reason), 1 on any other failure.

use anyhow::{Context, Result, bail};
use clap::{Args, Parser, Subcommand};
use curvefold_engine::DVec2;
use curvefold_engine::bspline::{BSpline, CONTROL_POINTS};
use curvefold_engine::design::{AdditionalCrease, Design, Trim};
use curvefold_engine::metrics::{Metrics, evaluate};
use curvefold_engine::{Model, build};
use curvefold_formats::export::{ExportOptions, Format};
use curvefold_formats::{FormatError, design_json, fold, gltf, mesh, write_atomic};
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

/// mimalloc: a model build makes many small allocations (see the workspace's Cargo.toml).
#[global_allocator]
static GLOBAL: mimalloc::MiMalloc = mimalloc::MiMalloc;

/// Whether the command writes its file to standard output (`-o -`): its report then goes
/// to standard error, so that what is piped on is the file alone.
static DATA_ON_STDOUT: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(false);

/// `println!` that never panics: a closed stdout (`curvefold … | head`) is not an error.
/// With `-o -` it prints to standard error ([`DATA_ON_STDOUT`]).
macro_rules! out {
    ($($t:tt)*) => {{
        use std::io::Write as _;
        if DATA_ON_STDOUT.load(std::sync::atomic::Ordering::Relaxed) {
            let _ = writeln!(std::io::stderr(), $($t)*);
        } else {
            let _ = writeln!(std::io::stdout(), $($t)*);
        }
    }};
}

/// `-` as an output path: standard output.
fn is_stdout(path: &Path) -> bool {
    path == Path::new("-")
}

/// How a written file is named in messages.
fn shown(path: &Path) -> std::borrow::Cow<'_, str> {
    if is_stdout(path) {
        "standard output".into()
    } else {
        path.to_string_lossy()
    }
}

#[derive(Parser)]
#[command(name = "curvefold", version, about = "Design curved-crease origami with several creases and simulate its folding", long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

/// A crease's or a trim's curve on the sheet (`crease`, `trim`), and how closely a fitted
/// one must follow its points.
#[derive(Args)]
struct CurveArgs {
    #[command(flatten)]
    given: CurveGiven,
    /// With --through: refuse the curve where the fit passes more than this far from one of
    /// the points, mm (a crease or a cut is one cubic B-spline of six control points, which
    /// cannot follow every wiggle; a note says how far it passes from 1 mm on).
    #[arg(
        long,
        value_name = "MM",
        default_value_t = 5.0,
        allow_hyphen_values = true
    )]
    max_miss: f64,
}

/// The curve itself: one of `--through` and `--control-points`.
#[derive(Args)]
#[group(id = "curve", required = true, multiple = false)]
struct CurveGiven {
    /// Points the curve passes near, mm, from one end to the other, e.g. "68,200 73,141 53,98 -6,94" (at least two; fewer than 64 are first joined by a smooth curve through them; then a least-squares fit with the ends kept).
    #[arg(long, value_name = "\"X,Y X,Y …\"", allow_hyphen_values = true)]
    through: Option<String>,
    /// The curve's six B-spline control points, mm, as in the design file: "X,Y X,Y X,Y X,Y X,Y X,Y".
    #[arg(long, value_name = "\"X,Y ×6\"", allow_hyphen_values = true)]
    control_points: Option<String>,
}

#[derive(Subcommand)]
enum Command {
    /// Convert the original system's P.txt [bspline.txt] (or a folder holding them), or a curvefold FOLD file, into a design JSON.
    Import {
        /// P.txt (primary crease control values), a folder with P.txt and bspline.txt, or MODEL.fold written by curvefold (a file with another extension, or none, is read by its content).
        input: PathBuf,
        /// bspline.txt (additional creases) of the original system.
        bspline: Option<PathBuf>,
        /// Output design file (.json).
        #[arg(short, long)]
        output: PathBuf,
    },
    /// Build the model and write it; the format follows the extension: .fold, .svg, .dxf, .obj, .stl, .gltf, .png (as `render --view both`).
    Export {
        /// Design file (.json, a .fold written by curvefold, the original system's P.txt, or a folder with its P.txt and bspline.txt).
        design: PathBuf,
        /// Output file: .fold, .svg, .dxf, .obj, .stl, .gltf or .png; `-` writes to standard
        /// output (with --format).
        #[arg(short, long)]
        output: PathBuf,
        /// The output's format, where its name does not say it (`-o -`); it overrides the
        /// extension.
        /// One of fold, svg, dxf, obj, stl, gltf or png.
        #[arg(long, value_parser = parse_format, value_name = "FORMAT")]
        format: Option<Format>,
        /// Folding-motion position T in [-1, 1]: 0 the design, 1 folded, -1 flat. A T with no
        /// valid folded form (past the foldable range) is written too, with a note saying why;
        /// one where no model can be made at all (T = 1 on most designs, where faces would
        /// have to reach beyond the sheet) is refused, with why. Default: 0, or the T a FOLD
        /// file given as the design was exported at.
        #[arg(long, allow_hyphen_values = true)]
        fold: Option<f64>,
        /// SVG, DXF: leave out the rulings (the cutter gets only the outline and the creases).
        #[arg(long)]
        no_rulings: bool,
        /// SVG: dashed creases, "DASH,GAP" in mm: valley folds dashed, mountain folds
        /// dash-dot (a dot of DASH/5), as origami diagrams draw them.
        #[arg(long, value_parser = parse_dash, allow_hyphen_values = true)]
        dash: Option<(f64, f64)>,
        /// SVG: line width in mm (default 0.3; e.g. 0.025, a hairline, for a laser cutter's
        /// driver that cuts or scores only hairlines), at most 10.
        #[arg(long, value_parser = parse_stroke, allow_hyphen_values = true)]
        stroke: Option<f64>,
        /// Paper thickness in mm, at most 100. 0 writes the sheet as a surface (glTF: one
        /// double-sided surface); more writes STL, OBJ and glTF as a closed solid this thick
        /// (for 3D printing), its two sides joined along the sheet's edge.
        #[arg(long, default_value_t = 0.0, value_parser = parse_thickness, allow_hyphen_values = true)]
        thickness: f64,
        /// Write nothing, and exit with status 2, where the position is not a valid folded
        /// form (rulings cross, the mesh tears, the sheet passes through itself, …), or
        /// where --thickness makes a solid that is turned inside out or passes through
        /// itself: for scripts that send the file on to a cutter or a printer.
        #[arg(long)]
        require_valid: bool,
    },
    /// Print developability and validity measures of the model.
    Metrics {
        /// Design file.
        design: PathBuf,
        /// Folding-motion position T in [-1, 1]. Default: 0, or the T a FOLD file given as the
        /// design was exported at.
        #[arg(long, allow_hyphen_values = true)]
        fold: Option<f64>,
        /// Print JSON.
        #[arg(long)]
        json: bool,
    },
    /// The folding motion: the foldable range, or frames exported as FOLD files (a note names
    /// frames that are not valid folded forms, where rulings cross or the mesh tears; a frame
    /// that does not build at all, as T = 1, is left out with a note, the others written).
    Motion {
        /// Design file.
        design: PathBuf,
        /// Find the largest interval of T around 0 where the model exists and no rulings cross.
        #[arg(long)]
        range: bool,
        /// Number of frames to export.
        #[arg(long, allow_hyphen_values = true, value_parser = parse_frames)]
        frames: Option<usize>,
        /// First frame's T (default -1, the flat sheet).
        #[arg(long, default_value_t = -1.0, allow_hyphen_values = true)]
        from: f64,
        /// Last frame's T (default: the end of the foldable range).
        #[arg(long, allow_hyphen_values = true)]
        to: Option<f64>,
        /// Output: a directory (one FOLD file per frame), a .fold file (one FOLD animation) or
        /// a .gltf file (a glTF animation at 24 frames per second).
        #[arg(short, long)]
        output: Option<PathBuf>,
        /// glTF: paper thickness in mm (as for `export`).
        #[arg(long, default_value_t = 0.0, value_parser = parse_thickness, allow_hyphen_values = true)]
        thickness: f64,
        /// With -o DIR: remove the frame_NNN.fold files of an earlier, longer run that this
        /// run does not overwrite. Without it such a folder is refused (a viewer would play
        /// the two runs mixed); no other file is ever touched (such a frame_NNN.fold that
        /// is not a FOLD file curvefold wrote is refused even with --clean).
        #[arg(long)]
        clean: bool,
        /// Print JSON: the foldable range, and with --frames what was written (each frame's
        /// T and file, the frames past the foldable range, older frame files removed).
        #[arg(long)]
        json: bool,
    },
    /// OPTIMIZE an additional crease: move its control points to lower a cost.
    Optimize {
        /// Design file.
        design: PathBuf,
        /// Crease id (L1, R1, …).
        #[arg(long)]
        crease: String,
        /// Cost to lower.
        #[arg(long, value_enum, default_value = "area")]
        cost: CostArg,
        /// search: the paper's search to convergence; best: the paper's search and a pattern
        /// search on all coordinates, both from the start, the better result kept.
        #[arg(long, value_enum, default_value = "best")]
        method: MethodArg,
        /// Most model evaluations (at least 1: the start's).
        #[arg(long, default_value_t = 4000, value_parser = parse_max_evals, allow_hyphen_values = true)]
        max_evals: u64,
        /// Let the foldable range shrink. By default a move is taken only where the moved
        /// design still folds and unfolds at least as far as the start (to 4 decimals of T;
        /// checked at 7 positions per move, and whole at the end).
        #[arg(long)]
        any_range: bool,
        /// Print the report as JSON (evaluations, time, the costs before and after, the
        /// foldable range) instead of text.
        #[arg(long)]
        json: bool,
        /// Output design.
        #[arg(short, long)]
        output: PathBuf,
    },
    /// Add an additional crease: drawn through points on the sheet (fitted by a cubic B-spline, as a stroke in the GUI) or given by its six control points. Its side of the primary crease and its id (L1, L2, … / R1, …) follow from where it lies.
    Crease {
        /// Design file.
        design: PathBuf,
        #[command(flatten)]
        curve: CurveArgs,
        /// Output design file (.json).
        #[arg(short, long)]
        output: PathBuf,
    },
    /// Add a trim: the sheet is cut along a curve drawn through points (or given by its six control points) from beyond one edge to beyond another, and the part away from the primary crease's middle is removed.
    Trim {
        /// Design file.
        design: PathBuf,
        #[command(flatten)]
        curve: CurveArgs,
        /// Output design file (.json).
        #[arg(short, long)]
        output: PathBuf,
    },
    /// Render the model to a PNG without a window.
    Render {
        /// Design file.
        design: PathBuf,
        /// Output .png (another extension, or none, is refused: only PNG is written).
        #[arg(short, long)]
        output: PathBuf,
        /// What to show.
        #[arg(long, value_enum, default_value = "both")]
        view: ViewArg,
        /// Folding-motion position T in [-1, 1]. Default: 0, or the T a FOLD file given as the
        /// design was exported at.
        #[arg(long, allow_hyphen_values = true)]
        fold: Option<f64>,
        /// Image width, pixels, 64 to 8192 (the height is half of it for "both", three
        /// quarters for the others).
        #[arg(long, default_value_t = 1600, allow_hyphen_values = true, value_parser = parse_width)]
        width: u32,
    },
    /// Export every design (*.json) in a folder, in parallel.
    Batch {
        /// Folder of design files.
        dir: PathBuf,
        /// Output folder (default: DIR/export).
        #[arg(short, long)]
        output: Option<PathBuf>,
        /// Formats to write, comma separated (fold, svg, dxf, obj, stl, gltf, png).
        #[arg(long, default_value = "fold,svg")]
        formats: String,
    },
    /// Time a full recompute of the model (median of many runs).
    Bench {
        /// Design file.
        design: PathBuf,
        /// Number of timed recomputes.
        #[arg(long, default_value_t = 2000, allow_hyphen_values = true, value_parser = parse_runs)]
        runs: usize,
        /// Print JSON.
        #[arg(long)]
        json: bool,
    },
}

/// `export --format`: a format by its extension.
fn parse_format(s: &str) -> Result<Format, String> {
    Format::from_extension(s.trim().trim_start_matches('.'))
        .ok_or_else(|| format!("{s:?} is not one of {}", Format::names_listed()))
}

#[derive(Clone, Copy, clap::ValueEnum)]
enum ViewArg {
    #[value(name = "3d")]
    Folded,
    Pattern,
    Both,
}

#[derive(Clone, Copy, clap::ValueEnum)]
enum CostArg {
    Torsion,
    Angle,
    Area,
}

#[derive(Clone, Copy, clap::ValueEnum)]
enum MethodArg {
    Search,
    Best,
}

fn parse_dash(s: &str) -> Result<(f64, f64), String> {
    let (a, b) = s
        .split_once(',')
        .ok_or("expected DASH,GAP in mm, e.g. 3,2")?;
    let a: f64 = a
        .trim()
        .parse()
        .map_err(|_| format!("dash {a:?} is not a number"))?;
    let b: f64 = b
        .trim()
        .parse()
        .map_err(|_| format!("gap {b:?} is not a number"))?;
    if !(a > 0.0 && b > 0.0 && a.is_finite() && b.is_finite()) {
        return Err("dash and gap must be positive".into());
    }
    Ok((a, b))
}

fn parse_stroke(s: &str) -> Result<f64, String> {
    let w: f64 = s
        .trim()
        .parse()
        .map_err(|_| format!("{s:?} is not a number (mm)"))?;
    if !(w > 0.0 && w <= curvefold_formats::export::MAX_STROKE_MM) {
        return Err(format!(
            "{s} mm: a line width is more than 0 and at most {} mm",
            curvefold_formats::export::MAX_STROKE_MM
        ));
    }
    Ok(w)
}

/// A whole number from `lo` to `hi` (as much as `u64` holds where `hi` is `None`), said so
/// where it is not one ("-3", "2.5", "1e3": clap's own messages were "invalid digit found
/// in string" and "0 is not in 1..18446744073709551615").
fn whole(s: &str, lo: u64, hi: Option<u64>) -> Result<u64, String> {
    let range = match hi {
        Some(hi) => format!("from {lo} to {hi}"),
        None => format!("from {lo} on"),
    };
    match s.trim().parse::<u64>() {
        Ok(v) if v >= lo && hi.is_none_or(|hi| v <= hi) => Ok(v),
        _ => Err(format!("{s:?} is not a whole number {range}")),
    }
}

fn parse_frames(s: &str) -> Result<usize, String> {
    whole(s, 1, Some(MAX_FRAMES as u64)).map(|v| v as usize)
}

fn parse_runs(s: &str) -> Result<usize, String> {
    whole(s, 1, Some(u32::MAX as u64)).map(|v| v as usize)
}

fn parse_max_evals(s: &str) -> Result<u64, String> {
    whole(s, 1, None)
}

fn parse_width(s: &str) -> Result<u32, String> {
    use curvefold_formats::render::{MAX_WIDTH, MIN_WIDTH};
    whole(s, MIN_WIDTH.into(), Some(MAX_WIDTH.into())).map(|v| v as u32)
}

/// Most frames `motion --frames` writes.
const MAX_FRAMES: usize = 10_000;

fn parse_thickness(s: &str) -> Result<f64, String> {
    let t: f64 = s
        .trim()
        .parse()
        .map_err(|_| format!("{s:?} is not a number of mm"))?;
    if !(t >= 0.0 && t.is_finite()) {
        return Err("the thickness must be 0 or more mm".into());
    }
    // Sheet material, not a block: 1e9 mm wrote glTF coordinates of ±490 km.
    if t > mesh::MAX_THICKNESS_MM {
        return Err(format!(
            "the thickness must be at most {} mm",
            mesh::MAX_THICKNESS_MM
        ));
    }
    Ok(t)
}

/// A bad-input error: reported on one line with exit status 2.
#[derive(Debug)]
struct BadInput(String);

impl std::fmt::Display for BadInput {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for BadInput {}

impl From<FormatError> for BadInput {
    fn from(e: FormatError) -> Self {
        BadInput(e.to_string())
    }
}

/// `path`, or the standard input for `-` (read by its content, like any file without a
/// known extension).
fn stdin_or(path: &Path) -> &Path {
    if path == Path::new("-") {
        Path::new("/dev/stdin")
    } else {
        path
    }
}

fn read_design(path: &Path) -> Result<Design, BadInput> {
    read_design_at(path, Some(0.0)).map(|(d, _)| d)
}

/// The design at `path` and the folding position to build it at: `fold` where given, else
/// the T a FOLD export was written at (said in a note where it is not 0), else 0 (said in a
/// note for a FOLD animation, which holds many positions).
fn read_design_at(path: &Path, fold: Option<f64>) -> Result<(Design, f64), BadInput> {
    use curvefold_formats::fold::WrittenAt;
    let (design, written_at) = curvefold_formats::read_design_and_fold(stdin_or(path))?;
    let name = || {
        if path == Path::new("-") {
            "the standard input".into()
        } else {
            path.display().to_string()
        }
    };
    let t = match (fold, written_at) {
        (Some(t), _) => t,
        (None, WrittenAt::Position(t)) => {
            if t != 0.0 {
                eprintln!(
                    "note: T = {t}, the folding position {} was exported at (--fold to choose another)",
                    name()
                );
            }
            t
        }
        (
            None,
            WrittenAt::Motion {
                frames,
                first,
                last,
            },
        ) => {
            eprintln!(
                "note: {} is a folding motion ({frames} frames, T = {first} .. {last}); its design is read at T = 0 (--fold to choose a position)",
                name()
            );
            0.0
        }
        (None, WrittenAt::Nowhere) => 0.0,
    };
    Ok((design, t))
}

/// Refuses an export's extension for the design JSON that `command` writes to `output`: a
/// mistake, caught before anything is read or written.
fn design_output(command: &str, output: &Path) -> Result<(), BadInput> {
    let ext = output
        .extension()
        .map(|e| e.to_string_lossy().to_ascii_lowercase());
    match ext.as_deref() {
        Some(e @ ("fold" | "svg" | "dxf" | "obj" | "stl" | "gltf" | "png")) => {
            Err(BadInput(format!(
                "{}: {command} writes a design JSON (.json); to write a .{e} file use `curvefold export`",
                output.display()
            )))
        }
        Some("txt") => Err(BadInput(format!(
            "{}: {command} writes a design JSON (.json); curvefold reads the original system's P.txt and bspline.txt but writes no .txt files",
            output.display()
        ))),
        _ => Ok(()),
    }
}

/// Writes `design` as the design JSON `output` and says so.
fn write_design(output: &Path, design: &Design) -> Result<()> {
    write(output, design_json::to_string(design).as_bytes())?;
    eprintln!("wrote {}", shown(output));
    Ok(())
}

/// The start of `crease` and `trim` (`command`): the output checked, the design read and
/// built as it is (a fault of the input is named as such), and the new curve.
fn curve_edit(
    command: &str,
    design: &Path,
    curve: &CurveArgs,
    output: &Path,
) -> Result<(Design, BSpline, Model), BadInput> {
    design_output(command, output)?;
    let d = read_design(design)?;
    let curve = curve_arg(curve)?;
    let model = build_model(design, &d, 0.0)?;
    Ok((d, curve, model))
}

/// "torsion … 1/mm, angle …°, area … mm²" for an additional crease's costs.
fn costs_text(c: &curvefold_engine::adjust::Costs) -> String {
    format!(
        "torsion {} 1/mm, angle {}°, area {} mm²",
        fixed(c.torsion, 6),
        fixed(c.angle.to_degrees(), 4),
        fixed(c.area, 4)
    )
}

/// `x` with `decimals` decimals, without the sign of a value that rounds to zero
/// ("-0.000000" for a cost of −1e-12).
fn fixed(x: f64, decimals: usize) -> String {
    let s = format!("{x:.decimals$}");
    match s.strip_prefix('-') {
        Some(rest) if rest.chars().all(|c| c == '0' || c == '.') => rest.to_string(),
        _ => s,
    }
}

/// Points "X,Y X,Y …" (mm; separated by spaces, semicolons or new lines; spaces beside a
/// comma and brackets round a point are allowed, as in "(-5, 93)") of the option `flag`;
/// "@FILE" reads them from that file (for strokes too long for one argument).
fn parse_points(flag: &str, text: &str) -> Result<Vec<DVec2>, BadInput> {
    let (flag, text) = match text.strip_prefix('@') {
        Some(file) => {
            let path = Path::new(file);
            let text = curvefold_formats::read_text(stdin_or(path)).map_err(BadInput::from)?;
            (format!("{flag} {}", path.display()), text)
        }
        None => (flag.to_string(), text.to_string()),
    };
    // "x, y" and "x ,y" are one point.
    let mut joined = String::with_capacity(text.len());
    for part in text.split(',') {
        if !joined.is_empty() {
            joined.push(',');
        }
        joined.push_str(if joined.is_empty() {
            part.trim_end()
        } else {
            part.trim()
        });
    }
    let text = joined.replace(['(', ')'], " ");
    text.split(|c: char| c.is_whitespace() || c == ';')
        .filter(|p| !p.is_empty())
        .map(|p| {
            let xy: Vec<&str> = p.split(',').collect();
            let v: Vec<f64> = xy.iter().filter_map(|c| c.trim().parse().ok()).collect();
            match v[..] {
                [x, y] if xy.len() == 2 && x.abs().max(y.abs()) > MAX_COORDINATE_MM => {
                    Err(BadInput(format!(
                        "{flag}: {p:?} is more than {MAX_COORDINATE_MM} mm from the sheet's origin"
                    )))
                }
                [x, y] if xy.len() == 2 && x.is_finite() && y.is_finite() => Ok(DVec2::new(x, y)),
                _ => Err(BadInput(format!(
                    "{flag}: {p:?} is not a point X,Y in mm (points are separated by spaces)"
                ))),
            }
        })
        .collect()
}

/// The curve of `--through` (fitted) or `--control-points` (exactly six).
fn curve_arg(args: &CurveArgs) -> Result<BSpline, BadInput> {
    if !(args.max_miss > 0.0 && args.max_miss.is_finite()) {
        return Err(BadInput(format!(
            "--max-miss: a distance is more than 0 mm, got {}",
            args.max_miss
        )));
    }
    let through = args.given.through.as_deref();
    if let Some(text) = args.given.control_points.as_deref() {
        let p = parse_points("--control-points", text)?;
        let n = p.len();
        let points: [DVec2; CONTROL_POINTS] = p.try_into().map_err(|_| {
            BadInput(format!(
                "--control-points: {n} point(s) given; a crease or trim has exactly {CONTROL_POINTS}"
            ))
        })?;
        return Ok(BSpline::new(points));
    }
    let p = parse_points("--through", through.unwrap_or_default())?;
    let fitted = BSpline::fit(&p);
    let missed = fitted.as_ref().and_then(|c| fit_miss(c, &p));
    if let Some((miss, i)) = missed.filter(|m| m.0 > args.max_miss) {
        // A cut 38 mm off the line drawn was written with a note.
        return Err(BadInput(format!(
            "--through: the fitted curve (a cubic B-spline with {CONTROL_POINTS} control points) passes {miss:.1} mm from point {} at ({:.1}, {:.1}) mm, more than --max-miss {} mm: give fewer points or a smoother line, the curve itself with --control-points, or a larger --max-miss",
            i + 1,
            p[i].x,
            p[i].y,
            args.max_miss
        )));
    }
    if let Some((miss, i)) = missed.filter(|m| m.0 > FIT_NOTE_MM) {
        // The help says "points the curve passes near": say how near, where it is not
        // (a wave of seven points was fitted 25 mm from three of them, without a word).
        eprintln!(
            "note: the fitted curve (a cubic B-spline with {CONTROL_POINTS} control points) passes up to {miss:.1} mm from the points given (point {} at ({:.1}, {:.1}) mm); give fewer points or a smoother line, or the curve itself with --control-points",
            i + 1,
            p[i].x,
            p[i].y
        );
    }
    fitted.ok_or_else(|| {
        let closed = p.len() > 2 && p.first() == p.last();
        BadInput(if closed {
            "--through: its first and last points coincide: a crease or a cut runs from edge to edge, not round a loop".into()
        } else {
            format!(
                "--through: {} point(s), fewer than two distinct ones: nothing to fit",
                p.len()
            )
        })
    })
}

/// How far (mm) a curve fitted to `--through` may pass from one of its points before the
/// CLI notes it.
const FIT_NOTE_MM: f64 = 1.0;

/// The largest distance (mm) of the points `p` from the curve `c`, and which point: to the
/// curve sampled as 3000 chords (within ~0.01 mm of the curve on a sheet of a metre).
fn fit_miss(c: &BSpline, p: &[DVec2]) -> Option<(f64, usize)> {
    const N: usize = 3000;
    let poly: Vec<DVec2> = (0..=N)
        .map(|i| c.point(3.0 * i as f64 / N as f64))
        .collect();
    let distance = |q: DVec2| {
        (poly.windows(2))
            .map(|w| curvefold_engine::trim::segment_distance(q, w[0], w[1]))
            .fold(f64::INFINITY, f64::min)
    };
    (p.iter().enumerate())
        .map(|(i, &q)| (distance(q), i))
        .max_by(|a, b| a.0.total_cmp(&b.0))
}

/// Largest coordinate `--through` and `--control-points` take, mm (a kilometre: far beyond
/// any sheet, far below where lengths overflow).
const MAX_COORDINATE_MM: f64 = 1e6;

fn build_model(path: &Path, design: &Design, t: f64) -> Result<Model, BadInput> {
    if !(-1.0..=1.0).contains(&t) || !t.is_finite() {
        return Err(BadInput(format!("--fold: {t} is outside [-1, 1]")));
    }
    build(design, t).map_err(|e| build_error(path, None, e))
}

/// [`build_model`], and why T is not a valid folded form of the design when it is not (the
/// motion's check: rulings cross, no folded form, an open far side, or the folded sheet
/// passes through itself); the model is built either way.
fn build_checked(
    path: &Path,
    design: &Design,
    t: f64,
) -> Result<(Model, Option<curvefold_engine::motion::Limit>), BadInput> {
    if !(-1.0..=1.0).contains(&t) {
        return build_model(path, design, t).map(|m| (m, None));
    }
    match curvefold_engine::motion::check(design, t) {
        Ok(m) => Ok((m, None)),
        // Not valid, or not built: the model as `build` makes it, or its error.
        Err(limit) => build_model(path, design, t).map(|m| (m, Some(limit))),
    }
}

/// A build error of the design read from `path` as one line: an additional crease's error
/// names the `bspline.txt` it came from (`bspline`, or the folder's) and its line there; a
/// FOLD file's field is named under `curvefold:design`.
fn build_error(path: &Path, bspline: Option<&Path>, e: curvefold_engine::BuildError) -> BadInput {
    let message = e.to_string();
    let from_bspline = bspline
        .map(Path::to_path_buf)
        .or_else(|| curvefold_formats::bspline_of(path));
    if let Some(e) = from_bspline.and_then(|b| curvefold_formats::bspline_error(&b, &message)) {
        return e.into();
    }
    // A field of the design, or a crease or trim named by its place in the design.
    let names_a_field = matches!(e, curvefold_engine::BuildError::Design(_))
        || ["creases[", "trims["]
            .iter()
            .any(|p| message.starts_with(p));
    let fold_file =
        curvefold_formats::design_file(path) == Some(curvefold_formats::DesignFile::Fold);
    if fold_file && names_a_field {
        return BadInput(format!("{}: curvefold:design.{message}", path.display()));
    }
    BadInput(format!("{}: {message}", path.display()))
}

/// The models of the motion frames at `ts`, built on all cores (every frame is built from
/// the design and its T-independent preparation only, so the result does not depend on the
/// order or the thread count); a frame that does not build is its error, in words. `Err`
/// when a T is outside [−1, 1] or the design itself cannot be prepared.
fn build_frames(
    path: &Path,
    design: &Design,
    ts: &[f64],
) -> Result<Vec<Result<Model, String>>, BadInput> {
    use rayon::prelude::*;
    if let Some(t) = ts.iter().find(|t| !(-1.0..=1.0).contains(*t)) {
        return Err(BadInput(format!("--fold: {t} is outside [-1, 1]")));
    }
    let bad = |e| build_error(path, None, e);
    // The T-independent part (the 2D crease, the clipped curves) once for all frames. The
    // frames keep every core busy, so each is built on one thread (`par::serial`).
    let prep = curvefold_engine::Prepared::new(design).map_err(bad)?;
    Ok(ts
        .par_iter()
        .map(|&t| curvefold_engine::par::serial(|| prep.build(t)).map_err(|e| e.to_string()))
        .collect())
}

/// Writes `bytes` to the file `path` (atomically: a reader sees the old file or the new one
/// whole), or to standard output for `-`.
fn write(path: &Path, bytes: &[u8]) -> Result<()> {
    if is_stdout(path) {
        use std::io::Write as _;
        let mut stdout = std::io::stdout().lock();
        return match stdout.write_all(bytes).and_then(|()| stdout.flush()) {
            // A reader that stopped early (`| head`) is not an error.
            Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Ok(()),
            r => r.context("standard output: cannot write"),
        };
    }
    write_atomic(path, bytes).with_context(|| format!("{}: cannot write", path.display()))
}

impl Command {
    /// The file the command writes, where it writes one.
    fn output(&self) -> Option<&Path> {
        match self {
            Command::Import { output, .. }
            | Command::Export { output, .. }
            | Command::Optimize { output, .. }
            | Command::Crease { output, .. }
            | Command::Trim { output, .. }
            | Command::Render { output, .. } => Some(output),
            Command::Motion { output, .. } => output.as_deref(),
            _ => None,
        }
    }

    /// The files the command reads (a folder of the original system's files: its P.txt and
    /// bspline.txt); standard input (`-`) is none.
    fn inputs(&self) -> Vec<PathBuf> {
        let given: Vec<&Path> = match self {
            Command::Import { input, bspline, .. } => std::iter::once(input.as_path())
                .chain(bspline.as_deref())
                .collect(),
            Command::Export { design, .. }
            | Command::Metrics { design, .. }
            | Command::Motion { design, .. }
            | Command::Optimize { design, .. }
            | Command::Crease { design, .. }
            | Command::Trim { design, .. }
            | Command::Render { design, .. }
            | Command::Bench { design, .. } => vec![design.as_path()],
            Command::Batch { .. } => vec![],
        };
        // The points files of --through @FILE / --control-points @FILE.
        let points: Vec<PathBuf> = match self {
            Command::Crease { curve, .. } | Command::Trim { curve, .. } => {
                [&curve.given.through, &curve.given.control_points]
                    .into_iter()
                    .flatten()
                    .filter_map(|t| t.strip_prefix('@'))
                    .filter(|f| *f != "-")
                    .map(PathBuf::from)
                    .collect()
            }
            _ => vec![],
        };
        given
            .into_iter()
            .filter(|p| *p != Path::new("-"))
            .flat_map(|p| {
                if p.is_dir() {
                    // As the reader finds them: in any case of their names.
                    ["P.txt", "bspline.txt"]
                        .iter()
                        .filter_map(|n| curvefold_formats::file_named(p, n))
                        .collect()
                } else {
                    vec![p.to_path_buf()]
                }
            })
            .chain(points)
            .collect()
    }

    /// Whether the command's output is a design JSON (written over its input, a design
    /// JSON, it is an edit in place).
    fn writes_design(&self) -> bool {
        matches!(
            self,
            Command::Import { .. }
                | Command::Optimize { .. }
                | Command::Crease { .. }
                | Command::Trim { .. }
        )
    }
}

/// Refuses a command that would read the standard input twice (`crease - --through @-`,
/// `import - -`): the second read found it empty, with a confusing error.
fn stdin_once(command: &Command) -> Result<(), BadInput> {
    let dash = |p: &Path| p == Path::new("-");
    let at = |t: &Option<String>| t.as_deref() == Some("@-");
    let twice = match command {
        Command::Import { input, bspline, .. } => {
            dash(input) && bspline.as_deref().is_some_and(dash)
        }
        Command::Crease { design, curve, .. } | Command::Trim { design, curve, .. } => {
            dash(design) && (at(&curve.given.through) || at(&curve.given.control_points))
        }
        _ => false,
    };
    if twice {
        return Err(BadInput(
            "-: the standard input can be read once: give one of the two as a file".into(),
        ));
    }
    Ok(())
}

/// Whether the folder `dir` (which exists) ignores the case of file names (as macOS's and
/// Windows' usually do): a probe file with a lower-case name is looked up by its upper-case
/// one, and removed. Where the probe cannot be made, it is taken to ignore case (the check
/// that needs this then refuses more, never less).
fn ignores_case(dir: &Path) -> bool {
    // A name no other run uses at the same time (a probe left by a killed run with this
    // process id answers as well, and is removed).
    let name = format!(".curvefold-case-probe-{}", std::process::id());
    let probe = dir.join(&name);
    match std::fs::File::create_new(&probe) {
        Ok(_) => {}
        Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => {}
        Err(_) => return true,
    }
    let found = dir.join(name.to_uppercase()).exists();
    let _ = std::fs::remove_file(&probe);
    found
}

/// Whether `a` and `b` name one existing file (through links, other names, `./`).
fn same_file(a: &Path, b: &Path) -> bool {
    let (Ok(ma), Ok(mb)) = (std::fs::metadata(a), std::fs::metadata(b)) else {
        return false;
    };
    #[cfg(unix)]
    {
        use std::os::unix::fs::MetadataExt;
        ma.dev() == mb.dev() && ma.ino() == mb.ino()
    }
    #[cfg(not(unix))]
    {
        let _ = (ma, mb);
        std::fs::canonicalize(a).ok() == std::fs::canonicalize(b).ok()
    }
}

/// Refuses an output that is one of the command's inputs, unless the command writes a
/// design over a design JSON (an edit in place): an export or a render written over the
/// design, or a design JSON over the original system's P.txt or a FOLD file, would destroy
/// what it was made from.
fn output_not_input(command: &Command) -> Result<(), BadInput> {
    let Some(out) = command.output().filter(|o| !is_stdout(o)) else {
        return Ok(());
    };
    // motion -o DIR writes (and with --clean removes) frame_NNN.fold files in DIR: the
    // design must not be one of them.
    if let Command::Motion { design, .. } = command
        && out.is_dir()
        && design.parent().is_some_and(|p| {
            same_file(
                if p.as_os_str().is_empty() {
                    Path::new(".")
                } else {
                    p
                },
                out,
            )
        })
        && design
            .file_name()
            .is_some_and(|n| n.to_string_lossy().starts_with("frame_"))
    {
        return Err(BadInput(format!(
            "{}: is in the folder of frames {} writes or removes: copy it out of {} first",
            design.display(),
            "motion",
            out.display()
        )));
    }
    for input in command.inputs() {
        if !same_file(&input, out) {
            continue;
        }
        // A design JSON by its name, and not a FOLD file so named (its content says, as the
        // reader tells them apart).
        let design_json = input
            .extension()
            .is_some_and(|e| e.eq_ignore_ascii_case("json"))
            && !curvefold_formats::read_text(&input).is_ok_and(|t| {
                curvefold_formats::design_file_of_text(&t) == curvefold_formats::DesignFile::Fold
            });
        if command.writes_design() && design_json {
            continue;
        }
        return Err(BadInput(format!(
            "{}: is the input file {}; writing it would replace what it is made from: name another output file",
            out.display(),
            input.display()
        )));
    }
    Ok(())
}

fn run(cli: Cli) -> Result<()> {
    if cli.command.output().is_some_and(is_stdout) {
        DATA_ON_STDOUT.store(true, std::sync::atomic::Ordering::Relaxed);
    }
    output_not_input(&cli.command)?;
    stdin_once(&cli.command)?;
    match cli.command {
        Command::Import {
            input,
            bspline,
            output,
        } => {
            design_output("import", &output)?;
            // A FOLD or design JSON re-opens as its design, a folder is the original's P.txt
            // and bspline.txt (`read_design`, as every command reads a design).
            let mut design = read_design(&input)?;
            if let Some(b) = &bspline {
                design =
                    curvefold_formats::with_bspline(design, stdin_or(b)).map_err(BadInput::from)?;
            }
            build(&design, 0.0).map_err(|e| build_error(&input, bspline.as_deref(), e))?;
            write_design(&output, &design)?;
        }
        Command::Export {
            design,
            output,
            format,
            fold: t,
            no_rulings,
            dash,
            stroke,
            thickness,
            require_valid,
        } => {
            if !is_stdout(&output) && output.is_dir() {
                return Err(BadInput(format!(
                    "{}: is a directory (export writes one file: name it {})",
                    output.display(),
                    Format::extensions_listed()
                ))
                .into());
            }
            // `--format svg -o design.json` wrote an SVG over a design.
            if let Some(f) = format {
                let ext = (output.extension()).map(|e| e.to_string_lossy().to_ascii_lowercase());
                let other = match ext.as_deref() {
                    Some("json") => Some("a design's"),
                    Some(e) if Format::from_extension(e).is_some_and(|g| g != f) => {
                        Some("another format's")
                    }
                    _ => None,
                };
                if let (Some(what), Some(e)) = (other, &ext) {
                    return Err(BadInput(format!(
                        "{}: --format {} writes {}, but .{e} is {what} extension: name it .{}",
                        output.display(),
                        f.extension(),
                        f.name(),
                        f.extension()
                    ))
                    .into());
                }
            }
            if is_stdout(&output) && format.is_none() {
                return Err(BadInput(format!(
                    "-o -: writing to standard output needs --format ({})",
                    Format::names_listed()
                ))
                .into());
            }
            let (d, t) = read_design_at(&design, t)?;
            let (model, invalid) = build_checked(&design, &d, t)?;
            if let (true, Some(limit)) = (require_valid, &invalid) {
                return Err(BadInput(format!(
                    "{}: not written (--require-valid), not a valid folded form: {}",
                    shown(&output),
                    limit.describe()
                ))
                .into());
            }
            let format = match format.or_else(|| Format::of_path(&output)) {
                Some(f) => f,
                None => {
                    let ext = (output.extension())
                        .map(|e| e.to_string_lossy().into_owned())
                        .unwrap_or_default();
                    return Err(BadInput(format!(
                        "{}: unknown output format {ext:?} (use {})",
                        output.display(),
                        Format::extensions_listed()
                    ))
                    .into());
                }
            };
            let options = ExportOptions {
                rulings: !no_rulings,
                dash,
                thickness_mm: thickness,
                stroke_mm: stroke.unwrap_or(ExportOptions::default().stroke_mm),
            };
            let exported = curvefold_formats::export::to_bytes(format, &d, &model, &options)
                .map_err(|e| BadInput(format!("{}: {e}", shown(&output))))?;
            if let (true, Some(why)) = (require_valid, &exported.solid_defect) {
                return Err(BadInput(format!(
                    "{}: not written (--require-valid), not a valid solid: {why}",
                    shown(&output)
                ))
                .into());
            }
            for note in &exported.notes {
                eprintln!("note: {note}");
            }
            write(&output, &exported.bytes)?;
            // Options of other formats are not silently dropped.
            let ext = format.extension();
            if dash.is_some() && !format.takes_dash() {
                eprintln!("note: --dash applies to .svg only; not used for .{ext}");
            }
            if stroke.is_some() && !format.takes_dash() {
                eprintln!("note: --stroke applies to .svg only; not used for .{ext}");
            }
            if no_rulings && !format.takes_rulings_option() {
                eprintln!("note: --no-rulings applies to .svg and .dxf only; not used for .{ext}");
            }
            if thickness > 0.0 && !format.takes_thickness() {
                eprintln!(
                    "note: --thickness applies to .gltf, .stl and .obj only; not used for .{ext}"
                );
            }
            for note in notes_of(&d, &model, invalid.as_ref()) {
                eprintln!("note: {note}");
            }
            eprintln!("wrote {}", shown(&output));
        }
        Command::Metrics {
            design,
            fold: t,
            json,
        } => {
            let (d, t) = read_design_at(&design, t)?;
            let model = build_model(&design, &d, t)?;
            let m = evaluate(&d, &model);
            let validity = curvefold_engine::motion::validate(&model, t);
            let per_crease: Vec<serde_json::Value> = (0..d.creases.len())
                .filter_map(|k| {
                    curvefold_engine::adjust::costs(&model, k).map(|c| {
                        let data = model.creases.iter().find(|c| c.index as usize == k + 1);
                        let crossing: Vec<[f64; 2]> = data
                            .map(|c| {
                                c.points_2d
                                    .iter()
                                    .zip(&c.crossing)
                                    .filter(|(_, x)| **x)
                                    .map(|(p, _)| [p.x, p.y])
                                    .collect()
                            })
                            .unwrap_or_default();
                        serde_json::json!({
                            "id": d.creases[k].id,
                            "cost_torsion": c.torsion,
                            "cost_angle_deg": c.angle.to_degrees(),
                            "crossed_area_mm2": c.area,
                            "crossing_vertices": crossing,
                            "far_side_closed": data.is_some_and(|c| c.closed),
                            // Far strips (j: between the far rulings of vertices j and
                            // j + 1) that close only as mirror images in space.
                            "far_strips_mirrored": data.map(|c| c.far_mirrored.clone()).unwrap_or_default(),
                        })
                    })
                })
                .collect();
            if json {
                let mut v = serde_json::to_value(&m)?;
                v["creases"] = serde_json::Value::Array(per_crease.clone());
                v["diagnostics"] = model
                    .diagnostics
                    .iter()
                    .map(|d| serde_json::json!({"code": d.code, "message": d.message}))
                    .collect();
                // One field a script can test: a valid folded form at this T (the check of
                // the foldable range and of every motion frame), and what is wrong if not.
                v["valid"] = validity.is_ok().into();
                v["invalid"] = match &validity {
                    Ok(()) => serde_json::Value::Null,
                    Err(l) => serde_json::json!({
                        "reason": l.reason,
                        "crease": l.crease,
                        "at": l.at,
                        "message": l.describe(),
                    }),
                };
                out!("{}", serde_json::to_string_pretty(&v)?);
            } else {
                print_metrics(&m, d.trims.len());
                match &validity {
                    Ok(()) => out!("valid folded form at T = {t}"),
                    Err(l) => out!("not a valid folded form: {}", l.describe()),
                }
                for c in &per_crease {
                    out!(
                        "crease {}: cost torsion {} 1/mm, angle {}°, crossed area {} mm², {} vertices with crossing far rulings",
                        c["id"].as_str().unwrap_or("?"),
                        fixed(c["cost_torsion"].as_f64().unwrap_or(f64::NAN), 6),
                        fixed(c["cost_angle_deg"].as_f64().unwrap_or(f64::NAN), 4),
                        fixed(c["crossed_area_mm2"].as_f64().unwrap_or(f64::NAN), 4),
                        c["crossing_vertices"].as_array().map_or(0, Vec::len)
                    );
                }
                for d in &model.diagnostics {
                    out!("note: {}", d.message);
                }
            }
        }
        Command::Motion {
            design,
            range,
            frames,
            from,
            to,
            output,
            json,
            thickness,
            clean,
        } => {
            // -o without --frames wrote nothing, and said so nowhere.
            if let (None, Some(o)) = (frames, &output) {
                return Err(BadInput(format!(
                    "-o {}: motion writes frames only with --frames N (without it, it prints the foldable range)",
                    o.display()
                ))
                .into());
            }
            let d = read_design(&design)?;
            build_model(&design, &d, 0.0)?;
            let r =
                curvefold_engine::motion::foldable_range(&d, curvefold_engine::motion::RANGE_TOL);
            // With --frames, --json prints one summary (the range in it).
            if (range || frames.is_none()) && !(json && frames.is_some()) {
                if json {
                    out!("{}", range_json(&r));
                } else if let Some(l) = r.design_invalid() {
                    out!(
                        "no foldable range: the design itself is not valid at T = 0 ({})",
                        l.describe()
                    );
                } else {
                    let (lo, hi) = r.rounded(4);
                    out!("foldable range: T = {lo:.4} .. {hi:.4}");
                    out!("  unfolding ends at {}", r.limited_min.describe());
                    out!("  folding ends at {}", r.limited_max.describe());
                }
            }
            if let Some(n) = frames {
                let out = output.ok_or_else(|| {
                    BadInput("--frames needs -o DIR, -o FILE.fold or -o FILE.gltf".into())
                })?;
                let job = FramesJob {
                    n,
                    from,
                    to,
                    out,
                    thickness,
                    clean,
                    json,
                };
                motion_frames(&design, &d, &r, job)?;
            }
        }
        Command::Optimize {
            design,
            crease,
            cost,
            method,
            max_evals,
            any_range,
            json,
            output,
        } => {
            use curvefold_engine::adjust::{CostKind, Method, Options, optimize};
            design_output("optimize", &output)?;
            let d = read_design(&design)?;
            build_model(&design, &d, 0.0)?;
            let k = d
                .creases
                .iter()
                .position(|c| c.id == crease)
                .ok_or_else(|| {
                    let ids: Vec<&str> = d.creases.iter().map(|c| c.id.as_str()).collect();
                    BadInput(if ids.is_empty() {
                        format!(
                            "--crease {crease}: the design has no additional creases (add one with `curvefold crease`)"
                        )
                    } else {
                        format!(
                            "--crease {crease}: the design has no such additional crease (it has: {})",
                            ids.join(", ")
                        )
                    })
                })?;
            let kind = match cost {
                CostArg::Torsion => CostKind::Torsion,
                CostArg::Angle => CostKind::Angle,
                CostArg::Area => CostKind::Area,
            };
            let m = match method {
                MethodArg::Search => Method::Search,
                MethodArg::Best => Method::Best,
            };
            let options = Options {
                keep_range: !any_range,
                ..Options::new(m, max_evals as usize)
            };
            let (out, report) = optimize(&d, k, kind, options);
            if json {
                let costs = |c: &Option<curvefold_engine::adjust::Costs>, i: usize| {
                    c.as_ref().map(|c| {
                        serde_json::json!({
                            "torsion": c.torsion,
                            "angle_deg": c.angle.to_degrees(),
                            "area_mm2": c.area,
                            "far_side_open": report.open[i],
                            "passes_through": report.passes_through[i],
                        })
                    })
                };
                // The range as `motion --range --json` gives it (for --any-range: how it
                // changed), or what was kept.
                let ranges = match &report.range {
                    Some(r) => serde_json::json!({
                        "kept": true,
                        "before": r.before,
                        "after": r.after,
                        "builds_at_other_t": r.builds,
                        "searched_whole": r.whole_checks,
                        "moves_taken_back": r.undone,
                    }),
                    None => {
                        let tol = curvefold_engine::motion::RANGE_TOL;
                        let of = |r: curvefold_engine::motion::FoldRange| {
                            r.design_invalid().is_none().then(|| {
                                let (lo, hi) = r.rounded(4);
                                [lo, hi]
                            })
                        };
                        let after = curvefold_engine::motion::foldable_range(&out, tol);
                        serde_json::json!({
                            "kept": false,
                            "before": of(curvefold_engine::motion::foldable_range(&d, tol)),
                            "unfolds_to_flat": after.unfolds_to_flat(),
                            "after": of(after),
                        })
                    }
                };
                let v = serde_json::json!({
                    "design": design.display().to_string(),
                    "crease": crease,
                    "cost": format!("{kind:?}").to_lowercase(),
                    "method": format!("{m:?}").to_lowercase(),
                    "evaluations": report.evaluations,
                    "max_evals": max_evals,
                    "stopped_at_max_evals": report.evaluations >= max_evals as usize,
                    "millis": report.millis,
                    "moves": report.moves,
                    "before": costs(&report.before, 0),
                    "after": costs(&report.after, 1),
                    "foldable_range": ranges,
                    "output": output.display().to_string(),
                });
                write_design(&output, &out)?;
                out!("{}", serde_json::to_string_pretty(&v)?);
                return Ok(());
            }
            let show = |c: &Option<curvefold_engine::adjust::Costs>| match c {
                Some(c) => costs_text(c),
                None => "no model".into(),
            };
            let through = |t: bool| {
                if t {
                    "; the folded sheet passes through itself"
                } else {
                    ""
                }
            };
            let open = |o: bool| {
                if o {
                    "; its far side is open (not closed exactly: the mesh tears there)"
                } else {
                    ""
                }
            };
            out!(
                "before: {}{}{}",
                show(&report.before),
                open(report.open[0]),
                through(report.passes_through[0])
            );
            out!(
                "after:  {}{}{}",
                show(&report.after),
                open(report.open[1]),
                through(report.passes_through[1])
            );
            out!(
                "{} evaluations, {} accepted moves, {:.1} ms{}",
                report.evaluations,
                report.moves,
                report.millis,
                match (report.moves, report.evaluations >= max_evals as usize) {
                    // (Nothing a move could lower: "--any-range" would not help.)
                    (0, _) if report.before.as_ref().is_some_and(|c| c.get(kind) == 0.0) => {
                        " (the cost is already 0: the design is unchanged)".to_string()
                    }
                    (0, true) => format!(
                        " (stopped at --max-evals {max_evals} before a move lowered the cost: the design is unchanged)"
                    ),
                    (0, false) => match &report.range {
                        Some(_) => " (no move lowered the cost and kept the foldable range: the design is unchanged; --any-range lets the range shrink)".to_string(),
                        None => " (no move lowered the cost: the design is unchanged)".to_string(),
                    },
                    (_, true) => format!(" (stopped at --max-evals {max_evals})"),
                    _ => String::new(),
                }
            );
            // The chosen cost can rise where the start was worse in what counts first: a far
            // side left open (a torn mesh) or a folded sheet passing through itself.
            if let (Some(b), Some(a)) = (&report.before, &report.after)
                && a.get(kind) > b.get(kind)
            {
                let why = match (report.open, report.passes_through) {
                    ([true, false], _) => {
                        "the start's far side was open (a torn mesh) and this one closes"
                    }
                    (_, [true, false]) => {
                        "the start's folded sheet passed through itself and this one does not"
                    }
                    _ => {
                        "the start was worse in what counts first (an open far side, a folded sheet passing through itself)"
                    }
                };
                out!("note: the cost rose: {why}, which counts before the cost");
            }
            if let Some(r) = &report.range {
                out!(
                    "foldable range kept: T = {:.4} .. {:.4} (after: {:.4} .. {:.4}; {} builds at other T, {} range(s) searched whole{})",
                    r.before[0],
                    r.before[1],
                    r.after[0],
                    r.after[1],
                    r.builds,
                    r.whole_checks,
                    match r.undone {
                        0 => String::new(),
                        n => format!(
                            "; {n} move(s) of the search taken back: its end did not keep the range"
                        ),
                    }
                );
            } else if report.moves > 0 {
                // A lower cost can come with a shorter folding motion (fig10d's L1 torsion
                // with --any-range: unfolding from T = −1 to −0.0018): say so.
                let range = |r: &curvefold_engine::motion::FoldRange| match r.design_invalid() {
                    Some(_) => "none".to_string(),
                    None => {
                        let (lo, hi) = r.rounded(4);
                        format!("T = {lo:.4} .. {hi:.4}")
                    }
                };
                let before = curvefold_engine::motion::foldable_range(
                    &d,
                    curvefold_engine::motion::RANGE_TOL,
                );
                let after = curvefold_engine::motion::foldable_range(
                    &out,
                    curvefold_engine::motion::RANGE_TOL,
                );
                out!(
                    "foldable range: before {}, after {}{}",
                    range(&before),
                    range(&after),
                    if after.design_invalid().is_none() && !after.unfolds_to_flat() {
                        ": it does not unfold to the flat sheet"
                    } else {
                        ""
                    }
                );
            }
            write_design(&output, &out)?;
        }
        Command::Crease {
            design,
            curve,
            output,
        } => {
            let (mut d, curve, model) = curve_edit("crease", &design, &curve, &output)?;
            // Its side, and its place among that side's creases (from the primary outwards).
            let (side, at) = model.place_crease(&d, &curve).map_err(|e| {
                BadInput(format!(
                    "{}: the new crease is not added: {e}",
                    design.display()
                ))
            })?;
            let id = d.fresh_crease_id(side, |_| false);
            d.creases.insert(
                at,
                AdditionalCrease {
                    id: id.clone(),
                    side,
                    control_points: curve.points.map(|p| [p.x, p.y]),
                },
            );
            let side_name = side.word();
            let m = build(&d, 0.0).map_err(|e| {
                BadInput(format!(
                    "{}: the new crease {id} ({side_name} side) does not build: {e}",
                    design.display()
                ))
            })?;
            let costs = curvefold_engine::adjust::costs(&m, at);
            write_design(&output, &d)?;
            out!(
                "added crease {id} on the {side_name} side: {}",
                costs.as_ref().map_or("no costs".into(), costs_text)
            );
        }
        Command::Trim {
            design,
            curve,
            output,
        } => {
            let (mut d, curve, _) = curve_edit("trim", &design, &curve, &output)?;
            d.trims.push(Trim {
                control_points: curve.points.map(|p| [p.x, p.y]),
            });
            let m = build(&d, 0.0).map_err(|e| {
                BadInput(format!(
                    "{}: the new trim does not apply: {e}",
                    design.display()
                ))
            })?;
            // What the sheet kept before it, to tell a trim that removes nothing.
            let mut without = d.clone();
            without.trims.pop();
            let unchanged = build(&without, 0.0)
                .is_ok_and(|b| b.vertices_2d == m.vertices_2d && b.faces.len() == m.faces.len());
            write_design(&output, &d)?;
            let sheet = d.sheet.width * d.sheet.height;
            let of = if d.trims.len() > 1 && !m.kept_area_of_outline {
                " (the faces' area: a trim cuts what the others keep into pieces)"
            } else {
                ""
            };
            out!(
                "added trim {}: {:.1} mm² of the {sheet:.1} mm² sheet kept{of}{}",
                d.trims.len(),
                m.kept_area,
                if unchanged {
                    "; it removes nothing (that part of the sheet is cut away already)"
                } else {
                    ""
                }
            );
        }
        Command::Render {
            design,
            output,
            view,
            fold: t,
            width,
        } => {
            use curvefold_formats::render::{MAX_WIDTH, MIN_WIDTH};
            if !is_stdout(&output)
                && !output
                    .extension()
                    .is_some_and(|e| e.eq_ignore_ascii_case("png"))
            {
                return Err(BadInput(format!(
                    "{}: render writes PNG images only: name the output .png",
                    output.display()
                ))
                .into());
            }
            if !(MIN_WIDTH..=MAX_WIDTH).contains(&width) {
                return Err(BadInput(format!(
                    "--width {width}: must be {MIN_WIDTH} to {MAX_WIDTH} pixels"
                ))
                .into());
            }
            let (d, t) = read_design_at(&design, t)?;
            let (model, invalid) = build_checked(&design, &d, t)?;
            let v = match view {
                ViewArg::Folded => curvefold_formats::render::View::Folded,
                ViewArg::Pattern => curvefold_formats::render::View::Pattern,
                ViewArg::Both => curvefold_formats::render::View::Both,
            };
            let bytes = curvefold_formats::render::png(&model, v, width)
                .map_err(|e| anyhow::anyhow!("{}: cannot render: {e}", output.display()))?;
            write(&output, &bytes)?;
            for note in notes_of(&d, &model, invalid.as_ref()) {
                eprintln!("note: {note}");
            }
            eprintln!("wrote {}", shown(&output));
        }
        Command::Batch {
            dir,
            output,
            formats,
        } => {
            use rayon::prelude::*;
            let out = output.unwrap_or_else(|| dir.join("export"));
            let formats: Vec<Format> = formats
                .split(',')
                .map(|f| parse_format(f).map_err(|e| BadInput(format!("--formats: {e}"))))
                .collect::<Result<_, _>>()?;
            // Each once ("fold,FOLD" wrote the file twice).
            let formats: Vec<Format> = formats
                .iter()
                .enumerate()
                .filter(|(i, f)| !formats[..*i].contains(f))
                .map(|(_, f)| *f)
                .collect();
            let mut designs: Vec<PathBuf> = std::fs::read_dir(&dir)
                .map_err(|e| BadInput(format!("{}: {e}", dir.display())))?
                .filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|p| {
                    p.extension()
                        .is_some_and(|x| x.eq_ignore_ascii_case("json"))
                })
                .collect();
            designs.sort();
            if designs.is_empty() {
                out!(
                    "no design files (*.json) in {}: nothing exported ({} not created)",
                    dir.display(),
                    out.display()
                );
                return Ok(());
            }
            if out.exists() && !out.is_dir() {
                return Err(BadInput(format!(
                    "{}: is a file; batch writes its exports into a folder (-o DIR)",
                    out.display()
                ))
                .into());
            }
            std::fs::create_dir_all(&out)
                .with_context(|| format!("{}: cannot create", out.display()))?;
            // Designs whose exports would have one name (a.json and a.JSON: a.fold twice,
            // the second silently over the first, both counted as exported; A.json and
            // a.json too where the output folder ignores case): the first in name order is
            // exported, the others fail, naming it.
            // (The folder is probed only where two names differ in case alone.)
            let case_pair = {
                let exact: std::collections::HashSet<String> = (designs.iter())
                    .filter_map(|p| p.file_stem().map(|s| s.to_string_lossy().into_owned()))
                    .collect();
                let lower: std::collections::HashSet<String> =
                    exact.iter().map(|s| s.to_lowercase()).collect();
                lower.len() < exact.len()
            };
            let fold_case = case_pair && ignores_case(&out);
            let stem_of = |p: &Path| {
                p.file_stem()
                    .map(|s| {
                        let s = s.to_string_lossy();
                        if fold_case {
                            s.to_lowercase()
                        } else {
                            s.into_owned()
                        }
                    })
                    .unwrap_or_default()
            };
            let mut first_of: std::collections::HashMap<String, PathBuf> = Default::default();
            let clash: Vec<Option<PathBuf>> = designs
                .iter()
                .map(|p| {
                    use std::collections::hash_map::Entry;
                    match first_of.entry(stem_of(p)) {
                        Entry::Occupied(first) => Some(first.get().clone()),
                        Entry::Vacant(slot) => {
                            slot.insert(p.clone());
                            None
                        }
                    }
                })
                .collect();
            let bar = indicatif::ProgressBar::new(designs.len() as u64);
            bar.set_style(
                indicatif::ProgressStyle::with_template("{bar:40} {pos}/{len} {msg}")
                    .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
            );
            // Per design: why its model is not a valid folded form (if it is not) and its notes,
            // or why it was not exported (and whether that was writing its files, not its
            // input: exit status 1 as `export`'s, not 2).
            type Exported = (Option<String>, Vec<String>);
            type Failure = (String, bool);
            let results: Vec<(PathBuf, Result<Exported, Failure>)> = designs
                .par_iter()
                .zip(&clash)
                .map(|(p, clash)| {
                    let r = (|| -> Result<Exported, Failure> {
                        let bad = |e: String| (e, false);
                        let io = |e: String| (e, true);
                        if let Some(first) = clash {
                            return Err(bad(format!(
                                "{}: its exports would have the names of {}'s (file names that differ only in case): rename one of them",
                                p.display(),
                                first.display()
                            )));
                        }
                        let d = read_design(p).map_err(|e| bad(e.to_string()))?;
                        let (m, invalid) =
                            curvefold_engine::par::serial(|| build_checked(p, &d, 0.0))
                                .map_err(|e| bad(e.to_string()))?;
                        let stem = p
                            .file_stem()
                            .map(|s| s.to_string_lossy().into_owned())
                            .unwrap_or_default();
                        // All of a design's files, or none (a read-only one of them left the
                        // others written and the design reported FAILED).
                        let mut staged = Vec::with_capacity(formats.len());
                        for &f in &formats {
                            let options = ExportOptions::default();
                            let bytes = curvefold_formats::export::to_bytes(f, &d, &m, &options)
                                .map_err(|e| bad(e.to_string()))?
                                .bytes;
                            let target = out.join(format!("{stem}.{}", f.extension()));
                            let s = curvefold_formats::stage(&target, &bytes)
                                .map_err(|e| io(format!("{}: {e}", target.display())))?;
                            staged.push((target, s));
                        }
                        for (target, s) in staged {
                            s.commit()
                                .map_err(|e| io(format!("{}: {e}", target.display())))?;
                        }
                        Ok((
                            invalid.as_ref().map(|l| l.describe()),
                            notes_of(&d, &m, invalid.as_ref()),
                        ))
                    })();
                    bar.inc(1);
                    (p.clone(), r)
                })
                .collect();
            bar.finish_and_clear();
            let failed: Vec<_> = results.iter().filter(|r| r.1.is_err()).collect();
            let not_valid = results
                .iter()
                .filter(|r| matches!(r.1, Ok((Some(_), _))))
                .count();
            for (p, r) in &results {
                match r {
                    Ok((invalid, notes)) => {
                        match invalid {
                            None => out!("ok     {}", p.display()),
                            // Exported, as `export` writes it, but the user must not take it
                            // for a foldable design.
                            Some(why) => out!(
                                "INVALID {} (exported; not a valid folded form: {why})",
                                p.display()
                            ),
                        }
                        for n in notes {
                            eprintln!("note: {}: {n}", p.display());
                        }
                    }
                    Err((e, _)) => out!("FAILED {e}"),
                }
            }
            out!(
                "{} design(s), {} exported to {} ({} of them not valid folded forms), {} failed",
                results.len(),
                results.len() - failed.len(),
                out.display(),
                not_valid,
                failed.len()
            );
            if !failed.is_empty() {
                let said = format!("{} of {} designs failed", failed.len(), results.len());
                // Status 1 where a design's files could not be written (as `export`'s), 2
                // where only inputs were bad.
                if failed.iter().any(|r| matches!(r.1, Err((_, true)))) {
                    bail!("{said}");
                }
                return Err(BadInput(said).into());
            }
        }
        Command::Bench { design, runs, json } => {
            let d = read_design(&design)?;
            build_model(&design, &d, 0.0)?;
            if runs == 0 {
                bail!(BadInput("--runs must be at least 1".into()));
            }
            let mut times = Vec::with_capacity(runs);
            for _ in 0..runs.min(50) {
                let _ = std::hint::black_box(recompute(&d));
            }
            for _ in 0..runs {
                let t0 = Instant::now();
                let _ = std::hint::black_box(recompute(&d));
                times.push(t0.elapsed().as_secs_f64() * 1e6);
            }
            times.sort_by(f64::total_cmp);
            let q = |p: f64| times[((times.len() - 1) as f64 * p).round() as usize];
            let median = q(0.5);
            // The folding motion: 100 frames from the flat sheet to the design's range end.
            let range =
                curvefold_engine::motion::foldable_range(&d, curvefold_engine::motion::RANGE_TOL);
            let ts = curvefold_engine::motion::frames(-1.0, range.fold_max, 100);
            let mut frame_times = Vec::with_capacity(ts.len() * 5);
            for _ in 0..5 {
                for &t in &ts {
                    let t0 = Instant::now();
                    let _ = std::hint::black_box(build(&d, t).ok().map(|m| m.crossed_area()));
                    frame_times.push(t0.elapsed().as_secs_f64() * 1e6);
                }
            }
            // Medians of timings (the upper one of an even count).
            let median_of = |mut v: Vec<f64>| {
                v.sort_by(f64::total_cmp);
                v.get(v.len() / 2).copied()
            };
            let frame_median = median_of(frame_times).unwrap_or(f64::NAN);
            // The 100 frames as `motion --frames 100` builds them: on all cores, wall clock
            // until every model is built (freeing them afterwards is not part of it).
            let (mut batch_times, mut with_free) = (Vec::with_capacity(7), Vec::with_capacity(7));
            for _ in 0..7 {
                let t0 = Instant::now();
                let frames = std::hint::black_box(build_frames(&design, &d, &ts));
                batch_times.push(t0.elapsed().as_secs_f64() * 1e3);
                drop(frames);
                with_free.push(t0.elapsed().as_secs_f64() * 1e3);
            }
            let batch_median = median_of(batch_times).unwrap_or(f64::NAN);
            let with_free_median = median_of(with_free).unwrap_or(f64::NAN);
            // RESTRICT drag steps as the GUI makes them: the pointer moves 1 µm further at every
            // step (no step repeats an earlier design), and the last additional crease's middle
            // control point follows it where the cost of the design as it is does not rise
            // (RESTRICT returns the moved design's cost: the next step's reference). One
            // rebuilder for the drag (module `rebuild`: each step rebuilds that crease's side
            // of the primary crease). Two drags, along +x and −x: typically one raises the
            // torsion cost (its steps refused) and the other lowers it until it passes a
            // minimum along that line.
            let restrict: Vec<RestrictBench> = match d.creases.len().checked_sub(1) {
                None => Vec::new(),
                Some(k) => [1.0, -1.0]
                    .iter()
                    .map(|&sign| {
                        use curvefold_engine::adjust::{self, CostKind};
                        let kind = CostKind::Torsion;
                        let mut rb = curvefold_engine::Rebuilder::new();
                        let mut cur = d.clone();
                        let mut before = adjust::cost_with(&mut rb, &cur, k, kind, f64::INFINITY);
                        let (mut taken, mut refused) = (Vec::new(), Vec::new());
                        let p0 = cur.creases[k].control_points[2];
                        for i in 0..runs + 50 {
                            // Where the pointer is: it moves on whether or not the point follows.
                            let to = [p0[0] + sign * 1e-3 * (i + 1) as f64, p0[1]];
                            let t0 = Instant::now();
                            let r =
                                adjust::restrict_move_with(&mut rb, &cur, before, k, 2, to, kind);
                            let moved = match r {
                                Ok((next, true, cost)) => {
                                    (cur, before) = (next, cost);
                                    true
                                }
                                _ => false,
                            };
                            let dt = t0.elapsed().as_secs_f64() * 1e6;
                            if i >= 50 {
                                if moved {
                                    taken.push(dt)
                                } else {
                                    refused.push(dt)
                                }
                            }
                        }
                        let all: Vec<f64> = taken.iter().chain(&refused).copied().collect();
                        RestrictBench {
                            what: format!(
                                "{} point 2 along {}x",
                                d.creases[k].id,
                                if sign > 0.0 { "+" } else { "-" }
                            ),
                            steps: all.len(),
                            taken: taken.len(),
                            median_us: median_of(all).unwrap_or(f64::NAN),
                            taken_median_us: median_of(taken),
                            refused_median_us: median_of(refused),
                        }
                    })
                    .collect(),
            };
            let threads = rayon::current_num_threads();
            if json {
                out!(
                    "{}",
                    serde_json::json!({
                        "recompute_median_us": median,
                        "motion_frame_median_us": frame_median,
                        "motion_100_frames_ms": batch_median,
                        "motion_100_frames_and_free_ms": with_free_median,
                        "motion_100_frames_serial_ms": frame_median * 100.0 / 1000.0,
                        "threads": threads,
                        "recompute_p10_us": q(0.1),
                        "recompute_p90_us": q(0.9),
                        "runs": runs,
                        "what": "build (2D crease, rulings, rigid folding, mesh) + crossed area",
                        "helper_thread": !curvefold_engine::par::disabled(),
                        "restrict_drags": restrict.iter().map(|r| serde_json::json!({
                            "what": r.what,
                            "steps": r.steps,
                            "steps_taken": r.taken,
                            "step_median_us": r.median_us,
                            "taken_step_median_us": r.taken_median_us,
                            "refused_step_median_us": r.refused_median_us,
                        })).collect::<Vec<_>>(),
                    })
                );
            } else {
                out!(
                    "full recompute: median {median:.2} µs (p10 {:.2}, p90 {:.2}) over {runs} runs, {}",
                    q(0.1),
                    q(0.9),
                    if curvefold_engine::par::disabled() {
                        "on one thread"
                    } else {
                        "the two sides of the primary crease on two threads"
                    }
                );
                out!(
                    "motion frame: median {frame_median:.2} µs, one frame at a time (100 frames ≈ {:.2} ms)",
                    frame_median * 0.1
                );
                out!(
                    "100 motion frames as `motion --frames 100` builds them: median {batch_median:.2} ms on {threads} thread(s) ({with_free_median:.2} ms with freeing the models)"
                );
                for r in &restrict {
                    let part = |m: Option<f64>| m.map_or("-".to_string(), |v| format!("{v:.2}"));
                    out!(
                        "RESTRICT drag step (torsion cost, {}, pointer 1 µm further per step): median {:.2} µs over {} steps; {} taken (median {} µs), {} refused (median {} µs)",
                        r.what,
                        r.median_us,
                        r.steps,
                        r.taken,
                        part(r.taken_median_us),
                        r.steps - r.taken,
                        part(r.refused_median_us)
                    );
                }
            }
        }
    }
    Ok(())
}

/// The foldable range as `motion --range --json` prints it: with a design that is not
/// valid at T = 0 a null range (`fold_min`, `fold_max`) and the reason in words.
fn range_json(r: &curvefold_engine::motion::FoldRange) -> serde_json::Value {
    let mut v = serde_json::json!({
        "fold_min": r.fold_min,
        "fold_max": r.fold_max,
        "limited_by": r.limited_max,
        "limited_by_min": r.limited_min,
    });
    if let Some(l) = r.design_invalid() {
        v["fold_min"] = serde_json::Value::Null;
        v["fold_max"] = serde_json::Value::Null;
        v["no_range_reason"] =
            format!("the design itself is not valid at T = 0 ({})", l.describe()).into();
    }
    v
}

/// What `motion --frames` is asked to write.
struct FramesJob {
    n: usize,
    from: f64,
    to: Option<f64>,
    out: PathBuf,
    thickness: f64,
    clean: bool,
    json: bool,
}

/// The file name of motion frame `k` in an output folder.
fn frame_name(k: usize) -> String {
    format!("frame_{k:03}.fold")
}

/// The frame files (`frame_NNN.fold`, any number of digits) in `dir` that a run of `n`
/// frames does not overwrite: left by an earlier, longer run. None when `dir` does not
/// exist yet. Refused where a frame file the run would leave, or overwrite, is not one
/// curvefold wrote.
fn older_frames(dir: &Path, n: usize) -> Result<Vec<PathBuf>, BadInput> {
    let entries = match std::fs::read_dir(dir) {
        Ok(e) => e,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(Vec::new()),
        Err(e) => return Err(BadInput(format!("{}: {e}", dir.display()))),
    };
    let mut older: Vec<PathBuf> = entries
        .filter_map(Result::ok)
        .filter(|e| e.file_type().is_ok_and(|t| !t.is_dir()))
        .filter(|e| {
            let name = e.file_name();
            let Some(digits) = name
                .to_str()
                .and_then(|n| n.strip_prefix("frame_"))
                .and_then(|n| n.strip_suffix(".fold"))
            else {
                return false;
            };
            let is_frame = !digits.is_empty() && digits.bytes().all(|b| b.is_ascii_digit());
            let written = digits
                .parse::<usize>()
                .is_ok_and(|k| k < n && frame_name(k) == name.to_string_lossy());
            is_frame && !written
        })
        .map(|e| e.path())
        .collect();
    older.sort();
    // `--clean` removes only frames curvefold wrote: another program's file of that name
    // is refused, with or without it (a viewer would play it after the new frames).
    if let Some(foreign) = older.iter().find(|p| !written_by_curvefold(p)) {
        return Err(BadInput(format!(
            "{}: holds {}, a frame file that cannot be read as a FOLD file curvefold wrote (no \"file_creator\": \"curvefold …\"): a viewer would play it after the new frames, and --clean removes only curvefold's; move it, or write to another folder",
            dir.display(),
            foreign.file_name().unwrap_or_default().to_string_lossy()
        )));
    }
    // Nor is one this run would overwrite (it was replaced without a word).
    if let Some(foreign) = (0..n)
        .map(|k| dir.join(frame_name(k)))
        .find(|p| p.exists() && !written_by_curvefold(p))
    {
        return Err(BadInput(format!(
            "{}: holds {}, which curvefold did not write (it cannot be read as a FOLD file with \"file_creator\": \"curvefold …\"): this run would overwrite it; move it, or write to another folder",
            dir.display(),
            foreign.file_name().unwrap_or_default().to_string_lossy()
        )));
    }
    Ok(older)
}

/// Whether `path` is a FOLD file that curvefold wrote (its `file_creator`).
fn written_by_curvefold(path: &Path) -> bool {
    let Ok(text) = curvefold_formats::read_text(path) else {
        return false;
    };
    serde_json::from_str::<serde_json::Value>(&text).is_ok_and(|v| {
        v.get("file_creator")
            .and_then(|c| c.as_str())
            .is_some_and(|c| c.starts_with("curvefold "))
    })
}

/// "frame_003.fold .. frame_009.fold" (or the one name) of sorted `files`.
fn file_span(files: &[PathBuf]) -> String {
    let name = |p: &PathBuf| {
        p.file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default()
    };
    // "a .. b" only for a run without gaps (frame_003, 004 and 009 read as 003 .. 009).
    let number = |p: &PathBuf| -> Option<usize> {
        name(p)
            .strip_prefix("frame_")?
            .strip_suffix(".fold")?
            .parse()
            .ok()
    };
    let numbers: Option<Vec<usize>> = files.iter().map(number).collect();
    let run = numbers.is_some_and(|n| n.windows(2).all(|w| w[1] == w[0] + 1));
    match files {
        [] => String::new(),
        [one] => name(one),
        [first, .., last] if run => format!("{} .. {}", name(first), name(last)),
        few if few.len() <= 5 => few.iter().map(name).collect::<Vec<_>>().join(", "),
        [first, .., last] => format!("{} .. {}, with gaps", name(first), name(last)),
    }
}

/// `motion --frames`: builds the frames, writes them (a folder of FOLD files, one FOLD
/// animation or one glTF animation), and notes the frames past the foldable range `r`
/// (as `export` notes what is wrong at its T).
fn motion_frames(
    design: &Path,
    d: &Design,
    r: &curvefold_engine::motion::FoldRange,
    job: FramesJob,
) -> Result<()> {
    let FramesJob {
        n,
        from,
        to,
        out,
        thickness,
        clean,
        json,
    } = job;
    if n == 0 || n > MAX_FRAMES {
        return Err(BadInput(format!("--frames {n}: must be 1 to {MAX_FRAMES}")).into());
    }
    // To the range's end as `motion --range` prints it (rounded inwards to 4 decimals: the
    // last frame at 0.004766 was summed up as "T = … .. 0.0048", past the printed 0.0047).
    let t1 = to.unwrap_or_else(|| r.rounded(4).1);
    for (name, t) in [("--from", from), ("--to", t1)] {
        if !(-1.0..=1.0).contains(&t) {
            return Err(BadInput(format!("{name} {t} is outside [-1, 1]")).into());
        }
    }
    if is_stdout(&out) {
        return Err(BadInput(
            "-o -: motion writes a folder of FOLD frames, a .fold animation or a .gltf animation; to write one frame to standard output use `curvefold export --fold T --format fold -o -`".into(),
        )
        .into());
    }
    let ext = out
        .extension()
        .map(|e| e.to_string_lossy().to_ascii_lowercase());
    let kind = match ext.as_deref() {
        Some("gltf") => "gltf_animation",
        Some("fold") => "fold_animation",
        // A folder named with a dot is taken where it exists already; a new one is refused
        // (`-o frames.obj` made a folder of FOLD files named like an OBJ file).
        Some(e) if !out.is_dir() => {
            return Err(BadInput(format!(
                "{}: motion writes a folder of FOLD frames (a path without an extension), a .fold animation or a .gltf animation, not .{e}",
                out.display()
            ))
            .into());
        }
        // A file where the folder would be ("Not a directory (os error 20)").
        _ if out.exists() && !out.is_dir() => {
            return Err(BadInput(format!(
                "{}: is a file; motion writes a folder of FOLD frames there (or name a .fold or .gltf animation)",
                out.display()
            ))
            .into());
        }
        _ => "folder",
    };
    if thickness > 0.0 && kind != "gltf_animation" {
        eprintln!("note: --thickness applies to a .gltf animation only; not used for FOLD frames");
    }
    let ts = curvefold_engine::motion::frames(from, t1, n);
    // The frames that build are written (a folder's files numbered in order, with no gap);
    // each one that does not is noted.
    let (mut built, mut models, mut failed) = (Vec::new(), Vec::new(), Vec::new());
    for (k, r) in build_frames(design, d, &ts)?.into_iter().enumerate() {
        match r {
            Ok(m) => {
                built.push(k);
                models.push(m);
            }
            Err(e) => failed.push((k, e)),
        }
    }
    if built.is_empty() {
        let (k, why) = &failed[0];
        return Err(BadInput(format!(
            "{}: none of the {n} frame(s) builds, nothing written (frame {k}, T = {:.4}: {why})",
            design.display(),
            ts[*k]
        ))
        .into());
    }
    let written = built.len();
    // An earlier, longer run's frames would be played after these: refused unless --clean.
    let older = if kind == "folder" {
        older_frames(&out, written)?
    } else {
        Vec::new()
    };
    if !older.is_empty() && !clean {
        return Err(BadInput(format!(
            "{}: holds {} frame file(s) of an earlier run that {written} frame(s) would not overwrite ({}): a viewer would play them after the new ones; add --clean to remove them, or write to another folder",
            out.display(),
            older.len(),
            file_span(&older)
        ))
        .into());
    }
    // Frame k's place among the frames written (its file's number), if it was written.
    let file_of = |k: usize| built.iter().position(|&j| j == k);
    match kind {
        "gltf_animation" => {
            let opt = gltf::GltfOptions {
                thickness_mm: thickness,
            };
            let text = gltf::motion(d, &models, &opt).map_err(BadInput::from)?;
            write(&out, text.as_bytes())?;
        }
        "fold_animation" => {
            let v = fold::animation(d, &models);
            write(&out, (serde_json::to_string(&v)? + "\n").as_bytes())?;
        }
        _ => {
            std::fs::create_dir_all(&out)
                .with_context(|| format!("{}: cannot create", out.display()))?;
            // Every frame is written beside its name first and put in its place only once
            // all are: a write that fails half-way (a full disk) leaves the folder as it
            // was (the frames written so far are removed), not frames of two runs.
            let mut staged = Vec::with_capacity(models.len());
            for (k, m) in models.iter().enumerate() {
                let p = out.join(frame_name(k));
                staged.push(
                    curvefold_formats::stage(&p, fold::to_string(d, m).as_bytes())
                        .with_context(|| format!("{}: cannot write", p.display()))?,
                );
            }
            for (k, s) in staged.into_iter().enumerate() {
                s.commit().with_context(|| {
                    format!("{}: cannot write", out.join(frame_name(k)).display())
                })?;
            }
            for p in &older {
                std::fs::remove_file(p)
                    .with_context(|| format!("{}: cannot remove", p.display()))?;
            }
        }
    }
    let built_ts: Vec<f64> = built.iter().map(|&k| ts[k]).collect();
    let invalid: Vec<(usize, curvefold_engine::motion::Limit)> = invalid_frames(&models, &built_ts)
        .into_iter()
        .map(|(i, l)| (built[i], l))
        .collect();
    let problem = |k: usize| {
        invalid
            .iter()
            .find(|(j, _)| *j == k)
            .map(|(_, l)| l.describe())
    };
    let not_built = |k: usize| failed.iter().find(|(j, _)| *j == k).map(|(_, e)| e);
    if json {
        let mut v = range_json(r);
        v["output"] = out.display().to_string().into();
        v["kind"] = kind.into();
        v["frames"] = ts
            .iter()
            .enumerate()
            .map(|(k, &t)| {
                let why = not_built(k)
                    .map(|e| format!("not written: it does not build ({e})"))
                    .or_else(|| problem(k));
                let mut f = serde_json::json!({
                    "index": k,
                    "fold": t,
                    "valid": why.is_none(),
                    "written": not_built(k).is_none(),
                });
                if kind == "folder" {
                    f["file"] = file_of(k).map_or(serde_json::Value::Null, |i| {
                        out.join(frame_name(i)).display().to_string().into()
                    });
                }
                if let Some(why) = why {
                    f["problem"] = why.into();
                }
                f
            })
            .collect();
        v["invalid_frames"] = (invalid.len() + failed.len()).into();
        v["frames_not_written"] = failed.len().into();
        v["removed_older_frames"] = older
            .iter()
            .map(|p| serde_json::Value::from(p.display().to_string()))
            .collect();
        out!("{}", serde_json::to_string_pretty(&v)?);
    }
    // The span of the frames written (with T = 1 not built, `--to 1` said "T = … .. 1.0000").
    let (t_first, t_last) = (built_ts[0], built_ts[built_ts.len() - 1]);
    eprintln!(
        "wrote {written} frame(s), T = {t_first:.4} .. {t_last:.4}, to {}",
        out.display()
    );
    for (k, e) in &failed {
        eprintln!(
            "note: frame {k} (T = {:.4}) is not written: it does not build ({e})",
            ts[*k]
        );
    }
    if !older.is_empty() {
        eprintln!(
            "removed {} older frame file(s) ({})",
            older.len(),
            file_span(&older)
        );
    }
    // Invalid frames on either side of T = 0, each side in one note with what is wrong at
    // the first of them, and what `export --fold T` notes there.
    let (below, above): (Vec<_>, Vec<_>) = invalid.iter().partition(|(k, _)| ts[*k] < 0.0);
    for side in [below, above] {
        let (Some(&&(first, ref limit)), Some(&&(last, _))) = (side.first(), side.last()) else {
            continue;
        };
        // Once a frame is left out, the files are numbered without it: say which is which.
        let written_as = |k: usize| match file_of(k) {
            Some(i) if !failed.is_empty() => format!(", written as frame {i}"),
            _ => String::new(),
        };
        let (which, verb) = if first == last {
            (
                format!("frame {first} (T = {:.4}{})", ts[first], written_as(first)),
                "lies",
            )
        } else {
            let which = format!(
                "{} frames from {first} to {last} (T = {:.4} .. {:.4})",
                side.len(),
                ts[first],
                ts[last]
            );
            (which, "lie")
        };
        let place = match r.design_invalid() {
            Some(_) => {
                "outside any foldable range (the design itself is not valid at T = 0)".to_string()
            }
            None => {
                // Rounded inwards, as `motion --range` prints it.
                let (lo, hi) = r.rounded(4);
                let inside = side.iter().any(|(k, _)| (lo..=hi).contains(&ts[*k]));
                if inside {
                    // The range search checks positions 1/128 apart (and bisects and probes
                    // near its ends): a short invalid stretch between them is not seen.
                    format!(
                        "inside the foldable range T = {lo:.4} .. {hi:.4} (between the positions its search checks)"
                    )
                } else {
                    format!("past the foldable range T = {lo:.4} .. {hi:.4}")
                }
            }
        };
        eprintln!(
            "note: {which} {verb} {place} with no valid folded form (the sheet is shown torn or crossing itself): {}",
            limit.describe()
        );
        let model = file_of(first).map(|i| &models[i]);
        for g in model.iter().flat_map(|m| &m.diagnostics) {
            eprintln!(
                "note: frame {first} (T = {:.4}{}): {}",
                ts[first],
                written_as(first),
                g.message
            );
        }
    }
    Ok(())
}

/// The frames (`models`, built at `ts`) that are not valid folded forms, with why: each
/// frame's own check ([`curvefold_engine::motion::validate`], the check `export` notes and
/// the foldable range ends at), inside the range or past it.
fn invalid_frames(models: &[Model], ts: &[f64]) -> Vec<(usize, curvefold_engine::motion::Limit)> {
    use rayon::prelude::*;
    (0..models.len())
        .into_par_iter()
        .filter_map(|k| {
            curvefold_engine::par::serial(|| curvefold_engine::motion::validate(&models[k], ts[k]))
                .err()
                .map(|l| (k, l))
        })
        .collect()
}

/// One RESTRICT drag of `curvefold bench`.
struct RestrictBench {
    what: String,
    steps: usize,
    taken: usize,
    median_us: f64,
    taken_median_us: Option<f64>,
    refused_median_us: Option<f64>,
}

/// What `export`, `render` and `batch` note about a model: the engine's diagnostics, why
/// its position is not a valid folded form (`invalid`, from [`build_checked`]) and a sheet
/// its faces leave uncovered ([`curvefold_formats::gap_note`]), one line each.
fn notes_of(
    d: &Design,
    model: &Model,
    invalid: Option<&curvefold_engine::motion::Limit>,
) -> Vec<String> {
    let mut notes: Vec<String> = model
        .diagnostics
        .iter()
        .map(|g| g.message.clone())
        .collect();
    if let Some(limit) = invalid {
        notes.push(format!(
            "the exported position is not a valid folded form (the sheet is written torn or crossing itself): {}",
            limit.describe()
        ));
    }
    notes.extend(curvefold_formats::gap_note(d, model));
    notes.extend(curvefold_formats::hole_note(d, model));
    notes
}

/// One full recompute: the model and its crossed area.
fn recompute(d: &Design) -> Option<f64> {
    build(d, 0.0).ok().map(|m| m.crossed_area())
}

/// The metrics' lines of `curvefold metrics`; `trims`: how many the design has.
fn print_metrics(m: &Metrics, trims: usize) {
    out!(
        "vertices {}, edges {}, faces {}",
        m.vertices,
        m.edges,
        m.faces
    );
    out!(
        "angle sum |Σ − 2π|: max {:.3e}°, mean {:.3e}° over {} interior vertices",
        m.angle_sum_max_deg,
        m.angle_sum_mean_deg,
        m.interior_vertices
    );
    out!(
        "flatness: max {:.3e} mm, mean {:.3e} mm (paper Table 2: each vertex from the plane through three others); from the faces' own planes: max {:.3e} mm",
        m.flatness_max_mm,
        m.flatness_mean_mm,
        m.plane_deviation_max_mm
    );
    out!("isometry |2D − 3D|: max {:.3e} mm", m.isometry_max_mm);
    out!("crossed area: {:.6} mm²", m.crossed_area_mm2);
    out!(
        "mesh tear (faces disagreeing about a shared vertex): {:.3e} mm",
        m.tear_mm
    );
    if m.gap_measured {
        out!("uncovered area: {:.3e} mm²", m.gap_area_mm2);
        match m.beyond_cut_mm2 {
            Some(a) if trims > 1 => out!("faces beyond the trims' cuts: {a:.3e} mm²"),
            Some(a) => out!("faces beyond the trim's cut: {a:.3e} mm²"),
            None if trims > 1 => out!(
                "faces beyond the trims' cuts: not measured with {trims} trims (a trim cuts the part the others keep into several pieces)"
            ),
            None => {}
        }
    } else {
        out!(
            "uncovered area: not measured (rulings cross nearly everywhere, or too often to measure)"
        );
    }
    match m.self_intersection_at {
        Some([x, y]) => {
            out!("self-intersection: the folded sheet passes through itself at ({x:.1}, {y:.1}) mm")
        }
        None => out!("self-intersection: none"),
    }
    out!(
        "folded crease vs Frenet–Serret: {:.4} mm; rulings vs eqs 3.6–3.7: {:.4}°",
        m.crease_deviation_mm,
        m.ruling_deviation_deg
    );
}

/// A command-line mistake as one line (clap writes a block with the usage): the message up
/// to its usage part, joined, with where to find help (the subcommand's, when one was
/// named); status 2 like any bad input. Help and version requests print as clap writes them.
fn usage_error(e: clap::Error) -> ExitCode {
    use clap::error::{ContextKind, ContextValue, ErrorKind};
    if matches!(e.kind(), ErrorKind::DisplayHelp | ErrorKind::DisplayVersion)
        || e.kind() == ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand
    {
        let _ = e.print();
        return ExitCode::from(u8::try_from(e.exit_code()).unwrap_or(2));
    }
    let missing = match (e.kind(), e.get(ContextKind::InvalidArg)) {
        (ErrorKind::MissingRequiredArgument, Some(ContextValue::Strings(args))) => {
            Some(missing_arguments(args))
        }
        _ => None,
    };
    let message = missing.unwrap_or_else(|| {
        let text = e.render().to_string();
        let lines: Vec<&str> = text
            .lines()
            .map(str::trim)
            .take_while(|l| !l.starts_with("Usage:"))
            .filter(|l| {
                !l.is_empty() && !l.starts_with("tip:") && !l.starts_with("For more information")
            })
            .collect();
        let message = lines.join(" ");
        message
            .strip_prefix("error: ")
            .unwrap_or(&message)
            .to_string()
    });
    let help = match subcommand_named() {
        Some(sub) => format!("curvefold {sub} --help"),
        None => "curvefold --help".into(),
    };
    eprintln!("curvefold: {message} (see {help})");
    ExitCode::from(2)
}

/// clap's missing arguments `args` in words: an argument group (`<--a <A>|--b <B>>`, as
/// `crease`'s and `trim`'s curve) as "one of --a or --b is required".
fn missing_arguments(args: &[String]) -> String {
    let (groups, single): (Vec<&String>, Vec<&String>) = args
        .iter()
        .partition(|a| a.starts_with('<') && a.ends_with('>') && a.contains('|'));
    let mut parts: Vec<String> = groups
        .iter()
        .map(|g| {
            let names: Vec<&str> = g[1..g.len() - 1]
                .split('|')
                .map(|o| o.split_whitespace().next().unwrap_or(o))
                .collect();
            match names.split_last() {
                Some((last, rest)) if !rest.is_empty() => {
                    format!("one of {} or {last} is required", rest.join(", "))
                }
                _ => format!("{} is required", names.join("")),
            }
        })
        .collect();
    if !single.is_empty() {
        let names: Vec<&str> = single.iter().map(|s| s.as_str()).collect();
        parts.insert(
            0,
            format!(
                "the following required arguments were not provided: {}",
                names.join(", ")
            ),
        );
    }
    parts.join("; ")
}

/// The subcommand named on the command line (the first argument that is one), for the
/// help pointer of a usage mistake.
fn subcommand_named() -> Option<String> {
    use clap::CommandFactory;
    let cmd = Cli::command();
    std::env::args_os().skip(1).find_map(|a| {
        let a = a.to_str()?;
        cmd.get_subcommands()
            .find(|s| s.get_name() == a)
            .map(|s| s.get_name().to_string())
    })
}

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => return usage_error(e),
    };
    match run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            if let Some(b) = e.downcast_ref::<BadInput>() {
                eprintln!("curvefold: {b}");
                ExitCode::from(2)
            } else {
                eprintln!("curvefold: {e:#}");
                ExitCode::from(1)
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A value that rounds to zero prints without a sign; others keep theirs.
    #[test]
    fn fixed_drops_the_sign_of_a_rounded_zero() {
        assert_eq!(fixed(-1e-12, 6), "0.000000");
        assert_eq!(fixed(-0.0, 4), "0.0000");
        assert_eq!(fixed(-0.00051, 3), "-0.001");
        assert_eq!(fixed(2.5, 1), "2.5");
        assert_eq!(fixed(f64::NAN, 2), "NaN");
    }

    /// "a .. b" names a run of frame files without gaps; others are listed (or said to have
    /// gaps): frames 003, 004 and 009 read as "003 .. 009".
    #[test]
    fn file_spans_say_what_is_there() {
        let files = |ns: &[usize]| -> Vec<PathBuf> {
            ns.iter().map(|&k| PathBuf::from(frame_name(k))).collect()
        };
        assert_eq!(file_span(&files(&[])), "");
        assert_eq!(file_span(&files(&[7])), "frame_007.fold");
        assert_eq!(
            file_span(&files(&[2, 3, 4])),
            "frame_002.fold .. frame_004.fold"
        );
        assert_eq!(
            file_span(&files(&[3, 4, 9])),
            "frame_003.fold, frame_004.fold, frame_009.fold"
        );
        assert_eq!(
            file_span(&files(&[1, 2, 3, 5, 7, 8, 9])),
            "frame_001.fold .. frame_009.fold, with gaps"
        );
    }
}
