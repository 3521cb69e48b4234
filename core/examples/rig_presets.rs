//! Writes the page presets `www/presets/rig-force.json` and
//! `www/presets/rig-preprocessor.json` from the rig designs (thesis §10.2, §10.3). The
//! test `rig_presets_synthesise_through_the_cli_design_and_are_up_to_date` fails when the
//! committed files differ from what this writes.
//!
//! Run with `cargo run -p preview-core --example rig_presets`.

use preview_core::rig::presets;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../www/presets");
    std::fs::create_dir_all(&dir)?;
    for (file, preset) in presets()? {
        let path = dir.join(file);
        std::fs::write(&path, serde_json::to_string_pretty(&preset)? + "\n")?;
        println!("wrote {}", path.display());
    }
    Ok(())
}
