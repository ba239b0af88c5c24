//! Wavefront OBJ models (with MTL material libraries), read through tobj.
//!
//! Before tobj sees a file, a checking pass walks it line by line: it
//! rejects what tobj would panic on or report without a location (a face
//! index of 0, an index past the vertices, a relative index before the
//! first vertex, a non-finite position, a truncated line), naming the line
//! and the face or vertex; it comments out polylines (`l`), which are not
//! surfaces. tobj then builds single-index meshes, one per object, group and
//! material, without triangulating: faces with more than three corners go
//! through [`umbra_raster::triangulate_polygon_3d`] (ear clipping in the
//! plane of the face's Newell normal, so concave faces come out right —
//! tobj's own fan does not). Faces that cannot be triangulated (zero area,
//! fewer than three distinct corners) are skipped with one warning per file.
//! Missing normals are computed smooth, split where faces meet at more than
//! a crease angle of 60° (`crease.rs`). The MTL mapping
//! is described in the `mtl` module (and `SCENE_FORMAT.md`).

use std::cell::RefCell;
use std::path::Path;

use glam::{Mat4, Vec2, Vec3};
use umbra_scene::{Material, Mesh, MeshData};

use crate::crease::{self, DEFAULT_CREASE_DEG};
use crate::error::{AssetError, Location};
use crate::model::{self, Dropped, Model, Part};
use crate::mtl;
use crate::names::make_names_unique;
use crate::options::LoadOptions;
use crate::paths::{self, FileKind, Reference};

/// One face of the file with at least three corners, in file order.
#[derive(Debug, Clone, Copy)]
struct FaceRecord {
    /// Its line.
    line: usize,
    /// Its 1-based number among the file's `f` lines.
    number: usize,
    /// How many corners it has.
    corners: usize,
}

/// What the checking pass learned.
#[derive(Debug, Default)]
struct Scan {
    /// The file as tobj will see it (same line count).
    text: String,
    /// Faces with three or more corners.
    faces: Vec<FaceRecord>,
    /// Faces with one or two corners (points and lines), which are skipped.
    short_faces: usize,
    /// Polyline (`l`) statements, which are skipped.
    polylines: usize,
    /// Faces whose corners refer to a normal past the end of the file's
    /// normals: read without their normals (which are then computed).
    past_normals: Vec<FaceRecord>,
    /// The file's normals, for that warning.
    normal_count: usize,
    /// `usemtl` names with their lines.
    used_materials: Vec<(usize, String)>,
}

/// Element counts of the file, for resolving indices.
#[derive(Debug, Default, Clone, Copy)]
struct Counts {
    positions: usize,
    texcoords: usize,
    normals: usize,
}

/// Parses the numbers of a `v`, `vt` or `vn` line.
fn numbers<'a>(words: impl Iterator<Item = &'a str>, what: &str) -> Result<Vec<f32>, String> {
    words
        .map(|w| {
            w.parse::<f32>()
                .map_err(|_| format!("{what}: \"{w}\" is not a number"))
        })
        .collect()
}

/// The plural of the element kinds faces refer to.
fn plural(what: &str) -> &str {
    match what {
        "vertex" => "vertices",
        "normal" => "normals",
        _ => "texture coordinates",
    }
}

/// Resolves one index of a face corner (1-based, or negative = relative to
/// the end so far) to a 0-based one, checking it against `total`.
fn resolve_index(
    written: &str,
    so_far: usize,
    total: usize,
    face: usize,
    what: &str,
) -> Result<usize, String> {
    let value: i64 = written
        .parse()
        .map_err(|_| format!("face {face}: \"{written}\" is not a valid {what} index"))?;
    let index = match value {
        0 => {
            return Err(format!(
                "face {face} uses {what} index 0, but OBJ indices start at 1"
            ));
        }
        v if v > 0 => (v - 1) as u64,
        v => {
            let back = v.unsigned_abs();
            if back > so_far as u64 {
                return Err(format!(
                    "face {face} uses relative {what} index {v}, but only {so_far} {} precede it",
                    plural(what)
                ));
            }
            so_far as u64 - back
        }
    };
    if index >= total as u64 {
        let (kind, verb) = if total == 1 {
            (what, "exists")
        } else {
            (plural(what), "exist")
        };
        return Err(format!(
            "face {face} refers to {what} {}, but only {total} {kind} {verb}",
            index + 1
        ));
    }
    Ok(index as usize)
}

/// The checking pass (see the module docs). Errors carry the line.
fn scan(text: &str) -> Result<Scan, (Location, String)> {
    // Indices may point forwards (tobj resolves them when an object ends),
    // so absolute ones are checked against the whole file's counts.
    let mut totals = Counts::default();
    for line in text.lines() {
        match line.split_whitespace().next() {
            Some("v") => totals.positions += 1,
            Some("vt") => totals.texcoords += 1,
            Some("vn") => totals.normals += 1,
            _ => {}
        }
    }
    let mut out = Scan {
        text: String::with_capacity(text.len() + 64),
        ..Scan::default()
    };
    out.normal_count = totals.normals;
    let mut so_far = Counts::default();
    let mut face_number = 0;
    for (index, raw_line) in text.lines().enumerate() {
        let line_number = index + 1;
        let at = Location::line(line_number);
        let line = raw_line.trim();
        let mut words = line.split_whitespace();
        let keyword = words.next().unwrap_or("");
        let rest = line[keyword.len()..].trim();
        match keyword {
            "v" => {
                so_far.positions += 1;
                let vertex = so_far.positions;
                let what = format!("vertex {vertex}");
                let values = numbers(words, &what).map_err(|e| (at, e))?;
                let position = match values[..] {
                    [x, y, z] | [x, y, z, _, _, _] => Vec3::new(x, y, z),
                    [x, y, z, w] if w != 0.0 => Vec3::new(x, y, z) / w,
                    [_, _, _, _] => return Err((at, format!("{what} has w = 0"))),
                    _ => {
                        return Err((
                            at,
                            format!(
                                "{what} has {} numbers; expected x y z, x y z w or x y z r g b",
                                values.len()
                            ),
                        ));
                    }
                };
                if !position.is_finite() {
                    return Err((at, format!("{what} has a non-finite position {position}")));
                }
                out.text.push_str(line);
            }
            "vt" | "vn" => {
                let (what, needed) = if keyword == "vt" {
                    so_far.texcoords += 1;
                    (format!("texture coordinate {}", so_far.texcoords), 2)
                } else {
                    so_far.normals += 1;
                    (format!("normal {}", so_far.normals), 3)
                };
                let values = numbers(words, &what).map_err(|e| (at, e))?;
                if !(needed..=3).contains(&values.len()) {
                    return Err((
                        at,
                        format!("{what} has {} numbers, expected {needed}", values.len()),
                    ));
                }
                out.text.push_str(line);
            }
            "f" => {
                face_number += 1;
                let mut corners = 0;
                let mut normal_past_end = false;
                let corner_words: Vec<&str> = words.collect();
                for &corner in &corner_words {
                    corners += 1;
                    let parts: Vec<&str> = corner.split('/').collect();
                    if parts.len() > 3 {
                        return Err((
                            at,
                            format!(
                                "face {face_number}: \"{corner}\" is not v, v/vt, v//vn or v/vt/vn"
                            ),
                        ));
                    }
                    let kinds = [
                        ("vertex", so_far.positions, totals.positions),
                        ("texture coordinate", so_far.texcoords, totals.texcoords),
                        ("normal", so_far.normals, totals.normals),
                    ];
                    if parts[0].is_empty() {
                        return Err((
                            at,
                            format!("face {face_number}: corner \"{corner}\" has no vertex index"),
                        ));
                    }
                    for (k, (part, (what, so_far, total))) in parts.iter().zip(kinds).enumerate() {
                        if part.is_empty() {
                            continue;
                        }
                        // A normal index past the end (a common exporter
                        // slip) costs the face its normals, not the file.
                        if k == 2 && part.parse::<u64>().is_ok_and(|v| v as usize > total) {
                            normal_past_end = true;
                            continue;
                        }
                        resolve_index(part, so_far, total, face_number, what)
                            .map_err(|e| (at, e))?;
                    }
                }
                let record = FaceRecord {
                    line: line_number,
                    number: face_number,
                    corners,
                };
                if corners < 3 {
                    out.short_faces += 1;
                    out.text.push_str("# ");
                } else {
                    out.faces.push(record);
                }
                if normal_past_end {
                    // The face again, each corner without its normal.
                    out.past_normals.push(record);
                    out.text.push('f');
                    for corner in &corner_words {
                        let mut parts = corner.split('/');
                        let (v, vt) = (parts.next().unwrap_or(""), parts.next().unwrap_or(""));
                        out.text.push(' ');
                        out.text.push_str(v);
                        if !vt.is_empty() {
                            out.text.push('/');
                            out.text.push_str(vt);
                        }
                    }
                } else {
                    out.text.push_str(line);
                }
            }
            "l" => {
                out.polylines += 1;
                out.text.push_str("# ");
                out.text.push_str(line);
            }
            "mtllib" | "usemtl" | "o" | "g" => {
                if rest.is_empty() && keyword != "o" && keyword != "g" {
                    let what = if keyword == "mtllib" {
                        "a file name"
                    } else {
                        "a material name"
                    };
                    return Err((at, format!("{keyword} needs {what}")));
                }
                if keyword == "usemtl" {
                    out.used_materials.push((line_number, rest.to_owned()));
                }
                // One space after the keyword: tobj splits at the first ' '.
                out.text.push_str(keyword);
                out.text.push(' ');
                out.text.push_str(rest);
            }
            "#" | "" => out.text.push_str(line),
            // Everything else (s, p, vp, curves, ...) tobj ignores anyway.
            _ => {
                out.text.push_str("# ");
                out.text.push_str(line);
            }
        }
        out.text.push('\n');
    }
    Ok(out)
}

/// Material libraries loaded while tobj parses the OBJ.
#[derive(Default)]
struct Libraries {
    /// Mapped materials, in tobj's order (its material ids index this).
    materials: Vec<Material>,
    /// Names of the materials, in the same order.
    names: Vec<String>,
    /// Warnings from the libraries.
    warnings: Vec<String>,
    /// The first error, which aborts the load.
    error: Option<AssetError>,
}

/// Loads one MTL library named in `obj_file` (the tobj callback).
fn load_library(
    obj_file: &Path,
    written: &Path,
    options: &LoadOptions,
    libraries: &RefCell<Libraries>,
) -> tobj::MTLLoadResult {
    let result = (|| -> Result<_, AssetError> {
        let reference = Reference {
            file: obj_file,
            base_dir: paths::folder_of(obj_file),
            at: None,
        };
        let written = written.to_string_lossy();
        // A library that is not there (a model shared without its .mtl,
        // common) leaves the default material, with a word; a path the
        // rules refuse is still an error.
        let mtl_file = match reference.resolve(&written, options) {
            Err(AssetError::MissingFile { resolved, .. }) => {
                libraries.borrow_mut().warnings.push(format!(
                    "{}: mtllib \"{written}\": no such material library (looked for {}); its materials are the default material",
                    obj_file.display(),
                    resolved.display()
                ));
                return Ok(Default::default());
            }
            resolved => resolved?,
        };
        // The library's own errors name it; the chain names the OBJ too.
        let referenced = |inner: AssetError| AssetError::Referenced {
            file: obj_file.to_owned(),
            at: None,
            entity: format!("mtllib \"{written}\""),
            inner: Box::new(inner),
        };
        let text = paths::read_text(&mtl_file, FileKind::MaterialLibrary).map_err(referenced)?;
        let sanitized = mtl::sanitize(&text).map_err(|(at, message)| {
            referenced(AssetError::Syntax {
                file: mtl_file.clone(),
                at: Some(at),
                message,
            })
        })?;
        let (materials, names) = tobj::load_mtl_buf(&mut sanitized.as_bytes()).map_err(|e| {
            referenced(AssetError::Syntax {
                file: mtl_file.clone(),
                at: None,
                message: format!("not a valid material library: {e}"),
            })
        })?;
        let mut report = mtl::MappingReport::default();
        let mut libraries = libraries.borrow_mut();
        for m in &materials {
            libraries.materials.push(mtl::map_material(m, &mut report));
            libraries.names.push(m.name.clone());
        }
        libraries.warnings.extend(report.warnings(&mtl_file));
        Ok((materials, names))
    })();
    result.map_err(|error| {
        libraries.borrow_mut().error.get_or_insert(error);
        tobj::LoadError::GenericFailure
    })
}

/// Loads an OBJ file and the MTL libraries it names.
pub(crate) fn load(file: &Path, options: &LoadOptions) -> Result<Model, AssetError> {
    let text = paths::read_text(file, FileKind::Model)?;
    let syntax = |at: Option<Location>, message: String| AssetError::Syntax {
        file: file.to_owned(),
        at,
        message,
    };
    let scan = scan(&text).map_err(|(at, message)| syntax(Some(at), message))?;
    if scan.faces.is_empty() {
        let message = if text.trim().is_empty() {
            "empty file: an OBJ model needs vertices (v) and faces (f)"
        } else {
            "no faces: the file holds no surface to draw (no f line with three or more corners)"
        };
        return Err(syntax(None, message.into()));
    }
    let libraries = RefCell::new(Libraries::default());
    let tobj_options = tobj::LoadOptions {
        single_index: true,
        triangulate: false,
        ignore_points: true,
        ignore_lines: true,
    };
    let loaded = tobj::load_obj_buf(&mut scan.text.as_bytes(), &tobj_options, |written| {
        load_library(file, written, options, &libraries)
    });
    let libraries = libraries.into_inner();
    if let Some(error) = libraries.error {
        return Err(error);
    }
    let (models, _) = loaded.map_err(|e| syntax(None, format!("malformed OBJ: {e}")))?;

    let mut warnings = libraries.warnings;
    for (line, name) in &scan.used_materials {
        if !libraries.names.contains(name) {
            warnings.push(format!(
                "{}:{line}: usemtl \"{name}\": no such material in the file's material libraries; using the default material",
                file.display()
            ));
        }
    }
    if let Some(first) = scan.past_normals.first() {
        warnings.push(format!(
            "{}:{}: {} face(s) refer to normals past the end (the file has {}); they are read without normals, which are computed; the first is face {}",
            file.display(),
            first.line,
            scan.past_normals.len(),
            scan.normal_count,
            first.number
        ));
    }
    if scan.short_faces > 0 || scan.polylines > 0 {
        warnings.push(format!(
            "{}: skipped {} face(s) with fewer than three corners and {} polyline(s): only surfaces are drawn",
            file.display(),
            scan.short_faces,
            scan.polylines
        ));
    }

    let mut parts = Vec::new();
    let mut face_cursor = 0;
    let mut degenerate: Vec<FaceRecord> = Vec::new();
    // Faces that cross themselves in every projection, with the triangles
    // each lost.
    let mut crossed: Vec<(FaceRecord, usize)> = Vec::new();
    // Faces kept whole with a triangle facing against the rest (quads
    // folded past every projection).
    let mut folded: Vec<FaceRecord> = Vec::new();
    let mut dropped: Vec<Dropped> = Vec::new();
    let mut repaired_normals = 0;
    for model in &models {
        let mesh = &model.mesh;
        if mesh.indices.is_empty() {
            continue;
        }
        let positions: Vec<Vec3> = mesh
            .positions
            .chunks_exact(3)
            .map(|p| Vec3::new(p[0], p[1], p[2]))
            .collect();
        let normals = (mesh.normals.len() == mesh.positions.len()).then(|| {
            mesh.normals
                .chunks_exact(3)
                .map(|n| Vec3::new(n[0], n[1], n[2]))
                .collect::<Vec<_>>()
        });
        if normals.is_none() && !mesh.normals.is_empty() {
            warnings.push(format!(
                "{}: object \"{}\" gives normals for only some corners; all its normals are computed instead",
                file.display(),
                model.name
            ));
        }
        let uvs = (mesh.texcoords.len() / 2 == positions.len() && mesh.texcoords.len() % 2 == 0)
            .then(|| {
                mesh.texcoords
                    .chunks_exact(2)
                    .map(|t| Vec2::new(t[0], t[1]))
                    .collect::<Vec<_>>()
            });

        let mut triangles = Vec::new();
        let arities: Vec<u32> = if mesh.face_arities.is_empty() {
            vec![3; mesh.indices.len() / 3]
        } else {
            mesh.face_arities.clone()
        };
        let mut offset = 0;
        for &arity in &arities {
            let arity = arity as usize;
            let record = scan.faces.get(face_cursor).copied();
            face_cursor += 1;
            let Some(corners) = mesh.indices.get(offset..offset + arity) else {
                return Err(syntax(None, "malformed OBJ: face data ends early".into()));
            };
            offset += arity;
            if arity == 3 {
                triangles.push([corners[0], corners[1], corners[2]]);
                continue;
            }
            let points: Vec<Vec3> = corners
                .iter()
                .map(|&i| positions.get(i as usize).copied().unwrap_or(Vec3::NAN))
                .collect();
            let face = umbra_raster::triangulate_face_3d(&points).ok();
            let mapped: Option<Vec<[u32; 3]>> = face.as_ref().and_then(|face| {
                face.triangles
                    .iter()
                    .map(|t| {
                        let [a, b, c] = t.map(|k| corners.get(k as usize).copied());
                        Some([a?, b?, c?])
                    })
                    .collect()
            });
            let record = record.filter(|r| r.corners == arity);
            match (mapped, face) {
                (Some(mapped), Some(face)) => {
                    triangles.extend(mapped);
                    if face.missing() > 0 {
                        crossed.extend(record.map(|r| (r, face.missing())));
                    }
                    if face.facing_away > 0 {
                        folded.extend(record);
                    }
                }
                _ => degenerate.extend(record),
            }
        }

        let material = mesh
            .material_id
            .and_then(|id| libraries.materials.get(id).copied())
            .unwrap_or_default();
        let material_name = mesh.material_id.and_then(|id| libraries.names.get(id));
        let base = if model.name.is_empty() || model.name == "unnamed_object" {
            "mesh".to_owned()
        } else {
            model.name.clone()
        };
        let name = match material_name {
            Some(m) => format!("{base}/{m}"),
            None => base,
        };
        // Without normals: smooth ones, split at the crease angle
        // (crease.rs), so hard edges stay hard. (Indices out of range are
        // left to MeshData's error.)
        let in_range = triangles
            .iter()
            .all(|t| t.iter().all(|&i| (i as usize) < positions.len()));
        let (positions, normals, uvs, triangles) = match normals {
            None if in_range => {
                let creased = crease::crease_normals(
                    &positions,
                    uvs.as_deref(),
                    &triangles,
                    DEFAULT_CREASE_DEG,
                );
                (
                    creased.positions,
                    Some(creased.normals),
                    creased.uvs,
                    creased.triangles,
                )
            }
            normals => (positions, normals, uvs, triangles),
        };
        let data = MeshData::new(positions, normals, uvs, triangles).map_err(|error| {
            AssetError::Mesh {
                file: file.to_owned(),
                mesh: name.clone(),
                error,
            }
        })?;
        // After MeshData's checks, as in every loader (SCENE_FORMAT.md,
        // "Nothing to draw").
        if !data
            .triangles()
            .iter()
            .any(|&t| model::has_area(data.positions(), t))
        {
            dropped.push(Dropped {
                part: format!("part \"{name}\""),
                why: model::zero_area(arities.len(), "face"),
            });
            continue;
        }
        repaired_normals += data.repaired_normals();
        parts.push(Part {
            name,
            mesh: Mesh::new(data),
            material,
            double_sided: false,
            local: Mat4::IDENTITY,
        });
    }
    if let Some(first) = degenerate.first() {
        warnings.push(format!(
            "{}:{}: skipped {} face(s) that cannot be triangulated (zero area or fewer than three distinct corners); the first is face {}",
            file.display(),
            first.line,
            degenerate.len(),
            first.number
        ));
    }
    if let Some(first) = folded.first() {
        warnings.push(format!(
            "{}:{}: {} face(s) are folded so far that one of their triangles faces against the rest of the face (kept, so the surface stays whole); the first is face {}",
            file.display(),
            first.line,
            folded.len(),
            first.number
        ));
    }
    if let Some((first, _)) = crossed.first() {
        let lost: usize = crossed.iter().map(|&(_, lost)| lost).sum();
        warnings.push(format!(
            "{}:{}: {} face(s) cross themselves and lost {lost} triangle(s) (the parts that wind against the rest of the face); the first is face {}",
            file.display(),
            first.line,
            crossed.len(),
            first.number
        ));
    }
    if repaired_normals > 0 {
        warnings.push(format!(
            "{}: {repaired_normals} normal(s) were zero or not finite and were recomputed",
            file.display()
        ));
    }
    model::require_something_to_draw(
        file,
        parts.len(),
        &dropped,
        "the file holds no face",
        &mut warnings,
    )?;
    make_names_unique(&mut parts);
    Ok(Model {
        parts,
        lights: Vec::new(),
        camera: None,
        warnings,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_checking_pass_names_the_line_and_face() {
        let cases = [
            (
                "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n",
                4,
                "face 1 refers to vertex 4, but only 3 vertices exist",
            ),
            (
                "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 0 1 2\n",
                5,
                "face 2 uses vertex index 0",
            ),
            ("v 0 0 0\nf -2 1 1\n", 2, "relative vertex index -2"),
            (
                "v 0 0 0\nv 1 nan 0\n",
                2,
                "vertex 2 has a non-finite position",
            ),
            ("v 0 0 0\nv 1 1e39 0\n", 2, "non-finite"),
            ("v 0 0\n", 1, "vertex 1 has 2 numbers"),
            ("v 0 0 0.\nv 1 x 0\n", 2, "\"x\" is not a number"),
            ("v 0 0 0 0\n", 1, "w = 0"),
            (
                "v 0 0 0\nvt 0 0\nf 1/2 1/1 1/1\n",
                3,
                "texture coordinate 2, but only 1 texture coordinate exists",
            ),
            ("v 0 0 0\nf 1/1/1/1 1 1\n", 2, "is not v, v/vt"),
            ("v 0 0 0\nf /1 1 1\n", 2, "no vertex index"),
            (
                "v 0 0 0\nf 1 1 99999999999999999999999\n",
                2,
                "not a valid vertex index",
            ),
            ("usemtl\n", 1, "usemtl needs a material name"),
            ("mtllib   \n", 1, "mtllib needs a file name"),
        ];
        for (text, line, needle) in cases {
            let (at, message) = scan(text).unwrap_err();
            assert_eq!(at.line, line, "{text:?}: {message}");
            assert!(message.contains(needle), "{text:?}: {message}");
        }
    }

    #[test]
    fn the_checking_pass_keeps_lines_and_drops_polylines() {
        let text = "v 0 0 0\n  v 1 0 0 \nv 0 1 0\nl 1 2\nf 1 2\nf 1 2 3\ng   grp  \ns 1\n";
        let scan = scan(text).unwrap();
        assert_eq!(scan.text.lines().count(), text.lines().count());
        assert_eq!(scan.polylines, 1);
        assert_eq!(scan.short_faces, 1);
        assert_eq!(scan.faces.len(), 1);
        assert_eq!((scan.faces[0].line, scan.faces[0].number), (6, 2));
        assert!(scan.text.contains("\ng grp\n"), "{}", scan.text);
        assert!(scan.text.contains("\n# l 1 2\n"));
    }

    #[test]
    fn a_part_with_nothing_to_draw_is_dropped_by_name_beside_one_that_draws() {
        let text = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 2 0 0\n\
                    o good\nf 1 2 3\n\
                    o flat\nf 1 2 4\nf 2 2 3\n";
        let dir = crate::tests::scratch_dir("obj-dropped");
        let file = dir.join("two.obj");
        std::fs::write(&file, text).unwrap();
        let model = load(&file, &LoadOptions::default()).unwrap();
        let names: Vec<&str> = model.parts.iter().map(|p| p.name.as_str()).collect();
        assert_eq!(names, ["good"]);
        assert_eq!(
            model.warnings,
            [format!(
                "{}: dropped 1 part(s) with nothing to draw: part \"flat\" (all 2 of its faces \
                 have zero area)",
                file.display()
            )]
        );
    }

    /// A face whose normal index points past the end of the file's
    /// normals (an exporter's slip) is read without normals, which are
    /// computed, with a warning — not an error for the whole file.
    #[test]
    fn a_normal_index_past_the_end_costs_the_face_its_normals() {
        let dir = crate::tests::scratch_dir("obj-normal-past-end");
        let file = dir.join("case.obj");
        let text =
            "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nvn 0 0 -1\nf 1//1 2//1 3//1\nf 2//9 4//9 3//1\n";
        std::fs::write(&file, text).unwrap();
        let model = load(&file, &LoadOptions::default()).unwrap();
        let mesh = &model.parts[0].mesh;
        assert_eq!(mesh.triangles().len(), 2);
        assert_eq!(
            model.warnings,
            vec![
                format!(
                    "{}:7: 1 face(s) refer to normals past the end (the file has 1); they are read without normals, which are computed; the first is face 2",
                    file.display()
                ),
                format!(
                    "{}: object \"unnamed_object\" gives normals for only some corners; all its normals are computed instead",
                    file.display()
                ),
            ]
        );
        // Computed: the counter-clockwise faces face +z (the file's one
        // normal said −z).
        assert!(
            mesh.normals()
                .iter()
                .all(|n| (*n - Vec3::Z).length() < 1e-6)
        );
    }

    /// Step 10's report: a quad from a public scan lost one of its two
    /// triangles without a word. It is bent, and along its normal's
    /// largest axis it crossed itself; now it keeps both, and a face that
    /// crosses itself in its own plane says what it lost.
    #[test]
    fn bent_faces_keep_their_triangles_and_crossed_ones_say_what_they_lose() {
        let scan_quad = "v 11.424191 227.11412 46.411819\nv 11.773045 227.911987 46.302418\nv 11.707062 227.626556 46.342155\nv 11.41707 226.8853 46.168762\nf 1 2 3 4\n";
        // A pentagon whose two lobes wind against each other.
        let crossed = "v 0 0 0\nv 3 3 0\nv 3 1 0\nv 3 -1 0\nv 0 2 0\nf 1 2 3 4 5\n";
        let dir = crate::tests::scratch_dir("obj-bent-faces");
        let file = dir.join("case.obj");
        std::fs::write(&file, scan_quad).unwrap();
        let model = load(&file, &LoadOptions::default()).unwrap();
        assert_eq!(model.parts[0].mesh.triangles().len(), 2);
        assert!(model.warnings.is_empty(), "{:?}", model.warnings);

        // The folded quad of `a_quad_folded_past_every_projection_keeps_its_surface`
        // (crates/raster/tests/triangulate.rs): both triangles, and a word.
        let folded = "v 12.880048 236.295380 43.735176\nv 12.819249 236.278671 43.792137\nv 12.944972 236.356552 42.972511\nv 12.883921 236.197540 42.910332\nf 1 2 3 4\n";
        std::fs::write(&file, folded).unwrap();
        let model = load(&file, &LoadOptions::default()).unwrap();
        assert_eq!(model.parts[0].mesh.triangles().len(), 2);
        assert_eq!(
            model.warnings,
            vec![format!(
                "{}:5: 1 face(s) are folded so far that one of their triangles faces against the rest of the face (kept, so the surface stays whole); the first is face 1",
                file.display()
            )]
        );

        std::fs::write(&file, crossed).unwrap();
        let model = load(&file, &LoadOptions::default()).unwrap();
        let kept = model.parts[0].mesh.triangles().len();
        // Of its 3 triangles, what winds against the face is lost — and said.
        assert!((1..3).contains(&kept), "{kept}");
        assert_eq!(
            model.warnings,
            vec![format!(
                "{}:6: 1 face(s) cross themselves and lost {} triangle(s) (the parts that wind against the rest of the face); the first is face 1",
                file.display(),
                3 - kept
            )]
        );
    }

    #[test]
    fn faces_of_more_than_three_corners_are_ear_clipped_or_skipped_with_a_warning() {
        const SQUARE: &str = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n";
        const L_SHAPE: &str = "v 0 0 0\nv 2 0 0\nv 2 1 0\nv 1 1 0\nv 1 2 0\nv 0 2 0\n";
        // (file text, triangles kept, their total area, the warning if any)
        let cases = [
            (format!("{SQUARE}f 1 2 3 4\n"), 2, 1.0, None),
            // Concave: a fan from the first corner would cover the notch.
            (format!("{L_SHAPE}f 1 2 3 4 5 6\n"), 4, 3.0, None),
            // The second quad's corners lie on one line: nothing to clip.
            (
                format!("{SQUARE}v 2 0 0\nv 3 0 0\nf 1 2 3 4\nf 1 2 5 6\n"),
                2,
                1.0,
                Some(
                    ":8: skipped 1 face(s) that cannot be triangulated (zero area or fewer than three distinct corners); the first is face 2",
                ),
            ),
        ];
        let dir = crate::tests::scratch_dir("obj-polygons");
        for (text, triangles, area, warning) in cases {
            let file = dir.join("case.obj");
            std::fs::write(&file, &text).unwrap();
            let model = load(&file, &LoadOptions::default()).unwrap();
            let mesh = &model.parts[0].mesh;
            assert_eq!(mesh.triangles().len(), triangles, "{text}");
            let p = mesh.positions();
            let mut total = 0.0;
            for &[a, b, c] in mesh.triangles() {
                let (a, b, c) = (p[a as usize], p[b as usize], p[c as usize]);
                let doubled = (b - a).cross(c - a);
                // Every triangle keeps the face's counter-clockwise winding.
                assert!(doubled.z > 0.0, "{text}: {a} {b} {c}");
                total += 0.5 * doubled.length();
            }
            // Unsigned: triangles that overlapped would cover more.
            assert!((total - area).abs() < 1e-6, "{text}: area {total}");
            let expected: Vec<String> = warning
                .map(|w| format!("{}{w}", file.display()))
                .into_iter()
                .collect();
            assert_eq!(model.warnings, expected, "{text}");
        }
    }
}
