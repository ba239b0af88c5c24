//! Shared helpers of the raster core's integration tests.
#![allow(dead_code)] // each test binary uses a different subset

pub mod polygons;

use glam::{DVec3, Mat4, Vec3, Vec4};
use umbra_raster::lanes::interpolate_lanes;
use umbra_raster::{
    ClipVertex, CullMode, DepthTest, DrawState, DrawStats, Fragment, FragmentBatch, FragmentShader,
    Framebuffer, Interpolation, LANES, Rasterizer, dispatch_lanes,
};

/// Adds 1 to the red channel per fragment: with the depth test off, the red
/// channel counts the fragments each pixel received.
pub struct CountFragments;

impl<const N: usize> FragmentShader<N> for CountFragments {
    fn shade(&self, _: &Fragment<N>) -> Vec4 {
        Vec4::X
    }
    fn blend(&self, dst: Vec4, src: Vec4) -> Vec4 {
        dst + src
    }
}

/// Writes the first three attributes as the colour and the primitive index
/// in alpha.
pub struct AttributesAsColor;

impl<const N: usize> FragmentShader<N> for AttributesAsColor {
    fn shade(&self, f: &Fragment<N>) -> Vec4 {
        let a = |i: usize| f.attrs.get(i).copied().unwrap_or(0.0);
        Vec4::new(a(0), a(1), a(2), f.primitive as f32)
    }
}

/// [`AttributesAsColor`] through the batch path, its attributes from the
/// triangle's weight planes in `f32` (on SIMD lanes where the CPU has
/// them, else lane by lane): what the Phong shader's SIMD kernel gets.
pub struct PlanesAsColor;

impl<const N: usize> FragmentShader<N> for PlanesAsColor {
    const BATCHED: bool = true;

    fn interpolates_on_lanes(&self) -> bool {
        true
    }

    fn shade(&self, f: &Fragment<N>) -> Vec4 {
        AttributesAsColor.shade(f)
    }

    fn shade_batch(&self, batch: &FragmentBatch<N>, out: &mut [Vec4; LANES]) {
        assert!(batch.planes.is_some(), "a batch without planes");
        let attrs: [[f32; LANES]; N] = dispatch_lanes!(
            simd => interpolate_lanes(simd, batch).map(Into::into),
            else => {
                let lanes: [[f32; N]; LANES] = std::array::from_fn(|l| batch.attrs_of(l));
                std::array::from_fn(|c| std::array::from_fn(|l| lanes[l][c]))
            }
        );
        for (lane, out) in out.iter_mut().enumerate().take(batch.len) {
            let a = |c: usize| attrs.get(c).map_or(0.0, |a| a[lane]);
            *out = Vec4::new(a(0), a(1), a(2), batch.primitive as f32);
        }
    }
}

/// Draw state for coverage counting: no culling, no depth test.
pub fn counting_state() -> DrawState {
    DrawState {
        cull: CullMode::None,
        depth_test: DepthTest::Off,
        depth_write: false,
        interpolation: Interpolation::Perspective,
    }
}

/// The clip-space vertex of screen point (`x`, `y`) in pixels (y down) on a
/// `width`×`height` viewport, with depth `z` and clip w `w`.
pub fn screen_vertex(x: f64, y: f64, z: f64, w: f64, width: u32, height: u32) -> Vec4 {
    let x_ndc = 2.0 * x / f64::from(width) - 1.0;
    let y_ndc = 1.0 - 2.0 * y / f64::from(height);
    (glam::DVec4::new(x_ndc, y_ndc, z, 1.0) * w).as_vec4()
}

/// Fragments per pixel, row-major, for the triangles drawn with
/// [`counting_state`] and the given cull mode.
pub fn coverage_counts(
    width: u32,
    height: u32,
    positions: &[Vec4],
    triangles: &[[u32; 3]],
    cull: CullMode,
) -> (Vec<u32>, DrawStats) {
    let vertices: Vec<ClipVertex<0>> = positions.iter().map(|&p| ClipVertex::new(p, [])).collect();
    let mut framebuffer = Framebuffer::new(width, height).expect("test framebuffer size is valid");
    let state = DrawState {
        cull,
        ..counting_state()
    };
    let stats = Rasterizer::default()
        .draw(
            &mut framebuffer,
            &vertices,
            triangles,
            &state,
            &CountFragments,
        )
        .expect("test indices are valid");
    let counts = framebuffer
        .color_rows()
        .iter()
        .map(|c| c.x as u32)
        .collect();
    (counts, stats)
}

/// Compares fragment counts (row-major, `width` × `height`) with
/// `expected(x, y)`, an f64 oracle of what covers screen point (x, y): no
/// pixel is covered twice, and every pixel whose centre and the four points
/// `jitter` pixels beside it agree (far enough from an edge to call) is
/// covered exactly when the oracle says so. Returns how many pixels were
/// checked.
pub fn assert_coverage_matches(
    counts: &[u32],
    width: u32,
    height: u32,
    expected: impl Fn(f64, f64) -> bool,
    jitter: f64,
    case: &str,
) -> usize {
    let near_centre = [
        (0.0, 0.0),
        (jitter, 0.0),
        (-jitter, 0.0),
        (0.0, jitter),
        (0.0, -jitter),
    ];
    let mut checked = 0;
    for y in 0..height {
        for x in 0..width {
            let (cx, cy) = (f64::from(x) + 0.5, f64::from(y) + 0.5);
            let inside = near_centre.map(|(dx, dy)| expected(cx + dx, cy + dy));
            let count = counts[(y * width + x) as usize];
            assert!(count <= 1, "{case}: pixel ({x}, {y}) covered {count} times");
            if inside.iter().all(|&i| i == inside[0]) {
                assert_eq!(count, u32::from(inside[0]), "{case}: pixel ({x}, {y})");
                checked += 1;
            }
        }
    }
    checked
}

/// A small deterministic PRNG (xorshift64*), so tests need no `rand`.
pub struct Rng(u64);

impl Rng {
    pub fn new(seed: u64) -> Self {
        Self(seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1)
    }

    pub fn next_u64(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }

    /// Uniform in [lo, hi).
    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        let unit = (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
        lo + (hi - lo) * unit
    }
}

/// A perspective camera for the tests: reversed-Z, infinite far plane.
pub struct Camera {
    pub eye: Vec3,
    pub view: Mat4,
    pub projection: Mat4,
    pub near: f32,
    pub width: u32,
    pub height: u32,
}

impl Camera {
    pub fn new(eye: Vec3, target: Vec3, fov_y_deg: f32, width: u32, height: u32) -> Self {
        let near = 0.1;
        Self {
            eye,
            view: Mat4::look_at_rh(eye, target, Vec3::Y),
            projection: Mat4::perspective_infinite_reverse_rh(
                fov_y_deg.to_radians(),
                width as f32 / height as f32,
                near,
            ),
            near,
            width,
            height,
        }
    }

    pub fn clip(&self, p_world: Vec3) -> Vec4 {
        self.projection * self.view * p_world.extend(1.0)
    }

    /// The world-space ray through screen point (`x`, `y`) (pixels), in f64:
    /// origin and (unnormalized) direction.
    pub fn ray(&self, x: f64, y: f64) -> (DVec3, DVec3) {
        let inverse = (self.projection * self.view).as_dmat4().inverse();
        let x_ndc = 2.0 * x / f64::from(self.width) - 1.0;
        let y_ndc = 1.0 - 2.0 * y / f64::from(self.height);
        let far = inverse * glam::DVec4::new(x_ndc, y_ndc, 0.5, 1.0);
        let eye = self.eye.as_dvec3();
        (eye, far.truncate() / far.w - eye)
    }
}

/// Ray–triangle intersection (Möller–Trumbore) in f64: the ray parameter and
/// the barycentric weights of the hit, when the ray hits.
pub fn ray_triangle(origin: DVec3, dir: DVec3, tri: [DVec3; 3]) -> Option<(f64, [f64; 3])> {
    let e1 = tri[1] - tri[0];
    let e2 = tri[2] - tri[0];
    let p = dir.cross(e2);
    let det = e1.dot(p);
    if det.abs() < 1e-300 {
        return None;
    }
    let inv = 1.0 / det;
    let s = origin - tri[0];
    let u = s.dot(p) * inv;
    let q = s.cross(e1);
    let v = dir.dot(q) * inv;
    let t = e2.dot(q) * inv;
    if u < 0.0 || v < 0.0 || u + v > 1.0 || t <= 0.0 {
        return None;
    }
    Some((t, [1.0 - u - v, u, v]))
}
