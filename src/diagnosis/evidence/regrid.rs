//! The order grid refined for hops analysed in orders at a rising speed: a block of one
//! window turns more often at a higher speed, so its envelope spectrum resolves finer
//! orders than the grid made at the first, slower hop. Sampled onto the coarse grid, a
//! line one fine bin wide would fall between grid points; instead the grid is refined to
//! the new hop's step and the power accumulated so far is interpolated onto it (its lines
//! keep their power, spread over the fine cells they covered).

use super::{PathSpectrum, Sums, MAX_DRIFT};

/// The grid is refined when a hop's order step is finer than the grid's by this factor.
const REFINE_FACTOR: f64 = 1.25;

impl Sums {
    /// Refines the grid to the order step of `paths` at `shaft_hz` when it is finer than
    /// the grid's by [`REFINE_FACTOR`] (at most (1 - MAX_DRIFT) of the hop's bins).
    pub(super) fn refine_grid(&mut self, paths: &[PathSpectrum], shaft_hz: f64) {
        let Some(first) = paths.first() else {
            return;
        };
        let step = first.spectrum.step_hz / shaft_hz;
        if !(step > 0.0 && step * REFINE_FACTOR < self.order_step) {
            return;
        }
        let ratio = step / self.order_step;
        let shortest = paths.iter().map(|p| p.spectrum.values.len()).min();
        let most = (shortest.unwrap_or(0) as f64 * (1.0 - MAX_DRIFT)).floor() as usize;
        for p in &mut self.paths {
            let old = std::mem::take(&mut p.power);
            let bins = ((old.len() as f64 / ratio).floor() as usize).min(most);
            p.power = (0..bins)
                .map(|k| {
                    let x = k as f64 * ratio;
                    let i = x.floor() as usize;
                    let f = x - i as f64;
                    let a = old.get(i).copied().unwrap_or(0.0);
                    let b = old.get(i + 1).copied().unwrap_or(a);
                    a * (1.0 - f) + b * f
                })
                .collect();
        }
        self.order_step = step;
    }
}
