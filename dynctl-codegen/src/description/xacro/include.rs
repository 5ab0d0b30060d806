//! Files: the file being expanded (for relative paths and `$(dirname)`), reading a file within
//! the byte limit (each one recorded, so a build reruns when it changes), and packages
//! (`$(find pkg)`, `package://pkg/…`) through the caller's map, else `ROS_PACKAGE_PATH` and
//! `AMENT_PREFIX_PATH`.

use super::expand::{Expander, Frame};
use std::io::Read as _;
use std::path::{Path, PathBuf};
use std::rc::Rc;

impl Expander<'_> {
    /// The file being expanded.
    pub(super) fn frame(&self) -> &Frame {
        // The top file's frame is pushed before anything is expanded and never popped.
        &self.frames[self.frames.len() - 1]
    }

    /// `path` relative to the file being expanded (as read, as messages name it); an absolute
    /// path as it is.
    pub(super) fn relative(&self, path: &str) -> (PathBuf, Rc<str>) {
        let p = Path::new(path);
        if p.is_absolute() {
            return (p.to_path_buf(), Rc::from(path));
        }
        let frame = self.frame();
        let real = frame.real.parent().unwrap_or(Path::new("")).join(p);
        let shown = Path::new(&*frame.shown)
            .parent()
            .unwrap_or(Path::new(""))
            .join(p);
        (real, Rc::from(shown.display().to_string()))
    }

    /// The absolute directory of the file being expanded (`$(dirname)`).
    pub(super) fn dirname(&self) -> PathBuf {
        let dir = self
            .frame()
            .real
            .parent()
            .unwrap_or(Path::new("."))
            .to_path_buf();
        std::path::absolute(&dir).unwrap_or(dir)
    }

    /// Reads `path` within the byte limit and records it.
    pub(super) fn read_file(&mut self, path: &Path) -> Result<String, String> {
        let max = self.policy.options.limits.max_bytes;
        if let Ok(meta) = std::fs::metadata(path) {
            if usize::try_from(meta.len()).unwrap_or(usize::MAX) > max {
                return Err(format!(
                    "{} has {} bytes, over the limit of {max} (`max_bytes`)",
                    path.display(),
                    meta.len()
                ));
            }
        }
        // Read at most one byte past the limit: a device or a growing file cannot make the
        // read endless.
        let mut text = String::new();
        let limit = u64::try_from(max).unwrap_or(u64::MAX).saturating_add(1);
        std::fs::File::open(path)
            .and_then(|f| f.take(limit).read_to_string(&mut text))
            .map_err(|e| format!("cannot read {}: {e}", path.display()))?;
        if text.len() > max {
            return Err(format!(
                "{} has more than {max} bytes, the limit (`max_bytes`)",
                path.display()
            ));
        }
        self.files.push(path.to_path_buf());
        Ok(text)
    }

    /// The directory of package `pkg`: the caller's map, else a directory `pkg` (or one named
    /// so) on `ROS_PACKAGE_PATH`, else `share/pkg` under an `AMENT_PREFIX_PATH` prefix; made
    /// absolute.
    pub(super) fn find(&self, pkg: &str) -> Option<PathBuf> {
        let mapped = self
            .options
            .packages
            .iter()
            .rev()
            .find(|(name, _)| name == pkg)
            .map(|(_, dir)| dir.clone());
        let found = mapped.or_else(|| {
            let search = |var: &str, sub: &dyn Fn(&Path) -> Vec<PathBuf>| {
                let paths = std::env::var_os(var)?;
                std::env::split_paths(&paths)
                    .flat_map(|d| sub(&d))
                    .find(|d| d.is_dir())
            };
            search("ROS_PACKAGE_PATH", &|d: &Path| {
                let named = d.file_name().is_some_and(|n| n == pkg);
                let mut c = vec![d.join(pkg)];
                if named {
                    c.push(d.to_path_buf());
                }
                c
            })
            .or_else(|| {
                search("AMENT_PREFIX_PATH", &|d: &Path| {
                    vec![d.join("share").join(pkg)]
                })
            })
        })?;
        Some(std::path::absolute(&found).unwrap_or(found))
    }

    /// The message for a package that is not found.
    pub(super) fn unknown_package(&self, pkg: &str) -> String {
        let known: Vec<&str> = self
            .options
            .packages
            .iter()
            .map(|(n, _)| n.as_str())
            .collect();
        let known = if known.is_empty() {
            "none given".to_string()
        } else {
            known.join(", ")
        };
        format!(
            "unknown package `{pkg}` (packages given: {known}; ROS_PACKAGE_PATH and \
             AMENT_PREFIX_PATH searched): pass its directory (`--package {pkg}=DIR`, \
             `Builder::package`, `packages = {{ {pkg} = \"DIR\" }}`)"
        )
    }

    /// A `package://pkg/rest` path as a file path, or `path` unchanged.
    pub(super) fn package_url(&self, path: &str) -> Result<String, String> {
        let Some(rest) = path.strip_prefix("package://") else {
            return Ok(path.to_string());
        };
        let (pkg, file) = rest.split_once('/').unwrap_or((rest, ""));
        let dir = self.find(pkg).ok_or_else(|| self.unknown_package(pkg))?;
        Ok(dir.join(file).display().to_string())
    }
}
