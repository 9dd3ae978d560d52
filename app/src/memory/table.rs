//! One numbered table: elements 00, 01, … (up to 10 000), each new one taking the lowest free
//! number.

use super::MemoryError;
use super::TableKind;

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
    pub fn add(&mut self, value: T) -> Result<usize, MemoryError> {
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

    /// Puts an element at number `n` (loading a file, or the characteristic elements).
    ///
    /// # Errors
    /// [`MemoryError::Full`] for a number beyond the table's capacity.
    pub fn insert_at(&mut self, n: usize, value: T) -> Result<(), MemoryError> {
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
    pub fn modify(&mut self, n: usize, value: T) -> Result<(), MemoryError> {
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

    #[test]
    fn new_elements_take_the_lowest_free_number() {
        let mut t = Table::new(TableKind::Ma);
        assert_eq!(t.add('a'), Ok(0));
        assert_eq!(t.add('b'), Ok(1));
        assert_eq!(t.add('c'), Ok(2));
        assert_eq!(t.remove(1), Ok('b'));
        assert_eq!(t.add('d'), Ok(1));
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
