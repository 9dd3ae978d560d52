//! The space memory commands: list, delete, define (by coordinates, by teaching, by shifting or
//! turning an existing element), modify. Each computes the new element completely before it
//! touches a table.

use nalgebra::{Unit, UnitQuaternion, Vector3};

use super::report::{point_line, trihedron_line};
use super::{Pending, Session, element_error};
use crate::control::runtime::ControllerPort;
use crate::interpreter::ast::{Axis, PointDef, Ref, TrihedronDef};
use crate::interpreter::error::{InterpretError, Spot};
use crate::interpreter::lexer::{TokenKind, tokenize};
use crate::memory::angles::{Angles1, Angles2};
use crate::memory::{Table, TableKind};

type Answer = Result<Vec<String>, InterpretError>;

fn unit_axis(axis: Axis) -> Unit<Vector3<f64>> {
    match axis {
        Axis::X => Vector3::x_axis(),
        Axis::Y => Vector3::y_axis(),
        Axis::Z => Vector3::z_axis(),
    }
}

/// A table as EDITAB lists it: a title line, then one line an element.
fn listing<T>(
    table: &Table<T>,
    what: &str,
    line: fn(TableKind, usize, &T) -> String,
) -> Vec<String> {
    let mut out = vec![format!("{} — {what} ({})", table.kind(), elements(table.len()))];
    out.extend(table.iter().map(|(n, v)| line(table.kind(), n, v)));
    out
}

fn elements(n: usize) -> String {
    if n == 1 { "1 element".to_owned() } else { format!("{n} elements") }
}

fn degrees(v: [f64; 3]) -> [f64; 3] {
    v.map(f64::to_radians)
}

impl<P: ControllerPort> Session<P> {
    pub(super) fn editab(&self, points: bool, absolute: bool) -> Vec<String> {
        let frame = if absolute { "R0" } else { "R_A" };
        if points {
            listing(self.memory.points(absolute), &format!("points of {frame}, mm"), point_line)
        } else {
            listing(
                self.memory.trihedra(absolute),
                &format!("trihedra of {frame}, degrees"),
                trihedron_line,
            )
        }
    }

    pub(super) fn suptab(&mut self, r: &Ref) -> Answer {
        if r.table == TableKind::Mp && r.number == self.memory.active_tool && r.number != 0 {
            return Err(r
                .spot
                .error("SUPTAB", format!("MP{:02} is the active OT point", r.number)));
        }
        let result = match r.table {
            TableKind::Ma => self.memory.ma.remove(r.number).map(|_| ()),
            TableKind::Mp => self.memory.mp.remove(r.number).map(|_| ()),
            TableKind::Ta => self.memory.ta.remove(r.number).map(|_| ()),
            TableKind::Tp => self.memory.tp.remove(r.number).map(|_| ()),
            TableKind::Ob => self.memory.ob.remove(r.number).map(|_| ()),
        };
        result.map_err(|e| element_error("SUPTAB", &r.spot, &e))?;
        if r.table == TableKind::Ob {
            self.cell_changed();
        }
        Ok(vec![format!("{}{:02} deleted", r.table, r.number)])
    }

    /// A point of either table in R0 (mm) and in R_A (mm) at the present pose.
    fn point_both(
        &mut self,
        r: &Ref,
        command: &str,
    ) -> Result<(Vector3<f64>, Vector3<f64>), InterpretError> {
        let absolute = r.table == TableKind::Ma;
        let p = *self
            .memory
            .points(absolute)
            .get(r.number)
            .map_err(|e| element_error(command, &r.spot, &e))?;
        let world_from_ra = self.pose().world_from_ra;
        let mm = |v: Vector3<f64>| v * 1e3;
        Ok(if absolute {
            (p, mm(world_from_ra.inverse_transform_point(&(p / 1e3).into()).coords))
        } else {
            (mm((world_from_ra * nalgebra::Point3::from(p / 1e3)).coords), p)
        })
    }

    pub(super) fn defipt(&mut self, absolute: bool, def: PointDef) -> Answer {
        let point = match def {
            PointDef::Coordinates(None) => {
                self.pending = Some(Pending::Coordinates { absolute });
                return Ok(vec!["COORDONNEE ?".to_owned()]);
            }
            PointDef::Coordinates(Some([x, y, z])) => Vector3::new(x, y, z),
            PointDef::Teach(source) => {
                let (world, in_ra) = self.point_both(&source, "DEFIPT")?;
                if absolute { world } else { in_ra }
            }
            PointDef::Shift(source, axis, amount) => {
                let from_absolute = source.table == TableKind::Ma;
                let base = *self
                    .memory
                    .points(from_absolute)
                    .get(source.number)
                    .map_err(|e| element_error("DEFIPT", &source.spot, &e))?;
                let mut shifted = base;
                shifted[axis.index()] += amount;
                if from_absolute == absolute {
                    shifted
                } else {
                    // Shifted in its own table's frame, then stored in the other one at this pose.
                    let world_from_ra = self.pose().world_from_ra;
                    let m = nalgebra::Point3::from(shifted / 1e3);
                    let other = if absolute {
                        world_from_ra * m
                    } else {
                        world_from_ra.inverse_transform_point(&m)
                    };
                    other.coords * 1e3
                }
            }
        };
        self.add_point(absolute, point, "DEFIPT", None)
    }

    fn add_point(
        &mut self,
        absolute: bool,
        point: Vector3<f64>,
        command: &str,
        spot: Option<&Spot>,
    ) -> Answer {
        if !point.iter().all(|v| v.is_finite()) {
            let spot = spot.cloned().unwrap_or(Spot { word: command.to_owned(), column: 1 });
            return Err(spot.error(command, "coordinates must be finite"));
        }
        let table = self.memory.points_mut(absolute);
        let kind = table.kind();
        let n = table.add(point).map_err(|e| {
            Spot { word: command.to_owned(), column: 1 }.error(command, e.to_string())
        })?;
        Ok(vec![point_line(kind, n, &point)])
    }

    /// The answer to `COORDONNEE ?`: three numbers.
    pub(super) fn answer(&mut self, pending: Pending, line: &str) -> Answer {
        let Pending::Coordinates { absolute } = pending;
        let tokens = tokenize(line);
        let mut values = Vec::new();
        let mut sign = 1.0;
        for t in &tokens {
            match t.kind {
                TokenKind::Sign(s) => sign = s,
                TokenKind::Number { value, .. } => {
                    values.push(sign * value);
                    sign = 1.0;
                }
                TokenKind::Word(_) => {
                    let spot = Spot { word: t.text.clone(), column: t.column };
                    return Err(spot.error(
                        "DEFIPT",
                        "COORDONNEE ? takes three numbers x y z (mm); the point was not made",
                    ));
                }
            }
        }
        let [x, y, z] = values[..] else {
            let column = line.trim_end().chars().count() + 1;
            let spot = Spot { word: String::new(), column };
            return Err(spot.error(
                "DEFIPT",
                "COORDONNEE ? takes three numbers x y z (mm); the point was not made",
            ));
        };
        self.add_point(absolute, Vector3::new(x, y, z), "DEFIPT", None)
    }

    pub(super) fn defitr(&mut self, absolute: bool, def: &TrihedronDef) -> Answer {
        let rotation = match def {
            TrihedronDef::Angles1(a) => {
                let [psi, theta, phi] = degrees(*a);
                Angles1 { psi, theta, phi }.to_rotation()
            }
            TrihedronDef::Angles2(a) => {
                let [alpha, beta, gamma] = degrees(*a);
                Angles2 { alpha, beta, gamma }.to_rotation()
            }
            TrihedronDef::Teach(source) => {
                let from_absolute = source.table == TableKind::Ta;
                let q = *self
                    .memory
                    .trihedra(from_absolute)
                    .get(source.number)
                    .map_err(|e| element_error("DEFITR", &source.spot, &e))?;
                let attitude = self.pose().rotation();
                if from_absolute { attitude.inverse() * q } else { attitude * q }
            }
            TrihedronDef::Turn(source, axis, amount) => {
                let from_absolute = source.table == TableKind::Ta;
                let q = *self
                    .memory
                    .trihedra(from_absolute)
                    .get(source.number)
                    .map_err(|e| element_error("DEFITR", &source.spot, &e))?;
                let turned =
                    q * UnitQuaternion::from_axis_angle(&unit_axis(*axis), amount.to_radians());
                if from_absolute == absolute {
                    turned
                } else {
                    let attitude = self.pose().rotation();
                    if absolute { attitude * turned } else { attitude.inverse() * turned }
                }
            }
        };
        if !rotation.coords.iter().all(|v| v.is_finite()) {
            return Err(Spot { word: "DEFITR".to_owned(), column: 1 }
                .error("DEFITR", "angles must be finite"));
        }
        let table = self.memory.trihedra_mut(absolute);
        let kind = table.kind();
        let n = table.add(rotation).map_err(|e| {
            Spot { word: "DEFITR".to_owned(), column: 1 }.error("DEFITR", e.to_string())
        })?;
        Ok(vec![trihedron_line(kind, n, &rotation)])
    }

    pub(super) fn modipt(&mut self, target: &Ref, axis: Axis, amount: f64) -> Answer {
        let absolute = target.table == TableKind::Ma;
        let table = self.memory.points_mut(absolute);
        let mut p =
            *table.get(target.number).map_err(|e| element_error("MODIPT", &target.spot, &e))?;
        p[axis.index()] += amount;
        table.modify(target.number, p).map_err(|e| element_error("MODIPT", &target.spot, &e))?;
        if !absolute && target.number == self.memory.active_tool {
            self.send_tool();
        }
        Ok(vec![point_line(target.table, target.number, &p)])
    }

    pub(super) fn moditr(&mut self, target: &Ref, axis: Axis, amount: f64) -> Answer {
        let absolute = target.table == TableKind::Ta;
        let table = self.memory.trihedra_mut(absolute);
        let q = *table.get(target.number).map_err(|e| element_error("MODITR", &target.spot, &e))?;
        let turned = q * UnitQuaternion::from_axis_angle(&unit_axis(axis), amount.to_radians());
        table
            .modify(target.number, turned)
            .map_err(|e| element_error("MODITR", &target.spot, &e))?;
        Ok(vec![trihedron_line(target.table, target.number, &turned)])
    }
}
