//! The depth-only path against the full one: `Rasterizer::draw_depth`
//! must keep exactly the depths `Rasterizer::draw` keeps — same clipping,
//! setup, fill rule and depth test — bit for bit, for any thread count.

use glam::{Vec2, Vec4};
use umbra_raster::{
    ClipVertex, CullMode, DepthTarget, DepthTest, DrawState, Fragment, FragmentShader, Framebuffer,
    FramebufferError, Interpolation, Rasterizer,
};

/// A shader that shades nothing (the full path needs one).
struct Nothing;

impl FragmentShader<0> for Nothing {
    fn shade(&self, _: &Fragment<0>) -> Vec4 {
        Vec4::ONE
    }
}

/// xorshift64*: small, seeded, deterministic.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> f32 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        let bits = self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 40;
        bits as f32 / (1u64 << 24) as f32
    }

    /// Uniform in [lo, hi).
    fn range(&mut self, lo: f32, hi: f32) -> f32 {
        lo + (hi - lo) * self.next()
    }
}

/// Random triangles in clip space: many inside, some crossing the near
/// and far planes and the sides, some behind the eye, a few slivers
/// sharing edges.
fn scene(seed: u64, count: usize) -> (Vec<ClipVertex<0>>, Vec<[u32; 3]>) {
    let mut rng = Rng(seed);
    let mut vertices = Vec::new();
    let mut triangles = Vec::new();
    for i in 0..count {
        let base = vertices.len() as u32;
        for _ in 0..3 {
            let w = rng.range(-0.2, 3.0);
            let position = Vec4::new(
                rng.range(-1.4, 1.4) * w.abs().max(0.1),
                rng.range(-1.4, 1.4) * w.abs().max(0.1),
                rng.range(-0.2, 1.1) * w,
                w,
            );
            vertices.push(ClipVertex::new(position, []));
        }
        triangles.push([base, base + 1, base + 2]);
        // Every eighth triangle gets a sliver neighbour on a shared edge.
        if i % 8 == 0 {
            let far = vertices[base as usize].pos_clip * 1.0001;
            vertices.push(ClipVertex::new(far, []));
            triangles.push([base + 1, base, base + 3]);
        }
    }
    // A dense patch of tiny triangles (a few pixels each), as a
    // tessellated mesh gives: the small-box path of the depth-only loop.
    for _ in 0..count {
        let base = vertices.len() as u32;
        let (cx, cy, z) = (
            rng.range(-0.9, 0.9),
            rng.range(-0.9, 0.9),
            rng.range(0.1, 0.9),
        );
        for _ in 0..3 {
            let position = Vec4::new(
                cx + rng.range(-0.04, 0.04),
                cy + rng.range(-0.04, 0.04),
                z + rng.range(-0.05, 0.05),
                1.0,
            );
            vertices.push(ClipVertex::new(position, []));
        }
        triangles.push([base, base + 1, base + 2]);
    }
    // Narrow triangles (at most eight pixels across, one row of SIMD
    // lanes) and wider ones whose part in a tile is that narrow, some
    // tall: at a tile's last columns, straddling tile edges, and running
    // off the right edge of a target that is no whole number of tiles
    // wide (203 pixels: the last tile ends at column 203).
    let px = |x: f32| x * 2.0 / 203.0 - 1.0;
    let py = |y: f32| 1.0 - y * 2.0 / 131.0;
    for i in 0..count / 2 {
        let base = vertices.len() as u32;
        let centre = [61.0, 63.5, 126.0, 191.5, 200.0, 202.5, 205.0][i % 7] + rng.range(-1.0, 1.0);
        let half_width = match i % 3 {
            0 | 1 => rng.range(0.5, 3.9),
            _ => rng.range(4.0, 34.0),
        };
        let height = rng.range(0.5, 150.0);
        let (top, z) = (rng.range(-10.0, 120.0), rng.range(0.1, 0.9));
        for (x, y) in [
            (centre - half_width, top),
            (centre + rng.range(-half_width, half_width), top + height),
            (centre + half_width, top + rng.range(0.0, height)),
        ] {
            let position = Vec4::new(px(x), py(y), z + rng.range(-0.05, 0.05), 1.0);
            vertices.push(ClipVertex::new(position, []));
        }
        triangles.push([base, base + 1, base + 2]);
    }
    // A regular grid of cells 3 pixels wide, two triangles each, with
    // every vertex on a pixel centre: many centres lie exactly on shared
    // edges, where only the fill rule decides.
    let (width, height) = (203.0, 131.0);
    let centre = |i: u32, j: u32| {
        Vec2::new(
            (i as f32 + 0.5) * 2.0 / width - 1.0,
            1.0 - (j as f32 + 0.5) * 2.0 / height,
        )
    };
    let z = rng.range(0.2, 0.8);
    for j in (10..40).step_by(3) {
        for i in (20..80).step_by(3) {
            let base = vertices.len() as u32;
            for (di, dj) in [(0, 0), (3, 0), (0, 3), (3, 3)] {
                let p = centre(i + di, j + dj);
                vertices.push(ClipVertex::new(Vec4::new(p.x, p.y, z, 1.0), []));
            }
            triangles.push([base, base + 2, base + 1]);
            triangles.push([base + 1, base + 2, base + 3]);
        }
    }
    (vertices, triangles)
}

#[test]
fn the_depth_only_path_keeps_the_depths_of_the_full_path() {
    let (width, height) = (203, 131); // not a multiple of the 64-pixel tile
    for (seed, depth_test, cull) in [
        (1, DepthTest::Greater, CullMode::None),
        (2, DepthTest::Greater, CullMode::Back),
        (3, DepthTest::Less, CullMode::None),
        (4, DepthTest::GreaterEqual, CullMode::Front),
    ] {
        let (vertices, triangles) = scene(seed, 400);
        let state = DrawState {
            cull,
            depth_test,
            depth_write: true,
            interpolation: Interpolation::Perspective,
        };
        let clear = if depth_test == DepthTest::Less {
            1.0
        } else {
            0.0
        };

        let mut framebuffer = Framebuffer::new(width, height).unwrap();
        framebuffer.clear_depth(clear);
        let full = Rasterizer::with_threads(1)
            .unwrap()
            .draw(&mut framebuffer, &vertices, &triangles, &state, &Nothing)
            .unwrap();
        let mut expected = vec![0.0; width as usize * height as usize];
        for (y, row) in expected.chunks_exact_mut(width as usize).enumerate() {
            assert!(framebuffer.read_depth_row(y as u32, row));
        }

        for threads in [1, 2, 3] {
            let mut target = DepthTarget::new(width, height, f32::NAN).unwrap();
            target.clear(clear);
            let depth_only = Rasterizer::with_threads(threads)
                .unwrap()
                .draw_depth(&mut target, &vertices, &triangles, &state)
                .unwrap();
            let mut storage = vec![f32::NAN; width as usize * height as usize];
            target
                .resolve_into(&mut storage, clear, clear, |_, _, depths, out| {
                    out.copy_from_slice(depths)
                })
                .unwrap();
            assert_eq!(
                target.depth(width - 1, height - 1),
                Some(clear),
                "cleared by the resolve"
            );
            assert!(full.fragments_shaded > 1000, "seed {seed}: a real test");
            assert_eq!(depth_only, full, "seed {seed}, {threads} threads: counts");
            let differing = storage
                .iter()
                .zip(&expected)
                .filter(|(a, b)| a.to_bits() != b.to_bits())
                .count();
            assert_eq!(differing, 0, "seed {seed}, {threads} threads: depths");
        }
    }
}

#[test]
fn a_depth_target_resolves_row_major_through_the_conversion() {
    let (width, height) = (70, 3); // two tiles across, the second partly outside
    let mut target = DepthTarget::new(width, height, 0.25).unwrap();
    let mut out = vec![0.0; (width * height) as usize];
    // Each texel becomes its own position, so the layout is checked. The
    // target holds 0.25, not the 0.0 the resolve clears to: every tile is
    // converted (the NaN for untouched tiles is never written).
    target
        .resolve_into(&mut out, 0.0, f32::NAN, |row, first, depths, out| {
            for (i, (depth, out)) in depths.iter().zip(out).enumerate() {
                *out = *depth + (row * width + first + i as u32) as f32;
            }
        })
        .unwrap();
    let expected: Vec<f32> = (0..width * height).map(|i| i as f32 + 0.25).collect();
    assert_eq!(out, expected);
    assert_eq!(target.depth(69, 2), Some(0.0));
    assert_eq!(target.depth(70, 2), None);
    assert_eq!(
        target.resolve_into(&mut out[1..], 0.0, 0.0, |_, _, _, _| {}),
        Err(FramebufferError::StorageLength {
            expected: 210,
            actual: 209
        })
    );
    assert!(matches!(
        DepthTarget::new(0, 3, 0.0),
        Err(FramebufferError::ZeroSize { .. })
    ));
    assert!(matches!(
        DepthTarget::new(9000, 1, 0.0),
        Err(FramebufferError::TooLarge { .. })
    ));
}

/// A tile nothing was drawn into since the clear is written as the
/// caller's `untouched` value without its conversion; a tile written to is
/// converted; after a resolve every tile is untouched again.
#[test]
fn untouched_tiles_resolve_without_the_conversion() {
    let (width, height) = (70, 3); // tiles 0 and 1 across
    let mut target = DepthTarget::new(width, height, 0.0).unwrap();
    assert!(target.set_depth(5, 1, 0.5)); // in tile 0 only
    let mut out = vec![f32::NAN; (width * height) as usize];
    let converted = std::sync::atomic::AtomicUsize::new(0);
    target
        .resolve_into(&mut out, 0.0, -1.0, |_, first, depths, out| {
            assert!(first < 64, "tile 1 was converted");
            converted.fetch_add(depths.len(), std::sync::atomic::Ordering::Relaxed);
            for (depth, out) in depths.iter().zip(out) {
                *out = depth * 2.0;
            }
        })
        .unwrap();
    assert_eq!(converted.into_inner(), 64 * 3);
    assert_eq!(out[(width + 5) as usize], 1.0);
    assert_eq!(out[0], 0.0);
    assert!(out[64..70].iter().all(|&v| v == -1.0), "{:?}", &out[64..70]);
    assert_eq!(target.depth(5, 1), Some(0.0), "cleared by the resolve");
    // Nothing drawn since: every tile untouched.
    target
        .resolve_into(&mut out, 0.0, -2.0, |_, _, _, _| {
            panic!("an untouched tile was converted")
        })
        .unwrap();
    assert!(out.iter().all(|&v| v == -2.0));
}

/// The touched rectangle is the bounding box of the tiles drawn into, in
/// whole tiles clipped to the target; resolving it writes exactly its
/// pixels, and a rectangle that leaves out a drawn tile, or is off the
/// tile grid, is refused with nothing written.
#[test]
fn the_touched_rectangle_resolves_and_nothing_else() {
    let (width, height) = (200, 130); // 4 × 3 tiles, the last ones cut
    let mut target = DepthTarget::new(width, height, 0.0).unwrap();
    assert_eq!(target.touched_rect(), None);
    assert!(target.set_depth(70, 5, 0.5)); // tile (1, 0)
    assert!(target.set_depth(199, 129, 0.25)); // tile (3, 2)
    let rect = target.touched_rect().unwrap();
    assert_eq!(rect, (64, 0, 200, 130));

    let mut out = vec![0.0; 10];
    let refused =
        target.resolve_rect_into((128, 0, 200, 130), &mut out, 0.0, -1.0, |_, _, _, _| {
            panic!("a refused rectangle was converted")
        });
    assert!(
        matches!(refused, Err(FramebufferError::Region { .. })),
        "{refused:?}"
    );
    let off_grid =
        target.resolve_rect_into((60, 0, 200, 130), &mut out, 0.0, -1.0, |_, _, _, _| {});
    assert!(matches!(off_grid, Err(FramebufferError::Region { .. })));
    assert_eq!(target.depth(70, 5), Some(0.5), "nothing was cleared");

    let (x0, y0, x1, y1) = rect;
    let rect_width = (x1 - x0) as usize;
    let mut out = vec![f32::NAN; rect_width * (y1 - y0) as usize];
    target
        .resolve_rect_into(rect, &mut out, 0.0, -1.0, |_, _, depths, out| {
            for (depth, out) in depths.iter().zip(out) {
                *out = depth * 2.0;
            }
        })
        .unwrap();
    let at = |x: u32, y: u32| out[(y - y0) as usize * rect_width + (x - x0) as usize];
    assert_eq!(at(70, 5), 1.0);
    assert_eq!(at(199, 129), 0.5);
    assert_eq!(
        at(71, 5),
        0.0,
        "a touched tile's other pixels convert the clear"
    );
    assert_eq!(at(130, 5), -1.0, "an untouched tile inside the rectangle");
    assert!(
        out.iter().all(|v| !v.is_nan()),
        "every pixel of the rectangle written"
    );
    assert_eq!(target.touched_rect(), None, "every tile cleared");
    assert_eq!(target.depth(70, 5), Some(0.0));
}

/// Resolving part of a target with a new clear value clears the rest to
/// it too (untouched tiles hold the last clear value), and an empty
/// rectangle at the target's edge holds no tile: a drawn tile there is
/// refused, not silently left drawn.
#[test]
fn a_partial_resolve_keeps_untouched_tiles_at_the_clear_value() {
    let (width, height) = (200, 130);
    let mut target = DepthTarget::new(width, height, 0.25).unwrap();
    assert!(target.set_depth(10, 10, 0.5)); // tile (0, 0)
    let mut out = vec![0.0; 64 * 64];
    target
        .resolve_rect_into((0, 0, 64, 64), &mut out, 0.0, -1.0, |_, _, depths, out| {
            out.copy_from_slice(depths);
        })
        .unwrap();
    assert_eq!(out[10 * 64 + 10], 0.5);
    assert_eq!(out[0], 0.25, "the old clear value, converted");
    for (x, y) in [(0, 0), (70, 5), (199, 129)] {
        assert_eq!(target.depth(x, y), Some(0.0), "({x}, {y})");
    }

    assert!(target.set_depth(199, 5, 0.5)); // tile (3, 0)
    let edge = target.resolve_rect_into((200, 0, 200, 130), &mut [], 0.0, -1.0, |_, _, _, _| {});
    assert!(
        matches!(edge, Err(FramebufferError::Region { .. })),
        "{edge:?}"
    );
    assert_eq!(target.depth(199, 5), Some(0.5));
}

/// The blocked resolve writes each texel where `blocked_index` says, the
/// same value the row-major resolve writes, and leaves the padding alone.
#[test]
fn a_blocked_resolve_puts_each_texel_where_its_index_says() {
    use umbra_raster::texel_blocks::{blocked_index, blocked_len};
    // A rectangle two tiles across and two down, the second of each
    // partial and not a whole number of blocks (70 = 64 + 6, 67 = 64 + 3).
    let (width, height) = (134, 131);
    let rect = (64, 64, width, height);
    let (w, h) = (width - 64, height - 64);
    let position = |row: u32, first: u32, i: usize| (row * 1000 + first + i as u32) as f32;
    let convert = |row: u32, first: u32, depths: &[f32], out: &mut [f32]| {
        for (i, (depth, out)) in depths.iter().zip(out).enumerate() {
            *out = depth + position(row, first, i);
        }
    };
    // The target holds 0.5, not the 0.0 the resolve clears to: every tile
    // is converted.
    let resolve = |blocked: bool| {
        let mut target = DepthTarget::new(width, height, 0.5).unwrap();
        let len = if blocked {
            blocked_len(w, h)
        } else {
            (w * h) as usize
        };
        let mut out = vec![f32::NAN; len];
        if blocked {
            target.resolve_rect_into_blocks(rect, &mut out, 0.0, -1.0, convert)
        } else {
            target.resolve_rect_into(rect, &mut out, 0.0, -1.0, convert)
        }
        .unwrap();
        out
    };
    let (row_major, blocked) = (resolve(false), resolve(true));
    let mut addressed = vec![false; blocked.len()];
    for y in 0..h {
        for x in 0..w {
            let i = blocked_index(x, y, w);
            addressed[i] = true;
            let expected = row_major[(y * w + x) as usize];
            assert_eq!(expected, 0.5 + position(64 + y, 64 + x, 0));
            assert_eq!(blocked[i].to_bits(), expected.to_bits(), "({x}, {y})");
        }
    }
    for (value, addressed) in blocked.iter().zip(addressed) {
        assert!(addressed || value.is_nan(), "the padding was written");
    }
}

/// A depth-only draw resolved tile by tile (`Rasterizer::bin_depth`)
/// writes, bit for bit, what the same draw into a `DepthTarget` resolves
/// to — over the drawn rectangle and over the whole target, for any
/// thread count — with the same counts, and refuses a rectangle that
/// leaves a drawn tile out.
#[test]
fn a_draw_resolved_tile_by_tile_matches_the_target_it_never_stores() {
    use umbra_raster::texel_blocks::blocked_len;
    let (width, height) = (203, 131);
    // Converted with the position, so that a texel landing in the wrong
    // place shows.
    let convert = |row: u32, first: u32, depths: &[f32], out: &mut [f32]| {
        for (i, (depth, out)) in depths.iter().zip(out).enumerate() {
            *out = depth * 3.0 + (row * 1000 + first + i as u32) as f32;
        }
    };
    let len = |(x0, y0, x1, y1): (u32, u32, u32, u32)| blocked_len(x1 - x0, y1 - y0);
    for (seed, depth_test, cull) in [
        (5, DepthTest::Greater, CullMode::None),
        (6, DepthTest::LessEqual, CullMode::Back),
    ] {
        // Some triangles only: tiles no triangle reaches stay in the
        // rectangles.
        let (vertices, triangles) = scene(seed, 60);
        let state = DrawState {
            cull,
            depth_test,
            depth_write: true,
            interpolation: Interpolation::Perspective,
        };
        let clear = if depth_test == DepthTest::LessEqual {
            1.0
        } else {
            0.0
        };
        let mut target = DepthTarget::new(width, height, clear).unwrap();
        let mut rasterizer = Rasterizer::with_threads(1).unwrap();
        let expected_stats =
            (rasterizer.draw_depth(&mut target, &vertices, &triangles, &state)).unwrap();
        let drawn = target.touched_rect().unwrap();
        let whole = (0, 0, width, height);
        let mut expected = Vec::new();
        for rect in [drawn, whole] {
            let mut target = target.clone();
            let mut out = vec![f32::NAN; len(rect)];
            (target.resolve_rect_into_blocks(rect, &mut out, clear, -1.0, convert)).unwrap();
            expected.push(out);
        }
        for threads in [1, 2, 3] {
            let mut rasterizer = Rasterizer::with_threads(threads).unwrap();
            for (rect, expected) in [drawn, whole].into_iter().zip(&expected) {
                let binned =
                    (rasterizer.bin_depth((width, height), &vertices, &triangles, &state)).unwrap();
                assert_eq!(binned.rect(), Some(drawn), "seed {seed}");
                let mut out = vec![f32::NAN; len(rect)];
                let stats =
                    (binned.resolve_into_blocks(rect, &mut out, clear, -1.0, convert)).unwrap();
                assert!(stats.fragments_shaded > 1000, "seed {seed}: a real test");
                assert_eq!(stats, expected_stats, "seed {seed}, {threads} threads");
                let differing = (out.iter().zip(expected))
                    .filter(|(a, b)| a.to_bits() != b.to_bits())
                    .count();
                assert_eq!(differing, 0, "seed {seed}, {threads} threads, {rect:?}");
            }
            let binned =
                (rasterizer.bin_depth((width, height), &vertices, &triangles, &state)).unwrap();
            let short = (drawn.0 + 64, drawn.1, drawn.2, drawn.3);
            let mut out = vec![f32::NAN; len(short)];
            let refused = binned.resolve_into_blocks(short, &mut out, clear, -1.0, convert);
            assert!(
                matches!(refused, Err(FramebufferError::Region { .. })),
                "{refused:?}"
            );
            assert!(out.iter().all(|v| v.is_nan()), "nothing written");
        }
    }
    // No triangle: no rectangle, and a size no target can have is refused.
    let mut rasterizer = Rasterizer::with_threads(1).unwrap();
    let state = DrawState {
        cull: CullMode::None,
        depth_test: DepthTest::Greater,
        depth_write: true,
        interpolation: Interpolation::Perspective,
    };
    let binned = rasterizer.bin_depth((64, 64), &[], &[], &state).unwrap();
    assert_eq!(binned.rect(), None);
    let binned = rasterizer.bin_depth((0, 64), &[], &[], &state).unwrap();
    let refused = binned.resolve_into_blocks((0, 0, 0, 0), &mut [], 0.0, 0.0, |_, _, _, _| {});
    assert!(
        matches!(refused, Err(FramebufferError::ZeroSize { .. })),
        "{refused:?}"
    );
}
