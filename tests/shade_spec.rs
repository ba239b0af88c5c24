//! The renderer against two promises of docs/MODEL.md: lighting happens in world
//! space (§1), and flat shading fills a triangle with the mean of its lit
//! vertices (§7, with the worked example).

use glam::{DVec3, DVec4, Mat4, Vec3};
use umbra::raster::{Framebuffer, Interpolation};
use umbra::scene::hecs::World;
use umbra::scene::{
    Attenuation, Camera, DirectionalLight, Encoding, Material, MaterialParams, Mesh, MeshData,
    PointLight, Shading, Transform, shapes,
};
use umbra::shade::{RenderOptions, encode_rgb8, render};

fn diffuse_only(diffuse: Vec3) -> Material {
    Material::new(MaterialParams {
        ka: 0.0,
        kd: 1.0,
        ks: 0.0,
        diffuse,
        specular: Vec3::ONE,
        shininess: 1.0,
    })
    .unwrap()
}

const C1: f64 = 1.0;
const C2: f64 = 3.0;
const LIGHT: DVec3 = DVec3::new(0.3, 0.4, -1.0);
const EYE: DVec3 = DVec3::new(0.0, 1.0, 2.0);
const TARGET: DVec3 = DVec3::new(0.0, 0.0, -4.0);
const FOV_Y_DEG: f64 = 100.0;
const WIDTH: u32 = 200;
const HEIGHT: u32 = 150;

/// The diffuse light of the point light on the floor (N = +y, k_d = 1,
/// O_d = 1, I_0 = 1) at `p`, with distances and angles measured in
/// whatever space `p`, `light` and `normal` are given in.
fn diffuse(p: DVec3, light: DVec3, normal: DVec3) -> f64 {
    let r = (light - p).length();
    let to_light = (light - p) / r;
    normal.dot(to_light).max(0.0) / (C1 + C2 * r)
}

/// A large floor seen at a grazing angle through a wide lens, lit by a
/// strongly attenuated point light close to it. Each pixel is compared
/// with docs/MODEL.md §6 evaluated at the exact world point the pixel shows, and
/// with the same formula evaluated on normalized-device coordinates (the
/// light, the point and the floor's normal all projected): the renderer
/// must match the first and not the second. With affine interpolation of
/// the world position (docs/MODEL.md §7's screen-space weights) it must not match
/// either, on triangles this large.
#[test]
fn lighting_uses_world_space_not_screen_space() {
    let mut world = World::new();
    world.spawn((
        Transform::default(),
        Mesh::new(shapes::plane(40.0, 1).unwrap()),
        diffuse_only(Vec3::ONE),
        Shading::Phong,
    ));
    world.spawn((PointLight::new(
        LIGHT.as_vec3(),
        Vec3::ONE,
        Attenuation::new(C1 as f32, C2 as f32).unwrap(),
    )
    .unwrap(),));
    let camera = Camera::perspective(
        EYE.as_vec3(),
        TARGET.as_vec3(),
        FOV_Y_DEG as f32,
        0.05,
        200.0,
    )
    .unwrap();
    let view_projection: Mat4 = camera.view_projection(WIDTH as f32 / HEIGHT as f32);
    let to_ndc = |p: DVec3| {
        let clip = view_projection.as_dmat4() * DVec4::from((p, 1.0));
        clip.truncate() / clip.w
    };

    let render_with = |interpolation| {
        let mut framebuffer = Framebuffer::new(WIDTH, HEIGHT).unwrap();
        let options = RenderOptions {
            interpolation,
            ..RenderOptions::default()
        };
        render(&world, &camera, &mut framebuffer, &options);
        framebuffer
    };
    let perspective = render_with(Interpolation::Perspective);
    let affine = render_with(Interpolation::Affine);

    let forward = (TARGET - EYE).normalize();
    let right = forward.cross(DVec3::Y).normalize();
    let up = right.cross(forward);
    let tan_half = (0.5 * FOV_Y_DEG.to_radians()).tan();
    let aspect = f64::from(WIDTH) / f64::from(HEIGHT);
    let (mut worst_world, mut worst_affine) = (0.0f64, 0.0f64);
    let (mut samples, mut unlike_ndc) = (0, 0);
    let mut floor_pixels = 0;
    for j in (0..HEIGHT).step_by(3) {
        for i in (0..WIDTH).step_by(3) {
            let x = 2.0 * (f64::from(i) + 0.5) / f64::from(WIDTH) - 1.0;
            let y = 1.0 - 2.0 * (f64::from(j) + 0.5) / f64::from(HEIGHT);
            let dir = forward + right * (x * tan_half * aspect) + up * (y * tan_half);
            if dir.y >= -1e-3 {
                continue; // above the horizon
            }
            let p = EYE + dir * (-EYE.y / dir.y);
            if p.x.abs() > 19.0 || p.z.abs() > 19.0 {
                continue; // past the floor's edge
            }
            let expected_world = diffuse(p, LIGHT, DVec3::Y);
            // The floor's normal in NDC, from two projected tangents,
            // oriented towards the light: the best an NDC-space lighting
            // could do.
            let (p_ndc, light_ndc) = (to_ndc(p), to_ndc(LIGHT));
            let tangent_x = to_ndc(p + DVec3::X * 1e-3) - p_ndc;
            let tangent_z = to_ndc(p + DVec3::Z * 1e-3) - p_ndc;
            let mut normal_ndc = tangent_x.cross(tangent_z).normalize();
            if normal_ndc.dot(light_ndc - p_ndc) < 0.0 {
                normal_ndc = -normal_ndc;
            }
            let expected_ndc = diffuse(p_ndc, light_ndc, normal_ndc);

            let got = f64::from(perspective.color(i, j).unwrap().x);
            let got_affine = f64::from(affine.color(i, j).unwrap().x);
            floor_pixels += 1;
            worst_world = worst_world.max((got - expected_world).abs());
            worst_affine = worst_affine.max((got_affine - expected_world).abs());
            // Only where the light is not negligible, so that a difference
            // means something.
            if expected_world > 0.02 {
                samples += 1;
                unlike_ndc += usize::from((got - expected_ndc).abs() > 0.25 * expected_world);
            }
        }
    }
    eprintln!(
        "world space: max error {worst_world:.2e} over {floor_pixels} pixels; {unlike_ndc} of \
         the {samples} with light > 0.02 differ from the NDC-space value by more than 25 %; \
         affine interpolation: max error {worst_affine:.3}"
    );
    assert!(
        floor_pixels > 1500,
        "only {floor_pixels} pixels on the floor"
    );
    assert!(samples > 300, "only {samples} lit pixels");
    // Measured 7.0e-5; 3× margin.
    assert!(worst_world < 2e-4, "world-space error {worst_world}");
    assert!(
        unlike_ndc * 10 > samples * 9,
        "only {unlike_ndc} of {samples} pixels tell world from NDC space"
    );
    assert!(worst_affine > 0.05, "affine error only {worst_affine}");
}

/// docs/MODEL.md §7's example through the whole renderer: a triangle whose vertices
/// light to [240, 24, 24], [200, 20, 20] and [160, 16, 16] (linear, /255)
/// is filled with [200, 20, 20], written out linearly.
///
/// O_d = (1, 0.1, 0.1), k_d = 1, a directional light along −z and vertex
/// normals tilted so that `N · L` is 240/255, 200/255 and 160/255.
#[test]
fn flat_shading_fills_with_the_mean_of_the_lit_vertices() {
    let normal = |c: f32| Vec3::new((1.0 - c * c).sqrt(), 0.0, c);
    let mesh = MeshData::new(
        vec![
            Vec3::new(-1.0, -1.0, 0.0),
            Vec3::new(1.0, -1.0, 0.0),
            Vec3::new(0.0, 1.0, 0.0),
        ],
        Some([240.0, 200.0, 160.0].map(|c| normal(c / 255.0)).to_vec()),
        None,
        vec![[0, 1, 2]],
    )
    .unwrap();
    let mut world = World::new();
    world.spawn((
        Transform::default(),
        Mesh::new(mesh),
        diffuse_only(Vec3::new(1.0, 0.1, 0.1)),
        Shading::Flat,
    ));
    world.spawn((DirectionalLight::new(Vec3::NEG_Z, Vec3::ONE).unwrap(),));
    let camera =
        Camera::orthographic(Vec3::new(0.0, 0.0, 3.0), Vec3::ZERO, 2.5, 0.1, 10.0).unwrap();
    let mut framebuffer = Framebuffer::new(48, 48).unwrap();
    let options = RenderOptions {
        background: Vec3::ZERO,
        ..RenderOptions::default()
    };
    let stats = render(&world, &camera, &mut framebuffer, &options);
    let rgb = encode_rgb8(&framebuffer, Encoding::Linear);
    let covered: Vec<&[u8]> = rgb.chunks_exact(3).filter(|p| *p != [0, 0, 0]).collect();
    assert!(covered.len() > 500);
    assert_eq!(covered.len() as u64, stats.fragments_shaded());
    for pixel in covered {
        assert_eq!(pixel, [200, 20, 20]);
    }
}
