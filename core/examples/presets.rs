//! Writes the computed page presets into `www/presets/`: the rig's (thesis §10.2, §10.3)
//! and the bicycle chicane's recorded run (§9.9.4). The test `committed_presets_are_current`
//! fails when the committed files differ from what this writes.
//!
//! Run with `cargo run --release -p preview-core --example presets`.

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../www/presets");
    for (file, preset) in preview_core::presets::generated()? {
        let path = dir.join(file);
        std::fs::write(&path, preset.to_json()?)?;
        println!("wrote {}", path.display());
    }
    Ok(())
}
