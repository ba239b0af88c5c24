//! Polygon triangulation (docs/MODEL.md §2): fans for convex polygons, ear clipping for
//! concave ones, and 3D faces triangulated in the plane of their Newell normal.
//!
//! # Pipeline
//!
//! 1. [`ring`]: reject non-finite input, merge repeated points, drop
//!    zero-width spikes, scale extreme coordinates by a power of two and
//!    mirror clockwise input, giving a counter-clockwise working ring. All
//!    exact.
//! 2. Classify every corner as convex, reflex or straight with an exact
//!    orientation predicate ([`predicates`]). If every corner is strictly
//!    convex and the boundary turns around once, fan from the first vertex.
//! 3. Otherwise cut ears ([`ear_clip`]), finding the reflex vertices that
//!    could lie inside an ear through a uniform grid ([`blocker_grid`]).
//!    Each vertex is tested a bounded number of times and each test looks
//!    only at the grid cells under the ear, so typical polygons take close
//!    to linear time.
//!
//! The working arrays are kept per thread between calls ([`workspace`]), so
//! the hot loop and, in steady state, the whole call allocate nothing but
//! the returned triangles.
//!
//! # What the output guarantees
//!
//! * Triangles are index triples into the caller's points, each in the
//!   polygon's winding: a clockwise polygon gives clockwise triangles, so
//!   back-face culling of the triangles matches culling of the polygon.
//! * No triangle is degenerate: every triangle has nonzero area of the
//!   polygon's sign, decided exactly, not within a tolerance.
//! * A simple polygon of n corners, after merging repeats, gives exactly
//!   n − 2 triangles that tile it.
//!
//! # Collinear and repeated points
//!
//! * Repeated consecutive points (and a last point repeating the first) are
//!   merged; the first of each run keeps its index.
//! * A point in the middle of a straight run is **kept** as a corner of the
//!   triangulation, never an ear tip of a zero-area triangle. So a polygon
//!   with collinear runs still gives n − 2 triangles, all with area, and the
//!   mesh has no T-junction at that point: a neighbouring face that shares
//!   it shares the triangle edges ending there, which keeps the scanline
//!   fill watertight (docs/MODEL.md §3).
//! * A zero-width spike (the boundary goes out along a line and comes back
//!   along it) encloses nothing; its tip is dropped.
//!
//! # Self-intersecting and self-touching input
//!
//! Never a panic and never an endless loop, but no promise of a tiling
//! either. The polygon's winding is the turn at its lowest-leftmost vertex
//! (for a simple polygon exactly the sign of its area). When no ear is left
//! before the end, a convex corner is cut anyway (of the next 64 convex
//! corners, the one with the smallest triangle) and clipping goes on;
//! triangles may then overlap or miss parts of the polygon. Parts that wind the other way cannot be covered by triangles of
//! the polygon's winding and are left out, so such input may even give no
//! triangles at all. Polygons that touch themselves only at a vertex (two
//! lobes sharing a corner, a hole joined to the outside by a keyhole cut)
//! come out tiled in the tests (the touching point may need one forced cut).

mod blocker_grid;
mod ear_clip;
mod error;
mod plane;
mod predicates;
mod ring;
mod workspace;

use glam::{DVec2, Vec3};

pub use error::TriangulateError;

use plane::{FaceProjection, NewellProjection};
use ring::{Ring, Shape, Winding};
use workspace::{Workspace, with_workspace};

/// Triangulates a polygon in the plane (docs/MODEL.md §2).
///
/// `points` is the boundary in order, clockwise or counter-clockwise; it may
/// repeat its first point at the end, repeat points consecutively and contain
/// collinear runs. Returns index triples into `points`, each wound like the
/// polygon; a simple polygon of n distinct corners gives n − 2 triangles whose
/// areas sum to its area. A strictly convex polygon is fanned from its first
/// point; anything else is ear clipped.
///
/// * No triangle is degenerate, and every triangle's orientation is decided
///   exactly (robust predicates), not within a tolerance.
/// * Points in the middle of a straight run are kept as triangle corners (so
///   the triangulation has no T-junction there, which keeps a mesh
///   watertight); a polygon with collinear runs still gives n − 2
///   triangles. Consecutive repeats are merged, keeping the first index of
///   each run, and the tips of zero-width spikes are dropped.
/// * Self-intersecting input never panics or hangs, but gives only some
///   triangulation, not necessarily a tiling: the winding is taken at the
///   lowest-leftmost vertex, and when no ear is left a convex corner is cut
///   anyway. Parts that wind the other way are left out (possibly all of it,
///   giving no triangles). Polygons touching themselves at a vertex (a
///   keyhole cut to a hole, two lobes sharing a corner) come out tiled.
///
/// Working memory is kept per thread and reused by the next call (up to
/// 16 MiB; more is freed after the call), so repeated calls allocate only
/// the returned triangles.
///
/// # Errors
///
/// * [`TriangulateError::NonFinite`] if a coordinate is NaN or infinite;
/// * [`TriangulateError::TooFewPoints`] if fewer than three distinct points
///   remain after merging repeats;
/// * [`TriangulateError::ZeroArea`] if the points are all collinear;
/// * [`TriangulateError::TooManyPoints`] if there are more points than `u32`
///   can index.
///
/// # Example
///
/// ```
/// use glam::DVec2;
/// use umbra_raster::triangulate_polygon_2d;
///
/// // An L-shape, clockwise.
/// let l_shape = [
///     DVec2::new(0.0, 0.0),
///     DVec2::new(0.0, 2.0),
///     DVec2::new(1.0, 2.0),
///     DVec2::new(1.0, 1.0),
///     DVec2::new(2.0, 1.0),
///     DVec2::new(2.0, 0.0),
/// ];
/// let triangles = triangulate_polygon_2d(&l_shape)?;
/// assert_eq!(triangles.len(), 4);
/// # Ok::<(), umbra_raster::TriangulateError>(())
/// ```
pub fn triangulate_polygon_2d(points: &[DVec2]) -> Result<Vec<[u32; 3]>, TriangulateError> {
    check_count(points.len())?;
    with_workspace(|workspace| {
        let ring = Ring::new(points.len(), |i| points[i], None, &mut workspace.vertices)?;
        Ok(triangulate_ring(ring, workspace))
    })
}

/// Triangulates a polygon in 3D, such as an OBJ face with more than three
/// corners, in the plane of its Newell normal (docs/MODEL.md §2).
///
/// The face is projected along the axis where its Newell normal is largest
/// and triangulated there as by [`triangulate_polygon_2d`], so that every
/// triangle's normal has the Newell normal's sign along that axis and the
/// face keeps its front side. A face that is not planar can fold in that
/// projection: lose triangles, or give some that face against its normal.
/// It is then projected onto the plane at right angles to its Newell
/// normal instead, and the better of the two is kept — fewer triangles
/// missing, then fewer facing away ([`triangulate_face_3d`] says how many,
/// if any, are still missing). A quad that crosses itself in both is split
/// along the diagonal whose away-facing triangle turns away least, so its
/// surface stays whole. A planar face never folds.
///
/// # Errors
///
/// As for [`triangulate_polygon_2d`], plus [`TriangulateError::ZeroArea`] when
/// the Newell normal is zero.
///
/// # Example
///
/// ```
/// use glam::Vec3;
/// use umbra_raster::triangulate_polygon_3d;
///
/// // A quad facing +x.
/// let quad = [
///     Vec3::new(1.0, 0.0, 0.0),
///     Vec3::new(1.0, 1.0, 0.0),
///     Vec3::new(1.0, 1.0, 1.0),
///     Vec3::new(1.0, 0.0, 1.0),
/// ];
/// assert_eq!(triangulate_polygon_3d(&quad)?, vec![[0, 1, 2], [0, 2, 3]]);
/// # Ok::<(), umbra_raster::TriangulateError>(())
/// ```
pub fn triangulate_polygon_3d(points: &[Vec3]) -> Result<Vec<[u32; 3]>, TriangulateError> {
    triangulate_face_3d(points).map(|face| face.triangles)
}

/// A face's triangles ([`triangulate_face_3d`]) and how many it should have.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct FaceTriangles {
    /// Index triples into the face's points, as
    /// [`triangulate_polygon_3d`] gives them.
    pub triangles: Vec<[u32; 3]>,
    /// The face's corners once repeats are merged and the tips of
    /// zero-width spikes dropped: a simple face gives `corners − 2`
    /// triangles.
    pub corners: usize,
    /// How many of the triangles face against the face's Newell normal:
    /// zero for a face that is simple seen along its normal; a quad folded
    /// so far that it crosses itself seen from every side keeps its surface
    /// whole with one.
    pub facing_away: usize,
}

impl FaceTriangles {
    /// Triangles the face should have but did not get: zero for a face
    /// that is simple in one of its projections; a face that crosses
    /// itself in both loses the parts that wind the other way.
    pub fn missing(&self) -> usize {
        self.corners
            .saturating_sub(2)
            .saturating_sub(self.triangles.len())
    }
}

/// [`triangulate_polygon_3d`], with the number of corners the triangles
/// came from, so that a caller can tell (and say) when a face lost part of
/// its area ([`FaceTriangles::missing`]).
///
/// # Errors
///
/// As for [`triangulate_polygon_3d`].
pub fn triangulate_face_3d(points: &[Vec3]) -> Result<FaceTriangles, TriangulateError> {
    check_count(points.len())?;
    let projection = NewellProjection::new(points)?;
    with_workspace(|workspace| {
        let along_axis =
            triangulate_projected(points, &projection, FaceProjection::Axis, workspace)?;
        let flaws = |face: &FaceTriangles| (face.missing(), face.facing_away);
        let axis_flaws = flaws(&along_axis);
        if axis_flaws == (0, 0) {
            return Ok(along_axis);
        }
        // Folded along the axis (plane.rs): it lost triangles, or gave
        // some that face against the normal. Project onto the plane at
        // right angles to the normal, and keep whichever is better: fewer
        // triangles missing, then fewer facing away.
        let normal = projection.normal_basis(points[0]);
        let best = match triangulate_projected(points, &projection, normal, workspace) {
            Ok(on_normal) if flaws(&on_normal) < axis_flaws => on_normal,
            _ => along_axis,
        };
        // A quad folded so far that it crosses itself seen from every side
        // (a scan's quads can be): rather than lose a lobe, split it along
        // the diagonal whose worse triangle faces the normal's way most,
        // keeping its surface whole (one triangle then faces away).
        if best.missing() > 0 && points.len() == 4 && best.corners == 4 {
            let triangles = projection.folded_quad(points).to_vec();
            return Ok(FaceTriangles {
                facing_away: projection.facing_away(points, &triangles),
                triangles,
                corners: 4,
            });
        }
        Ok(best)
    })
}

/// The triangles of `points` in one of its projections.
fn triangulate_projected(
    points: &[Vec3],
    projection: &NewellProjection,
    face: FaceProjection,
    workspace: &mut Workspace,
) -> Result<FaceTriangles, TriangulateError> {
    let winding = match face {
        FaceProjection::Axis => projection.winding,
        // u × v is along the normal: the projected face winds positively.
        FaceProjection::Normal { .. } => Winding::CounterClockwise,
    };
    let ring = Ring::new(
        points.len(),
        |i| projection.project_by(&face, points[i]),
        Some(winding),
        &mut workspace.vertices,
    )?;
    let corners = ring.len;
    let triangles = triangulate_ring(ring, workspace);
    Ok(FaceTriangles {
        facing_away: projection.facing_away(points, &triangles),
        triangles,
        corners,
    })
}

/// Indices are `u32`, so no more points than that can address.
fn check_count(count: usize) -> Result<(), TriangulateError> {
    if count > u32::MAX as usize {
        return Err(TriangulateError::TooManyPoints { count });
    }
    Ok(())
}

/// Fans a strictly convex ring, ear clips anything else; gives the ring's
/// storage back to `workspace`.
fn triangulate_ring(mut ring: Ring, workspace: &mut Workspace) -> Vec<[u32; 3]> {
    let mut triangles = Vec::with_capacity(ring.len - 2);
    match ring.shape() {
        Shape::StrictlyConvex => ring.fan(&mut triangles),
        Shape::General => {
            ear_clip::clip_ears(&mut ring, &mut triangles, &mut workspace.clip);
        }
    }
    workspace.vertices = ring.into_storage();
    triangles
}
