//! Driving a character the game brings — typically a glTF scene spawned under the
//! dancer — through the names of its nodes: nodes named like the built-in skeleton's
//! joints (`Pelvis`, `LeftHip`, `LeftKnee`, …, as the bake example's `.glb` has them)
//! take the solved joint transforms, and nodes named like the master script's controls
//! (`LEFTLEG: LeftLegCtrl` → a node `LeftLegCtrl`; the thesis rig's names for dancers
//! without a master script) follow those controls.

use std::sync::Arc;

use bevy::ecs::entity::EntityHashSet;
use bevy::prelude::*;

use super::spawn::{CustomCharacter, RigCache};
use crate::dance::{DanceSource, Dancer, DancerControls, DancerPose, DancerRig, Troupe, set_transform};
use crate::motion::{ControlId, JointTransform, Rig, control_transform};

/// Put this on a dancer whose character is a scene of its own (e.g. a glTF `SceneRoot`
/// as the dancer's child or the dancer itself): once the scene's nodes exist the plugin
/// finds them by name and drives them. Names match exactly, or after a Maya-style
/// namespace (`EXPORT_June22:LeftLegCtrl` matches `LeftLegCtrl`).
#[derive(Component, Reflect, Clone, Copy, Debug, Default)]
#[reflect(Component, Debug, Clone, Default)]
#[require(CustomCharacter)]
pub struct NamedCharacter;

/// What a [`NamedCharacter`] was bound to: its control nodes (its skeleton's joints are in
/// its [`DancerRig`], unmatched joints as [`Entity::PLACEHOLDER`]).
#[derive(Component, Clone, Debug)]
pub struct ControlNodes {
    rig: Arc<Rig>,
    nodes: Vec<ControlNode>,
}

impl ControlNodes {
    /// The bound controls and their node entities.
    pub fn nodes(&self) -> impl Iterator<Item = (ControlId, Entity)> + '_ {
        self.nodes.iter().map(|n| (n.control, n.entity))
    }
}

#[derive(Clone, Debug)]
struct ControlNode {
    control: ControlId,
    entity: Entity,
    /// The node's parent frame seen from the dancer, inverted (fixed at binding: the
    /// scene's nodes above the controls are not animated).
    from_dancer: JointTransform,
}

/// What binding reads of a scene's nodes.
type SceneNode = (Option<&'static Name>, &'static Transform, Option<&'static ChildOf>);
/// Nodes that were just named or moved under another parent.
type NewNodes = Or<(Added<Name>, Changed<ChildOf>)>;
/// Named characters that are new, or whose size changed.
type ChangedNamedCharacters = (With<NamedCharacter>, Or<(Added<NamedCharacter>, Changed<Dancer>)>);

/// Binds named characters to the nodes of their scenes, and binds them again whenever that
/// can change what they bind to: when named nodes appear under them (a scene spawning, perhaps
/// after other children were added, or spawning again), when their troupe loads, and when
/// their size changes. A dancer whose nodes match nothing yet stays unbound until they do.
#[allow(clippy::too_many_arguments)]
pub(crate) fn bind_named_characters(
    mut commands: Commands,
    mut rigs: ResMut<RigCache>,
    troupes: Res<Assets<Troupe>>,
    mut troupe_events: MessageReader<AssetEvent<Troupe>>,
    mut warned: Local<EntityHashSet>,
    named_dancers: Query<(Entity, &Dancer), With<NamedCharacter>>,
    changed_dancers: Query<Entity, ChangedNamedCharacters>,
    new_names: Query<Entity, NewNodes>,
    parents: Query<&ChildOf>,
    children: Query<&Children>,
    nodes: Query<SceneNode>,
) {
    let mut to_bind: EntityHashSet = changed_dancers.iter().collect();
    for named in &new_names {
        to_bind.extend(parents.iter_ancestors(named).filter(|e| named_dancers.contains(*e)));
    }
    if troupe_events
        .read()
        .any(|e| matches!(e, AssetEvent::LoadedWithDependencies { .. } | AssetEvent::Modified { .. }))
    {
        to_bind.extend(named_dancers.iter().map(|(e, _)| e));
    }
    for dancer_entity in to_bind {
        let Ok((_, dancer)) = named_dancers.get(dancer_entity) else { continue };
        let Some(control_names) = control_names(dancer, &troupes) else { continue };
        let named: Vec<(&str, Entity)> = children
            .iter_descendants(dancer_entity)
            .filter_map(|e| nodes.get(e).ok()?.0.map(|name| (unqualified(name.as_str()), e)))
            .collect();
        let find = |wanted: &str| named.iter().find(|(name, _)| *name == unqualified(wanted)).map(|(_, e)| *e);
        let rig = rigs.rig(dancer.leg_length);
        let joints: Vec<Entity> =
            rig.skeleton().joints.iter().map(|j| find(&j.name).unwrap_or(Entity::PLACEHOLDER)).collect();
        let controls: Vec<ControlNode> = control_names
            .into_iter()
            .filter_map(|(control, name)| {
                let entity = find(&name)?;
                Some(ControlNode { control, entity, from_dancer: parent_from_dancer(entity, dancer_entity, &nodes) })
            })
            .collect();
        let bound_joints = joints.iter().filter(|e| **e != Entity::PLACEHOLDER).count();
        if bound_joints == 0 && controls.is_empty() {
            if !named.is_empty() && warned.insert(dancer_entity) {
                warn!(
                    "dancer {dancer_entity}: no node under it is named like a joint ({}, …) or a control yet; \
                     it is bound when such nodes appear",
                    rig.skeleton().joints.iter().take(3).map(|j| j.name.as_str()).collect::<Vec<_>>().join(", ")
                );
            }
            commands.entity(dancer_entity).remove::<(DancerRig, ControlNodes)>();
            continue;
        }
        info!(
            "dancer {dancer_entity}: driving {bound_joints} of {} joints and {} controls by name",
            joints.len(),
            controls.len()
        );
        commands
            .entity(dancer_entity)
            .insert((DancerRig { rig: rig.clone(), joints }, ControlNodes { rig, nodes: controls }));
    }
}

/// Sets every control node to its control's pose.
pub(crate) fn write_control_nodes(
    dancers: Query<(&ControlNodes, &DancerControls, &DancerPose)>,
    mut transforms: Query<&mut Transform>,
) {
    for (bound, controls, pose) in &dancers {
        for node in &bound.nodes {
            let at = control_transform(node.control, &controls.0, bound.rig.skeleton(), &pose.0);
            let local = node.from_dancer.mul(&at);
            if let Ok(mut transform) = transforms.get_mut(node.entity) {
                set_transform(&mut transform, &local);
            }
        }
    }
}

/// The control names a dancer's scene may have: its master-script character's, or the
/// thesis rig's for a dancer without one. `None` while its troupe is loading.
fn control_names(dancer: &Dancer, troupes: &Assets<Troupe>) -> Option<Vec<(ControlId, String)>> {
    let thesis = || ControlId::ALL.iter().map(|c| (*c, c.thesis_name().to_string())).collect();
    match &dancer.script {
        DanceSource::Troupe { troupe, character } => {
            let plan = &troupes.get(troupe)?.plan;
            let Some(character) = plan.characters.iter().find(|c| c.id == *character) else { return Some(thesis()) };
            Some(
                character
                    .controls
                    .iter()
                    .filter_map(|(key, name)| Some((ControlId::from_body_key(key)?, name.clone())))
                    .collect(),
            )
        }
        DanceSource::Dance(_) | DanceSource::Groove(_) | DanceSource::Generated { .. } => Some(thesis()),
    }
}

/// A node name without its Maya-style namespace.
fn unqualified(name: &str) -> &str {
    name.rsplit(':').next().unwrap_or(name)
}

/// The inverse of `node`'s parent frame in the dancer's frame: the product of the local
/// transforms from the dancer down to the node's parent.
fn parent_from_dancer(node: Entity, dancer: Entity, nodes: &Query<SceneNode>) -> JointTransform {
    let mut frame = JointTransform::IDENTITY;
    let mut current = nodes.get(node).ok().and_then(|(_, _, parent)| parent.map(ChildOf::parent));
    while let Some(entity) = current
        && entity != dancer
    {
        let Ok((_, transform, parent)) = nodes.get(entity) else { break };
        let local = JointTransform::new(
            glam::Vec3::from_array(transform.translation.to_array()),
            glam::Quat::from_array(transform.rotation.to_array()),
        );
        frame = local.mul(&frame);
        current = parent.map(ChildOf::parent);
    }
    frame.inverse()
}
