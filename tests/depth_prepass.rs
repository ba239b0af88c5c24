//! The depth pre-pass (`DepthPrepass`) changes no bit of a frame: the
//! colour and depth planes are those of a single pass, the pre-pass keeps
//! exactly the fragments a single pass shades, and at a tie (two surfaces
//! at the very same depth) the first drawn still wins. `Auto` draws one
//! only where it pays: after a frame with overdraw, on filtered shadows.

use crate::common;

use glam::Vec3;
use umbra::raster::Framebuffer;
use umbra::scene::hecs::World;
use umbra::scene::{Camera, Material, Mesh, MeshData, Transform};
use umbra::shade::{
    DepthPrepass, FrameStats, RenderOptions, Renderer, ShadowOverrides, ShadowQuality,
};

/// The showcase's world and camera.
fn showcase() -> (World, Camera) {
    let scene = common::scenes::showcase();
    (scene.world, scene.camera)
}

fn options(quality: ShadowQuality, depth_prepass: DepthPrepass) -> RenderOptions {
    RenderOptions {
        shadows: ShadowOverrides {
            quality,
            ..ShadowOverrides::default()
        },
        depth_prepass,
        ..RenderOptions::default()
    }
}

/// One frame of a fresh renderer at 320×180.
fn frame(world: &World, camera: &Camera, options: &RenderOptions) -> (Framebuffer, FrameStats) {
    let mut framebuffer = Framebuffer::new(320, 180).unwrap();
    let stats = Renderer::default().render(world, camera, &mut framebuffer, options);
    (framebuffer, stats)
}

fn bits(values: &[f32]) -> Vec<u32> {
    values.iter().map(|v| v.to_bits()).collect()
}

#[test]
fn a_prepass_changes_no_bit_and_keeps_the_fragments_a_single_pass_shades() {
    let (world, camera) = showcase();
    for quality in [
        ShadowQuality::Scene,
        ShadowQuality::Hard,
        ShadowQuality::Off,
    ] {
        let (single, single_stats) = frame(&world, &camera, &options(quality, DepthPrepass::Off));
        let (two, two_stats) = frame(&world, &camera, &options(quality, DepthPrepass::On));
        assert!(single_stats.prepass.is_none(), "{quality:?}");
        let prepass = two_stats.prepass.expect("a pre-pass when asked for");
        let colors = |f: &Framebuffer| {
            let rows = f.color_rows();
            bits(&rows.iter().flat_map(|c| c.to_array()).collect::<Vec<_>>())
        };
        assert!(
            colors(&single) == colors(&two),
            "{quality:?}: colours differ"
        );
        assert!(
            bits(&single.depth_rows()) == bits(&two.depth_rows()),
            "{quality:?}: depths differ"
        );
        // The pre-pass passes exactly the fragments one pass shades; the
        // pass after it shades one per pixel drawn.
        assert_eq!(
            prepass.fragments_shaded, single_stats.raster.fragments_shaded,
            "{quality:?}"
        );
        let drawn = single.count_depth_other_than(0.0);
        assert_eq!(two_stats.raster.fragments_shaded, drawn, "{quality:?}");
        assert!(
            drawn < single_stats.raster.fragments_shaded,
            "{quality:?}: the showcase has overdraw"
        );
        assert_eq!(two_stats.raster.visible, single_stats.raster.visible);
    }
}

/// A unit square in the plane z = 0, facing +z.
fn square() -> Mesh {
    let positions = vec![
        Vec3::new(-1.0, -1.0, 0.0),
        Vec3::new(1.0, -1.0, 0.0),
        Vec3::new(1.0, 1.0, 0.0),
        Vec3::new(-1.0, 1.0, 0.0),
    ];
    Mesh::new(MeshData::new(positions, None, None, vec![[0, 1, 2], [0, 2, 3]]).unwrap())
}

#[test]
fn at_a_tie_the_first_drawn_surface_wins_with_or_without_a_prepass() {
    let mut world = World::new();
    let first = Material::matte(Vec3::new(1.0, 0.0, 0.0));
    let second = Material::matte(Vec3::new(0.0, 0.0, 1.0));
    world.spawn((Transform::default(), square(), first));
    world.spawn((Transform::default(), square(), second));
    world.spawn((umbra::scene::AmbientLight::new(Vec3::ONE).unwrap(),));
    let camera =
        Camera::perspective(Vec3::new(0.3, 0.2, 3.0), Vec3::ZERO, 50.0, 0.1, 20.0).unwrap();
    let (single, _) = frame(
        &world,
        &camera,
        &options(ShadowQuality::Scene, DepthPrepass::Off),
    );
    let (two, stats) = frame(
        &world,
        &camera,
        &options(ShadowQuality::Scene, DepthPrepass::On),
    );
    assert!(stats.prepass.is_some());
    let centre = single.color(160, 90).unwrap();
    assert!(
        centre.x > 0.0 && centre.z == 0.0,
        "the first square: {centre}"
    );
    assert_eq!(single.color_rows(), two.color_rows());
}

#[test]
fn auto_draws_a_prepass_after_overdraw_on_filtered_shadows_only() {
    let (world, camera) = showcase();
    for (quality, wanted) in [
        (ShadowQuality::Scene, true),
        (ShadowQuality::Hard, false),
        (ShadowQuality::Off, false),
    ] {
        let mut renderer = Renderer::default();
        let mut framebuffer = Framebuffer::new(320, 180).unwrap();
        let options = options(quality, DepthPrepass::Auto);
        let first = renderer.render(&world, &camera, &mut framebuffer, &options);
        let second = renderer.render(&world, &camera, &mut framebuffer, &options);
        assert!(first.prepass.is_none(), "{quality:?}: nothing is known yet");
        assert_eq!(second.prepass.is_some(), wanted, "{quality:?}");
    }
}
