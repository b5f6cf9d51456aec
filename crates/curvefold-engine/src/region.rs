//! Meshing of the strips between creases, and the far side of additional creases.
//!
//! A *source* is a crease polyline whose vertices each send one ruling into a *region* of
//! the sheet (one side of the primary crease, or the far side of an additional crease). The
//! region is bounded by the source, the sheet's edge and, possibly, the next crease outwards,
//! where the rulings end. [`Mesh::region`] cuts the rulings, walks the region's outer
//! boundary and makes its faces, each a polygon with the rigid placement of the strip it
//! belongs to; the next crease's vertices are where the rulings hit it.

use crate::bspline::BSpline;
use crate::fasthash::{FastMap, FastSet};
use crate::model::{EdgeKind, Face, FaceKind, VertexId};
use crate::rigid::Rigid;
use crate::sheet::Rect;
use glam::{DVec2, DVec3};
use std::f64::consts::FRAC_PI_2;

/// Merge distance for points on the sheet's boundary, mm. (A merged point is off one of the
/// rulings by up to this, so the faces placing it disagree by this × their dihedral angle:
/// 1e-6 mm measurably broke isometry at 1e-9 mm.)
const MERGE: f64 = 1e-9;

/// Faces that place a shared vertex at most this far apart (mm) share it: the gap is
/// round-off of the far-side solve (up to ~2e-9 mm at 1 mm sampling), reported in
/// [`Mesh::tear`] (above [`MERGE`]) but not a tear in the mesh. Beyond it the later face gets its own copy of the vertex
/// (the sheet tears in space).
pub const WELD: f64 = 1e-6;

/// Resolution of the boundary's index, per mm of perimeter.
const KEY_SCALE: f64 = 1e9;

/// Index keys to search either side of a point for merging.
const KEY_REACH: u64 = (MERGE * KEY_SCALE) as u64 + 2;

/// A crease polyline with one ruling per vertex into a region.
#[derive(Clone, Debug)]
pub struct Source {
    /// Index of the crease (0 = primary, k = `design.creases[k - 1]`).
    pub crease: u16,
    /// Crease id (`P`, `L1`, …).
    pub id: String,
    /// Vertex ids of the polyline's vertices that carry rulings.
    pub ids: Vec<VertexId>,
    /// Their flat positions, mm.
    pub p2: Vec<DVec2>,
    /// Their folded positions, mm.
    pub p3: Vec<DVec3>,
    /// Unit flat ruling directions, into the region.
    pub dir2: Vec<DVec2>,
    /// Unit folded ruling directions.
    pub dir3: Vec<DVec3>,
    /// Placement of the strip between rulings j and j + 1.
    pub maps: Vec<Rigid>,
    /// Placement of the caps before the first and after the last ruling.
    pub caps: [Rigid; 2],
    /// The polyline's end points on the sheet's edge (vertex, flat point); equal to the
    /// first / last vertex when the polyline itself ends on the edge.
    pub ends: [(VertexId, DVec2); 2],
    /// Whether the region lies on the left (+90° from the polyline's direction).
    pub region_left: bool,
    /// Kind of the ruling edges.
    pub ruling_kind: EdgeKind,
    /// For an additional crease: how its far side was closed (`None`: it could not be).
    pub far: Option<FarStats>,
    /// Torsion of the crease at each vertex, 1/mm.
    pub tau: Vec<f64>,
    /// Torsion of the primary crease at the vertex each vertex's ruling chain starts from
    /// (at `origin_s`), 1/mm: eq. 3.13's τ_i.
    pub tau_primary: Vec<f64>,
    /// Arc length on the primary crease of the ruling each vertex descends from, mm.
    pub origin_s: Vec<f64>,
}

/// Where a ruling ended.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RulingEnd {
    /// Flat end point, mm.
    pub p2: DVec2,
    /// Length, mm.
    pub len: f64,
    /// Spline parameter on the next crease, when it ends there.
    pub on_crease: Option<f64>,
    /// Vertex id.
    pub id: VertexId,
}

/// The next crease outwards, clipped to the sheet.
#[derive(Clone, Debug)]
pub struct NextCrease<'a> {
    /// Its id.
    pub id: &'a str,
    /// Its curve.
    pub curve: &'a BSpline,
    /// The in-sheet parameter interval (both ends on the sheet's edge).
    pub t: (f64, f64),
    /// Window for the fold-angle rate of its far rulings, mm (`Sampling::smoothing`).
    pub smoothing: f64,
    /// The regions of the sheet the design's trims keep (none without trims): its far side
    /// is closed only where its far faces reach into them, as what is cut away has no
    /// folded form to keep.
    pub kept: &'a [Vec<DVec2>],
    /// Stop before the far side is solved where the crease's torsion cost (eq. 3.13,
    /// [`torsion_cost`]) is above this bound: [`FarOutcome::Above`]. (RESTRICT refuses such
    /// a move whatever its far side: the penalties only add to the cost.)
    pub stop_above: Option<f64>,
}

/// Kind and crease index of crease and ruling edges, by unordered vertex pair.
pub type EdgeKinds = FastMap<(VertexId, VertexId), (EdgeKind, u16)>;

/// The mesh under construction.
#[derive(Clone, Debug)]
pub struct Mesh {
    /// The sheet.
    pub sheet: Rect,
    /// Flat coordinates.
    pub v2: Vec<DVec2>,
    /// Folded coordinates (NaN until placed).
    pub v3: Vec<DVec3>,
    /// Faces.
    pub faces: Vec<Face>,
    /// Kind and crease index of the crease and ruling edges, by unordered vertex pair.
    pub edge_info: EdgeKinds,
    /// The boundary vertices by perimeter key (see [`Mesh::u_key`]), sorted by key.
    boundary: Vec<(u64, VertexId)>,
    /// Largest disagreement between two faces about a shared vertex, mm (a tear).
    pub tear: f64,
    /// Where on the sheet [`Mesh::tear`] is (the vertex), when it is above 0.
    pub tear_at: Option<DVec2>,
    /// The crease whose region is being meshed.
    current_crease: u16,
}

/// The unordered vertex pair of an edge, as the maps of edges hold it.
pub(crate) fn key(a: VertexId, b: VertexId) -> (VertexId, VertexId) {
    (a.min(b), a.max(b))
}

impl Mesh {
    /// An empty mesh on `sheet`, with its four corners.
    pub fn new(sheet: Rect) -> Self {
        let mut m = Self {
            sheet,
            v2: Vec::new(),
            v3: Vec::new(),
            faces: Vec::new(),
            edge_info: FastMap::default(),
            boundary: Vec::new(),
            tear: 0.0,
            tear_at: None,
            current_crease: 0,
        };
        for (_, c) in sheet.corners() {
            m.on_boundary(c);
        }
        m
    }

    /// A copy with room for `vertices` more vertices and `faces` more faces (a copy by
    /// `clone` has none: [`Mesh::absorb`] into it would move it).
    pub fn clone_with_room(&self, vertices: usize, faces: usize) -> Self {
        fn with_room<T: Clone>(v: &[T], more: usize) -> Vec<T> {
            let mut out = Vec::with_capacity(v.len() + more);
            out.extend_from_slice(v);
            out
        }
        Self {
            sheet: self.sheet,
            v2: with_room(&self.v2, vertices),
            v3: with_room(&self.v3, vertices),
            faces: with_room(&self.faces, faces),
            edge_info: self.edge_info.clone(),
            boundary: self.boundary.clone(),
            tear: self.tear,
            tear_at: self.tear_at,
            current_crease: self.current_crease,
        }
    }

    /// A new vertex inside the sheet.
    pub fn inner(&mut self, p2: DVec2, p3: DVec3) -> VertexId {
        self.v2.push(p2);
        self.v3.push(p3);
        (self.v2.len() - 1) as VertexId
    }

    fn u_key(&self, p: DVec2) -> u64 {
        (self.sheet.perimeter_u(p) * KEY_SCALE).round() as u64
    }

    /// The boundary vertex at `p` (snapped onto the edge), merging points closer than
    /// `MERGE` (1e-9 mm).
    pub fn on_boundary(&mut self, p: DVec2) -> VertexId {
        let p = self.sheet.snap(p);
        let k = self.u_key(p);
        let per = (self.sheet.perimeter() * KEY_SCALE).round() as u64;
        let lo = k.saturating_sub(KEY_REACH);
        let near = |lo: u64, hi: u64| {
            let from = self.boundary.partition_point(|e| e.0 < lo);
            self.boundary[from..]
                .iter()
                .take_while(move |e| e.0 <= hi)
                .map(|e| e.1)
        };
        for id in near(lo, k + KEY_REACH) {
            if (self.v2[id as usize] - p).length() < MERGE {
                return id;
            }
        }
        // Across the perimeter's seam (u = 0 at a corner), only for points next to it.
        if k <= 2 * KEY_REACH || k + 2 * KEY_REACH >= per {
            for id in near(per.saturating_sub(KEY_REACH), u64::MAX).chain(near(0, KEY_REACH)) {
                if (self.v2[id as usize] - p).length() < MERGE {
                    return id;
                }
            }
        }
        let id = self.inner(p, DVec3::NAN);
        self.insert_boundary(k, id);
        id
    }

    /// Files boundary vertex `id` under key `k` (replacing one with the same key).
    fn insert_boundary(&mut self, k: u64, id: VertexId) {
        match self.boundary.binary_search_by_key(&k, |e| e.0) {
            Ok(i) => self.boundary[i].1 = id,
            Err(i) => self.boundary.insert(i, (k, id)),
        }
    }

    /// The four sheet corners' vertices.
    fn corner_ids(&self) -> Vec<VertexId> {
        vec![0, 1, 2, 3]
    }

    /// Boundary vertices in perimeter order with their perimeter coordinate, mm.
    fn boundary_list(&self) -> Vec<(f64, VertexId)> {
        self.boundary
            .iter()
            .map(|&(_, id)| (self.sheet.perimeter_u(self.v2[id as usize]), id))
            .collect()
    }

    /// Adds a face: its vertices are placed by `placement` where not placed yet; where a
    /// vertex was placed differently by another face (only where rulings cross or a far
    /// side is not closed) the face gets its own copy and the gap is recorded as a tear.
    pub fn face(&mut self, v: Vec<VertexId>, kind: FaceKind, placement: Rigid) {
        self.face_with_crease(v, kind, placement, self.current_crease);
    }

    /// [`Mesh::face`] for a face of crease `crease`'s strip.
    pub fn face_with_crease(
        &mut self,
        mut v: Vec<VertexId>,
        kind: FaceKind,
        placement: Rigid,
        crease: u16,
    ) {
        v.dedup();
        while v.len() > 1 && v.first() == v.last() {
            v.pop();
        }
        if v.len() < 3 {
            return;
        }
        let area2: f64 = (0..v.len())
            .map(|i| self.v2[v[i] as usize].perp_dot(self.v2[v[(i + 1) % v.len()] as usize]))
            .sum();
        if (0.5 * area2).abs() < 1e-9 {
            return;
        }
        for id in &mut v {
            let p2 = self.v2[*id as usize];
            let p3 = placement.apply(p2);
            let slot = self.v3[*id as usize];
            if slot.is_nan() {
                self.v3[*id as usize] = p3;
            } else {
                let gap = (slot - p3).length();
                if gap > MERGE && gap > self.tear {
                    (self.tear, self.tear_at) = (gap, Some(p2));
                }
                if gap > WELD {
                    *id = self.inner(p2, p3);
                }
            }
        }
        self.faces.push(Face {
            vertices: v,
            kind,
            placement,
            crease,
        });
    }

    /// The largest disagreement about a shared vertex among the faces the mesh has now, mm:
    /// a vertex off a face's own rigid placement, or two copies of one flat point (made
    /// where faces disagreed by more than [`WELD`]) both used. What [`Mesh::tear`] records
    /// while the faces are made, measured again after a trim has cut some away; and where.
    pub fn tear_of_faces(&self) -> (f64, Option<DVec2>) {
        let mut tear = (0.0_f64, None);
        let mut first: FastMap<[u64; 2], DVec3> = FastMap::default();
        for f in &self.faces {
            for &v in &f.vertices {
                let (p2, p3) = (self.v2[v as usize], self.v3[v as usize]);
                let own = (f.placement.apply(p2) - p3).length();
                let other = *first.entry([p2.x.to_bits(), p2.y.to_bits()]).or_insert(p3);
                for gap in [own, (other - p3).length()] {
                    if gap > MERGE && gap > tear.0 {
                        tear = (gap, Some(p2));
                    }
                }
            }
        }
        tear
    }

    /// Cuts the source's rulings at `next` (or the sheet's edge), makes the region's faces,
    /// and returns where each ruling ended.
    pub fn region(&mut self, src: &Source, next: Option<&NextCrease>) -> Vec<RulingEnd> {
        self.current_crease = src.crease;
        let m = src.ids.len();
        // Ruling ends.
        let mut ends: Vec<RulingEnd> = Vec::with_capacity(m);
        for j in 0..m {
            let (p, d) = (src.p2[j], src.dir2[j]);
            let mut len = self.sheet.ray_exit(p, d);
            let mut on = None;
            if let Some(nc) = next {
                for t in nc.curve.line_hits(p, d) {
                    if t < nc.t.0 - 1e-12 || t > nc.t.1 + 1e-12 {
                        continue;
                    }
                    let q = nc.curve.point(t);
                    let lam = (q - p).dot(d);
                    if lam > 1e-9 && lam < len + 1e-9 {
                        len = lam;
                        on = Some(t);
                    }
                }
            }
            // A ruling that runs along the sheet's edge (from a crease end on the edge) bounds
            // no strip: it ends where it starts, and its neighbour's strip runs to the edge.
            if on.is_none()
                && len > 0.0
                && self.sheet.on_boundary(p)
                && self.sheet.on_boundary(p + 0.5 * len * d)
            {
                len = 0.0;
            }
            let p2 = match on {
                Some(t) => nc_point(next, t),
                None => p + len * d,
            };
            let id = match on {
                Some(_) if self.sheet.on_boundary(p2) => self.on_boundary(p2),
                Some(_) => self.inner(p2, src.p3[j] + len * src.dir3[j]),
                None => self.on_boundary(p2),
            };
            if on.is_some() && self.v3[id as usize].is_nan() {
                self.v3[id as usize] = src.p3[j] + len * src.dir3[j];
            }
            ends.push(RulingEnd {
                p2,
                len,
                on_crease: on,
                id,
            });
            if id != src.ids[j] {
                self.edge_info
                    .insert(key(src.ids[j], id), (src.ruling_kind, src.crease));
            }
        }
        // The next crease's end points are boundary vertices too.
        let crease_ends = next.map(|nc| {
            let a = nc.curve.point(nc.t.0);
            let b = nc.curve.point(nc.t.1);
            (self.on_boundary(a), self.on_boundary(b))
        });
        // The outer path, counter-clockwise around the region, from one source end to the
        // other.
        let (from, to) = if src.region_left {
            (src.ends[1], src.ends[0])
        } else {
            (src.ends[0], src.ends[1])
        };
        let per = self.sheet.perimeter();
        let u0 = self.sheet.perimeter_u(from.1);
        let mut alen = (self.sheet.perimeter_u(to.1) - u0).rem_euclid(per);
        if alen == 0.0 {
            alen = per;
        }
        let w = |u: f64| -> f64 {
            let x = (u - u0).rem_euclid(per);
            if x > alen + 1e-9 {
                if per - x < 1e-9 { 0.0 } else { x - per }
            } else {
                x
            }
        };
        let mut outer: Vec<(f64, VertexId)> = Vec::new();
        let crease_span = crease_ends.map(|(a, b)| {
            let (wa, wb) = (
                w(self.sheet.perimeter_u(self.v2[a as usize])),
                w(self.sheet.perimeter_u(self.v2[b as usize])),
            );
            (wa, wb, a, b)
        });
        // Boundary vertices on the arc, outside the crease's span.
        let (cut_lo, cut_hi) = match crease_span {
            Some((wa, wb, _, _)) => (wa.min(wb), wa.max(wb)),
            None => (f64::INFINITY, f64::NEG_INFINITY),
        };
        for (u, id) in self.boundary_list() {
            let x = w(u);
            if !(0.0..=alen + 1e-9).contains(&x) {
                continue;
            }
            if x > cut_lo + 1e-9 && x < cut_hi - 1e-9 {
                continue;
            }
            outer.push((x, id));
        }
        // Vertices along the crease between its two ends: the ruling ends on it.
        if let (Some((wa, wb, a, b)), Some(nc)) = (crease_span, next) {
            let forward = wa <= wb; // walk the crease from t.0 (at a) to t.1 (at b)
            let mut on: Vec<(f64, VertexId)> = ends
                .iter()
                .filter_map(|e| e.on_crease.map(|t| (t, e.id)))
                .filter(|(_, id)| *id != a && *id != b)
                .collect();
            on.sort_by(|x, y| x.0.total_cmp(&y.0));
            if !forward {
                on.reverse();
            }
            let (lo, hi) = (cut_lo, cut_hi);
            let span = (hi - lo).max(1e-12);
            let t_span = (nc.t.1 - nc.t.0).max(1e-12);
            for (t, id) in on {
                let f = (t - nc.t.0) / t_span;
                let f = if forward { f } else { 1.0 - f };
                outer.push((lo + f.clamp(1e-9, 1.0 - 1e-9) * span, id));
            }
        }
        outer.sort_by(|a, b| a.0.total_cmp(&b.0));
        outer.dedup_by(|a, b| a.1 == b.1);
        let pos: FastMap<VertexId, usize> = outer
            .iter()
            .enumerate()
            .map(|(k, &(_, id))| (id, k))
            .collect();
        // Between two ruling ends a face follows the outer path through the sheet's corners
        // and the next crease's ends only: where rulings do not cross nothing else lies
        // between them, and where they do, skipping the other rulings' ends keeps faces free
        // of runs of collinear vertices.
        let structural: FastSet<VertexId> = self
            .corner_ids()
            .into_iter()
            .chain(crease_ends.map(|(a, b)| [a, b]).into_iter().flatten())
            .collect();
        // Appends to `v` the structural vertices strictly between `a` and `b` on the path.
        let walk = |v: &mut Vec<VertexId>, a: VertexId, b: VertexId| {
            let (Some(&i), Some(&j)) = (pos.get(&a), pos.get(&b)) else {
                return;
            };
            let keep = |x: &&(f64, VertexId)| structural.contains(&x.1);
            if i < j {
                v.extend(outer[i + 1..j].iter().filter(keep).map(|x| x.1));
            } else if i > j {
                v.extend(outer[j + 1..i].iter().rev().filter(keep).map(|x| x.1));
            }
        };
        let q: Vec<VertexId> = ends.iter().map(|e| e.id).collect();
        let side = match src.ruling_kind {
            EdgeKind::Ruling(s) => s,
            _ => crate::crease::Side::Left,
        };
        let (es, ee) = (src.ends[0].0, src.ends[1].0);
        for j in 0..m.saturating_sub(1) {
            let mut v = Vec::with_capacity(6);
            if src.region_left {
                v.extend([src.ids[j], src.ids[j + 1], q[j + 1]]);
                walk(&mut v, q[j + 1], q[j]);
                v.push(q[j]);
            } else {
                v.extend([src.ids[j + 1], src.ids[j], q[j]]);
                walk(&mut v, q[j], q[j + 1]);
                v.push(q[j + 1]);
            }
            self.face(v, FaceKind::Strip(side, j as u32), src.maps[j]);
        }
        let (start, end) = if src.region_left {
            let mut s = vec![es, src.ids[0], q[0]];
            walk(&mut s, q[0], es);
            let mut e = vec![src.ids[m - 1], ee];
            walk(&mut e, ee, q[m - 1]);
            e.push(q[m - 1]);
            (s, e)
        } else {
            let mut s = vec![src.ids[0], es];
            walk(&mut s, es, q[0]);
            s.push(q[0]);
            let mut e = vec![ee, src.ids[m - 1], q[m - 1]];
            walk(&mut e, q[m - 1], ee);
            (s, e)
        };
        self.face(start, FaceKind::StartCap(side), src.caps[0]);
        self.face(end, FaceKind::EndCap(side), src.caps[1]);
        ends
    }

    /// Adds what `other` added since it was a copy of this mesh with `base` vertices: its new
    /// vertices (renumbered by `renumber`, which keeps the first `base`), faces and boundary
    /// vertices. A shared vertex that only `other` placed takes its placement; one that both
    /// placed differently (a tear) gets a copy for `other`'s faces, as
    /// [`Mesh::face_with_crease`] does. Returns whether any copy was made.
    pub fn absorb(
        &mut self,
        other: &Mesh,
        base: usize,
        renumber: impl Fn(VertexId) -> VertexId,
    ) -> bool {
        let mut copies: Vec<(VertexId, VertexId)> = Vec::new();
        for id in 0..base {
            let (mine, theirs) = (self.v3[id], other.v3[id]);
            if mine.is_nan() {
                self.v3[id] = theirs;
            } else if !theirs.is_nan() && mine != theirs {
                let gap = (mine - theirs).length();
                if gap > MERGE && gap > self.tear {
                    (self.tear, self.tear_at) = (gap, Some(self.v2[id]));
                }
                if gap > WELD {
                    copies.push((id as VertexId, VertexId::MAX));
                }
            }
        }
        self.v2.extend_from_slice(&other.v2[base..]);
        self.v3.extend_from_slice(&other.v3[base..]);
        for c in &mut copies {
            c.1 = self.inner(other.v2[c.0 as usize], other.v3[c.0 as usize]);
        }
        let in_face = |v: VertexId| match copies.iter().find(|c| c.0 == v) {
            Some(c) => c.1,
            None => renumber(v),
        };
        self.faces.reserve(other.faces.len());
        for f in &other.faces {
            let mut f = f.clone();
            for v in &mut f.vertices {
                *v = in_face(*v);
            }
            self.faces.push(f);
        }
        for &(k, id) in &other.boundary {
            if id as usize >= base {
                self.insert_boundary(k, renumber(id));
            }
        }
        if other.tear > self.tear {
            (self.tear, self.tear_at) = (other.tear, other.tear_at);
        }
        !copies.is_empty()
    }

    /// Takes in the edge kinds `other` — a copy of this mesh when it had `base` vertices and
    /// the kinds `before`, built on since — registered: its edges with a vertex of its own
    /// (renumbered by `renumber`), and those between two shared vertices that it changed
    /// from `before` (as if it had been built after this mesh's own changes).
    pub fn merge_edge_info(
        &mut self,
        other: &EdgeKinds,
        base: usize,
        renumber: impl Fn(VertexId) -> VertexId,
        before: &EdgeKinds,
    ) {
        self.edge_info.reserve(other.len());
        for (&(a, b), &info) in other {
            if (b as usize) >= base || before.get(&(a, b)) != Some(&info) {
                self.edge_info.insert(key(renumber(a), renumber(b)), info);
            }
        }
    }

    /// Registers a crease polyline's edges.
    pub fn crease_edges(&mut self, crease: u16, chain: &[VertexId]) {
        for w in chain.windows(2) {
            if w[0] != w[1] {
                self.edge_info
                    .insert(key(w[0], w[1]), (EdgeKind::Crease, crease));
            }
        }
    }
}

fn nc_point(next: Option<&NextCrease>, t: f64) -> DVec2 {
    next.map(|nc| nc.curve.point(t)).unwrap_or(DVec2::NAN)
}

/// How far (mm) a piece of a curve must reach into the sheet, apart from its longest piece,
/// for [`clip_to_sheet`] to refuse the curve as crossing the sheet more than once.
pub const SECOND_PIECE_MM: f64 = 1e-6;

/// The parameter interval of `curve` that lies on the sheet, both ends on its edge;
/// `Err` with the reason otherwise — also where the curve leaves the sheet and comes back
/// (a second piece inside the sheet, reaching more than [`SECOND_PIECE_MM`] into it): only
/// one piece could be folded or cut, and the others would be dropped without a word.
pub fn clip_to_sheet(curve: &BSpline, sheet: &Rect) -> Result<(f64, f64), String> {
    let mut ts = vec![0.0, 3.0];
    let edges = [
        (DVec2::ZERO, DVec2::X),
        (DVec2::new(sheet.w, 0.0), DVec2::Y),
        (DVec2::new(0.0, sheet.h), DVec2::X),
        (DVec2::ZERO, DVec2::Y),
    ];
    for (p, d) in edges {
        ts.extend(curve.line_hits(p, d));
    }
    ts.sort_by(f64::total_cmp);
    ts.dedup_by(|a, b| (*a - *b).abs() < 1e-12);
    // Runs of consecutive inside windows; the longest is the crease.
    let mut runs: Vec<(f64, f64)> = Vec::new();
    for w in ts.windows(2) {
        let mid = curve.point(0.5 * (w[0] + w[1]));
        if sheet.contains(mid, 1e-9) && sheet.inset(mid) > 1e-9 {
            match runs.last_mut() {
                Some(r) if (r.1 - w[0]).abs() < 1e-12 => r.1 = w[1],
                _ => runs.push((w[0], w[1])),
            }
        }
    }
    // A piece that only grazes the sheet (a tangency, a corner) is no second crossing.
    let reach = |&(a, b): &(f64, f64)| {
        let (p, q) = (curve.point(a), curve.point(b));
        let deepest = (1..8)
            .map(|i| sheet.inset(curve.point(a + (b - a) * i as f64 / 8.0)))
            .fold(0.0_f64, f64::max);
        (p - q).length().max(deepest)
    };
    runs.retain(|r| reach(r) > SECOND_PIECE_MM);
    let best = runs
        .iter()
        .copied()
        .max_by(|x, y| (x.1 - x.0).total_cmp(&(y.1 - y.0)));
    let (a, b) = best.ok_or("it does not cross the sheet")?;
    if runs.len() > 1 {
        let pieces: Vec<String> = runs
            .iter()
            .map(|&(s, t)| {
                let (p, q) = (curve.point(s), curve.point(t));
                // `+ 0.0`: no "-0.0".
                format!(
                    "({:.1}, {:.1})–({:.1}, {:.1})",
                    p.x + 0.0,
                    p.y + 0.0,
                    q.x + 0.0,
                    q.y + 0.0
                )
            })
            .collect();
        return Err(format!(
            "it crosses the sheet {} times ({} mm); it must cross it once, from edge to edge (move its control points so that it stays off the sheet outside that crossing)",
            runs.len(),
            pieces.join(", ")
        ));
    }
    for (t, which) in [(a, "starts"), (b, "ends")] {
        let p = curve.point(t);
        if !sheet.on_boundary(p) {
            return Err(format!(
                "it {which} inside the sheet at ({:.2}, {:.2}) mm; it must run from edge to edge",
                p.x, p.y
            ));
        }
    }
    Ok((a, b))
}

/// Builds the far side of an additional crease from where the near rulings hit it: the
/// crease's vertices (lifted exactly through the near faces), its fold angle and far rulings
/// from the near surface's Darboux frame (module [`crate::darboux`], eqs 3.4–3.5), placed in
/// space as the degree-4 vertex solve and closed exactly (`FarProblem`), and the far strips'
/// placements.
pub fn far_source(
    mesh: &mut Mesh,
    near: &Source,
    ends: &[RulingEnd],
    nc: &NextCrease,
    crease: u16,
    side: crate::crease::Side,
    miss: &mut (f64, Option<DVec2>),
) -> Result<FarOutcome, String> {
    use crate::rigid::meet_cones;
    let mut hits: Vec<(f64, usize)> = ends
        .iter()
        .enumerate()
        .filter_map(|(j, e)| e.on_crease.map(|t| (t, j)))
        .collect();
    hits.sort_by(|a, b| a.0.total_cmp(&b.0));
    hits.dedup_by(|a, b| ends[a.1].id == ends[b.1].id);
    let m = hits.len();
    if m < 2 {
        return Err(crossing_of(nc, near).unwrap_or(format!(
            "it meets {m} ruling(s); it needs at least two to be folded (move it across the rulings)"
        )));
    }
    let a_id = mesh.on_boundary(nc.curve.point(nc.t.0));
    let b_id = mesh.on_boundary(nc.curve.point(nc.t.1));
    let a2 = mesh.v2[a_id as usize];
    let b2 = mesh.v2[b_id as usize];
    let (a3, b3) = (mesh.v3[a_id as usize], mesh.v3[b_id as usize]);
    if !(a3.is_finite() && b3.is_finite()) {
        return Err(crossing_of(nc, near).unwrap_or(
            "its ends could not be placed in space (they lie on no face of the strip before it)"
                .into(),
        ));
    }
    let ids: Vec<VertexId> = hits.iter().map(|&(_, j)| ends[j].id).collect();
    let p2: Vec<DVec2> = ids.iter().map(|&i| mesh.v2[i as usize]).collect();
    let p3: Vec<DVec3> = ids.iter().map(|&i| mesh.v3[i as usize]).collect();
    let mut chain = vec![a_id];
    chain.extend(&ids);
    chain.push(b_id);
    mesh.crease_edges(crease, &chain);
    // The folded crease polyline, with A and B as ends (its discrete tangents and normals
    // only choose the folded branch of each vertex's two-cone solve).
    let mut x3 = vec![a3];
    x3.extend(&p3);
    x3.push(b3);
    let nn = x3.len();
    let seg: Vec<f64> = x3
        .windows(2)
        .map(|w| (w[1] - w[0]).length().max(1e-12))
        .collect();
    // The discrete derivative of `v` along the polyline: the mean of the two one-sided ones
    // inside, the one-sided one at the ends.
    let deriv = |v: &[DVec3], i: usize| -> DVec3 {
        let back = if i > 0 {
            (v[i] - v[i - 1]) / seg[i - 1]
        } else {
            DVec3::ZERO
        };
        let fwd = if i + 1 < nn {
            (v[i + 1] - v[i]) / seg[i]
        } else {
            DVec3::ZERO
        };
        let c = if i > 0 && i + 1 < nn { 0.5 } else { 1.0 };
        c * (back + fwd)
    };
    // Unit tangents: the mean of the two edge directions (the scaling by ½ is exact).
    let t3: Vec<DVec3> = (0..nn)
        .map(|i| deriv(&x3, i).normalize_or(DVec3::X))
        .collect();
    // The discrete principal normals of the folded crease, only to tell the folded branch of
    // each vertex's two-cone solve from the unfolded one.
    let mut n3 = Vec::with_capacity(nn);
    for i in 0..nn {
        let dt = deriv(&t3, i);
        let k = dt.length();
        n3.push(if k > 1e-12 { dt / k } else { DVec3::NAN });
    }
    // Where the curvature vanishes, take the normal from the near surface.
    let near_dir: Vec<DVec3> = hits.iter().map(|&(_, j)| -near.dir3[j]).collect();
    for i in 1..nn - 1 {
        if !n3[i].is_finite() {
            let u = near_dir[i - 1] - near_dir[i - 1].dot(t3[i]) * t3[i];
            n3[i] = u.normalize_or(t3[i].any_orthonormal_vector());
        }
    }
    let frames: Vec<(DVec3, DVec3, DVec3)> = near_dir
        .iter()
        .enumerate()
        .map(|(jj, nd)| {
            let (t, n) = (t3[jj + 1], n3[jj + 1]);
            (t, n, (*nd - nd.dot(t) * t).normalize_or(n))
        })
        .collect();
    // Far rulings from the near surface's Darboux frame (module `darboux`): the paper's eqs
    // 3.4–3.5 without differentiating the folded polyline.
    let geo = crate::darboux::crease_points(near, &hits, nc.curve, &p2, nc.smoothing);
    let taus: Vec<f64> = geo.iter().map(|g| g.tau).collect();
    let tau_primary: Vec<f64> = hits.iter().map(|h| near.tau_primary[h.1]).collect();
    // The vertices' shares of the crease as drawn (before the far side's closing slides
    // them by up to a few hundredths of a millimetre), for the costs.
    let weight = vertex_weights(&p2);
    if let Some(bound) = nc.stop_above {
        let cost = torsion_cost(&tau_primary, &taus, &weight);
        if cost > bound {
            return Ok(FarOutcome::Above(cost));
        }
    }
    let alpha: Vec<f64> = geo.iter().map(|g| g.alpha).collect();
    let mut dir2: Vec<DVec2> = Vec::with_capacity(m);
    let mut dir3: Vec<DVec3> = Vec::with_capacity(m);
    let mut misses: Vec<f64> = Vec::with_capacity(m);
    for jj in 0..m {
        let (t, n, u) = frames[jj];
        let u_far = u - 2.0 * u.dot(n) * n;
        let d2 = geo[jj].far_dir;
        let (t2, left) = (geo[jj].tangent, geo[jj].far_left);
        // Flat sector angles to the two crease edges at this vertex, placed as two cones.
        let (prev2, next2) = (
            if jj == 0 { a2 } else { p2[jj - 1] },
            if jj + 1 == m { b2 } else { p2[jj + 1] },
        );
        let (prev3, next3) = (x3[jj], x3[jj + 2]);
        let (ea2, eb2) = ((next2 - p2[jj]).normalize(), (prev2 - p2[jj]).normalize());
        let (ea3, eb3) = ((next3 - p3[jj]).normalize(), (prev3 - p3[jj]).normalize());
        let beta0 = t2.angle_to(d2).abs();
        let nf = if left { t2.perp() } else { -t2.perp() };
        let at = |b: f64| (b.cos() * t2 + b.sin() * nf, b.cos() * t + b.sin() * u_far);
        let fits = |b: f64| {
            let (d, h) = at(b);
            meet_cones(ea3, d.dot(ea2), eb3, d.dot(eb2), h).miss == 0.0
        };
        // A far ruling closer to the crease tangent than the folded crease turns at this vertex
        // cannot be placed (the two cones miss): near the crease's ends, where eqs 3.4–3.5 ask
        // for nearly tangent rulings, turn it towards the normal just enough, plus 0.25°.
        // The paper's ruling, when the two cones meet for it (all but a few near the ends).
        let (d0, hint0) = at(beta0);
        let sol0 = meet_cones(ea3, d0.dot(ea2), eb3, d0.dot(eb2), hint0);
        let beta = if sol0.miss == 0.0 || !fits(FRAC_PI_2) {
            beta0
        } else {
            let (mut lo, mut hi) = (0.0, 1.0);
            for _ in 0..40 {
                let mid = 0.5 * (lo + hi);
                if fits(beta0 + mid * (FRAC_PI_2 - beta0)) {
                    hi = mid;
                } else {
                    lo = mid;
                }
            }
            let b = beta0 + hi * (FRAC_PI_2 - beta0);
            let margin = 0.25_f64.to_radians().min((FRAC_PI_2 - b).abs());
            b + margin * (FRAC_PI_2 - b).signum()
        };
        let (d2, sol) = if beta == beta0 {
            (d0, sol0)
        } else {
            let (d2, hint) = at(beta);
            (d2, meet_cones(ea3, d2.dot(ea2), eb3, d2.dot(eb2), hint))
        };
        misses.push(sol.miss);
        dir2.push(d2);
        dir3.push(sol.dir);
    }
    // With trims, only what is kept needs a folded form: the far strips whose faces reach
    // into the kept regions are made planar (`None`: none do). Beyond them the far rulings
    // are those of eqs 3.4–3.7 where the solve leaves them, and the trim cuts their faces
    // away.
    let rows = if nc.kept.is_empty() {
        Some((0, m - 1))
    } else {
        kept_rows(&p2, &dir2, &mesh.sheet, nc.kept)
    };
    // The vertices of the strips solved.
    let solved = |jj: usize| rows.is_some_and(|(r0, r1)| jj >= r0 && jj <= r1);
    for (jj, &ms) in misses.iter().enumerate() {
        if solved(jj) && ms > miss.0 {
            *miss = (ms, Some(p2[jj]));
        }
    }
    // Close the far side exactly: slide the crease's vertices a little along their incoming
    // rulings and turn the far rulings a little, so that every far strip is planar.
    let problem = FarProblem {
        s2: hits.iter().map(|h| near.p2[h.1]).collect(),
        d2: hits.iter().map(|h| near.dir2[h.1]).collect(),
        s3: hits.iter().map(|h| near.p3[h.1]).collect(),
        d3: hits.iter().map(|h| near.dir3[h.1]).collect(),
        ends2: [a2, b2],
        ends3: [a3, b3],
        far_left: geo.iter().map(|g| g.far_left).collect(),
        d0: dir2.clone(),
        rows: rows.unwrap_or((0, 0)),
        sigma_slide: SIGMA_SLIDE * mesh.sheet.w.max(mesh.sheet.h) / SIGMA_SLIDE_SHEET_MM,
        // Chain edge k (1 ≤ k < m) joins the vertices on near rulings hits[k − 1] and
        // hits[k]: on the near strip between them when they are neighbours. The end edges
        // run from the first (last) vertex's ruling through the strip beyond it, where the
        // crease leaves the sheet, or through the cap before the first (after the last)
        // ruling.
        edge_maps: {
            let nr = near.dir2.len();
            // The near face between ruling r and ruling r + 1 (r = −1: the first cap, r =
            // nr − 1: the last).
            let face = |r: isize| -> Option<(DVec3, DVec3)> {
                let map = match r {
                    -1 => near.caps[0],
                    r if r == nr as isize - 1 => near.caps[1],
                    r => *near.maps.get(usize::try_from(r).ok()?)?,
                };
                Some((map.ex, map.ey))
            };
            let r = |i: usize| hits[i].1 as isize;
            // +1 where the hits run along increasing ruling indices (m ≥ 2).
            let dir = (r(1) - r(0)).signum();
            (0..=m)
                .map(|k| match k {
                    0 if r(1) - r(0) == dir && dir != 0 => face(r(0).min(r(0) - dir)),
                    k if k == m && r(m - 1) - r(m - 2) == dir && dir != 0 => {
                        face(r(m - 1).min(r(m - 1) + dir))
                    }
                    k if k > 0 && k < m && (r(k) - r(k - 1)).abs() == 1 => face(r(k).min(r(k - 1))),
                    _ => None,
                })
                .collect()
        },
    };
    let lam0: Vec<f64> = hits.iter().map(|h| ends[h.1].len).collect();
    // A face map is used only where it agrees with the folded points (see
    // `FACE_MAP_AGREEMENT`): a wrong face would turn the edge by a fold angle.
    let mut problem = problem;
    let v0: Vec<(DVec2, DVec3)> = (0..m).map(|j| problem.vertex(j, lam0[j])).collect();
    for k in 0..=m {
        let ((_, p3), (_, q3)) = (problem.chain_point(&v0, k), problem.chain_point(&v0, k + 1));
        if (problem.chain_edge(&v0, k).1 - (q3 - p3)).length() > FACE_MAP_AGREEMENT {
            problem.edge_maps[k] = None;
        }
    }
    let (mut stats, open_at) = match rows.map(|_| problem.solve(&lam0, &dir3)) {
        Some(Ok(sol)) => (Some(sol), None),
        Some(Err(at)) => (None, Some(at)),
        // All cut away: nothing to close.
        None => (
            Some(FarSolution {
                mirrored: Vec::new(),
                lam: lam0.clone(),
                dirs: dir2.clone(),
                f: dir3.clone(),
                max_slide: 0.0,
                max_turn: 0.0,
                residual: 0.0,
                iterations: 0,
            }),
            None,
        ),
    };
    // The turn is reported against the rulings of eqs 3.4–3.5, including any turn that made
    // a ruling placeable.
    if let Some(sol) = stats.as_mut() {
        sol.max_turn = sol
            .dirs
            .iter()
            .zip(&geo)
            .map(|(d, g)| g.far_dir.angle_to(*d).abs())
            .fold(0.0_f64, f64::max);
    }
    let mut p2 = p2;
    let mut p3 = p3;
    if let (Some(sol), Some(_)) = (&stats, rows) {
        for jj in 0..m {
            let (c2, c3) = problem.vertex(jj, sol.lam[jj]);
            p2[jj] = c2;
            p3[jj] = c3;
            mesh.v2[ids[jj] as usize] = c2;
            mesh.v3[ids[jj] as usize] = c3;
            dir2[jj] = sol.dirs[jj];
            dir3[jj] = sol.f[jj];
        }
    }
    let left_open = (0..m).filter(|&jj| !solved(jj)).count();
    let region_left = geo.first().is_none_or(|g| g.far_left);
    let edge = |j: usize, to2: DVec2, to3: DVec3| -> (DVec2, DVec3) {
        ((to2 - p2[j]).normalize(), (to3 - p3[j]).normalize())
    };
    let maps: Vec<Rigid> = (0..m - 1)
        .map(|j| {
            let (e2, e3) = edge(j, p2[j + 1], p3[j + 1]);
            Rigid::from_frame(p2[j], e2, dir2[j], p3[j], e3, dir3[j])
        })
        .collect();
    let (s2, s3) = edge(0, a2, a3);
    let (f2, f3) = edge(m - 1, b2, b3);
    let caps = [
        Rigid::from_frame(p2[0], s2, dir2[0], p3[0], s3, dir3[0]),
        Rigid::from_frame(p2[m - 1], f2, dir2[m - 1], p3[m - 1], f3, dir3[m - 1]),
    ];
    let mut s_flat = vec![0.0; m];
    for j in 1..m {
        s_flat[j] = s_flat[j - 1] + (p2[j] - p2[j - 1]).length();
    }
    // Along the ruling chains: where each starts on the primary crease, and its torsion there.
    let origin_s: Vec<f64> = hits.iter().map(|h| near.origin_s[h.1]).collect();
    // How far the folded polygon (A, the vertices, B) leaves the drawn curve, over the
    // chords long enough to matter ([`crate::model::CHORD_CHECK_MM`]): 7 points of the
    // curve between each such chord's ends, against that chord; those the trims keep only
    // (a stretch they cut away is not folded).
    let mut chord_deviation: Option<(f64, DVec2)> = None;
    // Whether that chord is one from an end of the crease on the sheet's edge to its first
    // or last vertex: no ruling reaches the crease there.
    let mut chord_at_end = false;
    {
        let ts: Vec<f64> = std::iter::once(nc.t.0)
            .chain(hits.iter().map(|h| h.0))
            .chain(std::iter::once(nc.t.1))
            .collect();
        let pts: Vec<DVec2> = std::iter::once(a2)
            .chain(p2.iter().copied())
            .chain(std::iter::once(b2))
            .collect();
        for k in 0..pts.len() - 1 {
            let (p, q) = (pts[k], pts[k + 1]);
            if (q - p).length() <= crate::model::CHORD_CHECK_MM {
                continue;
            }
            for i in 1..8 {
                let c = nc.curve.point(ts[k] + (ts[k + 1] - ts[k]) * i as f64 / 8.0);
                if !nc.kept.iter().all(|r| crate::trim::point_in(c, r)) {
                    continue;
                }
                let d = crate::trim::segment_distance(c, p, q);
                if chord_deviation.is_none_or(|(worst, _)| d > worst) {
                    chord_deviation = Some((d, c));
                    chord_at_end = k == 0 || k + 2 == pts.len();
                }
            }
        }
    }
    let data = crate::model::AdditionalCreaseData {
        id: nc.id.to_string(),
        index: crease,
        points_2d: p2.clone(),
        points_3d: p3.clone(),
        curve: (nc.curve.points, nc.t),
        vertex_ids: ids.clone(),
        tau: taus.clone(),
        tau_primary: tau_primary.clone(),
        weight,
        alpha: alpha.clone(),
        beta_near: (0..m)
            .map(|j| geo[j].tangent.angle_to(-near.dir2[hits[j].1]).abs())
            .collect(),
        beta_far: (0..m)
            .map(|j| geo[j].tangent.angle_to(dir2[j]).abs())
            .collect(),
        s: s_flat,
        closed: stats.as_ref().is_some_and(|s| s.mirrored.is_empty()),
        far_problem_at: (stats.as_ref())
            .and_then(|s| s.mirrored.first().copied())
            .or(open_at)
            .map(|j| kept_location(&p2, j, nc.kept)),
        far_left_open: left_open,
        crossing: Vec::new(),
        origin_s: origin_s.clone(),
        chord_deviation,
        chord_at_end,
        ..Default::default()
    };
    let source = Source {
        tau: taus,
        origin_s,
        tau_primary,
        crease,
        id: nc.id.to_string(),
        ids,
        p2,
        p3,
        dir2,
        dir3,
        maps,
        caps,
        ends: [(a_id, a2), (b_id, b2)],
        region_left,
        ruling_kind: EdgeKind::Ruling(side),
        far: stats.map(|s| FarStats {
            mirrored: s.mirrored,
            max_slide: s.max_slide,
            max_turn: s.max_turn,
            residual: s.residual,
            iterations: s.iterations,
        }),
    };
    Ok(FarOutcome::Built(Box::new((source, data))))
}

/// What [`far_source`] ends with.
pub enum FarOutcome {
    /// The far side's source and the crease's data.
    Built(Box<(Source, crate::model::AdditionalCreaseData)>),
    /// The crease's torsion cost, above [`NextCrease::stop_above`]: nothing more was made.
    Above(f64),
}

/// The torsion cost of an additional crease (eq. 3.13): the mean over its vertices of
/// |τ_primary − τ| (1/mm), weighted by the vertices' shares of the crease `weight`
/// ([`vertex_weights`]); τ_primary the primary's torsion where each vertex's ruling chain
/// starts ([`crate::model::AdditionalCreaseData::tau_primary`]), τ the crease's own.
pub fn torsion_cost(tau_primary: &[f64], tau: &[f64], weight: &[f64]) -> f64 {
    weighted_mean((tau_primary.iter().zip(tau).zip(weight)).map(|((p, t), w)| ((p - t).abs(), *w)))
}

/// Each vertex's share of its crease's length, mm, for the vertices `p2` (flat, in order
/// along the crease): half of its two crease edges, and at the first and the last vertex a
/// whole edge (as if the crease went on beyond them by half an edge, for the stretch from
/// them to the sheet's edge). A mean weighted by these (the costs of eqs 3.13–3.14,
/// [`weighted_mean`]) is then exactly the paper's plain mean over the vertices where they
/// are evenly spaced, and otherwise a mean over the crease's length, each inner vertex
/// standing for the stretch of crease nearest to it: a property of the crease, not of
/// where the rulings happen to meet it. (Half an edge at the ends instead, the trapezoid
/// rule, gives fig10d's L1 angle cost 71.39° instead of 73.09°.) With the plain mean, the
/// primary's denser sampling (`sampling.refine`) put extra vertices where the primary bends
/// most and moved fig12's R1 angle cost from 44.0° to 56.5°.
pub fn vertex_weights(p2: &[DVec2]) -> Vec<f64> {
    let n = p2.len();
    let edge = |k: usize| (p2[k + 1] - p2[k]).length();
    (0..n)
        .map(|i| match (i, n) {
            (_, 0 | 1) => 1.0,
            (0, _) => edge(0),
            (i, n) if i + 1 == n => edge(n - 2),
            (i, _) => 0.5 * (edge(i - 1) + edge(i)),
        })
        .collect()
}

/// Σ wᵢ vᵢ / Σ wᵢ over the (value, weight) pairs `vw`, in their order; the plain mean where
/// the weights add up to nothing (all vertices in one point); NaN with no pair (a crease
/// the trims cut away whole has no cost, not a cost of 0) or a weight that is not finite.
pub fn weighted_mean(vw: impl Iterator<Item = (f64, f64)> + Clone) -> f64 {
    let (sum, total) = (vw.clone()).fold((0.0, 0.0), |(s, t), (v, w)| (s + w * v, t + w));
    if total == 0.0 {
        let (sum, n) = vw.fold((0.0, 0usize), |(s, n), (v, _)| (s + v, n + 1));
        sum / n as f64
    } else {
        sum / total
    }
}

/// Crease vertex `p2[j]` (flat, mm), or, when the trims' kept regions `kept` do not hold
/// it, where the crease polyline leaves them on its way from the kept vertex nearest to
/// `j` (in order along the crease) to `j`: a problem the trims leave is reported where it
/// meets the paper that is left. `p2[j]` when no vertex is kept.
fn kept_location(p2: &[DVec2], j: usize, kept: &[Vec<DVec2>]) -> DVec2 {
    let inside = |p: DVec2| kept.iter().all(|r| crate::trim::point_in(p, r));
    if inside(p2[j]) {
        return p2[j];
    }
    let Some(i) = (0..p2.len())
        .filter(|&i| inside(p2[i]))
        .min_by_key(|&i| i.abs_diff(j))
    else {
        return p2[j];
    };
    let mut a = i;
    loop {
        let b = if j > a { a + 1 } else { a - 1 };
        if !inside(p2[b]) {
            // Bisect the crease edge a–b for the cut.
            let (mut lo, mut hi) = (0.0, 1.0);
            for _ in 0..40 {
                let mid = 0.5 * (lo + hi);
                if inside(p2[a].lerp(p2[b], mid)) {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            return p2[a].lerp(p2[b], lo);
        }
        a = b;
    }
}

/// The far strips (j: between the far rulings of crease vertices j and j + 1) whose faces
/// reach into every region of `kept` (the regions the trims keep), as `first .. last + 1`:
/// the faces between consecutive far rulings `dir2` from the crease vertices `p2` (flat,
/// mm), each taken out to the sheet's edge (the face a next crease cuts shorter lies inside
/// that). `None` when no strip reaches in (the end faces at the crease's ends are planar
/// whatever the rulings). An approximation only in what it spares: a kept face it missed
/// would tear, and the tear is measured after the trim. (One strip more at each end was
/// tried: on fig10d-bottom-cut with τ raised and L1 moved it ended the folding at T = 0.157
/// instead of 0.189, where that strip, cut away, had no folded form.)
fn kept_rows(
    p2: &[DVec2],
    dir2: &[DVec2],
    sheet: &Rect,
    kept: &[Vec<DVec2>],
) -> Option<(usize, usize)> {
    let m = p2.len();
    let far = |j: usize| p2[j] + sheet.ray_exit(p2[j], dir2[j]) * dir2[j];
    let reaches = |poly: &[DVec2]| kept.iter().all(|r| crate::trim::touches(poly, r));
    let touching: Vec<usize> = (0..m.saturating_sub(1))
        .filter(|&j| reaches(&[p2[j], p2[j + 1], far(j + 1), far(j)]))
        .collect();
    let (first, last) = (*touching.first()?, *touching.last()?);
    Some((first, last + 1))
}

/// Where the part of crease `nc` on the sheet crosses the crease of `near` (flat, mm, its
/// ends on the sheet's edge), as the likely reason it could not be folded: an additional
/// crease is folded from the rulings of the strip beyond the crease before it. `None` when
/// it does not cross. (Only asked on an error path: it solves a cubic per polyline edge.)
fn crossing_of(nc: &NextCrease, near: &Source) -> Option<String> {
    let id = &near.id;
    // The crease with its ends on the sheet's edge (the primary's straight continuations).
    let mut crease = vec![near.ends[0].1];
    crease.extend(&near.p2);
    crease.push(near.ends[1].1);
    curve_meets_polyline(nc.curve, nc.t, &crease).map(|p| {
        format!(
            "it crosses crease {id} near ({:.1}, {:.1}) mm, which leaves it no strip of rulings to fold in there: draw it on one side of {id}",
            p.x, p.y
        )
    })
}

/// The first point where the part `t` (parameter interval) of `curve` meets the polyline
/// `line` (flat, mm), exactly (a cubic per polyline edge, [`BSpline::line_hits`]).
pub(crate) fn curve_meets_polyline(
    curve: &BSpline,
    (t0, t1): (f64, f64),
    line: &[DVec2],
) -> Option<DVec2> {
    line.windows(2).find_map(|w| {
        let d = w[1] - w[0];
        let len2 = d.length_squared();
        let mut on_sheet = curve
            .line_hits(w[0], d)
            .into_iter()
            .filter(|t| (t0..=t1).contains(t));
        on_sheet.find_map(|t| {
            let p = curve.point(t);
            let u = (p - w[0]).dot(d) / len2;
            (len2 > 0.0 && (0.0..=1.0).contains(&u)).then_some(p)
        })
    })
}

/// How the far side of an additional crease was closed.
#[derive(Clone, Debug, PartialEq)]
pub struct FarStats {
    /// The far strips (between far rulings j and j + 1) that are planar but mirrored in
    /// space: there the far side has no folded form and the mesh tears.
    pub mirrored: Vec<usize>,
    /// Largest slide of a crease vertex along its incoming ruling, mm.
    pub max_slide: f64,
    /// Largest turn of a far ruling from the paper's angle, radians.
    pub max_turn: f64,
    /// Largest remaining non-planarity (|(f_j × f_{j+1}) · e_j|).
    pub residual: f64,
    /// Gauss–Newton iterations.
    pub iterations: usize,
}

struct FarProblem {
    s2: Vec<DVec2>,
    d2: Vec<DVec2>,
    s3: Vec<DVec3>,
    d3: Vec<DVec3>,
    ends2: [DVec2; 2],
    ends3: [DVec3; 2],
    /// Whether the far side is to the left of the crease (walked from A to B) at each vertex.
    far_left: Vec<bool>,
    /// The far rulings' flat directions at the start (unit): the unknown ψ_j is the turn from
    /// `d0[j]`, radians.
    d0: Vec<DVec2>,
    /// The far strips (j: between the far rulings of vertices j and j + 1) to make planar,
    /// `rows.0 .. rows.1`: all of them, or those whose faces the trims keep. Every vertex
    /// stays an unknown (the least-norm step leaves those no kept strip needs where they
    /// are), so the part solved has no fixed end inside the crease.
    rows: (usize, usize),
    /// For each edge k of the crease chain (A, vertex 0, …, vertex m − 1, B; see
    /// [`FarProblem::chain_point`]) whose two ends lie on one near face, that face's images
    /// of the sheet's x and y directions ([`Rigid`]'s `ex`, `ey`): the folded edge is then the
    /// face's image of the flat one ([`FarProblem::chain_edge`]).
    edge_maps: Vec<Option<(DVec3, DVec3)>>,
    /// The slides' standard deviation, mm: [`SIGMA_SLIDE`] per [`SIGMA_SLIDE_SHEET_MM`] of
    /// the sheet's longer side, so that a design scaled up folds to the same shape scaled
    /// up (with 0.01 mm on every sheet, fig10d five times larger folded up to 79 mm away
    /// from fig10d five times larger, and eight times larger tore).
    sigma_slide: f64,
}

/// Unit crease edges at a far-side vertex.
struct Edges {
    a2: DVec2,
    b2: DVec2,
    a3: DVec3,
    b3: DVec3,
}

/// The far rulings `f`, the planarity residuals `g`, the largest cone miss, the flat ruling
/// directions `dirs` and the crease vertices `v` (flat, folded) at one point (λ, ψ).
struct Eval {
    f: Vec<DVec3>,
    g: Vec<f64>,
    miss: f64,
    /// The vertex of the largest cone miss.
    miss_at: usize,
    dirs: Vec<DVec2>,
    v: Vec<(DVec2, DVec3)>,
}

struct FarSolution {
    /// Far strips placed as mirror images (see [`FarProblem::mirrored_strips`]).
    mirrored: Vec<usize>,
    lam: Vec<f64>,
    /// The far rulings, flat (unit) and folded.
    dirs: Vec<DVec2>,
    f: Vec<DVec3>,
    max_slide: f64,
    max_turn: f64,
    residual: f64,
    iterations: usize,
}

/// How closely (mm) a near face's image of a flat crease edge must agree with the difference
/// of the edge's folded end points for the far side's solve to use it
/// ([`FarProblem::chain_edge`]). On the face that holds the edge they agree to rounding:
/// ≤ 9.6e-14 mm on every example's level-1 creases, 6.1e-12 mm on fig12's L2 (its near
/// faces are planar to the first far solve's residual). A wrong face turns the edge by the
/// fold angle between two faces, which is far more except within ~1e-10/h rad of flat.
const FACE_MAP_AGREEMENT: f64 = 1e-10;

/// Largest planarity residual |(f_j × f_{j+1}) · e_j| accepted as closed. Gauss–Newton
/// reaches 1e-13 on the default sampling (5 mm), but its noise floor rises as the crease
/// vertices close up (the two-cone solve at a vertex whose crease edges turn by κh is
/// conditioned like 1/(κh), and the edges' directions carry the rounding of their
/// endpoints over h): ~1e-11 at 1.25–0.6 mm, 9e-10 (R1) and 3e-9 (L1) at fig10d's 0.1 mm,
/// where 1e-9 used to call L1 open and fall back to a mesh torn by 4.9e-3 mm with 14 mm² of
/// crossings. A residual r leaves far strips a ruling of length L apart from planar by about
/// r·L (2e-6 mm at 200 mm); what is left is welded or reported as a tear by the mesh
/// (`WELD`), and the measured flatness says what it is.
const ACCEPT_RESIDUAL: f64 = 1e-8;

/// Gauss–Newton also stops after this many steps in a row that do not halve the residual
/// once the residual is below [`STALL_REGIME`]: it is in its noise floor, whatever that
/// floor is (above [`NOISE_REGIME`] on finely sampled creases, where it used to run all its
/// steps). Above it a slow solve goes on: stopping there left past-the-range states of
/// fig10e and fig10d-trimmed torn by 1.4 mm where they had been by 0.02–0.2 mm.
const STALLED_STEPS: usize = 3;

/// See [`STALLED_STEPS`].
const STALL_REGIME: f64 = 1e-7;

/// Gauss–Newton stops at this planarity residual (round-off), or earlier once it stalls in
/// its noise floor (~1e-12). Stopping at a few times the floor instead saves a step but
/// leaves the model measurably less flat (fig10d: 4.9e-10 mm at 5e-12 with the difference
/// Jacobian; fig10e 3.5e-10 instead of 1.5e-10 mm at 1e-12 with the exact one), so it runs
/// to the floor.
const STOP_RESIDUAL: f64 = 1e-15;

/// Below this planarity residual Gauss–Newton is in its noise floor (~1e-12 at the design
/// state, more near the flat sheet): its steps only polish round-off and reuse the last
/// Jacobian's factorisation (chord steps) instead of forming a new one. Same iteration
/// counts on every example, 4.5 % fewer instructions per fig10d build.
const NOISE_REGIME: f64 = 1e-10;

/// A crease edge's difference vector, flat and folded, and their lengths: (d₂, d₃, |d₂|,
/// |d₃|), mm.
type RawEdge = (DVec2, DVec3, f64, f64);

/// One row of the band Jacobian (see [`FarProblem::jacobian`]).
type JacobianRow = [f64; 6];

/// Standard deviations of the targets: on a sheet of 200 mm, slides of 0.01 mm weigh as much
/// as turns of 1° ([`FarProblem::sigma_slide`] scales the slide's with the sheet).
const SIGMA_SLIDE: f64 = 0.01;
/// The sheet size (its longer side, mm) at which a slide of [`SIGMA_SLIDE`] weighs as much
/// as a turn of [`SIGMA_TURN`].
const SIGMA_SLIDE_SHEET_MM: f64 = 200.0;
const SIGMA_TURN: f64 = 0.017_453_292_519_943_295;

impl FarProblem {
    /// The flat far ruling at vertex `j` turned by `psi` from its start direction (unit).
    fn direction(&self, j: usize, psi: f64) -> DVec2 {
        let (s, c) = sin_cos_small(psi);
        c * self.d0[j] + s * self.d0[j].perp()
    }

    fn vertex(&self, j: usize, lam: f64) -> (DVec2, DVec3) {
        (self.s2[j] + lam * self.d2[j], self.s3[j] + lam * self.d3[j])
    }

    /// The previous and the next vertex of vertex `j` (flat, folded): the crease's ends A
    /// and B beyond the first and the last.
    fn neighbours(&self, v: &[(DVec2, DVec3)], j: usize) -> ((DVec2, DVec3), (DVec2, DVec3)) {
        let m = v.len();
        let prev = if j == 0 {
            (self.ends2[0], self.ends3[0])
        } else {
            v[j - 1]
        };
        let next = if j + 1 == m {
            (self.ends2[1], self.ends3[1])
        } else {
            v[j + 1]
        };
        (prev, next)
    }

    /// Point `k` of the crease chain A, vertex 0, …, vertex m − 1, B (flat, folded), for the
    /// crease vertices `v`: edge k of the chain runs from point k to point k + 1.
    fn chain_point(&self, v: &[(DVec2, DVec3)], k: usize) -> (DVec2, DVec3) {
        match k {
            0 => (self.ends2[0], self.ends3[0]),
            k if k == v.len() + 1 => (self.ends2[1], self.ends3[1]),
            k => v[k - 1],
        }
    }

    /// Edge `k` of the crease chain for the crease vertices `v`, flat and folded, mm (from
    /// point k to point k + 1, [`FarProblem::chain_point`]). Where both ends lie on one near
    /// face, the folded edge is that face's image of the flat one, not the difference of
    /// the folded points: those carry the rounding of coordinates of a hundred millimetres
    /// (~1e-14 mm) where the edge is a millimetre or two long, and a flat and a folded edge
    /// that disagree by that much (as no isometry would) meet the two-cone solve near the
    /// flat sheet, conditioned like 1/(κh·θ), and held Gauss–Newton's residual above
    /// `ACCEPT_RESIDUAL` there: fig10d at 1.25 mm spacing stopped unfolding at T = −0.9981.
    fn chain_edge(&self, v: &[(DVec2, DVec3)], k: usize) -> (DVec2, DVec3) {
        let ((p2, p3), (q2, q3)) = (self.chain_point(v, k), self.chain_point(v, k + 1));
        let d2 = q2 - p2;
        match self.edge_maps.get(k).copied().flatten() {
            Some((ex, ey)) => (d2, d2.x * ex + d2.y * ey),
            None => (d2, q3 - p3),
        }
    }

    /// The unit crease edges at vertex `j` (to the next and to the previous vertex), flat
    /// and folded.
    fn edges(&self, v: &[(DVec2, DVec3)], j: usize) -> Edges {
        let (a2, a3) = self.chain_edge(v, j + 1);
        let (b2, b3) = self.chain_edge(v, j);
        Edges {
            a2: a2.normalize(),
            b2: -b2.normalize(),
            a3: a3.normalize(),
            b3: -b3.normalize(),
        }
    }

    /// The degree-4 vertex solve for the flat ruling direction `d` (unit).
    fn cone_at(e: &Edges, d: DVec2, hint: DVec3) -> (DVec3, f64) {
        let sol = crate::rigid::meet_cones(e.a3, d.dot(e.a2), e.b3, d.dot(e.b2), hint);
        (sol.dir, sol.miss)
    }

    /// Whether every far ruling leaves its vertex strictly on the far side of both crease
    /// edges there, flat. The two-cone solve sees only the cosines of the flat angles to the
    /// edges: a nearly tangent ruling turned across an edge would still "close".
    fn ruling_off_far_side(&self, at: &Eval) -> Option<usize> {
        let v = &at.v;
        (self.rows.0..(self.rows.1 + 1).min(v.len())).find(|&j| {
            // The crease edges' directions (their lengths do not change the signs below).
            let ((prev, _), (next, _)) = self.neighbours(v, j);
            let (a2, b2) = (next - v[j].0, prev - v[j].0);
            let d = at.dirs[j];
            let side = if self.far_left[j] { 1.0 } else { -1.0 };
            // Left of the forward edge a, right of the backward edge b (or the mirror).
            !(side * a2.perp_dot(d) > 0.0 && side * b2.perp_dot(d) < 0.0)
        })
    }

    /// The far strips whose two rulings `f` lie on opposite sides of their crease edge in
    /// space: planar, but the mirror image of the flat strip across that edge, so no rigid
    /// placement of the flat strip exists (where eqs 3.4–3.5 ask for nearly tangent rulings
    /// that cross).
    fn mirrored_strips(&self, lam: &[f64], f: &[DVec3]) -> Vec<usize> {
        (self.rows.0..self.rows.1)
            .filter(|&j| {
                let e = self.vertex(j + 1, lam[j + 1]).1 - self.vertex(j, lam[j]).1;
                e.cross(f[j]).dot(e.cross(f[j + 1])) <= 0.0
            })
            .collect()
    }

    /// Planarity of far strip j: (f_j × f_{j+1}) · e_j.
    fn resid(&self, v: &[(DVec2, DVec3)], f: &[DVec3], j: usize) -> f64 {
        let e = self.chain_edge(v, j + 1).1.normalize();
        f[j].cross(f[j + 1]).dot(e)
    }

    /// Far rulings and planarity residuals for slides `lam` and flat angles `psi`.
    fn eval(&self, lam: &[f64], psi: &[f64], hints: &[DVec3]) -> Eval {
        let m = lam.len();
        let v: Vec<(DVec2, DVec3)> = (0..m).map(|j| self.vertex(j, lam[j])).collect();
        // The unit crease edges, flat and folded: edge k runs from vertex k − 1 to vertex k
        // (A before the first, B after the last). Vertex j's edge to the next vertex is edge
        // j + 1, to the previous one −(edge j) — the same numbers as [`FarProblem::edges`]
        // (negation is exact, up to the sign of a zero component), each edge normalised once
        // instead of twice, and once more
        // for the residual.
        let unit: Vec<(DVec2, DVec3)> = (0..=m)
            .map(|k| {
                let (d2, d3) = self.chain_edge(&v, k);
                (d2.normalize(), d3.normalize())
            })
            .collect();
        let dirs: Vec<DVec2> = (0..m).map(|j| self.direction(j, psi[j])).collect();
        let (mut miss, mut miss_at) = (0.0_f64, 0);
        let f: Vec<DVec3> = (0..m)
            .map(|j| {
                let e = Edges {
                    a2: unit[j + 1].0,
                    b2: -unit[j].0,
                    a3: unit[j + 1].1,
                    b3: -unit[j].1,
                };
                let (d, ms) = Self::cone_at(&e, dirs[j], hints[j]);
                // Only the vertices of the strips solved count.
                if ms > miss && j >= self.rows.0 && j <= self.rows.1 {
                    (miss, miss_at) = (ms, j);
                }
                d
            })
            .collect();
        // Planarity of far strip j: (f_j × f_{j+1}) · e, e the folded edge from j to j + 1.
        let g = (0..m - 1)
            .map(|j| f[j].cross(f[j + 1]).dot(unit[j + 1].1))
            .collect();
        Eval {
            f,
            g,
            miss,
            miss_at,
            dirs,
            v,
        }
    }

    /// Derivatives of the far ruling f_j (the two-cone solve at vertex j, `f` its value)
    /// with respect to ψ_j and to λ_{j−1}, λ_j, λ_{j+1}, by implicit differentiation of
    /// f·a₃ = d·a₂, f·b₃ = d·b₂, f·f = 1 (a, b: the unit crease edges to the next and the
    /// previous vertex, flat and folded; d the flat far ruling, turned by ψ from its start
    /// direction, so ∂d/∂ψ = d⊥): M df = rhs with the rows
    /// M = (a₃, b₃, f). `None` where M is singular (the flat limit: f in the plane of the
    /// crease edges). `a` and `b` are the unnormalised edges from vertex j to the next and
    /// to the previous vertex with their lengths (mm); `m` is the number of vertices.
    fn cone_derivatives(
        &self,
        j: usize,
        m: usize,
        (va2, va3, la2, la3): RawEdge,
        (vb2, vb3, lb2, lb3): RawEdge,
        d: DVec2,
        f: DVec3,
    ) -> Option<(DVec3, [DVec3; 3])> {
        let (ia2, ia3, ib2, ib3) = (1.0 / la2, 1.0 / la3, 1.0 / lb2, 1.0 / lb3);
        let (a2, a3, b2, b3) = (va2 * ia2, va3 * ia3, vb2 * ib2, vb3 * ib3);
        let (ca, cb) = (b3.cross(f), f.cross(a3));
        let det = a3.dot(ca);
        if det.is_nan() || det.abs() <= 1e-9 {
            return None;
        }
        // M⁻¹ (r0, r1, 0) = (r0 (b₃ × f) + r1 (f × a₃)) / det(a₃, b₃, f).
        let inv = 1.0 / det;
        let solve = |r0: f64, r1: f64| (r0 * inv) * ca + (r1 * inv) * cb;
        let dpsi = solve(d.perp().dot(a2), d.perp().dot(b2));
        // Moving the edge's far point by (δ₂, δ₃) turns the unit edges by P(δ)/length; the
        // row's right-hand side is d·Δa₂ − f·Δa₃.
        let ra = |d2: DVec2, d3: DVec3| {
            (d.dot(d2) - d.dot(a2) * a2.dot(d2)) * ia2 - (f.dot(d3) - f.dot(a3) * a3.dot(d3)) * ia3
        };
        let rb = |d2: DVec2, d3: DVec3| {
            (d.dot(d2) - d.dot(b2) * b2.dot(d2)) * ib2 - (f.dot(d3) - f.dot(b3) * b3.dot(d3)) * ib3
        };
        let prev = if j > 0 {
            solve(0.0, rb(self.d2[j - 1], self.d3[j - 1]))
        } else {
            DVec3::ZERO
        };
        let here = solve(ra(-self.d2[j], -self.d3[j]), rb(-self.d2[j], -self.d3[j]));
        let next = if j + 1 < m {
            solve(ra(self.d2[j + 1], self.d3[j + 1]), 0.0)
        } else {
            DVec3::ZERO
        };
        Some((dpsi, [prev, here, next]))
    }

    /// ∂g/∂x exactly (see [`FarProblem::cone_derivatives`]), in the band layout of
    /// [`FarProblem::jacobian`]; forward differences where a vertex is at the flat limit.
    fn jacobian_exact(&self, lam: &[f64], psi: &[f64], at: &Eval) -> Vec<[f64; 6]> {
        let (f, g) = (&at.f, &at.g);
        let m = lam.len();
        let v = &at.v;
        // Edge k runs from vertex k − 1 to vertex k (A before the first, B after the last),
        // as in [`FarProblem::eval`]; vertex j's edge to the next vertex is edge j + 1, to the
        // previous one −(edge j): each edge's difference and length once (the same numbers
        // as from either end: negation is exact, up to the sign of a zero component).
        let raw: Vec<RawEdge> = (0..=m)
            .map(|k| {
                let (d2, d3) = self.chain_edge(v, k);
                (d2, d3, d2.length(), d3.length())
            })
            .collect();
        let mut der = Vec::with_capacity(m);
        for j in 0..m {
            let (b2, b3, lb2, lb3) = raw[j];
            match self.cone_derivatives(j, m, raw[j + 1], (-b2, -b3, lb2, lb3), at.dirs[j], f[j]) {
                Some(dj) => der.push(dj),
                None => return self.jacobian(lam, psi, f, g),
            }
        }
        let mut jac = vec![[0.0; 6]; m - 1];
        for (i, row) in jac.iter_mut().enumerate() {
            // r_i = (f_i × f_{i+1}) · e_i, e_i = unit(x_{i+1} − x_i):
            // dr = (f_{i+1} × e)·df_i + (e × f_i)·df_{i+1} + (f_i × f_{i+1})·de.
            let (_, dx, _, len) = raw[i + 1];
            let e = dx / len;
            let (p, q, n) = (f[i + 1].cross(e), e.cross(f[i]), f[i].cross(f[i + 1]));
            let r = n.dot(e);
            // n · P(e) δ / len for a move δ of x_{i+1} (minus for x_i).
            let de = |d3: DVec3| (n.dot(d3) - r * e.dot(d3)) / len;
            let (di, dk) = (&der[i], &der[i + 1]);
            row[0] = p.dot(di.0);
            row[1] = q.dot(dk.0);
            row[2] = p.dot(di.1[0]);
            row[3] = p.dot(di.1[1]) + q.dot(dk.1[0]) - de(self.d3[i]);
            row[4] = p.dot(di.1[2]) + q.dot(dk.1[1]) + de(self.d3[i + 1]);
            row[5] = q.dot(dk.1[2]);
        }
        jac
    }

    /// ∂g/∂x by forward differences from the residuals `g` at (`lam`, `psi`), x = (ψ, λ),
    /// as a band: `jac[i]` holds the columns ψ_i, ψ_{i+1}, λ_{i−1}, λ_i, λ_{i+1}, λ_{i+2}
    /// (the only unknowns residual i depends on).
    fn jacobian(&self, lam: &[f64], psi: &[f64], f: &[DVec3], g: &[f64]) -> Vec<[f64; 6]> {
        let m = lam.len();
        let h: f64 = 1e-7;
        let mut v: Vec<(DVec2, DVec3)> = (0..m).map(|j| self.vertex(j, lam[j])).collect();
        let edges: Vec<Edges> = (0..m).map(|j| self.edges(&v, j)).collect();
        let dirs: Vec<DVec2> = (0..m).map(|j| self.direction(j, psi[j])).collect();
        // Turning a unit direction by h: d cos h + d⊥ sin h.
        let (ch, sh) = (h.cos(), h.sin());
        let mut jac = vec![[0.0; 6]; m - 1];
        let mut fl = f.to_vec();
        // ψ_j moves f_j: residuals j − 1 (column 1) and j (column 0).
        for j in 0..m {
            let turned = ch * dirs[j] + sh * dirs[j].perp();
            fl[j] = Self::cone_at(&edges[j], turned, f[j]).0;
            if j > 0 {
                jac[j - 1][1] = (self.resid(&v, &fl, j - 1) - g[j - 1]) / h;
            }
            if j + 1 < m {
                jac[j][0] = (self.resid(&v, &fl, j) - g[j]) / h;
            }
            fl[j] = f[j];
        }
        // λ_j moves vertex j, hence f_{j−1}, f_j, f_{j+1}: residuals j − 2 … j + 1.
        for j in 0..m {
            let keep = v[j];
            let lo = j.saturating_sub(1);
            let hi = (j + 1).min(m - 1);
            v[j] = self.vertex(j, lam[j] + h);
            for i in lo..=hi {
                fl[i] = Self::cone_at(&self.edges(&v, i), dirs[i], f[i]).0;
            }
            for r in j.saturating_sub(2)..(j + 2).min(m - 1) {
                // Column of λ_j in row r: λ_{r−1} → 2, λ_r → 3, λ_{r+1} → 4, λ_{r+2} → 5.
                let col = j + 3 - r;
                if col < 6 {
                    jac[r][col] = (self.resid(&v, &fl, r) - g[r]) / h;
                }
            }
            v[j] = keep;
            fl[lo..=hi].copy_from_slice(&f[lo..=hi]);
        }
        jac
    }

    /// A = J W⁻¹ Jᵀ for the band Jacobian `jac` (consecutive rows), as its upper band
    /// (|i − k| ≤ 3): rows i and k = i + d share ψ_{i+1} (d = 1), ψ_i, ψ_{i+1} (d = 0) and
    /// λ_{i−1+a} = λ_{k−1+(a−d)}.
    fn normal_band(&self, jac: &[[f64; 6]]) -> Vec<[f64; 4]> {
        let (wp, wl) = (SIGMA_TURN * SIGMA_TURN, self.sigma_slide * self.sigma_slide);
        let nr = jac.len();
        let mut band = vec![[0.0f64; 4]; nr];
        for i in 0..nr {
            for d in 0..4usize.min(nr - i) {
                let k = i + d;
                let (ji, jk) = (&jac[i], &jac[k]);
                let mut sum = match d {
                    0 => (ji[0] * ji[0] + ji[1] * ji[1]) * wp,
                    1 => ji[1] * jk[0] * wp,
                    _ => 0.0,
                };
                for a in d..4 {
                    sum += ji[2 + a] * jk[2 + a - d] * wl;
                }
                band[i][d] = sum;
            }
        }
        band
    }

    /// Projects the paper's far side onto the planar ones: Gauss–Newton steps of least
    /// weighted norm, `Δ = W⁻¹Jᵀ (J W⁻¹ Jᵀ)⁻¹ (−g)`, with slides of 0.01 mm weighed like
    /// turns of 1°. When it does not converge, where: the far strip it left least planar
    /// (its first vertex), else the vertex whose far ruling cannot be placed (the two cones
    /// miss) or turns off the far side.
    fn solve(&self, lam0: &[f64], hints0: &[DVec3]) -> Result<FarSolution, usize> {
        let m = lam0.len();
        if m < 2 {
            return Err(0);
        }
        let (r0, r1) = self.rows;
        let (mut lam, mut psi) = (lam0.to_vec(), vec![0.0; m]);
        let mut at = self.eval(&lam, &psi, hints0);
        // The largest |residual| of the strips solved; infinite when any is not finite
        // (f64::max would skip NaN).
        let norm = |g: &[f64]| {
            g[r0..r1].iter().fold(0.0_f64, |a, v| {
                if v.is_finite() {
                    a.max(v.abs())
                } else {
                    f64::INFINITY
                }
            })
        };
        // The least planar strip (a residual that is not finite first).
        let worst = |g: &[f64]| {
            let size = |v: f64| {
                if v.is_finite() {
                    v.abs()
                } else {
                    f64::INFINITY
                }
            };
            (r0..r1)
                .max_by(|&a, &b| size(g[a]).total_cmp(&size(g[b])))
                .unwrap_or(r0)
        };
        let (wp, wl) = (SIGMA_TURN * SIGMA_TURN, self.sigma_slide * self.sigma_slide);
        let mut iterations = 0;
        let mut best = f64::INFINITY;
        // Steps in a row that did not halve the residual.
        let mut stalled = 0;
        // The last Jacobian (band rows) and the Cholesky factor of J W⁻¹ Jᵀ.
        let mut last: Option<(Vec<JacobianRow>, Vec<[f64; 4]>)> = None;
        while iterations < 16 {
            let r = norm(&at.g);
            // Done at round-off, or once it stalls (the residual's noise floor is ~1e-12).
            stalled = if r >= best * 0.5 { stalled + 1 } else { 0 };
            if r <= STOP_RESIDUAL
                || (stalled > 0 && r < NOISE_REGIME)
                || (stalled >= STALLED_STEPS && r < STALL_REGIME)
            {
                break;
            }
            best = best.min(r);
            iterations += 1;
            // Within the residual's noise floor the step only polishes round-off, and the
            // last Jacobian (and its factorisation) serves as well as a fresh one.
            let (jac, factor) = match last.take() {
                Some(jf) if r < NOISE_REGIME => jf,
                _ => {
                    let jac = self.jacobian_exact(&lam, &psi, &at);
                    let band = self.normal_band(&jac[r0..r1]);
                    let factor = factor_band(band).ok_or_else(|| worst(&at.g))?;
                    (jac, factor)
                }
            };
            // Column index of band entry c in row i.
            let col = |i: usize, c: usize| -> Option<(bool, usize)> {
                match c {
                    0 => Some((true, i)),
                    1 => Some((true, i + 1)),
                    _ => {
                        let j = i as isize + c as isize - 3;
                        (j >= 0 && (j as usize) < m).then_some((false, j as usize))
                    }
                }
            };
            let rhs: Vec<f64> = at.g[r0..r1].iter().map(|v| -v).collect();
            let mu = solve_factored(&factor, rhs).ok_or_else(|| worst(&at.g))?;
            let (mut dl, mut dp) = (vec![0.0; m], vec![0.0; m]);
            for (i, (row, mu_i)) in jac[r0..r1].iter().zip(&mu).enumerate() {
                for (c, jv) in row.iter().enumerate() {
                    if let Some((is_psi, j)) = col(r0 + i, c) {
                        if is_psi {
                            dp[j] += wp * jv * mu_i;
                        } else {
                            dl[j] += wl * jv * mu_i;
                        }
                    }
                }
            }
            // The full step, or the first of its halves that lowers the residual (a full step
            // can jump between the two branches of a vertex's cone solve and cycle); within
            // the noise floor every step is taken.
            let mut scale = 1.0;
            loop {
                let lam_t: Vec<f64> = lam.iter().zip(&dl).map(|(a, d)| a + scale * d).collect();
                let psi_t: Vec<f64> = psi.iter().zip(&dp).map(|(a, d)| a + scale * d).collect();
                let trial = self.eval(&lam_t, &psi_t, &at.f);
                if norm(&trial.g) < r || r < NOISE_REGIME || scale <= 1.0 / 32.0 {
                    (lam, psi, at) = (lam_t, psi_t, trial);
                    break;
                }
                scale *= 0.5;
            }
            last = Some((jac, factor));
        }
        let residual = norm(&at.g);
        let finite = lam.iter().chain(&psi).all(|v| v.is_finite());
        if residual > ACCEPT_RESIDUAL || !finite {
            return Err(worst(&at.g));
        }
        if at.miss > 0.0 {
            return Err(at.miss_at);
        }
        if let Some(j) = self.ruling_off_far_side(&at) {
            return Err(j);
        }
        let max_slide = lam
            .iter()
            .zip(lam0)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        let max_turn = psi.iter().fold(0.0, |a: f64, b| a.max(b.abs()));
        let mirrored = self.mirrored_strips(&lam, &at.f);
        Ok(FarSolution {
            mirrored,
            lam,
            dirs: at.dirs,
            f: at.f,
            max_slide,
            max_turn,
            residual,
            iterations,
        })
    }
}

/// (sin x, cos x): by their Taylor series for |x| ≤ 0.25 (the far rulings' turns; the first
/// omitted terms are below 1e-20 of the result, under a rounding error), by libm beyond.
fn sin_cos_small(x: f64) -> (f64, f64) {
    if x.abs() > 0.25 {
        return x.sin_cos();
    }
    // Horner in x² with the reciprocal factorials' ratios as constants (products, not
    // quotients: a chain of 13 dependent divisions took as long as the rest of a far-side
    // evaluation).
    let x2 = x * x;
    let s = x
        * (1.0
            - x2 * (1.0 / 6.0)
                * (1.0
                    - x2 * (1.0 / 20.0)
                        * (1.0
                            - x2 * (1.0 / 42.0)
                                * (1.0
                                    - x2 * (1.0 / 72.0)
                                        * (1.0
                                            - x2 * (1.0 / 110.0) * (1.0 - x2 * (1.0 / 156.0)))))));
    let c = 1.0
        - x2 * 0.5
            * (1.0
                - x2 * (1.0 / 12.0)
                    * (1.0
                        - x2 * (1.0 / 30.0)
                            * (1.0
                                - x2 * (1.0 / 56.0)
                                    * (1.0
                                        - x2 * (1.0 / 90.0)
                                            * (1.0
                                                - x2 * (1.0 / 132.0)
                                                    * (1.0 - x2 * (1.0 / 182.0)))))));
    (s, c)
}

/// Factors a symmetric positive definite band matrix given by its upper band
/// (`band[i][d] = A[i][i + d]`, d < 4) as A = Uᵀ U in place (Cholesky in the band; U upper,
/// bandwidth 3), with the reciprocals of U's diagonal in `band[i][0]` (the solve multiplies
/// by them instead of dividing). `None` when it is not positive definite.
fn factor_band(mut band: Vec<[f64; 4]>) -> Option<Vec<[f64; 4]>> {
    let n = band.len();
    for i in 0..n {
        for d in 0..4 {
            let k = i + d;
            if k >= n {
                break;
            }
            let mut sum = band[i][d];
            for p in 1..4 {
                if p > i || d + p >= 4 {
                    continue;
                }
                sum -= band[i - p][p] * band[i - p][p + d];
            }
            if d == 0 {
                if sum <= 0.0 || !sum.is_finite() {
                    return None;
                }
                band[i][0] = 1.0 / sum.sqrt();
            } else {
                band[i][d] = sum * band[i][0];
            }
        }
    }
    Some(band)
}

/// Solves `Uᵀ U x = b` with the factor of [`factor_band`].
fn solve_factored(band: &[[f64; 4]], mut b: Vec<f64>) -> Option<Vec<f64>> {
    let n = b.len();
    // Uᵀ y = b.
    for i in 0..n {
        let mut sum = b[i];
        for p in 1..4 {
            if p <= i {
                sum -= band[i - p][p] * b[i - p];
            }
        }
        b[i] = sum * band[i][0];
    }
    // U x = y.
    for i in (0..n).rev() {
        let mut sum = b[i];
        for d in 1..4 {
            if i + d < n {
                sum -= band[i][d] * b[i + d];
            }
        }
        b[i] = sum * band[i][0];
    }
    b.iter().all(|v| v.is_finite()).then_some(b)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A far-side problem on a crease that turns 0.05 rad per 5 mm edge flat and 0.071 rad
    /// in space (a tilted, slightly twisted arc), with rulings near the crease normal.
    fn problem(m: usize) -> (FarProblem, Vec<f64>, Vec<f64>, Vec<DVec3>) {
        let flat = |j: f64| {
            let a = 0.05 * j;
            DVec2::new(100.0 * a.sin(), 100.0 * (1.0 - a.cos()))
        };
        let space = |j: f64| {
            let a = 5.0 * j / 70.0;
            let (x, y) = (70.0 * a.sin(), 70.0 * (1.0 - a.cos()));
            DVec3::new(x, y * 0.3_f64.cos(), y * 0.3_f64.sin() + 0.01 * j * j)
        };
        let idx: Vec<f64> = (0..m).map(|j| j as f64).collect();
        let p = FarProblem {
            s2: idx.iter().map(|&j| flat(j)).collect(),
            d2: idx
                .iter()
                .map(|&j| DVec2::from_angle(-FRAC_PI_2 + 0.05 * j + 0.2))
                .collect(),
            s3: idx.iter().map(|&j| space(j)).collect(),
            d3: idx
                .iter()
                .map(|&j| DVec3::new(0.3, -1.0, 0.2 + 0.05 * j).normalize())
                .collect(),
            ends2: [flat(-1.0), flat(m as f64)],
            ends3: [space(-1.0), space(m as f64)],
            far_left: vec![true; m],
            d0: idx
                .iter()
                .map(|&j| DVec2::from_angle(FRAC_PI_2 + 0.05 * j))
                .collect(),
            rows: (0, m - 1),
            edge_maps: vec![None; m + 1],
            sigma_slide: SIGMA_SLIDE,
        };
        let lam: Vec<f64> = idx.iter().map(|&j| 0.01 * j).collect();
        let psi: Vec<f64> = idx.iter().map(|&j| 0.03 * (j * 1.7).sin()).collect();
        let hints: Vec<DVec3> = (0..m).map(|_| DVec3::Z).collect();
        (p, lam, psi, hints)
    }

    /// Evenly spaced vertices weigh alike (the paper's plain mean); bunched ones share their
    /// stretch of the crease; no vertex has no mean.
    #[test]
    fn cost_weights_are_shares_of_the_crease() {
        let even: Vec<DVec2> = (0..5).map(|i| DVec2::new(2.5 * i as f64, 0.0)).collect();
        assert!(vertex_weights(&even).iter().all(|&w| w == 2.5));
        let v = [1.0, 4.0, 2.0, 8.0, 5.0];
        let plain = v.iter().sum::<f64>() / 5.0;
        let w = vertex_weights(&even);
        assert!((weighted_mean(v.iter().copied().zip(w)) - plain).abs() < 1e-15);
        // Ten vertices over the first 10 mm (value 1), two over the next 90 mm (value 0):
        // the plain mean is 10/12; over the length, the tenth vertex stands for half of the
        // 45 mm gap after it too: (9 · 10/9 + (10/9 + 45)/2) / (that + 45 + 45) = 0.2686.
        let mut bunched: Vec<DVec2> = (0..10)
            .map(|i| DVec2::new(i as f64 * 10.0 / 9.0, 0.0))
            .collect();
        bunched.extend([DVec2::new(55.0, 0.0), DVec2::new(100.0, 0.0)]);
        let values = (0..12).map(|i| if i < 10 { 1.0 } else { 0.0 });
        let m = weighted_mean(values.zip(vertex_weights(&bunched)));
        let h = 10.0 / 9.0;
        let ones = 9.0 * h + 0.5 * (h + 45.0);
        assert!((m - ones / (ones + 90.0)).abs() < 1e-12, "{m}");
        assert!(weighted_mean(std::iter::empty()).is_nan());
        assert_eq!(weighted_mean([(3.0, 0.0), (5.0, 0.0)].into_iter()), 4.0);
    }

    #[test]
    fn small_angle_sine_and_cosine_agree_with_libm_to_rounding() {
        for i in -1000..=1000 {
            let x = 0.3 * f64::from(i) / 1000.0;
            let (s, c) = sin_cos_small(x);
            assert!(
                (s - x.sin()).abs() <= 2.0 * f64::EPSILON * x.abs(),
                "sin {x}"
            );
            assert!((c - x.cos()).abs() <= 2.0 * f64::EPSILON, "cos {x}");
        }
    }

    #[test]
    fn exact_far_jacobian_matches_finite_differences() {
        for m in [2, 3, 5, 9] {
            let (p, lam, psi, hints) = problem(m);
            let at = p.eval(&lam, &psi, &hints);
            assert_eq!(at.miss, 0.0, "the test's cones meet");
            let fd = p.jacobian(&lam, &psi, &at.f, &at.g);
            let exact = p.jacobian_exact(&lam, &psi, &at);
            let scale = fd.iter().flatten().fold(0.0_f64, |a, v| a.max(v.abs()));
            assert!(scale > 1e-3, "a Jacobian worth comparing: {scale}");
            for (i, (a, b)) in exact.iter().zip(&fd).enumerate() {
                for c in 0..6 {
                    assert!(
                        (a[c] - b[c]).abs() <= 1e-5 * scale,
                        "m = {m}, row {i}, column {c}: exact {} vs differences {}",
                        a[c],
                        b[c]
                    );
                }
            }
        }
    }
}
