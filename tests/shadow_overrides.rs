//! The renderer's shadow overrides (the live runtime's quality keys):
//! each must give exactly the image of the scene authored that way, and
//! the map cache must follow them.

use glam::{Vec3, Vec4};
use umbra::raster::Framebuffer;
use umbra::scene::hecs::World;
use umbra::scene::{
    Attenuation, Camera, DirectionalLight, LightShadows, Material, Mesh, PointLight, SpotCone,
    SpotLight, Transform, shapes,
};
use umbra::shade::{FrameStats, RenderOptions, Renderer, ShadowOverrides, ShadowQuality};
use umbra::shadow::ShadowFilter;

fn camera() -> Camera {
    let (eye, target) = (Vec3::new(0.0, 4.0, 6.0), Vec3::new(0.0, 0.5, 0.0));
    Camera::perspective(eye, target, 50.0, 0.1, 50.0).unwrap()
}

/// A floor, a sphere and a cube lit by a sun, a lamp and a spot, every
/// light's shadow settings `shadows(kind)`.
fn scene(shadows: impl Fn(&str) -> LightShadows) -> World {
    let mut world = World::new();
    world.spawn((
        Transform::default(),
        Mesh::new(shapes::plane(8.0, 4).unwrap()),
        Material::default(),
    ));
    world.spawn((
        Transform::from_translation(Vec3::new(-1.0, 0.7, 0.0)),
        Mesh::new(shapes::sphere(0.7, 16).unwrap()),
        Material::default(),
    ));
    world.spawn((
        Transform::from_translation(Vec3::new(1.2, 0.5, -0.3)),
        Mesh::new(shapes::cube(1.0).unwrap()),
        Material::default(),
    ));
    let mut sun = DirectionalLight::new(Vec3::new(0.5, -1.0, -0.3), Vec3::splat(0.6)).unwrap();
    sun.shadows = shadows("directional");
    let mut lamp = PointLight::new(
        Vec3::new(0.5, 2.5, 1.5),
        Vec3::splat(0.8),
        Attenuation::NONE,
    )
    .unwrap();
    lamp.shadows = shadows("point");
    let mut spot = SpotLight::new(
        Vec3::new(2.5, 4.0, 1.0),
        Vec3::new(-0.5, -1.0, -0.2),
        Vec3::splat(0.7),
        Attenuation::NONE,
        SpotCone::new(35.0, 4.0).unwrap(),
    )
    .unwrap();
    spot.shadows = shadows("spot");
    world.spawn((sun,));
    world.spawn((lamp,));
    world.spawn((spot,));
    world
}

/// A light's shadow settings by kind.
type Authoring = fn(&str) -> LightShadows;

/// Every light soft (radius 0.15), 512² maps.
fn authored(_: &str) -> LightShadows {
    LightShadows::new(true, 0.15)
        .unwrap()
        .with_map_size(512)
        .unwrap()
}

/// The frame's linear colours, as bits (compared exactly), and its stats.
fn render(
    renderer: &mut Renderer,
    world: &World,
    shadows: ShadowOverrides,
) -> (Vec<[u32; 4]>, FrameStats) {
    let mut framebuffer = Framebuffer::new(96, 64).unwrap();
    let options = RenderOptions {
        shadows,
        ..RenderOptions::default()
    };
    let stats = renderer.render(world, &camera(), &mut framebuffer, &options);
    let mut row = vec![Vec4::ZERO; framebuffer.width() as usize];
    let mut bits = Vec::new();
    for y in 0..framebuffer.height() {
        framebuffer.read_color_row(y, &mut row);
        bits.extend(row.iter().map(|c| c.to_array().map(f32::to_bits)));
    }
    (bits, stats)
}

fn render_with(world: &World, overrides: ShadowOverrides) -> (Vec<[u32; 4]>, FrameStats) {
    render(&mut Renderer::default(), world, overrides)
}

fn quality(quality: ShadowQuality) -> ShadowOverrides {
    ShadowOverrides {
        quality,
        ..ShadowOverrides::default()
    }
}

/// The reasons of the per-light shadow passes.
fn reasons(stats: &FrameStats) -> Vec<String> {
    stats
        .passes
        .iter()
        .filter(|p| p.pass.to_string().starts_with("shadow:"))
        .map(|p| p.reason.to_string())
        .collect()
}

#[test]
fn each_override_renders_the_scene_authored_that_way() {
    let world = scene(authored);
    let (scene_image, _) = render_with(&world, ShadowOverrides::default());
    let cases: [(ShadowQuality, Authoring); 4] = [
        (ShadowQuality::Scene, authored),
        (ShadowQuality::Off, |kind| LightShadows {
            enabled: false,
            ..authored(kind)
        }),
        (ShadowQuality::Hard, |kind| {
            authored(kind).with_filter(false, 1).unwrap()
        }),
        (ShadowQuality::Pcf, |kind| {
            authored(kind).with_filter(false, 3).unwrap()
        }),
    ];
    for (q, authored_that_way) in cases {
        let (image, stats) = render_with(&world, quality(q));
        let (expected, _) = render_with(&scene(authored_that_way), ShadowOverrides::default());
        assert!(
            image == expected,
            "{}: differs from the authored scene",
            q.name()
        );
        if q == ShadowQuality::Off {
            assert!(image != scene_image, "the scene has visible shadows");
            assert_eq!(reasons(&stats), ["shadows off"; 3]);
            let summary = &stats.passes[0];
            assert_eq!(summary.pass.to_string(), "shadow");
            assert!(!summary.ran, "{summary:?}");
        }
    }
    // Soft on point-sized, hard-authored lights uses the default radii.
    let point_sized = |kind: &str| LightShadows {
        radius: 0.0,
        ..authored(kind).with_filter(false, 1).unwrap()
    };
    let (image, _) = render_with(&scene(point_sized), quality(ShadowQuality::Soft));
    let (expected, _) = render_with(
        &scene(|kind| {
            let radius = if kind == "directional" {
                ShadowOverrides::DEFAULT_DIRECTIONAL_RADIUS
            } else {
                ShadowOverrides::DEFAULT_RADIUS
            };
            LightShadows {
                radius,
                soft: true,
                ..point_sized(kind)
            }
        }),
        ShadowOverrides::default(),
    );
    assert!(image == expected, "soft: differs from the authored scene");
    // The soft-shadow budget: the scene authored with that budget, and
    // a budget that changes the image (the scene's penumbrae are wide
    // enough to be sampled more coarsely).
    let budget = ShadowOverrides {
        pcss_taps: Some(3),
        ..ShadowOverrides::default()
    };
    let (image, _) = render_with(&world, budget);
    let (expected, _) = render_with(
        &scene(|kind| authored(kind).with_pcss_taps(3).unwrap()),
        ShadowOverrides::default(),
    );
    assert!(
        image == expected,
        "pcss taps: differs from the authored scene"
    );
    assert!(image != scene_image, "3 taps per side change nothing");
}

#[test]
fn the_map_cache_follows_the_overrides() {
    let world = scene(authored);
    let mut renderer = Renderer::default();
    let frame = |renderer: &mut Renderer, overrides| {
        let (_, stats) = render(renderer, &world, overrides);
        reasons(&stats).join(", ")
    };
    let all = |reason: &str| [reason; 3].join(", ");
    assert_eq!(
        frame(&mut renderer, ShadowOverrides::default()),
        all("rendered")
    );
    assert_eq!(
        frame(&mut renderer, ShadowOverrides::default()),
        all("cached")
    );
    let size = |map_size| ShadowOverrides {
        map_size: Some(map_size),
        ..ShadowOverrides::default()
    };
    assert_eq!(frame(&mut renderer, size(256)), all("rendered"));
    for slot in 0..3 {
        assert_eq!(renderer.shadows().map(slot).map(|m| m.size()), Some(256));
    }
    assert_eq!(frame(&mut renderer, size(256)), all("cached"));
    // The budget is the lookups' alone: the maps stay.
    let budget = ShadowOverrides {
        map_size: Some(256),
        pcss_taps: Some(4),
        ..ShadowOverrides::default()
    };
    assert_eq!(frame(&mut renderer, budget), all("cached"));
    // Clamped into the allowed sizes.
    assert_eq!(frame(&mut renderer, size(1)), all("rendered"));
    assert_eq!(
        renderer.shadows().map(0).map(|m| m.size()),
        Some(LightShadows::MIN_MAP_SIZE)
    );
    // A map for the hard tap goes without the summaries filters read
    // (docs/MODEL.md §8.2): a filter renders it once more, with them; a
    // map with them serves the hard tap as it is, and a filter applies at
    // once.
    assert_eq!(
        frame(&mut renderer, quality(ShadowQuality::Hard)),
        all("rendered")
    );
    assert_eq!(
        frame(&mut renderer, quality(ShadowQuality::Pcf)),
        all("rendered")
    );
    assert_eq!(
        frame(&mut renderer, quality(ShadowQuality::Hard)),
        all("cached")
    );
    assert_eq!(
        frame(&mut renderer, quality(ShadowQuality::Pcf)),
        all("cached")
    );
    assert_eq!(
        renderer.shadows().map(1).map(|m| m.filter()),
        Some(ShadowFilter::Pcf { kernel: 3 })
    );
    // Off runs no pass; back on, the maps of the frame before are reused.
    assert_eq!(
        frame(&mut renderer, quality(ShadowQuality::Off)),
        all("shadows off")
    );
    assert!(renderer.shadows().map(0).is_none());
    assert_eq!(
        frame(&mut renderer, quality(ShadowQuality::Pcf)),
        all("cached")
    );
}
