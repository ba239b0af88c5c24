//! The debug views and the frame statistics: each view shows what its docs
//! promise on scenes simple enough to know every pixel.

use glam::{Vec3, Vec4};
use umbra::raster::Framebuffer;
use umbra::scene::hecs::World;
use umbra::scene::{
    AmbientLight, Attenuation, Camera, DirectionalLight, Encoding, LightShadows, Material, Mesh,
    MeshData, PointLight, Transform, shapes,
};
use umbra::shade::{FrameStats, RenderOptions, View, encode_rgb8, render};

const SIZE: u32 = 64;

/// An orthographic camera looking straight down −z at the origin.
fn front_camera() -> Camera {
    Camera::orthographic(Vec3::new(0.0, 0.0, 5.0), Vec3::ZERO, 4.0, 0.1, 20.0).unwrap()
}

/// A camera above a floor, looking down at it at an angle.
fn floor_camera() -> Camera {
    Camera::perspective(Vec3::new(0.0, 3.0, 3.0), Vec3::ZERO, 50.0, 0.1, 50.0).unwrap()
}

/// A quad in the plane z = `z` from x0 to x1 (y from −1 to 1), facing +z
/// or, if `backwards`, −z.
fn quad(x0: f32, x1: f32, z: f32, backwards: bool) -> Mesh {
    let positions = vec![
        Vec3::new(x0, -1.0, z),
        Vec3::new(x1, -1.0, z),
        Vec3::new(x1, 1.0, z),
        Vec3::new(x0, 1.0, z),
    ];
    let triangles = if backwards {
        vec![[0, 2, 1], [0, 3, 2]]
    } else {
        vec![[0, 1, 2], [0, 2, 3]]
    };
    Mesh::new(MeshData::new(positions, None, None, triangles).unwrap())
}

fn floor_world() -> World {
    let mut world = World::new();
    world.spawn((
        Transform::default(),
        Mesh::new(shapes::plane(10.0, 4).unwrap()),
        Material::default(),
    ));
    world
}

fn frame(world: &World, camera: &Camera, view: View) -> (Framebuffer, FrameStats) {
    let mut framebuffer = Framebuffer::new(SIZE, SIZE).unwrap();
    let options = RenderOptions {
        view,
        ..RenderOptions::default()
    };
    let stats = render(world, camera, &mut framebuffer, &options);
    (framebuffer, stats)
}

/// The pixels some surface covers: depth above the cleared 0.
fn covered(framebuffer: &Framebuffer) -> Vec<(u32, u32)> {
    (0..SIZE)
        .flat_map(|y| (0..SIZE).map(move |x| (x, y)))
        .filter(|&(x, y)| framebuffer.depth(x, y).unwrap() > 0.0)
        .collect()
}

#[test]
fn the_normals_view_shows_half_plus_half_n() {
    let (framebuffer, _) = frame(&floor_world(), &floor_camera(), View::Normals);
    let pixels = covered(&framebuffer);
    assert!(pixels.len() > 1000);
    for (x, y) in pixels {
        let c = framebuffer.color(x, y).unwrap();
        assert!(
            (c - Vec4::new(0.5, 1.0, 0.5, 1.0)).abs().max_element() < 1e-6,
            "{c}"
        );
    }
}

#[test]
fn the_depth_view_shows_the_stored_depth_near_bright() {
    let (framebuffer, _) = frame(&floor_world(), &floor_camera(), View::Depth);
    for (x, y) in covered(&framebuffer) {
        let c = framebuffer.color(x, y).unwrap();
        assert_eq!(c.x, framebuffer.depth(x, y).unwrap());
    }
    // The bottom row is nearer than the middle row.
    let column = SIZE / 2;
    let near = framebuffer.color(column, SIZE - 1).unwrap().x;
    let far = framebuffer.color(column, SIZE / 2).unwrap().x;
    assert!(near > far, "near {near}, far {far}");
}

#[test]
fn the_overdraw_view_counts_fragments_with_culling_but_no_depth_test() {
    // Quad A in front (x from −1.5 to 0.5), quad B behind it (x from −0.5
    // to 1.5), and a quad C facing away in front of both (culled).
    let mut world = World::new();
    for mesh in [
        quad(-1.5, 0.5, 1.0, false),
        quad(-0.5, 1.5, -1.0, false),
        quad(-1.5, 1.5, 2.0, true),
    ] {
        world.spawn((Transform::default(), mesh, Material::default()));
    }
    let (framebuffer, stats) = frame(&world, &front_camera(), View::Overdraw);
    let counts = encode_rgb8(&framebuffer, Encoding::Linear);
    // Pixel columns: a world unit is SIZE / 4 = 16 pixels, x = 0 at 32.
    let expect = |x: u32| match x {
        8..=23 => 1,  // A only
        24..=39 => 2, // A and B
        40..=55 => 1, // B only
        _ => 0,
    };
    for y in 20..44 {
        for x in 0..SIZE {
            let i = 3 * (y * SIZE + x) as usize;
            assert_eq!(counts[i..i + 3], [expect(x); 3], "pixel ({x}, {y})");
        }
    }
    let total: u64 = counts.chunks_exact(3).map(|p| u64::from(p[0])).sum();
    assert_eq!(total, stats.fragments_shaded());
    assert_eq!(stats.raster.culled, 2);
}

#[test]
fn the_light_count_view_counts_lights_that_add_light() {
    let mut world = floor_world();
    // From above: counts. From below, and a point light under the floor:
    // they reach the floor's back side only.
    world.spawn((DirectionalLight::new(Vec3::NEG_Y, Vec3::ONE).unwrap(),));
    world.spawn((DirectionalLight::new(Vec3::Y, Vec3::ONE).unwrap(),));
    world.spawn((
        PointLight::new(Vec3::new(0.0, -1.0, 0.0), Vec3::ONE, Attenuation::NONE).unwrap(),
    ));
    world.spawn((AmbientLight::new(Vec3::splat(0.3)).unwrap(),));
    let (framebuffer, _) = frame(&world, &floor_camera(), View::LightCount);
    let grey = encode_rgb8(&framebuffer, Encoding::Linear);
    let pixels = covered(&framebuffer);
    assert!(pixels.len() > 1000);
    for (x, y) in pixels {
        let i = 3 * (y * SIZE + x) as usize;
        assert_eq!(grey[i..i + 3], [85; 3], "pixel ({x}, {y}): 1 of 3 lights");
    }
}

#[test]
fn the_shadow_mask_is_all_lit_until_shadows_exist() {
    let mut world = floor_world();
    let mut sun = DirectionalLight::new(Vec3::NEG_Y, Vec3::ONE).unwrap();
    sun.shadows = LightShadows::new(true, 0.0).unwrap();
    world.spawn((sun,));
    let (framebuffer, stats) = frame(&world, &floor_camera(), View::ShadowMask);
    let pixels = covered(&framebuffer);
    assert!(pixels.len() > 1000);
    for (x, y) in (0..SIZE).flat_map(|y| (0..SIZE).map(move |x| (x, y))) {
        let expected = if pixels.contains(&(x, y)) {
            Vec4::ONE
        } else {
            Vec4::new(0.0, 0.0, 0.0, 1.0)
        };
        assert_eq!(framebuffer.color(x, y).unwrap(), expected);
    }
    let shadow = &stats.passes[0];
    assert_eq!(
        (shadow.pass.to_string().as_str(), shadow.ran),
        ("shadow", false)
    );
    assert!(
        shadow.reason.to_string().contains("1 shadowed light"),
        "{}",
        shadow.reason
    );
}

#[test]
fn frame_stats_describe_the_frame() {
    let mut world = floor_world();
    world.spawn((
        Transform::from_translation(Vec3::new(0.0, 1.0, 0.0)),
        Mesh::new(shapes::cube(1.0).unwrap()),
        Material::default(),
    ));
    // Not drawn: no material.
    world.spawn((Transform::default(), Mesh::new(shapes::cube(1.0).unwrap())));
    let background = Vec3::new(0.1, 0.2, 0.3);
    let mut framebuffer = Framebuffer::new(SIZE, SIZE / 2).unwrap();
    let options = RenderOptions {
        background,
        ..RenderOptions::default()
    };
    let stats = render(&world, &floor_camera(), &mut framebuffer, &options);
    assert_eq!(
        (stats.width, stats.height, stats.draws),
        (SIZE, SIZE / 2, 2)
    );
    assert_eq!(stats.raster.submitted, 32 + 12);
    // Of the cube, only the top and the front face the camera (at x = 0,
    // above, in front); the floor is seen from above.
    assert_eq!(stats.raster.culled, 8);
    assert!(stats.fragments_shaded() > 0);
    let stages: Vec<&str> = stats
        .timings_ms
        .iter()
        .map(|(stage, _)| stage.name())
        .collect();
    assert_eq!(
        stages,
        [
            "gather",
            "clear",
            "shadow",
            "plan",
            "vertex",
            "raster+shade"
        ]
    );
    assert!(
        stats
            .timings_ms
            .iter()
            .all(|(_, ms)| ms.is_finite() && ms >= 0.0)
    );
    let passes: Vec<(String, bool, String)> = stats
        .passes
        .iter()
        .map(|p| (p.pass.to_string(), p.ran, p.reason.to_string()))
        .collect();
    assert_eq!(
        passes,
        [
            ("shadow", false, "no shadowed lights"),
            ("main", true, "color view")
        ]
        .map(|(name, ran, reason)| (name.to_owned(), ran, reason.to_owned()))
    );
    // The top-left corner shows the background.
    assert_eq!(framebuffer.color(0, 0).unwrap(), background.extend(1.0));
}
