//! Working memory kept per thread between triangulations (docs/MODEL.md §2).
//!
//! Ear clipping needs a few arrays proportional to the polygon: the ring, the
//! blocker grid, the candidate queue. Allocated afresh on every call, they
//! can cost more than the clipping itself for a large polygon: an allocator
//! that handed the previous call's memory back to the system maps fresh pages,
//! and every page faults on first touch. So each thread keeps its arrays and
//! reuses them, and a call allocates only the triangles it returns. Arrays
//! that grew past [`RETAINED_BYTES`] are freed after the call, so one huge
//! polygon does not pin its memory for the thread's lifetime.

use std::cell::Cell;

use super::ear_clip::ClipBuffers;
use super::ring::Vertex;

/// The most memory a thread keeps between calls: enough for polygons of
/// some 150 000 vertices (at most about 100 bytes per vertex).
const RETAINED_BYTES: usize = 16 << 20;

/// Every array a triangulation works in.
#[derive(Default)]
pub(crate) struct Workspace {
    /// Storage for the ring's vertices.
    pub vertices: Vec<Vertex>,
    /// The grid's and the queue's arrays.
    pub clip: ClipBuffers,
}

thread_local! {
    static WORKSPACE: Cell<Workspace> = const {
        Cell::new(Workspace {
            vertices: Vec::new(),
            clip: ClipBuffers::new(),
        })
    };
}

/// Runs `work` with this thread's workspace. The workspace is taken out of
/// its slot for the duration, so a nested call (there is none today) would
/// simply start from an empty one.
pub(crate) fn with_workspace<R>(work: impl FnOnce(&mut Workspace) -> R) -> R {
    let mut workspace = WORKSPACE.take();
    let result = work(&mut workspace);
    let retained = workspace.vertices.capacity() * std::mem::size_of::<Vertex>()
        + workspace.clip.retained_bytes();
    if retained <= RETAINED_BYTES {
        WORKSPACE.set(workspace);
    }
    result
}

#[cfg(test)]
mod tests {
    use glam::DVec2;

    use super::*;
    use crate::triangulate::triangulate_polygon_2d;

    fn star(tips: usize, inner: f64) -> Vec<DVec2> {
        (0..2 * tips)
            .map(|k| {
                let angle = std::f64::consts::PI * k as f64 / tips as f64;
                let radius = if k % 2 == 0 { 1.0 } else { inner };
                radius * DVec2::new(angle.cos(), angle.sin())
            })
            .collect()
    }

    /// Reused arrays must not leak state from one call into the next: a
    /// polygon triangulates the same before and after others, and a failed
    /// call leaves the workspace usable.
    #[test]
    fn reuse_changes_no_result() {
        let (small, large) = (star(5, 0.4), star(500, 0.8));
        let first = triangulate_polygon_2d(&small).expect("valid polygon");
        triangulate_polygon_2d(&large).expect("valid polygon");
        let collinear = [DVec2::ZERO, DVec2::ONE, DVec2::splat(2.0)];
        assert!(triangulate_polygon_2d(&collinear).is_err());
        assert_eq!(triangulate_polygon_2d(&small), Ok(first));
        let kept = WORKSPACE.take();
        assert!(kept.vertices.capacity() >= large.len());
        WORKSPACE.set(kept);
    }
}
