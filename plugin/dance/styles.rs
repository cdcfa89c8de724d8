//! The dance styles an app knows: names and timing for the script layer,
//! motion code for the compiler.

use std::sync::Arc;

use bevy::prelude::*;

use crate::choreo::PrimitiveRegistry;
use crate::choreo::primitives::hiphop::GrooveRegistry;
use crate::choreo::style::{StyleCatalog, StyleRegistry};

/// Styles and primitive motions. Register a third style here before scripts load:
/// its catalog (names, timing, routines) and the motion of each new primitive.
#[derive(Resource, Clone)]
pub struct DanceStyles {
    pub styles: Arc<StyleRegistry>,
    pub primitives: Arc<PrimitiveRegistry>,
    /// The hip-hop system's primitives (mapped onto beats by `.groove` scripts).
    pub grooves: Arc<GrooveRegistry>,
}

impl Default for DanceStyles {
    fn default() -> Self {
        Self {
            styles: Arc::new(StyleRegistry::builtin()),
            primitives: Arc::new(PrimitiveRegistry::celtic()),
            grooves: Arc::new(GrooveRegistry::hiphop()),
        }
    }
}

impl DanceStyles {
    /// Adds a style's catalog (replacing one of the same name).
    pub fn register_style(&mut self, style: StyleCatalog) {
        Arc::make_mut(&mut self.styles).register(style);
    }
}
