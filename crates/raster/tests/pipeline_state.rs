//! Fixed-function state: depth test and write, culling, and determinism
//! across thread counts.

mod common;

use common::{AttributesAsColor, Rng, screen_vertex};
use glam::Vec4;
use umbra_raster::{
    ClipVertex, CullMode, DepthTest, DrawState, Fragment, FragmentShader, Framebuffer,
    Interpolation, Rasterizer,
};

struct Solid(Vec4);

impl FragmentShader<0> for Solid {
    fn shade(&self, _: &Fragment<0>) -> Vec4 {
        self.0
    }
}

/// A triangle covering the whole 16×16 test screen at depth `z`.
fn full_screen(z: f64) -> Vec<ClipVertex<0>> {
    [(-1.0, -1.0), (40.0, -1.0), (-1.0, 40.0)]
        .iter()
        .map(|&(x, y)| ClipVertex::new(screen_vertex(x, y, z, 1.0, 16, 16), []))
        .collect()
}

const RED: Vec4 = Vec4::new(1.0, 0.0, 0.0, 1.0);
const GREEN: Vec4 = Vec4::new(0.0, 1.0, 0.0, 1.0);

/// Fills the screen red at depth `red_z`, then green at `green_z`, both in
/// `state`, with one rasterizer.
fn red_then_green(fb: &mut Framebuffer, state: &DrawState, red_z: f64, green_z: f64) {
    let mut rasterizer = Rasterizer::default();
    for (z, color) in [(red_z, RED), (green_z, GREEN)] {
        rasterizer
            .draw(fb, &full_screen(z), &[[0, 1, 2]], state, &Solid(color))
            .unwrap();
    }
}

#[test]
fn depth_test_and_write_combine_as_documented() {
    // First red at depth 0.25, then green at 0.75 (reversed-Z: green is nearer).
    struct Case {
        test: DepthTest,
        write: bool,
        color: Vec4,
        depth: f32,
    }
    let cases = [
        Case {
            test: DepthTest::Greater,
            write: true,
            color: GREEN,
            depth: 0.75,
        },
        Case {
            test: DepthTest::GreaterEqual,
            write: true,
            color: GREEN,
            depth: 0.75,
        },
        Case {
            test: DepthTest::Less,
            write: true,
            color: RED,
            depth: 0.25,
        },
        Case {
            test: DepthTest::LessEqual,
            write: true,
            color: RED,
            depth: 0.25,
        },
        Case {
            test: DepthTest::Off,
            write: true,
            color: GREEN,
            depth: 0.75,
        },
        // Without writes the cleared depth (0) stays, so both pass Greater.
        Case {
            test: DepthTest::Greater,
            write: false,
            color: GREEN,
            depth: 0.0,
        },
        // Less against the cleared 0 rejects everything.
        Case {
            test: DepthTest::Less,
            write: false,
            color: Vec4::ZERO,
            depth: 0.0,
        },
        Case {
            test: DepthTest::Off,
            write: false,
            color: GREEN,
            depth: 0.0,
        },
    ];
    for case in cases {
        let mut fb = Framebuffer::new(16, 16).unwrap();
        if matches!(case.test, DepthTest::Less | DepthTest::LessEqual) && case.write {
            fb.clear_depth(1.0); // the standard convention's far plane
        }
        let state = DrawState {
            depth_test: case.test,
            depth_write: case.write,
            cull: CullMode::None,
            ..DrawState::default()
        };
        red_then_green(&mut fb, &state, 0.25, 0.75);
        for y in 0..16 {
            for x in 0..16 {
                assert_eq!(
                    fb.color(x, y),
                    Some(case.color),
                    "{:?} write {}",
                    case.test,
                    case.write
                );
                assert_eq!(
                    fb.depth(x, y),
                    Some(case.depth),
                    "{:?} write {}",
                    case.test,
                    case.write
                );
            }
        }
    }
}

#[test]
fn equal_depth_ties_follow_the_comparison() {
    for (test, expected) in [(DepthTest::Greater, RED), (DepthTest::GreaterEqual, GREEN)] {
        let mut fb = Framebuffer::new(16, 16).unwrap();
        let state = DrawState {
            depth_test: test,
            cull: CullMode::None,
            ..DrawState::default()
        };
        red_then_green(&mut fb, &state, 0.5, 0.5);
        assert_eq!(fb.color(7, 7), Some(expected), "{test:?}");
    }
}

/// Front faces run counter-clockwise as the viewer sees them.
#[test]
fn culling_removes_the_selected_faces() {
    // On the y-down screen (0,0) → (0,10) → (10,0) runs counter-clockwise.
    let ccw = [[0u32, 1, 2]];
    let cw = [[0u32, 2, 1]];
    let vertices: Vec<ClipVertex<0>> = [(0.0, 0.0), (0.0, 10.0), (10.0, 0.0)]
        .iter()
        .map(|&(x, y)| ClipVertex::new(screen_vertex(x, y, 0.5, 1.0, 16, 16), []))
        .collect();
    let cases = [
        (CullMode::None, ccw, true),
        (CullMode::None, cw, true),
        (CullMode::Back, ccw, true),
        (CullMode::Back, cw, false),
        (CullMode::Front, ccw, false),
        (CullMode::Front, cw, true),
    ];
    for (cull, tri, drawn) in cases {
        let mut fb = Framebuffer::new(16, 16).unwrap();
        let state = DrawState {
            cull,
            ..DrawState::default()
        };
        let stats = Rasterizer::default()
            .draw(&mut fb, &vertices, &tri, &state, &Solid(Vec4::ONE))
            .unwrap();
        assert_eq!(stats.fragments_shaded > 0, drawn, "{cull:?} {tri:?}");
        assert_eq!(stats.culled, u64::from(!drawn), "{cull:?} {tri:?}");
    }
}

/// Thousands of overlapping, intersecting, clipped triangles with
/// attributes, over several draw calls: the colour and depth planes and the
/// statistics are bit-identical for 1, 2, 3, 4 and 8 threads.
#[test]
fn output_is_bit_identical_for_any_thread_count() {
    let (w, h) = (301u32, 187u32);
    let mut rng = Rng::new(99);
    // Triangle counts on both sides of the parallel-setup chunk size.
    let draws: Vec<(Vec<ClipVertex<3>>, Vec<[u32; 3]>)> = [1000, 5000, 2049]
        .into_iter()
        .map(|triangle_count| {
            let vertices: Vec<ClipVertex<3>> = (0..1500)
                .map(|_| {
                    let p = Vec4::new(
                        rng.range(-1.5, 1.5) as f32,
                        rng.range(-1.5, 1.5) as f32,
                        rng.range(-0.2, 1.2) as f32,
                        1.0,
                    ) * rng.range(0.1, 3.0) as f32;
                    ClipVertex::new(p, [0, 1, 2].map(|_| rng.range(0.0, 1.0) as f32))
                })
                .collect();
            let triangles = (0..triangle_count)
                .map(|_| [0, 1, 2].map(|_| (rng.next_u64() % 1500) as u32))
                .collect();
            (vertices, triangles)
        })
        .collect();
    let render = |threads: usize, interpolation: Interpolation| {
        let mut rasterizer = Rasterizer::with_threads(threads).unwrap();
        let mut fb = Framebuffer::new(w, h).unwrap();
        let mut stats = Vec::new();
        for (vertices, triangles) in &draws {
            let state = DrawState {
                cull: CullMode::None,
                interpolation,
                ..DrawState::default()
            };
            stats.push(
                rasterizer
                    .draw(&mut fb, vertices, triangles, &state, &AttributesAsColor)
                    .unwrap(),
            );
        }
        let color: Vec<[u32; 4]> = fb
            .color_rows()
            .iter()
            .map(|c| c.to_array().map(f32::to_bits))
            .collect();
        let depth: Vec<u32> = fb.depth_rows().iter().map(|d| d.to_bits()).collect();
        (color, depth, stats)
    };
    for interpolation in [Interpolation::Perspective, Interpolation::Affine] {
        let reference = render(1, interpolation);
        assert!(reference.2.iter().all(|s| s.fragments_shaded > 0));
        for threads in [2, 3, 4, 8] {
            assert!(
                render(threads, interpolation) == reference,
                "{threads} threads, {interpolation:?}"
            );
        }
    }
}

/// One colour per triangle, blended additively, declared constant over
/// each triangle (`triangle_color`) or not: the raster core's fill of a
/// constant triangle must give what calling the shader per fragment
/// gives, bit for bit, with every depth test, with and without the depth
/// write, and the same counts.
#[test]
fn a_triangle_of_one_colour_fills_as_its_fragments_shade() {
    struct PerTriangle {
        constant: bool,
    }
    impl PerTriangle {
        fn color(primitive: u32) -> Vec4 {
            let k = primitive as f32;
            Vec4::new(0.01 * (k % 7.0), 0.02 * (k % 5.0), 0.5, 0.25)
        }
    }
    impl FragmentShader<0> for PerTriangle {
        fn shade(&self, fragment: &Fragment<0>) -> Vec4 {
            Self::color(fragment.primitive)
        }
        fn triangle_color(&self, primitive: u32) -> Option<Vec4> {
            self.constant.then(|| Self::color(primitive))
        }
        fn blend(&self, dst: Vec4, src: Vec4) -> Vec4 {
            dst * 0.5 + src
        }
    }
    let (w, h) = (203u32, 131u32);
    let mut rng = Rng::new(7);
    let vertices: Vec<ClipVertex<0>> = (0..600)
        .map(|_| {
            let p = Vec4::new(
                rng.range(-1.3, 1.3) as f32,
                rng.range(-1.3, 1.3) as f32,
                rng.range(-0.1, 1.1) as f32,
                1.0,
            ) * rng.range(0.2, 2.0) as f32;
            ClipVertex::new(p, [])
        })
        .collect();
    let triangles: Vec<[u32; 3]> = (0..400)
        .map(|_| [0, 1, 2].map(|_| (rng.next_u64() % 600) as u32))
        .collect();
    let tests = [
        DepthTest::Off,
        DepthTest::Less,
        DepthTest::LessEqual,
        DepthTest::Greater,
        DepthTest::GreaterEqual,
    ];
    for depth_test in tests {
        for depth_write in [true, false] {
            let state = DrawState {
                cull: CullMode::None,
                depth_test,
                depth_write,
                ..DrawState::default()
            };
            let render = |constant: bool| {
                let mut fb = Framebuffer::new(w, h).unwrap();
                fb.clear_depth(0.5);
                let shader = PerTriangle { constant };
                let stats = Rasterizer::with_threads(2)
                    .unwrap()
                    .draw(&mut fb, &vertices, &triangles, &state, &shader)
                    .unwrap();
                let color: Vec<[u32; 4]> = (fb.color_rows().iter())
                    .map(|c| c.to_array().map(f32::to_bits))
                    .collect();
                let depth: Vec<u32> = fb.depth_rows().iter().map(|d| d.to_bits()).collect();
                (color, depth, stats)
            };
            let (per_fragment, filled) = (render(false), render(true));
            let case = format!("{depth_test:?}, write {depth_write}");
            assert!(
                per_fragment.2.fragments_shaded > 10_000,
                "{case}: a real test"
            );
            assert!(
                per_fragment.2.fragments_covered > per_fragment.2.fragments_shaded
                    || depth_test == DepthTest::Off,
                "{case}: some fail"
            );
            assert_eq!(filled.2, per_fragment.2, "{case}: counts");
            assert!(filled.1 == per_fragment.1, "{case}: depths");
            assert!(filled.0 == per_fragment.0, "{case}: colours");
        }
    }
}
