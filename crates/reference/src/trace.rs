//! One pixel of the reference: the primary ray's nearest visible
//! surface, lit by docs/MODEL.md §6.1 with the interpolated normal, each
//! shadowed light's visibility found by shadow rays.

use std::f64::consts::TAU;

use glam::DVec3;

use crate::ReferenceOptions;
use crate::geometry::frame;
use crate::index::{Primitive, Ray};
use crate::light::{Arriving, Light, LightKind, clamp_cos};
use crate::random::unit_pair;
use crate::scene::ReferenceScene;

/// Below this many candidate casters a sample ray tests each of them;
/// above, it searches the tree.
const FEW_CANDIDATES: usize = 48;

/// What the reference finds at one pixel.
#[derive(Debug, Clone, Copy)]
pub(crate) struct PixelValue {
    /// The linear colour.
    pub color: DVec3,
    /// The visibility of the shadowed lights as Umbra's shadow-mask view
    /// defines it (docs/MODEL.md §12), `None` where no surface is seen.
    pub shadow_mask: Option<f64>,
}

/// The linear colour and shadow mask of pixel (`i`, `j`).
pub(crate) fn pixel(
    scene: &ReferenceScene,
    options: &ReferenceOptions,
    i: u32,
    j: u32,
    candidates: &mut Vec<u32>,
) -> PixelValue {
    let view = &scene.view;
    let (origin, dir) = view.ray(i, j);
    let ray = Ray {
        origin,
        dir,
        t_min: view.near,
        t_max: view.far,
    };
    let surfaces = &scene.surfaces;
    // A surface is seen from its front, or from either side when
    // double-sided (docs/MODEL.md §7.4): back faces are culled.
    let seen = |p: &Primitive, hit: &crate::geometry::Hit| {
        hit.front || surfaces[p.object() as usize].double_sided
    };
    let Some((hit, index)) = scene.index.nearest(ray, seen) else {
        return PixelValue {
            color: scene.background,
            shadow_mask: None,
        };
    };
    let primitive = &scene.index.primitives()[index as usize];
    let surface = &surfaces[primitive.object() as usize];
    let (x, mut n) = primitive.surface_at(origin, dir, &hit);
    let mut geometric = primitive.geometric_normal(x);
    if !hit.front {
        // A double-sided surface seen from behind is lit on that side.
        n = -n;
        geometric = -geometric;
    }
    let to_eye = view.eye_direction(x);
    let mut color = surface.ambient * scene.ambient;
    let pixel_key = u64::from(j) * u64::from(scene.width) + u64::from(i);
    let (mut mask_sum, mut shadowed) = (0.0, 0u32);
    for (k, light) in scene.lights.iter().enumerate() {
        shadowed += u32::from(light.shadowed);
        // The mask's own shadow, as Umbra's view has it: the geometric
        // normal facing away from the light, wherever the light is.
        let facing = light
            .direction_from(x)
            .is_some_and(|l| geometric.dot(l) > 0.0);
        let Some(arriving) = light.arriving(x) else {
            // Outside a spot's cone its map sees nothing to shadow.
            if light.shadowed {
                mask_sum += if facing || !surface.receives {
                    1.0
                } else {
                    0.0
                };
            }
            continue;
        };
        let key = Key {
            pixel: pixel_key,
            light: k as u64,
            seed: options.seed,
        };
        // Found at most once per light, for the colour and the mask.
        let mut seen = None;
        let mut visible = |candidates: &mut Vec<u32>| {
            *seen.get_or_insert_with(|| {
                visibility(scene, options, x, index, light, &arriving, key, candidates)
            })
        };
        if light.shadowed {
            mask_sum += if !surface.receives {
                1.0
            } else if facing {
                visible(candidates)
            } else {
                0.0
            };
        }
        let l = arriving.to_light;
        let d = n.dot(l);
        // Also skips a NaN cosine.
        if d.is_nan() || d <= 0.0 {
            continue;
        }
        let diffuse = surface.diffuse * arriving.intensity * d.min(1.0);
        let r = 2.0 * d * n - l;
        let specular = surface.specular
            * arriving.intensity
            * clamp_cos(r.dot(to_eye)).powf(surface.shininess);
        let mut added = diffuse + specular;
        if light.shadowed && surface.receives && added != DVec3::ZERO {
            added *= visible(candidates);
        }
        color += added;
    }
    PixelValue {
        color: color.to_array().map(finite).into(),
        shadow_mask: Some(if shadowed == 0 || !surface.receives {
            1.0
        } else {
            (mask_sum / f64::from(shadowed)).clamp(0.0, 1.0)
        }),
    }
}

/// docs/MODEL.md §6.3: NaN and negative → 0, +∞ → the largest `f32`.
fn finite(c: f64) -> f64 {
    if c >= 0.0 {
        c.min(f64::from(f32::MAX))
    } else {
        0.0
    }
}

/// What a pixel's light samples are keyed by.
#[derive(Debug, Clone, Copy)]
struct Key {
    pixel: u64,
    light: u64,
    seed: u64,
}

/// The fraction of `light` that `x` (on primitive `own`) sees past the
/// casters: one shadow ray to a light of radius 0, else the fraction of
/// stratified rays to the light's sphere (its cone of directions for a
/// directional light) that reach it.
#[allow(clippy::too_many_arguments)] // one lookup: the point, the light and the scratch list
fn visibility(
    scene: &ReferenceScene,
    options: &ReferenceOptions,
    x: DVec3,
    own: u32,
    light: &Light,
    arriving: &Arriving,
    key: Key,
    candidates: &mut Vec<u32>,
) -> f64 {
    let surfaces = &scene.surfaces;
    // A flat primitive cannot shadow the point on it; a curved one can
    // (the torus its own far side), and `t_min` keeps its ray off the
    // point itself.
    let casts = |index: u32, p: &Primitive| {
        (index != own || !p.is_flat()) && surfaces[p.object() as usize].casts
    };
    // Far enough along to leave the receiver's own plane behind in f64,
    // near enough to miss no caster that matters.
    let t_min = 1e-9 * (1.0 + x.abs().max_element());
    let w = arriving.to_light;
    let directional = matches!(light.kind, LightKind::Directional { .. });
    if light.radius <= 0.0 {
        let t_max = if directional {
            f64::INFINITY
        } else {
            arriving.distance
        };
        let ray = Ray {
            origin: x,
            dir: w,
            t_min,
            t_max,
        };
        return if scene.index.any(ray, casts) {
            0.0
        } else {
            1.0
        };
    }
    let radius = light.radius;
    let distance = arriving.distance;
    // The cone from x around w that holds every ray to the light: a
    // sphere of `radius` at `distance`, or directions within atan(radius)
    // of w.
    let (sin_max, cos_max, length) = if directional {
        let cos = 1.0 / (1.0 + radius * radius).sqrt();
        (radius * cos, cos, f64::INFINITY)
    } else {
        if distance <= radius {
            // Inside the light: nothing lies between.
            return 1.0;
        }
        let sin = radius / distance;
        (sin, (1.0 - sin * sin).sqrt(), distance + radius)
    };
    candidates.clear();
    scene.index.gather(
        |lo, hi| box_meets_cone(lo, hi, x, w, sin_max, cos_max, length),
        candidates,
    );
    let primitives = scene.index.primitives();
    candidates.retain(|&c| casts(c, &primitives[c as usize]));
    if candidates.is_empty() {
        return 1.0;
    }
    let (e1, e2) = frame(w);
    let n = options.samples_per_side.max(1);
    let mut reached = 0u32;
    for a in 0..n {
        for b in 0..n {
            let stratum = u64::from(a * n + b);
            let (xi1, xi2) = unit_pair(key.seed, key.pixel, key.light, stratum);
            // Uniform in solid angle over the cone: cos θ uniform.
            let u1 = (f64::from(a) + xi1) / f64::from(n);
            let u2 = (f64::from(b) + xi2) / f64::from(n);
            let cos = 1.0 - u1 * (1.0 - cos_max);
            let sin = (1.0 - cos * cos).max(0.0).sqrt();
            let phi = TAU * u2;
            let dir = w * cos + (e1 * phi.cos() + e2 * phi.sin()) * sin;
            let t_max = if directional {
                f64::INFINITY
            } else {
                // The near side of the light's sphere along `dir`.
                let along = distance * cos;
                along
                    - (radius * radius - distance * distance * sin * sin)
                        .max(0.0)
                        .sqrt()
            };
            let ray = Ray {
                origin: x,
                dir,
                t_min,
                t_max,
            };
            let blocked = if candidates.len() <= FEW_CANDIDATES {
                candidates.iter().any(|&c| {
                    primitives[c as usize]
                        .intersect(x, dir, t_min, t_max)
                        .is_some()
                })
            } else {
                scene.index.any(ray, casts)
            };
            reached += u32::from(!blocked);
        }
    }
    f64::from(reached) / f64::from(n * n)
}

/// Whether the box `lo..hi` may meet the cone from `apex` along the unit
/// `axis` of half-angle θ (`sin_max`, `cos_max`), cut at `length`: a test
/// of the box's bounding sphere that passes whenever the box meets the
/// cone (the sphere's centre lies within its radius of the cone's
/// surface, or inside it).
fn box_meets_cone(
    lo: DVec3,
    hi: DVec3,
    apex: DVec3,
    axis: DVec3,
    sin_max: f64,
    cos_max: f64,
    length: f64,
) -> bool {
    let centre = (lo + hi) * 0.5;
    let radius = (hi - lo).length() * 0.5;
    let v = centre - apex;
    let along = v.dot(axis);
    if along < -radius || along - radius > length {
        return false;
    }
    let perpendicular = (v - axis * along).length();
    // The signed distance from the centre to the cone's surface where
    // `along` ≥ 0, and a lower bound of the distance to the apex behind
    // it.
    perpendicular * cos_max - along * sin_max <= radius
}

#[cfg(test)]
mod tests {
    use super::*;
    use umbra_scene::hecs::World;
    use umbra_scene::{
        Attenuation, Camera, LightShadows, Material, Mesh, PointLight, ShadowFlags, Transform,
        shapes,
    };

    /// A floor (which casts nothing) under a half-plane at height `h`
    /// covering x < 0, and a sphere light of `radius` at height `H` over
    /// its edge.
    fn edge_scene(radius: f32, h: f32, light_height: f32) -> ReferenceScene {
        let mut world = World::new();
        let mut light = PointLight::new(
            glam::Vec3::new(0.0, light_height, 0.0),
            glam::Vec3::ONE,
            Attenuation::NONE,
        )
        .unwrap();
        light.shadows = LightShadows::new(true, radius).unwrap();
        world.spawn((light,));
        world.spawn((
            Transform::default(),
            Mesh::new(shapes::plane(40.0, 1).unwrap()),
            Material::default(),
            ShadowFlags {
                casts: false,
                receives: true,
            },
        ));
        world.spawn((
            Transform::from_translation(glam::Vec3::new(-20.0, h, 0.0)),
            Mesh::new(shapes::plane(40.0, 1).unwrap()),
            Material::default(),
        ));
        let camera = Camera::perspective(
            glam::Vec3::new(0.0, 1.0, 5.0),
            glam::Vec3::ZERO,
            45.0,
            0.1,
            100.0,
        )
        .unwrap();
        ReferenceScene::new(
            &world,
            &camera,
            (1, 1),
            glam::Vec3::ZERO,
            crate::ShadowMode::Scene,
            crate::Geometry::Mesh,
        )
    }

    /// The visibility of the floor point (`x`, 0, 0).
    fn floor_visibility(scene: &ReferenceScene, x: f64, samples: u32, seed: u64) -> f64 {
        let light = &scene.lights[0];
        let p = DVec3::new(x, 0.0, 0.0);
        let arriving = light.arriving(p).unwrap();
        let options = ReferenceOptions {
            samples_per_side: samples,
            seed,
        };
        let key = Key {
            pixel: (x * 1e6) as i64 as u64,
            light: 0,
            seed,
        };
        visibility(
            scene,
            &options,
            p,
            u32::MAX,
            light,
            &arriving,
            key,
            &mut Vec::new(),
        )
    }

    /// The part of a unit disk beyond a line at distance `t` from its
    /// centre (−1 ≤ t ≤ 1).
    fn segment_fraction(t: f64) -> f64 {
        (t.acos() - t * (1.0 - t * t).sqrt()) / std::f64::consts::PI
    }

    /// A sphere light of radius R at height H over a straight edge at
    /// height h: along the floor the visible fraction rises from 0 to 1 as
    /// a disk of radius R uncovered by a moving line, so its 10–90 % width
    /// is 2 t* R h / (H − h), with t* where a line leaves 10 % of the disk
    /// beyond it (0.687). The reference's sampled width is within 0.5 %
    /// (measured: 0.04–0.26 %).
    #[test]
    fn the_penumbra_of_a_sphere_light_has_its_analytic_width() {
        // t* by bisection: segment_fraction falls from 1 to 0.
        let (mut lo, mut hi) = (0.0f64, 1.0f64);
        for _ in 0..60 {
            let mid = 0.5 * (lo + hi);
            if segment_fraction(mid) > 0.1 {
                lo = mid
            } else {
                hi = mid
            }
        }
        let t_star = 0.5 * (lo + hi);
        assert!((t_star - 0.687).abs() < 1e-3, "{t_star}");
        for (radius, h, light_height) in
            [(0.1f32, 1.0f32, 4.0f32), (0.2, 1.0, 4.0), (0.3, 2.0, 5.0)]
        {
            let scene = edge_scene(radius, h, light_height);
            let (r, h, big_h) = (f64::from(radius), f64::from(h), f64::from(light_height));
            let expected = 2.0 * t_star * r * h / (big_h - h);
            // Floor points across the whole penumbra, 2R h/(H − h) wide.
            let half = 1.5 * r * h / (big_h - h);
            let steps = 600;
            let xs: Vec<f64> = (0..=steps)
                .map(|k| -half + 2.0 * half * k as f64 / steps as f64)
                .collect();
            let v: Vec<f64> = xs
                .iter()
                .map(|&x| floor_visibility(&scene, x, 64, 1))
                .collect();
            assert!(
                v[0] < 1e-9 && v[steps] > 1.0 - 1e-9,
                "{} {}",
                v[0],
                v[steps]
            );
            let crossing = |level: f64| {
                let k = v.iter().position(|&u| u >= level).unwrap();
                let f = (level - v[k - 1]) / (v[k] - v[k - 1]);
                xs[k - 1] + f * (xs[k] - xs[k - 1])
            };
            let width = crossing(0.9) - crossing(0.1);
            eprintln!("R {r}, h {h}, H {big_h}: 10-90 % width {width:.5}, analytic {expected:.5}");
            assert!(
                ((width - expected) / expected).abs() < 0.005,
                "R {r}, h {h}: width {width}, expected {expected}"
            );
        }
    }

    /// In a penumbra the visibility's spread over seeds is
    /// what the crate's docs quote for the default 32² strata.
    #[test]
    fn the_sampling_noise_is_as_documented() {
        let scene = edge_scene(0.2, 1.0, 4.0);
        let n = ReferenceOptions::DEFAULT_SAMPLES_PER_SIDE;
        // Off the middle, where the edge does not split the strata evenly.
        let values: Vec<f64> = (0..200)
            .map(|seed| floor_visibility(&scene, 0.013, n, seed))
            .collect();
        let mean = values.iter().sum::<f64>() / values.len() as f64;
        let sd =
            (values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / values.len() as f64).sqrt();
        eprintln!("visibility in the penumbra: mean {mean:.5}, standard deviation {sd:.5}");
        // √(2n) / (2n²) for n = 32 (measured: 0.0031).
        assert!(sd < 0.0039, "standard deviation {sd}");
    }

    /// The cone test passes for boxes on and near the axis, within the
    /// cone's reach, and fails for boxes well beside it or behind it.
    #[test]
    fn the_cone_test_sees_boxes_in_the_cone() {
        let (apex, axis) = (DVec3::ZERO, DVec3::Z);
        let sin = 0.1f64;
        let cos = (1.0 - sin * sin).sqrt();
        let cube = |c: DVec3, h: f64| (c - DVec3::splat(h), c + DVec3::splat(h));
        let meets = |(lo, hi): (DVec3, DVec3)| box_meets_cone(lo, hi, apex, axis, sin, cos, 10.0);
        assert!(meets(cube(DVec3::new(0.0, 0.0, 5.0), 0.01)));
        // At z = 5 the cone's radius is about 0.5: a box at 0.45 meets it,
        // one at 1.0 does not.
        assert!(meets(cube(DVec3::new(0.45, 0.0, 5.0), 0.01)));
        assert!(!meets(cube(DVec3::new(1.0, 0.0, 5.0), 0.01)));
        assert!(meets(cube(DVec3::new(1.0, 0.0, 5.0), 0.6)));
        assert!(!meets(cube(DVec3::new(0.0, 0.0, -1.0), 0.5)));
        assert!(!meets(cube(DVec3::new(0.0, 0.0, 11.0), 0.5)));
    }
}
