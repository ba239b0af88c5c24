//! The scene as the reference sees it: world-space triangles in `f64`,
//! each object's material, the lights and the camera's rays, taken from a
//! hecs world the way the renderer reads it (docs/MODEL.md §1.1, §4.5,
//! §5).

use glam::{DMat3, DMat4, DVec3};
use umbra_scene::hecs::World;
use umbra_scene::{
    AmbientLight, Camera, DirectionalLight, DoubleSided, Material, Mesh, PointLight, Projection,
    ShadowFlags, Shape, SpotLight, Transform,
};

use crate::analytic::AnalyticShape;
use crate::geometry::Triangle;
use crate::index::{Primitive, SceneIndex};
use crate::light::{Light, LightKind};
use crate::{Geometry, ShadowMode};

/// An object's material and flags, multiplied out as the model uses them
/// (docs/MODEL.md §5.2): `k_a · O_d`, `k_d · O_d`, `k_s · O_s`, `O_e`.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Surface {
    pub ambient: DVec3,
    pub diffuse: DVec3,
    pub specular: DVec3,
    pub shininess: f64,
    pub double_sided: bool,
    pub casts: bool,
    pub receives: bool,
}

/// The camera's rays for an image of `width × height` pixels.
#[derive(Debug, Clone, Copy)]
pub(crate) struct View {
    eye: DVec3,
    forward: DVec3,
    right: DVec3,
    up: DVec3,
    /// `tan(fov_y / 2)` for a perspective camera, `None` for an
    /// orthographic one.
    tan_half_fov: Option<f64>,
    half_height: f64,
    aspect: f64,
    pub near: f64,
    pub far: f64,
    width: u32,
    height: u32,
}

impl View {
    fn new(camera: &Camera, width: u32, height: u32) -> Self {
        let forward = camera.forward().as_dvec3();
        let right = forward.cross(camera.effective_up().as_dvec3()).normalize();
        let up = right.cross(forward);
        let (tan_half_fov, half_height) = match camera.projection() {
            Projection::Perspective { fov_y_deg } => {
                (Some((f64::from(fov_y_deg).to_radians() / 2.0).tan()), 0.0)
            }
            Projection::Orthographic { height } => (None, f64::from(height) / 2.0),
        };
        Self {
            eye: camera.eye().as_dvec3(),
            forward,
            right,
            up,
            tan_half_fov,
            half_height,
            aspect: f64::from(width) / f64::from(height),
            near: f64::from(camera.near()),
            far: f64::from(camera.far()),
            width,
            height,
        }
    }

    /// The ray through the centre of pixel (`i`, `j`) (docs/MODEL.md
    /// §1.4): origin and a direction whose component along the view axis
    /// is 1, so that its parameter is the view depth, visible within
    /// [near, far].
    pub fn ray(&self, i: u32, j: u32) -> (DVec3, DVec3) {
        let x = 2.0 * (f64::from(i) + 0.5) / f64::from(self.width) - 1.0;
        let y = 1.0 - 2.0 * (f64::from(j) + 0.5) / f64::from(self.height);
        match self.tan_half_fov {
            Some(tan) => {
                let dir = self.forward + self.right * (x * tan * self.aspect) + self.up * (y * tan);
                (self.eye, dir)
            }
            None => {
                let h = self.half_height;
                let origin = self.eye + self.right * (x * h * self.aspect) + self.up * (y * h);
                (origin, self.forward)
            }
        }
    }

    /// The unit vector A from `x` towards the eye (docs/MODEL.md §6.2):
    /// constant for an orthographic camera, zero at the eye itself.
    pub fn eye_direction(&self, x: DVec3) -> DVec3 {
        match self.tan_half_fov {
            Some(_) => (self.eye - x).normalize_or_zero(),
            None => -self.forward,
        }
    }
}

/// Everything one reference image needs.
#[derive(Debug)]
pub struct ReferenceScene {
    pub(crate) index: SceneIndex,
    pub(crate) surfaces: Vec<Surface>,
    pub(crate) lights: Vec<Light>,
    pub(crate) ambient: DVec3,
    pub(crate) view: View,
    pub(crate) background: DVec3,
    pub(crate) width: u32,
    pub(crate) height: u32,
}

impl ReferenceScene {
    /// The scene of `world` seen by `camera` in an image of `width ×
    /// height` pixels (each at least 1) over `background` (linear RGB),
    /// with shadows as `shadows` says and objects as `geometry` says.
    pub fn new(
        world: &World,
        camera: &Camera,
        (width, height): (u32, u32),
        background: glam::Vec3,
        shadows: ShadowMode,
        geometry: Geometry,
    ) -> Self {
        let (width, height) = (width.max(1), height.max(1));
        let mut primitives = Vec::new();
        let mut surfaces = Vec::new();
        for (transform, mesh, material, flags, double_sided, shape) in world
            .query::<(
                &Transform,
                &Mesh,
                &Material,
                Option<&ShadowFlags>,
                Option<&DoubleSided>,
                Option<&Shape>,
            )>()
            .iter()
        {
            let object = surfaces.len() as u32;
            let flags = flags.copied().unwrap_or_default();
            surfaces.push(Surface {
                ambient: (material.diffuse() * material.ka()).as_dvec3(),
                diffuse: (material.diffuse() * material.kd()).as_dvec3(),
                specular: (material.specular() * material.ks()).as_dvec3(),
                shininess: f64::from(material.shininess()),
                double_sided: double_sided.is_some(),
                casts: flags.casts,
                receives: flags.receives,
            });
            let model = transform.matrix().as_dmat4();
            let analytic = match (geometry, shape) {
                (Geometry::Analytic, Some(shape)) => AnalyticShape::new(shape, model, object),
                _ => None,
            };
            match analytic {
                Some(shape) => primitives.push(Primitive::Shape(shape)),
                None => world_triangles(model, mesh, object, &mut primitives),
            }
        }
        let (lights, ambient) = gather_lights(world, shadows);
        Self {
            index: SceneIndex::new(primitives),
            surfaces,
            lights,
            ambient,
            view: View::new(camera, width, height),
            background: background.as_dvec3(),
            width,
            height,
        }
    }

    /// Width of the image in pixels.
    pub fn width(&self) -> u32 {
        self.width
    }

    /// Height of the image in pixels.
    pub fn height(&self) -> u32 {
        self.height
    }

    /// Triangles in the scene (the meshes left as meshes).
    pub fn triangle_count(&self) -> usize {
        self.index
            .primitives()
            .iter()
            .filter(|p| p.is_flat())
            .count()
    }

    /// Built-in shapes traced as their exact surfaces.
    pub fn analytic_shape_count(&self) -> usize {
        self.index.primitives().len() - self.triangle_count()
    }
}

/// Appends `mesh` placed by the model matrix `model` to `out` as world triangles
/// (docs/MODEL.md §1.1): positions by the model matrix, normals by the
/// inverse transpose, renormalized; a mirroring transform re-winds the
/// triangles; a flattening one (no inverse) gives every corner the
/// triangle's world face normal.
fn world_triangles(model: DMat4, mesh: &Mesh, object: u32, out: &mut Vec<Primitive>) {
    let linear = DMat3::from_mat4(model);
    let det = linear.determinant();
    let normal_matrix =
        (det.is_finite() && det.abs() > f64::MIN_POSITIVE).then(|| linear.inverse().transpose());
    let positions: Vec<DVec3> = mesh
        .positions()
        .iter()
        .map(|p| model.transform_point3(p.as_dvec3()))
        .collect();
    let normals: Vec<DVec3> = match normal_matrix {
        Some(m) => mesh
            .normals()
            .iter()
            .map(|n| (m * n.as_dvec3()).normalize_or_zero())
            .collect(),
        None => Vec::new(),
    };
    for t in mesh.triangles() {
        let [a, b, c] = t.map(|i| i as usize);
        let [a, b, c] = if det < 0.0 { [a, c, b] } else { [a, b, c] };
        let p = [positions[a], positions[b], positions[c]];
        let face = (p[1] - p[0]).cross(p[2] - p[0]).normalize_or_zero();
        let n = if normals.is_empty() {
            [face; 3]
        } else {
            [normals[a], normals[b], normals[c]]
        };
        out.push(Primitive::Triangle(Triangle { p, n, face, object }));
    }
}

/// Every channel finite and non-negative (non-finite → 0), as the
/// renderer gathers intensities (docs/MODEL.md §4.5).
fn sanitized(v: glam::Vec3) -> DVec3 {
    DVec3::from(
        v.as_dvec3()
            .to_array()
            .map(|c| if c.is_finite() && c > 0.0 { c } else { 0.0 }),
    )
}

/// The world's lights in the renderer's order — directional, point, spot,
/// each in query order — and the sum of its ambient lights
/// (docs/MODEL.md §4.5), shadows as `mode` says.
fn gather_lights(world: &World, mode: ShadowMode) -> (Vec<Light>, DVec3) {
    let mut ambient = DVec3::ZERO;
    for light in world.query::<&AmbientLight>().iter() {
        ambient += sanitized(light.intensity);
    }
    let shadows = |s: &umbra_scene::LightShadows, directional: bool| match mode {
        ShadowMode::Off => (false, 0.0),
        ShadowMode::Hard => (s.enabled, 0.0),
        ShadowMode::Scene => (s.enabled, f64::from(s.radius)),
        ShadowMode::Soft {
            radius,
            directional_radius,
        } => {
            let fallback = if directional {
                directional_radius
            } else {
                radius
            };
            let own = if s.radius > 0.0 { s.radius } else { fallback };
            (s.enabled, f64::from(own))
        }
    };
    let mut lights = Vec::new();
    for light in world.query::<&DirectionalLight>().iter() {
        let Some(direction) = light.direction.as_dvec3().try_normalize() else {
            continue;
        };
        let (shadowed, radius) = shadows(&light.shadows, true);
        lights.push(Light {
            kind: LightKind::Directional {
                to_light: -direction,
            },
            intensity: sanitized(light.intensity),
            c1: 1.0,
            c2: 0.0,
            inverse_range: 0.0,
            shadowed,
            radius,
        });
    }
    for light in world.query::<&PointLight>().iter() {
        if !light.position.is_finite() {
            continue;
        }
        let (shadowed, radius) = shadows(&light.shadows, false);
        lights.push(Light {
            kind: LightKind::Point {
                position: light.position.as_dvec3(),
            },
            intensity: sanitized(light.intensity),
            c1: f64::from(light.attenuation.c1()),
            c2: f64::from(light.attenuation.c2()),
            inverse_range: f64::from(light.attenuation.inverse_range()),
            shadowed,
            radius,
        });
    }
    for light in world.query::<&SpotLight>().iter() {
        let Some(axis) = light.direction.as_dvec3().try_normalize() else {
            continue;
        };
        if !light.position.is_finite() {
            continue;
        }
        let (shadowed, radius) = shadows(&light.shadows, false);
        lights.push(Light {
            kind: LightKind::Spot {
                position: light.position.as_dvec3(),
                axis,
                cos_cutoff: f64::from(light.cone.cutoff_deg()).to_radians().cos(),
                exponent: f64::from(light.cone.exponent()),
            },
            intensity: sanitized(light.intensity),
            c1: f64::from(light.attenuation.c1()),
            c2: f64::from(light.attenuation.c2()),
            inverse_range: f64::from(light.attenuation.inverse_range()),
            shadowed,
            radius,
        });
    }
    (lights, ambient)
}
