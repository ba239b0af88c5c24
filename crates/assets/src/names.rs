//! Part names that stay unique within a model, so that each part's entity
//! can be told apart by its [`Name`](umbra_scene::Name). Shared by the OBJ
//! and glTF readers, which both derive part names from the file.

use std::collections::HashMap;

use crate::model::Part;

/// Appends `#2`, `#3`, ... to repeated part names (an OBJ object that
/// switches back to a material it used before, glTF nodes that share a
/// name).
pub(crate) fn make_names_unique(parts: &mut [Part]) {
    let mut seen = HashMap::<String, usize>::new();
    for part in parts.iter_mut() {
        let count = seen.entry(part.name.clone()).or_insert(0);
        *count += 1;
        if *count > 1 {
            part.name = format!("{}#{count}", part.name);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use umbra_scene::{Material, Mesh};

    fn part(name: &str) -> Part {
        Part {
            name: name.into(),
            mesh: Mesh::new(umbra_scene::shapes::cube(1.0).unwrap()),
            material: Material::default(),
            double_sided: false,
            local: glam::Mat4::IDENTITY,
        }
    }

    #[test]
    fn repeated_names_are_numbered_from_the_second() {
        let mut parts = ["a", "b", "a", "a", "b"].map(part);
        make_names_unique(&mut parts);
        let names: Vec<&str> = parts.iter().map(|p| p.name.as_str()).collect();
        assert_eq!(names, ["a", "b", "a#2", "a#3", "b#2"]);
    }
}
