//! The formation problem's reflections: one vehicle turning the other
//! way, the moves between the basins of the manoeuvre's local minima.

use super::problem::FormationProblem;
use super::vehicle::Vehicle;

impl<V: Vehicle<S, C>, const S: usize, const C: usize> FormationProblem<V, S, C> {
    /// One [`Reflection`](crate::Reflection) per vehicle whose model
    /// declares [`MIRRORED_CONTROLS`](Vehicle::MIRRORED_CONTROLS): those
    /// controls reflected over every interval, the vehicle turning the
    /// other way from its start. The basins of the manoeuvre's local minima
    /// differ by which way each aircraft turns, and a local solver does not
    /// cross between them; [`ReflectionDescent`](crate::ReflectionDescent)
    /// hops across by these.
    ///
    /// ```
    /// use hpsoga::formation::{FormationProblem, Scenario};
    ///
    /// let problem = FormationProblem::new(Scenario::duan2013())?;
    /// let reflections = problem.turn_reflections();
    /// // Five aircraft; each reflection is a bank angle per interval.
    /// assert_eq!(reflections.len(), 5);
    /// assert_eq!(reflections[1].coordinates()[0], (problem.layout().index(1, 0, 2), 0.0));
    /// assert_eq!(reflections[1].coordinates().len(), 10);
    /// # Ok::<(), hpsoga::Error>(())
    /// ```
    pub fn turn_reflections(&self) -> Vec<crate::Reflection> {
        let (n, k) = (self.scenario.vehicles.len(), self.scenario.intervals);
        if V::MIRRORED_CONTROLS.is_empty() {
            return Vec::new();
        }
        (0..n)
            .filter_map(|v| {
                let coordinates = (0..k)
                    .flat_map(|j| {
                        V::MIRRORED_CONTROLS
                            .iter()
                            .filter(|&&(c, _)| c < C)
                            .map(move |&(c, m)| (self.layout.index(v, j, c), m))
                    })
                    .collect();
                crate::Reflection::new(coordinates).ok()
            })
            .collect()
    }
}
