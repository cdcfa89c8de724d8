//! Acceptance tests of the Celtic choreography (issue 5): whole scripts compiled on a beat
//! grid and sampled at 1 kHz.

mod constraints;
mod contact;
mod dynamics;
mod rig;
mod timing;

use crate::analysis::{Beat, BeatMap};
use crate::choreo::style::{StyleCatalog, StyleRegistry};
use crate::choreo::{CompileSettings, PrimitiveRegistry, Timeline, Warning, compile};
use crate::motion::Controls;
use crate::script::{DancePlan, MemorySource, ResolveOptions, TroupePlan, resolve_dance, resolve_troupe};

/// The sampling step of the acceptance tests: 1 kHz.
pub const STEP: f64 = 0.001;

/// The thesis's figure 5.2 script and its master script (it uses the user routine DUALCUT).
pub const FIG_5_2_DANCE: &str = include_str!("../../../tests/fixtures/scripts/fig5_2.dance");
pub const FIG_5_2_TROUPE: &str = include_str!("../../../tests/fixtures/scripts/fig5_2.troupe");
pub const DUAL_CUT: &str = include_str!("../../../tests/fixtures/scripts/dualCut.txt");

/// Every Celtic routine and primitive once, each followed by a WAIT so the dancer comes
/// to rest between them.
pub const EVERY_MOVE: &str = "START 1
WAIT;
SIDESTEP; WAIT;
SLIDINGSTEP; WAIT;
STEPFORWARD; WAIT;
STEPBACK; WAIT;
JUMPBACK; WAIT;
SHUFFLEHOPBACK; WAIT;
KNEEBENDHOP; WAIT;
FRONTCLICKJUMP; WAIT;
CLICKZIGZAG 2; WAIT;
CUT; WAIT;
CUTBACK; WAIT;
ZIGZAG 2; WAIT;
TURN: Right 1; WAIT;
TURN: Left 2; WAIT;
HOP; WAIT;
SHORTHOP; WAIT;
HOPFORWARD; WAIT;
CROSS: Front; WAIT;
LONGSTEP; SLIDEBEHINDSTEP; WAIT;
HEELSUP; HEELSDOWN; WAIT;
HEELSUP: Back; HEELSDOWN: Back; WAIT;
SWINGHEELSIN; SWINGHEELSOUT; WAIT;
CLICKHEELSIN; CLICKHEELSOUT; WAIT;
STAMP: Front; WAIT;
LIFTLEG: Front; DROPLEG: Front; WAIT;
LIFTLEG: Front; DROPLEGBEHIND: Front; WAIT;
LIFTLEG: Back; KNEEBEND: Back; STAMPDOWN: Back; WAIT;
CUTBEND: Front; STAMPDOWN: Front; WAIT;
TAPOUT: Front; TAPBACK: Front; STAMPDOWN: Back; WAIT;
STEPFORWARD; STEPBACK; WAIT;
";

/// A grid at 120 BPM that slows to 100 BPM after beat 24, `seconds` long; the first beat
/// is at 0.1 s.
pub fn tempo_change_grid(seconds: f64) -> BeatMap {
    let mut map = BeatMap::constant_tempo(120.0, seconds, 0.1, 4);
    let mut t = map.beats[24].time;
    let mut k = 25;
    map.beats.truncate(25);
    while t + 0.6 <= seconds {
        t += 0.6;
        map.beats.push(Beat::in_meter(t, 1.0, k, 4));
        k += 1;
    }
    map
}

/// Resolves a `.dance` text with the Celtic style; panics on script errors.
pub fn plan(text: &str) -> DancePlan {
    let resolved = resolve_dance("test.dance", text, &StyleCatalog::celtic(), ResolveOptions::default());
    assert!(!resolved.has_errors(), "{}", resolved.render_diagnostics());
    resolved.value
}

/// Resolves the figure 5.2 master script (with its DUALCUT routine), the dance body
/// repeated `times` times after its START line.
pub fn fig_5_2_troupe(times: usize) -> TroupePlan {
    let (start, body) = FIG_5_2_DANCE.split_once('\n').expect("START line");
    let dance = format!("{start}\n{}", body.repeat(times));
    let source = MemorySource::new().with("fig5_2.dance", dance).with("dualCut.txt", DUAL_CUT);
    let resolved =
        resolve_troupe("fig5_2.troupe", FIG_5_2_TROUPE, &source, &StyleRegistry::builtin(), ResolveOptions::default());
    assert!(!resolved.has_errors(), "{}", resolved.render_diagnostics());
    resolved.value
}

/// Compiles with the Celtic primitives and default settings.
pub fn compile_celtic(plan: &DancePlan, beats: &BeatMap) -> (Timeline, Vec<Warning>) {
    compile(plan, beats, &PrimitiveRegistry::celtic(), &CompileSettings::default())
}

/// Samples `timeline` every `step` seconds from 0 to half a second past its end.
pub fn samples(timeline: &Timeline, step: f64) -> impl Iterator<Item = (f64, Controls)> + '_ {
    let n = ((timeline.end() + 0.5) / step).ceil() as usize;
    let mut controls = Controls::default();
    (0..=n).map(move |i| {
        let t = i as f64 * step;
        timeline.sample_into(t, &mut controls);
        (t, controls)
    })
}

#[test]
fn figure_5_2_compiles_with_no_warnings() {
    let troupe = fig_5_2_troupe(1);
    let beats = tempo_change_grid(120.0);
    let (timeline, warnings) = compile_celtic(&troupe.characters[0].dance, &beats);
    assert!(warnings.is_empty(), "{warnings:#?}");
    assert!(timeline.moves.len() > 100);
    assert!(timeline.moves.iter().all(|m| m.performed));
}
