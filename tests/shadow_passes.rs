//! Which phase-1 passes a frame runs, and when a shadow map is reused:
//! the renderer keeps its maps between frames and re-renders one only when
//! its light or a caster in its reach changed.

use glam::Vec3;
use umbra::raster::Framebuffer;
use umbra::scene::hecs::World;
use umbra::scene::{
    Camera, DirectionalLight, LightShadows, Material, Mesh, PointLight, ShadowFlags, Transform,
    shapes,
};
use umbra::shade::{RenderOptions, Renderer, View};

fn camera() -> Camera {
    Camera::perspective(Vec3::new(0.0, 5.0, 7.0), Vec3::ZERO, 50.0, 0.1, 50.0).unwrap()
}

/// A world with an 8 × 8 floor (which, flat, cannot shadow itself).
fn floor_world() -> World {
    let mut world = World::new();
    world.spawn((
        Transform::default(),
        Mesh::new(shapes::plane(8.0, 2).unwrap()),
        Material::default(),
    ));
    world
}

/// The (name, ran, reason) of every shadow pass of a frame.
fn passes(renderer: &mut Renderer, world: &World, view: View) -> Vec<(String, bool, String)> {
    let mut framebuffer = Framebuffer::new(48, 32).unwrap();
    let options = RenderOptions {
        view,
        ..RenderOptions::default()
    };
    let stats = renderer.render(world, &camera(), &mut framebuffer, &options);
    stats
        .passes
        .into_iter()
        .map(|p| (p.pass.to_string(), p.ran, p.reason.to_string()))
        .filter(|(name, _, _)| name.starts_with("shadow:"))
        .collect()
}

fn reasons(list: &[(String, bool, String)]) -> Vec<&str> {
    list.iter().map(|(_, _, r)| r.as_str()).collect()
}

#[test]
fn maps_are_reused_until_their_light_or_a_caster_in_reach_changes() {
    let mut world = floor_world();
    let cube_mesh = Mesh::new(shapes::cube(1.0).unwrap());
    let cube = world.spawn((
        Transform::from_translation(Vec3::new(0.0, 0.5, 0.0)),
        cube_mesh.clone(),
        Material::default(),
    ));
    let mut sun = DirectionalLight::new(Vec3::new(0.3, -1.0, 0.2), Vec3::ONE).unwrap();
    sun.shadows = LightShadows::new(true, 0.0).unwrap();
    let sun = world.spawn((sun,));
    let mut lamp =
        PointLight::new(Vec3::new(1.0, 3.0, 1.0), Vec3::ONE, Default::default()).unwrap();
    lamp.shadows = LightShadows::new(true, 0.1).unwrap();
    let lamp = world.spawn((lamp,));
    // A light without shadows.
    world.spawn((
        PointLight::new(Vec3::new(-2.0, 2.0, 0.0), Vec3::ONE, Default::default()).unwrap(),
    ));

    let mut renderer = Renderer::default();
    let first = passes(&mut renderer, &world, View::Color);
    let names: Vec<&str> = first.iter().map(|(n, _, _)| n.as_str()).collect();
    assert_eq!(
        names,
        ["shadow:light[0]", "shadow:light[1]", "shadow:light[2]"]
    );
    assert_eq!(reasons(&first), ["rendered", "rendered", "shadows off"]);
    assert_eq!(
        first.iter().map(|p| p.1).collect::<Vec<_>>(),
        [true, true, false]
    );

    // Nothing changed: both maps reused.
    let second = passes(&mut renderer, &world, View::Color);
    assert_eq!(reasons(&second), ["cached", "cached", "shadows off"]);
    // The shadow-mask view uses the same maps.
    let mask = passes(&mut renderer, &world, View::ShadowMask);
    assert_eq!(reasons(&mask), ["cached", "cached", "shadows off"]);

    // The light's colour does not change its map; its direction does.
    world.get::<&mut DirectionalLight>(sun).unwrap().intensity = Vec3::splat(0.5);
    assert_eq!(
        reasons(&passes(&mut renderer, &world, View::Color))[0],
        "cached"
    );
    world.get::<&mut DirectionalLight>(sun).unwrap().direction =
        Vec3::new(-0.3, -1.0, 0.2).normalize();
    assert_eq!(
        reasons(&passes(&mut renderer, &world, View::Color)),
        ["rendered", "cached", "shadows off"]
    );

    // Moving the caster re-renders both; so does swapping its mesh for a
    // new one, even an equal one (meshes are compared by pointer).
    world.get::<&mut Transform>(cube).unwrap().translation.x = 0.5;
    assert_eq!(
        reasons(&passes(&mut renderer, &world, View::Color)),
        ["rendered", "rendered", "shadows off"]
    );
    *world.get::<&mut Mesh>(cube).unwrap() = Mesh::new(shapes::cube(1.0).unwrap());
    assert_eq!(
        reasons(&passes(&mut renderer, &world, View::Color)),
        ["rendered", "rendered", "shadows off"]
    );
    assert_eq!(
        reasons(&passes(&mut renderer, &world, View::Color)),
        ["cached", "cached", "shadows off"]
    );

    // A debug view that needs no shadows runs no pass.
    let depth = passes(&mut renderer, &world, View::Depth);
    assert_eq!(
        reasons(&depth),
        [
            "not needed for this view",
            "not needed for this view",
            "shadows off"
        ]
    );

    // The cube leaves shadowing: nothing in reach (the floor is flat and
    // cannot shadow itself).
    world
        .insert_one(
            cube,
            ShadowFlags {
                casts: false,
                receives: false,
            },
        )
        .unwrap();
    assert_eq!(
        reasons(&passes(&mut renderer, &world, View::Color)),
        ["no casters in reach", "no casters in reach", "shadows off"]
    );

    // Shadows off on the lamp.
    world.get::<&mut PointLight>(lamp).unwrap().shadows.enabled = false;
    let last = passes(&mut renderer, &world, View::Color);
    assert_eq!(
        reasons(&last),
        ["no casters in reach", "shadows off", "shadows off"]
    );
}

#[test]
fn a_caster_out_of_every_lights_reach_runs_no_pass() {
    let mut world = floor_world();
    // Far below the floor, behind it as the sun sees it: cannot shadow it
    // (and receives nothing itself, or the floor would shadow it).
    world.spawn((
        Transform::from_translation(Vec3::new(0.0, -5.0, 0.0)),
        Mesh::new(shapes::cube(1.0).unwrap()),
        Material::default(),
        ShadowFlags {
            casts: true,
            receives: false,
        },
    ));
    let mut sun = DirectionalLight::new(Vec3::NEG_Y, Vec3::ONE).unwrap();
    sun.shadows = LightShadows::new(true, 0.0).unwrap();
    world.spawn((sun,));
    let mut renderer = Renderer::default();
    assert_eq!(
        reasons(&passes(&mut renderer, &world, View::Color)),
        ["no casters in reach"]
    );
}
