//! Control parameterisation and time discretisation (CPTD), the paper's
//! eqs. (14)-(21): piecewise-constant controls over `n_p` intervals of one
//! free length, and their flat decision vector.

use crate::error::{Error, Result};
use crate::problem::Bounds;

/// Where each value of the decision vector of eq. (21) lives: vehicle by
/// vehicle, interval by interval, control by control, and the interval
/// length `dt_p` last. Its length is `vehicles * intervals * controls + 1`.
///
/// ```
/// use hpsoga::formation::DecisionLayout;
/// let layout = DecisionLayout::new(5, 10, 3)?;
/// assert_eq!(layout.len(), 151);
/// // Vehicle 2 (the third), interval 4, control 1 (the load factor).
/// assert_eq!(layout.index(2, 4, 1), 2 * 30 + 4 * 3 + 1);
/// assert_eq!(layout.interval_length_index(), 150);
/// # Ok::<(), hpsoga::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct DecisionLayout {
    vehicles: usize,
    intervals: usize,
    controls: usize,
}

impl DecisionLayout {
    /// The layout for `vehicles` vehicles with `controls` controls each,
    /// over `intervals` intervals.
    ///
    /// # Errors
    /// [`Error::InvalidSetting`] when any count is zero, or when the
    /// decision length (vehicles x intervals x controls + 1) overflows.
    pub fn new(vehicles: usize, intervals: usize, controls: usize) -> Result<Self> {
        for (name, v) in [
            ("vehicles", vehicles),
            ("intervals", intervals),
            ("controls", controls),
        ] {
            if v == 0 {
                return Err(Error::setting(name, 0, "at least 1"));
            }
        }
        let length = vehicles
            .checked_mul(intervals)
            .and_then(|n| n.checked_mul(controls))
            .and_then(|n| n.checked_add(1));
        if length.is_none() {
            return Err(Error::setting(
                "decision length",
                format!("{vehicles} x {intervals} x {controls} + 1"),
                "a length that fits in usize",
            ));
        }
        Ok(DecisionLayout {
            vehicles,
            intervals,
            controls,
        })
    }

    /// Number of vehicles.
    pub fn vehicles(&self) -> usize {
        self.vehicles
    }

    /// Number of intervals `n_p`.
    pub fn intervals(&self) -> usize {
        self.intervals
    }

    /// Number of controls per vehicle.
    pub fn controls(&self) -> usize {
        self.controls
    }

    /// Length of the decision vector.
    pub fn len(&self) -> usize {
        self.vehicles * self.intervals * self.controls + 1
    }

    /// Always false: a layout holds at least the interval length.
    pub fn is_empty(&self) -> bool {
        false
    }

    /// Index of one control value.
    pub fn index(&self, vehicle: usize, interval: usize, control: usize) -> usize {
        (vehicle * self.intervals + interval) * self.controls + control
    }

    /// The vehicle, interval and control of decision entry `index`, the
    /// inverse of [`index`](DecisionLayout::index); `None` for the
    /// interval length and beyond the decision.
    ///
    /// ```
    /// use hpsoga::formation::DecisionLayout;
    ///
    /// let layout = DecisionLayout::new(5, 10, 3)?;
    /// assert_eq!(layout.locate(layout.index(3, 7, 2)), Some((3, 7, 2)));
    /// assert_eq!(layout.locate(layout.interval_length_index()), None);
    /// # Ok::<(), hpsoga::Error>(())
    /// ```
    pub fn locate(&self, index: usize) -> Option<(usize, usize, usize)> {
        if index >= self.interval_length_index() {
            return None;
        }
        let (slot, control) = (index / self.controls, index % self.controls);
        Some((slot / self.intervals, slot % self.intervals, control))
    }

    /// Index of the interval length `dt_p` (the last).
    pub fn interval_length_index(&self) -> usize {
        self.len() - 1
    }

    /// The box of eq. (18): each control within its bounds on every
    /// interval, and `dt_p` within `interval_length`.
    ///
    /// # Errors
    /// [`Error::LengthMismatch`] when the control bounds do not have one
    /// value per control; otherwise as [`Bounds::new`].
    pub fn bounds(
        &self,
        control_lower: &[f64],
        control_upper: &[f64],
        interval_length: (f64, f64),
    ) -> Result<Bounds> {
        for (what, b) in [
            ("control lower bounds", control_lower),
            ("control upper bounds", control_upper),
        ] {
            if b.len() != self.controls {
                return Err(Error::LengthMismatch {
                    what,
                    actual: b.len(),
                    expected: self.controls,
                });
            }
        }
        let repeat = |b: &[f64], last: f64| {
            let mut v: Vec<f64> = std::iter::repeat_n(b, self.vehicles * self.intervals)
                .flatten()
                .copied()
                .collect();
            v.push(last);
            v
        };
        Bounds::new(
            repeat(control_lower, interval_length.0),
            repeat(control_upper, interval_length.1),
        )
    }
}

/// Piecewise-constant controls (eqs. 15-16) for every vehicle over `n_p`
/// intervals of common length `dt_p`, so the terminal time is
/// `T = n_p dt_p` (eq. 14).
///
/// ```
/// use hpsoga::formation::{ControlSchedule, DecisionLayout};
/// let layout = DecisionLayout::new(2, 3, 1)?;
/// let x = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 12.5];
/// let s = ControlSchedule::from_decision(layout, &x)?;
/// assert_eq!(s.control(1, 0), Some(&[4.0][..]));
/// assert_eq!(s.control(2, 0), None);
/// assert_eq!(s.terminal_time(), 37.5);
/// assert_eq!(s.to_decision(), x);
/// # Ok::<(), hpsoga::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct ControlSchedule {
    layout: DecisionLayout,
    values: Vec<f64>,
    interval_length: f64,
}

impl ControlSchedule {
    /// A schedule from control values in the layout's order and an
    /// interval length.
    ///
    /// # Errors
    /// [`Error::LengthMismatch`] for the wrong number of values,
    /// [`Error::NonFiniteInput`] for a NaN or infinite value, and
    /// [`Error::InvalidSetting`] for an interval length that is not
    /// positive.
    pub fn new(layout: DecisionLayout, values: Vec<f64>, interval_length: f64) -> Result<Self> {
        if values.len() != layout.len() - 1 {
            return Err(Error::LengthMismatch {
                what: "control values",
                actual: values.len(),
                expected: layout.len() - 1,
            });
        }
        if let Some((index, &value)) = values.iter().enumerate().find(|(_, v)| !v.is_finite()) {
            return Err(Error::NonFiniteInput {
                what: "control value",
                index,
                value,
            });
        }
        if !(interval_length.is_finite() && interval_length > 0.0) {
            return Err(Error::setting(
                "interval length",
                interval_length,
                "a finite length > 0",
            ));
        }
        Ok(ControlSchedule {
            layout,
            values,
            interval_length,
        })
    }

    /// The schedule encoded by a decision vector (eq. 21).
    ///
    /// # Errors
    /// As [`ControlSchedule::new`], with the decision vector's own length
    /// checked first.
    pub fn from_decision(layout: DecisionLayout, decision: &[f64]) -> Result<Self> {
        if decision.len() != layout.len() {
            return Err(Error::LengthMismatch {
                what: "decision vector",
                actual: decision.len(),
                expected: layout.len(),
            });
        }
        let (controls, dt) = decision.split_at(layout.len() - 1);
        Self::new(layout, controls.to_vec(), dt[0])
    }

    /// The decision vector of eq. (21).
    pub fn to_decision(&self) -> Vec<f64> {
        let mut x = self.values.clone();
        x.push(self.interval_length);
        x
    }

    /// The layout.
    pub fn layout(&self) -> DecisionLayout {
        self.layout
    }

    /// The controls of one vehicle on one interval (both from 0), or
    /// `None` past the last of either.
    pub fn control(&self, vehicle: usize, interval: usize) -> Option<&[f64]> {
        if vehicle >= self.layout.vehicles || interval >= self.layout.intervals {
            return None;
        }
        let i = self.layout.index(vehicle, interval, 0);
        Some(&self.values[i..i + self.layout.controls])
    }

    /// The interval length `dt_p`, s.
    pub fn interval_length(&self) -> f64 {
        self.interval_length
    }

    /// The terminal time `T = n_p dt_p` (eq. 14), s.
    pub fn terminal_time(&self) -> f64 {
        self.layout.intervals as f64 * self.interval_length
    }

    /// The interval that holds time `t` (the last one for `t >= T`).
    pub fn interval_at(&self, t: f64) -> usize {
        let k = (t / self.interval_length).floor();
        if k.is_finite() && k > 0.0 {
            (k as usize).min(self.layout.intervals - 1)
        } else {
            0
        }
    }
}
