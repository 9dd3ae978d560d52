#!/usr/bin/env bash
# Makes the labels' font from DejaVu Sans Mono Bold 2.37 (dejavu-fonts.github.io, Bitstream Vera
# licence: DejaVu-LICENSE.txt): the characters a label can hold, no more. The whole font is 334 kB,
# this subset 97 kB: the browser module carries it (and 145 kB less gzipped).
#   Basic Latin and Latin-1, Latin Extended-A, Greek, general punctuation (… — –), the euro sign,
#   arrows, mathematical operators (− ×), miscellaneous technical, geometric shapes.
# Needs fonttools (pip install fonttools). Run from the repository's root with the whole font:
#   bash assets/fonts/subset.sh DejaVuSansMono-Bold.ttf
set -euo pipefail
pyftsubset "$1" \
    --unicodes="U+0020-007E,U+00A0-017F,U+0370-03FF,U+2010-206F,U+20AC,U+2190-21FF,U+2200-22FF,U+2300-23FF,U+25A0-25FF" \
    --layout-features='*' \
    --output-file=assets/fonts/DejaVuSansMono-Bold-labels.ttf
