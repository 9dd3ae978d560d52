//! HELP: a text for every command, in the console's language (SPEC §4), with its syntax and an
//! example.

use std::fmt::Write as _;

/// The help of one command (upper-case name), or `None`.
#[must_use]
pub fn text(command: &str) -> Option<&'static str> {
    Some(match command {
        "EDITAB" => {
            "EDITAB {PT|TR} {AB|PI}\n  List the table of points (PT) or trihedra (TR), absolute (AB) or of the OT (PI).\nEDITAB OB\n  List the obstacles of the work cell (shape, centre, attitude, held) and the margins.\n  Example: EDITAB PT AB"
        }
        "SUPTAB" => {
            "SUPTAB {M|T} {A|P} ij\n  Delete element ij of MA, MP, TA or TP (element 00 cannot be deleted).\nSUPTAB OB ij\n  Delete obstacle ij (OB00, the floor, stays).\n  Example: SUPTAB M A 05"
        }
        "DEFIPT" => {
            "DEFIPT {AB|PI} CO x y z        new point by coordinates (mm); without them the console asks COORDONNEE ?\n\
DEFIPT AB AP MP kl             new absolute point at the present position of OT point MPkl (teaching)\n\
DEFIPT PI AP MA kl             new OT point: MAkl expressed in R_A at the present pose\n\
DEFIPT {AB|PI} {A|P} ij {X|Y|Z} ±uvw   new point = point ij shifted by uvw mm along X, Y or Z of its table's frame\n\
  The new point takes the lowest free number. Example: DEFIPT AB A 01 Z +100"
        }
        "DEFITR" => {
            "DEFITR {AB|PI} CO ψ θ φ        new trihedron by the aeronautical angles (R = Rz(ψ)·Ry(θ)·Rx(φ))\n\
DEFITR {AB|PI} CO2 α β γ       … by system 2 (R = Rz(α)·Rx(β)·Ry(γ)), regular where |θ| = 90°\n\
DEFITR AB AP TP kl             new absolute trihedron: the present attitude of OT trihedron TPkl (teaching)\n\
DEFITR PI AP TA kl             new OT trihedron: TAkl seen from R_A at the present pose\n\
DEFITR {AB|PI} {A|P} ij {X|Y|Z} ±uvw   new trihedron = trihedron ij turned by uvw degrees about its own axis\n\
  Example: DEFITR AB CO 0 0 180"
        }
        "MODIPT" => {
            "MODIPT {X|Y|Z} {A|P} ij ±uvw\n  Move point ij itself by uvw mm along X, Y or Z of its table's frame.\n  Example: MODIPT Z A 03 -20"
        }
        "MODITR" => {
            "MODITR {X|Y|Z} {A|P} ij ±uvw\n  Turn trihedron ij itself by uvw degrees about its own X, Y or Z.\n  Example: MODITR Z A 02 +45"
        }
        "DEFIOB" => {
            "DEFIOB BOITE {CO x y z | MA ij} dx dy dz [TA kl] [NOM name] [MOBILE]   a box of sides dx dy dz (mm)\n\
DEFIOB CYLIND {CO x y z | MA ij} r h [TA kl] [NOM name] [MOBILE]      a cylinder of radius r, height h along Z of TAkl\n\
DEFIOB SPHERE {CO x y z | MA ij} r [NOM name] [MOBILE]                a sphere of radius r\n\
DEFIOB MAILLE file.obj [{CO x y z | MA ij}] [TA kl] [NOM name] [MOBILE] a mesh (OBJ, mm)\n  \
A new obstacle of the work cell (table OB), centred at x y z of R0 or on point MAij, turned by\n  \
trihedron TAkl (TA00 by default); sizes are positive, in mm. It takes the lowest free number and,\n  \
without NOM, the name OBij. OB00 is the floor (z = 0), always there. A mesh is read from an OBJ\n  \
file (relative to the working folder), decomposed into at most 32 convex pieces and kept as\n  \
those; its own origin is placed at x y z (R0's origin without CO or MA). MOBILE marks a part the\n  \
gripper may take (a controller node lets a console take only its own obstacles so marked).\n  \
Examples: DEFIOB BOITE CO 1500 0 325 600 1300 650 NOM TABLE\n            \
DEFIOB MAILLE assets/cell/bracket.obj CO 1400 300 650 NOM BRACKET"
        }
        "MODIOB" => {
            "MODIOB {X|Y|Z} ij ±uvw\n  Shift obstacle ij by uvw mm along X, Y or Z of R0 (a held one too, at the present pose).\n  Example: MODIOB Z 02 +50"
        }
        "PRISE" => {
            "PRISE OB ij\n  The gripper takes obstacle ij: from now on it moves with R_A (its pose is kept in R_A, from\n  the present pose of the arm). One obstacle is held at a time; the floor cannot be taken.\n  Example: PRISE OB 02"
        }
        "LACHE" => {
            "LACHE\n  Set the held obstacle down where it is: its pose goes back to R0, from the present pose of the arm."
        }
        "MARGES" => {
            "MARGES [di ds [pad]]\n  The distances kept from the obstacles, mm: inside di the approach is slowed, at ds the controller\n  takes a protective stop, pad is the padding around the arm (kept as it is when left out);\n  0 < ds < di, 0 ≤ pad. At start 150, 20, 10. MARGES alone shows them.\n  Example: MARGES 200 30 10"
        }
        "COINCI" => {
            "COINCI [MP ij MA kl] [TP mm TA op] [V uu]\n  Bring OT point MPij onto MAkl and OT trihedron TPmm onto TAop, automatically, in a straight line,\n  at uu % of the allowed speed. Given only points, the last trihedron pair (else the present attitude)\n  is held; given only trihedra, the last point pair is held and the arm turns about it. MPij becomes\n  the active OT point. Done within 0.1 mm and 0.05°.\n  Example: COINCI MP 01 MA 05 TP 00 TA 01 V 50"
        }
        "TRADRO" => {
            "TRADRO [MA ij] {X|Y|Z} {A|P} kl {V|P|A} [±] [tuvw] [V uu] [SUR s]\n  Translate the active OT point along a line: direction X, Y or Z of trihedron kl of TA (A) or TP (P),\n  through MAij if given, else through the present position; the attitude is held. V: the stick's\n  deflection sets the speed; P: the stick's travel spans the reachable part of the line (released = the\n  start); A: a relative move of tuvw mm. OT directions are frozen in R0 for the command's life.\n  Example: TRADRO Z A 00 A -150"
        }
        "ROTAXE" => {
            "ROTAXE [MP ij] {X|Y|Z} {A|P} kl {V|P|A} [±] [tuvw] [V uu] [SUR s]\n  Rotate about the axis through OT point MPij (its absolute position frozen; default: the last centre,\n  else the active OT point), direction as for TRADRO; A: a relative turn of tuvw degrees (at most 180).\n  Example: ROTAXE MP 01 Z A 00 A 90"
        }
        "TRAPLA" => {
            "TRAPLA [MA ij] d1 d2 {V|P|A} [u v] [V uu] [SUR s]\n  Two-axis stick: translate in the plane through MAij (or the present position) spanned by d1 and d2,\n  each written like X A 02 (they need not be orthogonal); the attitude is held. Stick x drives d1, y d2.\n  Example: TRAPLA X A 00 Y A 00 V SUR 2"
        }
        "ORIENT" => {
            "ORIENT [MP ij] {V|P|A} [ψ θ] [V uu] [SUR s]\n  Two-axis stick: point the OT's Z by its azimuth ψ (about Z of R0, stick x) and elevation θ (stick y),\n  MPij fixed in R0; A: a relative change of ψ and θ, degrees.\n  Example: ORIENT MP 01 A 30 -10"
        }
        "MANUEL" => {
            "MANUEL {A|P} [V uu] [SUR s t]\n  Two three-axis sticks: translation (stick s, default 1) and rotation (stick t, default 2) along and\n  about the axes of R0 (A) or of R_A (P). Pure manual mode.\n  Example: MANUEL P"
        }
        "ARTIC" => {
            "ARTIC q1 q2 q3 q4 q5 q6 [V uu]\n  Joint move (degrees), all joints arriving together, at uu % of the joints' speeds.\n  Example: ARTIC 0 0 0 0 90 0"
        }
        "STOP" => {
            "STOP\n  Protective stop, now, whatever the console is doing (a COORDONNEE ? question is dropped): every\n  coordination ends, the sticks are released, the drives hold the arm still, and nothing moves until\n  REPRISE. The console says the arm is stopped once the controller confirms it."
        }
        "REPRISE" => {
            "REPRISE\n  Resume after a STOP or a fault: clears the protective stop, and the fault once its cause is gone\n  (the controller says if it is not). The arm stays where it is until the next command moves it."
        }
        "ETAT" => {
            "ETAT\n  Print the joints, P and the active OT point in R0, the attitude in both angle systems, the active\n  coordinations with their sticks, the speed, the obstacle held (PRISE)."
        }
        "SAUVE" => {
            "SAUVE file\n  Save the memory of space (the five tables, the margins, the active OT point, the speed) to a file,\n  atomically."
        }
        "CHARGE" => {
            "CHARGE file\n  Load the memory of space from a file; a damaged or foreign file is refused and changes nothing."
        }
        "MANCHE" => {
            "MANCHE s x [y [z]] [T secs]\n  Scripts and tests: hold stick s (1 to 4) at this deflection (each −1 to 1) for secs of simulated time\n  (default 1), then release it.\n  Example: MANCHE 1 0.5 T 2"
        }
        "ATTEND" => "ATTEND secs\n  Scripts: let simulated time run; a motion in progress goes on.",
        "HELP" | "AIDE" => "HELP [command]\n  List the commands, or explain one.",
        _ => return None,
    })
}

/// The list shown by HELP alone.
#[must_use]
pub fn overview() -> String {
    let mut out = String::from("Commands (HELP name for one):\n");
    let groups: [(&str, &[&str]); 5] = [
        ("memory of space", &["EDITAB", "SUPTAB", "DEFIPT", "DEFITR", "MODIPT", "MODITR"]),
        ("work cell", &["DEFIOB", "MODIOB", "PRISE", "LACHE", "MARGES"]),
        ("motion", &["COINCI", "ARTIC", "STOP", "REPRISE"]),
        ("coordinations", &["TRADRO", "ROTAXE", "TRAPLA", "ORIENT", "MANUEL"]),
        ("session", &["ETAT", "SAUVE", "CHARGE", "MANCHE", "ATTEND", "HELP"]),
    ];
    for (name, commands) in groups {
        let _ = writeln!(out, "  {name:<16} {}", commands.join(" "));
    }
    out.push_str("References: MA03 or MA 03. Units: mm and degrees. # starts a comment.");
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::interpreter::parse::COMMANDS;

    #[test]
    fn every_command_has_a_help_text() {
        for c in COMMANDS {
            assert!(text(c).is_some(), "{c}");
        }
    }
}
