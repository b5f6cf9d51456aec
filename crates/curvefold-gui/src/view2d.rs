//! The 2D crease-pattern view: sheet, creases, rulings, control points and the start
//! point / start direction handles.

use crate::state::{AppState, crease_point_at};
use curvefold_engine::Side;
use curvefold_engine::model::{Assignment, EdgeKind};
use egui::{Color32, Pos2, Rect, Role, Sense, Stroke, Vec2, WidgetInfo};

/// Mountain crease colour (red).
pub const MOUNTAIN: Color32 = Color32::from_rgb(220, 40, 40);
/// Valley crease colour (blue).
pub const VALLEY: Color32 = Color32::from_rgb(40, 90, 230);
/// Colour of the paper in the crease pattern.
pub const PAPER: Color32 = Color32::from_rgb(250, 248, 240);
/// Left-side ruling colour.
pub const RULING_LEFT: Color32 = Color32::from_rgb(60, 150, 80);
/// Right-side ruling colour.
pub const RULING_RIGHT: Color32 = Color32::from_rgb(200, 130, 40);

/// Accessible label of the start-point handle.
pub const START_HANDLE: &str = "Start point";
/// Accessible label of the start-direction handle.
pub const DIRECTION_HANDLE: &str = "Start direction";
/// Accessible label of the crease-pattern canvas.
pub const CANVAS_2D: &str = "Crease pattern view";

/// Margin of the sheet at the sides of the crease-pattern canvas, points.
pub const MARGIN: f32 = 24.0;
/// Margin above the sheet (a line of the notes of FOLD, TRIM and RESTRICT, from 5 points
/// below the canvas's top, and the handles' reach above the sheet's top edge), points. At 26
/// points the FOLD note covered the handles on the sheet's top edge (the primary's start,
/// R1's first control point on fig10d).
pub const MARGIN_TOP: f32 = 36.0;
/// Margin below the sheet (three lines of warnings, or the build error), points.
pub const MARGIN_BOTTOM: f32 = 62.0;

/// Size of the view's texts (notes, warnings, errors), points.
const TEXT_SIZE: f32 = 14.0;

/// What a pointer position on the crease-pattern view is rounded to, mm (1 µm).
pub const POINTER_RESOLUTION: f64 = 1e-3;

/// Appends a straight line to `mesh`, anti-aliased like egui's own strokes: a solid core
/// `feather` narrower than the stroke, fading to transparent `feather / 2` outside it; a
/// stroke thinner than `feather` is drawn `feather` wide with its alpha scaled down.
pub fn add_segment(mesh: &mut egui::Mesh, [a, b]: [Pos2; 2], stroke: Stroke, feather: f32) {
    let d = b - a;
    let len = d.length();
    if !(len > 1e-6 && len.is_finite()) || stroke.width <= 0.0 {
        return;
    }
    let n = Vec2::new(-d.y, d.x) / len;
    let clear = Color32::TRANSPARENT;
    let i0 = mesh.vertices.len() as u32;
    if stroke.width > feather {
        let inner = n * ((stroke.width - feather) / 2.0);
        let outer = n * ((stroke.width + feather) / 2.0);
        for p in [a, b] {
            mesh.colored_vertex(p + outer, clear);
            mesh.colored_vertex(p + inner, stroke.color);
            mesh.colored_vertex(p - inner, stroke.color);
            mesh.colored_vertex(p - outer, clear);
        }
        for k in 0..3 {
            let (p, q) = (i0 + k, i0 + k + 1);
            mesh.add_triangle(p, q, p + 4);
            mesh.add_triangle(q, q + 4, p + 4);
        }
    } else {
        let color = stroke.color.gamma_multiply(stroke.width / feather);
        let outer = n * feather;
        for p in [a, b] {
            mesh.colored_vertex(p + outer, clear);
            mesh.colored_vertex(p, color);
            mesh.colored_vertex(p - outer, clear);
        }
        for k in 0..2 {
            let (p, q) = (i0 + k, i0 + k + 1);
            mesh.add_triangle(p, q, p + 3);
            mesh.add_triangle(q, q + 3, p + 3);
        }
    }
}

/// Length of the direction handle's arm, screen points.
const ARM: f32 = 45.0;

/// Sheet (mm, y down) ↔ screen mapping with a uniform scale.
#[derive(Clone, Copy, Debug)]
pub struct SheetTransform {
    /// Screen position of the sheet's origin (top-left corner).
    pub origin: Pos2,
    /// Points per mm.
    pub scale: f32,
}

impl SheetTransform {
    /// Fits a `w × h` mm sheet into `rect` with margins: [`MARGIN`] at the sides,
    /// [`MARGIN_TOP`] above (a line of notes) and [`MARGIN_BOTTOM`] below (two lines of
    /// warnings), so that the view's texts are not drawn over the sheet.
    pub fn fit(rect: Rect, w: f64, h: f64) -> Self {
        let inner = Rect::from_min_max(
            rect.min + Vec2::new(MARGIN, MARGIN_TOP),
            rect.max - Vec2::new(MARGIN, MARGIN_BOTTOM),
        );
        let avail = inner.size().max(Vec2::splat(10.0));
        let scale = (avail.x / w.max(1e-9) as f32).min(avail.y / h.max(1e-9) as f32);
        let size = Vec2::new(w as f32, h as f32) * scale;
        Self {
            origin: inner.center() - size / 2.0,
            scale,
        }
    }

    /// The sheet fitted as by [`SheetTransform::fit`], then zoomed by `zoom` (1: as fitted)
    /// about the fitted sheet's centre and panned so that the sheet point `pan` mm from the
    /// sheet's centre lies there: the crease-pattern view as the user navigated it
    /// ([`crate::state::ViewSettings::pattern_zoom`], `pattern_pan`).
    pub fn view(rect: Rect, w: f64, h: f64, zoom: f64, pan: [f64; 2]) -> Self {
        let fit = Self::fit(rect, w, h);
        let scale = fit.scale * zoom as f32;
        let centre = fit.to_screen([0.5 * w, 0.5 * h]);
        let at = Vec2::new((0.5 * w + pan[0]) as f32, (0.5 * h + pan[1]) as f32);
        Self {
            origin: centre - at * scale,
            scale,
        }
    }

    /// Sheet point (mm) to screen.
    pub fn to_screen(&self, p: [f64; 2]) -> Pos2 {
        self.origin + Vec2::new(p[0] as f32, p[1] as f32) * self.scale
    }

    /// Screen point to sheet (mm), rounded to [`POINTER_RESOLUTION`]: what the pointer gives
    /// is far coarser (a point of the screen is 0.1 mm or more of the sheet), and a saved
    /// design then reads `69.713`, not the `69.7127914428711` of an f32 division.
    pub fn to_sheet(&self, p: Pos2) -> [f64; 2] {
        let scale = self.scale as f64;
        let at = |screen: f32, origin: f32| {
            let mm = (screen as f64 - origin as f64) / scale;
            (mm / POINTER_RESOLUTION).round() * POINTER_RESOLUTION
        };
        [at(p.x, self.origin.x), at(p.y, self.origin.y)]
    }
}

/// Draws the crease-pattern view into the remaining space of `ui` and handles its drags.
pub fn show(ui: &mut egui::Ui, st: &mut AppState) {
    ui.horizontal_wrapped(|ui| {
        ui.label("Crease pattern:").on_hover_text(LEGEND_MORE);
        for (name, c) in [
            ("mountain", MOUNTAIN),
            ("valley", VALLEY),
            ("rulings left", RULING_LEFT),
            ("rulings right", RULING_RIGHT),
        ] {
            ui.label(egui::RichText::new(name).color(c).strong());
        }
        // The black lines (a black word would not show on the panel).
        ui.label(egui::RichText::new("edge: black").color(Color32::from_gray(200)))
            .on_hover_text(
                "The sheet's edge, the trims' cuts, and tears: where faces that should meet do not (crossed rulings, a far side left open)",
            );
        // How to navigate, in the legend's row (wrapped under it where narrow): painted over
        // the canvas it covered the handles at the sheet's top edge.
        ui.add(
            egui::Label::new(
                egui::RichText::new(NAVIGATION_HINT)
                    .small()
                    .color(Color32::from_gray(150)),
            )
            .extend(),
        );
    });
    let fold_mode = st.crease_ui.fold_mode;
    let trim_mode = st.crease_ui.trim_mode;
    // FOLD or TRIM: a drag on the canvas draws a stroke.
    let drawing = fold_mode || trim_mode;
    // Drags on the canvas draw (FOLD, TRIM) or pan the view.
    let (rect, canvas) = ui.allocate_exact_size(ui.available_size(), Sense::click_and_drag());
    canvas.widget_info(|| WidgetInfo::labeled(Role::Canvas, true, CANVAS_2D));
    let painter = ui.painter_at(rect);
    painter.rect_filled(rect, 0.0, Color32::from_gray(40));
    let sheet = st.design.sheet;
    let tf = navigate(ui, st, &canvas, rect, drawing);
    let sheet_rect = Rect::from_two_pos(
        tf.to_screen([0.0, 0.0]),
        tf.to_screen([sheet.width, sheet.height]),
    );
    let fallback = if st.model.is_none() {
        primary_from_design(&st.design)
    } else {
        Vec::new()
    };
    if let Some(model) = &st.model {
        let v = &model.vertices_2d;
        let pos = |i: u32| {
            let p = v[i as usize];
            tf.to_screen([p.x, p.y])
        };
        // The paper is the model's faces, so a trimmed-off part is not drawn.
        let mut mesh = egui::Mesh::default();
        for f in &model.faces {
            let i0 = mesh.vertices.len() as u32;
            // A far strip with no folded form (mirrored in space) is shown in red.
            let fill = if mirrored_strip(model, f) {
                MIRRORED
            } else {
                PAPER
            };
            for &k in &f.vertices {
                mesh.colored_vertex(pos(k), fill);
            }
            for k in 1..f.vertices.len().saturating_sub(1) as u32 {
                mesh.add_triangle(i0, i0 + k, i0 + k + 1);
            }
        }
        painter.add(mesh);
        // Where rulings cross, faces are turned over on the sheet, in part (a bow tie's
        // lobe) or whole: the crossed area the metrics count, shaded over the paper.
        let mut crossed = egui::Mesh::default();
        for i in 0..model.faces.len() {
            for lobe in curvefold_engine::overlap::turned_over_loops(&model.face_polygon(i)) {
                let i0 = crossed.vertices.len() as u32;
                for q in &lobe {
                    crossed.colored_vertex(tf.to_screen([q.x, q.y]), CROSSED);
                }
                for k in 1..lobe.len().saturating_sub(1) as u32 {
                    crossed.add_triangle(i0, i0 + k, i0 + k + 1);
                }
            }
        }
        painter.add(crossed);
        // Rulings first, creases over them, boundary last: one anti-aliased mesh (thousands
        // of separate line shapes cost more to tessellate than the rest of the frame).
        let feather = 1.0 / ui.ctx().pixels_per_point();
        let mut lines = egui::Mesh::default();
        for pass in 0..3 {
            for e in &model.edges {
                let (stroke, this_pass) = match e.kind {
                    EdgeKind::Ruling(side) => {
                        let c = if side == Side::Left {
                            RULING_LEFT
                        } else {
                            RULING_RIGHT
                        };
                        (Stroke::new(0.8, c), 0)
                    }
                    EdgeKind::Crease => {
                        let c = match e.assignment {
                            Assignment::Valley => VALLEY,
                            Assignment::Mountain => MOUNTAIN,
                            _ => Color32::GRAY,
                        };
                        (Stroke::new(2.0, c), 1)
                    }
                    EdgeKind::Boundary => (Stroke::new(1.5, Color32::BLACK), 2),
                    // A line inside a face (where a trim's cut follows its curve): no line.
                    EdgeKind::Flat => continue,
                };
                if this_pass != pass || (pass == 0 && !st.view.show_rulings) {
                    continue;
                }
                add_segment(&mut lines, [pos(e.v[0]), pos(e.v[1])], stroke, feather);
            }
        }
        painter.add(lines);
    } else {
        painter.rect_filled(sheet_rect, 0.0, PAPER);
        painter.rect_stroke(
            sheet_rect,
            0.0,
            Stroke::new(1.5, Color32::BLACK),
            egui::StrokeKind::Middle,
        );
        // Without a model the primary crease is still drawn, from the design (its flat form
        // does not depend on the fold), so that the edit that broke the build can be seen
        // and undone by dragging.
        let pts: Vec<Pos2> = fallback.iter().map(|&(_, p)| tf.to_screen(p)).collect();
        painter.add(egui::Shape::dashed_line(
            &pts,
            Stroke::new(2.0, MOUNTAIN),
            6.0,
            4.0,
        ));
    }
    // Texts go last, over everything else (see the end of this function): the build error
    // (wrapped: an engine error is one long line) and the warnings, stacked up from the
    // canvas's bottom left into the margin below the sheet.
    let mut bottom_texts: Vec<(String, Color32)> = Vec::new();
    if let Some(err) = &st.build_error {
        bottom_texts.push((format!("Cannot build the model: {err}"), ERROR));
    }
    // (From the metrics of the model shown only: while a drag or Play defers them, older
    // figures would describe another T or design — Play used to show T = −1's crossings
    // over the whole motion. The shaded faces follow the model meanwhile.)
    let mut warnings: Vec<String> = Vec::new();
    if let Some(m) = st.current_metrics()
        && m.crossed_area_mm2 > 1e-3
    {
        warnings.push(format!(
            "Rulings cross: {} mm² covered twice (shaded; their vertices dotted)",
            three_digits(m.crossed_area_mm2)
        ));
    }
    // A hole (more than fold-check's 0.1 % of the sheet).
    if let Some(m) = st.current_metrics()
        && m.gap_area_mm2 > 1e-3 * sheet.width * sheet.height
    {
        warnings.push(format!(
            "A hole: {:.1} mm² of the sheet covered by no face",
            m.gap_area_mm2
        ));
    }
    // The rings the warnings point at (centre, radius, stroke): painted again over the
    // texts, which would otherwise hide one near the sheet's bottom edge.
    let mut rings: Vec<(Pos2, f32, Stroke)> = Vec::new();
    // Where the folded sheet passes through itself (paper cannot): ringed on the pattern.
    if let Some(m) = st.current_metrics()
        && let Some([x, y]) = m.self_intersection_at
    {
        rings.push((
            tf.to_screen([x, y]),
            11.0,
            Stroke::new(2.0, Color32::from_rgb(255, 120, 60)),
        ));
        warnings.push(format!(
            "The folded sheet passes through itself at ({x:.1}, {y:.1}) mm (ringed)"
        ));
    }
    if let Some(model) = &st.model {
        crossing_vertices(model, &painter, &tf);
        let n: usize = model.creases.iter().map(|c| c.far_mirrored.len()).sum();
        if n > 0 {
            // The strips are often slivers at a crease's end: ringed, too.
            for c in &model.creases {
                for &j in &c.far_mirrored {
                    if let (Some(a), Some(b)) = (c.points_2d.get(j), c.points_2d.get(j + 1)) {
                        let mid = 0.5 * (*a + *b);
                        rings.push((
                            tf.to_screen([mid.x, mid.y]),
                            9.0,
                            Stroke::new(2.0, Color32::from_rgb(220, 40, 40)),
                        ));
                    }
                }
            }
            warnings.push(format!("{n} far strip(s) with no folded form (red rings)"));
        }
        // A far side left open tears the mesh; OPTIMIZE or an edit can leave one behind
        // with nothing else on the pattern to show it.
        // (Mirrored strips, also "not closed", are ringed above.)
        for c in (model.creases.iter()).filter(|c| !c.closed && c.far_mirrored.is_empty()) {
            let at = c.far_problem_at.map(|p| [p.x, p.y]);
            if let Some(p) = at {
                rings.push((
                    tf.to_screen(p),
                    11.0,
                    Stroke::new(2.0, Color32::from_rgb(220, 40, 40)),
                ));
            }
            warnings.push(format!(
                "The far side of crease {} cannot be closed{}: the mesh tears there",
                c.id,
                if at.is_some() { " (red ring)" } else { "" }
            ));
        }
        // A crease folded as a coarse polygon, far from the curve drawn (few rulings reach
        // it): what is cut and scored is that polygon. A ruling folded like a crease (where
        // few rulings reach one), drawn as a ruling.
        for d in model
            .diagnostics
            .iter()
            .filter(|d| d.code == "crease_chords" || d.code == "ruling_folded")
        {
            warnings.push(upper_first(&d.message));
        }
    }
    for &(c, r, stroke) in &rings {
        painter.circle_stroke(c, r, stroke);
    }
    bottom_texts.extend(warnings.into_iter().map(|w| (w, WARNING)));
    for (t, _) in &mut bottom_texts {
        *t = crate::state::gui_words(t);
    }
    let top_texts: Vec<(String, Color32)> = [
        fold_mode.then_some("FOLD: drag on the sheet to draw a crease (right-drag pans)"),
        trim_mode.then_some(TRIM_NOTE),
        st.crease_ui.note.as_deref(),
    ]
    .into_iter()
    .flatten()
    .map(|t| (t.to_string(), NOTE))
    .collect();

    trims(st, &painter, &tf);
    additional_creases(ui, st, &painter, &tf);
    if drawing {
        fold_stroke(ui, st, &canvas, &tf);
    }

    // Control points: select by click (on the model's crease, or on the design's where the
    // model cannot be built).
    let n = st.design.primary.control_points.len();
    {
        // Those beyond the model's crease, where it leaves the sheet, where the crease runs
        // off it (they all sat on its last vertex on the sheet): integrated there.
        let beyond: Vec<(f64, [f64; 2])> = match &st.model {
            Some(model) => off_sheet_points(&st.design, model, (0..n).map(|i| st.control_s(i))),
            None => Vec::new(),
        };
        let mut clicked = None;
        for i in 0..n {
            let s = st.control_s(i);
            let at = match (&st.model, beyond.iter().find(|b| b.0 == s)) {
                (Some(_), Some(b)) => Some(b.1),
                (Some(model), None) => crease_point_at(model, s),
                (None, _) => point_at(&fallback, s),
            };
            let Some(p) = at else {
                continue;
            };
            let c = tf.to_screen(p);
            let r = Rect::from_center_size(c, Vec2::splat(14.0));
            let resp = ui.interact(r, ui.scope_id().with(("cp", i)), Sense::click());
            resp.widget_info(|| {
                WidgetInfo::labeled(Role::Button, true, format!("Control point {i}"))
            });
            if resp.clicked() {
                clicked = Some(i);
            }
            let selected = i == st.selected_cp;
            let (radius, fill) = if selected {
                (6.5, Color32::from_rgb(255, 210, 0))
            } else if resp.hovered() {
                (5.0, Color32::WHITE)
            } else {
                (4.0, Color32::from_gray(230))
            };
            painter.circle(c, radius, fill, Stroke::new(1.2, Color32::BLACK));
        }
        if let Some(i) = clicked {
            st.selected_cp = i;
        }
    }

    // Start point and direction handles.
    let start = st.design.primary.start;
    let sp = tf.to_screen(start);
    let dir = st.design.primary.direction as f32;
    let arm_end = sp + Vec2::new(dir.cos(), dir.sin()) * ARM;

    // In FOLD / TRIM mode the handles do not take drags: the stroke may start on them.
    let handle_sense = if drawing {
        Sense::hover()
    } else {
        Sense::drag()
    };
    let dir_resp = ui.interact(
        Rect::from_center_size(arm_end, Vec2::splat(16.0)),
        ui.scope_id().with("direction_handle"),
        handle_sense,
    );
    dir_resp.widget_info(|| WidgetInfo::labeled(Role::Button, true, DIRECTION_HANDLE));
    let start_resp = ui.interact(
        Rect::from_center_size(sp, Vec2::splat(18.0)),
        ui.scope_id().with("start_handle"),
        handle_sense,
    );
    start_resp.widget_info(|| WidgetInfo::labeled(Role::Button, true, START_HANDLE));

    if start_resp.dragged()
        && let Some(p) = start_resp.interact_pointer_pos()
    {
        let q = tf.to_sheet(p);
        st.design.primary.start = [q[0].clamp(0.0, sheet.width), q[1].clamp(0.0, sheet.height)];
    } else if dir_resp.dragged()
        && let Some(p) = dir_resp.interact_pointer_pos()
    {
        let d = p - sp;
        if d.length() > 2.0 {
            st.design.primary.direction = (d.y as f64).atan2(d.x as f64);
        }
    }

    let handle_col = |r: &egui::Response| {
        if r.dragged() || r.hovered() {
            Color32::from_rgb(255, 210, 0)
        } else {
            Color32::from_rgb(255, 0, 200)
        }
    };
    painter.line_segment([sp, arm_end], Stroke::new(2.0, handle_col(&dir_resp)));
    painter.circle_filled(arm_end, 5.0, handle_col(&dir_resp));
    painter.rect_stroke(
        Rect::from_center_size(sp, Vec2::splat(17.0)),
        2.0,
        Stroke::new(2.5, handle_col(&start_resp)),
        egui::StrokeKind::Middle,
    );
    if start_resp.hovered() || dir_resp.hovered() {
        ui.ctx().set_cursor_icon(egui::CursorIcon::Grab);
    }

    // The texts, over everything, each on a dark band: notes from the top left, the error
    // and warnings up from the bottom left, wrapped to the canvas.
    // A text under the pointer fades, so that the handles it covers can be seen and taken
    // (the texts are painted, not widgets: they never take the pointer).
    let wrap = (rect.width() - 12.0).max(40.0);
    let pointer = ui.input(|i| i.pointer.hover_pos());
    let band = |at: Pos2, galley: &std::sync::Arc<egui::Galley>, color: Color32, fade: bool| {
        let r = Rect::from_min_size(at, galley.size()).expand(2.0);
        let faded = fade || pointer.is_some_and(|p| r.expand(HANDLE_REACH).contains(p));
        let (back, text) = if faded {
            (
                Color32::from_black_alpha(40),
                color.gamma_multiply(TEXT_FADED),
            )
        } else {
            (Color32::from_black_alpha(170), color)
        };
        painter.rect_filled(r, 3.0, back);
        painter.galley_with_override_text_color(at, galley.clone(), text);
    };
    let mut y = rect.top() + 5.0;
    for (t, color) in top_texts {
        let galley = painter.layout(t, egui::FontId::proportional(TEXT_SIZE), color, wrap);
        band(Pos2::new(rect.left() + 6.0, y), &galley, color, false);
        y += galley.size().y + 4.0;
    }
    // The error and warnings ([`bottom_galleys`]) up from the bottom, in at most
    // [`BOTTOM_TEXTS_SHARE`] of the canvas; the pointer on any of them fades them all, so the
    // sheet under them shows.
    let galleys = bottom_galleys(
        &painter,
        &bottom_texts,
        wrap,
        BOTTOM_TEXTS_SHARE * rect.height(),
    );
    let total: f32 = galleys.iter().map(|(g, _)| g.size().y + 4.0).sum();
    let area = Rect::from_min_max(
        Pos2::new(rect.left(), rect.bottom() - 4.0 - total),
        rect.right_bottom(),
    )
    .expand(HANDLE_REACH);
    let fade = pointer.is_some_and(|p| area.contains(p));
    let mut bottom = rect.bottom() - 4.0;
    for (galley, color) in galleys.into_iter().rev() {
        bottom -= galley.size().y;
        band(Pos2::new(rect.left() + 6.0, bottom), &galley, color, fade);
        bottom -= 4.0;
    }
    for (c, r, stroke) in rings {
        painter.circle_stroke(c, r, stroke);
    }
}

/// The crease pattern's error and warnings `texts`, laid out `wrap` points wide: wrapped,
/// unless they would take more than `room` points of height; then each is one line, cut
/// with "…" (at 800 × 600 fig12's four covered 80 % of the sheet), and where any is cut a
/// last line says where to read them whole.
fn bottom_galleys(
    painter: &egui::Painter,
    texts: &[(String, Color32)],
    wrap: f32,
    room: f32,
) -> Vec<(std::sync::Arc<egui::Galley>, Color32)> {
    let layout = |t: &str, color: Color32, one_line: bool| {
        let mut job = egui::text::LayoutJob::simple(
            t.to_string(),
            egui::FontId::proportional(TEXT_SIZE),
            color,
            wrap,
        );
        if one_line {
            job.wrap.max_rows = 1;
            job.wrap.break_anywhere = true;
            job.wrap.overflow_character = Some('…');
        }
        painter.layout_job(job)
    };
    let mut galleys: Vec<_> = (texts.iter())
        .map(|(t, c)| (layout(t, *c, false), *c))
        .collect();
    let height = |g: &[(std::sync::Arc<egui::Galley>, Color32)]| -> f32 {
        g.iter().map(|(g, _)| g.size().y + 4.0).sum()
    };
    if height(&galleys) > room {
        galleys = (texts.iter())
            .map(|(t, c)| (layout(t, *c, true), *c))
            .collect();
        // Where they are cut, where to read them whole (the texts are painted: hovering
        // them shows no tooltip).
        if galleys.iter().any(|(g, _)| g.elided) {
            galleys.push((layout(TEXTS_IN_FULL, NOTE, false), NOTE));
        }
    }
    galleys
}

/// `a` (> 0) with three significant digits, at most four decimals: a crossing of 0.04 mm²
/// read "0.0 mm²", in red.
pub fn three_digits(a: f64) -> String {
    let digits = (2 - a.log10().floor() as i32).clamp(0, 4) as usize;
    format!("{a:.digits$}")
}

/// Under the crease pattern's warnings where they are cut to a line each.
pub const TEXTS_IN_FULL: &str = "(each cut to a line: in full in the panel on the left)";

/// How far (points) around a text on the crease-pattern view the pointer fades it: a
/// handle's half width, so that one partly under the text is seen before it is reached.
const HANDLE_REACH: f32 = 9.0;
/// Opacity of a faded text.
const TEXT_FADED: f32 = 0.25;
/// Most of the crease-pattern view's height its error and warnings take, wrapped; beyond
/// it each is cut to one line.
const BOTTOM_TEXTS_SHARE: f32 = 0.3;

/// How the crease-pattern view is navigated (shown over it).
pub const NAVIGATION_HINT: &str = "scroll: zoom · drag, right-drag: pan · double-click: fit all";

/// Zoom limits of the crease-pattern view, relative to the fitted sheet.
const PATTERN_ZOOM: std::ops::RangeInclusive<f64> = 0.02..=500.0;

/// The crease-pattern view's navigation: the scroll wheel (or a pinch, or ctrl+scroll)
/// zooms about the pointer; a right, middle or shift drag pans, and so does a plain drag
/// outside FOLD and TRIM (where a drag draws); a double-click fits the sheet together with
/// every handle — a control point dragged off the sheet, or off the view, is reached again
/// so. Returns the view's mapping after this frame's input.
fn navigate(
    ui: &egui::Ui,
    st: &mut AppState,
    canvas: &egui::Response,
    rect: Rect,
    drawing: bool,
) -> SheetTransform {
    let (w, h) = (st.design.sheet.width, st.design.sheet.height);
    if canvas.double_clicked() {
        let (zoom, pan) = fit_all(st, rect);
        (st.view.pattern_zoom, st.view.pattern_pan) = (zoom, pan);
    }
    let view = &mut st.view;
    let tf = SheetTransform::view(rect, w, h, view.pattern_zoom, view.pattern_pan);
    let shift = ui.input(|i| i.modifiers.shift);
    if canvas.dragged_by(egui::PointerButton::Secondary)
        || canvas.dragged_by(egui::PointerButton::Middle)
        || (canvas.dragged_by(egui::PointerButton::Primary) && (shift || !drawing))
    {
        // From where the button went down on the drag's first frame (egui starts a drag
        // only past a few points: the view then lagged the pointer by them).
        let from_press = canvas.drag_started().then(|| {
            let press = ui.input(|i| i.pointer.press_origin());
            press.zip(canvas.interact_pointer_pos()).map(|(a, b)| b - a)
        });
        let d = from_press.flatten().unwrap_or_else(|| canvas.drag_delta());
        let s = f64::from(tf.scale);
        view.pattern_pan[0] -= f64::from(d.x) / s;
        view.pattern_pan[1] -= f64::from(d.y) / s;
    }
    // (Over the handles too, which lie on the canvas.)
    if canvas.contains_pointer()
        && let Some(p) = ui.input(|i| i.pointer.hover_pos())
    {
        let (scroll, pinch) = ui.input(|i| (i.smooth_scroll_delta.y, i.zoom_delta()));
        let factor = (f64::from(scroll) * 0.002).exp() * f64::from(pinch);
        let zoom = (view.pattern_zoom * factor).clamp(*PATTERN_ZOOM.start(), *PATTERN_ZOOM.end());
        if zoom != view.pattern_zoom && zoom.is_finite() {
            // Keep the sheet point under the pointer where it is.
            let s = f64::from(tf.scale);
            let q = [
                (f64::from(p.x) - f64::from(tf.origin.x)) / s,
                (f64::from(p.y) - f64::from(tf.origin.y)) / s,
            ];
            let fit = SheetTransform::fit(rect, w, h);
            let centre = fit.to_screen([0.5 * w, 0.5 * h]);
            let s_new = f64::from(fit.scale) * zoom;
            view.pattern_zoom = zoom;
            view.pattern_pan = [
                q[0] - 0.5 * w - (f64::from(p.x) - f64::from(centre.x)) / s_new,
                q[1] - 0.5 * h - (f64::from(p.y) - f64::from(centre.y)) / s_new,
            ];
        }
    }
    SheetTransform::view(rect, w, h, view.pattern_zoom, view.pattern_pan)
}

/// The zoom and pan (see [`SheetTransform::view`]) that fit the sheet and every handle of
/// the design (the additional creases' control points, the primary crease's start) into the
/// crease-pattern view `rect`: the fitted sheet (1, no pan) where they all lie on it.
fn fit_all(st: &AppState, rect: Rect) -> (f64, [f64; 2]) {
    let (w, h) = (st.design.sheet.width, st.design.sheet.height);
    let (mut lo, mut hi) = ([0.0_f64, 0.0], [w, h]);
    let handles = st
        .design
        .creases
        .iter()
        .flat_map(|c| c.control_points)
        .chain([st.design.primary.start]);
    for p in handles.filter(|p| p[0].is_finite() && p[1].is_finite()) {
        for a in 0..2 {
            lo[a] = lo[a].min(p[a]);
            hi[a] = hi[a].max(p[a]);
        }
    }
    let (bw, bh) = (hi[0] - lo[0], hi[1] - lo[1]);
    let zoom = f64::from(SheetTransform::fit(rect, bw, bh).scale)
        / f64::from(SheetTransform::fit(rect, w, h).scale);
    let pan = [
        0.5 * (lo[0] + hi[0]) - 0.5 * w,
        0.5 * (lo[1] + hi[1]) - 0.5 * h,
    ];
    if zoom.is_finite() && zoom > 0.0 {
        (zoom.clamp(*PATTERN_ZOOM.start(), 1.0), pan)
    } else {
        (1.0, [0.0; 2])
    }
}

/// The primary crease on the sheet from the design alone, as (arc length, point) about
/// every millimetre: its flat form follows from k2D (eq. 3.3), whatever the fold. Empty
/// where the design cannot give one (fewer than two control points, a length that is not
/// positive); points that are not finite are left out.
pub fn primary_from_design(design: &curvefold_engine::Design) -> Vec<(f64, [f64; 2])> {
    use curvefold_engine::crease::{CreaseFunctions, integrate_2d};
    let p = &design.primary;
    let len = p.length;
    if p.control_points.len() < 2 || !(len.is_finite() && len > 0.0) {
        return Vec::new();
    }
    let f = CreaseFunctions::new(p);
    let n = (len.ceil() as usize).clamp(2, 4000);
    let at: Vec<f64> = (0..=n).map(|i| len * i as f64 / n as f64).collect();
    let start = curvefold_engine::DVec2::from(p.start);
    integrate_2d(&f, start, p.direction, &at)
        .into_iter()
        .zip(&at)
        .filter(|(q, _)| q.pos.is_finite())
        .map(|(q, &s)| (s, [q.pos.x, q.pos.y]))
        .collect()
}

/// The points of the design's primary crease at the arc lengths `s` that lie beyond the
/// ends of `model`'s crease (where it leaves the sheet): (s, point), by integrating the 2D
/// crease there; none where all lie on the model's crease.
pub fn off_sheet_points(
    design: &curvefold_engine::Design,
    model: &curvefold_engine::Model,
    s: impl Iterator<Item = f64>,
) -> Vec<(f64, [f64; 2])> {
    use curvefold_engine::crease::{CreaseFunctions, integrate_2d};
    let ss = &model.primary.s;
    let (Some(&a), Some(&b)) = (ss.first(), ss.last()) else {
        return Vec::new();
    };
    let mut at: Vec<f64> = s.filter(|&x| x < a || x > b).collect();
    if at.is_empty() {
        return Vec::new();
    }
    at.sort_by(f64::total_cmp);
    let p = &design.primary;
    let f = CreaseFunctions::new(p);
    let start = curvefold_engine::DVec2::from(p.start);
    integrate_2d(&f, start, p.direction, &at)
        .into_iter()
        .zip(at)
        .filter(|(q, _)| q.pos.is_finite())
        .map(|(q, s)| (s, [q.pos.x, q.pos.y]))
        .collect()
}

/// The point at arc length `s` of a polyline given as (arc length, point), increasing;
/// clamped to its ends.
fn point_at(line: &[(f64, [f64; 2])], s: f64) -> Option<[f64; 2]> {
    let i = line.partition_point(|&(x, _)| x < s);
    match (line.get(i.wrapping_sub(1)), line.get(i)) {
        (Some(&(s0, a)), Some(&(s1, b))) => {
            let u = if s1 > s0 { (s - s0) / (s1 - s0) } else { 0.0 };
            Some([a[0] + u * (b[0] - a[0]), a[1] + u * (b[1] - a[1])])
        }
        (None, Some(&(_, b))) => Some(b),
        (Some(&(_, a)), None) => Some(a),
        (None, None) => None,
    }
}

/// What the crease pattern's legend row does not show, on hover of its title.
pub const LEGEND_MORE: &str = "Also drawn: circles, the primary crease's control points (the selected one larger, in yellow); \
the magenta square and arm, its start point and start direction (yellow under the pointer); \
squares on a dashed polygon, an additional crease's control points (teal; orange for the selected crease, whose curve is also shaded in orange); \
dashed violet, the trims' cuts; \
violet shading and dotted vertices, rulings that cross (the sheet covered twice); \
pink fill and red rings, far strips with no folded form or far sides left open";

/// Colour of an additional crease's control polygon.
pub const CREASE_CONTROL: Color32 = Color32::from_rgb(0, 170, 170);
/// Colour of the selected additional crease's control polygon.
pub const CREASE_SELECTED: Color32 = Color32::from_rgb(255, 170, 0);
/// Colour of the FOLD stroke being drawn.
pub const STROKE_COLOR: Color32 = Color32::from_rgb(230, 0, 160);
/// Colour of the TRIM stroke being drawn and of the trim curves.
pub const TRIM_COLOR: Color32 = Color32::from_rgb(140, 60, 220);
/// Hint shown in TRIM mode.
pub const TRIM_NOTE: &str = "TRIM: drag across the sheet, from beyond one edge to beyond another, to cut it (right-drag pans)";

/// Fill of a far strip that has no folded form.
const MIRRORED: Color32 = Color32::from_rgb(240, 150, 140);
/// Shade of the sheet where faces are turned over (rulings cross).
const CROSSED: Color32 = Color32::from_rgba_premultiplied(150, 40, 150, 150);
/// `text` with its first letter in upper case (an engine message opens a sentence).
pub fn upper_first(text: &str) -> String {
    let mut c = text.chars();
    match c.next() {
        Some(f) => f.to_uppercase().chain(c).collect(),
        None => String::new(),
    }
}

/// Colour of the warnings on the canvas.
const WARNING: Color32 = Color32::from_rgb(255, 120, 60);
/// Colour of the build error on the canvas.
const ERROR: Color32 = Color32::from_rgb(255, 90, 90);
/// Colour of the notes (FOLD, TRIM, RESTRICT) on the canvas.
const NOTE: Color32 = Color32::from_rgb(255, 200, 60);

/// Dots on the crease vertices whose rulings cross another ruling of the same strip (the
/// primary's on either side, an additional crease's on its far side): where the crossings
/// start, vertex by vertex.
fn crossing_vertices(
    model: &curvefold_engine::Model,
    painter: &egui::Painter,
    tf: &SheetTransform,
) {
    let dot = |p: curvefold_engine::DVec2| {
        painter.circle_filled(tf.to_screen([p.x, p.y]), 3.5, CROSSED.to_opaque());
    };
    let prim = &model.primary;
    for side in &prim.crossing {
        for (&x, p) in side.iter().zip(&prim.points_2d) {
            if x {
                dot(*p);
            }
        }
    }
    for c in &model.creases {
        for (&x, p) in c.crossing.iter().zip(&c.points_2d) {
            if x {
                dot(*p);
            }
        }
    }
}

/// Whether face `f` is a far strip of an additional crease that closes only as a mirror
/// image in space (`AdditionalCreaseData::far_mirrored`).
pub fn mirrored_strip(model: &curvefold_engine::Model, f: &curvefold_engine::model::Face) -> bool {
    let curvefold_engine::model::FaceKind::Strip(_, j) = f.kind else {
        return false;
    };
    model
        .creases
        .iter()
        .any(|c| c.index == f.crease && c.far_mirrored.contains(&(j as usize)))
}

/// Draws the design's trim curves, dashed (the cut itself is the model's boundary).
fn trims(st: &AppState, painter: &egui::Painter, tf: &SheetTransform) {
    for (i, t) in st.design.trims.iter().enumerate() {
        let pts: Vec<Pos2> = crate::trims::trim_polyline(t, 120)
            .into_iter()
            .map(|p| tf.to_screen(p))
            .collect();
        painter.add(egui::Shape::dashed_line(
            &pts,
            Stroke::new(2.0, TRIM_COLOR),
            8.0,
            5.0,
        ));
        if let Some(&end) = pts.last() {
            painter.text(
                end + Vec2::new(4.0, -4.0),
                egui::Align2::LEFT_BOTTOM,
                format!("trim {}", i + 1),
                egui::FontId::proportional(12.0),
                TRIM_COLOR,
            );
        }
    }
}

/// Accessible label of control point `i` of the crease `id`.
pub fn crease_point_label(id: &str, i: usize) -> String {
    format!("Crease {id} point {i}")
}

/// Draws every additional crease's control polygon and points (the selected one
/// highlighted with its B-spline) and handles clicks (select) and drags (move) on them.
fn additional_creases(
    ui: &mut egui::Ui,
    st: &mut AppState,
    painter: &egui::Painter,
    tf: &SheetTransform,
) {
    use curvefold_engine::bspline::BSpline;
    // In TRIM mode a drag draws the cut, wherever it starts; in FOLD mode a drag that
    // starts on a control point moves it (the points' widgets lie over the canvas and take
    // the drag), anywhere else it draws a crease: reshaping the crease just drawn used to
    // draw a tiny new one. While OPTIMIZE runs a drag on a point is an edit like any other:
    // it stops the search and is kept (with the points deaf to it, it panned the view).
    let sense = if st.crease_ui.trim_mode {
        Sense::hover()
    } else {
        Sense::click_and_drag()
    };
    let mut select = None;
    let mut drag_ended = false;
    let mut moved = None;
    let selected = st.crease_ui.selected;
    // The selected crease last, so that it is on top.
    let n = st.design.creases.len();
    let order: Vec<usize> = (0..n)
        .filter(|&k| k != selected)
        .chain((selected < n).then_some(selected))
        .collect();
    for k in order {
        let c = &st.design.creases[k];
        let is_sel = k == selected;
        let col = if is_sel {
            CREASE_SELECTED
        } else {
            CREASE_CONTROL
        };
        let pts: Vec<Pos2> = c.control_points.iter().map(|&p| tf.to_screen(p)).collect();
        if is_sel {
            let curve = BSpline::new(
                c.control_points
                    .map(|p| curvefold_engine::DVec2::new(p[0], p[1])),
            );
            let line: Vec<Pos2> = (0..=90)
                .map(|i| {
                    let q = curve.point(3.0 * i as f64 / 90.0);
                    tf.to_screen([q.x, q.y])
                })
                .collect();
            painter.add(egui::Shape::line(
                line,
                Stroke::new(6.0, Color32::from_rgba_unmultiplied(255, 200, 0, 90)),
            ));
        }
        painter.add(egui::Shape::dashed_line(
            &pts,
            Stroke::new(if is_sel { 1.5 } else { 1.0 }, col),
            6.0,
            4.0,
        ));
        for (i, &p) in pts.iter().enumerate() {
            let resp = ui.interact(
                Rect::from_center_size(p, Vec2::splat(12.0)),
                ui.scope_id().with(("crease_cp", &c.id, i)),
                sense,
            );
            resp.widget_info(|| {
                WidgetInfo::labeled(Role::Button, true, crease_point_label(&c.id, i))
            });
            if resp.clicked() || resp.drag_started() {
                select = Some(k);
            }
            drag_ended |= resp.drag_stopped();
            if resp.dragged()
                && let Some(pp) = resp.interact_pointer_pos()
            {
                moved = Some((k, i, tf.to_sheet(pp)));
            }
            let active = resp.dragged() || resp.hovered();
            let r = if active {
                5.5
            } else if is_sel {
                4.5
            } else {
                3.5
            };
            painter.rect(
                Rect::from_center_size(p, Vec2::splat(2.0 * r)),
                1.0,
                if active { Color32::WHITE } else { col },
                Stroke::new(1.0, Color32::BLACK),
                egui::StrokeKind::Middle,
            );
            if active {
                ui.ctx().set_cursor_icon(egui::CursorIcon::Grab);
            }
        }
        let mid = BSpline::new(
            c.control_points
                .map(|p| curvefold_engine::DVec2::new(p[0], p[1])),
        )
        .point(1.5);
        {
            let p = tf.to_screen([mid.x, mid.y]);
            painter.text(
                p + Vec2::new(6.0, -6.0),
                egui::Align2::LEFT_BOTTOM,
                &c.id,
                egui::FontId::proportional(12.0),
                col,
            );
        }
    }
    if let Some(k) = select {
        st.crease_ui.selected = k;
    }
    if drag_ended {
        st.end_crease_drag();
    }
    if let Some((k, i, to)) = moved
        && st.design.creases[k].control_points[i] != to
    {
        st.move_crease_point(k, i, to);
    }
}

/// FOLD / TRIM mode: records the stroke while the canvas is dragged, shows it, and adds
/// the crease (FOLD) or the trim (TRIM) on release.
fn fold_stroke(ui: &egui::Ui, st: &mut AppState, canvas: &egui::Response, tf: &SheetTransform) {
    // Other drags pan the view (see `navigate`).
    let shift = ui.input(|i| i.modifiers.shift);
    let primary = canvas.dragged_by(egui::PointerButton::Primary)
        || canvas.drag_stopped_by(egui::PointerButton::Primary);
    if shift {
        st.crease_ui.stroke.clear();
    }
    if !primary || shift {
        return;
    }
    if canvas.drag_started() {
        st.crease_ui.stroke.clear();
        if let Some(p) = ui.ctx().input(|i| i.pointer.press_origin()) {
            st.crease_ui.stroke.push(tf.to_sheet(p));
        }
    }
    if (canvas.dragged() || canvas.drag_stopped())
        && let Some(p) = canvas.interact_pointer_pos()
    {
        let q = tf.to_sheet(p);
        let far = st.crease_ui.stroke.last().is_none_or(|l| {
            let (dx, dy) = (l[0] - q[0], l[1] - q[1]);
            (dx * dx + dy * dy).sqrt() * tf.scale as f64 > 1.0
        });
        if far {
            st.crease_ui.stroke.push(q);
        }
    }
    let pts: Vec<Pos2> = st
        .crease_ui
        .stroke
        .iter()
        .map(|&p| tf.to_screen(p))
        .collect();
    let trim = st.crease_ui.trim_mode;
    if pts.len() >= 2 {
        let col = if trim { TRIM_COLOR } else { STROKE_COLOR };
        ui.painter()
            .add(egui::Shape::line(pts, Stroke::new(2.5, col)));
    }
    if canvas.drag_stopped() {
        let stroke = std::mem::take(&mut st.crease_ui.stroke);
        if trim {
            st.finish_trim(&stroke);
        } else {
            st.finish_stroke(&stroke);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Control points beyond where the crease leaves the sheet are placed on the crease
    /// continued off it (they all sat on its last vertex on the sheet), the others not.
    #[test]
    fn control_points_off_the_sheet_are_on_the_crease_continued() {
        let mut d = crate::state::default_design();
        d.primary.length = 2000.0;
        let model = curvefold_engine::build(&d, 0.0).expect("it builds");
        let last = *model.primary.s.last().unwrap();
        let s: Vec<f64> = (0..7).map(|i| d.primary.control_s(i)).collect();
        let off = off_sheet_points(&d, &model, s.iter().copied());
        let beyond: Vec<f64> = s.iter().copied().filter(|&x| x > last).collect();
        assert!(
            !beyond.is_empty() && beyond.len() < 7,
            "premise: {beyond:?}"
        );
        assert_eq!(off.iter().map(|o| o.0).collect::<Vec<_>>(), beyond);
        // (A 2 000 mm crease of radius about 100 mm winds back over the sheet: the model's is
        // its longest stretch on it.)
        let whole = primary_from_design(&d);
        let end = model.primary.points_2d.last().unwrap();
        for (x, p) in off {
            assert!(
                (p[0] - end.x).hypot(p[1] - end.y) > 1.0,
                "{x}: at the last vertex"
            );
            // The same as the whole crease integrated (at 1 mm steps, interpolated).
            let q = point_at(&whole, x).unwrap();
            assert!(
                (p[0] - q[0]).hypot(p[1] - q[1]) < 0.01,
                "{x}: {p:?} vs {q:?}"
            );
        }
        // A crease on the sheet has none.
        let fig10d = crate::state::default_design();
        let m = curvefold_engine::build(&fig10d, 0.0).unwrap();
        assert!(
            off_sheet_points(&fig10d, &m, (0..7).map(|i| fig10d.primary.control_s(i))).is_empty()
        );
    }

    #[test]
    fn pointer_positions_become_whole_micrometres() {
        let tf = SheetTransform::fit(
            Rect::from_min_size(Pos2::ZERO, Vec2::new(613.0, 577.0)),
            200.0,
            200.0,
        );
        for (x, y) in [(123.456_f32, 321.987_f32), (300.3, 41.7), (77.77, 500.01)] {
            let q = tf.to_sheet(Pos2::new(x, y));
            for v in q {
                let um = v * 1e3;
                assert!(
                    (um - um.round()).abs() < 1e-6,
                    "{v} is not a whole number of µm"
                );
                // Printed as a design file prints it: at most three decimals.
                let text = format!("{v}");
                let decimals = text.split('.').nth(1).map_or(0, str::len);
                assert!(decimals <= 3, "{text}");
            }
            // Still where the pointer is, to within the rounding.
            let back = tf.to_screen(q);
            assert!(
                (back.x - x).abs() < 0.01 && (back.y - y).abs() < 0.01,
                "{back:?}"
            );
        }
    }

    #[test]
    fn mirrored_far_strips_are_the_faces_drawn_red() {
        let d: curvefold_engine::Design =
            serde_json::from_str(include_str!("../../../examples/fig10e.json")).unwrap();
        let m = curvefold_engine::build(&d, 0.0).unwrap();
        let listed: usize = m.creases.iter().map(|c| c.far_mirrored.len()).sum();
        assert!(listed > 0, "premise: fig10e has mirrored far strips");
        let red = m.faces.iter().filter(|f| mirrored_strip(&m, f)).count();
        assert_eq!(red, listed, "one red face per mirrored strip");
        let d: curvefold_engine::Design =
            serde_json::from_str(include_str!("../../../examples/fig10d.json")).unwrap();
        let m = curvefold_engine::build(&d, 0.0).unwrap();
        assert!(!m.faces.iter().any(|f| mirrored_strip(&m, f)));
    }
}

#[cfg(test)]
mod digit_tests {
    use super::{Color32, TEXTS_IN_FULL, WARNING, bottom_galleys};

    #[test]
    fn small_areas_keep_their_digits() {
        let cases = [
            (0.04, "0.0400"),
            (0.5, "0.500"),
            (5.0, "5.00"),
            (2468.5, "2468"),
            (0.00012, "0.0001"),
        ];
        for (a, want) in cases {
            assert_eq!(super::three_digits(a), want);
        }
    }

    /// Warnings that would take more than their room are cut to a line each, and a last
    /// line says where they are whole (they are painted: no tooltip shows them); those that
    /// fit are wrapped whole, with no such line.
    #[test]
    fn warnings_cut_to_a_line_say_where_they_are_whole() {
        let ctx = egui::Context::default();
        let long = "Crease L1: folds as straight chords between the 39 ruling(s) that reach it, up to 3.6 mm from its drawn curve near (21.7, 164.1) mm: move it across more rulings".to_string();
        let texts: Vec<(String, Color32)> = (0..6).map(|_| (long.clone(), WARNING)).collect();
        let mut seen = Vec::new();
        let mut out = ctx.run_ui(egui::RawInput::default(), |ui| {
            let painter = ui.painter().clone();
            for room in [60.0, 10_000.0] {
                let g = bottom_galleys(&painter, &texts, 300.0, room);
                seen.push((
                    g.len(),
                    g.iter().filter(|(g, _)| g.elided).count(),
                    g.last().map(|(g, _)| g.text().to_string()),
                    g.iter().all(|(g, _)| g.rows.len() == 1),
                ));
            }
        });
        // (Fonts were made: their texture is not uploaded anywhere here.)
        out.textures_delta.clear();
        let (n, cut, last, _) = seen[0].clone();
        assert_eq!((n, cut), (7, 6));
        assert_eq!(last.as_deref(), Some(TEXTS_IN_FULL));
        let (n, cut, _, one_row) = seen[1].clone();
        assert_eq!((n, cut, one_row), (6, 0, false));
    }
}
