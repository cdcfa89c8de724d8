//! Dance styles as data: the primitives a style brings (canonical name, length in beats, which
//! body parts they accept) and its routines, written in the `.dance` notation.
//!
//! The canonical name of a primitive (upper case, e.g. `SHUFFLEHOPBACK`'s `TAPOUT`) is the key
//! the motion code is registered under; script names are matched case-insensitively against the
//! canonical name and the aliases. A third style is just another [`StyleCatalog`] value, built in
//! code or loaded from RON with [`StyleCatalog::from_ron`], and added to a [`StyleRegistry`].
//!
//! Routine bodies use the `.dance` notation with two extra body parts, `Front` and `Back`: the
//! leg in front / behind when that move starts (`PartRef::FrontLeg` / `PartRef::BackLeg` in the
//! plan). Primitives that change which foot is in front say so with [`Primitive::swaps_feet`],
//! so the bodies below read correctly move by move.

mod celtic;
mod hiphop;

use serde::{Deserialize, Serialize};

/// Which foot of the Celtic position: the one in front or the one behind.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum FootRole {
    /// The foot in front when the move starts.
    Front,
    /// The foot behind when the move starts.
    Back,
}

/// Which body part a primitive may or must be given in a script (`NAME: Part`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum PartRule {
    /// A whole-body move (`HOP`, `WAIT`): naming a part is ignored with a warning.
    None,
    /// A part may be named; with none the move uses both legs (`HEELSUP`).
    Optional,
    /// A part must be named (`STAMP: RightLeg`); a missing part is warned about.
    Required,
    /// Always done by this foot (`STEPFORWARD` by the back foot): with no part named it
    /// goes to that foot; a named leg is checked against the foot state when the dance runs.
    Foot(FootRole),
    /// A scene control must be named (hip-hop: `HEADBOB: LeftEarCtrl`), any name.
    Control,
}

/// One primitive movement of a style. Its motion code is registered under [`Primitive::name`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Primitive {
    /// Canonical name, upper case (`TAPOUT`). Stable: motion code is keyed by it.
    pub name: String,
    /// Other script spellings (upper case), e.g. hip-hop `THROW` for `THROWOBJECT`.
    #[serde(default)]
    pub aliases: Vec<String>,
    /// Length of one performance in beats (its slot in time).
    pub beats: f64,
    /// Which body part it takes.
    pub parts: PartRule,
    /// Takes a scene object after the part (`DRUM: RightArmCtrl, drum`).
    #[serde(default)]
    pub object: bool,
    /// When it ends, the feet have changed places (the back foot is now in front).
    #[serde(default)]
    pub swaps_feet: bool,
    /// Only the style's own routines use it; scripts cannot name it.
    #[serde(default)]
    pub internal: bool,
    /// One line: what the move does.
    pub description: String,
}

/// A built-in routine: a sequence of primitives with its own timing, as `.dance` text.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Routine {
    /// Canonical name, upper case (`SHUFFLEHOPBACK`).
    pub name: String,
    /// Other script spellings (upper case).
    #[serde(default)]
    pub aliases: Vec<String>,
    /// One performance, in the `.dance` notation (no `START`; `Front`/`Back` legs allowed).
    pub body: String,
    /// Performed once after the last of a run of repeats (ClickZigZag restores the feet).
    #[serde(default)]
    pub after_last: String,
    /// Written `NAME: Left|Right N` in scripts: N is the number of quarter turns, not a repeat
    /// count, and every move of the body carries the turn.
    #[serde(default)]
    pub turn: bool,
    /// One line: what the routine does.
    pub description: String,
}

/// A name looked up in a catalog.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum CatalogEntry<'a> {
    /// The name is a primitive's.
    Primitive(&'a Primitive),
    /// The name is a built-in routine's.
    Routine(&'a Routine),
}

impl<'a> CatalogEntry<'a> {
    /// The canonical name of the primitive or routine.
    pub fn name(&self) -> &'a str {
        match self {
            CatalogEntry::Primitive(p) => &p.name,
            CatalogEntry::Routine(r) => &r.name,
        }
    }
}

/// Everything a dance style brings as data.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct StyleCatalog {
    /// Style name, lower case (`celtic`, `hiphop`); `STYLE: name` in a master script picks it.
    pub name: String,
    /// Body parts a `.dance` move may name (`LeftLeg`, `RightLeg`), matched case-insensitively.
    /// `Front` and `Back` are always accepted. Empty: any scene name (hip-hop).
    #[serde(default)]
    pub body_parts: Vec<String>,
    /// The style's primitives; each needs its motion code registered under its canonical name.
    pub primitives: Vec<Primitive>,
    /// The style's built-in routines, written in terms of its primitives.
    #[serde(default)]
    pub routines: Vec<Routine>,
}

/// A RON style file that could not be read.
#[derive(Debug, thiserror::Error)]
#[error("style catalog: {0}")]
pub struct CatalogError(String);

impl StyleCatalog {
    /// The Celtic style of thesis chapter 5: 24 primitives and 11 routines (SPEC §6.1).
    pub fn celtic() -> Self {
        celtic::catalog()
    }

    /// The hip-hop style of thesis chapter 4: 10 major and 9 minor primitives (SPEC §6.2).
    pub fn hiphop() -> Self {
        hiphop::catalog()
    }

    /// Reads a catalog from RON (the same shape [`StyleCatalog::to_ron`] writes). Names are
    /// upper-cased so lookups stay case-insensitive.
    pub fn from_ron(text: &str) -> Result<Self, CatalogError> {
        let mut catalog: StyleCatalog = ron::from_str(text).map_err(|e| CatalogError(e.to_string()))?;
        catalog.normalise_names();
        if let Some(name) = catalog.duplicate_name() {
            return Err(CatalogError(format!("the name {name} is defined twice")));
        }
        Ok(catalog)
    }

    /// Writes the catalog as pretty RON.
    pub fn to_ron(&self) -> String {
        ron::ser::to_string_pretty(self, ron::ser::PrettyConfig::default()).unwrap_or_default()
    }

    /// The primitive with this name or alias (case-insensitive).
    pub fn primitive(&self, name: &str) -> Option<&Primitive> {
        self.primitives.iter().find(|p| matches_name(&p.name, &p.aliases, name))
    }

    /// The routine with this name or alias (case-insensitive).
    pub fn routine(&self, name: &str) -> Option<&Routine> {
        self.routines.iter().find(|r| matches_name(&r.name, &r.aliases, name))
    }

    /// A primitive or routine with this name or alias (case-insensitive).
    pub fn lookup(&self, name: &str) -> Option<CatalogEntry<'_>> {
        self.primitive(name).map(CatalogEntry::Primitive).or_else(|| self.routine(name).map(CatalogEntry::Routine))
    }

    /// Every name a script may write (canonical names and aliases, internal primitives left out).
    pub fn script_names(&self) -> impl Iterator<Item = &str> {
        let prims = self.primitives.iter().filter(|p| !p.internal).flat_map(|p| names_of(&p.name, &p.aliases));
        let routines = self.routines.iter().flat_map(|r| names_of(&r.name, &r.aliases));
        prims.chain(routines)
    }

    /// The canonical body part this name means (`rightleg` → `RightLeg`), if the style knows it.
    pub fn body_part(&self, name: &str) -> Option<&str> {
        self.body_parts.iter().find(|p| p.eq_ignore_ascii_case(name)).map(String::as_str)
    }

    fn normalise_names(&mut self) {
        for p in &mut self.primitives {
            p.name.make_ascii_uppercase();
            p.aliases.iter_mut().for_each(|a| a.make_ascii_uppercase());
        }
        for r in &mut self.routines {
            r.name.make_ascii_uppercase();
            r.aliases.iter_mut().for_each(|a| a.make_ascii_uppercase());
        }
    }

    fn duplicate_name(&self) -> Option<String> {
        let mut seen = std::collections::HashSet::new();
        let all = self
            .primitives
            .iter()
            .flat_map(|p| names_of(&p.name, &p.aliases))
            .chain(self.routines.iter().flat_map(|r| names_of(&r.name, &r.aliases)));
        for name in all {
            if !seen.insert(name) {
                return Some(name.to_string());
            }
        }
        None
    }
}

fn names_of<'a>(name: &'a str, aliases: &'a [String]) -> impl Iterator<Item = &'a str> {
    std::iter::once(name).chain(aliases.iter().map(String::as_str))
}

fn matches_name(name: &str, aliases: &[String], wanted: &str) -> bool {
    names_of(name, aliases).any(|n| n.eq_ignore_ascii_case(wanted))
}

/// The styles a project knows, looked up by style name or across all styles by move name.
#[derive(Clone, Debug, PartialEq, Default, Serialize, Deserialize)]
pub struct StyleRegistry {
    styles: Vec<StyleCatalog>,
}

impl StyleRegistry {
    /// A registry with no styles.
    pub fn empty() -> Self {
        Self::default()
    }

    /// The built-in styles: Celtic (the default for `.troupe`/`.dance`) and hip-hop.
    pub fn builtin() -> Self {
        Self { styles: vec![StyleCatalog::celtic(), StyleCatalog::hiphop()] }
    }

    /// Adds a style, replacing one of the same name.
    pub fn register(&mut self, style: StyleCatalog) {
        match self.styles.iter_mut().find(|s| s.name.eq_ignore_ascii_case(&style.name)) {
            Some(existing) => *existing = style,
            None => self.styles.push(style),
        }
    }

    /// The style with this name (case-insensitive).
    pub fn get(&self, style: &str) -> Option<&StyleCatalog> {
        self.styles.iter().find(|s| s.name.eq_ignore_ascii_case(style))
    }

    /// All styles, in registration order.
    pub fn styles(&self) -> &[StyleCatalog] {
        &self.styles
    }

    /// The first style (in registration order) that has a primitive or routine of this name.
    pub fn lookup(&self, name: &str) -> Option<(&StyleCatalog, CatalogEntry<'_>)> {
        self.styles.iter().find_map(|s| s.lookup(name).map(|e| (s, e)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn celtic_has_the_thesis_moves() {
        let c = StyleCatalog::celtic();
        assert_eq!(c.primitives.iter().filter(|p| !p.internal).count(), 24);
        assert_eq!(c.routines.len(), 11);
        assert!(c.primitives.iter().all(|p| p.name == p.name.to_ascii_uppercase()));
        assert_eq!(c.lookup("shuffleHopBack").map(|e| e.name()), Some("SHUFFLEHOPBACK"));
        assert_eq!(c.primitive("wait").map(|p| p.beats), Some(0.5));
        assert_eq!(c.primitive("STEPFORWARD").map(|p| p.parts), Some(PartRule::Foot(FootRole::Back)));
        assert_eq!(c.body_part("rightleg"), Some("RightLeg"));
        assert!(c.duplicate_name().is_none());
    }

    #[test]
    fn hiphop_has_major_and_minor_primitives() {
        let h = StyleCatalog::hiphop();
        assert_eq!(h.primitives.iter().filter(|p| !p.internal).count(), 10);
        assert_eq!(h.primitives.iter().filter(|p| p.internal).count(), 9);
        assert_eq!(h.lookup("throw").map(|e| e.name()), Some("THROWOBJECT"));
        assert!(h.primitive("DRUM").is_some_and(|p| p.object));
        assert_eq!(h.primitive("HEADBOB").map(|p| p.beats), Some(2.0));
        assert!(h.duplicate_name().is_none());
    }

    #[test]
    fn catalog_round_trips_through_ron() {
        let c = StyleCatalog::celtic();
        let back = StyleCatalog::from_ron(&c.to_ron()).expect("celtic RON reads back");
        assert_eq!(back, c);
    }

    #[test]
    fn a_third_style_loads_from_ron_and_registers() {
        let text = r#"(name: "waltz", body_parts: ["LeftLeg", "RightLeg"],
            primitives: [(name: "box", beats: 1.0, parts: None, description: "a box step")],
            routines: [(name: "boxturn", body: "BOX 3;", description: "three boxes")])"#;
        let waltz = StyleCatalog::from_ron(text).expect("waltz parses");
        assert_eq!(waltz.primitive("Box").map(|p| p.name.as_str()), Some("BOX"));
        let mut reg = StyleRegistry::builtin();
        reg.register(waltz);
        assert_eq!(reg.lookup("boxturn").map(|(s, e)| (s.name.as_str(), e.name())), Some(("waltz", "BOXTURN")));
        assert_eq!(reg.lookup("headbob").map(|(s, _)| s.name.as_str()), Some("hiphop"));
        assert!(reg.get("WALTZ").is_some());
    }

    #[test]
    fn duplicate_names_in_ron_are_rejected() {
        let text = r#"(name: "x", primitives: [
            (name: "a", beats: 1.0, parts: None, description: ""),
            (name: "b", aliases: ["A"], beats: 1.0, parts: None, description: "")])"#;
        assert!(StyleCatalog::from_ron(text).is_err());
        assert!(StyleCatalog::from_ron("not ron").is_err());
    }
}
