//! The Khronos glTF validator on a baked `.glb`, where Node.js and the validator are
//! installed (`npm install --prefix tools/gltf-validator`); skipped, saying so, elsewhere.

use std::process::Command;

use super::{asset, reel};
use crate::export::write_glb;

#[test]
fn the_khronos_validator_finds_no_errors_or_warnings() {
    let package = asset("tools/gltf-validator/node_modules/gltf-validator/package.json");
    let node = Command::new("node").arg("--version").output();
    if node.is_err() || !std::path::Path::new(&package).exists() {
        eprintln!("SKIPPED the Khronos glTF validator: needs `node` and `npm install --prefix tools/gltf-validator`");
        return;
    }
    let path = std::env::temp_dir().join(format!("bevy_music_dance_validator_{}.glb", std::process::id()));
    std::fs::write(&path, write_glb(&reel().dancers[0].clip, "reel_1").unwrap()).unwrap();
    let output = Command::new("node").arg(asset("tools/gltf-validator/validate.mjs")).arg(&path).output().unwrap();
    let _ = std::fs::remove_file(&path);
    let report = String::from_utf8_lossy(&output.stdout);
    eprintln!("{report}{}", String::from_utf8_lossy(&output.stderr));
    assert!(output.status.success(), "the validator reported problems:\n{report}");
    assert!(report.contains(": 0 errors, 0 warnings"), "{report}");
}
