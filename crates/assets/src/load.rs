//! Loading entry points: a scene file, or a bare model framed by a camera
//! and lit by the default rig.

use std::path::Path;

use hecs::World;
use umbra_scene::{DoubleSided, Name, RenderSettings, Shading, ShadowFlags, Transform};

use crate::error::AssetError;
use crate::format::{self, Format};
use crate::loaded_scene::LoadedScene;
use crate::model::{self, Model};
use crate::options::{LoadOptions, UpAxis};
use crate::{framing, scene_file};

/// Loads a scene file (`.toml`) or a bare model (`.obj`, `.gltf`, `.glb`).
///
/// A bare model gets the render defaults, a camera that frames its bounds
/// ([`framing::framing_camera`]) and the default light rig
/// ([`framing::spawn_default_rig`]) — unless it is a glTF file with its own
/// camera or lights: then those are used, and only what it lacks is added
/// (a framing camera when it has lights but no camera, the rig when it has
/// a camera but no lights).
pub fn load(path: &Path, options: &LoadOptions) -> Result<LoadedScene, AssetError> {
    match Format::of(path)? {
        Format::Scene => scene_file::load_file(path, options),
        Format::Obj | Format::Gltf => {
            let model = format::load_model(path, options)?;
            let needed = model::unique_mesh_bytes(&model.parts);
            if needed > options.memory_limit {
                return Err(AssetError::OverBudget {
                    file: path.to_owned(),
                    at: None,
                    needed,
                    limit: options.memory_limit,
                    what: format!("{} part(s) of mesh", model.parts.len()),
                });
            }
            bare_model(path, model, options.up)
        }
    }
}

/// Builds a scene from TOML text, e.g. a scene embedded in a binary. Paths
/// in it resolve relative to `base_dir` (and may not leave it, unless
/// `options` allow); `name` is how messages call it.
pub fn load_scene_str(
    toml_text: &str,
    base_dir: &Path,
    name: &str,
    options: &LoadOptions,
) -> Result<LoadedScene, AssetError> {
    let mut scene = scene_file::build(toml_text, Path::new(name), base_dir, options)?;
    scene.source = base_dir.join(name);
    Ok(scene)
}

/// A scene of one model: its parts, its lights or the rig, its camera or a
/// framing one. A part that cannot be placed (its vertices leave f32 under
/// the file's own transforms) is an error, as it is in a scene file.
/// Parts, lights and camera are turned so that `up` points along +Y.
fn bare_model(path: &Path, model: Model, up: UpAxis) -> Result<LoadedScene, AssetError> {
    let mut world = World::new();
    let settings = RenderSettings::default();
    let warnings = model.warnings;
    for part in &model.parts {
        let (transform, mesh) =
            model::place(&Transform::default(), &part.upright(up)).map_err(|error| {
                AssetError::Mesh {
                    file: path.to_owned(),
                    mesh: part.name.clone(),
                    error,
                }
            })?;
        let entity = world.spawn((
            Name::new(part.name.clone()),
            transform,
            mesh,
            part.material,
            Shading::default(),
            ShadowFlags::default(),
        ));
        if part.double_sided {
            world
                .insert_one(entity, DoubleSided)
                .expect("the entity was spawned just above");
        }
    }
    let bounds = framing::world_bounds(&world).unwrap_or(framing::FALLBACK_BOUNDS);
    if model.lights.is_empty() {
        framing::spawn_default_rig(&mut world, &bounds);
    }
    for light in &model.lights {
        light
            .light
            .upright(up)
            .spawn(&mut world, Name::new(light.name.clone()));
    }
    let camera = match model.camera {
        Some((_, camera)) => model::upright_camera(camera, up),
        None => framing::framing_camera_for_world(&world, settings.aspect()),
    };
    Ok(LoadedScene {
        world,
        camera,
        settings,
        warnings,
        source: path.to_owned(),
    })
}
