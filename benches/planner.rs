//! The frame planner's gain: the showcase and the many-lights scene at
//! 1280×720, planned vs `RenderOptions::exhaustive`, in the same run.

use std::path::Path;

use criterion::{Criterion, criterion_group, criterion_main};
use umbra::assets::{LoadOptions, load};
use umbra::raster::Framebuffer;
use umbra::shade::{RenderOptions, Renderer};

fn planner(c: &mut Criterion) {
    let mut group = c.benchmark_group("frame");
    group.sample_size(10);
    for name in ["showcase", "many_lights"] {
        let path = Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("assets/scenes")
            .join(format!("{name}.toml"));
        let scene = load(&path, &LoadOptions::default()).expect("the bundled scenes load");
        let mut framebuffer = Framebuffer::new(1280, 720).expect("1280×720 fits");
        for (mode, exhaustive) in [("planned", false), ("exhaustive", true)] {
            let options = RenderOptions {
                exhaustive,
                ..RenderOptions::default()
            };
            // One renderer per case, kept across iterations: shadow maps
            // are cached as in a frame loop.
            let mut renderer = Renderer::default();
            group.bench_function(format!("{name}/{mode}"), |b| {
                b.iter(|| renderer.render(&scene.world, &scene.camera, &mut framebuffer, &options))
            });
        }
    }
    group.finish();
}

criterion_group!(benches, planner);
criterion_main!(benches);
