//! The memory of space (paper, part 2): points and trihedra of R0 and of the end effector. For now
//! the two angle systems in which trihedra are shown and entered.

pub mod angles;
