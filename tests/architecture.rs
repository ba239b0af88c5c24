//! The architecture's rules that the compiler does not check, checked on
//! the source itself:
//!
//! - inside every crate, modules depend one way: each crate's `lib.rs`
//!   lists its modules lowest layer first ("Modules, lowest layer first"),
//!   and no module's code (tests aside) names a module listed after it or
//!   on its own line — directly (`crate::m`, `super::m`) or through an item
//!   `lib.rs` re-exports from it;
//! - the renderer queries no component of a world but those
//!   [`umbra_shade::READ_COMPONENTS`] names, which `FrameInputs` captures
//!   (so a change to any of them causes a re-render).
//!
//! The parsing is deliberately simple — comments and `#[cfg(test)]` tails
//! are cut off, then paths are found by their text — and the tests below
//! check it against sources written for the purpose, so a parser that
//! stopped seeing dependencies would fail here, not pass silently.

use std::collections::{BTreeMap, BTreeSet};
use std::fs;
use std::path::{Path, PathBuf};

/// Every `.rs` file below `dir`, sorted.
fn rust_files(dir: &Path) -> Vec<PathBuf> {
    let mut files = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(dir) = stack.pop() {
        for entry in fs::read_dir(&dir).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                stack.push(path);
            } else if path.extension().is_some_and(|e| e == "rs") {
                files.push(path);
            }
        }
    }
    files.sort();
    files
}

/// `source` without comments and without everything from the first
/// `#[cfg(test)]` at the start of a line (the unit tests, by convention
/// last in a file).
fn production_code(source: &str) -> String {
    let mut out = String::new();
    for line in source.lines() {
        if line.starts_with("#[cfg(test)]") {
            break;
        }
        let code = match line.find("//") {
            Some(i) if !line[..i].contains('"') => &line[..i],
            _ => line,
        };
        out.push_str(code);
        out.push('\n');
    }
    out
}

/// The identifier at the start of `text`.
fn identifier(text: &str) -> &str {
    let end = text
        .find(|c: char| !(c.is_alphanumeric() || c == '_'))
        .unwrap_or(text.len());
    &text[..end]
}

/// The first segment of each path in a `{ … }` group starting at `text`
/// (just after the `{`), nested groups included only at their top.
fn group_heads(text: &str) -> Vec<String> {
    let mut heads = Vec::new();
    let mut depth = 0;
    let mut at_item_start = true;
    for (i, c) in text.char_indices() {
        match c {
            '{' => depth += 1,
            '}' if depth == 0 => break,
            '}' => depth -= 1,
            ',' if depth == 0 => at_item_start = true,
            c if at_item_start && depth == 0 && (c.is_alphabetic() || c == '_') => {
                heads.push(identifier(&text[i..]).to_owned());
                at_item_start = false;
            }
            _ => {}
        }
    }
    heads
}

/// The names a piece of code reaches at the crate root: `crate::x`,
/// `crate::{x, y::z}`, and `super::x` from a file `depth` modules below
/// the root (1 for `src/m.rs` and `src/m/mod.rs`).
fn root_names(code: &str, depth: usize) -> BTreeSet<String> {
    let mut names = BTreeSet::new();
    let mut add = |rest: &str| {
        if let Some(group) = rest.strip_prefix('{') {
            names.extend(group_heads(group));
        } else {
            let name = identifier(rest);
            if !name.is_empty() {
                names.insert(name.to_owned());
            }
        }
    };
    for (i, _) in code.match_indices("crate::") {
        let before = code[..i].chars().next_back();
        if before.is_none_or(|c| !(c.is_alphanumeric() || c == '_')) {
            add(&code[i + "crate::".len()..]);
        }
    }
    let up = "super::".repeat(depth);
    for (i, _) in code.match_indices(&up) {
        let before = code[..i].chars().next_back();
        let rest = &code[i + up.len()..];
        if before.is_none_or(|c| !(c.is_alphanumeric() || c == '_' || c == ':'))
            && !rest.starts_with("super::")
        {
            add(rest);
        }
    }
    names
}

/// A crate's layers as its `lib.rs` lists them: one set of module names
/// per `- ` item after the line "Modules, lowest layer first", the names
/// in backquotes before the item's first colon or dash.
fn layers(lib: &str) -> Vec<Vec<String>> {
    let mut layers = Vec::new();
    let mut in_list = false;
    for line in lib.lines() {
        let Some(doc) = line.strip_prefix("//!") else {
            if in_list {
                break;
            }
            continue;
        };
        let doc = doc.trim();
        if doc.starts_with("Modules, lowest layer first") {
            in_list = true;
        } else if in_list && let Some(item) = doc.strip_prefix("- ") {
            let head = item.split([':', '—']).next().unwrap_or("");
            let names: Vec<String> = head
                .split('`')
                .skip(1)
                .step_by(2)
                .map(|name| name.trim_matches(|c| c == '[' || c == ']').to_owned())
                .collect();
            layers.push(names);
        }
    }
    layers
}

/// The modules `lib.rs` declares (`mod m;`, `pub mod m;`), tests aside.
fn declared_modules(lib: &str) -> BTreeSet<String> {
    production_code(lib)
        .lines()
        .filter_map(|line| {
            let line = line.trim();
            let rest = line
                .strip_prefix("mod ")
                .or_else(|| line.strip_prefix("pub mod "))
                .or_else(|| line.strip_prefix("pub(crate) mod "))?;
            Some(identifier(rest).to_owned())
        })
        .collect()
}

/// What `lib.rs` re-exports: item name → the module it comes from.
fn reexports(lib: &str) -> BTreeMap<String, String> {
    let code = production_code(lib);
    let mut map = BTreeMap::new();
    for (i, _) in code.match_indices("use ") {
        let rest = &code[i + "use ".len()..];
        let module = identifier(rest);
        let Some(after) = rest[module.len()..].strip_prefix("::") else {
            continue;
        };
        let statement = &after[..after.find(';').unwrap_or(after.len())];
        // Every identifier of the statement that is not a path segment
        // (followed by `::`) is an item the root now holds.
        let mut items = statement;
        while let Some(start) = items.find(|c: char| c.is_alphabetic() || c == '_') {
            let name = identifier(&items[start..]);
            let next = &items[start + name.len()..];
            if !next.starts_with("::") && name != "as" && name != "self" {
                map.insert(name.to_owned(), module.to_owned());
            }
            items = next;
        }
    }
    map
}

/// The module dependencies of one crate's `src`: (from, to) pairs of
/// top-level modules, `to ≠ from`.
fn dependencies(src: &Path) -> BTreeSet<(String, String)> {
    let lib = fs::read_to_string(src.join("lib.rs")).unwrap();
    let modules = declared_modules(&lib);
    let items = reexports(&lib);
    let mut edges = BTreeSet::new();
    for file in rust_files(src) {
        let relative = file.strip_prefix(src).unwrap();
        let parts: Vec<&str> = relative
            .iter()
            .map(|p| p.to_str().unwrap().trim_end_matches(".rs"))
            .collect();
        if parts == ["lib"] || parts.contains(&"tests") {
            continue;
        }
        let from = parts[0].to_owned();
        let depth = if parts.last() == Some(&"mod") {
            parts.len() - 1
        } else {
            parts.len()
        };
        let code = production_code(&fs::read_to_string(&file).unwrap());
        for name in root_names(&code, depth) {
            let to = if modules.contains(&name) {
                name
            } else if let Some(module) = items.get(&name) {
                module.clone()
            } else {
                continue;
            };
            if to != from {
                edges.insert((from.clone(), to));
            }
        }
    }
    edges
}

/// Checks one crate: its layer list names every module once, and every
/// dependency points to a lower layer. Returns the problems.
fn layer_problems(src: &Path) -> Vec<String> {
    let lib = fs::read_to_string(src.join("lib.rs")).unwrap();
    let layers = layers(&lib);
    let mut layer_of = BTreeMap::new();
    let mut problems = Vec::new();
    for (index, layer) in layers.iter().enumerate() {
        for name in layer {
            if layer_of.insert(name.clone(), index).is_some() {
                problems.push(format!("`{name}` is listed twice"));
            }
        }
    }
    for module in declared_modules(&lib) {
        if module != "tests" && !layer_of.contains_key(&module) {
            problems.push(format!("module `{module}` is not in the layer list"));
        }
    }
    for (from, to) in dependencies(src) {
        match (layer_of.get(&from), layer_of.get(&to)) {
            (Some(a), Some(b)) if b < a => {}
            _ => problems.push(format!("`{from}` depends on `{to}`, which is not below it")),
        }
    }
    problems
}

fn crates_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("crates")
}

#[test]
fn inside_every_crate_modules_depend_one_way() {
    let mut checked = Vec::new();
    let mut problems = Vec::new();
    for entry in fs::read_dir(crates_dir()).unwrap() {
        let src = entry.unwrap().path().join("src");
        let lib = src.join("lib.rs");
        if !lib.exists() {
            continue;
        }
        if layers(&fs::read_to_string(&lib).unwrap()).is_empty() {
            problems.push(format!("{}: no layer list", lib.display()));
        }
        for problem in layer_problems(&src) {
            problems.push(format!("{}: {problem}", src.display()));
        }
        checked.push(src);
    }
    assert!(problems.is_empty(), "\n{}", problems.join("\n"));
    assert_eq!(
        checked.len(),
        7,
        "every library crate is checked: {checked:?}"
    );
}

/// The parser against a crate written for the purpose: each way of naming
/// another module is seen, and an upward dependency is reported.
#[test]
fn the_layer_check_sees_every_kind_of_dependency() {
    let dir = std::env::temp_dir().join(format!("umbra-layers-{}", std::process::id()));
    let src = dir.join("src");
    fs::create_dir_all(src.join("top")).unwrap();
    let lib = "//! Modules, lowest layer first:\n\
               //! - `a`, `b`: the bottom.\n\
               //! - `mid`: the middle.\n\
               //! - `top`: the top.\n\
               mod a;\nmod b;\nmod mid;\nmod top;\n\
               pub use mid::{Thing, other::Deep};\n";
    fs::write(src.join("lib.rs"), lib).unwrap();
    fs::write(
        src.join("a.rs"),
        "use crate::Thing; // upward, via a re-export\n",
    )
    .unwrap();
    fs::write(
        src.join("b.rs"),
        "// crate::top in a comment is no dependency\n\
         #[cfg(test)]\nmod tests { use crate::top::X; }\n",
    )
    .unwrap();
    fs::write(src.join("mid.rs"), "use super::{a::A, b};\n").unwrap();
    fs::write(
        src.join("top/mod.rs"),
        "mod inner;\nfn f() -> crate::mid::M { todo!() }\n",
    )
    .unwrap();
    fs::write(
        src.join("top/inner.rs"),
        "use super::super::b::B;\nuse super::f;\nuse crate::{mid, a::{X, Y}};\n",
    )
    .unwrap();
    let edges = dependencies(&src);
    let expected: BTreeSet<(String, String)> = [
        ("a", "mid"),
        ("mid", "a"),
        ("mid", "b"),
        ("top", "a"),
        ("top", "b"),
        ("top", "mid"),
    ]
    .into_iter()
    .map(|(a, b)| (a.to_owned(), b.to_owned()))
    .collect();
    assert_eq!(edges, expected);
    let problems = layer_problems(&src);
    fs::remove_dir_all(&dir).unwrap();
    assert_eq!(problems, ["`a` depends on `mid`, which is not below it"]);
}

/// The component types named in the turbofish of every `query::<…>`,
/// `query_one::<…>` and `get::<…>` of `code`, type aliases defined in
/// `aliases` expanded.
fn queried_components(code: &str, aliases: &BTreeMap<String, String>) -> BTreeSet<String> {
    let mut found = BTreeSet::new();
    let mut pending: Vec<String> = Vec::new();
    for call in [
        "query::<",
        "query_one::<",
        "get::<",
        "query_mut::<",
        "view::<",
    ] {
        for (i, _) in code.match_indices(call) {
            let rest = &code[i + call.len()..];
            let mut depth = 1;
            let end = rest
                .char_indices()
                .find(|&(_, c)| {
                    match c {
                        '<' => depth += 1,
                        '>' => depth -= 1,
                        _ => {}
                    }
                    depth == 0
                })
                .map_or(rest.len(), |(j, _)| j);
            pending.push(rest[..end].to_owned());
        }
    }
    while let Some(types) = pending.pop() {
        let mut text = types.as_str();
        while let Some(start) = text.find(|c: char| c.is_uppercase()) {
            let name = identifier(&text[start..]);
            text = &text[start + name.len()..];
            if let Some(body) = aliases.get(name) {
                pending.push(body.clone());
            } else if !["Entity", "Option", "With", "Without", "Or"].contains(&name) {
                found.insert(name.to_owned());
            }
        }
    }
    found
}

/// `type Name<…> = …;` definitions in `code`: name → right-hand side.
fn type_aliases(code: &str) -> BTreeMap<String, String> {
    let mut aliases = BTreeMap::new();
    for (i, _) in code.match_indices("type ") {
        let rest = &code[i + "type ".len()..];
        let name = identifier(rest);
        if let (Some(eq), Some(end)) = (rest.find('='), rest.find(';')) {
            if eq < end && !name.is_empty() {
                aliases.insert(name.to_owned(), rest[eq + 1..end].to_owned());
            }
        }
    }
    aliases
}

#[test]
fn the_renderer_queries_only_what_frame_inputs_captures() {
    let mut code = String::new();
    for krate in ["shade", "shadow"] {
        for file in rust_files(&crates_dir().join(krate).join("src")) {
            if file.components().any(|c| c.as_os_str() == "tests") {
                continue;
            }
            code += &production_code(&fs::read_to_string(&file).unwrap());
        }
    }
    let queried = queried_components(&code, &type_aliases(&code));
    let captured: BTreeSet<String> = umbra_shade::READ_COMPONENTS
        .iter()
        .map(|&name| name.to_owned())
        .collect();
    assert_eq!(
        queried, captured,
        "the components umbra-shade and umbra-shadow query must be exactly those FrameInputs \
         captures (umbra_shade::READ_COMPONENTS)"
    );
}

/// The query scan against code written for the purpose.
#[test]
fn the_query_scan_sees_aliases_options_and_single_components() {
    let code = "type Q<'w> = (Entity, &'w Transform, Option<&'w Shading>);\n\
                let a = world.query::<Q<'_>>();\n\
                let b = world.query::<&AmbientLight>();\n\
                let c = w.get::<&mut Material>(e);\n\
                let d = world.query_one::<(&Mesh, Option<&Vec<Thing>>)>(e);\n";
    let found = queried_components(code, &type_aliases(code));
    let expected = [
        "AmbientLight",
        "Material",
        "Mesh",
        "Shading",
        "Thing",
        "Transform",
        "Vec",
    ];
    assert_eq!(found, expected.map(str::to_owned).into_iter().collect());
}
