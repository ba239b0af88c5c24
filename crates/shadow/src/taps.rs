//! A receiver's filter taps in a map's texel space, without a matrix per
//! tap (docs/MODEL.md §8, phase 2).
//!
//! The taps of one lookup lie on the receiver's tangent plane, at
//! `p + o1 · s1 + o2 · s2` (offsets `o1`, `o2` in texels along the steps
//! `s1`, `s2`). A projection is linear in homogeneous coordinates, so the
//! homogeneous texel coordinates `(X, Y, W)` of a tap are
//! `h(o1, o2) = h0 + o1 · h1 + o2 · h2`, three vectors computed once per
//! lookup; the texel is `(X / W, Y / W)`. For an orthographic map `W = 1`
//! and this is the exact texel; for perspective and cube maps it is the
//! same projection, rounded differently. A cube map's plane uses the face
//! that sees the receiver; a lookup whose taps leave that face goes
//! through the exact path instead.

use glam::{Mat4, Vec3, Vec4};

use crate::texels::Window;

/// What a lookup's taps read: see [`TexelPlane::footprint`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Footprint {
    /// Whether the plane covers the taps ([`TexelPlane::covers`]).
    pub covered: bool,
    /// `[x0, y0, x1, y1]` and whether every tap has a texel; `None` when
    /// unknown.
    pub rect: Option<([usize; 4], bool)>,
}

impl Footprint {
    /// The footprint of a tap square from its four corners: `covered`
    /// when all lie in front of the light and on the face (a single-face
    /// map, not `cube`, covers any taps: those off it are checked one by
    /// one), `known` when all project to finite texel coordinates, whose
    /// truncated extremes are `[lo_x, lo_y, hi_x, hi_y]`, on a map of
    /// `size`² texels per face.
    ///
    /// Truncation, not floor (a library call): trunc(v) − 2 ≤ floor(v) − 1
    /// and trunc(v) + 2 ≥ floor(v) + 1, so the rectangle holds at least
    /// the texels of floor(v) ± 1.
    #[inline(always)]
    pub fn from_extremes(
        covered: bool,
        known: bool,
        [lo_x, lo_y, hi_x, hi_y]: [i64; 4],
        size: u32,
        cube: bool,
    ) -> Self {
        let covered = covered || !cube;
        if !(known && covered) {
            return Self {
                covered,
                rect: None,
            };
        }
        let last = size as i64 - 1;
        let (x0, y0) = (lo_x.saturating_sub(2), lo_y.saturating_sub(2));
        let (x1, y1) = (hi_x.saturating_add(2), hi_y.saturating_add(2));
        let inside = cube || (x0 >= 0 && y0 >= 0 && x1 <= last && y1 <= last);
        let clamp = |v: i64| v.clamp(0, last.max(0)) as usize;
        Self {
            covered,
            rect: Some(([clamp(x0), clamp(y0), clamp(x1), clamp(y1)], inside)),
        }
    }
}

/// The homogeneous texel coordinates of a receiver's taps: `h0 + o1 · h1 +
/// o2 · h2`, on one face of a map.
#[derive(Debug, Clone, Copy)]
pub(crate) struct TexelPlane {
    h0: Vec3,
    h1: Vec3,
    h2: Vec3,
    /// The face the plane looks up, and where its texels are stored.
    face: usize,
    window: Window,
    size: u32,
    /// Cube faces clamp a tap into the face (the exact path does too);
    /// single-face maps see nothing outside.
    cube: bool,
}

impl TexelPlane {
    /// The taps `pos + o1 · step1 + o2 · step2` (world) seen through
    /// `view_projection` on face `face` (stored as `window`) of a map of
    /// `size`² texels per face.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        view_projection: Mat4,
        face: usize,
        window: Window,
        cube: bool,
        size: u32,
        pos: Vec3,
        step1: Vec3,
        step2: Vec3,
    ) -> Self {
        let half_size = 0.5 * size as f32;
        // The raster core's viewport (NDC y up, rows down), before the
        // divide: X = (x + w) · size / 2, Y = (w − y) · size / 2.
        let texel = |clip: Vec4| {
            Vec3::new(
                (clip.x + clip.w) * half_size,
                (clip.w - clip.y) * half_size,
                clip.w,
            )
        };
        Self {
            h0: texel(view_projection * pos.extend(1.0)),
            h1: texel(view_projection * step1.extend(0.0)),
            h2: texel(view_projection * step2.extend(0.0)),
            face,
            window,
            size,
            cube,
        }
    }

    /// The plane with homogeneous texel coordinates `[h0, h1, h2]` (as
    /// [`Self::coordinates`] gives them) on face `face`, stored as
    /// `window`, of a cube map or not of `size`² texels per face.
    pub fn from_coordinates(
        [h0, h1, h2]: [Vec3; 3],
        face: usize,
        window: Window,
        cube: bool,
        size: u32,
    ) -> Self {
        Self {
            h0,
            h1,
            h2,
            face,
            window,
            size,
            cube,
        }
    }

    /// Whether every tap within ±`extent` texels of the receiver can be
    /// looked up on this plane: always for a single-face map (taps outside
    /// it are checked one by one); for a cube map when the four corners of
    /// the tap square, and so (the image of a square being convex) every
    /// tap, lie in front of the light on this face.
    pub fn covers(&self, extent: f32) -> bool {
        self.footprint(extent).covered
    }

    /// `h0`, `h1`, `h2`: the homogeneous texel coordinates of the receiver
    /// and their change per texel of offset along each tangent.
    pub fn coordinates(&self) -> [Vec3; 3] {
        [self.h0, self.h1, self.h2]
    }

    /// Where the plane's face's texels are stored.
    pub fn window(&self) -> Window {
        self.window
    }

    /// The face the plane looks up.
    pub fn face(&self) -> usize {
        self.face
    }

    /// What the taps within ±`extent` texels of the receiver read, from
    /// the four corners of their square: whether the plane covers them
    /// ([`Self::covers`]), and the texels `x0..=x1` × `y0..=y1` (inside
    /// the map) that hold every texel they read — with a margin of one to
    /// two texels against rounding — with whether every such tap has a
    /// texel (none falls outside a single-face map). No rectangle when
    /// unknown: a corner behind the light, or taps leaving a cube face.
    pub fn footprint(&self, extent: f32) -> Footprint {
        let size = self.size as f32;
        // The four corners at once, one per lane of a `Vec4` (every CPU
        // has 4-wide vectors): (−e, −e), (e, −e), (−e, e), (e, e), each
        // `h0 + o1 · h1 + o2 · h2` as the taps compute it.
        let o1 = Vec4::new(-extent, extent, -extent, extent);
        let o2 = Vec4::new(-extent, -extent, extent, extent);
        let corner = |c0: f32, c1: f32, c2: f32| Vec4::splat(c0) + o1 * c1 + o2 * c2;
        let hx = corner(self.h0.x, self.h1.x, self.h2.x);
        let hy = corner(self.h0.y, self.h1.y, self.h2.y);
        let w = corner(self.h0.z, self.h1.z, self.h2.z);
        let (x, y) = (hx / w, hy / w);
        let in_front = w.cmpgt(Vec4::ZERO);
        let covered = (in_front
            & x.cmpge(Vec4::ZERO)
            & x.cmple(Vec4::splat(size))
            & y.cmpge(Vec4::ZERO)
            & y.cmple(Vec4::splat(size)))
        .all();
        // Finite (NaN is not): below +∞ in magnitude.
        let finite = |v: Vec4| v.abs().cmplt(Vec4::INFINITY);
        let known = (in_front & finite(x) & finite(y)).all();
        // Every corner is finite where the rectangle is used, so the
        // extremes are plain.
        let (lo_x, hi_x) = (x.min_element(), x.max_element());
        let (lo_y, hi_y) = (y.min_element(), y.max_element());
        Footprint::from_extremes(
            covered,
            known,
            [lo_x as i64, lo_y as i64, hi_x as i64, hi_y as i64],
            self.size,
            self.cube,
        )
    }

    /// The part of a tap's coordinates shared by one row of taps (offset
    /// `o2`).
    #[inline(always)]
    pub fn row(&self, o2: f32) -> Vec3 {
        self.h0 + o2 * self.h2
    }

    /// Where the texel of tap `o1` on `row` is stored, or `None` when no
    /// texel sees it (behind the light, or outside a single-face map) or
    /// its distance is +∞ (outside the face's window).
    #[inline(always)]
    pub fn texel_index(&self, row: Vec3, o1: f32) -> Option<usize> {
        let h = row + o1 * self.h1;
        // Behind the light (or NaN): no texel sees it.
        if h.z.is_nan() || h.z <= 0.0 {
            return None;
        }
        let size = self.size as f32;
        let inverse_w = 1.0 / h.z;
        let mut fx = h.x * inverse_w;
        let mut fy = h.y * inverse_w;
        if self.cube {
            fx = fx.clamp(0.0, size - 1.0);
            fy = fy.clamp(0.0, size - 1.0);
        } else if !(fx >= 0.0 && fx < size && fy >= 0.0 && fy < size) {
            return None;
        }
        // Truncation of values in [0, size) (a NaN clamps to NaN and
        // truncates to 0).
        self.window.index(fx as u32, fy as u32)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use umbra_raster::texel_blocks::{blocked_index, blocked_position};

    /// The footprint's rectangle holds the texel of every tap within the
    /// extent (sampled on a grid reaching the corners), and a covering
    /// plane puts every tap in front of the light and on the face: over
    /// perspective, orthographic and cube-face planes, near and grazing.
    #[test]
    fn the_footprint_holds_every_tap() {
        let size = 128u32;
        let whole = Window::whole(size);
        let view = Mat4::look_at_rh(Vec3::new(1.0, 4.0, 2.0), Vec3::ZERO, Vec3::Y);
        let projections = [
            Mat4::perspective_rh(1.2, 1.0, 20.0, 0.01),
            Mat4::perspective_rh(std::f32::consts::FRAC_PI_2, 1.0, 20.0, 0.01),
            Mat4::orthographic_rh(-3.0, 3.0, -3.0, 3.0, 20.0, 0.01),
        ];
        let mut seed = 0x2545_f491_u32;
        let mut next = move || {
            seed ^= seed << 13;
            seed ^= seed >> 17;
            seed ^= seed << 5;
            seed as f32 / u32::MAX as f32 - 0.5
        };
        let (mut checked, mut with_rect) = (0, 0);
        for projection in projections {
            let view_projection = projection * view;
            for cube in [false, true] {
                for _ in 0..200 {
                    let pos = Vec3::new(3.0 * next(), 0.5 * next(), 3.0 * next());
                    let scale = 0.05 * (next() + 0.6);
                    let step1 = Vec3::new(next(), next(), next()) * scale;
                    let step2 = Vec3::new(next(), next(), next()) * scale;
                    let plane =
                        TexelPlane::new(view_projection, 0, whole, cube, size, pos, step1, step2);
                    let extent = 24.0 * (next() + 0.5);
                    let footprint = plane.footprint(extent);
                    with_rect += usize::from(footprint.rect.is_some());
                    for j in 0..=8 {
                        for i in 0..=8 {
                            let o1 = extent * (i as f32 / 4.0 - 1.0);
                            let o2 = extent * (j as f32 / 4.0 - 1.0);
                            let h = plane.row(o2) + o1 * plane.coordinates()[1];
                            if footprint.covered && cube {
                                assert!(h.z > 0.0, "a covered tap behind the light");
                            }
                            let Some(index) = plane.texel_index(plane.row(o2), o1) else {
                                continue;
                            };
                            checked += 1;
                            let (x, y) = blocked_position(index, size);
                            let (x, y) = (x as usize, y as usize);
                            if let Some(([x0, y0, x1, y1], _)) = footprint.rect {
                                assert!(
                                    (x0..=x1).contains(&x) && (y0..=y1).contains(&y),
                                    "tap ({x}, {y}) outside {:?}",
                                    [x0, y0, x1, y1]
                                );
                            }
                        }
                    }
                }
            }
        }
        assert!(
            checked > 50_000 && with_rect > 600,
            "{checked} taps, {with_rect} rectangles"
        );
    }

    /// The plane's texel is the one the full projection gives, for taps
    /// away from texel edges.
    #[test]
    fn plane_taps_match_projected_taps() {
        let size = 256u32;
        let view = Mat4::look_at_rh(Vec3::new(1.0, 4.0, 2.0), Vec3::ZERO, Vec3::Y);
        let projections = [
            Mat4::perspective_rh(1.2, 1.0, 20.0, 0.01),
            Mat4::orthographic_rh(-3.0, 3.0, -3.0, 3.0, 20.0, 0.01),
        ];
        let pos = Vec3::new(0.3, 0.0, -0.2);
        let (step1, step2) = (Vec3::new(0.011, 0.0, 0.002), Vec3::new(0.0, 0.003, 0.013));
        for projection in projections {
            let view_projection = projection * view;
            let whole = Window::whole(size);
            let plane = TexelPlane::new(view_projection, 0, whole, false, size, pos, step1, step2);
            for (o1, o2) in [(0.0, 0.0), (-7.5, 3.25), (12.0, -9.0), (2.5, 2.5)] {
                let clip = view_projection * (pos + o1 * step1 + o2 * step2).extend(1.0);
                let fx = (clip.x / clip.w * 0.5 + 0.5) * size as f32;
                let fy = (0.5 - clip.y / clip.w * 0.5) * size as f32;
                let expected = blocked_index(fx as u32, fy as u32, size);
                assert_eq!(plane.texel_index(plane.row(o2), o1), Some(expected));
            }
        }
    }
}
