//! What a scene read: every file, with its size and a hash of its content,
//! so that a render (a checkpoint, a farm part) can tell later whether it
//! still sees the same scene, meshes and textures included.

use std::path::{Path, PathBuf};

/// One file a scene read.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct FileDigest {
    /// The path: as the importer opened it, until [`FileDigest::relative_to`]
    /// makes it relative to the scene's folder (with `/` separators).
    pub path: PathBuf,
    /// Its length in bytes.
    pub size: u64,
    /// XXH3-64 of its bytes.
    pub hash: u64,
}

impl FileDigest {
    /// The digest of `bytes`, read from `path`.
    pub fn of(path: &Path, bytes: &[u8]) -> Self {
        Self { path: path.to_owned(), size: bytes.len() as u64, hash: hash(bytes) }
    }

    /// The same file named relative to `dir` when it lies below it (the
    /// scene's folder), so that the name does not depend on where the scene
    /// is; other paths are kept as they are.
    pub fn relative_to(mut self, dir: &Path) -> Self {
        if let Ok(rel) = self.path.strip_prefix(dir)
            && !dir.as_os_str().is_empty()
        {
            self.path = rel.to_owned();
        }
        self.path = PathBuf::from(self.path.to_string_lossy().replace('\\', "/"));
        self
    }
}

/// The content hash of [`FileDigest`]: XXH3-64 (seed 0).
pub fn hash(bytes: &[u8]) -> u64 {
    xxhash_rust::xxh3::xxh3_64(bytes)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn digests_see_content_and_size_and_name_files_below_the_scene() {
        let a = FileDigest::of(Path::new("s/m/a.ply"), b"ply\n");
        assert_eq!(a.size, 4);
        assert_ne!(a.hash, FileDigest::of(Path::new("s/m/a.ply"), b"ply \n").hash);
        // XXH3-64 of the empty input (the published test vector).
        assert_eq!(hash(b""), 0x2d06_8005_38d3_94c2);
        assert_eq!(a.clone().relative_to(Path::new("s")).path, Path::new("m/a.ply"));
        assert_eq!(a.clone().relative_to(Path::new("elsewhere")).path, Path::new("s/m/a.ply"));
        assert_eq!(a.relative_to(Path::new("")).path, Path::new("s/m/a.ply"));
    }
}
