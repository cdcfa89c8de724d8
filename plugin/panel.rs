//! The dance panel (the `panel` feature, egui): song position and tempo, a beat
//! pulse (strong beats brighter), the dynamics level, a strip per dancer with
//! its moves and the playhead, play/pause/seek, and script errors.

use bevy::prelude::*;
use bevy_egui::{EguiContexts, EguiPlugin, EguiPrimaryContextPass, egui};

use crate::analysis::BeatMap;
use crate::dance::{Choreography, Dancer, ScriptErrors};
use crate::song::{BeatSource, SongClock, SongPlayback, SongPlayer, SongSpawnOrder};

/// Adds the panel (and `EguiPlugin` if the app has none).
#[derive(Default)]
pub struct MusicDancePanelPlugin;

/// How many dancers get a strip (the rest are summarised).
const STRIPS: usize = 8;
/// Seconds of timeline shown in a strip, around the playhead.
const WINDOW: f64 = 8.0;

impl Plugin for MusicDancePanelPlugin {
    fn build(&self, app: &mut App) {
        if !app.is_plugin_added::<EguiPlugin>() {
            app.add_plugins(EguiPlugin::default());
        }
        app.add_systems(EguiPrimaryContextPass, draw_panel);
    }
}

fn draw_panel(
    mut contexts: EguiContexts,
    beat_maps: Res<Assets<BeatMap>>,
    order: Res<SongSpawnOrder>,
    errors: Res<ScriptErrors>,
    mut songs: Query<(Entity, &SongPlayer, &SongClock, &mut SongPlayback)>,
    dancers: Query<(Entity, &Dancer, &Choreography)>,
) -> Result {
    let ctx = contexts.ctx_mut()?;
    let first_song = order.first();
    egui::Window::new("Music dance").default_width(420.0).show(ctx, |ui| {
        for (song, player, clock, mut playback) in &mut songs {
            let map = match &player.beats {
                BeatSource::Map(handle) => beat_maps.get(handle),
                _ => None,
            };
            song_header(ui, clock, map, &mut playback);
            ui.separator();
            // Each dancer under the song it follows, with that song's clock.
            let followers = || dancers.iter().filter(|(_, dancer, _)| dancer.followed_song(first_song) == Some(song));
            let dancer_count = followers().count();
            ui.label(format!("{dancer_count} dancers"));
            for (entity, _, choreography) in followers().take(STRIPS) {
                dancer_strip(ui, entity, choreography, clock.grid_seconds());
            }
            if dancer_count > STRIPS {
                ui.label(format!("… and {} more", dancer_count - STRIPS));
            }
        }
        if !errors.errors.is_empty() {
            ui.separator();
            ui.colored_label(egui::Color32::from_rgb(240, 90, 80), "Script errors (the last good dance keeps playing)");
            for error in &errors.errors {
                ui.monospace(&error.message);
            }
        }
        if !errors.warnings.is_empty() {
            ui.separator();
            ui.colored_label(egui::Color32::from_rgb(230, 180, 60), "Script warnings");
            for message in errors.warnings.iter().flat_map(|w| &w.messages) {
                ui.monospace(message);
            }
        }
    });
    Ok(())
}

fn song_header(ui: &mut egui::Ui, clock: &SongClock, map: Option<&BeatMap>, playback: &mut SongPlayback) {
    ui.horizontal(|ui| {
        let label = if playback.is_paused() { "▶ Play" } else { "⏸ Pause" };
        if ui.button(label).clicked() {
            playback.toggle();
        }
        ui.label(format!("{:6.2} / {:.1} s", clock.seconds(), clock.duration()));
    });
    let mut position = clock.seconds();
    let slider = egui::Slider::new(&mut position, 0.0..=clock.duration().max(0.1)).text("seek").show_value(false);
    if ui.add(slider).changed() {
        playback.seek(position);
    }
    let Some(map) = map else {
        ui.label("beats: waiting for the beat map…");
        return;
    };
    let t = clock.seconds();
    let level = map.dynamics.level_at(t.max(0.0));
    let beat = map.beat_index_at(t).map(|i| &map.beats[i]);
    ui.horizontal(|ui| {
        ui.label(format!("{:.1} BPM", map.tempo.bpm));
        // The pulse: bright right after a beat, fading over the beat; strong beats brighter.
        let (rect, _) = ui.allocate_exact_size(egui::vec2(22.0, 22.0), egui::Sense::hover());
        let fade = clock.beats().map_or(0.0, |b| 1.0 - b.rem_euclid(1.0)) as f32;
        let peak = if beat.is_some_and(|b| b.strong) { 255.0 } else { 150.0 };
        let v = (40.0 + (peak - 40.0) * fade * fade) as u8;
        ui.painter().circle_filled(rect.center(), 10.0, egui::Color32::from_rgb(v, v / 2, 30));
        if let Some(beat) = beat {
            ui.label(format!(
                "bar {} beat {} {}",
                beat.bar + 1,
                beat.in_bar,
                if beat.strong { "strong" } else { "weak" }
            ));
        }
        ui.label(format!("dynamics {level}/5"));
        let (rect, _) = ui.allocate_exact_size(egui::vec2(60.0, 12.0), egui::Sense::hover());
        ui.painter().rect_filled(rect, 2.0, egui::Color32::from_gray(40));
        let filled =
            egui::Rect::from_min_size(rect.min, egui::vec2(rect.width() * f32::from(level) / 5.0, rect.height()));
        ui.painter().rect_filled(filled, 2.0, egui::Color32::from_rgb(90, 200, 120));
    });
}

/// One dancer's moves around the playhead: a box per performed move, named, skipped moves grey.
fn dancer_strip(ui: &mut egui::Ui, entity: Entity, choreography: &Choreography, now: f64) {
    let Some(timeline) = choreography.timeline() else {
        ui.label(format!("{entity}: waiting for script and beats"));
        return;
    };
    let (rect, _) = ui.allocate_exact_size(egui::vec2(ui.available_width(), 18.0), egui::Sense::hover());
    let painter = ui.painter_at(rect);
    painter.rect_filled(rect, 2.0, egui::Color32::from_gray(25));
    let (from, to) = (now - WINDOW * 0.25, now + WINDOW * 0.75);
    let x = |t: f64| rect.left() + ((t - from) / (to - from)) as f32 * rect.width();
    let first = timeline.moves.partition_point(|m| m.end < from);
    for (index, m) in timeline.moves.iter().enumerate().skip(first).take_while(|(_, m)| m.start <= to) {
        // Sub-movements (bracketed, danced with a main movement) get the strip's lower half.
        let sub = m.main != index;
        let (top, bottom) = if sub { (rect.center().y, rect.bottom()) } else { (rect.top(), rect.center().y + 4.0) };
        let r = egui::Rect::from_x_y_ranges(x(m.start)..=x(m.end).max(x(m.start) + 1.0), top..=bottom);
        let colour = if !m.performed {
            egui::Color32::from_gray(70)
        } else if m.start <= now && now < m.end {
            egui::Color32::from_rgb(230, 170, 60)
        } else {
            egui::Color32::from_rgb(70, 110, 170)
        };
        painter.rect_filled(r.shrink(0.5), 1.0, colour);
        if r.width() > 36.0 {
            painter.text(
                r.left_center() + egui::vec2(2.0, 0.0),
                egui::Align2::LEFT_CENTER,
                &m.name,
                egui::FontId::monospace(9.0),
                egui::Color32::WHITE,
            );
        }
    }
    painter
        .line_segment([egui::pos2(x(now), rect.top()), egui::pos2(x(now), rect.bottom())], (1.5, egui::Color32::RED));
}
