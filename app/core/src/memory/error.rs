//! What can go wrong with the memory of space.

use thiserror::Error;

use super::TableKind;

/// An operation on the memory of space that was refused; the memory is unchanged.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
pub enum MemoryError {
    /// No element of that number.
    #[error("{table}{number:02} does not exist")]
    Missing {
        /// The table.
        table: TableKind,
        /// The number asked for.
        number: usize,
    },
    /// Element 00 of every table is fixed.
    #[error("{table}00 cannot be deleted or modified")]
    Protected {
        /// The table.
        table: TableKind,
    },
    /// The table holds its maximum of elements.
    #[error("table {table} is full ({max} elements)")]
    Full {
        /// The table.
        table: TableKind,
        /// Its capacity.
        max: usize,
    },
    /// A point asked of a trihedron table, or a trihedron of a point table.
    #[error("table {0} holds the other kind of element")]
    WrongTable(TableKind),
    /// A coordinate or an angle is not a finite number.
    #[error("{0} is not a finite number")]
    NotFinite(&'static str),
}
