//! Reflection for the pure layers' data that components carry. Those modules stay free of
//! bevy, so their types are reflected here, as opaque values with their serde forms: scenes
//! and the remote protocol read and write them whole, and the inspector shows them. (`FootState`
//! is a component itself.)

use bevy::ecs::reflect::ReflectComponent;
use bevy::prelude::ReflectDefault;
use bevy::reflect::impl_reflect_opaque;
use bevy::reflect::{ReflectDeserialize, ReflectSerialize};

use crate::analysis::AnalysisSettings;
use crate::choreo::FootState;
use crate::choreo::generate::GenerateOptions;
use crate::choreo::groove::ObjectPose;
use crate::motion::{Controls, JointTransform};

impl_reflect_opaque!((in bevy_music_dance::choreo) FootState(Debug, Clone, PartialEq, Serialize, Deserialize, Component));
impl_reflect_opaque!((in bevy_music_dance::motion) Controls(Debug, Clone, Default, PartialEq, Serialize, Deserialize));
impl_reflect_opaque!((in bevy_music_dance::motion) JointTransform(Debug, Clone, PartialEq, Serialize, Deserialize));
impl_reflect_opaque!(
    (in bevy_music_dance::choreo::groove) ObjectPose(Debug, Clone, PartialEq, Serialize, Deserialize)
);
impl_reflect_opaque!(
    (in bevy_music_dance::choreo::generate) GenerateOptions(Debug, Clone, Default, PartialEq, Serialize, Deserialize)
);
impl_reflect_opaque!(
    (in bevy_music_dance::analysis) AnalysisSettings(Debug, Clone, PartialEq, Serialize, Deserialize)
);
