//! Encoding a 1280×720 frame for a window (`0RGB` words) and for a PNG
//! (RGBA bytes), sRGB and linear, on a frame whose values cover [0, 1.2].

use criterion::{Criterion, criterion_group, criterion_main};
use glam::Vec4;
use umbra_raster::{Framebuffer, Interpolation, Rasterizer};
use umbra_scene::Encoding;
use umbra_shade::{encode_rgba8_into, encode_xrgb8888_into};

/// A frame with a different value in every channel of every pixel, drawn as
/// two triangles with interpolated colours (no per-pixel writes here).
fn gradient_frame() -> Framebuffer {
    use umbra_raster::{ClipVertex, CullMode, DrawState, Fragment, FragmentShader};
    struct Rgb;
    impl FragmentShader<3> for Rgb {
        fn shade(&self, f: &Fragment<3>) -> Vec4 {
            Vec4::new(f.attrs[0], f.attrs[1], f.attrs[2], 1.0)
        }
    }
    let mut framebuffer = Framebuffer::new(1280, 720).expect("1280×720 fits");
    let v = |x: f32, y: f32, a: [f32; 3]| ClipVertex::new(Vec4::new(x, y, 0.5, 1.0), a);
    let vertices = [
        v(-1.0, -1.0, [0.0, 0.0, 1.2]),
        v(1.0, -1.0, [1.2, 0.0, 0.6]),
        v(1.0, 1.0, [1.2, 1.2, 0.0]),
        v(-1.0, 1.0, [0.0, 1.2, 0.3]),
    ];
    let state = DrawState {
        cull: CullMode::None,
        interpolation: Interpolation::Affine,
        ..DrawState::default()
    };
    Rasterizer::default()
        .draw(
            &mut framebuffer,
            &vertices,
            &[[0, 1, 2], [0, 2, 3]],
            &state,
            &Rgb,
        )
        .expect("two triangles draw");
    framebuffer
}

fn encode(c: &mut Criterion) {
    let framebuffer = gradient_frame();
    let mut words = vec![0u32; 1280 * 720];
    let mut bytes = Vec::new();
    let mut group = c.benchmark_group("encode 1280x720");
    for (name, encoding) in [("srgb", Encoding::Srgb), ("linear", Encoding::Linear)] {
        group.bench_function(format!("xrgb8888 {name}"), |b| {
            b.iter(|| encode_xrgb8888_into(&framebuffer, encoding, &mut words))
        });
        group.bench_function(format!("rgba8 {name}"), |b| {
            b.iter(|| encode_rgba8_into(&framebuffer, encoding, &mut bytes))
        });
    }
    group.finish();
}

criterion_group!(benches, encode);
criterion_main!(benches);
