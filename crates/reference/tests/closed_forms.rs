//! The reference against closed forms: a plane and a sphere under each
//! light kind (docs/MODEL.md §4, §6.1 evaluated here on the exact surface
//! from the camera's own matrices), the hard shadow of a square by
//! similar triangles, and the same image for any thread count, whole or
//! row by row.

use std::sync::atomic::{AtomicBool, AtomicUsize};

use glam::{DMat4, DVec3, DVec4, Vec3};
use umbra_reference::{
    Geometry, ReferenceImage, ReferenceOptions, ReferenceScene, ShadowMode, progressive_rows,
    render, render_rows,
};
use umbra_scene::hecs::World;
use umbra_scene::{
    AmbientLight, Attenuation, Camera, DirectionalLight, LightShadows, Material, MaterialParams,
    Mesh, PointLight, ShadowFlags, Shape, SpotCone, SpotLight, Transform, shapes,
};

const AMBIENT: f64 = 0.1;
const KA: f64 = 0.2;
const KD: f64 = 0.5;
const KS: f64 = 0.3;
const SHININESS: f64 = 10.0;
const DIFFUSE: [f64; 3] = [0.8, 0.6, 0.4];

fn material() -> Material {
    Material::new(MaterialParams {
        ka: KA as f32,
        kd: KD as f32,
        ks: KS as f32,
        diffuse: Vec3::new(0.8, 0.6, 0.4),
        specular: Vec3::ONE,
        shininess: SHININESS as f32,
    })
    .unwrap()
}

/// The lights of the tests, as the model describes them.
#[derive(Clone, Copy)]
enum Lamp {
    Sun(DVec3),
    Point(DVec3, f64, f64),
    Spot(DVec3, DVec3, f64, f64),
}

impl Lamp {
    fn spawn(self, world: &mut World, shadows: LightShadows) {
        let v = |d: DVec3| d.as_vec3();
        match self {
            Lamp::Sun(direction) => {
                let mut light = DirectionalLight::new(v(direction), Vec3::splat(0.9)).unwrap();
                light.shadows = shadows;
                world.spawn((light,));
            }
            Lamp::Point(position, c1, c2) => {
                let attenuation = Attenuation::new(c1 as f32, c2 as f32).unwrap();
                let mut light =
                    PointLight::new(v(position), Vec3::splat(1.2), attenuation).unwrap();
                light.shadows = shadows;
                world.spawn((light,));
            }
            Lamp::Spot(position, axis, cutoff_deg, exponent) => {
                let attenuation = Attenuation::new(1.0, 0.1).unwrap();
                let cone = SpotCone::new(cutoff_deg as f32, exponent as f32).unwrap();
                let mut light =
                    SpotLight::new(v(position), v(axis), Vec3::splat(1.5), attenuation, cone)
                        .unwrap();
                light.shadows = shadows;
                world.spawn((light,));
            }
        }
    }

    /// docs/MODEL.md §4.1–4.3 at `x`: the unit direction to the light and
    /// the intensity arriving, `None` outside a spot's cone.
    fn arriving(self, x: DVec3) -> Option<(DVec3, f64)> {
        match self {
            Lamp::Sun(direction) => Some((-direction.normalize(), 0.9)),
            Lamp::Point(p, c1, c2) => {
                let r = (p - x).length();
                Some(((p - x) / r, 1.2 / (c1 + c2 * r)))
            }
            Lamp::Spot(p, axis, cutoff_deg, exponent) => {
                let r = (p - x).length();
                let l = (p - x) / r;
                let cos = -axis.normalize().dot(l);
                (cos >= cutoff_deg.to_radians().cos())
                    .then(|| (l, 1.5 / (1.0 + 0.1 * r) * cos.powf(exponent)))
            }
        }
    }
}

/// docs/MODEL.md §6.1 for one light at `x` with unit normal `n`, seen
/// from `eye`, with visibility 1.
fn formula(lamp: Lamp, x: DVec3, n: DVec3, eye: DVec3) -> DVec3 {
    let od = DVec3::from(DIFFUSE);
    let mut c = od * KA * AMBIENT;
    if let Some((l, intensity)) = lamp.arriving(x) {
        let d = n.dot(l);
        if d > 0.0 {
            let a = (eye - x).normalize();
            let r = 2.0 * d * n - l;
            c += od * KD * intensity * d.min(1.0)
                + DVec3::ONE * KS * intensity * r.dot(a).clamp(0.0, 1.0).powf(SHININESS);
        }
    }
    c
}

/// The camera's ray through the centre of pixel (`i`, `j`), found from
/// its view-projection matrix (reversed-Z: depth 1 at the near plane).
fn pixel_ray(camera: &Camera, (w, h): (u32, u32), i: u32, j: u32) -> (DVec3, DVec3) {
    let inverse: DMat4 = camera
        .view_projection(w as f32 / h as f32)
        .as_dmat4()
        .inverse();
    let x = 2.0 * (i as f64 + 0.5) / w as f64 - 1.0;
    let y = 1.0 - 2.0 * (j as f64 + 0.5) / h as f64;
    let point = |depth: f64| {
        let p = inverse * DVec4::new(x, y, depth, 1.0);
        p.truncate() / p.w
    };
    let (near, far) = (point(1.0), point(0.5));
    (near, (far - near).normalize())
}

fn reference(
    world: &World,
    camera: &Camera,
    size: (u32, u32),
    shadows: ShadowMode,
) -> ReferenceImage {
    traced(world, camera, size, shadows, Geometry::Mesh)
}

fn traced(
    world: &World,
    camera: &Camera,
    size: (u32, u32),
    shadows: ShadowMode,
    geometry: Geometry,
) -> ReferenceImage {
    let scene = ReferenceScene::new(world, camera, size, Vec3::ZERO, shadows, geometry);
    render(&scene, &ReferenceOptions::default(), &AtomicUsize::new(0))
}

fn lamps() -> [Lamp; 3] {
    [
        Lamp::Sun(DVec3::new(0.3, -1.0, 0.4)),
        Lamp::Point(DVec3::new(1.0, 2.0, 0.5), 1.0, 0.3),
        Lamp::Spot(
            DVec3::new(-0.5, 3.0, 0.5),
            DVec3::new(0.2, -1.0, -0.1),
            35.0,
            4.0,
        ),
    ]
}

/// On a plane the reference's hit points and normal are exact: every
/// pixel matches the formula to rounding, for each light kind.
#[test]
fn a_plane_under_each_light_kind_is_lit_as_the_formula_says() {
    let size = (64, 48);
    let camera =
        Camera::perspective(Vec3::new(0.0, 3.0, 4.0), Vec3::ZERO, 50.0, 0.1, 100.0).unwrap();
    for lamp in lamps() {
        let mut world = World::new();
        world.spawn((AmbientLight::new(Vec3::splat(AMBIENT as f32)).unwrap(),));
        lamp.spawn(&mut world, LightShadows::default());
        let plane = Mesh::new(shapes::plane(40.0, 4).unwrap());
        world.spawn((Transform::default(), plane, material()));
        let image = reference(&world, &camera, size, ShadowMode::Scene);
        let mut worst = 0.0f64;
        for j in 0..size.1 {
            for i in 0..size.0 {
                let (o, d) = pixel_ray(&camera, size, i, j);
                let got = DVec3::from(image.linear(i, j).unwrap());
                let expected = if d.y < 0.0 && (o - d * (o.y / d.y)).abs().max_element() < 20.0 {
                    formula(lamp, o - d * (o.y / d.y), DVec3::Y, camera.eye().as_dvec3())
                } else {
                    DVec3::ZERO
                };
                worst = worst.max((got - expected).abs().max_element());
            }
        }
        // f32 inputs (the material, the light, the camera) carry 1e-7
        // relative; the plane's own hit points are exact.
        assert!(worst < 2e-6, "worst difference {worst}");
    }
}

/// On a finely tessellated sphere, pixels away from the silhouette and
/// the terminator match the formula on the exact sphere within what the
/// tessellation (chords for arcs, interpolated normals) leaves.
#[test]
fn a_sphere_under_each_light_kind_is_lit_as_the_formula_says() {
    let size = (48, 48);
    let camera =
        Camera::perspective(Vec3::new(0.0, 0.5, 4.0), Vec3::ZERO, 35.0, 0.1, 100.0).unwrap();
    for lamp in lamps() {
        let mut world = World::new();
        world.spawn((AmbientLight::new(Vec3::splat(AMBIENT as f32)).unwrap(),));
        lamp.spawn(&mut world, LightShadows::default());
        let sphere = Mesh::new(shapes::sphere(1.0, 512).unwrap());
        world.spawn((Transform::default(), sphere, material()));
        let image = reference(&world, &camera, size, ShadowMode::Scene);
        let (mut worst, mut compared) = (0.0f64, 0);
        for j in 0..size.1 {
            for i in 0..size.0 {
                let (o, d) = pixel_ray(&camera, size, i, j);
                // The exact unit sphere.
                let b = o.dot(d);
                let disc = b * b - (o.length_squared() - 1.0);
                if disc <= 0.0 {
                    continue;
                }
                let x = o + d * (-b - disc.sqrt());
                let n = x;
                let eye = camera.eye().as_dvec3();
                let facing = n.dot((eye - x).normalize()) > 0.3;
                let terminator = lamp.arriving(x).is_some_and(|(l, _)| n.dot(l).abs() < 0.02);
                if !facing || terminator || lamp.arriving(x).is_none() {
                    continue;
                }
                let got = DVec3::from(image.linear(i, j).unwrap());
                let expected = formula(lamp, x, n, eye);
                worst = worst.max((got - expected).abs().max_element());
                compared += 1;
            }
        }
        assert!(compared > 500, "{compared} pixels compared");
        // 512 segments: 0.7° between vertices, the normal off by at most
        // about 1e-4 rad, the point by 2e-5.
        assert!(worst < 2e-3, "worst difference {worst}");
    }
}

/// In analytic mode a coarse sphere (6 segments) and a placed torus are
/// their exact surfaces: every pixel whose ray meets the surface — found
/// here independently, by marching the implicit function and bisecting
/// its sign change — is lit as the formula says at that point with the
/// surface's own normal, silhouettes and terminators included, and every
/// other pixel is background.
#[test]
fn exact_shapes_are_lit_as_the_formula_says_at_every_pixel() {
    let size = (48, 48);
    let camera =
        Camera::perspective(Vec3::new(0.0, 1.5, 4.0), Vec3::ZERO, 40.0, 0.1, 100.0).unwrap();
    let sphere = Shape::Sphere {
        radius: 1.0,
        segments: 6,
    };
    let torus = Shape::Torus {
        major_radius: 1.0,
        minor_radius: 0.35,
        segments: 6,
        sides: 3,
    };
    let placement = Transform::from_translation(Vec3::new(0.2, -0.1, 0.0))
        .with_rotation_deg(Vec3::new(34.0, 0.0, 0.0))
        .with_scale(Vec3::new(1.2, 0.8, 1.0));
    for (shape, transform) in [(sphere, Transform::default()), (torus, placement)] {
        let model = transform.matrix().as_dmat4();
        let to_local = model.inverse();
        // The implicit function in world space: negative inside.
        let implicit = |x: DVec3| {
            let p = to_local.transform_point3(x);
            match shape {
                Shape::Sphere { radius, .. } => p.length() - f64::from(radius),
                Shape::Torus {
                    major_radius,
                    minor_radius,
                    ..
                } => {
                    let rho = (p.x * p.x + p.z * p.z).sqrt() - f64::from(major_radius);
                    (rho * rho + p.y * p.y).sqrt() - f64::from(minor_radius)
                }
                _ => unreachable!(),
            }
        };
        let gradient = |x: DVec3| {
            let h = 1e-7;
            DVec3::new(
                implicit(x + DVec3::X * h) - implicit(x - DVec3::X * h),
                implicit(x + DVec3::Y * h) - implicit(x - DVec3::Y * h),
                implicit(x + DVec3::Z * h) - implicit(x - DVec3::Z * h),
            )
            .normalize()
        };
        for lamp in lamps() {
            let mut world = World::new();
            world.spawn((AmbientLight::new(Vec3::splat(AMBIENT as f32)).unwrap(),));
            lamp.spawn(&mut world, LightShadows::default());
            world.spawn((
                transform,
                Mesh::new(shape.mesh().unwrap()),
                material(),
                shape,
            ));
            let image = traced(&world, &camera, size, ShadowMode::Scene, Geometry::Analytic);
            let (mut worst, mut hits) = (0.0f64, 0);
            for j in 0..size.1 {
                for i in 0..size.0 {
                    let (o, d) = pixel_ray(&camera, size, i, j);
                    let got = DVec3::from(image.linear(i, j).unwrap());
                    // March in steps far below the surface's features over
                    // the depths the shapes span (2 to 7 from the near
                    // plane), then bisect the first sign change.
                    let step = 1e-3;
                    let hit = (2_000..7_000).find_map(|k| {
                        let (a, b) = (k as f64 * step, (k + 1) as f64 * step);
                        (implicit(o + d * a) > 0.0 && implicit(o + d * b) <= 0.0).then_some((a, b))
                    });
                    let expected = match hit {
                        None => DVec3::ZERO,
                        Some((mut a, mut b)) => {
                            for _ in 0..60 {
                                let m = 0.5 * (a + b);
                                if implicit(o + d * m) > 0.0 {
                                    a = m
                                } else {
                                    b = m
                                }
                            }
                            hits += 1;
                            let x = o + d * a;
                            formula(lamp, x, gradient(x), camera.eye().as_dvec3())
                        }
                    };
                    worst = worst.max((got - expected).abs().max_element());
                }
            }
            assert!(hits > 300, "{shape:?}: {hits} pixels on the surface");
            // The gradient by differences carries about 1e-7; the rest is
            // f32 input rounding.
            assert!(worst < 1e-5, "{shape:?}: worst difference {worst}");
        }
    }
}

/// A square of side 1 at height 2 under a point light at height 4 casts,
/// by similar triangles, a square shadow of side 2 on the floor: every
/// floor pixel more than a pixel inside its edge keeps the ambient term
/// alone, every one more than a pixel outside is lit, and along the
/// middle row the edge falls within a pixel of x = ±1.
#[test]
fn a_square_casts_the_shadow_similar_triangles_give() {
    let size = (240, 240);
    let pixel = 6.0 / 240.0;
    let camera =
        Camera::orthographic(Vec3::new(0.0, 10.0, 0.0), Vec3::ZERO, 6.0, 0.1, 100.0).unwrap();
    let mut world = World::new();
    world.spawn((AmbientLight::new(Vec3::splat(AMBIENT as f32)).unwrap(),));
    let shadows = LightShadows::new(true, 0.0).unwrap();
    Lamp::Point(DVec3::new(0.0, 4.0, 0.0), 1.0, 0.0).spawn(&mut world, shadows);
    world.spawn((
        Transform::default(),
        Mesh::new(shapes::plane(20.0, 1).unwrap()),
        material(),
        ShadowFlags {
            casts: false,
            receives: true,
        },
    ));
    world.spawn((
        Transform::from_translation(Vec3::new(0.0, 2.0, 0.0)),
        Mesh::new(shapes::plane(1.0, 1).unwrap()),
        material(),
    ));
    let image = reference(&world, &camera, size, ShadowMode::Scene);
    let ambient = DVec3::from(DIFFUSE) * KA * AMBIENT;
    let (mut shadowed, mut lit) = (0, 0);
    for j in 0..size.1 {
        for i in 0..size.0 {
            let (o, _) = pixel_ray(&camera, size, i, j);
            let reach = o.x.abs().max(o.z.abs());
            let got = DVec3::from(image.linear(i, j).unwrap());
            // The shadow mask says the same: 0 in the shadow, 1 in the
            // light (the square, lit from above, included).
            let mask = image.shadow_mask()[(j * size.0 + i) as usize];
            if reach > 0.5 + 1.5 * pixel && reach < 1.0 - 1.5 * pixel {
                assert!(
                    (got - ambient).abs().max_element() < 1e-6,
                    "({i}, {j}) {got}"
                );
                assert_eq!(mask, Some(0.0), "({i}, {j})");
                shadowed += 1;
            } else if reach > 1.0 + 1.5 * pixel || reach < 0.5 - 1.5 * pixel {
                assert_eq!(mask, Some(1.0), "({i}, {j})");
                if reach > 1.0 {
                    assert!(got.x > ambient.x + 0.01, "({i}, {j}) {got}");
                    lit += 1;
                }
            }
        }
    }
    assert!(
        shadowed > 3_500 && lit > 40_000,
        "{shadowed} shadowed, {lit} lit"
    );
    // The middle row (the camera's up is +x, so a row runs along z): the
    // farthest shadowed pixel from the centre.
    let row = size.1 / 2;
    let edge = (0..size.0)
        .filter(|&i| {
            let (o, _) = pixel_ray(&camera, size, i, row);
            let got = DVec3::from(image.linear(i, row).unwrap());
            o.x.abs().max(o.z.abs()) > 0.5 && (got - ambient).abs().max_element() < 1e-6
        })
        .map(|i| {
            let (o, _) = pixel_ray(&camera, size, i, row);
            o.x.abs().max(o.z.abs())
        })
        .fold(f64::NEG_INFINITY, f64::max);
    assert!((edge - 1.0).abs() <= pixel, "edge at {edge}");
}

/// Rows are shared among threads in any order: one thread and four give
/// the same image, bit for bit.
#[test]
fn the_image_is_the_same_for_any_thread_count() {
    let mut world = World::new();
    world.spawn((AmbientLight::new(Vec3::splat(AMBIENT as f32)).unwrap(),));
    let shadows = LightShadows::new(true, 0.3).unwrap();
    Lamp::Point(DVec3::new(1.0, 3.0, 0.5), 1.0, 0.1).spawn(&mut world, shadows);
    world.spawn((
        Transform::default(),
        Mesh::new(shapes::plane(8.0, 1).unwrap()),
        material(),
    ));
    world.spawn((
        Transform::from_translation(Vec3::new(0.0, 0.8, 0.0)),
        Mesh::new(shapes::sphere(0.5, 24).unwrap()),
        material(),
    ));
    let camera =
        Camera::perspective(Vec3::new(0.0, 3.0, 4.0), Vec3::ZERO, 45.0, 0.1, 100.0).unwrap();
    let scene = ReferenceScene::new(
        &world,
        &camera,
        (64, 48),
        Vec3::ZERO,
        ShadowMode::Scene,
        Geometry::Mesh,
    );
    let options = ReferenceOptions {
        samples_per_side: 8,
        seed: 3,
    };
    let with = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| render(&scene, &options, &AtomicUsize::new(0)))
    };
    let image = with(1);
    assert_eq!(image, with(4));
    // Row by row in the progressive order, on two threads: the same
    // pixels as the whole image; a cancelled run stops with nothing.
    let order = progressive_rows(48);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(2)
        .build()
        .unwrap();
    let rows = pool
        .install(|| render_rows(&scene, &options, &order, &AtomicBool::new(false)))
        .unwrap();
    assert_eq!(rows.len(), 48);
    for (&y, row) in order.iter().zip(&rows) {
        assert_eq!(row.len(), 64);
        for (x, &rgb) in row.iter().enumerate() {
            assert_eq!(Some(rgb), image.linear(x as u32, y), "pixel ({x}, {y})");
        }
    }
    let cancelled = AtomicBool::new(true);
    assert_eq!(render_rows(&scene, &options, &order, &cancelled), None);
}
