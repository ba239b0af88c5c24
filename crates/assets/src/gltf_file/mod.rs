//! glTF 2.0 models: `.gltf` (JSON, with external or `data:` URI buffers) and
//! `.glb` (binary), through the gltf crate's document model.
//!
//! The file is parsed and validated by the gltf crate; the GLB container,
//! the buffers and every accessor are read here, with all offsets and
//! counts checked, so that path rules apply to external URIs and a
//! malformed file is an error rather than a panic. The default scene (or the
//! first) is walked from its root nodes, composing node matrices; each
//! triangle primitive of a node's mesh becomes a [`Part`] with the node's
//! world matrix (strips and fans are converted, points and lines skipped
//! with a warning). Meshes and materials used by several nodes are built
//! once and shared. Materials are mapped as described in [`material`];
//! `KHR_lights_punctual` lights and cameras as in [`lights`]. Textures,
//! skins, morph targets and animations are ignored, with a warning.

mod accessor;
mod glb;
pub(crate) mod lights;
pub(crate) mod material;
mod uri;

use std::collections::HashMap;
use std::path::Path;

use glam::{Mat4, Vec2, Vec3};
use gltf::mesh::Mode;
use umbra_scene::{Aabb, Material, Mesh, MeshData};

use crate::error::{AssetError, Location, PathRefusal};
use crate::model::{self, Dropped, Model, ModelLight, Part};
use crate::names::make_names_unique;
use crate::options::LoadOptions;
use crate::paths::{self, FileKind, Reference};

/// Loads a `.gltf` or `.glb` file.
pub(crate) fn load(file: &Path, options: &LoadOptions) -> Result<Model, AssetError> {
    let data = paths::read_bytes(file, FileKind::Model)?;
    let syntax = |at: Option<Location>, message: String| AssetError::Syntax {
        file: file.to_owned(),
        at,
        message,
    };
    let is_binary = glb::is_glb(&data)
        || file
            .extension()
            .is_some_and(|e| e.eq_ignore_ascii_case("glb"));
    let (json, bin) = if is_binary {
        let container = glb::parse(&data).map_err(|m| syntax(None, m))?;
        (container.json, container.bin)
    } else {
        (&data[..], None)
    };
    if json.iter().all(u8::is_ascii_whitespace) {
        return Err(syntax(
            None,
            if is_binary {
                "the JSON chunk is empty".into()
            } else {
                "empty file: not a glTF document".into()
            },
        ));
    }
    let root = gltf::json::Root::from_slice(json).map_err(|e| {
        let message = strip_position(&e.to_string());
        let at = Location {
            line: crate::error::saturate(e.line()),
            column: Some(crate::error::saturate(e.column())),
        };
        if is_binary {
            syntax(
                None,
                format!(
                    "invalid JSON chunk at line {}, column {}: {message}",
                    at.line,
                    e.column()
                ),
            )
        } else {
            syntax(Some(at), format!("invalid glTF JSON: {message}"))
        }
    })?;
    precheck(&root).map_err(|m| syntax(None, format!("invalid glTF: {m}")))?;
    let document = gltf::Document::from_json(root).map_err(|e| match e {
        gltf::Error::Validation(problems) => {
            let more = match problems.len() {
                0 | 1 => String::new(),
                n => format!(
                    " (and {} more problem{})",
                    n - 1,
                    if n == 2 { "" } else { "s" }
                ),
            };
            let first = problems
                .first()
                .map(|(path, error)| format!("{path}: {}", describe(error)))
                .unwrap_or_default();
            syntax(None, format!("invalid glTF: {first}{more}"))
        }
        other => syntax(None, format!("invalid glTF: {other}")),
    })?;
    let mut loader = Loader {
        file,
        document: &document,
        buffers: Vec::new(),
        meshes: HashMap::new(),
        materials: HashMap::new(),
        warnings: Vec::new(),
        textures: false,
        dropped: Vec::new(),
    };
    loader.buffers = load_buffers(file, &document, bin, options)?;
    check_image_uris(file, &document, options)?;
    loader.walk()
}

/// Checks what the gltf crate's own validation and accessors take for
/// granted (and would panic on): that every primitive attribute names an
/// existing accessor, and that every camera has the projection its type
/// names.
fn precheck(root: &gltf::json::Root) -> Result<(), String> {
    // First: a file that requires an extension this loader cannot read
    // (Draco compression, say) breaks the rules without it — a compressed
    // mesh's accessors have no buffer views — and the gltf crate would name
    // those consequences before their cause.
    let unsupported: Vec<&str> = root
        .extensions_required
        .iter()
        .map(String::as_str)
        .filter(|name| !gltf::json::extensions::ENABLED_EXTENSIONS.contains(name))
        .collect();
    if let Some(first) = unsupported.first() {
        let what = match *first {
            "KHR_draco_mesh_compression" => {
                " (Draco-compressed meshes; export the file without Draco compression)"
            }
            "EXT_meshopt_compression" => {
                " (meshopt-compressed buffers; export the file without compression)"
            }
            "KHR_mesh_quantization" => " (quantized vertex attributes)",
            "EXT_mesh_gpu_instancing" => " (instanced meshes)",
            "KHR_texture_basisu" => " (Basis Universal textures)",
            _ => "",
        };
        let more = match unsupported.len() {
            1 => String::new(),
            n => format!(" (and {} more: {})", n - 1, unsupported[1..].join(", ")),
        };
        return Err(format!(
            "the file requires the extension \"{first}\"{what}, which Umbra cannot read{more}"
        ));
    }
    for (m, mesh) in root.meshes.iter().enumerate() {
        for (p, primitive) in mesh.primitives.iter().enumerate() {
            for index in primitive.attributes.values() {
                if index.value() >= root.accessors.len() {
                    return Err(format!(
                        "meshes[{m}].primitives[{p}].attributes: accessor {} is out of range (the file has {})",
                        index.value(),
                        root.accessors.len()
                    ));
                }
            }
        }
    }
    for (c, camera) in root.cameras.iter().enumerate() {
        use gltf::json::camera::Type;
        use gltf::json::validation::Checked;
        let consistent = match camera.type_ {
            Checked::Valid(Type::Perspective) => camera.perspective.is_some(),
            Checked::Valid(Type::Orthographic) => camera.orthographic.is_some(),
            Checked::Invalid => true,
        };
        if !consistent {
            return Err(format!(
                "cameras[{c}]: its type names a projection whose parameters are missing"
            ));
        }
    }
    Ok(())
}

/// serde_json's messages end in " at line L column C"; the location is
/// reported separately.
fn strip_position(message: &str) -> String {
    match message.rfind(" at line ") {
        Some(i) => message[..i].to_owned(),
        None => message.to_owned(),
    }
}

/// A readable validation problem.
fn describe(error: &gltf::json::validation::Error) -> &'static str {
    use gltf::json::validation::Error;
    match error {
        Error::IndexOutOfBounds => {
            "index out of range (it refers to something that does not exist)"
        }
        Error::Invalid => "invalid value",
        Error::Missing => "missing required value",
        Error::Oversize => "size or offset too large",
        Error::Unsupported => "required extension not supported",
    }
}

/// The bytes of every buffer, with the path rules applied to external ones.
fn load_buffers(
    file: &Path,
    document: &gltf::Document,
    bin: Option<&[u8]>,
    options: &LoadOptions,
) -> Result<Vec<Vec<u8>>, AssetError> {
    let entity_error = |index: usize, message: String| AssetError::Entity {
        file: file.to_owned(),
        at: None,
        entity: format!("buffer {index}"),
        message,
    };
    let mut buffers = Vec::new();
    for buffer in document.buffers() {
        let index = buffer.index();
        let bytes = match buffer.source() {
            gltf::buffer::Source::Bin => bin
                .ok_or_else(|| {
                    entity_error(
                        index,
                        "refers to the GLB's BIN chunk, but the file has none".into(),
                    )
                })?
                .to_vec(),
            gltf::buffer::Source::Uri(uri) => match uri::decode_data_uri(uri) {
                Some(decoded) => decoded.map_err(|m| entity_error(index, m))?,
                None => {
                    let path = external_path(file, uri, options)?;
                    // Only the declared bytes: a buffer file's tail is
                    // never read, however long the file.
                    let length = buffer.length() as u64;
                    paths::read_prefix(&path, FileKind::Buffer, length).map_err(|inner| {
                        AssetError::Referenced {
                            file: file.to_owned(),
                            at: None,
                            entity: format!("buffer {index} (\"{uri}\")"),
                            inner: Box::new(inner),
                        }
                    })?
                }
            },
        };
        if bytes.len() < buffer.length() {
            return Err(entity_error(
                index,
                format!(
                    "holds {} bytes, but the file declares byteLength {}",
                    bytes.len(),
                    buffer.length()
                ),
            ));
        }
        buffers.push(bytes);
    }
    Ok(buffers)
}

/// Resolves an external (non-`data:`) URI under the path rules.
fn external_path(
    file: &Path,
    uri: &str,
    options: &LoadOptions,
) -> Result<std::path::PathBuf, AssetError> {
    if let Some(scheme) = uri::scheme(uri) {
        return Err(AssetError::PathRefused {
            file: file.to_owned(),
            at: None,
            reference: uri.to_owned(),
            reason: PathRefusal::Scheme(scheme.to_owned()),
        });
    }
    let decoded = uri::percent_decode(uri).map_err(|m| AssetError::Syntax {
        file: file.to_owned(),
        at: None,
        message: format!("bad URI \"{uri}\": {m}"),
    })?;
    Reference {
        file,
        base_dir: paths::folder_of(file),
        at: None,
    }
    .resolve(&decoded, options)
    .map_err(|mut error| {
        // Name the URI as the file writes it, not percent-decoded.
        if let AssetError::PathRefused { reference, .. }
        | AssetError::MissingFile { reference, .. } = &mut error
        {
            *reference = uri.to_owned();
        }
        error
    })
}

/// Images are not read (Umbra has no textures), but their URIs obey the
/// same rules as buffers', so a file cannot point outside its folder.
fn check_image_uris(
    file: &Path,
    document: &gltf::Document,
    options: &LoadOptions,
) -> Result<(), AssetError> {
    if options.allow_outside_paths {
        return Ok(());
    }
    // The JSON directly: `Image::source` unwraps fields validation allows to miss.
    for image in &document.as_json().images {
        if let Some(uri) = image.uri.as_deref() {
            if uri.starts_with("data:") {
                continue;
            }
            let refusal = match uri::scheme(uri) {
                Some(scheme) => Some(PathRefusal::Scheme(scheme.to_owned())),
                None => {
                    paths::refusal(&uri::percent_decode(uri).unwrap_or_else(|_| uri.to_owned()))
                }
            };
            if let Some(reason) = refusal {
                return Err(AssetError::PathRefused {
                    file: file.to_owned(),
                    at: None,
                    reference: uri.to_owned(),
                    reason,
                });
            }
        }
    }
    Ok(())
}

/// A node reached in the walk, with its world matrix.
struct Placed<'a> {
    node: gltf::Node<'a>,
    world: Mat4,
}

/// State of one file's conversion.
struct Loader<'a> {
    file: &'a Path,
    document: &'a gltf::Document,
    buffers: Vec<Vec<u8>>,
    /// Built meshes by (mesh, primitive) index; `None` for skipped ones.
    meshes: HashMap<(usize, usize), Option<Mesh>>,
    materials: HashMap<Option<usize>, Material>,
    warnings: Vec<String>,
    textures: bool,
    /// Primitives with nothing to draw, once each.
    dropped: Vec<Dropped>,
}

impl<'a> Loader<'a> {
    fn node_label(node: &gltf::Node<'_>) -> String {
        match node.name() {
            Some(name) if !name.is_empty() => format!("node \"{name}\""),
            _ => format!("node {}", node.index()),
        }
    }

    fn entity_error(&self, entity: String, message: String) -> AssetError {
        AssetError::Entity {
            file: self.file.to_owned(),
            at: None,
            entity,
            message,
        }
    }

    /// The nodes of the default scene (or the first), each with its world
    /// matrix, parents before children.
    fn placed_nodes(&mut self) -> Result<Vec<Placed<'a>>, AssetError> {
        let document = self.document;
        let roots: Vec<gltf::Node<'a>> = match document
            .default_scene()
            .or_else(|| document.scenes().next())
        {
            Some(scene) => scene.nodes().collect(),
            None => {
                // No scene: show every node that is nobody's child.
                let children: std::collections::HashSet<usize> = document
                    .nodes()
                    .flat_map(|n| n.children().map(|c| c.index()))
                    .collect();
                if document.nodes().len() > 0 {
                    self.warnings.push(format!(
                        "{}: the file defines no scene; showing all root nodes",
                        self.file.display()
                    ));
                }
                document
                    .nodes()
                    .filter(|n| !children.contains(&n.index()))
                    .collect()
            }
        };
        let mut placed = Vec::new();
        let mut visited = vec![false; document.nodes().len()];
        let mut stack: Vec<(gltf::Node<'a>, Mat4)> = roots
            .into_iter()
            .rev()
            .map(|n| (n, Mat4::IDENTITY))
            .collect();
        while let Some((node, parent)) = stack.pop() {
            let seen = visited.get_mut(node.index()).ok_or_else(|| {
                self.entity_error(Self::node_label(&node), "index out of range".into())
            })?;
            if *seen {
                return Err(self.entity_error(
                    Self::node_label(&node),
                    "is reached twice from the scene (a cycle, or a node with two parents)".into(),
                ));
            }
            *seen = true;
            let local = Mat4::from_cols_array_2d(&node.transform().matrix());
            if !local.is_finite() {
                return Err(
                    self.entity_error(Self::node_label(&node), "has a non-finite transform".into())
                );
            }
            let world = parent * local;
            if !world.is_finite() {
                return Err(self.entity_error(
                    Self::node_label(&node),
                    "its transform times its parents' overflows (is not finite)".into(),
                ));
            }
            let children: Vec<_> = node.children().collect();
            for child in children.into_iter().rev() {
                stack.push((child, world));
            }
            placed.push(Placed { node, world });
        }
        Ok(placed)
    }

    /// The material of a primitive, mapped once per glTF material.
    fn material(&mut self, material: gltf::Material<'_>) -> Material {
        *self.materials.entry(material.index()).or_insert_with(|| {
            self.textures |= material::has_textures(&material);
            material::map(&material)
        })
    }

    /// The mesh of one primitive, built once; `None` if it is skipped.
    fn primitive_mesh(
        &mut self,
        mesh: &gltf::Mesh<'_>,
        primitive: &gltf::Primitive<'_>,
    ) -> Result<Option<Mesh>, AssetError> {
        let key = (mesh.index(), primitive.index());
        if let Some(built) = self.meshes.get(&key) {
            return Ok(built.clone());
        }
        let label = match mesh.name() {
            Some(name) if !name.is_empty() => {
                format!("mesh \"{name}\" primitive {}", primitive.index())
            }
            _ => format!("mesh {} primitive {}", mesh.index(), primitive.index()),
        };
        let built = self.build_primitive(primitive, &label)?;
        self.meshes.insert(key, built.clone());
        Ok(built)
    }

    fn build_primitive(
        &mut self,
        primitive: &gltf::Primitive<'_>,
        label: &str,
    ) -> Result<Option<Mesh>, AssetError> {
        let fail = |message: String| AssetError::Entity {
            file: self.file.to_owned(),
            at: None,
            entity: label.to_owned(),
            message,
        };
        let mode = primitive.mode();
        if !matches!(
            mode,
            Mode::Triangles | Mode::TriangleStrip | Mode::TriangleFan
        ) {
            self.dropped.push(Dropped {
                part: label.to_owned(),
                why: format!("{}, which are not drawn", mode_name(mode)),
            });
            return Ok(None);
        }
        let positions_accessor = primitive
            .get(&gltf::Semantic::Positions)
            .ok_or_else(|| fail("has no POSITION attribute".into()))?;
        let positions: Vec<Vec3> =
            accessor::read(&positions_accessor, &self.buffers, 3, "POSITION")
                .map_err(fail)?
                .chunks_exact(3)
                .map(|p| Vec3::new(p[0] as f32, p[1] as f32, p[2] as f32))
                .collect();
        let normals = match primitive.get(&gltf::Semantic::Normals) {
            Some(a) => Some(
                accessor::read(&a, &self.buffers, 3, "NORMAL")
                    .map_err(fail)?
                    .chunks_exact(3)
                    .map(|n| Vec3::new(n[0] as f32, n[1] as f32, n[2] as f32))
                    .collect::<Vec<_>>(),
            ),
            None => None,
        };
        let uvs = match primitive.get(&gltf::Semantic::TexCoords(0)) {
            Some(a) => Some(
                accessor::read(&a, &self.buffers, 2, "TEXCOORD_0")
                    .map_err(fail)?
                    .chunks_exact(2)
                    .map(|t| Vec2::new(t[0] as f32, t[1] as f32))
                    .collect::<Vec<_>>(),
            ),
            None => None,
        };
        let indices: Vec<u32> = match primitive.indices() {
            Some(a) => accessor::read_indices(&a, &self.buffers, "indices").map_err(fail)?,
            None => (0..positions.len() as u32).collect(),
        };
        let triangles = triangles(mode, &indices).map_err(fail)?;
        let indices_len = indices.len();
        let data = MeshData::new(positions, normals, uvs, triangles).map_err(|error| {
            AssetError::Mesh {
                file: self.file.to_owned(),
                mesh: label.to_owned(),
                error,
            }
        })?;
        // After MeshData's checks: a non-finite position is malformed
        // data, an error, not a part with nothing to draw.
        if !data
            .triangles()
            .iter()
            .any(|&t| model::has_area(data.positions(), t))
        {
            let why = match data.triangles().len() {
                0 => format!(
                    "{} of {} vertices makes no triangle",
                    mode_name(mode),
                    indices_len
                ),
                n => model::zero_area(n, "triangle"),
            };
            self.dropped.push(Dropped {
                part: label.to_owned(),
                why,
            });
            return Ok(None);
        }
        if data.repaired_normals() > 0 {
            self.warnings.push(format!(
                "{}: {label}: {} normal(s) were zero or not finite and were recomputed",
                self.file.display(),
                data.repaired_normals()
            ));
        }
        Ok(Some(Mesh::new(data)))
    }

    /// Converts the whole file.
    fn walk(mut self) -> Result<Model, AssetError> {
        let file = self.file;
        let document = self.document;
        let placed: Vec<(gltf::Node<'a>, Mat4)> = self
            .placed_nodes()?
            .into_iter()
            .map(|p| (p.node, p.world))
            .collect();
        let mut parts = Vec::new();
        for (node, world) in &placed {
            let Some(mesh) = node.mesh() else { continue };
            let node_name = match node.name() {
                Some(name) if !name.is_empty() => name.to_owned(),
                _ => mesh
                    .name()
                    .filter(|n| !n.is_empty())
                    .map_or_else(|| format!("node[{}]", node.index()), str::to_owned),
            };
            let primitive_count = mesh.primitives().len();
            for primitive in mesh.primitives() {
                let Some(built) = self.primitive_mesh(&mesh, &primitive)? else {
                    continue;
                };
                let material = self.material(primitive.material());
                let double_sided = primitive.material().double_sided();
                let name = if primitive_count == 1 {
                    node_name.clone()
                } else {
                    format!("{node_name}/{}", primitive.index())
                };
                let (mesh, local) = if world.determinant() < 0.0 {
                    // Mirrored: bake, so the winding (and the Transform) stays positive.
                    let baked =
                        crate::model::bake(&built, *world).map_err(|error| AssetError::Mesh {
                            file: file.to_owned(),
                            mesh: name.clone(),
                            error,
                        })?;
                    (Mesh::new(baked), Mat4::IDENTITY)
                } else {
                    (built, *world)
                };
                parts.push(Part {
                    name,
                    mesh,
                    material,
                    double_sided,
                    local,
                });
            }
        }
        make_names_unique(&mut parts);

        let bounds = Aabb::around(parts.iter().flat_map(|p| {
            p.mesh
                .bounds()
                .map(|b| b.corners().map(|c| p.local.transform_point3(c)))
                .into_iter()
                .flatten()
        }));
        let (centre, radius) = bounds.map_or((Vec3::ZERO, 1.0), |b| (b.center(), b.radius()));

        let mut lights = Vec::new();
        let mut camera = None;
        let mut cameras = 0;
        for (node, world) in &placed {
            let label = Self::node_label(node);
            if let Some(light) = node.light() {
                let component =
                    lights::map_light(&light, *world, centre, radius).map_err(|error| {
                        AssetError::Invalid {
                            file: file.to_owned(),
                            at: None,
                            entity: format!("{label} light"),
                            error,
                        }
                    })?;
                let name = node
                    .name()
                    .or(light.name())
                    .filter(|n| !n.is_empty())
                    .map_or_else(|| format!("light[{}]", light.index()), str::to_owned);
                lights.push((name, component));
            }
            if let Some(gltf_camera) = node.camera() {
                cameras += 1;
                if camera.is_none() {
                    let mapped =
                        lights::map_camera(&gltf_camera, *world, centre).map_err(|error| {
                            AssetError::Invalid {
                                file: file.to_owned(),
                                at: None,
                                entity: format!("{label} camera"),
                                error,
                            }
                        })?;
                    camera = Some((label, mapped));
                }
            }
        }
        let exposure = lights::exposure(lights.iter().map(|(_, mapped)| mapped.illuminance));
        let lights: Vec<ModelLight> = lights
            .into_iter()
            .map(|(name, mapped)| ModelLight {
                name,
                light: mapped.light.scaled(exposure),
            })
            .collect();
        if cameras > 1 {
            if let Some((label, _)) = &camera {
                self.warnings.push(format!(
                    "{}: {cameras} cameras in the scene; using the first, on {label}",
                    file.display()
                ));
            }
        }
        model::require_something_to_draw(
            file,
            parts.len(),
            &self.dropped,
            "no node of the scene has a mesh",
            &mut self.warnings,
        )?;
        if self.textures {
            self.warnings.push(format!(
                "{}: textures are ignored (Umbra shades with material factors only)",
                file.display()
            ));
        }
        if let Some(ignored) = ignored_features(document) {
            self.warnings
                .push(format!("{}: ignored: {ignored}", file.display()));
        }
        if document.skins().len() > 0
            || document.animations().len() > 0
            || document.meshes().any(|m| m.weights().is_some())
        {
            self.warnings.push(format!(
                "{}: animations, skins and morph targets are ignored; meshes are shown in their rest pose",
                file.display()
            ));
        }
        Ok(Model {
            parts,
            lights,
            camera,
            warnings: self.warnings,
        })
    }
}

/// What the file uses that the loader does not draw (beyond textures,
/// animations and the extensions it requires, which have warnings or
/// errors of their own), for one warning: nothing real files use may be
/// dropped silently.
fn ignored_features(document: &gltf::Document) -> Option<String> {
    let materials: Vec<gltf::Material<'_>> = document.materials().collect();
    let count =
        |test: &dyn Fn(&gltf::Material<'_>) -> bool| materials.iter().filter(|m| test(m)).count();
    let emissive = count(&|m| m.emissive_factor().iter().any(|&c| c > 0.0));
    let alpha = count(&|m| m.alpha_mode() != gltf::material::AlphaMode::Opaque);
    let coloured = document
        .meshes()
        .flat_map(|m| m.primitives())
        .filter(|p| {
            p.attributes()
                .any(|(semantic, _)| matches!(semantic, gltf::Semantic::Colors(_)))
        })
        .count();
    let mut ignored = Vec::new();
    let plural = |n: usize, what: &str| format!("{n} {what}{}", if n == 1 { "" } else { "s" });
    if emissive > 0 {
        ignored.push(format!("emission ({})", plural(emissive, "material")));
    }
    if alpha > 0 {
        ignored.push(format!(
            "alpha MASK and BLEND, drawn opaque ({})",
            plural(alpha, "material")
        ));
    }
    if coloured > 0 {
        ignored.push(format!(
            "vertex colours COLOR_0 ({})",
            plural(coloured, "primitive")
        ));
    }
    // Extensions used (not required: those are errors) that nothing here
    // reads; the lights are read.
    let unread: Vec<&str> = document
        .extensions_used()
        .filter(|name| *name != "KHR_lights_punctual")
        .collect();
    if !unread.is_empty() {
        ignored.push(format!("the extensions {}", unread.join(", ")));
    }
    (!ignored.is_empty()).then(|| ignored.join("; "))
}

/// Triangles from an index list in the given mode (triangle lists, strips
/// and fans), front faces counter-clockwise.
/// What a primitive of `mode` is made of, for messages.
fn mode_name(mode: Mode) -> &'static str {
    match mode {
        Mode::Points => "points",
        Mode::Lines => "lines",
        Mode::LineLoop => "a line loop",
        Mode::LineStrip => "a line strip",
        Mode::Triangles => "triangles",
        Mode::TriangleStrip => "a triangle strip",
        Mode::TriangleFan => "a triangle fan",
    }
}

fn triangles(mode: Mode, indices: &[u32]) -> Result<Vec<[u32; 3]>, String> {
    match mode {
        Mode::Triangles => {
            if indices.len() % 3 != 0 {
                return Err(format!(
                    "{} indices do not form whole triangles (a multiple of 3)",
                    indices.len()
                ));
            }
            Ok(indices
                .chunks_exact(3)
                .map(|t| [t[0], t[1], t[2]])
                .collect())
        }
        Mode::TriangleStrip => Ok(indices
            .windows(3)
            .enumerate()
            .map(|(i, w)| {
                if i % 2 == 0 {
                    [w[0], w[1], w[2]]
                } else {
                    [w[1], w[0], w[2]]
                }
            })
            .collect()),
        Mode::TriangleFan => Ok(match indices.split_first() {
            Some((&first, rest)) => rest.windows(2).map(|w| [first, w[0], w[1]]).collect(),
            None => Vec::new(),
        }),
        _ => Ok(Vec::new()),
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// One triangle's positions as a base64 data URI (36 bytes).
    const TRIANGLE: &str =
        "data:application/octet-stream;base64,AAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAAAAAAAAgD8AAAAA";

    /// A one-triangle document with `nodes`, `scenes` and extra top-level
    /// members spliced in.
    fn triangle_gltf(nodes: &str, scenes: &str, extra: &str) -> String {
        format!(
            r#"{{"asset": {{"version": "2.0"}}, "scenes": {scenes}, "nodes": {nodes},
               "meshes": [{{"primitives": [{{"attributes": {{"POSITION": 0}}}}]}}],
               "accessors": [{{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3",
                              "min": [0, 0, 0], "max": [1, 1, 0]}}],
               "bufferViews": [{{"buffer": 0, "byteLength": 36}}],
               "buffers": [{{"byteLength": 36, "uri": "{TRIANGLE}"}}]{extra}}}"#
        )
    }

    /// Loads `text` as the file `name` in a scratch folder of its own.
    fn load_text(name: &str, text: &[u8]) -> Result<Model, AssetError> {
        static NEXT: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
        let n = NEXT.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        let dir = crate::tests::scratch_dir(&format!("gltf-case-{n}"));
        let path = dir.join(name);
        std::fs::write(&path, text).unwrap();
        load(&path, &LoadOptions::default())
    }

    /// What a file uses and the loader does not draw is named in one
    /// warning, never dropped silently.
    #[test]
    fn unread_features_are_named_in_a_warning() {
        let one = r#"[{"nodes": [0]}]"#;
        let text = triangle_gltf(
            "[{\"mesh\": 0}]",
            one,
            r#", "materials": [{"emissiveFactor": [1, 0.5, 0]}, {"alphaMode": "MASK"}, {"alphaMode": "BLEND", "emissiveFactor": [0, 0, 1]}], "extensionsUsed": ["KHR_materials_clearcoat", "KHR_lights_punctual"]"#,
        )
        .replace(
            r#""attributes": {"POSITION": 0}}"#,
            r#""attributes": {"POSITION": 0, "COLOR_0": 0}, "material": 2}"#,
        );
        let model = load_text("case.gltf", text.as_bytes()).unwrap();
        let ignored: Vec<&String> = model
            .warnings
            .iter()
            .filter(|w| w.contains("ignored: "))
            .collect();
        assert_eq!(ignored.len(), 1, "{:?}", model.warnings);
        assert!(
            ignored[0].ends_with(
                "case.gltf: ignored: emission (2 materials); alpha MASK and BLEND, drawn opaque (2 materials); vertex colours COLOR_0 (1 primitive); the extensions KHR_materials_clearcoat"
            ),
            "{}",
            ignored[0]
        );
        // A file that uses none of them has no such warning.
        let plain = load_text(
            "case.gltf",
            triangle_gltf("[{\"mesh\": 0}]", one, "").as_bytes(),
        )
        .unwrap();
        assert!(plain.warnings.iter().all(|w| !w.contains("ignored: ")));
    }

    #[test]
    fn structural_problems_are_errors_naming_the_node_or_buffer() {
        let one = r#"[{"nodes": [0]}]"#;
        let cases = [
            (
                triangle_gltf(r#"[{"mesh": 0, "children": [0]}]"#, one, ""),
                "node 0: is reached twice",
            ),
            (
                triangle_gltf(
                    r#"[{"name": "a", "mesh": 0, "children": [1]}, {"children": [1]}]"#,
                    one,
                    "",
                ),
                "node 1: is reached twice",
            ),
            (
                triangle_gltf(
                    r#"[{"mesh": 0, "camera": 0}]"#,
                    one,
                    r#", "cameras": [{"type": "perspective", "orthographic": {"xmag": 1, "ymag": 1, "znear": 0, "zfar": 1}}]"#,
                ),
                "cameras[0]: its type names a projection whose parameters are missing",
            ),
            (
                triangle_gltf(
                    r#"[{"name": "eye", "mesh": 0, "camera": 0}]"#,
                    one,
                    r#", "cameras": [{"type": "perspective", "perspective": {"yfov": 3.5, "znear": 0.1}}]"#,
                ),
                "node \"eye\" camera: fov_y_deg",
            ),
            (
                triangle_gltf(
                    r#"[{"mesh": 0, "matrix": [1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1e39]}]"#,
                    one,
                    "",
                ),
                "node 0: has a non-finite transform",
            ),
            (
                triangle_gltf("[{\"mesh\": 0}]", one, "")
                    .replace("\"byteLength\": 36, \"uri\"", "\"byteLength\": 99, \"uri\""),
                "buffer 0: holds 36 bytes, but the file declares byteLength 99",
            ),
            (
                triangle_gltf("[{\"mesh\": 0}]", one, "")
                    .replace(TRIANGLE, "data:application/octet-stream;base64,AA!A"),
                "buffer 0: invalid base64",
            ),
            (
                triangle_gltf("[{\"mesh\": 0}]", one, "")
                    .replace(TRIANGLE, "http://example.com/x.bin"),
                "refusing path \"http://example.com/x.bin\": \"http:\" URIs are not read",
            ),
            (
                triangle_gltf(
                    "[{\"mesh\": 0}]",
                    one,
                    r#", "images": [{"uri": "/etc/textures/x.png"}]"#,
                ),
                "refusing path \"/etc/textures/x.png\": absolute",
            ),
            (
                triangle_gltf(
                    "[{\"mesh\": 0}]",
                    one,
                    r#", "extensionsRequired": ["KHR_draco_mesh_compression"], "extensionsUsed": ["KHR_draco_mesh_compression"]"#,
                ),
                "the file requires the extension \"KHR_draco_mesh_compression\" (Draco-compressed meshes; export the file without Draco compression), which Umbra cannot read",
            ),
            // As a Draco file really is: the compressed mesh's accessors
            // have no buffer view, which the gltf crate would report first.
            (
                triangle_gltf(
                    "[{\"mesh\": 0}]",
                    one,
                    r#", "extensionsRequired": ["KHR_draco_mesh_compression", "EXT_meshopt_compression"], "extensionsUsed": ["KHR_draco_mesh_compression", "EXT_meshopt_compression"]"#,
                )
                .replace("\"bufferView\": 0, ", ""),
                "invalid glTF: the file requires the extension \"KHR_draco_mesh_compression\" (Draco-compressed meshes; export the file without Draco compression), which Umbra cannot read (and 1 more: EXT_meshopt_compression)",
            ),
            (
                triangle_gltf("[{}]", one, ""),
                "nothing to draw: no node of the scene has a mesh",
            ),
            (
                triangle_gltf("[{\"mesh\": 0}]", "[{\"nodes\": [4]}]", ""),
                "index out of range",
            ),
        ];
        for (text, needle) in cases {
            let message = load_text("case.gltf", text.as_bytes())
                .unwrap_err()
                .to_string();
            assert!(message.contains("case.gltf"), "{message}");
            assert!(message.contains(needle), "{message}\nlacks {needle:?}");
        }
    }

    #[test]
    fn glb_buffers_come_from_the_bin_chunk() {
        let json = triangle_gltf("[{\"mesh\": 0}]", r#"[{"nodes": [0]}]"#, "")
            .replace(&format!(", \"uri\": \"{TRIANGLE}\""), "");
        let bin = crate::gltf_file::uri::decode_data_uri(TRIANGLE)
            .unwrap()
            .unwrap();
        let model = load_text("case.glb", &glb::build(json.as_bytes(), &bin)).unwrap();
        assert_eq!(model.parts[0].mesh.positions()[1], Vec3::X);
        let message = load_text("case.glb", &glb::build(json.as_bytes(), &[]))
            .unwrap_err()
            .to_string();
        assert!(
            message.contains("buffer 0: refers to the GLB's BIN chunk, but the file has none"),
            "{message}"
        );
    }

    #[test]
    fn what_is_skipped_is_said_once() {
        let text = triangle_gltf(
            "[{\"mesh\": 0}, {\"mesh\": 1}]",
            r#"[{"nodes": [0, 1]}]"#,
            "",
        )
        .replace(
            r#""meshes": [{"primitives": [{"attributes": {"POSITION": 0}}]}]"#,
            r#""meshes": [{"primitives": [{"attributes": {"POSITION": 0}}, {"attributes": {"POSITION": 0}, "mode": 1}]},
                          {"primitives": [{"attributes": {"POSITION": 0}, "mode": 0}]}]"#,
        );
        let model = load_text("case.gltf", text.as_bytes()).unwrap();
        assert_eq!(model.parts.len(), 1);
        assert_eq!(model.warnings.len(), 1, "{:?}", model.warnings);
        assert!(
            model.warnings[0].ends_with(
                "dropped 2 part(s) with nothing to draw: mesh 0 primitive 1 (lines, which are not \
                 drawn); mesh 1 primitive 0 (points, which are not drawn)"
            ),
            "{}",
            model.warnings[0]
        );
        // No scene at all: the root nodes are shown, with a warning.
        let text = triangle_gltf("[{\"mesh\": 0}]", "[]", "");
        let model = load_text("case.gltf", text.as_bytes()).unwrap();
        assert_eq!(model.parts.len(), 1);
        assert!(model.warnings[0].contains("defines no scene"));
    }

    #[test]
    fn strips_and_fans_become_counter_clockwise_triangles() {
        assert_eq!(
            triangles(Mode::TriangleStrip, &[0, 1, 2, 3]).unwrap(),
            [[0, 1, 2], [2, 1, 3]]
        );
        assert_eq!(
            triangles(Mode::TriangleFan, &[0, 1, 2, 3]).unwrap(),
            [[0, 1, 2], [0, 2, 3]]
        );
        assert!(
            triangles(Mode::Triangles, &[0, 1, 2, 3])
                .unwrap_err()
                .contains("4 indices")
        );
        assert!(triangles(Mode::TriangleFan, &[]).unwrap().is_empty());
    }
}
