//! Everything a frame's pixels depend on, captured so that the next frame
//! can tell whether it would draw the same image.
//!
//! The renderer reads a fixed set of components (those of drawn entities
//! and of lights) and the camera; [`FrameInputs`] copies exactly those —
//! meshes by identity, since mesh data is shared immutably behind an `Arc`
//! — so comparing two captures is exact: equal captures (with equal
//! [`RenderOptions`](crate::RenderOptions) and size) render bit-identical
//! frames, because rendering is deterministic. A value that is NaN never
//! compares equal, so it always counts as a change (never a wrong skip).

use std::sync::Arc;

use hecs::{Entity, World};
use umbra_scene::{
    AmbientLight, Camera, DirectionalLight, Material, Mesh, PointLight, Shading, ShadowFlags,
    SpotLight, Transform,
};

use crate::reads::{Drawn, LightSink, for_each_drawn, read_lights};

/// One drawn entity's inputs: a copy of its [`Drawn`], the mesh by
/// address.
#[derive(Debug, Clone, PartialEq)]
struct ObjectInputs {
    entity: Entity,
    transform: Transform,
    mesh: usize,
    material: Material,
    shading: Option<Shading>,
    shadow_flags: Option<ShadowFlags>,
    double_sided: bool,
}

/// A copy of what the renderer reads from a world and camera.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct FrameInputs {
    objects: Vec<ObjectInputs>,
    /// Entities with a transform, mesh or material but not all three (not
    /// drawn now; one more component would make them drawn).
    partial: Vec<Entity>,
    lights: LightInputs,
    camera: Option<Camera>,
}

/// Every light component of a world, as [`crate::reads::read_lights`]
/// passes them.
#[derive(Debug, Clone, PartialEq, Default)]
struct LightInputs {
    ambients: Vec<(Entity, AmbientLight)>,
    directionals: Vec<(Entity, DirectionalLight)>,
    points: Vec<(Entity, PointLight)>,
    spots: Vec<(Entity, SpotLight)>,
}

impl LightSink for LightInputs {
    fn ambient(&mut self, entity: Entity, light: &AmbientLight) {
        self.ambients.push((entity, *light));
    }

    fn directional(&mut self, entity: Entity, light: &DirectionalLight) {
        self.directionals.push((entity, *light));
    }

    fn point(&mut self, entity: Entity, light: &PointLight) {
        self.points.push((entity, *light));
    }

    fn spot(&mut self, entity: Entity, light: &SpotLight) {
        self.spots.push((entity, *light));
    }
}

impl FrameInputs {
    /// Replaces the capture with `world` and `camera`, keeping its memory.
    pub fn capture(&mut self, world: &World, camera: &Camera) {
        self.objects.clear();
        for_each_drawn(world, |drawn| {
            // No `..`: a component added to `Drawn` must be captured here.
            let Drawn {
                entity,
                transform,
                mesh,
                material,
                shading,
                shadow_flags,
                double_sided,
            } = drawn;
            self.objects.push(ObjectInputs {
                entity,
                transform: *transform,
                mesh: Arc::as_ptr(&mesh.0) as usize,
                material: *material,
                shading: shading.copied(),
                shadow_flags: shadow_flags.copied(),
                double_sided,
            });
        });
        self.partial.clear();
        let mut query =
            world.query::<(Entity, Option<&Transform>, Option<&Mesh>, Option<&Material>)>();
        for (entity, transform, mesh, material) in query.iter() {
            let parts = [transform.is_some(), mesh.is_some(), material.is_some()];
            if parts.contains(&true) && parts.contains(&false) {
                self.partial.push(entity);
            }
        }
        let lights = &mut self.lights;
        lights.ambients.clear();
        lights.directionals.clear();
        lights.points.clear();
        lights.spots.clear();
        read_lights(world, lights);
        self.camera = Some(*camera);
    }
}

#[cfg(test)]
mod tests {
    use glam::Vec3;
    use umbra_scene::{Projection, shapes};

    use super::*;

    fn camera(x: f32) -> Camera {
        Camera::new(
            Vec3::new(x, 1.0, 5.0),
            Vec3::ZERO,
            Vec3::Y,
            Projection::Perspective { fov_y_deg: 50.0 },
            0.1,
            50.0,
        )
        .unwrap()
    }

    fn capture(world: &World, camera: &Camera) -> FrameInputs {
        let mut inputs = FrameInputs::default();
        inputs.capture(world, camera);
        inputs
    }

    /// A change to a world, boxed so that a list can hold several.
    type Edit = Box<dyn Fn(&mut World)>;

    /// Sets a light's intensity to `value`.
    fn set_intensity<T: hecs::Component>(
        entity: Entity,
        value: f32,
        field: fn(&mut T) -> &mut Vec3,
    ) -> Edit {
        Box::new(move |w: &mut World| {
            *field(&mut w.get::<&mut T>(entity).unwrap()) = Vec3::splat(value)
        })
    }

    /// Every component the renderer reads ([`READ_COMPONENTS`]) has an
    /// edit here, and each edit alone changes the capture (undone, it is
    /// back as it was): a component added to the reads fails this test
    /// until it is captured and given an edit.
    #[test]
    fn every_component_the_renderer_reads_is_a_change() {
        use crate::reads::READ_COMPONENTS;
        use umbra_scene::{Attenuation, DoubleSided, SpotCone};

        let mut world = World::new();
        let mesh = Mesh::new(shapes::cube(1.0).unwrap());
        let cube = world.spawn((
            Transform::default(),
            mesh.clone(),
            Material::matte(Vec3::ONE),
        ));
        let sky = world.spawn((AmbientLight::new(Vec3::splat(0.1)).unwrap(),));
        let sun = world.spawn((DirectionalLight::new(-Vec3::Y, Vec3::ONE).unwrap(),));
        let lamp = world.spawn((PointLight::new(Vec3::Y, Vec3::ONE, Attenuation::NONE).unwrap(),));
        let torch = world.spawn((SpotLight::new(
            Vec3::Y,
            -Vec3::Y,
            Vec3::ONE,
            Attenuation::NONE,
            SpotCone::new(30.0, 1.0).unwrap(),
        )
        .unwrap(),));
        let base = capture(&world, &camera(0.0));
        assert_eq!(base, capture(&world, &camera(0.0)), "nothing changed");
        assert_ne!(base, capture(&world, &camera(0.5)), "camera");

        let edits: Vec<(&str, Edit, Edit)> = vec![
            (
                "Transform",
                Box::new(move |w| w.get::<&mut Transform>(cube).unwrap().translation.x = 1.0),
                Box::new(move |w| w.get::<&mut Transform>(cube).unwrap().translation.x = 0.0),
            ),
            (
                "Mesh",
                Box::new(move |w| {
                    *w.get::<&mut Mesh>(cube).unwrap() = Mesh::new(shapes::cube(1.0).unwrap())
                }),
                Box::new({
                    let mesh = mesh.clone();
                    move |w| *w.get::<&mut Mesh>(cube).unwrap() = mesh.clone()
                }),
            ),
            (
                "Material",
                Box::new(move |w| {
                    *w.get::<&mut Material>(cube).unwrap() = Material::glossy(Vec3::ONE)
                }),
                Box::new(move |w| {
                    *w.get::<&mut Material>(cube).unwrap() = Material::matte(Vec3::ONE)
                }),
            ),
            (
                "Shading",
                Box::new(move |w| w.insert_one(cube, Shading::Flat).unwrap()),
                Box::new(move |w| {
                    w.remove_one::<Shading>(cube).unwrap();
                }),
            ),
            (
                "ShadowFlags",
                Box::new(move |w| w.insert_one(cube, ShadowFlags::default()).unwrap()),
                Box::new(move |w| {
                    w.remove_one::<ShadowFlags>(cube).unwrap();
                }),
            ),
            (
                "DoubleSided",
                Box::new(move |w| w.insert_one(cube, DoubleSided).unwrap()),
                Box::new(move |w| {
                    w.remove_one::<DoubleSided>(cube).unwrap();
                }),
            ),
            (
                "AmbientLight",
                set_intensity::<AmbientLight>(sky, 0.2, |l| &mut l.intensity),
                set_intensity::<AmbientLight>(sky, 0.1, |l| &mut l.intensity),
            ),
            (
                "DirectionalLight",
                set_intensity::<DirectionalLight>(sun, 0.5, |l| &mut l.intensity),
                set_intensity::<DirectionalLight>(sun, 1.0, |l| &mut l.intensity),
            ),
            (
                "PointLight",
                set_intensity::<PointLight>(lamp, 0.5, |l| &mut l.intensity),
                set_intensity::<PointLight>(lamp, 1.0, |l| &mut l.intensity),
            ),
            (
                "SpotLight",
                set_intensity::<SpotLight>(torch, 0.5, |l| &mut l.intensity),
                set_intensity::<SpotLight>(torch, 1.0, |l| &mut l.intensity),
            ),
        ];
        let mut covered: Vec<&str> = edits.iter().map(|(what, _, _)| *what).collect();
        covered.sort_unstable();
        let mut read = READ_COMPONENTS.to_vec();
        read.sort_unstable();
        assert_eq!(covered, read, "one edit per component the renderer reads");
        for (what, edit, undo) in &edits {
            edit(&mut world);
            assert_ne!(base, capture(&world, &camera(0.0)), "{what}");
            undo(&mut world);
            assert_eq!(base, capture(&world, &camera(0.0)), "{what} undone");
        }

        // Spawning and despawning, drawn or not.
        let extra = world.spawn((AmbientLight::new(Vec3::ONE).unwrap(),));
        assert_ne!(base, capture(&world, &camera(0.0)), "a new light");
        world.despawn(extra).unwrap();
        let half = world.spawn((Transform::default(),));
        assert_ne!(base, capture(&world, &camera(0.0)), "a half-built object");
        world.despawn(half).unwrap();
        assert_eq!(base, capture(&world, &camera(0.0)), "back as it was");
        // Components the renderer does not read are not a change.
        world.spawn((umbra_scene::Name::new("note"),));
        assert_eq!(base, capture(&world, &camera(0.0)), "an unrelated entity");
    }

    #[test]
    fn nan_is_always_a_change() {
        let mut world = World::new();
        let mut transform = Transform::default();
        transform.translation.x = f32::NAN;
        world.spawn((
            transform,
            Mesh::new(shapes::cube(1.0).unwrap()),
            Material::matte(Vec3::ONE),
        ));
        let a = capture(&world, &camera(0.0));
        assert_ne!(a, capture(&world, &camera(0.0)));
    }
}
