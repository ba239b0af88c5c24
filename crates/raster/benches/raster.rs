//! Raster-core benchmark: fill rate, setup rate and framebuffer clears.
//!
//! Every draw benchmark runs twice, on a [`Rasterizer`] with its own pool of
//! one thread (`1t`) and of two threads (`2t`), each created once outside the
//! timing loop. The framebuffer is 1280×720 and is reused; its depth is
//! cleared to 0 (reversed-Z far) before every timed draw, *outside* the timed
//! region (the cost of clearing is the `clear` group). All geometry is
//! screen-space test geometry: `w = 1`, so `x_ndc = 2x/W − 1`,
//! `y_ndc = 1 − 2y/H`, and `z ∈ [0, 1]` is the depth (greater is nearer with
//! the default [`DrawState`]). Random numbers come from a seeded xorshift, so
//! every run draws exactly the same scene.
//!
//! Groups:
//!
//! * `fill/flat_depth_tested` — fill rate of a 60× overdraw scene: 60
//!   full-screen quads (two triangles each) at 60 distinct depths, constant
//!   colour shader with no attributes (`N = 0`), default state (depth test
//!   `Greater`, depth writes). Three submission orders:
//!   `random` (a seeded shuffle: 5 of the 60 layers pass the test at each
//!   pixel with this seed; H₆₀ ≈ 4.7 on average over shuffles), `back_to_front` (every fragment passes and writes: the
//!   worst case) and `front_to_back` (only the first layer passes).
//!   Throughput: fragments = pixel centres covered
//!   ([`DrawStats::fragments_covered`], 60 × 1280 × 720), measured by one
//!   draw before the benchmark.
//! * `fill/gouraud_3attr` — the same scene with three interpolated
//!   attributes (an RGB colour per vertex) returned by the shader, with
//!   `perspective` and `affine` interpolation, in `random` order and in
//!   `back_to_front` order (where every fragment is interpolated, which is
//!   what shows the cost of interpolation; in random order only 5/60 are).
//!   Throughput: fragments covered.
//! * `setup/tiny` — 200 000 triangles of 1–2 pixels of area scattered over
//!   the screen, flat shader: `visible` (front-facing, depth-tested),
//!   `culled` (all back-facing: clip test, projection, snapping and the
//!   area/culling test, nothing is binned) and `near_clipped` (every other
//!   triangle has one vertex at `z < 0`, in front of the near plane, and goes
//!   through the clipper, which returns a quad, i.e. two pieces).
//!   `mesh_order` is the same number of tiny triangles as a real mesh would
//!   submit them: a grid of 2×2-pixel cells in row order with shared
//!   vertices, so consecutive triangles are neighbours on screen.
//!   Throughput: submitted triangles. Clipping and setup run in parallel
//!   chunks; binning runs on the calling thread.
//! * `clear` — `Framebuffer::clear_color` and `clear_depth` of the 1280×720
//!   framebuffer (single-threaded; the planes are padded to whole 64×64
//!   tiles, 1280×768). Throughput: visible pixels.
//!
//! Run it (short measurement windows are the default here; the command line
//! overrides them):
//!
//! ```text
//! cargo bench -p umbra-raster --bench raster
//! cargo bench -p umbra-raster --bench raster -- --warm-up-time 1 --measurement-time 4
//! cargo bench -p umbra-raster --bench raster -- fill/flat     # one group
//! ```
//!
//! Before the measurements, the [`DrawStats`] of every scene are printed, to
//! check that each one does what its name says.

use std::hint::black_box;
use std::time::{Duration, Instant};

use criterion::{
    BenchmarkGroup, BenchmarkId, Criterion, SamplingMode, Throughput, criterion_group,
    criterion_main, measurement::WallTime,
};
use glam::Vec4;
use umbra_raster::{
    ClipVertex, DrawState, DrawStats, Fragment, FragmentShader, Framebuffer, Interpolation,
    Rasterizer,
};

const WIDTH: u32 = 1280;
const HEIGHT: u32 = 720;

/// Full-screen layers in the overdraw scene.
const LAYERS: usize = 60;

/// Triangles in the setup scenes.
const TINY_TRIANGLES: usize = 200_000;

/// Thread counts every draw benchmark runs with.
const THREADS: [usize; 2] = [1, 2];

// ---------------------------------------------------------------------------
// Shaders
// ---------------------------------------------------------------------------

/// A constant colour, no attributes.
struct Flat(Vec4);

impl FragmentShader<0> for Flat {
    #[inline]
    fn shade(&self, _: &Fragment<0>) -> Vec4 {
        self.0
    }
}

/// The interpolated RGB colour, opaque.
struct Gouraud;

impl FragmentShader<3> for Gouraud {
    #[inline]
    fn shade(&self, fragment: &Fragment<3>) -> Vec4 {
        let [r, g, b] = fragment.attrs;
        Vec4::new(r, g, b, 1.0)
    }
}

// ---------------------------------------------------------------------------
// Scenes
// ---------------------------------------------------------------------------

/// xorshift64*: small, seeded, deterministic.
struct Rng(u64);

impl Rng {
    fn new(seed: u64) -> Self {
        Self(seed.max(1))
    }

    fn next_u64(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_f491_4f6c_dd1d)
    }

    /// Uniform in [0, 1).
    fn unit(&mut self) -> f32 {
        (self.next_u64() >> 40) as f32 / (1u64 << 24) as f32
    }

    /// Uniform in [lo, hi).
    fn range(&mut self, lo: f32, hi: f32) -> f32 {
        lo + (hi - lo) * self.unit()
    }

    /// Uniform in 0..n.
    fn below(&mut self, n: usize) -> usize {
        (((self.next_u64() >> 32) * n as u64) >> 32) as usize
    }
}

/// A clip-space position for screen pixel coordinates (`x`, `y`), y down, at
/// depth `z`, with `w = 1`.
fn screen(x: f32, y: f32, z: f32) -> Vec4 {
    Vec4::new(
        2.0 * x / WIDTH as f32 - 1.0,
        1.0 - 2.0 * y / HEIGHT as f32,
        z,
        1.0,
    )
}

/// The order in which the overdraw scene's layers are submitted.
#[derive(Clone, Copy)]
enum Order {
    /// Seeded shuffle: the depth test both passes and fails.
    Random,
    /// Farthest first: every fragment passes.
    BackToFront,
    /// Nearest first: every fragment after the first layer fails.
    FrontToBack,
}

impl Order {
    fn name(self) -> &'static str {
        match self {
            Self::Random => "random",
            Self::BackToFront => "back_to_front",
            Self::FrontToBack => "front_to_back",
        }
    }
}

/// A draw call's geometry.
struct Mesh<const N: usize> {
    vertices: Vec<ClipVertex<N>>,
    triangles: Vec<[u32; 3]>,
}

/// [`LAYERS`] full-screen quads, two counter-clockwise (front-facing)
/// triangles each, layer `i` at depth `(i + 1) / (LAYERS + 1)`, submitted in
/// `order`. `attrs(layer, corner)` gives the vertex attributes.
fn overdraw_scene<const N: usize>(
    order: Order,
    attrs: impl Fn(usize, usize) -> [f32; N],
) -> Mesh<N> {
    // Layer indices from farthest (smallest z) to nearest.
    let mut layers: Vec<usize> = (0..LAYERS).collect();
    match order {
        Order::BackToFront => {}
        Order::FrontToBack => layers.reverse(),
        Order::Random => {
            let mut rng = Rng::new(0x5eed_0f0e_7d4a_1100);
            for i in (1..layers.len()).rev() {
                layers.swap(i, rng.below(i + 1));
            }
        }
    }
    let (w, h) = (WIDTH as f32, HEIGHT as f32);
    let mut mesh = Mesh {
        vertices: Vec::with_capacity(4 * LAYERS),
        triangles: Vec::with_capacity(2 * LAYERS),
    };
    for layer in layers {
        let z = (layer + 1) as f32 / (LAYERS + 1) as f32;
        // Counter-clockwise as seen (y up in NDC): bottom-left, bottom-right,
        // top-right, top-left.
        let corners = [(0.0, h), (w, h), (w, 0.0), (0.0, 0.0)];
        let base = mesh.vertices.len() as u32;
        for (corner, (x, y)) in corners.into_iter().enumerate() {
            mesh.vertices
                .push(ClipVertex::new(screen(x, y, z), attrs(layer, corner)));
        }
        mesh.triangles.push([base, base + 1, base + 2]);
        mesh.triangles.push([base, base + 2, base + 3]);
    }
    mesh
}

/// A colour per corner, varying per layer, so that nothing is constant.
fn layer_colour(layer: usize, corner: usize) -> [f32; 3] {
    let t = layer as f32 / LAYERS as f32;
    match corner {
        0 => [t, 0.2, 1.0 - t],
        1 => [0.9, t, 0.1],
        2 => [0.1, 1.0 - t, t],
        _ => [0.5, 0.5, t],
    }
}

/// Which tiny-triangle scene to build.
#[derive(Clone, Copy)]
enum Tiny {
    /// All front-facing, all inside the clip volume.
    Visible,
    /// All back-facing.
    Culled,
    /// Every other triangle has one vertex in front of the near plane.
    NearClipped,
    /// A grid mesh submitted in row order (screen-coherent, like a real mesh).
    MeshOrder,
}

impl Tiny {
    fn name(self) -> &'static str {
        match self {
            Self::Visible => "visible",
            Self::Culled => "culled",
            Self::NearClipped => "near_clipped",
            Self::MeshOrder => "mesh_order",
        }
    }
}

/// A grid of 2×2-pixel cells, two triangles each, [`TINY_TRIANGLES`] in all,
/// in row order with shared vertices and counter-clockwise (front) winding.
fn tiny_grid() -> Mesh<0> {
    let cols = 500u32;
    let rows = TINY_TRIANGLES as u32 / (2 * cols);
    let mut mesh = Mesh {
        vertices: Vec::new(),
        triangles: Vec::with_capacity(TINY_TRIANGLES),
    };
    for j in 0..=rows {
        for i in 0..=cols {
            let (x, y) = (140.0 + 2.0 * i as f32 + 0.3, 110.0 + 2.0 * j as f32 + 0.3);
            mesh.vertices.push(ClipVertex::new(screen(x, y, 0.5), []));
        }
    }
    let id = |i: u32, j: u32| j * (cols + 1) + i;
    for j in 0..rows {
        for i in 0..cols {
            // Counter-clockwise as seen on the y-down screen.
            mesh.triangles.push([id(i, j), id(i, j + 1), id(i + 1, j)]);
            mesh.triangles
                .push([id(i + 1, j), id(i, j + 1), id(i + 1, j + 1)]);
        }
    }
    mesh
}

/// [`TINY_TRIANGLES`] triangles of 1–2 pixels of area (two sides of length
/// 1.5–2 px at 60°–120°), uniformly scattered over the screen at random
/// depths, three vertices of their own each.
fn tiny_scene(kind: Tiny) -> Mesh<0> {
    if matches!(kind, Tiny::MeshOrder) {
        return tiny_grid();
    }
    // The same seed for every kind: the culled triangles are the visible ones
    // turned over, and the clipped ones the visible ones with a corner moved.
    let mut rng = Rng::new(0x7e57_1a7e);
    let mut mesh = Mesh {
        vertices: Vec::with_capacity(3 * TINY_TRIANGLES),
        triangles: Vec::with_capacity(TINY_TRIANGLES),
    };
    for i in 0..TINY_TRIANGLES {
        let cx = rng.range(2.0, WIDTH as f32 - 2.0);
        let cy = rng.range(2.0, HEIGHT as f32 - 2.0);
        let side = rng.range(1.5, 2.0);
        let theta = rng.range(0.0, std::f32::consts::TAU);
        let phi = rng.range(60f32.to_radians(), 120f32.to_radians());
        let z = rng.range(0.05, 0.95);
        let mut p = [
            (cx, cy),
            (cx + side * theta.cos(), cy + side * theta.sin()),
            (
                cx + side * (theta + phi).cos(),
                cy + side * (theta + phi).sin(),
            ),
        ];
        // In y-down screen space a positive cross product is clockwise as
        // seen, i.e. back-facing.
        let cross = (p[1].0 - p[0].0) * (p[2].1 - p[0].1) - (p[1].1 - p[0].1) * (p[2].0 - p[0].0);
        let want_back = matches!(kind, Tiny::Culled);
        if (cross > 0.0) != want_back {
            p.swap(1, 2);
        }
        let corner = rng.below(3);
        let mut depths = [z; 3];
        if matches!(kind, Tiny::NearClipped) && i % 2 == 0 {
            // z < 0 is in front of the near plane (0 ≤ z ≤ w): the clipper
            // cuts this corner off and leaves a quad on screen.
            depths[corner] = -0.5;
        }
        let base = mesh.vertices.len() as u32;
        for ((x, y), z) in p.into_iter().zip(depths) {
            mesh.vertices.push(ClipVertex::new(screen(x, y, z), []));
        }
        mesh.triangles.push([base, base + 1, base + 2]);
    }
    mesh
}

// ---------------------------------------------------------------------------
// Harness
// ---------------------------------------------------------------------------

/// A group of draw benchmarks: the rasterizers (one per entry of
/// [`THREADS`]) and the framebuffer they share.
struct DrawGroup<'a> {
    name: &'static str,
    group: BenchmarkGroup<'a, WallTime>,
    rasterizers: Vec<(usize, Rasterizer)>,
    framebuffer: Framebuffer,
}

impl<'a> DrawGroup<'a> {
    /// A group of long-running draws: few samples, flat sampling.
    fn new(c: &'a mut Criterion, name: &'static str) -> Self {
        let mut group = c.benchmark_group(name);
        group.sample_size(10).sampling_mode(SamplingMode::Flat);
        let rasterizers = THREADS
            .iter()
            .map(|&n| {
                let r = Rasterizer::with_threads(n).expect("thread pool");
                assert_eq!(r.threads(), n);
                (n, r)
            })
            .collect();
        Self {
            name,
            group,
            rasterizers,
            framebuffer: framebuffer(),
        }
    }

    /// Benchmarks `mesh` drawn with `state` and `shader` as `id/<threads>t`,
    /// once per rasterizer. The depth plane is cleared before each draw,
    /// outside the timed region. `elements` picks the throughput count from
    /// the [`DrawStats`] of one untimed draw, which is also printed.
    fn draw<const N: usize, S: FragmentShader<N>>(
        &mut self,
        id: &str,
        mesh: &Mesh<N>,
        state: &DrawState,
        shader: &S,
        elements: impl Fn(&DrawStats) -> u64,
    ) {
        let framebuffer = &mut self.framebuffer;
        let mut reference: Option<DrawStats> = None;
        for (threads, rasterizer) in &mut self.rasterizers {
            framebuffer.clear_depth(0.0);
            let stats = rasterizer
                .draw(framebuffer, &mesh.vertices, &mesh.triangles, state, shader)
                .expect("valid indices");
            match reference {
                // The counts must not depend on the thread count.
                Some(first) => assert_eq!(first, stats, "{}/{id}", self.name),
                None => {
                    println!("{}/{id}: {stats:?}", self.name);
                    reference = Some(stats);
                }
            }
            self.group
                .throughput(Throughput::Elements(elements(&stats)));
            let bench_id = BenchmarkId::new(id, format!("{threads}t"));
            self.group.bench_function(bench_id, |b| {
                b.iter_custom(|iters| {
                    let mut total = Duration::ZERO;
                    for _ in 0..iters {
                        framebuffer.clear_depth(0.0);
                        let start = Instant::now();
                        let stats = rasterizer
                            .draw(framebuffer, &mesh.vertices, &mesh.triangles, state, shader)
                            .expect("valid indices");
                        total += start.elapsed();
                        black_box(stats);
                    }
                    total
                });
            });
        }
    }

    fn finish(self) {
        self.group.finish();
    }
}

fn framebuffer() -> Framebuffer {
    Framebuffer::new(WIDTH, HEIGHT).expect("1280x720 framebuffer")
}

// ---------------------------------------------------------------------------
// Groups
// ---------------------------------------------------------------------------

fn fill_flat(c: &mut Criterion) {
    let mut group = DrawGroup::new(c, "fill/flat_depth_tested");
    let shader = Flat(Vec4::new(0.8, 0.4, 0.2, 1.0));
    for order in [Order::Random, Order::BackToFront, Order::FrontToBack] {
        let mesh = overdraw_scene::<0>(order, |_, _| []);
        group.draw(order.name(), &mesh, &DrawState::default(), &shader, |s| {
            s.fragments_covered
        });
    }
    group.finish();
}

fn fill_gouraud(c: &mut Criterion) {
    let mut group = DrawGroup::new(c, "fill/gouraud_3attr");
    for (mode, interpolation) in [
        ("perspective", Interpolation::Perspective),
        ("affine", Interpolation::Affine),
    ] {
        let state = DrawState {
            interpolation,
            ..DrawState::default()
        };
        for order in [Order::Random, Order::BackToFront] {
            let mesh = overdraw_scene::<3>(order, layer_colour);
            let id = format!("{mode}_{}", order.name());
            group.draw(&id, &mesh, &state, &Gouraud, |s| s.fragments_covered);
        }
    }
    group.finish();
}

fn setup_tiny(c: &mut Criterion) {
    let mut group = DrawGroup::new(c, "setup/tiny");
    // A draw takes milliseconds here, not tens of them.
    group
        .group
        .sample_size(20)
        .sampling_mode(SamplingMode::Auto);
    let shader = Flat(Vec4::ONE);
    for kind in [
        Tiny::Visible,
        Tiny::Culled,
        Tiny::NearClipped,
        Tiny::MeshOrder,
    ] {
        let mesh = tiny_scene(kind);
        group.draw(kind.name(), &mesh, &DrawState::default(), &shader, |s| {
            s.submitted
        });
    }
    group.finish();
}

fn clear(c: &mut Criterion) {
    let mut fb = framebuffer();
    let mut group = c.benchmark_group("clear");
    group.throughput(Throughput::Elements(u64::from(WIDTH * HEIGHT)));
    group.bench_function("color", |b| {
        b.iter(|| fb.clear_color(black_box(Vec4::new(0.1, 0.2, 0.3, 1.0))))
    });
    group.bench_function("depth", |b| b.iter(|| fb.clear_depth(black_box(0.0))));
    group.bench_function("color_and_depth", |b| {
        b.iter(|| {
            fb.clear_color(black_box(Vec4::ZERO));
            fb.clear_depth(black_box(0.0));
        })
    });
    group.finish();
}

fn config() -> Criterion {
    Criterion::default()
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(4))
}

criterion_group! {
    name = benches;
    config = config();
    targets = fill_flat, fill_gouraud, setup_tiny, clear
}
criterion_main!(benches);
