//! Homogeneous clipping of triangles in clip space.
//!
//! A triangle is clipped against the depth range (`0 ≤ z ≤ w`, which is the
//! near and the far plane in either depth convention), a plane `w ≥ W_MIN`
//! that keeps every later division away from zero, and a guard band in x and
//! y that is much larger than the viewport. Clipping against the guard band
//! rather than the viewport means almost no visible triangle is ever cut: the
//! exact edge functions discard off-screen pixels for free, and the guard band
//! only exists so that screen coordinates stay small enough for exact
//! fixed-point edge functions (see [`crate::setup`]).
//!
//! Watertightness: an intersection point is always computed from the inside
//! vertex towards the outside one, with the same formula, in `f64`. Two
//! triangles that share the edge AB (one walking it as AB, the other as BA)
//! therefore get bit-identical clipped vertices, and the snapped edges they
//! share stay shared.

use glam::{DVec4, Vec4};

/// A vertex after the vertex stage: its clip-space position and `N`
/// attributes to interpolate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ClipVertex<const N: usize> {
    /// Position in homogeneous clip space (after model-view-projection).
    pub pos_clip: Vec4,
    /// Attributes, interpolated across the triangle for each fragment.
    pub attrs: [f32; N],
}

impl<const N: usize> ClipVertex<N> {
    /// A vertex at `pos_clip` with attributes `attrs`.
    pub fn new(pos_clip: Vec4, attrs: [f32; N]) -> Self {
        Self { pos_clip, attrs }
    }
}

/// Smallest `w` a clipped vertex may have. Only projections whose near plane
/// lies closer than this (in clip-space units) ever meet this plane.
pub(crate) const W_MIN: f64 = 1e-5;

/// Half-extent of the guard band, in pixels from the viewport centre. Keeps
/// fixed-point coordinates below 2^24 so edge functions fit easily in `i64`.
pub(crate) const GUARD_BAND_PX: f64 = 32768.0;

/// The clip planes, in the order they are applied.
const PLANE_COUNT: usize = 7;

/// Most vertices a triangle can have after clipping: each plane adds at most one.
pub(crate) const MAX_CLIPPED_VERTICES: usize = 3 + PLANE_COUNT;

/// A vertex during clipping: position in `f64` for exact-as-possible
/// intersections, attributes in `f32`.
#[derive(Debug, Clone, Copy)]
pub(crate) struct ClipPoint<const N: usize> {
    pub pos: DVec4,
    pub attrs: [f32; N],
}

impl<const N: usize> ClipPoint<N> {
    /// A placeholder point, to initialise fixed-size polygons.
    pub const ORIGIN: Self = Self {
        pos: DVec4::ZERO,
        attrs: [0.0; N],
    };
}

impl<const N: usize> From<&ClipVertex<N>> for ClipPoint<N> {
    fn from(v: &ClipVertex<N>) -> Self {
        Self {
            pos: v.pos_clip.as_dvec4(),
            attrs: v.attrs,
        }
    }
}

/// The clip volume for one viewport: the depth range, `w ≥ W_MIN` and the
/// guard band.
#[derive(Debug, Clone, Copy)]
pub(crate) struct ClipVolume {
    guard_x: f64,
    guard_y: f64,
}

impl ClipVolume {
    /// The clip volume whose guard band extends [`GUARD_BAND_PX`] pixels from
    /// the centre of a `width`×`height` viewport.
    pub fn new(width: u32, height: u32) -> Self {
        Self {
            guard_x: GUARD_BAND_PX / (0.5 * f64::from(width)),
            guard_y: GUARD_BAND_PX / (0.5 * f64::from(height)),
        }
    }

    /// Signed distance-like value of `p` to plane `plane`: inside when ≥ 0.
    #[inline]
    fn distance(&self, plane: usize, p: DVec4) -> f64 {
        match plane {
            0 => p.w - W_MIN,
            1 => p.z,
            2 => p.w - p.z,
            3 => p.x + self.guard_x * p.w,
            4 => self.guard_x * p.w - p.x,
            5 => p.y + self.guard_y * p.w,
            _ => self.guard_y * p.w - p.y,
        }
    }

    /// One bit per plane that `p` lies outside of (bit `i` for plane `i` of
    /// [`Self::distance`]). Straight-line code: this runs for every vertex
    /// of every triangle.
    #[inline]
    pub fn outcode(&self, p: DVec4) -> u8 {
        // NaN is outside too: only a definite `d >= 0` is inside.
        let outside = |d: f64| u8::from(d.partial_cmp(&0.0).is_none_or(|o| o.is_lt()));
        let (gx, gy) = (self.guard_x * p.w, self.guard_y * p.w);
        outside(p.w - W_MIN)
            | outside(p.z) << 1
            | outside(p.w - p.z) << 2
            | outside(p.x + gx) << 3
            | outside(gx - p.x) << 4
            | outside(p.y + gy) << 5
            | outside(gy - p.y) << 6
    }

    /// Clips the triangle `tri` against the planes in `planes` (a union of
    /// outcodes) and writes the convex polygon that remains to `out`, in the
    /// triangle's winding. Returns the polygon's vertex count (0 when nothing
    /// is left).
    pub fn clip_triangle<const N: usize>(
        &self,
        tri: [ClipPoint<N>; 3],
        planes: u8,
        out: &mut [ClipPoint<N>; MAX_CLIPPED_VERTICES],
    ) -> usize {
        let mut scratch = [tri[0]; MAX_CLIPPED_VERTICES];
        out[..3].copy_from_slice(&tri);
        let mut len = 3;
        for plane in 0..PLANE_COUNT {
            if planes & (1 << plane) == 0 {
                continue;
            }
            scratch[..len].copy_from_slice(&out[..len]);
            len = self.clip_polygon_against(plane, &scratch[..len], out);
            if len < 3 {
                return 0;
            }
        }
        len
    }

    /// One Sutherland–Hodgman step: the part of `input` inside `plane`.
    fn clip_polygon_against<const N: usize>(
        &self,
        plane: usize,
        input: &[ClipPoint<N>],
        out: &mut [ClipPoint<N>; MAX_CLIPPED_VERTICES],
    ) -> usize {
        let mut len = 0;
        for (i, current) in input.iter().enumerate() {
            let next = &input[(i + 1) % input.len()];
            let d_current = self.distance(plane, current.pos);
            let d_next = self.distance(plane, next.pos);
            let current_inside = d_current >= 0.0;
            let next_inside = d_next >= 0.0;
            if current_inside {
                out[len] = *current;
                len += 1;
            }
            if current_inside != next_inside {
                // Always from the inside vertex: see the module docs.
                out[len] = if current_inside {
                    intersect(current, d_current, next, d_next)
                } else {
                    intersect(next, d_next, current, d_current)
                };
                len += 1;
            }
        }
        len
    }
}

/// The point where the edge from `inside` (distance `d_in ≥ 0`) to
/// `outside` (distance `d_out < 0`) crosses the plane.
#[inline]
fn intersect<const N: usize>(
    inside: &ClipPoint<N>,
    d_in: f64,
    outside: &ClipPoint<N>,
    d_out: f64,
) -> ClipPoint<N> {
    let t = d_in / (d_in - d_out);
    let t_attr = t as f32;
    let mut attrs = inside.attrs;
    for (a, b) in attrs.iter_mut().zip(outside.attrs.iter()) {
        *a += (b - *a) * t_attr;
    }
    ClipPoint {
        pos: inside.pos + (outside.pos - inside.pos) * t,
        attrs,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn point(x: f64, y: f64, z: f64, w: f64) -> ClipPoint<1> {
        ClipPoint {
            pos: DVec4::new(x, y, z, w),
            attrs: [x as f32],
        }
    }

    #[test]
    fn shared_edge_clips_to_the_same_point_in_both_directions() {
        let volume = ClipVolume::new(640, 480);
        let a = point(0.1, 0.2, 0.5, 1.0);
        let b = point(0.3, -0.7, -0.4, -0.6); // behind the eye
        let c = point(-0.5, 0.5, 0.5, 1.0);
        let planes = volume.outcode(a.pos) | volume.outcode(b.pos) | volume.outcode(c.pos);
        let mut first = [a; MAX_CLIPPED_VERTICES];
        let mut second = [a; MAX_CLIPPED_VERTICES];
        let n1 = volume.clip_triangle([a, b, c], planes, &mut first);
        let n2 = volume.clip_triangle([b, a, c], planes, &mut second);
        let on_ab = |poly: &[ClipPoint<1>]| -> Vec<DVec4> {
            poly.iter()
                .map(|p| p.pos)
                .filter(|p| *p != a.pos && *p != c.pos)
                .collect()
        };
        let (mut p1, mut p2) = (on_ab(&first[..n1]), on_ab(&second[..n2]));
        p1.sort_by(|l, r| l.x.total_cmp(&r.x));
        p2.sort_by(|l, r| l.x.total_cmp(&r.x));
        assert!(!p1.is_empty());
        // Bit-identical, not merely close.
        assert_eq!(
            p1.iter()
                .map(|p| p.to_array().map(f64::to_bits))
                .collect::<Vec<_>>(),
            p2.iter()
                .map(|p| p.to_array().map(f64::to_bits))
                .collect::<Vec<_>>()
        );
    }

    #[test]
    fn every_clipped_vertex_lies_in_the_volume() {
        let volume = ClipVolume::new(100, 100);
        let tri = [
            point(0.0, 0.0, 0.5, 1.0),
            point(1e7, 0.0, 0.5, 1.0),
            point(0.0, -3.0, -2.0, 0.0),
        ];
        let planes = tri.iter().fold(0, |acc, p| acc | volume.outcode(p.pos));
        let mut out = [tri[0]; MAX_CLIPPED_VERTICES];
        let n = volume.clip_triangle(tri, planes, &mut out);
        assert!(n >= 3);
        for p in &out[..n] {
            for plane in 0..PLANE_COUNT {
                // Allow rounding of the intersection itself.
                assert!(volume.distance(plane, p.pos) >= -1e-9 * p.pos.abs().max_element());
            }
            assert!(p.pos.w >= W_MIN * 0.999);
        }
    }

    #[test]
    fn outcodes_agree_with_the_plane_distances() {
        let volume = ClipVolume::new(64, 48);
        let points = [
            DVec4::new(0.0, 0.0, 0.5, 1.0),
            DVec4::new(2000.0, -3.0, 0.5, 1.0),
            DVec4::new(-2000.0, 5000.0, -0.1, 1.0),
            DVec4::new(0.0, 0.0, 2.0, 1.0),
            DVec4::new(1.0, 1.0, 0.0, 0.0),
            DVec4::new(0.1, 0.1, 0.1, -1.0),
        ];
        for p in points {
            let expected = (0..PLANE_COUNT).fold(0u8, |code, plane| {
                code | (u8::from(volume.distance(plane, p) < 0.0) << plane)
            });
            assert_eq!(volume.outcode(p), expected, "{p}");
        }
    }

    #[test]
    fn nan_is_outside_every_plane() {
        let volume = ClipVolume::new(10, 10);
        assert_eq!(
            volume.outcode(DVec4::splat(f64::NAN)),
            (1 << PLANE_COUNT) - 1
        );
    }
}
