//! How a baked dance fits its song, measured from the frames as a viewer would see them: the
//! share of the song's beats the dancer moves on, the Beat Align Score, foot strikes on the beat
//! grid, planted feet that slide, the lowest point of the feet against the floor, knees bent
//! the wrong way, and the spans where the dancer stands still. The `dance_report` example
//! prints these for every character of a troupe; `docs/dance-report.md` says what good
//! values are.

use glam::Vec3;

use super::bake::BakedClip;
use crate::analysis::BeatMap;
use crate::choreo::{TimedMove, Timeline};
use crate::motion::{BodyDims, JointId, JointTransform, Side};
use crate::script::{IdleSpan, idle_spans};

/// A beat is danced when some joint moves at least this far (metres) within it.
pub const DANCED_MOTION: f32 = 0.01;
/// Gaussian smoothing of the joint speed before its minima are taken, seconds (Bailando's
/// 5 frames at 60 fps).
pub const SPEED_SMOOTHING: f64 = 5.0 / 60.0;
/// σ of the Beat Align Score, seconds (3 frames at 60 fps).
pub const ALIGN_SIGMA: f64 = 3.0 / 60.0;
/// A foot strike counts as on the grid within this many seconds of a beat or half-beat.
pub const STRIKE_WINDOW: f64 = 0.040;
/// A foot is down when its sole is at most this high, metres; it has been lifted (so that
/// coming down again is a strike) once its sole rose above [`LIFTED`].
pub const DOWN: f32 = 0.005;
/// A foot whose sole rose above this height, metres, has been lifted: its next coming down is a strike.
pub const LIFTED: f32 = 0.02;
/// The ball of a foot at most this high (metres) is planted: it must not slide.
pub const PLANTED: f32 = 0.001;

/// What [`measure`] found in one dancer's clip.
#[derive(Clone, Debug, PartialEq)]
pub struct DanceMeasures {
    /// The song's beats (those the clip covers) and how many of them the dancer moves on.
    pub beats: usize,
    /// How many of those beats the dancer moves on (some joint moves at least [`DANCED_MOTION`]).
    pub beats_danced: usize,
    /// Beat Align Score (Bailando, CVPR 2022; EDGE, CVPR 2023): the mean over the song's beats
    /// of `exp(-d² / 2σ²)`, `d` the distance to the nearest kinematic beat (a local minimum of
    /// the smoothed mean joint speed), σ = [`ALIGN_SIGMA`].
    pub beat_align_score: f64,
    /// Feet arriving on the floor, and how many of them within [`STRIKE_WINDOW`] of a beat or
    /// half-beat.
    pub strikes: usize,
    /// How many of those strikes came within [`STRIKE_WINDOW`] of a beat or half-beat.
    pub strikes_on_grid: usize,
    /// The farthest a planted foot's ball slid, metres, outside the moves that slide it by
    /// design.
    pub planted_drift: f32,
    /// The lowest any sole point (heel or ball) went, metres above the floor (negative: below).
    pub lowest_foot: f32,
    /// The most a knee bent backwards, radians (0: never).
    pub backward_knee: f32,
    /// The farthest the dancer's root went from where it stood at the start, metres (floor
    /// plane), and how far from it the dance ends: how much stage a dance needs, and whether
    /// the dancer comes back to its place.
    pub farthest_travel: f32,
    /// How far the root is from its starting spot at the last frame, metres (floor plane).
    pub end_travel: f32,
    /// Spans longer than a bar where the song has beats and the dancer no move.
    pub idle: Vec<IdleSpan>,
    /// The mean speed of the joints over each bar of the song, metres per second (how much the
    /// dancer moves there: set against the bars' loudness, it shows whether the dance grows
    /// with the music).
    pub bar_speed: Vec<f32>,
}

impl DanceMeasures {
    /// The share of the song's beats danced, 0..=1.
    pub fn danced_share(&self) -> f64 {
        share(self.beats_danced, self.beats)
    }

    /// The share of foot strikes on the beat grid, 0..=1 (1 with no strikes at all).
    pub fn strikes_on_grid_share(&self) -> f64 {
        if self.strikes == 0 { 1.0 } else { share(self.strikes_on_grid, self.strikes) }
    }
}

fn share(part: usize, whole: usize) -> f64 {
    if whole == 0 { 0.0 } else { part as f64 / whole as f64 }
}

/// Measures `clip` (baked from `timeline`) against the song's `beats`. `slides` tells which
/// moves slide their leg's foot on the floor by design (the style's registry knows).
pub fn measure(
    clip: &BakedClip,
    timeline: &Timeline,
    beats: &BeatMap,
    slides: &dyn Fn(&TimedMove) -> bool,
) -> DanceMeasures {
    let world = world_positions(clip);
    let n = clip.skeleton.joints.len();
    let frames = clip.frames();
    let at = |f: usize, j: JointId| world[f * n + j.index()].translation;
    let times: Vec<f64> = beats.beats.iter().map(|b| b.time).filter(|&t| t <= clip.duration()).collect();

    let frame_of = |t: f64| ((t * clip.fps).round().max(0.0) as usize).min(frames - 1);
    let beats_danced = (0..times.len())
        .filter(|&i| {
            // The beat's span runs to the next beat (past the last one, one local period).
            let (a, b) = (frame_of(times[i]), frame_of(beats.seconds_at(i as f64 + 1.0)));
            (0..n).any(|j| {
                let start = world[a * n + j].translation;
                (a..=b).any(|f| world[f * n + j].translation.distance(start) >= DANCED_MOTION)
            })
        })
        .count();

    let speed = joint_speeds(&world, n, frames, clip.fps);
    let kinematic = kinematic_beats(&speed, clip.fps);
    let beat_align_score = if times.is_empty() {
        0.0
    } else {
        let score = |t: f64| {
            let i = kinematic.partition_point(|&k| k < t);
            let d = [i.checked_sub(1), Some(i)]
                .into_iter()
                .flatten()
                .filter_map(|k| kinematic.get(k))
                .map(|&k| (k - t).abs())
                .fold(f64::INFINITY, f64::min);
            (-d * d / (2.0 * ALIGN_SIGMA * ALIGN_SIGMA)).exp()
        };
        times.iter().map(|&t| score(t)).sum::<f64>() / times.len() as f64
    };

    let dims = timeline.dims;
    let mut strikes = 0;
    let mut strikes_on_grid = 0;
    let mut planted_drift = 0.0f32;
    let mut lowest_foot = f32::INFINITY;
    let mut backward_knee = 0.0f32;
    for side in Side::BOTH {
        let [_, knee, ankle, toes] = JointId::leg(side);
        let mut lifted = false;
        let mut anchor: Option<Vec3> = None;
        let mut slid = false;
        for f in 0..frames {
            let t = clip.time(f);
            let ball = at(f, toes);
            let heel = world[f * n + ankle.index()].point(heel_offset(&dims));
            let sole = ball.y.min(heel.y);
            lowest_foot = lowest_foot.min(sole);
            backward_knee = backward_knee.max(-knee_bend(&clip.frame(f)[knee.index()]));
            if sole > LIFTED {
                lifted = true;
            } else if sole <= DOWN && lifted {
                lifted = false;
                strikes += 1;
                if distance_to_grid(t, beats) <= STRIKE_WINDOW {
                    strikes_on_grid += 1;
                }
            }
            // A slide runs to its end between two frames: the frame after it anchors anew.
            let sliding = timeline.running_at(t).any(|m| m.leg == Some(side) && slides(m));
            match anchor {
                Some(spot) if ball.y <= PLANTED && !sliding && !slid => {
                    planted_drift = planted_drift.max(Vec3::new(ball.x - spot.x, 0.0, ball.z - spot.z).length());
                }
                _ => anchor = (ball.y <= PLANTED).then_some(ball),
            }
            slid = sliding;
        }
    }

    let home = at(0, JointId::Root);
    let away = |f: usize| {
        let p = at(f, JointId::Root);
        Vec3::new(p.x - home.x, 0.0, p.z - home.z).length()
    };
    let farthest_travel = (0..frames).map(away).fold(0.0, f32::max);
    let busy = timeline.moves.iter().map(|m| (m.slot_start_beat, m.slot_end_beat));
    DanceMeasures {
        beats: times.len(),
        beats_danced,
        beat_align_score,
        strikes,
        strikes_on_grid,
        planted_drift,
        lowest_foot: if lowest_foot.is_finite() { lowest_foot } else { 0.0 },
        backward_knee,
        farthest_travel,
        end_travel: away(frames - 1),
        idle: idle_spans(busy, beats),
        bar_speed: bar_speeds(&speed, beats, clip.fps),
    }
}

/// Every joint's stage-space transform at every frame, frame-major like the clip.
fn world_positions(clip: &BakedClip) -> Vec<JointTransform> {
    let n = clip.skeleton.joints.len();
    let mut world = vec![JointTransform::IDENTITY; clip.frames() * n];
    for (f, out) in world.chunks_exact_mut(n).enumerate() {
        clip.skeleton.world_into(clip.frame(f), out);
    }
    world
}

/// Times (seconds) of the local minima of the mean joint speed, smoothed with a Gaussian of
/// [`SPEED_SMOOTHING`]: where the body comes to rest between moves, its kinematic beats.
fn kinematic_beats(speed: &[f64], fps: f64) -> Vec<f64> {
    if speed.len() < 2 {
        return Vec::new();
    }
    let sigma = SPEED_SMOOTHING * fps;
    let radius = (4.0 * sigma).ceil() as isize;
    let kernel: Vec<f64> = (-radius..=radius).map(|k| (-(k * k) as f64 / (2.0 * sigma * sigma)).exp()).collect();
    let smooth: Vec<f64> = (0..speed.len() as isize)
        .map(|i| {
            let (mut sum, mut weight) = (0.0, 0.0);
            for (k, w) in (-radius..=radius).zip(&kernel) {
                // Mirrored at the ends, as scipy's gaussian_filter does by default.
                let mut j = i + k;
                if j < 0 {
                    j = -j - 1;
                }
                if j >= speed.len() as isize {
                    j = 2 * speed.len() as isize - j - 1;
                }
                let j = j.clamp(0, speed.len() as isize - 1) as usize;
                sum += w * speed[j];
                weight += w;
            }
            sum / weight
        })
        .collect();
    // Speed sample `i` lies between frames `i` and `i + 1`.
    (1..smooth.len() - 1)
        .filter(|&i| smooth[i] < smooth[i - 1] && smooth[i] < smooth[i + 1])
        .map(|i| (i as f64 + 0.5) / fps)
        .collect()
}

/// The mean speed of the joints from each frame to the next, metres per second.
fn joint_speeds(world: &[JointTransform], n: usize, frames: usize, fps: f64) -> Vec<f64> {
    (0..frames.saturating_sub(1))
        .map(|f| {
            let moved: f32 =
                (0..n).map(|j| world[(f + 1) * n + j].translation.distance(world[f * n + j].translation)).sum();
            f64::from(moved) / n as f64 * fps
        })
        .collect()
}

/// The mean joint speed over each bar of `beats`, metres per second (0 for bars past the clip).
fn bar_speeds(speed: &[f64], beats: &BeatMap, fps: f64) -> Vec<f32> {
    (0..beats.bar_count())
        .map(|bar| {
            let frame =
                |b: u32| ((beats.seconds_at(beats.bar_start(b)) * fps).round().max(0.0) as usize).min(speed.len());
            let inside = &speed[frame(bar)..frame(bar + 1).max(frame(bar))];
            if inside.is_empty() { 0.0 } else { (inside.iter().sum::<f64>() / inside.len() as f64) as f32 }
        })
        .collect()
}

/// The heel's sole point in the ankle's frame: under the ankle, behind it.
fn heel_offset(dims: &BodyDims) -> Vec3 {
    Vec3::new(0.0, -dims.ankle_height, -dims.heel_back)
}

/// A knee's bend about its hinge (the local X axis), radians: positive bends the shin back
/// under the thigh, as a knee does; negative is a knee bent backwards.
fn knee_bend(knee: &JointTransform) -> f32 {
    let q = knee.rotation;
    // The twist about X, in -π..π (the hinge is X; the other axes carry no rotation).
    let angle = 2.0 * q.x.atan2(q.w);
    if angle > std::f32::consts::PI {
        angle - std::f32::consts::TAU
    } else if angle < -std::f32::consts::PI {
        angle + std::f32::consts::TAU
    } else {
        angle
    }
}

/// Seconds from `t` to the nearest beat or half-beat of `beats`.
fn distance_to_grid(t: f64, beats: &BeatMap) -> f64 {
    let half = (beats.beat_at(t) * 2.0).round() / 2.0;
    (beats.seconds_at(half) - t).abs()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::choreo::{CompileSettings, PrimitiveRegistry, compile};
    use crate::export::bake;
    use crate::script::{ResolveOptions, resolve_dance};

    fn measured(script: &str) -> DanceMeasures {
        let map = BeatMap::constant_tempo(120.0, 12.0, 0.5, 4);
        let plan =
            resolve_dance("t.dance", script, &crate::choreo::style::StyleCatalog::celtic(), ResolveOptions::default());
        assert!(!plan.has_errors());
        let registry = PrimitiveRegistry::celtic();
        let (timeline, _) = compile(&plan.value, &map, &registry, &CompileSettings::default());
        let clip = bake(&timeline, map.duration, 60.0).expect("bakes");
        measure(&clip, &timeline, &map, &|m| registry.get(&m.name).is_some_and(|p| p.slides_foot()))
    }

    #[test]
    fn a_dance_on_the_beat_from_first_to_last_beat_measures_well() {
        // 0.5 s to 12 s: 24 beats; the moves cover 24 beats from beat 1.
        let m = measured("START BEAT 1\nSIDESTEP 6; HOP 8; SLIDINGSTEP 4; SHUFFLEHOPBACK 4; CUT 2;");
        assert_eq!(m.beats, 24);
        assert!(m.danced_share() > 0.9, "{m:?}");
        assert!(m.beat_align_score > 0.3, "{m:?}");
        assert!(m.strikes > 10 && m.strikes_on_grid_share() > 0.9, "{m:?}");
        assert!(m.planted_drift <= 0.001, "{m:?}");
        assert!(m.lowest_foot > -1e-4 && m.backward_knee < 1e-3, "{m:?}");
        assert!(m.idle.is_empty(), "{m:?}");
    }

    #[test]
    fn standing_still_and_off_beat_moves_show() {
        // Hops landing an eighth and a quarter of a beat early, then nothing for 17 beats.
        let m = measured("START BEAT 1\nHOP^ 6; HOP^^ 6;");
        assert!(m.danced_share() < 0.5, "{m:?}");
        assert_eq!(m.idle.len(), 1);
        let on_grid = measured("START BEAT 1\nHOP 40;");
        assert!(m.strikes_on_grid_share() < on_grid.strikes_on_grid_share(), "{m:?} vs {on_grid:?}");
        assert!(m.beat_align_score < on_grid.beat_align_score, "{m:?} vs {on_grid:?}");
    }

    #[test]
    fn a_still_dancer_has_no_kinematic_beats() {
        let m = measured("START BEAT 1\nWAIT 40;");
        assert_eq!((m.beats_danced, m.strikes), (0, 0));
        assert_eq!(m.beat_align_score, 0.0);
        assert!(m.idle.is_empty(), "a WAIT is a move");
    }
}
