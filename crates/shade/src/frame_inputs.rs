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

use hecs::{Entity, World};
use umbra_scene::{
    AmbientLight, Camera, DirectionalLight, Material, Mesh, PointLight, Shading, ShadowFlags,
    SpotLight, Transform,
};

/// One drawn entity's inputs, its mesh by address.
type ObjectInputs = (
    Entity,
    Transform,
    usize,
    Material,
    Option<Shading>,
    Option<ShadowFlags>,
);

/// A copy of what the renderer reads from a world and camera.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct FrameInputs {
    objects: Vec<ObjectInputs>,
    /// Entities with a transform, mesh or material but not all three (not
    /// drawn now; one more component would make them drawn).
    partial: Vec<Entity>,
    ambients: Vec<(Entity, AmbientLight)>,
    directionals: Vec<(Entity, DirectionalLight)>,
    points: Vec<(Entity, PointLight)>,
    spots: Vec<(Entity, SpotLight)>,
    camera: Option<Camera>,
}

impl FrameInputs {
    /// Replaces the capture with `world` and `camera`, keeping its memory.
    pub fn capture(&mut self, world: &World, camera: &Camera) {
        self.objects.clear();
        self.partial.clear();
        let mut query = world.query::<(
            Entity,
            Option<&Transform>,
            Option<&Mesh>,
            Option<&Material>,
            Option<&Shading>,
            Option<&ShadowFlags>,
        )>();
        for (entity, transform, mesh, material, shading, flags) in query.iter() {
            match (transform, mesh, material) {
                (Some(t), Some(m), Some(mat)) => self.objects.push((
                    entity,
                    *t,
                    std::sync::Arc::as_ptr(&m.0) as usize,
                    *mat,
                    shading.copied(),
                    flags.copied(),
                )),
                (None, None, None) => {}
                _ => self.partial.push(entity),
            }
        }
        fn lights<T: hecs::Component + Copy>(world: &World, out: &mut Vec<(Entity, T)>) {
            out.clear();
            out.extend(
                world
                    .query::<(Entity, &T)>()
                    .iter()
                    .map(|(entity, light)| (entity, *light)),
            );
        }
        lights(world, &mut self.ambients);
        lights(world, &mut self.directionals);
        lights(world, &mut self.points);
        lights(world, &mut self.spots);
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

    #[test]
    fn every_input_the_renderer_reads_is_a_change() {
        let mut world = World::new();
        let mesh = Mesh::new(shapes::cube(1.0).unwrap());
        let cube = world.spawn((
            Transform::default(),
            mesh.clone(),
            Material::matte(Vec3::ONE),
        ));
        let sun = world.spawn((DirectionalLight::new(-Vec3::Y, Vec3::ONE).unwrap(),));
        let base = capture(&world, &camera(0.0));
        assert_eq!(base, capture(&world, &camera(0.0)), "nothing changed");
        assert_ne!(base, capture(&world, &camera(0.5)), "camera");

        // Each edit alone, then undone.
        let edits: [(&str, Edit, Edit); 5] = [
            (
                "transform",
                Box::new(move |w| w.get::<&mut Transform>(cube).unwrap().translation.x = 1.0),
                Box::new(move |w| w.get::<&mut Transform>(cube).unwrap().translation.x = 0.0),
            ),
            (
                "material",
                Box::new(move |w| {
                    *w.get::<&mut Material>(cube).unwrap() = Material::glossy(Vec3::ONE)
                }),
                Box::new(move |w| {
                    *w.get::<&mut Material>(cube).unwrap() = Material::matte(Vec3::ONE)
                }),
            ),
            (
                "shading",
                Box::new(move |w| w.insert_one(cube, Shading::Flat).unwrap()),
                Box::new(move |w| {
                    w.remove_one::<Shading>(cube).unwrap();
                }),
            ),
            (
                "light",
                Box::new(move |w| {
                    w.get::<&mut DirectionalLight>(sun).unwrap().intensity = Vec3::splat(0.5)
                }),
                Box::new(move |w| {
                    w.get::<&mut DirectionalLight>(sun).unwrap().intensity = Vec3::ONE
                }),
            ),
            (
                "mesh",
                Box::new(move |w| {
                    *w.get::<&mut Mesh>(cube).unwrap() = Mesh::new(shapes::cube(1.0).unwrap())
                }),
                Box::new({
                    let mesh = mesh.clone();
                    move |w| *w.get::<&mut Mesh>(cube).unwrap() = mesh.clone()
                }),
            ),
        ];
        for (what, edit, undo) in &edits {
            edit(&mut world);
            assert_ne!(base, capture(&world, &camera(0.0)), "{what}");
            undo(&mut world);
            assert_eq!(base, capture(&world, &camera(0.0)), "{what} undone");
        }

        // Spawning and despawning, drawn or not.
        let lamp =
            world.spawn((
                PointLight::new(Vec3::Y, Vec3::ONE, umbra_scene::Attenuation::NONE).unwrap(),
            ));
        assert_ne!(base, capture(&world, &camera(0.0)), "a new light");
        world.despawn(lamp).unwrap();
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
