//! The seeds: the repository's own scene and model files, good and bad.

use std::path::{Path, PathBuf};

/// One seed file: where it lives (relative to the repository, so that the
/// files it names resolve beside it in the scratch copy) and its bytes.
#[derive(Debug, Clone)]
pub struct Seed {
    /// Its path inside the repository.
    pub path: PathBuf,
    /// Its bytes.
    pub bytes: Vec<u8>,
}

/// Every seed, by the loader that reads it.
#[derive(Debug, Default)]
pub struct Corpus {
    /// The repository the seeds come from.
    pub repo: PathBuf,
    /// `.toml` scenes.
    pub scenes: Vec<Seed>,
    /// `.obj` models (and, for splicing, `.mtl` libraries).
    pub objs: Vec<Seed>,
    /// `.gltf` models.
    pub gltfs: Vec<Seed>,
    /// `.glb` models.
    pub glbs: Vec<Seed>,
}

/// The folders seeds are taken from, inside the repository.
const SEED_FOLDERS: [&str; 3] = ["tests/data", "assets/scenes", "assets/models"];

/// The largest seed kept: larger files make slow rounds.
const MAX_SEED_BYTES: usize = 256 << 10;

impl Corpus {
    /// The seeds of the repository at `repo`.
    pub fn load(repo: &Path) -> Result<Self, String> {
        let mut corpus = Self {
            repo: repo.to_owned(),
            ..Self::default()
        };
        for folder in SEED_FOLDERS {
            corpus.walk(repo, &repo.join(folder))?;
        }
        for (kind, seeds) in [
            ("scene", &corpus.scenes),
            ("OBJ", &corpus.objs),
            ("glTF", &corpus.gltfs),
            ("GLB", &corpus.glbs),
        ] {
            if seeds.is_empty() {
                return Err(format!(
                    "no {kind} seed under {} (run from the repository, or give --repo)",
                    repo.display()
                ));
            }
        }
        Ok(corpus)
    }

    fn walk(&mut self, repo: &Path, dir: &Path) -> Result<(), String> {
        let entries =
            std::fs::read_dir(dir).map_err(|e| format!("{}: cannot list: {e}", dir.display()))?;
        let mut paths: Vec<PathBuf> = entries.filter_map(|e| e.ok().map(|e| e.path())).collect();
        // Sorted: the same seed numbers on every machine.
        paths.sort();
        for path in paths {
            let meta =
                std::fs::symlink_metadata(&path).map_err(|e| format!("{}: {e}", path.display()))?;
            if meta.is_dir() {
                self.walk(repo, &path)?;
                continue;
            }
            if !meta.is_file() || meta.len() as usize > MAX_SEED_BYTES {
                continue;
            }
            let extension = path
                .extension()
                .and_then(|e| e.to_str())
                .map(str::to_ascii_lowercase);
            let list = match extension.as_deref() {
                Some("toml") => &mut self.scenes,
                Some("obj" | "mtl") => &mut self.objs,
                Some("gltf") => &mut self.gltfs,
                Some("glb") => &mut self.glbs,
                _ => continue,
            };
            let bytes = std::fs::read(&path).map_err(|e| format!("{}: {e}", path.display()))?;
            let relative = path.strip_prefix(repo).unwrap_or(&path).to_owned();
            list.push(Seed {
                path: relative,
                bytes,
            });
        }
        Ok(())
    }
}
