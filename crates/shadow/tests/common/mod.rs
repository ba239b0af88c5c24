//! The scene, lights, camera and filters shared by the shadow tests and
//! the shadow benchmark (`benches/shadow.rs` includes this file), so the
//! benchmark measures the very maps the tests check.
#![allow(dead_code)] // each target uses a different subset

use glam::Vec3;
use hecs::{Entity, World};
use umbra_raster::Rasterizer;
use umbra_scene::{
    Attenuation, Camera, DirectionalLight, LightShadows, Material, Mesh, PointLight, SpotCone,
    SpotLight, Transform, shapes,
};
use umbra_shadow::{ShadowLight, ShadowLightEntry, ShadowMaps};

/// The light kinds [`light`] builds.
pub const KINDS: [&str; 3] = ["directional", "spot", "point"];

/// (name, light radius, soft, kernel) of every filter: hard, PCF 3×3 and
/// 7×7, PCSS.
pub const FILTERS: [(&str, f32, bool, u32); 4] = [
    ("hard", 0.0, false, 1),
    ("pcf3", 0.0, false, 3),
    ("pcf7", 0.0, false, 7),
    ("pcss", 0.15, true, 3),
];

/// A floor with a sphere, a torus and a cube (the sphere with `segments`
/// around, the torus with `segments` by `segments / 2`), and the cube's
/// entity.
pub fn scene(segments: u32) -> (World, Entity) {
    let mut world = World::new();
    let mut spawn = |at: Vec3, mesh| {
        world.spawn((
            Transform::from_translation(at),
            Mesh::new(mesh),
            Material::default(),
        ))
    };
    spawn(Vec3::ZERO, shapes::plane(8.0, 8).unwrap());
    spawn(
        Vec3::new(-1.3, 0.6, 0.3),
        shapes::sphere(0.6, segments).unwrap(),
    );
    spawn(
        Vec3::new(0.0, 0.8, -0.5),
        shapes::torus(0.5, 0.2, segments, segments / 2).unwrap(),
    );
    let cube = spawn(Vec3::new(1.2, 0.5, 0.2), shapes::cube(1.0).unwrap());
    (world, cube)
}

/// The aspect ratio of the view the maps are fitted to.
pub const ASPECT: f32 = 4.0 / 3.0;

/// The camera the maps are fitted to.
pub fn camera() -> Camera {
    Camera::perspective(
        Vec3::new(0.0, 3.2, 5.0),
        Vec3::new(0.0, 0.4, 0.0),
        45.0,
        0.1,
        100.0,
    )
    .unwrap()
}

/// A light of `kind` (one of [`KINDS`]) shadowing the scene with
/// `settings`.
pub fn light(kind: &str, settings: LightShadows) -> ShadowLight {
    let mut light = match kind {
        "directional" => ShadowLight::directional(
            &DirectionalLight::new(Vec3::new(-0.9, -1.0, 0.1), Vec3::ONE).unwrap(),
        ),
        "spot" => ShadowLight::spot(
            &SpotLight::new(
                Vec3::new(3.0, 5.0, 1.6),
                Vec3::new(-3.3, -5.0, -0.8),
                Vec3::ONE,
                Attenuation::NONE,
                SpotCone::new(40.0, 2.0).unwrap(),
            )
            .unwrap(),
        ),
        _ => ShadowLight::point(
            &PointLight::new(Vec3::new(1.6, 3.4, 1.6), Vec3::ONE, Attenuation::NONE).unwrap(),
        ),
    }
    .expect("valid light");
    light.settings = settings;
    light
}

/// The light list of one light of `kind` with `settings`.
pub fn one_light(kind: &str, settings: LightShadows) -> [ShadowLightEntry; 1] {
    [ShadowLightEntry {
        entity: None,
        light: light(kind, settings),
    }]
}

/// The maps of `world` for one light of `kind` with `settings`, fitted to
/// [`camera`].
pub fn rendered_maps(
    world: &World,
    kind: &str,
    settings: LightShadows,
    rasterizer: &mut Rasterizer,
) -> ShadowMaps {
    let mut maps = ShadowMaps::default();
    maps.update(
        world,
        &camera(),
        ASPECT,
        &one_light(kind, settings),
        rasterizer,
    );
    maps
}

/// Shadow settings with a filter of [`FILTERS`].
pub fn filtered(radius: f32, soft: bool, kernel: u32) -> LightShadows {
    LightShadows::new(true, radius)
        .unwrap()
        .with_filter(soft, kernel)
        .unwrap()
}
