//! Baking a compiled dance into keys: the timeline sampled at a fixed frame rate and solved
//! by the rig, every joint's local transform at every frame. Both file writers (BVH, glTF)
//! take this clip, so they write the same motion.

use crate::choreo::{SampleCursor, Timeline};
use crate::motion::{Controls, JointId, JointTransform, Rig, Skeleton};

/// The most frames one clip may have (about nine hours at 30 fps): a bad duration or frame
/// rate is an error, not an attempt to allocate the memory.
pub const MAX_FRAMES: usize = 1_000_000;

/// Why a dance could not be baked.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum BakeError {
    /// The frame rate (frames per second) given is zero, negative or not finite.
    #[error("the frame rate must be a positive number, not {0}")]
    FrameRate(f64),
    /// The length in seconds given is negative or not finite.
    #[error("the length must be zero or more seconds, not {0}")]
    Duration(f64),
    /// The clip would have more than [`MAX_FRAMES`] frames.
    #[error("{frames} frames are more than the {MAX_FRAMES} one file may hold")]
    TooLong {
        /// How many frames the length and frame rate ask for.
        frames: f64,
    },
}

/// One dancer's motion as keys: `frames` poses `1 / fps` seconds apart from song time 0,
/// each joint's transform in its parent's frame (what BVH channels and glTF node
/// animations hold).
#[derive(Clone, Debug, PartialEq)]
pub struct BakedClip {
    /// The skeleton the keys belong to.
    pub skeleton: Skeleton,
    /// Frames per second: frame `f` is at song time `f / fps` seconds.
    pub fps: f64,
    /// Frame-major: frame `f`'s joints are `local[f * joints .. (f + 1) * joints]`.
    local: Vec<JointTransform>,
}

impl BakedClip {
    /// How many frames there are (at least one).
    pub fn frames(&self) -> usize {
        self.local.len() / self.skeleton.joints.len()
    }

    /// The song time of frame `f`, seconds.
    pub fn time(&self, frame: usize) -> f64 {
        frame as f64 / self.fps
    }

    /// The time of the last frame: the clip's length in seconds.
    pub fn duration(&self) -> f64 {
        self.time(self.frames() - 1)
    }

    /// Every joint's local transform at frame `f`, indexed by [`JointId::index`].
    pub fn frame(&self, frame: usize) -> &[JointTransform] {
        let n = self.skeleton.joints.len();
        &self.local[frame * n..(frame + 1) * n]
    }

    /// One joint's local transform at every frame.
    pub fn track(&self, joint: JointId) -> impl ExactSizeIterator<Item = &JointTransform> + '_ {
        self.local.iter().skip(joint.index()).step_by(self.skeleton.joints.len())
    }
}

/// Whether the rig moves a joint's translation (the root across the stage, the pelvis up,
/// down and between the feet): these joints get translation keys; every other joint keeps
/// its rest offset and is keyed by rotation only.
pub fn translates(joint: JointId) -> bool {
    matches!(joint, JointId::Root | JointId::Pelvis)
}

/// How many frames cover `duration` seconds at `fps`: frame 0 at time 0 and the last one
/// at or just past `duration`.
pub fn frame_count(duration: f64, fps: f64) -> Result<usize, BakeError> {
    if !(fps.is_finite() && fps > 0.0) {
        return Err(BakeError::FrameRate(fps));
    }
    if !(duration.is_finite() && duration >= 0.0) {
        return Err(BakeError::Duration(duration));
    }
    // The small tolerance keeps 71 s at 30 fps at 2131 frames despite rounding.
    let frames = (duration * fps - 1e-6).ceil().max(0.0) + 1.0;
    if frames > MAX_FRAMES as f64 {
        return Err(BakeError::TooLong { frames });
    }
    Ok(frames as usize)
}

/// Samples `timeline` every `1 / fps` seconds from time 0 until `duration` (the song's
/// length) and solves each frame with the built-in character sized as the timeline's dancer.
pub fn bake(timeline: &Timeline, duration: f64, fps: f64) -> Result<BakedClip, BakeError> {
    let frames = frame_count(duration, fps)?;
    let rig = Rig::new(Skeleton::built_in(timeline.dims));
    let n = rig.skeleton().joints.len();
    let mut cursor = SampleCursor::default();
    let controls: Vec<Controls> = (0..frames)
        .map(|f| {
            let mut controls = Controls::default();
            timeline.sample_with(f as f64 / fps, &mut cursor, &mut controls);
            controls
        })
        .collect();
    let mut local = vec![JointTransform::IDENTITY; frames * n];
    // The frames solve like a troupe: four per SIMD lane group.
    rig.solve_locals(controls.iter().zip(local.chunks_exact_mut(n)));
    Ok(BakedClip { skeleton: rig.skeleton().clone(), fps, local })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::export::tests::reel;

    #[test]
    fn frames_cover_the_song_from_zero_to_its_end() {
        assert_eq!(frame_count(71.0, 30.0), Ok(2131));
        assert_eq!(frame_count(71.01, 30.0), Ok(2132));
        assert_eq!(frame_count(0.0, 24.0), Ok(1));
        assert_eq!(frame_count(1.0, 0.0), Err(BakeError::FrameRate(0.0)));
        assert!(matches!(frame_count(f64::NAN, 30.0), Err(BakeError::Duration(_))));
        assert!(matches!(frame_count(-1.0, 30.0), Err(BakeError::Duration(_))));
        assert!(matches!(frame_count(1e9, 30.0), Err(BakeError::TooLong { .. })));
        assert!(matches!(frame_count(1.0, f64::INFINITY), Err(BakeError::FrameRate(_))));
    }

    #[test]
    fn the_clip_holds_the_rigs_solution_at_every_frame_time() {
        let show = reel();
        let dancer = &show.dancers[0];
        let clip = &dancer.clip;
        assert_eq!(clip.frames(), frame_count(show.duration, show.fps).unwrap());
        assert!(clip.duration() >= show.duration && clip.duration() < show.duration + 1.0 / show.fps);
        let rig = Rig::new(clip.skeleton.clone());
        assert_eq!(clip.skeleton, Skeleton::built_in(dancer.timeline.dims));
        for f in [0, 1, clip.frames() / 3, clip.frames() - 1] {
            let pose = rig.solve(&dancer.timeline.sample(clip.time(f)));
            assert_eq!(clip.frame(f), &pose.local[..]);
        }
        assert_eq!(clip.track(JointId::Pelvis).len(), clip.frames());
    }

    #[test]
    fn only_the_root_and_pelvis_ever_leave_their_rest_offsets() {
        // What lets the writers key every other joint by rotation alone.
        let show = reel();
        for dancer in &show.dancers {
            let clip = &dancer.clip;
            for (joint, id) in clip.skeleton.joints.iter().zip(JointId::ALL) {
                let moved = clip.track(id).any(|t| (t.translation - joint.rest_offset).length() > 1e-6);
                assert_eq!(moved, translates(id), "{}", joint.name);
            }
        }
    }
}
