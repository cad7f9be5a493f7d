//! The one number format of the result files.
//!
//! *Computed values* (figures, check values, margins, sums) are rounded to
//! [`SIGNIFICANT_DIGITS`] significant decimal digits ([`round_sig`]) and written in the
//! shortest form that reads back as that rounded value ([`fmt`]): positional, or with an
//! exponent below 1e-4 and from 1e15 up (`1.2e-7`, `1e20`). With six digits a run of six
//! `0`s or `9`s after the decimal point cannot appear, so no float noise
//! (`58.699999999999996`) reaches a file. The sweep rounds its outcomes when it makes them,
//! so what is in memory is what a file holds and what `--resume` and a merge read back.
//!
//! *Values the study or catalog gave* are echoed as written: [`snap`] undoes the last bits
//! of a unit conversion's round trip (rpm → rad/s → rpm gives `1999.9999999999998`; `snap`
//! gives 2000) and [`fmt_echo`] writes the result.
//!
//! A non-finite value is never written: [`fmt`] and [`fmt_echo`] give an empty string, and
//! the value's row or message says why it is empty.

/// Significant decimal digits of a computed value in a result file (C's `%g` default).
pub const SIGNIFICANT_DIGITS: usize = 6;

/// Below this magnitude (and from [`EXPONENT_FROM`] up) a value is written with an exponent.
pub const EXPONENT_BELOW: f64 = 1e-4;

/// From this magnitude up a value is written with an exponent.
pub const EXPONENT_FROM: f64 = 1e15;

/// Relative distance within which [`snap`] takes a shorter decimal: a few units in the last
/// place, what a unit conversion and its inverse (or `min + k·step`) leave.
const SNAP_TOLERANCE: f64 = 8.0 * f64::EPSILON;

/// `x` rounded to [`SIGNIFICANT_DIGITS`] significant decimal digits (half to even on the
/// exact binary value): the nearest `f64` to that decimal. Idempotent; `-0.0` becomes `0.0`;
/// a non-finite value passes through.
pub fn round_sig(x: f64) -> f64 {
    round_to(x, SIGNIFICANT_DIGITS)
}

/// `x` rounded to `digits` (1 to 17) significant decimal digits.
fn round_to(x: f64, digits: usize) -> f64 {
    if !x.is_finite() {
        return x;
    }
    if x == 0.0 {
        return 0.0;
    }
    if digits == SIGNIFICANT_DIGITS
        && let Some(y) = round_sig_fast(x)
    {
        return y;
    }
    format!("{:.*e}", digits.clamp(1, 17) - 1, x)
        .parse()
        .unwrap_or(x)
}

/// Powers of ten exact in an `f64` (10⁰ to 10²²).
const EXACT_POW10: [f64; 23] = [
    1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15, 1e16,
    1e17, 1e18, 1e19, 1e20, 1e21, 1e22,
];

/// [`round_to`] of a finite, non-zero `x` to [`SIGNIFICANT_DIGITS`] digits without the
/// decimal string, or `None` where it cannot be sure (then the string decides).
///
/// *Method.* With 10ᵉ ≤ |x| < 10ᵉ⁺¹ and k = 5 − e, y = |x|·10ᵏ is in [10⁵, 10⁶); one
/// multiplication (or division) by the exact 10^|k| (|k| ≤ 22) puts y within 1.2e-10 of the
/// exact product, so rounding y to an integer n gives the exact value's six digits unless y's
/// fraction is within 1e-9 of ½ (a possible tie: `None`). Then n (< 2⁵³) and 10^|k| are
/// exact, and the one division (or multiplication) n/10ᵏ is the nearest `f64` to the decimal
/// n·10⁻ᵏ: what parsing that decimal gives.
fn round_sig_fast(x: f64) -> Option<f64> {
    let a = x.abs();
    let k = 5 - a.log10().floor() as i32;
    let p = *EXACT_POW10.get(k.unsigned_abs() as usize)?;
    let y = if k >= 0 { a * p } else { a / p };
    if !(1e5..1e6).contains(&y) || (y - y.floor() - 0.5).abs() < 1e-9 {
        return None;
    }
    let n = y.round();
    let r = if k >= 0 { n / p } else { n * p };
    Some(r.copysign(x))
}

/// The shortest decimal within a few units in the last place of `x` (at most 17 digits, so
/// `x` itself when none is shorter): `9.700000000000001` → 9.7, `1999.9999999999998` →
/// 2000. For values that came from the study through arithmetic that should have been exact
/// (a unit conversion and back, a grid `min + k·step`). Non-finite values pass through.
pub fn snap(x: f64) -> f64 {
    if !x.is_finite() || x == 0.0 {
        return round_to(x, 1);
    }
    (1..=17)
        .map(|d| round_to(x, d))
        .find(|y| (y - x).abs() <= SNAP_TOLERANCE * x.abs())
        .unwrap_or(x)
}

/// A computed value as a result file writes it: [`round_sig`], in its shortest round-trip
/// form ([`shortest`]); empty for a non-finite value.
pub fn fmt(x: f64) -> String {
    shortest(round_sig(x))
}

/// A value the study or catalog gave, as written: [`snap`] in its shortest round-trip form;
/// empty for a non-finite value.
pub fn fmt_echo(x: f64) -> String {
    shortest(snap(x))
}

/// As [`fmt`], for an optional value (empty when absent).
pub fn fmt_opt(x: Option<f64>) -> String {
    x.map_or_else(String::new, fmt)
}

/// As [`fmt_echo`], for an optional value (empty when absent).
pub fn fmt_echo_opt(x: Option<f64>) -> String {
    x.map_or_else(String::new, fmt_echo)
}

/// The shortest text that parses back to exactly `x`: positional for
/// [`EXPONENT_BELOW`] ≤ |x| < [`EXPONENT_FROM`] (and 0, written `0`), else with an exponent
/// (`1.2e-7`); empty for a non-finite value.
pub fn shortest(x: f64) -> String {
    if !x.is_finite() {
        return String::new();
    }
    if x == 0.0 {
        return "0".into();
    }
    let a = x.abs();
    if (EXPONENT_BELOW..EXPONENT_FROM).contains(&a) {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

/// Decimal places of a trace's time column ([`fmt_time`]): 10 µs, finer than the
/// integrators' steps, so consecutive samples keep distinct times.
pub const TIME_DECIMALS: usize = 5;

/// A time axis value of a trace: rounded to [`TIME_DECIMALS`] decimal places (six significant
/// digits would merge samples 30 µs apart late in an hour-long mission), shortest form.
pub fn fmt_time(t: f64) -> String {
    if !t.is_finite() {
        return String::new();
    }
    shortest(format!("{t:.TIME_DECIMALS$}").parse().unwrap_or(t))
}

/// One CSV cell of computed values: a float ([`fmt`]) or anything else as it is (integers,
/// flags, names); `time` cells by [`fmt_time`].
pub fn fmt_cell(cell: &str, time: bool) -> String {
    let is_float = cell.contains(['.', 'e', 'E', 'n', 'N', 'i', 'I']);
    match cell.parse::<f64>() {
        Ok(x) if time => fmt_time(x),
        Ok(x) if is_float => fmt(x),
        _ => cell.to_string(),
    }
}

/// The next [`SIGNIFICANT_DIGITS`]-digit decimal below `x` (`x` rounded, less one unit in
/// its sixth significant digit), for a value that must stay below `x` once rounded.
pub fn below(x: f64) -> f64 {
    let r = round_sig(x);
    if !r.is_finite() || r == 0.0 {
        return r;
    }
    let exponent = r.abs().log10().floor() as i32;
    let unit = 10f64.powi(exponent + 1 - SIGNIFICANT_DIGITS as i32);
    let y = round_sig(r - unit);
    if y < r { y } else { round_sig(r - 2.0 * unit) }
}

/// Whether `text` has a run of six or more `0`s or `9`s after a decimal point (float
/// noise), or is `inf`/`NaN` in any spelling: what no number in a result file may show.
/// `cell` is one CSV cell or JSON token.
pub fn is_noisy(cell: &str) -> bool {
    let t = cell.trim().trim_matches('"').to_ascii_lowercase();
    let t = t.trim_start_matches(['-', '+']);
    if ["inf", "infinity", "nan"].contains(&t) {
        return true;
    }
    let Some((_, frac)) = t.split_once('.') else {
        return false;
    };
    let digits: String = frac.chars().take_while(char::is_ascii_digit).collect();
    digits.contains("000000") || digits.contains("999999")
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The fast path gives the decimal string's value wherever it answers (random values of
    /// every magnitude, six-digit decimals and exact ties), and answers nearly everywhere.
    #[test]
    fn the_fast_rounding_is_the_strings() {
        let slow = |x: f64| -> f64 { format!("{x:.5e}").parse().unwrap() };
        let mut state = 0x9e37_79b9_7f4a_7c15u64;
        let (mut answered, mut n) = (0u32, 0u32);
        let mut values = vec![
            1.0,
            0.5,
            999_999.5,
            9_999_995.0,
            1.234_565,
            2.5e-5,
            1e22,
            1e-21,
        ];
        for _ in 0..200_000 {
            // xorshift: values of every magnitude from 1e-25 to 1e25 and both signs.
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            let m = (state >> 11) as f64 / (1u64 << 53) as f64;
            let e = ((state & 0xff) as f64 / 255.0 * 50.0 - 25.0).round();
            let sign = if state & 0x100 == 0 { 1.0 } else { -1.0 };
            let x = sign * (1.0 + 9.0 * m) * 10f64.powf(e);
            if e.abs() <= 15.0 {
                n += 1;
                answered += u32::from(round_sig_fast(x).is_some());
            }
            values.push(x);
            // Six-digit decimals and their ties.
            let d = (state >> 20) % 1_000_000;
            values.push(d as f64 / 1e3);
            values.push((d as f64 + 0.5) / 1e6);
        }
        for x in values {
            if let Some(y) = round_sig_fast(x) {
                assert_eq!(y.to_bits(), slow(x).to_bits(), "{x:e}");
            }
            if x != 0.0 {
                assert_eq!(round_sig(x).to_bits(), slow(x).to_bits(), "{x:e}");
            }
        }
        // Between 1e-15 and 1e16 only near-ties (one in 5e8) go to the string.
        assert!(
            f64::from(answered) > 0.999 * f64::from(n),
            "{answered} of {n}"
        );
    }

    fn same(a: f64, b: f64) -> bool {
        a.to_bits() == b.to_bits()
    }

    #[test]
    fn noise_is_rounded_away() {
        assert_eq!(fmt(58.699999999999996), "58.7");
        assert_eq!(fmt(1999.9999999999998), "2000");
        assert_eq!(fmt(9.499999999999998), "9.5");
        assert_eq!(fmt(0.1 + 0.2), "0.3");
        assert_eq!(fmt(123456.7), "123457");
        assert_eq!(fmt(1234567.0), "1234570");
        assert_eq!(fmt(-1.234_567_89), "-1.23457");
        assert_eq!(fmt(-0.0), "0");
        assert_eq!(fmt(0.0), "0");
    }

    #[test]
    fn exponents_below_1e_minus_4_and_from_1e15() {
        assert_eq!(fmt(1.2e-7), "1.2e-7");
        assert_eq!(fmt(0.0001), "0.0001");
        // Rounded to 1.00000e-4 first, which is written positionally.
        assert_eq!(fmt(0.000_099_999_99), "0.0001");
        assert_eq!(fmt(0.000_099_999_4), "9.99994e-5");
        assert_eq!(fmt(-2.5e-5), "-2.5e-5");
        assert_eq!(fmt(1e20), "1e20");
        assert_eq!(fmt(1e15), "1e15");
        assert_eq!(fmt(999_999_999_999_999.0), "1e15");
        assert_eq!(fmt(123_456_789_012_345.0), "123457000000000");
    }

    #[test]
    fn non_finite_is_empty() {
        for x in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            assert_eq!(fmt(x), "");
            assert_eq!(fmt_echo(x), "");
            assert!(!round_sig(x).is_finite());
        }
        assert_eq!(fmt_opt(None), "");
        assert_eq!(fmt_opt(Some(2.0)), "2");
    }

    #[test]
    fn round_sig_is_idempotent_on_edges() {
        for x in [
            f64::MAX,
            f64::MIN_POSITIVE,
            5e-324,
            -1.0 / 3.0,
            0.999_999_5,
            9.999_995e-5,
            123_456.5,
        ] {
            let r = round_sig(x);
            assert!(same(round_sig(r), r), "{x}");
            assert!(r.is_finite(), "{x}");
        }
        assert!(same(round_sig(-0.0), 0.0));
    }

    #[test]
    fn snap_echoes_what_the_study_wrote() {
        let rpm = 2000.0_f64;
        let back = rpm * std::f64::consts::PI / 30.0 * 30.0 / std::f64::consts::PI;
        assert!(same(snap(back), 2000.0));
        assert!(same(snap(6.0 + 35.0 * 0.1), 9.5));
        // More digits than six are kept when the study gave them.
        assert!(same(snap(1.234_567_89), 1.234_567_89));
        assert_eq!(fmt_echo(1.234_567_89), "1.23456789");
        assert_eq!(fmt_echo(0.1 + 0.2), "0.3");
    }

    #[test]
    fn trace_cells() {
        assert_eq!(fmt_time(0.0010620492020943844), "0.00106");
        assert_eq!(fmt_time(3_599.999_999_9), "3600");
        assert_eq!(fmt_time(1.2e-7), "0");
        assert_eq!(fmt_cell("3300.0000000000005", false), "3300");
        assert_eq!(fmt_cell("2.3425901236790983e-9", false), "2.34259e-9");
        assert_eq!(fmt_cell("inf", false), "");
        assert_eq!(fmt_cell("NaN", false), "");
        assert_eq!(fmt_cell("1", false), "1");
        assert_eq!(fmt_cell("emrax", false), "emrax");
        assert_eq!(fmt_cell("12345678901", false), "12345678901");
    }

    #[test]
    fn below_is_the_next_six_digit_decimal_down() {
        assert!(same(below(100.0), 99.999));
        assert!(same(below(123.456), 123.455));
        assert!(same(below(-1.5), -1.50001));
        assert!(same(below(1e5), 99999.0));
        assert!(below(1e5) < 1e5);
    }

    #[test]
    fn the_scanner_finds_noise_and_non_finite_values() {
        for noisy in [
            "58.699999999999996",
            "1999.9999999999998",
            "0.30000000000000004",
            "inf",
            "-inf",
            "NaN",
            "\"Infinity\"",
            "1.0000001e5",
        ] {
            assert!(is_noisy(noisy), "{noisy}");
        }
        for clean in ["58.7", "2000", "1e-7", "100000000", "0.1000009", "info", ""] {
            assert!(!is_noisy(clean), "{clean}");
        }
    }

    proptest::proptest! {
        #[test]
        fn fmt_reads_back_as_the_rounded_value(bits in proptest::num::f64::NORMAL | proptest::num::f64::SUBNORMAL | proptest::num::f64::ZERO) {
            let x = bits;
            let r = round_sig(x);
            let text = fmt(x);
            proptest::prop_assert!(same(text.parse::<f64>().unwrap(), r), "{x} -> {text}");
            proptest::prop_assert!(same(round_sig(r), r));
            proptest::prop_assert!(!is_noisy(&text), "{x} -> {text}");
            proptest::prop_assert!(text.len() <= 16, "{x} -> {text}");
        }
    }
}
