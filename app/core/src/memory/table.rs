//! One numbered table: elements 00, 01, … (up to 10 000), each new one taking the lowest free
//! number. Only finite elements get in: whatever writes a table (a command, a cell of the
//! tables panel, a memory file) is refused with [`MemoryError::NotFinite`] otherwise.

use nalgebra::{UnitQuaternion, Vector3};

use super::MemoryError;
use super::TableKind;

/// What a table holds: a point (mm) or a trihedron, whose numbers must all be finite.
pub trait Element {
    /// What the element is, for the error ("a coordinate", "an attitude").
    const WHAT: &'static str;
    /// Whether every number of it is finite (and a trihedron a unit quaternion).
    fn is_valid(&self) -> bool;
}

impl Element for Vector3<f64> {
    const WHAT: &'static str = "a coordinate";
    fn is_valid(&self) -> bool {
        self.iter().all(|v| v.is_finite())
    }
}

impl Element for UnitQuaternion<f64> {
    const WHAT: &'static str = "an attitude";
    fn is_valid(&self) -> bool {
        self.coords.iter().all(|v| v.is_finite()) && (self.coords.norm() - 1.0).abs() < 1e-6
    }
}

/// The most elements a table holds.
pub const MAX_ELEMENTS: usize = 10_000;

/// A numbered table of elements.
#[derive(Debug, Clone)]
pub struct Table<T> {
    kind: TableKind,
    slots: Vec<Option<T>>,
    /// No free slot below this index.
    lowest_free: usize,
    len: usize,
}

/// Two tables are equal when they hold the same elements under the same numbers.
impl<T: PartialEq> PartialEq for Table<T> {
    fn eq(&self, other: &Self) -> bool {
        self.kind == other.kind && self.len == other.len && self.iter().eq(other.iter())
    }
}

impl<T> Table<T> {
    /// An empty table.
    #[must_use]
    pub fn new(kind: TableKind) -> Self {
        Self { kind, slots: Vec::new(), lowest_free: 0, len: 0 }
    }

    /// Which table this is.
    #[must_use]
    pub fn kind(&self) -> TableKind {
        self.kind
    }

    /// The element of number `n`.
    ///
    /// # Errors
    /// [`MemoryError::Missing`].
    pub fn get(&self, n: usize) -> Result<&T, MemoryError> {
        self.slots
            .get(n)
            .and_then(Option::as_ref)
            .ok_or(MemoryError::Missing { table: self.kind, number: n })
    }

    /// Adds an element at the lowest free number and returns that number.
    ///
    /// # Errors
    /// [`MemoryError::Full`].
    pub fn add(&mut self, value: T) -> Result<usize, MemoryError>
    where
        T: Element,
    {
        if !value.is_valid() {
            return Err(MemoryError::NotFinite(T::WHAT));
        }
        while self.lowest_free < self.slots.len() && self.slots[self.lowest_free].is_some() {
            self.lowest_free += 1;
        }
        let n = self.lowest_free;
        if n >= MAX_ELEMENTS {
            return Err(MemoryError::Full { table: self.kind, max: MAX_ELEMENTS });
        }
        if n == self.slots.len() {
            self.slots.push(Some(value));
        } else {
            self.slots[n] = Some(value);
        }
        self.lowest_free = n + 1;
        self.len += 1;
        Ok(n)
    }

    /// The number the next [`Table::add`] gives (the lowest free one).
    #[must_use]
    pub fn next_number(&self) -> usize {
        let mut n = self.lowest_free;
        while n < self.slots.len() && self.slots[n].is_some() {
            n += 1;
        }
        n
    }

    /// Puts an element at number `n` (loading a file, or the characteristic elements).
    ///
    /// # Errors
    /// [`MemoryError::Full`] for a number beyond the table's capacity.
    pub fn insert_at(&mut self, n: usize, value: T) -> Result<(), MemoryError>
    where
        T: Element,
    {
        if !value.is_valid() {
            return Err(MemoryError::NotFinite(T::WHAT));
        }
        if n >= MAX_ELEMENTS {
            return Err(MemoryError::Full { table: self.kind, max: MAX_ELEMENTS });
        }
        if n >= self.slots.len() {
            self.slots.resize_with(n + 1, || None);
        }
        if self.slots[n].replace(value).is_none() {
            self.len += 1;
        }
        if n == self.lowest_free {
            self.lowest_free += 1;
        }
        Ok(())
    }

    /// Replaces element `n` (not 00).
    ///
    /// # Errors
    /// [`MemoryError::Protected`] for 00, [`MemoryError::Missing`].
    pub fn modify(&mut self, n: usize, value: T) -> Result<(), MemoryError>
    where
        T: Element,
    {
        if !value.is_valid() {
            return Err(MemoryError::NotFinite(T::WHAT));
        }
        if n == 0 {
            return Err(MemoryError::Protected { table: self.kind });
        }
        self.get(n)?;
        self.slots[n] = Some(value);
        Ok(())
    }

    /// Deletes element `n` (not 00).
    ///
    /// # Errors
    /// [`MemoryError::Protected`] for 00, [`MemoryError::Missing`].
    pub fn remove(&mut self, n: usize) -> Result<T, MemoryError> {
        if n == 0 {
            return Err(MemoryError::Protected { table: self.kind });
        }
        self.get(n)?;
        let value =
            self.slots[n].take().ok_or(MemoryError::Missing { table: self.kind, number: n })?;
        self.len -= 1;
        self.lowest_free = self.lowest_free.min(n);
        while self.slots.last().is_some_and(Option::is_none) {
            self.slots.pop();
        }
        Ok(value)
    }

    /// The elements in number order.
    pub fn iter(&self) -> impl Iterator<Item = (usize, &T)> {
        self.slots.iter().enumerate().filter_map(|(n, v)| v.as_ref().map(|v| (n, v)))
    }

    /// How many elements there are.
    #[must_use]
    pub fn len(&self) -> usize {
        self.len
    }

    /// Whether the table is empty.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    impl Element for char {
        const WHAT: &'static str = "a letter";
        fn is_valid(&self) -> bool {
            true
        }
    }

    impl Element for usize {
        const WHAT: &'static str = "a count";
        fn is_valid(&self) -> bool {
            true
        }
    }

    #[test]
    fn non_finite_elements_never_get_in() {
        let mut t = Table::new(TableKind::Ma);
        t.add(Vector3::zeros()).unwrap();
        t.add(Vector3::new(1.0, 2.0, 3.0)).unwrap();
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            let v = Vector3::new(1.0, bad, 3.0);
            assert_eq!(t.add(v), Err(MemoryError::NotFinite("a coordinate")));
            assert_eq!(t.modify(1, v), Err(MemoryError::NotFinite("a coordinate")));
            assert_eq!(t.insert_at(5, v), Err(MemoryError::NotFinite("a coordinate")));
        }
        assert_eq!(t.len(), 2);
        let mut r = Table::new(TableKind::Ta);
        let q = UnitQuaternion::new_unchecked(nalgebra::Quaternion::new(f64::NAN, 0.0, 0.0, 0.0));
        assert_eq!(r.add(q), Err(MemoryError::NotFinite("an attitude")));
    }

    #[test]
    fn new_elements_take_the_lowest_free_number() {
        let mut t = Table::new(TableKind::Ma);
        assert_eq!(t.add('a'), Ok(0));
        assert_eq!(t.add('b'), Ok(1));
        assert_eq!(t.add('c'), Ok(2));
        assert_eq!(t.remove(1), Ok('b'));
        assert_eq!(t.next_number(), 1);
        assert_eq!(t.add('d'), Ok(1));
        assert_eq!(t.next_number(), 3);
        assert_eq!(t.add('e'), Ok(3));
        assert_eq!(t.len(), 4);
    }

    #[test]
    fn element_00_is_protected_and_a_missing_one_named() {
        let mut t = Table::new(TableKind::Tp);
        t.add(0).unwrap();
        assert_eq!(t.remove(0), Err(MemoryError::Protected { table: TableKind::Tp }));
        assert_eq!(t.modify(0, 1), Err(MemoryError::Protected { table: TableKind::Tp }));
        let missing = t.remove(7).unwrap_err();
        assert_eq!(missing.to_string(), "TP07 does not exist");
    }

    #[test]
    fn holds_ten_thousand_and_no_more() {
        let mut t = Table::new(TableKind::Mp);
        for i in 0..MAX_ELEMENTS {
            assert_eq!(t.add(i), Ok(i));
        }
        assert!(matches!(t.add(0), Err(MemoryError::Full { .. })));
    }
}
