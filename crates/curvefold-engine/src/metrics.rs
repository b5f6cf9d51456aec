//! Developability and validity measures of a model (paper §4.2 and more).

use crate::crease::{CreaseFunctions, Frame3, integrate_frenet};
use crate::design::Design;
use crate::model::{Model, signed_area};
use glam::{DVec2, DVec3};
use std::collections::HashMap;
use std::f64::consts::TAU;

/// Measures of one model. Lengths mm, areas mm², angles degrees (these are for people).
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Metrics {
    /// Vertices of the model.
    pub vertices: usize,
    /// Edges of the model.
    pub edges: usize,
    /// Faces of the model.
    pub faces: usize,
    /// Interior vertices (not on the sheet's boundary) whose angle sum is measured.
    pub interior_vertices: usize,
    /// Largest |Σ corner angles − 2π| over interior vertices in the folded form, degrees
    /// (paper Table 1, at every interior vertex).
    pub angle_sum_max_deg: f64,
    /// Mean of the same, degrees.
    pub angle_sum_mean_deg: f64,
    /// Largest distance of a face vertex from the plane through the face's next three
    /// vertices, mm (paper Table 2).
    pub flatness_max_mm: f64,
    /// Mean of the same, mm.
    pub flatness_mean_mm: f64,
    /// Largest distance of a face's vertex from the plane the face's rigid placement puts it
    /// in, mm: the same flatness without the paper's measure's ill-conditioning (the plane
    /// through three vertices of which two nearly coincide, as where two rulings end
    /// 0.01 mm apart on the sheet's edge, is barely defined: that measure then reads 1e-7 mm
    /// on a face within 1e-11 mm of its plane).
    pub plane_deviation_max_mm: f64,
    /// Largest |distance in the crease pattern − distance folded| between two vertices of
    /// one face, mm.
    pub isometry_max_mm: f64,
    /// Crease-pattern area covered more than once (crossed rulings), mm².
    pub crossed_area_mm2: f64,
    /// Sheet area not covered by any face, mm² (sheet area − face area when nothing
    /// overlaps); 0 where it is not measured ([`Metrics::gap_measured`]).
    pub gap_area_mm2: f64,
    /// Whether `gap_area_mm2` was measured: not where rulings cross nearly everywhere or
    /// all along a finely sampled crease ([`uncovered_area`], [`MAX_COVERAGE_WORK`]),
    /// whose exact union took seconds.
    pub gap_measured: bool,
    /// Area of the faces beyond the sheet's outline after its trim, mm²: what they cover
    /// past the cut (their area less the kept region's, where nothing overlaps). `None`
    /// (JSON null) where it is not measured: without a trim, with several that cannot be
    /// intersected (their kept area is then the faces' own, see [`Model::kept_area`]), and
    /// where [`Metrics::gap_measured`] is false. A face the cut crosses must end on the cut: one cut along a chord instead
    /// reads as area here. A net figure, as [`Metrics::gap_area_mm2`] is: a hole elsewhere
    /// of the same area cancels it.
    pub beyond_cut_mm2: Option<f64>,
    /// Largest distance between the folded primary crease and the Frenet–Serret
    /// integration of its k and τ (eq. 3.2), mm.
    pub crease_deviation_mm: f64,
    /// Largest angle between a folded ruling and the ruling of eqs 3.6–3.7 on the
    /// Frenet–Serret crease, degrees.
    pub ruling_deviation_deg: f64,
    /// Largest miss of the degree-4 vertex solve, radians (0 when the folded form exists).
    pub closure_miss_rad: f64,
    /// Largest gap between two faces' copies of a shared vertex, mm: 0 for an intact mesh;
    /// positive where rulings cross or an additional crease's far side does not close.
    pub tear_mm: f64,
    /// Where on the crease pattern (mm) the folded sheet passes through itself, if it does
    /// ([`crate::collide::first_piercing`]).
    pub self_intersection_at: Option<[f64; 2]>,
}

fn angle(a: DVec3, b: DVec3) -> f64 {
    a.cross(b).length().atan2(a.dot(b))
}

fn plane_distance(p: DVec3, a: DVec3, b: DVec3, c: DVec3) -> f64 {
    let n = (b - a).cross(c - a);
    let l = n.length();
    if l == 0.0 {
        0.0
    } else {
        (p - a).dot(n).abs() / l
    }
}

/// The part of the sheet (after its trims) that no face of `model` covers, mm²: a hole
/// (fig12's L2 leaves one, where a far ruling runs back across its own crease). What
/// [`evaluate`] reports as `gap_area_mm2`, without the rest of its work (the exports' notes
/// need only this); `None` where rulings cross nearly everywhere (more turned-over fan
/// triangles than the crossed area measures exactly, [`crate::overlap::MAX_EXACT_TRIANGLES`]
/// twice over), or all along a finely sampled crease ([`MAX_COVERAGE_WORK`]): the exact
/// union then costs seconds (4 s on a fuzzed 1 mm coil).
pub fn uncovered_area(model: &Model) -> Option<f64> {
    let v2 = &model.vertices_2d;
    if too_crossed(model) {
        return None;
    }
    let face_area: f64 = (model.faces.iter())
        .map(|f| {
            let poly: Vec<DVec2> = f.vertices.iter().map(|&v| v2[v as usize]).collect();
            signed_area(&poly)
        })
        .sum();
    coverage(model, face_area, model.crossed_area()).map(|c| c.0)
}

/// Most triangle sections the union of [`uncovered_area`] sweeps (summed over its slabs)
/// before it gives up: ~0.1–0.2 s. The examples need at most 31 799 (fig10d-perturbed),
/// fig10d sampled at 0.1 mm 128 265; fuzzed designs whose rulings cross all along a
/// finely sampled crease took 1–2 s per measure (9.5e6–4.1e7), and `export` measures twice.
pub const MAX_COVERAGE_WORK: usize = 4_000_000;

/// Whether rulings cross nearly everywhere: more turned-over fan triangles than the crossed
/// area measures exactly, twice over (see [`uncovered_area`]).
fn too_crossed(model: &Model) -> bool {
    let flipped = (0..model.faces.len())
        .flat_map(|i| crate::overlap::fan(&model.face_polygon(i)).collect::<Vec<_>>())
        .filter(crate::overlap::Tri::is_flipped)
        .count();
    flipped > 2 * crate::overlap::MAX_EXACT_TRIANGLES
}

/// [`uncovered_area`] and [`Metrics::beyond_cut_mm2`] given the faces' summed signed area
/// and the crossed area; `None` where the union would cost more than
/// [`MAX_COVERAGE_WORK`].
fn coverage(model: &Model, face_area: f64, crossed: f64) -> Option<(f64, f64)> {
    // Without crossings the faces' areas add up to what they cover; with them, the area
    // the faces cover is their exact union (each face as the polygon it is). What is missing
    // is a hole; it used to be reported as 0 wherever rulings crossed.
    //
    // Faces overlap only where rulings cross, over turned-over fan triangles (the premise of
    // the case without crossings): a face whose bounding box meets none of theirs covers its
    // own area, once, and only the faces around the crossings go into the union. Every face
    // of the union swept made `export` of a 0.5 mm-spaced fig10d take seconds.
    let covered = if crossed == 0.0 {
        face_area
    } else {
        use crate::overlap::Tri;
        let fans: Vec<Vec<Tri>> = (0..model.faces.len())
            .map(|i| crate::overlap::fan(&model.face_polygon(i)).collect())
            .collect();
        type Bounds = (DVec2, DVec2);
        let bounds = |t: &[Tri]| -> Bounds { crate::trim::bounds(t.iter().flat_map(|t| t.0)) };
        let flipped: Vec<Bounds> = (fans.iter().flatten())
            .filter(|t| t.is_flipped())
            .map(|t| bounds(std::slice::from_ref(t)))
            .collect();
        // Bounding boxes that touch count as meeting (faces share edges and vertices).
        let meets = |(lo, hi): Bounds, (a, b): Bounds| {
            lo.x <= b.x && a.x <= hi.x && lo.y <= b.y && a.y <= hi.y
        };
        let (near, away): (Vec<Vec<Tri>>, Vec<Vec<Tri>>) = fans
            .into_iter()
            .partition(|f| !f.is_empty() && flipped.iter().any(|&b| meets(bounds(f), b)));
        let away_area: f64 = (away.iter().flatten()).map(Tri::signed_area).sum();
        away_area + crate::overlap::winding_area(&near, |w| w != 0, MAX_COVERAGE_WORK)?
    };
    let sheet_area = if model.kept_area.is_finite() {
        model.kept_area
    } else {
        face_area
    };
    Some((
        (sheet_area - covered).max(0.0),
        (covered - sheet_area).max(0.0),
    ))
}

/// Measures `model`, built from `design`.
pub fn evaluate(design: &Design, model: &Model) -> Metrics {
    let v2 = &model.vertices_2d;
    let v3 = &model.vertices_3d;
    // Interior vertices: not on an edge that only one face uses.
    let mut edge_use: HashMap<(u32, u32), u32> = HashMap::new();
    for f in &model.faces {
        let m = f.vertices.len();
        for i in 0..m {
            let (a, b) = (f.vertices[i], f.vertices[(i + 1) % m]);
            *edge_use.entry((a.min(b), a.max(b))).or_default() += 1;
        }
    }
    let mut on_boundary = vec![false; v2.len()];
    for (&(a, b), &c) in &edge_use {
        if c == 1 {
            on_boundary[a as usize] = true;
            on_boundary[b as usize] = true;
        }
    }
    let mut corner_sum = vec![0.0; v2.len()];
    let (mut iso, mut flat_max, mut flat_sum, mut nflat) = (0.0_f64, 0.0_f64, 0.0, 0usize);
    let mut plane_dev = 0.0_f64;
    let mut face_area = 0.0;
    for f in &model.faces {
        let p2: Vec<DVec3> = f
            .vertices
            .iter()
            .map(|&v| v2[v as usize].extend(0.0))
            .collect();
        let p3: Vec<DVec3> = f.vertices.iter().map(|&v| v3[v as usize]).collect();
        let m = p2.len();
        let (o, n) = (f.placement.o3, f.placement.normal());
        for p in &p3 {
            plane_dev = plane_dev.max((*p - o).dot(n).abs());
        }
        for i in 0..m {
            for j in i + 1..m {
                iso = iso.max(((p2[i] - p2[j]).length() - (p3[i] - p3[j]).length()).abs());
            }
            if m >= 4 {
                let d = plane_distance(p3[i], p3[(i + 1) % m], p3[(i + 2) % m], p3[(i + 3) % m]);
                flat_max = flat_max.max(d);
                flat_sum += d;
                nflat += 1;
            }
            let v = f.vertices[i] as usize;
            if !on_boundary[v] {
                corner_sum[v] += angle(p3[(i + m - 1) % m] - p3[i], p3[(i + 1) % m] - p3[i]);
            }
        }
        let poly: Vec<DVec2> = f.vertices.iter().map(|&v| v2[v as usize]).collect();
        face_area += signed_area(&poly);
    }
    let devs: Vec<f64> = (0..v2.len())
        .filter(|&v| !on_boundary[v] && corner_sum[v] > 0.0)
        .map(|v| (corner_sum[v] - TAU).abs().to_degrees())
        .collect();
    let crossed = model.crossed_area();
    let gap = if too_crossed(model) {
        None
    } else {
        coverage(model, face_area, crossed)
    };

    // Reference: the Frenet–Serret crease from the same start frame (the build starts its
    // rigid folding from this integration where the crease enters the sheet late) and the
    // rulings of eqs 3.6–3.7 on it.
    let f = CreaseFunctions::new(&design.primary);
    let c = &model.primary;
    let start = Frame3::start(DVec2::from(design.primary.start), design.primary.direction);
    let frames = integrate_frenet(&f, model.fold, start, &c.s);
    let mut crease_dev = 0.0_f64;
    let mut ruling_dev = 0.0_f64;
    for (i, fr) in frames.iter().enumerate() {
        crease_dev = crease_dev.max((fr.x - c.points_3d[i]).length());
        for side in crate::crease::Side::BOTH {
            let si = crate::model::side_index(side);
            let b = c.beta[i].get(side);
            let r = c.samples[i].ruling_3d(side, b, fr.t, fr.n, fr.b);
            ruling_dev = ruling_dev.max(angle(r, c.rulings_3d[si][i]).to_degrees());
        }
    }
    Metrics {
        vertices: v2.len(),
        edges: model.edges.len(),
        faces: model.faces.len(),
        interior_vertices: devs.len(),
        angle_sum_max_deg: devs.iter().copied().fold(0.0, f64::max),
        angle_sum_mean_deg: if devs.is_empty() {
            0.0
        } else {
            devs.iter().sum::<f64>() / devs.len() as f64
        },
        flatness_max_mm: flat_max,
        flatness_mean_mm: if nflat == 0 {
            0.0
        } else {
            flat_sum / nflat as f64
        },
        plane_deviation_max_mm: plane_dev,
        isometry_max_mm: iso,
        crossed_area_mm2: crossed,
        gap_area_mm2: gap.map_or(0.0, |g| g.0),
        gap_measured: gap.is_some(),
        beyond_cut_mm2: gap
            .filter(|_| !design.trims.is_empty() && model.kept_area_of_outline)
            .map(|g| g.1),
        crease_deviation_mm: crease_dev,
        ruling_deviation_deg: ruling_dev,
        closure_miss_rad: model.closure_miss,
        tear_mm: model.tear_mm,
        self_intersection_at: crate::collide::first_piercing(model).map(|p| [p.at.x, p.at.y]),
    }
}
