//! The browser's fonts: egui's own two (Hack for monospace text, Ubuntu Light for the rest, with
//! Ubuntu Light behind Hack for the characters Hack lacks), as the desktop has them, but cut to
//! the scripts and symbols the workstation's text can hold (`assets/fonts/subset.sh`), their
//! hinting kept. The page carries them in its module, so the browser build leaves egui's whole
//! fonts out (51 kB less gzipped): the page's module is held to 3 MB gzipped. Ubuntu Light's cut
//! is named "Ubuntu Light derivative teleassist" and carries its licence, as the Ubuntu Font
//! Licence asks of a modified version.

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

    /// Every character of the repository's sources and data (the text an operator reads, and
    /// more: comments too), the build's outputs left out.
    fn source_characters() -> std::collections::BTreeSet<char> {
        fn walk(dir: &Path, out: &mut std::collections::BTreeSet<char>) {
            for entry in std::fs::read_dir(dir).unwrap().flatten() {
                let path = entry.path();
                let name = entry.file_name();
                if path.is_dir() {
                    if name != "target" && !name.to_string_lossy().starts_with('.') {
                        walk(&path, out);
                    }
                } else if path
                    .extension()
                    .is_some_and(|e| ["rs", "txt", "json", "toml", "wgsl"].iter().any(|x| e == *x))
                {
                    out.extend(std::fs::read_to_string(&path).unwrap().chars());
                }
            }
        }
        let mut chars = std::collections::BTreeSet::new();
        walk(&Path::new(env!("CARGO_MANIFEST_DIR")).join(".."), &mut chars);
        chars.retain(|c| !c.is_control());
        chars
    }

    #[test]
    fn the_ubuntu_cut_is_named_as_its_licence_asks_and_carries_it() {
        let utf16 = |s: &str| s.encode_utf16().flat_map(u16::to_be_bytes).collect::<Vec<u8>>();
        let has = |needle: &[u8]| UBUNTU_LIGHT.windows(needle.len()).any(|w| w == needle);
        assert!(has(&utf16("Ubuntu Light derivative teleassist")));
        assert!(has(&utf16("UBUNTU FONT LICENCE Version 1.0")));
    }

    #[test]
    fn the_browser_fonts_have_every_character_the_desktop_fonts_give_the_workstation() {
        let mut desktop = Fonts::new(TextOptions::default(), FontDefinitions::default());
        let mut web = Fonts::new(TextOptions::default(), web_fonts());
        // What the sources hold (the text an operator reads), and what an operator may type
        // beyond it: Latin, Greek, Cyrillic, common symbols.
        let mut chars = source_characters();
        let beyond_ascii = chars.iter().filter(|c| !c.is_ascii()).count();
        assert!(beyond_ascii > 40, "the sources read hold {beyond_ascii} characters beyond ASCII");
        chars.extend("Équerre à 90° · Ørsted · ŁĘŻ αβγ ΔΘΩ µ Привет ± × … — € ² ½ ©".chars());
        for family in [FontId::proportional(14.0), FontId::monospace(14.0)] {
            assert!(desktop.has_glyph(&family, 'A'), "the desktop's fonts are egui's own");
            let missing: String = chars
                .iter()
                .filter(|&&c| desktop.has_glyph(&family, c) && !web.has_glyph(&family, c))
                .collect();
            assert!(missing.is_empty(), "{family:?} lacks in the browser: {missing}");
            assert!(web.has_glyphs(&family, "Привет αβγ Équerre ± µ"));
        }
    }
}
