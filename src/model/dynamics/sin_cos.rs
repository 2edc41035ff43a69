//! sin and cos of the model's angles (shaft, cage, defect profile) from a table of
//! 256 exact values per turn and a short Taylor series: inlined, without a library call
//! and without state (the right-hand side needs three of them at every stage time).

use std::f64::consts::TAU;

/// Table entries per turn (a power of two: the index is the low bits of the turn count).
const STEPS: usize = 256;
/// 2 pi / STEPS split in two (Cody-Waite): STEP_HI has 28 trailing zero bits, so
/// k STEP_HI is exact for |k| < 2^28 (|a| < 6e6 rad) and the reduced angle keeps full
/// precision.
const STEP_HI: f64 = 0.024_543_692_357_838_154;
const STEP_LO: f64 = TAU / STEPS as f64 - STEP_HI;
/// 1.5 x 2^52: adding it rounds to the nearest integer and leaves that integer in the
/// low mantissa bits (valid for |x| < 2^51).
const ROUNDING: f64 = 6_755_399_441_055_744.0;

/// (sin, cos) of 2 pi k / STEPS for k in 0..STEPS.
static TABLE: [(f64, f64); STEPS] = table();

/// sin and cos of x in [-pi/4, pi/4] by their Taylor series to x^29 / x^28 (the
/// terms left out are below 1e-30), nested from the smallest term so rounding stays
/// within an ulp: sin x = x (1 - x^2/(2 3) (1 - x^2/(4 5) (...))). Compile time only.
const fn taylor_sin_cos(x: f64) -> (f64, f64) {
    let x2 = x * x;
    let (mut s, mut c) = (1.0, 1.0);
    let mut n = 14;
    while n > 0 {
        let k = (2 * n) as f64;
        s = 1.0 - x2 / (k * (k + 1.0)) * s;
        c = 1.0 - x2 / ((k - 1.0) * k) * c;
        n -= 1;
    }
    (x * s, c)
}

const fn table() -> [(f64, f64); STEPS] {
    let quarter = STEPS / 4;
    let mut t = [(0.0, 0.0); STEPS];
    let mut k = 0;
    while k < STEPS {
        // 2 pi k / STEPS = q pi / 2 + x with |x| <= pi / 4.
        let q = (k + quarter / 2) / quarter;
        let x = (k as f64 - (q * quarter) as f64) * (TAU / STEPS as f64);
        let (s, c) = taylor_sin_cos(x);
        t[k] = match q % 4 {
            0 => (s, c),
            1 => (c, -s),
            2 => (-s, -c),
            _ => (-c, s),
        };
        k += 1;
    }
    t
}

/// (sin a, cos a) to ~2 ulp for |a| < 1e6 rad (beyond, the angle itself carries more
/// rounding than that).
#[inline(always)]
pub fn sin_cos(a: f64) -> (f64, f64) {
    // a = k 2 pi / STEPS + r, |r| <= pi / STEPS.
    let shifted = a * (STEPS as f64 / TAU) + ROUNDING;
    let index = (shifted.to_bits() as usize) & (STEPS - 1);
    let k = shifted - ROUNDING;
    let r = (a - k * STEP_HI) - k * STEP_LO;
    // |r| <= 0.0123: the next terms are r^7 / 7! < 1e-17 and r^8 / 8! < 1e-20.
    let r2 = r * r;
    let sin_r = r * (1.0 + r2 * (-1.0 / 6.0 + r2 * (1.0 / 120.0)));
    let cos_r = 1.0 + r2 * (-0.5 + r2 * (1.0 / 24.0 + r2 * (-1.0 / 720.0)));
    let (s, c) = TABLE[index];
    (s * cos_r + c * sin_r, c * cos_r - s * sin_r)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_split_step_is_two_pi_over_the_table_size() {
        assert_eq!(STEP_HI.to_bits() & 0xfff_ffff, 0, "k STEP_HI must be exact");
        assert!((STEP_HI + STEP_LO - TAU / STEPS as f64).abs() < 1e-30);
        assert!(STEP_LO.abs() < 1e-9);
    }

    #[test]
    fn table_holds_the_exact_values() {
        for (k, &(s, c)) in TABLE.iter().enumerate() {
            // The library's value carries the rounding of a itself (half an ulp of a).
            let a = TAU * k as f64 / STEPS as f64;
            let tol = 1.2e-16 * (1.0 + a);
            assert!(
                (s - a.sin()).abs() <= tol && (c - a.cos()).abs() <= tol,
                "{k}: {:e} {:e}",
                s - a.sin(),
                c - a.cos()
            );
        }
    }

    #[test]
    fn matches_the_library_across_turns_and_signs() {
        for i in -200_000..200_000 {
            // Irregular angles over +-10 turns, plus large ones as a long run reaches.
            let a = f64::from(i) * 3.1e-4 + if i % 13 == 0 { 1e5 } else { 0.0 };
            let (s, c) = sin_cos(a);
            let tol = 4e-16 * a.abs().max(1.0);
            assert!(
                (s - a.sin()).abs() < tol && (c - a.cos()).abs() < tol,
                "{a}"
            );
        }
        // Table points, half steps and quarter turns exactly.
        assert_eq!(sin_cos(0.0), (0.0, 1.0));
        for k in -9..9 {
            let a = f64::from(k) * TAU / STEPS as f64 * 0.5;
            let (s, c) = sin_cos(a);
            assert!((s - a.sin()).abs() < 3e-16 && (c - a.cos()).abs() < 3e-16);
        }
    }
}
