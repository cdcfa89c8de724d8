//! Where script files come from. Resolution reads the files a master script names through a
//! [`SourceProvider`], so the same code works on disk (the check tool), on text an asset loader
//! already holds, and on strings in tests.

use std::collections::BTreeMap;
use std::path::Path;

/// Reads the text of a script file by path. Paths are built by [`sibling_candidates`] from the
/// path of the file that names them.
pub trait SourceProvider {
    /// The text of the file at `path`, or `None` when there is no such file.
    fn read(&self, path: &str) -> Option<String>;
}

/// Any `Fn(&str) -> Option<String>` is a provider.
impl<F: Fn(&str) -> Option<String>> SourceProvider for F {
    fn read(&self, path: &str) -> Option<String> {
        self(path)
    }
}

/// Files on disk (paths relative to the working directory or absolute).
#[derive(Clone, Copy, Debug, Default)]
pub struct FsSource;

impl SourceProvider for FsSource {
    fn read(&self, path: &str) -> Option<String> {
        std::fs::read_to_string(path).ok()
    }
}

/// Files held in memory, keyed by path.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct MemorySource {
    /// Path → file text.
    pub files: BTreeMap<String, String>,
}

impl MemorySource {
    /// An empty set of files.
    pub fn new() -> Self {
        Self::default()
    }

    /// Adds a file (builder style).
    pub fn with(mut self, path: impl Into<String>, text: impl Into<String>) -> Self {
        self.files.insert(path.into(), text.into());
        self
    }
}

impl SourceProvider for MemorySource {
    fn read(&self, path: &str) -> Option<String> {
        self.files.get(path).cloned()
    }
}

/// The paths a `NAME` written in `referrer` may mean, in the order they are tried: `NAME.dance`,
/// `NAME.txt` (the thesis's convention), `NAME.groove` (a hip-hop mapping script) and `NAME` as
/// written, each in the referrer's folder. Paths use `/` and have `dir/..` pairs folded
/// (`troupes/../dances/x` → `dances/x`).
pub fn sibling_candidates(referrer: &str, name: &str) -> [String; 4] {
    let dir = Path::new(referrer).parent().unwrap_or(Path::new(""));
    let join = |file: String| fold_parents(&dir.join(file).to_string_lossy().replace('\\', "/"));
    [join(format!("{name}.dance")), join(format!("{name}.txt")), join(format!("{name}.groove")), join(name.to_string())]
}

/// Folds `a/..` and drops `.` components, lexically (no file system access).
fn fold_parents(path: &str) -> String {
    let mut parts: Vec<&str> = Vec::new();
    for part in path.split('/') {
        match part {
            "." => {}
            // Above the root is the root.
            ".." if parts == [""] => {}
            ".." if parts.last().is_some_and(|p| !p.is_empty() && *p != "..") => {
                parts.pop();
            }
            _ => parts.push(part),
        }
    }
    parts.join("/")
}

/// Reads the first candidate that exists: its path and text.
pub fn read_sibling(provider: &dyn SourceProvider, referrer: &str, name: &str) -> Option<(String, String)> {
    sibling_candidates(referrer, name).into_iter().find_map(|path| provider.read(&path).map(|text| (path, text)))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_resolve_dance_then_txt_then_groove_then_as_written() {
        assert_eq!(
            sibling_candidates("shows/reel.troupe", "left"),
            ["shows/left.dance", "shows/left.txt", "shows/left.groove", "shows/left"].map(String::from)
        );
        assert_eq!(sibling_candidates("a/troupes/r.troupe", "../dances/x")[0], "a/dances/x.dance");
        assert_eq!(sibling_candidates("/abs/r.troupe", "./../../x")[3], "/x");
        assert_eq!(sibling_candidates("r.troupe", "../x")[1], "../x.txt");
        let mem = MemorySource::new().with("a/x.txt", "HOP;").with("a/x", "WAIT;");
        assert_eq!(read_sibling(&mem, "a/m.troupe", "x").map(|(p, _)| p).as_deref(), Some("a/x.txt"));
        assert_eq!(read_sibling(&mem, "m.troupe", "x"), None);
        let closure = |path: &str| (path == "y.dance").then(|| "HOP;".to_string());
        assert_eq!(read_sibling(&closure, "m.troupe", "y").map(|(p, _)| p).as_deref(), Some("y.dance"));
    }
}
