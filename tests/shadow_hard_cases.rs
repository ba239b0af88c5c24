//! The shadow system's hard cases (docs/MODEL.md §8), each a small scene whose
//! shadow is known: grazing light without acne, contact shadows without
//! peter-panning, cube-map seams, degenerate light directions, lights
//! inside and casters behind lights, receivers outside the map, penumbra
//! widths against similar triangles and an analytic hard shadow.
//!
//! Most checks ask the renderer's shadow maps for the visibility of a
//! world point directly (`Renderer::shadows().visibility`), so they
//! measure the shadow itself rather than the lighting around it.

use glam::{Quat, Vec3};
use umbra::raster::Framebuffer;
use umbra::scene::hecs::{Component, Entity, World};
use umbra::scene::{
    AmbientLight, Attenuation, Camera, DirectionalLight, LightShadows, Material, MaterialParams,
    Mesh, PointLight, Projection, ShadowFlags, SpotCone, SpotLight, Transform, shapes,
};
use umbra::shade::{FrameStats, RenderOptions, Renderer, View};

/// Adds a light to a world: a case of a table of light kinds.
type AddLight = Box<dyn Fn(&mut World)>;

/// The case that adds `light`.
fn adds(light: impl Component + Copy) -> AddLight {
    Box::new(move |world: &mut World| {
        world.spawn((light,));
    })
}

fn matte() -> Material {
    Material::new(MaterialParams {
        ka: 0.2,
        kd: 0.8,
        ks: 0.0,
        diffuse: Vec3::splat(0.8),
        specular: Vec3::ONE,
        shininess: 1.0,
    })
    .unwrap()
}

fn shadows(radius: f32, soft: bool, kernel: u32) -> LightShadows {
    LightShadows::new(true, radius)
        .unwrap()
        .with_filter(soft, kernel)
        .unwrap()
}

fn hard() -> LightShadows {
    shadows(0.0, false, 1)
}

fn floor(world: &mut World, size: f32) -> Entity {
    world.spawn((
        Transform::default(),
        Mesh::new(shapes::plane(size, 4).unwrap()),
        matte(),
    ))
}

fn cube_at(world: &mut World, center: Vec3, size: f32) -> Entity {
    world.spawn((
        Transform::from_translation(center),
        Mesh::new(shapes::cube(size).unwrap()),
        matte(),
    ))
}

fn camera(eye: Vec3, target: Vec3) -> Camera {
    Camera::perspective(eye, target, 60.0, 0.05, 100.0).unwrap()
}

/// Straight down at the origin from 10 units up, `height` world units
/// across: x to the right, z down the image.
fn top_down(height: f32) -> Camera {
    let lens = Projection::Orthographic { height };
    let eye = Vec3::new(0.0, 10.0, 0.0);
    Camera::new(eye, Vec3::ZERO, Vec3::NEG_Z, lens, 0.1, 20.0).unwrap()
}

fn overview() -> Camera {
    camera(Vec3::new(0.0, 6.0, 8.0), Vec3::ZERO)
}

fn directional(direction: Vec3, settings: LightShadows) -> DirectionalLight {
    let mut light = DirectionalLight::new(direction, Vec3::ONE).unwrap();
    light.shadows = settings;
    light
}

fn point(position: Vec3, settings: LightShadows) -> PointLight {
    let mut light = PointLight::new(position, Vec3::ONE, Attenuation::NONE).unwrap();
    light.shadows = settings;
    light
}

fn spot(position: Vec3, direction: Vec3, cutoff_deg: f32, settings: LightShadows) -> SpotLight {
    let mut light = SpotLight::new(
        position,
        direction,
        Vec3::ONE,
        Attenuation::NONE,
        SpotCone::new(cutoff_deg, 1.0).unwrap(),
    )
    .unwrap();
    light.shadows = settings;
    light
}

/// Renders one frame (small) and returns the renderer holding its maps.
fn render(world: &World, camera: &Camera, view: View) -> (Renderer, Framebuffer, FrameStats) {
    let mut renderer = Renderer::default();
    let mut framebuffer = Framebuffer::new(64, 48).unwrap();
    let options = RenderOptions {
        view,
        ..RenderOptions::default()
    };
    let stats = renderer.render(world, camera, &mut framebuffer, &options);
    (renderer, framebuffer, stats)
}

fn assert_finite_image(framebuffer: &Framebuffer, what: &str) {
    for y in 0..framebuffer.height() {
        for x in 0..framebuffer.width() {
            let c = framebuffer.color(x, y).unwrap();
            assert!(c.is_finite(), "{what}: pixel ({x}, {y}) is {c}");
        }
    }
}

/// A light 5° above a plane: every plane point away from the one caster's
/// shadow is fully lit, for every filter and light kind.
#[test]
fn grazing_light_gives_no_acne() {
    let elevation = 5f32.to_radians();
    let travel = Vec3::new(elevation.cos(), -elevation.sin(), 0.0);
    let filters = [
        ("hard", hard()),
        ("pcf 5", shadows(0.0, false, 5)),
        ("pcss", shadows(0.01, true, 3)),
    ];
    for (filter, settings) in filters {
        let lights: [(&str, AddLight); 2] = [
            ("directional", adds(directional(travel, settings))),
            ("spot", adds(spot(-12.0 * travel, travel, 20.0, settings))),
        ];
        for (kind, add_light) in lights {
            let mut world = World::new();
            floor(&mut world, 10.0);
            // The caster downstream, so its shadow runs off the plane.
            cube_at(&mut world, Vec3::new(4.0, 0.25, 0.0), 0.5);
            add_light(&mut world);
            let (renderer, framebuffer, stats) = render(&world, &overview(), View::Color);
            assert_finite_image(&framebuffer, kind);
            assert_eq!(
                stats.passes[1].reason.to_string(),
                "rendered",
                "{kind} {filter}"
            );
            let maps = renderer.shadows();
            let mut worst = 1.0f32;
            for i in 0..60 {
                for j in 0..60 {
                    let p = Vec3::new(
                        -4.5 + 7.0 * i as f32 / 59.0,
                        0.0,
                        -4.5 + 9.0 * j as f32 / 59.0,
                    );
                    worst = worst.min(maps.visibility(0, p, Vec3::Y));
                }
            }
            assert_eq!(worst, 1.0, "{kind} {filter}: acne on the lit plane");
        }
    }
}

/// A unit box on a plane, lit at 45°: the shadow starts at the box's base
/// (no peter-panning) and ends where the top edge's shadow falls, at
/// x = 1.5, for the three light kinds. Measured: it starts at the base
/// itself and ends 0.36–0.38 texel short of x = 1.5; a quarter texel is
/// allowed at the base and one texel at the far edge.
#[test]
fn a_box_on_a_plane_casts_a_shadow_that_touches_its_base() {
    let travel = Vec3::new(1.0, -1.0, 0.0).normalize();
    // Positional lights 6 units up the same ray through the box's
    // top-right edge (0.5, 1): the far edge falls at x = 1.5 too.
    let at = Vec3::new(0.5, 1.0, 0.0) - 6.0 * travel;
    let far_edge = 1.5;
    let lights: [(&str, AddLight); 4] = [
        ("directional", adds(directional(travel, hard()))),
        ("spot", adds(spot(at, travel, 40.0, hard()))),
        ("point", adds(point(at, hard()))),
        // Wider than 60°: a cube map, like a point light.
        ("wide spot", adds(spot(at, travel, 80.0, hard()))),
    ];
    for (kind, add_light) in lights {
        let mut world = World::new();
        floor(&mut world, 8.0);
        cube_at(&mut world, Vec3::new(0.0, 0.5, 0.0), 1.0);
        add_light(&mut world);
        let (renderer, _, _) = render(&world, &overview(), View::Color);
        let maps = renderer.shadows();
        let map = maps.map(0).expect("the box is in reach");
        let base = Vec3::new(0.5, 0.0, 0.0);
        let t = map.texel_size(base).unwrap();
        let v = |x: f32| maps.visibility(0, Vec3::new(x, 0.0, 0.0), Vec3::Y);
        // The first x at or after `from`, in hundredths of a texel, with
        // visibility `visible`, in texels from `from` (∞ if none).
        let first = |from: f32, visible: f32| {
            (0..1000)
                .map(|i| from + i as f32 * 0.01 * t)
                .find(|&x| v(x) == visible)
                .map_or(f32::INFINITY, |x| (x - from) / t)
        };
        let start = first(0.5, 0.0);
        let end = first(far_edge - 2.0 * t, 1.0) - 2.0;
        println!(
            "{kind}: shadow from {start:.2} texels past the base to {end:+.2} texels from \
             x = {far_edge} (texel {t:.5})"
        );
        assert!(start <= 0.25, "{kind}: peter-panning of {start} texels");
        assert!(end.abs() <= 1.0, "{kind}: shadow ends {end} texels off");
        assert_eq!(v(-0.5 - 0.25 * t), 1.0, "{kind}: lit side");
    }
}

/// A point light in a room, with a caster in each of the six axis
/// directions and one straddling the seam between the +x and +z faces:
/// each casts a shadow, the seam shadow is continuous, none is doubled.
#[test]
fn point_light_shadows_cover_all_six_faces_and_their_seams() {
    let mut world = World::new();
    let light = Vec3::new(0.0, 0.0, 0.0);
    // The room: a big cube around the light (receives; casts too).
    cube_at(&mut world, light, 12.0);
    let axes = [
        Vec3::X,
        Vec3::NEG_X,
        Vec3::Y,
        Vec3::NEG_Y,
        Vec3::Z,
        Vec3::NEG_Z,
    ];
    for axis in axes {
        world.spawn((
            Transform::from_translation(light + 2.0 * axis),
            Mesh::new(shapes::sphere(0.4, 24).unwrap()),
            matte(),
        ));
    }
    let seam = Vec3::new(1.0, 0.3, 1.0).normalize();
    world.spawn((
        Transform::from_translation(light + 2.0 * seam),
        Mesh::new(shapes::sphere(0.4, 24).unwrap()),
        matte(),
    ));
    world.spawn((point(light, hard()),));
    let (renderer, framebuffer, stats) = render(
        &world,
        &camera(Vec3::new(0.5, 0.5, 3.0), Vec3::ZERO),
        View::Color,
    );
    assert_finite_image(&framebuffer, "room");
    assert_eq!(stats.passes[1].reason.to_string(), "rendered");
    let maps = renderer.shadows();
    // A receiver point on a shell of radius 5 in direction d.
    let v = |d: Vec3| {
        let d = d.normalize();
        maps.visibility(0, light + 5.0 * d, -d)
    };
    // The spheres subtend asin(0.4 / 2) ≈ 11.5°: inside 8° shadowed,
    // beyond 15° lit.
    for axis in axes {
        assert_eq!(v(axis), 0.0, "no shadow behind the caster at {axis}");
        let side = axis.any_orthonormal_vector();
        for (angle_deg, expected) in [(8.0f32, 0.0), (15.0, 1.0)] {
            for k in 0..8 {
                let around = Quat::from_axis_angle(axis, k as f32 * std::f32::consts::FRAC_PI_4);
                let off = Quat::from_axis_angle(around * side, angle_deg.to_radians());
                assert_eq!(
                    v(off * axis),
                    expected,
                    "{axis}, {angle_deg}° off, step {k}"
                );
            }
        }
    }
    // Across the seam (x = z) in fine steps, rotating horizontally: one
    // continuous shadow, lit on both sides.
    let across = seam.cross(Vec3::Y).normalize();
    let turn = |angle_deg: f32| {
        Quat::from_axis_angle(across.cross(seam).normalize(), angle_deg.to_radians()) * seam
    };
    for step in -40..=40 {
        let angle_deg = step as f32 * 0.2; // ±8°
        assert_eq!(
            v(turn(angle_deg)),
            0.0,
            "crack at {angle_deg}° across the seam"
        );
    }
    for angle_deg in [15.0f32, -15.0] {
        assert_eq!(
            v(turn(angle_deg)),
            1.0,
            "double shadow {angle_deg}° beside the seam"
        );
    }
}

/// Directional lights along the degenerate directions: parallel to the
/// receiver, straight down, and along the camera's up vector (light going
/// up). No NaN, no panic, and the straight-down shadow is under the box.
#[test]
fn degenerate_directional_directions_are_defined() {
    let cases = [
        ("parallel to the floor", Vec3::X),
        ("straight down", Vec3::NEG_Y),
        ("the camera's up vector", Vec3::Y),
    ];
    for (what, direction) in cases {
        for filter in [hard(), shadows(0.0, false, 3), shadows(0.05, true, 3)] {
            let mut world = World::new();
            floor(&mut world, 8.0);
            cube_at(&mut world, Vec3::new(0.0, 1.5, 0.0), 1.0);
            world.spawn((directional(direction, filter),));
            world.spawn((AmbientLight::new(Vec3::splat(0.2)).unwrap(),));
            for view in [View::Color, View::ShadowMask] {
                let (renderer, framebuffer, _) = render(&world, &overview(), view);
                assert_finite_image(&framebuffer, what);
                let maps = renderer.shadows();
                for p in [
                    Vec3::ZERO,
                    Vec3::new(3.0, 0.0, 1.0),
                    Vec3::new(0.0, 1.0, 0.0),
                ] {
                    let v = maps.visibility(0, p, Vec3::Y);
                    assert!((0.0..=1.0).contains(&v), "{what}: {v} at {p}");
                }
                if direction == Vec3::NEG_Y {
                    assert_eq!(maps.visibility(0, Vec3::ZERO, Vec3::Y), 0.0, "{what}");
                    assert_eq!(maps.visibility(0, Vec3::new(3.0, 0.0, 0.0), Vec3::Y), 1.0);
                }
            }
        }
    }
}

/// A light inside a closed caster: nothing outside is lit by it. A caster
/// behind a light: no shadow in front. Points outside every map, and NaN
/// points, are lit.
#[test]
fn lights_inside_casters_casters_behind_lights_and_points_outside_maps() {
    let inside = Vec3::new(0.0, 1.0, 0.0);
    let boxed: [(&str, AddLight); 2] = [
        ("point", adds(point(inside, hard()))),
        ("spot", adds(spot(inside, Vec3::NEG_Y, 50.0, hard()))),
    ];
    for (kind, add_light) in boxed {
        let mut world = World::new();
        floor(&mut world, 8.0);
        cube_at(&mut world, inside, 0.6);
        add_light(&mut world);
        let (renderer, framebuffer, _) = render(&world, &overview(), View::Color);
        assert_finite_image(&framebuffer, kind);
        let maps = renderer.shadows();
        assert_eq!(
            maps.visibility(0, Vec3::new(0.3, 0.0, 0.2), Vec3::Y),
            0.0,
            "{kind} inside"
        );
    }
    // Casters above (behind) a spot pointing down, and above a point
    // light: the floor stays lit.
    let behind: [(&str, AddLight); 2] = [
        ("spot", adds(spot(inside, Vec3::NEG_Y, 50.0, hard()))),
        ("point", adds(point(inside, hard()))),
    ];
    for (kind, add_light) in behind {
        let mut world = World::new();
        floor(&mut world, 8.0);
        cube_at(&mut world, inside + Vec3::new(0.0, 1.0, 0.0), 0.6);
        add_light(&mut world);
        let (renderer, _, _) = render(&world, &overview(), View::Color);
        let maps = renderer.shadows();
        for x in [-0.5f32, 0.0, 0.5] {
            let v = maps.visibility(0, Vec3::new(x, 0.0, 0.0), Vec3::Y);
            assert_eq!(v, 1.0, "{kind}: shadow from a caster behind the light");
        }
    }
    // Outside the maps: far beyond a directional map's fitted rectangle,
    // behind a spot, NaN.
    let mut world = World::new();
    floor(&mut world, 8.0);
    cube_at(&mut world, Vec3::new(0.0, 0.5, 0.0), 1.0);
    world.spawn((directional(Vec3::new(0.3, -1.0, 0.2), hard()),));
    world.spawn((spot(Vec3::new(0.0, 4.0, 0.0), Vec3::NEG_Y, 30.0, hard()),));
    let (renderer, _, stats) = render(&world, &overview(), View::Color);
    assert_eq!(
        (
            stats.passes[1].reason.to_string().as_str(),
            stats.passes[2].reason.to_string().as_str()
        ),
        ("rendered", "rendered")
    );
    let maps = renderer.shadows();
    for slot in 0..2 {
        for (p, n) in [
            (Vec3::new(500.0, 0.0, -300.0), Vec3::Y),
            (Vec3::new(0.0, 50.0, 0.0), Vec3::Y),
            (Vec3::NAN, Vec3::Y),
            (Vec3::ZERO, Vec3::NAN),
            (Vec3::new(0.0, 4.0, 0.0), Vec3::ZERO),
        ] {
            let v = maps.visibility(slot, p, n);
            assert!((0.0..=1.0).contains(&v), "slot {slot}: {v} at {p}");
            if !p.is_finite() || p.x == 500.0 || p.y == 50.0 {
                assert_eq!(v, 1.0, "slot {slot}: outside the map at {p}");
            }
        }
    }
    assert_eq!(maps.visibility(7, Vec3::ZERO, Vec3::Y), 1.0, "no such slot");
}

/// The 10 %–90 % width of a soft shadow edge on the floor (along x at
/// z = 0, around x = 0).
fn edge_width(renderer: &Renderer) -> f32 {
    let maps = renderer.shadows();
    let samples: Vec<(f32, f32)> = (0..=1000)
        .map(|i| {
            let x = -0.5 + i as f32 * 0.001;
            (x, maps.visibility(0, Vec3::new(x, 0.0, 0.0), Vec3::Y))
        })
        .collect();
    let crossing = |level: f32| {
        samples
            .iter()
            .find(|(_, v)| *v >= level)
            .map(|(x, _)| *x)
            .expect("the edge is lit somewhere")
    };
    crossing(0.9) - crossing(0.1)
}

/// A point light of radius R at height H right above the straight edge of
/// an occluder at height h (covering x < 0): the penumbra on the floor is
/// `w = 2R · (d_receiver − d_blocker) / d_blocker = 2R · h / (H − h)` wide,
/// and a sphere light's 10–90 % width is 0.687 w, which the PCSS box of
/// `PCSS_BOX_FRACTION · w` is made to have. Measured against that for
/// growing gaps and radii: see the figures printed; 15 % is allowed.
#[test]
fn penumbra_width_follows_similar_triangles() {
    let height = 4.0;
    let measure = |radius: f32, gap: f32| {
        let mut world = World::new();
        floor(&mut world, 8.0);
        world.spawn((
            Transform::from_translation(Vec3::new(-2.0, gap, 0.0)),
            Mesh::new(shapes::plane(4.0, 1).unwrap()),
            matte(),
            ShadowFlags {
                casts: true,
                receives: false,
            },
        ));
        world.spawn((point(Vec3::new(0.0, height, 0.0), shadows(radius, true, 3)),));
        let (renderer, _, _) = render(&world, &overview(), View::Color);
        let measured = edge_width(&renderer);
        let expected = 0.687 * 2.0 * radius * gap / (height - gap);
        (measured, expected)
    };
    let mut report = Vec::new();
    for (radius, gap) in [(0.3, 0.5), (0.3, 1.0), (0.3, 1.5), (0.15, 1.0), (0.45, 1.0)] {
        let (measured, expected) = measure(radius, gap);
        report.push(format!(
            "R={radius} h={gap}: measured {measured:.4}, formula {expected:.4}"
        ));
        assert!(
            (measured / expected - 1.0).abs() < 0.15,
            "R={radius} h={gap}: measured {measured}, expected {expected}\n{}",
            report.join("\n")
        );
    }
    println!("{}", report.join("\n"));
}

/// A point light at height H above a square occluder of side a at height
/// h, parallel to the floor: the hard shadow is the square scaled by
/// H / (H − h). Rendered top-down in the shadow-mask view, each edge
/// falls on the pixel nearest to that: measured 0.33 px off on both sides,
/// so half a pixel (no pixel wrong) is allowed.
#[test]
fn a_square_occluder_casts_the_analytic_hard_shadow() {
    let (height, gap, side) = (4.0f32, 1.0f32, 1.0f32);
    let mut world = World::new();
    floor(&mut world, 8.0);
    world.spawn((
        Transform::from_translation(Vec3::new(0.0, gap, 0.0)),
        Mesh::new(shapes::plane(side, 1).unwrap()),
        matte(),
    ));
    world.spawn((point(Vec3::new(0.0, height, 0.0), hard()),));
    let size = 160u32;
    let extent = 4.0f32; // world units across the image
    let overhead = top_down(extent);
    let mut renderer = Renderer::default();
    let mut framebuffer = Framebuffer::new(size, size).unwrap();
    let options = RenderOptions {
        view: View::ShadowMask,
        ..RenderOptions::default()
    };
    renderer.render(&world, &overhead, &mut framebuffer, &options);
    let pixel = extent / size as f32;
    let half_shadow = 0.5 * side * height / (height - gap);
    let row = size / 2;
    let lit = |x: u32| framebuffer.color(x, row).unwrap().x > 0.5;
    // From the occluder's right edge outward: the first lit pixel centre.
    let start = (size as f32 / 2.0 + 0.5 * side / pixel) as u32 + 1;
    let first_lit = (start..size).find(|&x| lit(x)).expect("lit floor");
    let edge_px = first_lit as f32 - size as f32 / 2.0; // pixel-centre units, ±0.5
    let expected_px = half_shadow / pixel;
    let error = (edge_px - expected_px).abs();
    println!(
        "analytic shadow edge: measured {edge_px} px, expected {expected_px} px, error {error} px"
    );
    assert!(
        error <= 0.5,
        "edge at {edge_px} px, expected {expected_px} px"
    );
    // And leftwards.
    let start = (size as f32 / 2.0 - 0.5 * side / pixel) as u32 - 1;
    let first_lit = (0..start).rev().find(|&x| lit(x)).expect("lit floor");
    let edge_px = size as f32 / 2.0 - (first_lit as f32 + 1.0);
    assert!(
        (edge_px - expected_px).abs() <= 0.5,
        "left edge at {edge_px} px, expected {expected_px}"
    );
}

/// Flat and Gouraud shading take shadows at the vertices (as Phong does
/// per pixel); an entity that does not receive shadows shows none.
#[test]
fn every_shading_mode_takes_shadows_and_receives_false_opts_out() {
    use umbra::scene::Shading;
    // The sun at 45°: the cube (x in ±0.75, y from 0.75 to 2.25) shadows
    // the floor over x from 0 to 3, z in ±0.75.
    let build = |receives: bool| {
        let mut world = World::new();
        world.spawn((
            Transform::default(),
            Mesh::new(shapes::plane(8.0, 16).unwrap()),
            matte(),
            ShadowFlags {
                casts: true,
                receives,
            },
        ));
        cube_at(&mut world, Vec3::new(0.0, 1.5, 0.0), 1.5);
        world.spawn((directional(Vec3::new(1.0, -1.0, 0.0), hard()),));
        world
    };
    let overhead = top_down(8.0);
    for shading in Shading::ALL {
        for receives in [true, false] {
            let mut framebuffer = Framebuffer::new(64, 64).unwrap();
            let options = RenderOptions {
                shading: Some(shading),
                ..RenderOptions::default()
            };
            Renderer::default().render(&build(receives), &overhead, &mut framebuffer, &options);
            // 8 pixels per unit, x to the right, z down: (x, z) = (2, 0) is
            // in the shadow, (2, 2) is not.
            let shadowed = framebuffer.color(48, 32).unwrap();
            let lit = framebuffer.color(48, 48).unwrap();
            if receives {
                assert!(
                    shadowed.x < 0.5 * lit.x,
                    "{shading:?}: no shadow ({shadowed} vs {lit})"
                );
            } else {
                assert_eq!(shadowed, lit, "{shading:?}: receives = false");
            }
        }
    }
}
