//! The dance styles an app knows: names and timing for the script layer,
//! motion code for the compiler.

use std::sync::{Arc, RwLock};

use bevy::prelude::*;

use crate::choreo::primitives::hiphop::GrooveRegistry;
use crate::choreo::style::{StyleCatalog, StyleRegistry};
use crate::choreo::{PrimitiveMotion, PrimitiveRegistry};

/// Styles and primitive motions. Add a third style with
/// [`MusicDanceAppExt::add_dance_style`] (or [`DanceStyles::register_style`] and
/// [`DanceStyles::register_primitive`]) before the scripts that use it load: its catalog
/// (names, timing, routines) and the motion of each new primitive.
#[derive(Resource, Clone)]
pub struct DanceStyles {
    styles: SharedStyles,
    /// The motion of every sequence-script primitive, by canonical name (the Celtic compiler's).
    pub primitives: Arc<PrimitiveRegistry>,
    /// The hip-hop system's primitives (mapped onto beats by `.groove` scripts).
    pub grooves: Arc<GrooveRegistry>,
}

impl Default for DanceStyles {
    fn default() -> Self {
        Self {
            styles: SharedStyles(Arc::new(RwLock::new(Arc::new(StyleRegistry::builtin())))),
            primitives: Arc::new(PrimitiveRegistry::celtic()),
            grooves: Arc::new(GrooveRegistry::hiphop()),
        }
    }
}

impl DanceStyles {
    /// Adds a style's catalog (replacing one of the same name).
    pub fn register_style(&mut self, style: StyleCatalog) {
        let mut shared = self.styles.0.write().unwrap_or_else(|poisoned| poisoned.into_inner());
        Arc::make_mut(&mut shared).register(style);
    }

    /// Adds the motion of a primitive (by its canonical name), for the Celtic compiler that
    /// every sequence-script style uses.
    pub fn register_primitive(&mut self, name: &str, motion: impl PrimitiveMotion + 'static) {
        Arc::make_mut(&mut self.primitives).register(name, motion);
    }

    /// The styles as they are now.
    pub fn styles(&self) -> Arc<StyleRegistry> {
        self.styles.current()
    }

    /// The registry the loaders read at each load.
    pub(crate) fn shared(&self) -> SharedStyles {
        self.styles.clone()
    }
}

/// The app's style registry, shared with the script loaders, which read it at each load: a
/// style registered after the plugin is built is known to every later load.
#[derive(Clone)]
pub(crate) struct SharedStyles(Arc<RwLock<Arc<StyleRegistry>>>);

impl SharedStyles {
    /// The styles as they are now.
    pub(crate) fn current(&self) -> Arc<StyleRegistry> {
        self.0.read().unwrap_or_else(|poisoned| poisoned.into_inner()).clone()
    }
}

/// Adding dance styles to an [`App`] that has the plugin.
pub trait MusicDanceAppExt {
    /// Registers a style's catalog and the motions of its new primitives:
    /// `app.add_dance_style(waltz, [("BOX", BoxStep)])`.
    fn add_dance_style<M: PrimitiveMotion + 'static>(
        &mut self,
        style: StyleCatalog,
        motions: impl IntoIterator<Item = (&'static str, M)>,
    ) -> &mut Self;
}

impl MusicDanceAppExt for App {
    fn add_dance_style<M: PrimitiveMotion + 'static>(
        &mut self,
        style: StyleCatalog,
        motions: impl IntoIterator<Item = (&'static str, M)>,
    ) -> &mut Self {
        let mut styles = self.world_mut().get_resource_or_insert_with(DanceStyles::default);
        styles.register_style(style);
        for (name, motion) in motions {
            styles.register_primitive(name, motion);
        }
        self
    }
}
