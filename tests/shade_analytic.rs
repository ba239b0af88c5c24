//! Phong shading of a finely tessellated sphere against docs/MODEL.md §6 evaluated
//! on the exact sphere, in `f64`, pixel by pixel.
//!
//! For every pixel centre, a ray from the camera meets the exact unit
//! sphere; where it does, and the exact normal faces the eye well
//! (`N · A > 0.3`, away from the silhouette), the rendered linear colour is
//! compared with the formula at the exact hit point with the exact normal.
//! Pixels within a hair of a discontinuity of the model itself are left
//! out: the rim of a spot's cone, and the terminator (`N · L ≈ 0`, where
//! the specular term is cut off).
//!
//! The errors left are the tessellation's (a chord is not the arc; an
//! interpolated normal is not the true one) and `f32` rounding. Run with
//! `--nocapture` to see the measured maxima.

use glam::{DVec3, Vec3};
use umbra::raster::Framebuffer;
use umbra::scene::hecs::World;
use umbra::scene::{
    AmbientLight, Attenuation, Camera, DirectionalLight, Material, MaterialParams, Mesh,
    PointLight, Shading, SpotCone, SpotLight, Transform, shapes,
};
use umbra::shade::{RenderOptions, render};

const SIZE: u32 = 200;
/// Segments around the sphere's equator (half as many rings).
const SEGMENTS: u32 = 384;
/// Largest allowed error per channel, in linear units (1/255 is one 8-bit
/// level of linear output). Measured with 384 segments: 0.022 to 0.038
/// levels (the worst, 1.49e-4, orthographic under the spot); 0.1 levels is
/// a 2.6× margin. With 48 segments it is 1.0 to 1.5 levels: the error falls
/// roughly as 1/segments².
const MAX_ERROR: f64 = 0.1 / 255.0;

const KA: f64 = 0.1;
const KD: f64 = 0.55;
const KS: f64 = 0.35;
const DIFFUSE: [f64; 3] = [0.8, 0.5, 0.3];
const SHININESS: f64 = 24.0;
const AMBIENT: f64 = 0.2;

/// A light as the f64 reference sees it.
#[derive(Debug, Clone, Copy)]
enum Light {
    Directional {
        travel: DVec3,
        intensity: f64,
    },
    Point {
        pos: DVec3,
        intensity: f64,
        c1: f64,
        c2: f64,
    },
    Spot {
        pos: DVec3,
        axis: DVec3,
        intensity: f64,
        c1: f64,
        c2: f64,
        cutoff_deg: f64,
        exponent: f64,
    },
}

impl Light {
    fn spawn(&self, world: &mut World) {
        let v = |d: DVec3| d.as_vec3();
        match *self {
            Light::Directional { travel, intensity } => {
                world.spawn((
                    DirectionalLight::new(v(travel), Vec3::splat(intensity as f32)).unwrap(),
                ));
            }
            Light::Point {
                pos,
                intensity,
                c1,
                c2,
            } => {
                world.spawn((PointLight::new(
                    v(pos),
                    Vec3::splat(intensity as f32),
                    Attenuation::new(c1 as f32, c2 as f32).unwrap(),
                )
                .unwrap(),));
            }
            Light::Spot {
                pos,
                axis,
                intensity,
                c1,
                c2,
                cutoff_deg,
                exponent,
            } => {
                world.spawn((SpotLight::new(
                    v(pos),
                    v(axis),
                    Vec3::splat(intensity as f32),
                    Attenuation::new(c1 as f32, c2 as f32).unwrap(),
                    SpotCone::new(cutoff_deg as f32, exponent as f32).unwrap(),
                )
                .unwrap(),));
            }
        }
    }

    /// (L, I_e) at `p`, and whether `p` is too close to the spot's rim to
    /// compare; `None` outside a spot's cone.
    fn arriving(&self, p: DVec3) -> Option<(DVec3, f64, bool)> {
        match *self {
            Light::Directional { travel, intensity } => {
                Some((-travel.normalize(), intensity, false))
            }
            Light::Point {
                pos,
                intensity,
                c1,
                c2,
            } => {
                let r = (pos - p).length();
                Some(((pos - p) / r, intensity / (c1 + c2 * r), false))
            }
            Light::Spot {
                pos,
                axis,
                intensity,
                c1,
                c2,
                cutoff_deg,
                exponent,
            } => {
                let r = (pos - p).length();
                let to_light = (pos - p) / r;
                let cos_theta = -axis.normalize().dot(to_light);
                let cos_cutoff = cutoff_deg.to_radians().cos();
                let near_rim = (cos_theta - cos_cutoff).abs() < 2e-3;
                if cos_theta < cos_cutoff {
                    return near_rim.then_some((to_light, 0.0, true));
                }
                Some((
                    to_light,
                    intensity / (c1 + c2 * r) * cos_theta.powf(exponent),
                    near_rim,
                ))
            }
        }
    }
}

/// How the camera projects, for both the engine and the reference rays.
#[derive(Debug, Clone, Copy)]
enum Lens {
    Perspective { fov_y_deg: f64 },
    Orthographic { height: f64 },
}

const EYE: DVec3 = DVec3::new(0.4, 0.9, 3.6);

fn camera(lens: Lens) -> Camera {
    let camera = match lens {
        Lens::Perspective { fov_y_deg } => {
            Camera::perspective(EYE.as_vec3(), Vec3::ZERO, fov_y_deg as f32, 0.1, 100.0)
        }
        Lens::Orthographic { height } => {
            Camera::orthographic(EYE.as_vec3(), Vec3::ZERO, height as f32, 0.1, 100.0)
        }
    };
    camera.unwrap()
}

/// The ray through the centre of pixel (i, j): origin and unit direction.
fn pixel_ray(lens: Lens, i: u32, j: u32) -> (DVec3, DVec3) {
    let forward = (-EYE).normalize();
    let right = forward.cross(DVec3::Y).normalize();
    let up = right.cross(forward);
    let x = 2.0 * (f64::from(i) + 0.5) / f64::from(SIZE) - 1.0;
    let y = 1.0 - 2.0 * (f64::from(j) + 0.5) / f64::from(SIZE);
    match lens {
        Lens::Perspective { fov_y_deg } => {
            let t = (0.5 * fov_y_deg.to_radians()).tan();
            (EYE, (forward + right * (x * t) + up * (y * t)).normalize())
        }
        Lens::Orthographic { height } => {
            let half = 0.5 * height;
            (EYE + right * (x * half) + up * (y * half), forward)
        }
    }
}

/// The nearer intersection of a ray with the unit sphere at the origin.
fn hit_unit_sphere(origin: DVec3, dir: DVec3) -> Option<DVec3> {
    let b = origin.dot(dir);
    let c = origin.length_squared() - 1.0;
    let disc = b * b - c;
    (disc >= 0.0).then(|| origin + dir * (-b - disc.sqrt()))
}

/// docs/MODEL.md §6 at `p` on the exact sphere, or `None` if `p` is too close to a
/// discontinuity of the model.
fn reference_color(p: DVec3, to_eye: DVec3, light: &Light) -> Option<DVec3> {
    let n = p.normalize();
    let od = DVec3::from_array(DIFFUSE);
    let mut color = KA * AMBIENT * od;
    let (to_light, intensity, near_rim) = match light.arriving(p) {
        Some(arriving) => arriving,
        None => return Some(color),
    };
    let n_dot_l = n.dot(to_light);
    if near_rim || n_dot_l.abs() < 0.02 {
        return None;
    }
    if n_dot_l > 0.0 {
        let reflected = 2.0 * n_dot_l * n - to_light;
        let cos_ra = reflected.dot(to_eye).clamp(0.0, 1.0);
        color +=
            KD * intensity * od * n_dot_l + KS * intensity * DVec3::ONE * cos_ra.powf(SHININESS);
    }
    Some(color)
}

/// Renders the sphere lit by `light` and returns the largest error and the
/// number of pixels compared.
fn max_error(lens: Lens, light: &Light) -> (f64, usize) {
    let mut world = World::new();
    world.spawn((
        Transform::default(),
        Mesh::new(shapes::sphere(1.0, SEGMENTS).unwrap()),
        Material::new(MaterialParams {
            ka: KA as f32,
            kd: KD as f32,
            ks: KS as f32,
            diffuse: DVec3::from_array(DIFFUSE).as_vec3(),
            specular: Vec3::ONE,
            shininess: SHININESS as f32,
        })
        .unwrap(),
        Shading::Phong,
    ));
    world.spawn((AmbientLight::new(Vec3::splat(AMBIENT as f32)).unwrap(),));
    light.spawn(&mut world);
    let mut framebuffer = Framebuffer::new(SIZE, SIZE).unwrap();
    render(
        &world,
        &camera(lens),
        &mut framebuffer,
        &RenderOptions::default(),
    );

    let (mut worst, mut compared) = (0.0f64, 0);
    for j in 0..SIZE {
        for i in 0..SIZE {
            let (origin, dir) = pixel_ray(lens, i, j);
            let Some(p) = hit_unit_sphere(origin, dir) else {
                continue;
            };
            let to_eye = -dir;
            if p.normalize().dot(to_eye) <= 0.3 {
                continue;
            }
            let Some(expected) = reference_color(p, to_eye, light) else {
                continue;
            };
            let got = framebuffer.color(i, j).unwrap().truncate().as_dvec3();
            worst = worst.max((got - expected).abs().max_element());
            compared += 1;
        }
    }
    (worst, compared)
}

#[test]
fn phong_on_a_fine_sphere_matches_spec_6_on_the_exact_sphere() {
    let lights = [
        (
            "directional",
            Light::Directional {
                travel: DVec3::new(-1.0, -0.7, -0.9),
                intensity: 1.0,
            },
        ),
        (
            "point",
            Light::Point {
                pos: DVec3::new(1.6, 1.4, 2.2),
                intensity: 2.5,
                c1: 1.0,
                c2: 0.6,
            },
        ),
        (
            "spot",
            Light::Spot {
                pos: DVec3::new(-0.8, 1.2, 2.6),
                axis: DVec3::new(0.8, -1.0, -2.6),
                intensity: 2.0,
                c1: 1.0,
                c2: 0.3,
                cutoff_deg: 14.0,
                exponent: 6.0,
            },
        ),
    ];
    let lenses = [
        ("perspective", Lens::Perspective { fov_y_deg: 40.0 }),
        ("orthographic", Lens::Orthographic { height: 2.4 }),
    ];
    let mut failures = Vec::new();
    for (lens_name, lens) in lenses {
        for (light_name, light) in &lights {
            let (worst, compared) = max_error(lens, light);
            eprintln!(
                "{lens_name:>12} {light_name:>11}: max error {worst:.2e} linear = {:.3} levels \
                 over {compared} pixels",
                worst * 255.0
            );
            assert!(
                compared > 10_000,
                "{lens_name} {light_name}: only {compared} pixels"
            );
            if worst > MAX_ERROR {
                failures.push(format!(
                    "{lens_name} {light_name}: {worst:.3e} > {MAX_ERROR:.3e}"
                ));
            }
        }
    }
    assert!(failures.is_empty(), "{failures:?}");
}
