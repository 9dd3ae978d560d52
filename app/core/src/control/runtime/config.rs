//! The controller's tunables: level periods, the guidance gain, the tolerances at which an
//! automatic motion is done, the damping of the inversion.

use thiserror::Error;

use crate::control::coordination::Inversion;

/// How the controller runs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ControllerConfig {
    /// Strategy period, seconds (20–50 ms, a whole number of execution periods).
    pub strategy_period_secs: f64,
    /// Execution period, seconds.
    pub execution_period_secs: f64,
    /// Integration step of the coordination level's joint reference, seconds.
    pub substep_secs: f64,
    /// Gain k of the proportional guidance laws, 1/s.
    pub gain_per_s: f64,
    /// An automatic motion is done within this distance, metres.
    pub position_tolerance_m: f64,
    /// … and within this angle, radians.
    pub angle_tolerance_rad: f64,
    /// A joint move is done within this angle on every joint, radians.
    pub joint_tolerance_rad: f64,
    /// Damping of the decoupled inversion.
    pub inversion: Inversion,
}

impl Default for ControllerConfig {
    fn default() -> Self {
        Self {
            strategy_period_secs: 0.020,
            execution_period_secs: 0.005,
            substep_secs: 0.001,
            gain_per_s: 5.0,
            position_tolerance_m: 1e-4,
            angle_tolerance_rad: 0.05f64.to_radians(),
            joint_tolerance_rad: 0.01f64.to_radians(),
            inversion: Inversion::default(),
        }
    }
}

/// A configuration the controller cannot run.
#[derive(Debug, Clone, Copy, PartialEq, Error)]
pub enum ConfigError {
    /// The strategy period is outside 20–50 ms.
    #[error("strategy period must be 20–50 ms, got {0} ms")]
    StrategyPeriod(f64),
    /// The strategy period is not a whole number of execution periods.
    #[error(
        "strategy period ({strategy_ms} ms) must be a whole number of execution periods ({execution_ms} ms)"
    )]
    NotMultiple {
        /// Strategy period, ms.
        strategy_ms: f64,
        /// Execution period, ms.
        execution_ms: f64,
    },
    /// A period, gain or tolerance is not positive.
    #[error("{0} must be positive")]
    NotPositive(&'static str),
    /// The encoders could not be read at start: the controller starts only from the arm's
    /// measured position, never from a pose it assumes.
    #[error(
        "the encoders could not be read at start ({0}): the controller starts only from the arm's measured position"
    )]
    NoReading(crate::control::execution::HardwareError),
    /// The encoders' first reading had a number that is not finite.
    #[error(
        "the encoders' first reading is not a number: the controller starts only from the arm's measured position"
    )]
    NonFiniteReading,
}

impl ControllerConfig {
    /// Checks the configuration and returns the number of execution ticks per strategy tick.
    ///
    /// # Errors
    /// [`ConfigError`] naming the value at fault.
    pub fn ticks_per_strategy(&self) -> Result<u64, ConfigError> {
        for (what, v) in [
            ("execution period", self.execution_period_secs),
            ("substep", self.substep_secs),
            ("gain", self.gain_per_s),
            ("position tolerance", self.position_tolerance_m),
            ("angle tolerance", self.angle_tolerance_rad),
            ("joint tolerance", self.joint_tolerance_rad),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(ConfigError::NotPositive(what));
            }
        }
        let strategy_ms = self.strategy_period_secs * 1e3;
        if !(19.999..=50.001).contains(&strategy_ms) {
            return Err(ConfigError::StrategyPeriod(strategy_ms));
        }
        let ratio = self.strategy_period_secs / self.execution_period_secs;
        if (ratio - ratio.round()).abs() > 1e-9 || ratio < 1.0 {
            return Err(ConfigError::NotMultiple {
                strategy_ms,
                execution_ms: self.execution_period_secs * 1e3,
            });
        }
        #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
        Ok(ratio.round() as u64)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_is_four_execution_ticks_per_strategy_tick() {
        assert_eq!(ControllerConfig::default().ticks_per_strategy(), Ok(4));
    }

    #[test]
    fn periods_out_of_range_are_refused() {
        let mut c = ControllerConfig { strategy_period_secs: 0.060, ..ControllerConfig::default() };
        assert!(matches!(c.ticks_per_strategy(), Err(ConfigError::StrategyPeriod(_))));
        c.strategy_period_secs = 0.022;
        assert!(matches!(c.ticks_per_strategy(), Err(ConfigError::NotMultiple { .. })));
    }
}
