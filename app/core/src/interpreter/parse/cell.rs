//! The work cell's commands (SPEC §7): DEFIOB, MODIOB, PRISE, LACHE, MARGES (EDITAB OB and
//! SUPTAB OB are parsed with the other tables'). Sizes are checked here: positive and finite.

use nalgebra::Vector3;

use super::Cursor;
use crate::interpreter::ast::{Command, MarginsArgs, ObstacleAt};
use crate::interpreter::error::{InterpretError, Spot};
use crate::memory::{MAX_NAME_CHARS, ObstacleShape, is_valid_name};

type Parsed = Result<Command, InterpretError>;

/// A size, mm: positive and finite.
fn size(c: &mut Cursor<'_>, what: &str) -> Result<f64, InterpretError> {
    let (v, spot) = c.number(what)?;
    if !(v.is_finite() && v > 0.0) {
        return Err(spot.error(&c.command, format!("{what} must be a positive size")));
    }
    Ok(v)
}

/// A coordinate, mm: finite.
fn coordinate(c: &mut Cursor<'_>, what: &str) -> Result<f64, InterpretError> {
    let (v, spot) = c.number(what)?;
    if !v.is_finite() {
        return Err(spot.error(&c.command, "coordinates must be finite"));
    }
    Ok(v)
}

/// `DEFIOB BOITE {CO x y z | MA ij} dx dy dz [TA kl] [NOM name] [MOBILE]`,
/// `DEFIOB CYLIND {CO x y z | MA ij} r h [TA kl] [NOM name] [MOBILE]`,
/// `DEFIOB SPHERE {CO x y z | MA ij} r [NOM name] [MOBILE]`,
/// `DEFIOB MAILLE file.obj [{CO x y z | MA ij}] [TA kl] [NOM name] [MOBILE]`.
pub fn defiob(c: &mut Cursor<'_>) -> Parsed {
    let (kind, _) = c.choice(&["BOITE", "CYLIND", "SPHERE", "MAILLE"])?;
    if kind == "MAILLE" {
        let (_, spot) = c.name("the OBJ file")?;
        // The file's name as written: paths keep their case.
        let file = spot.word.clone();
        let at = placement(c)?;
        let (trihedron, name, movable) = options(c, false)?;
        return Ok(Command::DefiobMesh { file, file_spot: spot, at, trihedron, name, movable });
    }
    let Some(at) = placement(c)? else { return Err(c.expected("CO x y z or MA ij")) };
    let shape = match kind.as_str() {
        "BOITE" => {
            let dx = size(c, "dx (mm)")?;
            let dy = size(c, "dy (mm)")?;
            let dz = size(c, "dz (mm)")?;
            ObstacleShape::Box { size: Vector3::new(dx, dy, dz) }
        }
        "CYLIND" => {
            let radius = size(c, "r (mm)")?;
            let height = size(c, "h (mm)")?;
            ObstacleShape::Cylinder { radius, height }
        }
        _ => ObstacleShape::Sphere { radius: size(c, "r (mm)")? },
    };
    let sphere = matches!(shape, ObstacleShape::Sphere { .. });
    let (trihedron, name, movable) = options(c, sphere)?;
    Ok(Command::Defiob { shape, at, trihedron, name, movable })
}

/// `CO x y z` or `MA ij`, if one is next.
fn placement(c: &mut Cursor<'_>) -> Result<Option<ObstacleAt>, InterpretError> {
    if c.accept("CO") {
        let x = coordinate(c, "x (mm)")?;
        let y = coordinate(c, "y (mm)")?;
        let z = coordinate(c, "z (mm)")?;
        Ok(Some(ObstacleAt::Coordinates([x, y, z])))
    } else if c.peek_word() == Some("MA") {
        Ok(Some(ObstacleAt::Point(c.reference(&["MA"])?)))
    } else {
        Ok(None)
    }
}

/// What may follow an obstacle's shape: its trihedron, its name, whether it is a part the
/// gripper may take.
type Options = (Option<crate::interpreter::ast::Ref>, Option<String>, bool);

/// `[TA kl] [NOM name] [MOBILE]`, in any order, each once (no TA for a sphere).
fn options(c: &mut Cursor<'_>, sphere: bool) -> Result<Options, InterpretError> {
    let (mut trihedron, mut name, mut movable) = (None, None, false);
    loop {
        let spot = c.spot();
        match c.peek_word() {
            Some("TA") if sphere => {
                return Err(
                    spot.error(&c.command, "a sphere has no attitude (TA is for BOITE and CYLIND)")
                );
            }
            Some("TA") if trihedron.is_some() => {
                return Err(spot.error(&c.command, "TA given twice"));
            }
            Some("TA") => trihedron = Some(c.reference(&["TA"])?),
            Some("NOM") if name.is_some() => {
                return Err(spot.error(&c.command, "NOM given twice"));
            }
            Some("NOM") => {
                c.accept("NOM");
                name = Some(obstacle_name(c)?);
            }
            Some("MOBILE") if movable => {
                return Err(spot.error(&c.command, "MOBILE given twice"));
            }
            Some("MOBILE") => {
                c.accept("MOBILE");
                movable = true;
            }
            _ => break,
        }
    }
    Ok((trihedron, name, movable))
}

/// An obstacle's name after NOM.
fn obstacle_name(c: &mut Cursor<'_>) -> Result<String, InterpretError> {
    let (name, spot) = c.name("a name")?;
    if !is_valid_name(&name) {
        return Err(spot.error(
            &c.command,
            format!(
                "a name is one word: a letter, then letters, digits, _ or -, at most {MAX_NAME_CHARS} characters"
            ),
        ));
    }
    Ok(name)
}

/// `MODIOB {X|Y|Z} ij ±uvw` (`OB ij` as well).
pub fn modiob(c: &mut Cursor<'_>) -> Parsed {
    let axis = c.axis()?;
    let target = c.obstacle(true)?;
    let (amount, spot) = c.number("the shift in mm")?;
    if !amount.is_finite() {
        return Err(spot.error("MODIOB", "a shift must be finite"));
    }
    Ok(Command::Modiob { target, axis, amount })
}

/// `PRISE OB ij`.
pub fn prise(c: &mut Cursor<'_>) -> Parsed {
    Ok(Command::Prise(c.obstacle(false)?))
}

/// `MARGES [di ds [pad]]`.
pub fn marges(c: &mut Cursor<'_>) -> Parsed {
    if c.at_end() {
        return Ok(Command::Marges(None));
    }
    let distance = |c: &mut Cursor<'_>, what: &str| -> Result<(f64, Spot), InterpretError> {
        let (v, spot) = c.number(what)?;
        if !v.is_finite() {
            return Err(spot.error("MARGES", "distances must be finite"));
        }
        Ok((v, spot))
    };
    let influence = distance(c, "the influence distance di (mm)")?;
    let stop = distance(c, "the stop distance ds (mm)")?;
    let padding = if c.peek_number() { Some(distance(c, "the padding (mm)")?) } else { None };
    Ok(Command::Marges(Some(MarginsArgs { influence, stop, padding })))
}
