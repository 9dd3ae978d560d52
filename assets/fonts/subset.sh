#!/usr/bin/env bash
# Makes the fonts the browser module carries, cut to what the workstation's text can hold. Needs
# fonttools (pip install fonttools). Run from the repository's root.
#
# The labels' font, from DejaVu Sans Mono Bold 2.37 (dejavu-fonts.github.io, Bitstream Vera
# licence: DejaVu-LICENSE.txt): the characters a label can hold, no more. The whole font is 334 kB,
# this subset 97 kB (145 kB less gzipped):
#   Basic Latin and Latin-1, Latin Extended-A, Greek, general punctuation (… — –), the euro sign,
#   arrows, mathematical operators (− ×), miscellaneous technical, geometric shapes.
#     bash assets/fonts/subset.sh labels DejaVuSansMono-Bold.ttf
#
# The UI's two fonts in the browser, from egui's own (the epaint_default_fonts crate, 0.37: Hack
# Regular, MIT and Bitstream Vera licences: Hack-LICENSE.txt; Ubuntu Light, Ubuntu Font Licence:
# Ubuntu-LICENSE.txt; renamed "Ubuntu Light derivative teleassist", as that licence asks of a
# modified version, and carrying it in its licence fields), their hinting kept, so that text
# looks as on the desktop: Latin in full, Greek, Cyrillic, the phonetic extensions, punctuation,
# super- and subscripts, currencies, letter-like symbols, number forms, arrows, mathematical
# operators, technical symbols, enclosed alphanumerics, box drawing, shapes, symbols and dingbats. Left out: Greek's polytonic forms,
# Armenian, Georgian, the private-use glyphs. 51 kB less gzipped for the two, their licences included.
#     bash assets/fonts/subset.sh ui ~/.cargo/registry/src/*/epaint_default_fonts-0.37.0/fonts
set -euo pipefail
case "$1" in
labels)
    pyftsubset "$2" \
        --unicodes="U+0020-007E,U+00A0-017F,U+0370-03FF,U+2010-206F,U+20AC,U+2190-21FF,U+2200-22FF,U+2300-23FF,U+25A0-25FF" \
        --layout-features='*' \
        --output-file=assets/fonts/DejaVuSansMono-Bold-labels.ttf
    ;;
ui)
    ranges="U+0020-007E,U+00A0-052F,U+1D00-1DBF,U+1E00-1EFF,U+2000-218F,U+2190-23FF,U+2460-24FF,U+2500-27BF,U+FFFD"
    for font in Hack-Regular Ubuntu-Light; do
        pyftsubset "$2/$font.ttf" --unicodes="$ranges" --layout-features='*' \
            --output-file="assets/fonts/$font-ui.ttf"
    done
    # The Ubuntu Font Licence (2c): a modified version keeps the original's name with
    # "derivative X" appended. (Hack's licences ask only that "Bitstream" and "Vera" stay out.)
    python3 - assets/fonts/Ubuntu-Light-ui.ttf <<'PY'
import sys
from fontTools.ttLib import TTFont
font = TTFont(sys.argv[1])
for record in font["name"].names:
    if record.nameID in (1, 3, 4, 16):
        record.string = record.toUnicode() + " derivative teleassist"
    elif record.nameID == 6:
        record.string = record.toUnicode() + "-derivative-teleassist"
# Its licence goes with each copy (condition 1): in the font's own licence fields.
licence = open("assets/fonts/Ubuntu-LICENSE.txt", encoding="utf-8").read()
font["name"].setName(licence, 13, 3, 1, 0x409)
font["name"].setName("https://ubuntu.com/legal/font-licence", 14, 3, 1, 0x409)
font.save(sys.argv[1])
PY
    ;;
*)
    echo "usage: bash assets/fonts/subset.sh labels FONT.ttf | ui FOLDER" >&2
    exit 2
    ;;
esac
