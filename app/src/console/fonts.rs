//! The browser's fonts: egui's own two (Hack for monospace text, Ubuntu Light for the rest, with
//! Ubuntu Light behind Hack for the characters Hack lacks), as the desktop has them, but cut to
//! the scripts and symbols the workstation's text can hold (`assets/fonts/subset.sh`), their
//! hinting kept. The page carries them in its module, so the browser build leaves egui's whole
//! fonts out (53 kB less gzipped): the page's module is held to 3 MB gzipped.

use std::sync::Arc;

use egui::{FontData, FontDefinitions, FontFamily};

const HACK: &[u8] = include_bytes!("../../../assets/fonts/Hack-Regular-ui.ttf");
const UBUNTU_LIGHT: &[u8] = include_bytes!("../../../assets/fonts/Ubuntu-Light-ui.ttf");

/// The fonts of the browser's workstation, to give its egui context before the first frame.
#[must_use]
pub fn web_fonts() -> FontDefinitions {
    let mut fonts = FontDefinitions::empty();
    for (name, data) in [("Hack", HACK), ("Ubuntu-Light", UBUNTU_LIGHT)] {
        fonts.font_data.insert(name.to_owned(), Arc::new(FontData::from_static(data)));
    }
    fonts.families.insert(FontFamily::Monospace, vec!["Hack".into(), "Ubuntu-Light".into()]);
    fonts.families.insert(FontFamily::Proportional, vec!["Ubuntu-Light".into()]);
    fonts
}

#[cfg(test)]
mod tests {
    use std::path::Path;

    use egui::FontId;
    use egui::epaint::text::{Fonts, TextOptions};

    use super::*;

    /// Every character of the workstation's sources (its text, and more: comments too).
    fn source_characters() -> std::collections::BTreeSet<char> {
        fn walk(dir: &Path, out: &mut std::collections::BTreeSet<char>) {
            for entry in std::fs::read_dir(dir).unwrap().flatten() {
                let path = entry.path();
                if path.is_dir() {
                    walk(&path, out);
                } else if path.extension().is_some_and(|e| e == "rs" || e == "txt" || e == "json") {
                    out.extend(std::fs::read_to_string(&path).unwrap().chars());
                }
            }
        }
        let root = Path::new(env!("CARGO_MANIFEST_DIR"));
        let mut chars = std::collections::BTreeSet::new();
        for dir in ["src", "core/src", "view/src", "../assets/scripts"] {
            walk(&root.join(dir), &mut chars);
        }
        chars.retain(|c| !c.is_control());
        chars
    }

    #[test]
    fn the_browser_fonts_have_every_character_the_desktop_fonts_give_the_workstation() {
        let mut desktop = Fonts::new(TextOptions::default(), FontDefinitions::default());
        let mut web = Fonts::new(TextOptions::default(), web_fonts());
        // What the sources hold (the text an operator reads), and what an operator may type
        // beyond it: Latin, Greek, Cyrillic, common symbols.
        let mut chars = source_characters();
        assert!(chars.len() > 150, "the sources read: {} characters", chars.len());
        chars.extend("Équerre à 90° · Ørsted · ŁĘŻ αβγ ΔΘΩ µ Привет ± × … — € ² ½ ©".chars());
        for family in [FontId::proportional(14.0), FontId::monospace(14.0)] {
            let missing: String = chars
                .iter()
                .filter(|&&c| desktop.has_glyph(&family, c) && !web.has_glyph(&family, c))
                .collect();
            assert!(missing.is_empty(), "{family:?} lacks in the browser: {missing}");
            assert!(web.has_glyphs(&family, "Привет αβγ Équerre ± µ"));
        }
    }
}
