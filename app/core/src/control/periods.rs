//! Durations as whole numbers of periods: how many substeps, ticks or integration steps a span
//! of time holds.

/// The number of `period_secs` in `duration_secs`, rounded; 0 for a negative or non-finite span.
#[must_use]
pub fn periods_in(duration_secs: f64, period_secs: f64) -> u64 {
    let n = (duration_secs / period_secs).round();
    if n.is_finite() && n > 0.0 {
        // Rounded, positive and finite; spans beyond 2⁶⁴ periods saturate, as `as` does.
        #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
        let n = n as u64;
        n
    } else {
        0
    }
}

#[cfg(test)]
mod tests {
    use super::periods_in;

    #[test]
    fn rounds_and_refuses_negatives() {
        assert_eq!(periods_in(0.020, 0.005), 4);
        assert_eq!(periods_in(0.0051, 0.001), 5);
        assert_eq!(periods_in(-1.0, 0.005), 0);
        assert_eq!(periods_in(f64::NAN, 0.005), 0);
    }
}
