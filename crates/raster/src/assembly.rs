//! Primitive assembly: a draw's triangle list turned into set-up
//! triangles. Each triangle is checked, clipped, projected and set up, in
//! submission order.

use crate::clip::{ClipPoint, ClipVertex, ClipVolume, MAX_CLIPPED_VERTICES};
use crate::setup::{ScreenVertex, Setup, Triangle, Viewport, setup_triangle};
use crate::state::{CullMode, DrawState};
use crate::stats::DrawStats;

/// What setup needs to know about the target and the draw state.
#[derive(Clone, Copy)]
pub(crate) struct SetupContext {
    volume: ClipVolume,
    viewport: Viewport,
    cull: CullMode,
}

impl SetupContext {
    /// The context of a draw with `state` into a `width × height` target.
    pub fn new(width: u32, height: u32, state: &DrawState) -> Self {
        Self {
            volume: ClipVolume::new(width, height),
            viewport: Viewport { width, height },
            cull: state.cull,
        }
    }

    /// Clips, projects and sets up `triangles` (the first of which is
    /// triangle `first_primitive` of the draw), appending to `out` and
    /// `out_attrs` in order.
    pub fn run<const N: usize>(
        &self,
        vertices: &[ClipVertex<N>],
        triangles: &[[u32; 3]],
        first_primitive: usize,
        out: &mut Vec<Triangle>,
        out_attrs: &mut Vec<[[f32; N]; 3]>,
        stats: &mut DrawStats,
    ) {
        let Viewport { width, height } = self.viewport;
        let mut polygon = [ClipPoint::<N>::ORIGIN; MAX_CLIPPED_VERTICES];
        let mut projected = [None::<ScreenVertex>; MAX_CLIPPED_VERTICES];

        for (offset, tri) in triangles.iter().enumerate() {
            let primitive = (first_primitive + offset) as u32;
            let corners = tri.map(|i| &vertices[i as usize]);
            if !corners.iter().all(|v| v.pos_clip.is_finite()) {
                stats.rejected += 1;
                continue;
            }
            let points = corners.map(ClipPoint::from);
            let codes = points.map(|p| self.volume.outcode(p.pos));
            if codes[0] & codes[1] & codes[2] != 0 {
                stats.outside += 1;
                continue;
            }
            let crossed = codes[0] | codes[1] | codes[2];
            let len = if crossed == 0 {
                polygon[..3].copy_from_slice(&points);
                3
            } else {
                stats.clipped += 1;
                self.volume.clip_triangle(points, crossed, &mut polygon)
            };
            if len < 3 {
                stats.outside += 1;
                continue;
            }
            for (slot, point) in projected.iter_mut().zip(&polygon[..len]) {
                *slot = self.viewport.project(point);
            }
            let before = out.len();
            let mut culled = false;
            // The clipped polygon is convex: a fan from its first vertex.
            for i in 1..len - 1 {
                let (Some(a), Some(b), Some(c)) = (projected[0], projected[i], projected[i + 1])
                else {
                    continue;
                };
                match setup_triangle([a, b, c], self.cull, width, height, primitive) {
                    Setup::Ready { triangle, swapped } => {
                        let mut vertex_attrs =
                            [polygon[0].attrs, polygon[i].attrs, polygon[i + 1].attrs];
                        if swapped {
                            vertex_attrs.swap(1, 2);
                        }
                        out.push(triangle);
                        out_attrs.push(vertex_attrs);
                    }
                    Setup::Culled => culled = true,
                    Setup::Empty => {}
                }
            }
            if out.len() > before {
                stats.visible += 1;
            } else if culled {
                stats.culled += 1;
            } else {
                stats.empty += 1;
            }
        }
    }
}
