//! Numbers written for people: four significant digits.
//!
//! [`sig4`] is the one formatter of the report's text (the page, the claims
//! table, `claims.md`); files read by programs (`claims.json`, the CSVs)
//! keep every digit.
//!
//! The rule: round to four significant digits (half away from zero, on the
//! shortest decimal that reads back as the value), drop trailing zeros, and write the result in plain decimal
//! when 1e-3 <= |v| < 1e5, in scientific notation otherwise (the range of
//! the figures' tick labels). So `8.333333333333334` is `8.333`, `18750` is
//! `18750`, `0.0123456` is `0.01235`, `0.00012345` is `1.235e-4` and
//! `1e-9` is `1e-9`.

/// `v` with four significant digits, for people (see the module docs).
///
/// ```
/// use reports::number::sig4;
/// assert_eq!(sig4(8.333333333333334), "8.333");
/// assert_eq!(sig4(0.00012345), "1.235e-4");
/// assert_eq!(sig4(18750.0), "18750");
/// ```
pub fn sig4(v: f64) -> String {
    if v == 0.0 {
        return "0".into();
    }
    if !v.is_finite() {
        return format!("{v}");
    }
    let (sign, digits, exp) = round4(v);
    if !(-3..5).contains(&exp) {
        let m = trim_fraction(&format!("{}.{}", &digits[..1], &digits[1..]));
        return format!("{sign}{m}e{exp}");
    }
    let plain = if exp < 0 {
        format!("0.{}{digits}", "0".repeat((-exp - 1) as usize))
    } else {
        let int_len = exp as usize + 1;
        if int_len >= digits.len() {
            format!("{digits}{}", "0".repeat(int_len - digits.len()))
        } else {
            format!("{}.{}", &digits[..int_len], &digits[int_len..])
        }
    };
    format!("{sign}{}", trim_fraction(&plain))
}

/// The sign, the four significant digits and the decimal exponent of `v`
/// (finite, not 0), rounded half away from zero from the shortest decimal
/// that reads back as `v` (what `{}` prints): people round the digits they
/// see, so 0.00012345 is 1.235e-4 although the double just below it is
/// stored.
fn round4(v: f64) -> (&'static str, String, i32) {
    let e = format!("{:e}", v.abs());
    let (mantissa, exp) = e.split_once('e').expect("{:e} writes an exponent");
    let mut exp: i32 = exp.parse().expect("{:e} writes an integer exponent");
    let all: Vec<u8> = mantissa.bytes().filter(u8::is_ascii_digit).map(|d| d - b'0').collect();
    let mut digits: Vec<u8> = all.iter().copied().chain(std::iter::repeat(0)).take(4).collect();
    if all.get(4).is_some_and(|&d| d >= 5) {
        let mut i = 3;
        loop {
            if digits[i] < 9 {
                digits[i] += 1;
                break;
            }
            digits[i] = 0;
            if i == 0 {
                // 9.9995 -> 10.00: one more decade.
                digits = vec![1, 0, 0, 0];
                exp += 1;
                break;
            }
            i -= 1;
        }
    }
    let sign = if v < 0.0 { "-" } else { "" };
    (sign, digits.iter().map(|d| char::from(b'0' + d)).collect(), exp)
}

/// Drops trailing zeros after a decimal point, and the point itself.
fn trim_fraction(s: &str) -> String {
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s.to_string()
    }
}

/// `text` with every decimal number in it (a literal with a fraction or an
/// exponent, such as `8.333333333333334` or `1e-9`) rewritten by [`sig4`];
/// integers (`20`, `18750`, the `3` of `Eq. (3)`) and numbers inside words
/// (`fig3a`, `x0.5`) are left as they are. For text that was formatted
/// with every digit, e.g. a claim's test `|m - 8.333333333333334| <= ...`.
pub fn humanize_numbers(text: &str) -> String {
    let b = text.as_bytes();
    let mut out = String::with_capacity(text.len());
    let mut i = 0;
    let mut copied = 0;
    while i < b.len() {
        let starts_number =
            b[i].is_ascii_digit() && (i == 0 || !(b[i - 1].is_ascii_alphanumeric() || b[i - 1] == b'.'));
        if !starts_number {
            i += 1;
            continue;
        }
        let end = number_end(b, i);
        let literal = &text[i..end];
        // `x1.5cm`-like words and `1.2.3`-like versions are not numbers.
        let followed_by_word = b.get(end).is_some_and(|c| c.is_ascii_alphabetic() || *c == b'_')
            || (b.get(end) == Some(&b'.') && b.get(end + 1).is_some_and(u8::is_ascii_digit));
        let decimal = literal.contains(['.', 'e', 'E']);
        if decimal && !followed_by_word {
            if let Ok(v) = literal.parse::<f64>() {
                out.push_str(&text[copied..i]);
                out.push_str(&sig4(v));
                copied = end;
            }
        }
        i = end;
    }
    out.push_str(&text[copied..]);
    out
}

/// The end of the number literal starting at `start`: digits, one
/// fraction, one exponent.
fn number_end(b: &[u8], start: usize) -> usize {
    let digits = |mut i: usize| {
        while i < b.len() && b[i].is_ascii_digit() {
            i += 1;
        }
        i
    };
    let mut i = digits(start);
    if i + 1 < b.len() && b[i] == b'.' && b[i + 1].is_ascii_digit() {
        i = digits(i + 1);
    }
    if i < b.len() && (b[i] == b'e' || b[i] == b'E') {
        let mut j = i + 1;
        if j < b.len() && (b[j] == b'-' || b[j] == b'+') {
            j += 1;
        }
        if j < b.len() && b[j].is_ascii_digit() {
            i = digits(j);
        }
    }
    i
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn four_significant_digits_by_hand() {
        assert_eq!(sig4(8.333333333333334), "8.333");
        assert_eq!(sig4(0.00012345), "1.235e-4");
        assert_eq!(sig4(18750.0), "18750");
        assert_eq!(sig4(18753.0), "18750");
        assert_eq!(sig4(18.75), "18.75");
        assert_eq!(sig4(18.7512), "18.75");
        // Ties go away from zero on the digits shown (2.8125 is exact in binary).
        assert_eq!(sig4(2.8125), "2.813");
        assert_eq!(sig4(-2.8125), "-2.813");
        assert_eq!(sig4(0.0123456), "0.01235");
        assert_eq!(sig4(0.001), "0.001");
        assert_eq!(sig4(1234.6), "1235");
        assert_eq!(sig4(2.0), "2");
        assert_eq!(sig4(-2.5), "-2.5");
        assert_eq!(sig4(1e-9), "1e-9");
        assert_eq!(sig4(4.911_465_494_870_869_6e-30), "4.911e-30");
        assert_eq!(sig4(123_456.0), "1.235e5");
        assert_eq!(sig4(-0.000_5), "-5e-4");
        assert_eq!(sig4(0.0), "0");
        assert_eq!(sig4(f64::NAN), "NaN");
        assert_eq!(sig4(f64::INFINITY), "inf");
    }

    #[test]
    fn rounding_that_carries_into_the_next_decade_changes_the_notation() {
        // 99999.5 rounds to 1.000e5: scientific; 0.00099996 to 1.000e-3: plain.
        assert_eq!(sig4(99_999.5), "1e5");
        assert_eq!(sig4(99_994.0), "99990");
        assert_eq!(sig4(0.000_999_96), "0.001");
        assert_eq!(sig4(9.999_96), "10");
    }

    #[test]
    fn decimals_in_text_are_rounded_and_integers_and_words_kept() {
        assert_eq!(
            humanize_numbers("|m - 8.333333333333334| <= 0.25 * |8.333333333333334|"),
            "|m - 8.333| <= 0.25 * |8.333|"
        );
        assert_eq!(humanize_numbers("m <= 0.000000001"), "m <= 1e-9");
        assert_eq!(humanize_numbers("m <= 1e-9"), "m <= 1e-9");
        assert_eq!(humanize_numbers("0.1 <= m <= 18750"), "0.1 <= m <= 18750");
        assert_eq!(humanize_numbers("Eq. (24), fig3a, x0.5, 3/(3+15)"), "Eq. (24), fig3a, x0.5, 3/(3+15)");
        assert_eq!(humanize_numbers("0.12345678e3 m"), "123.5 m");
        assert_eq!(humanize_numbers("v1.2.3 and 2.5.4 and 1.23456.7"), "v1.2.3 and 2.5.4 and 1.23456.7");
        assert_eq!(humanize_numbers("Sec. V.A."), "Sec. V.A.");
        assert_eq!(humanize_numbers(""), "");
        assert_eq!(humanize_numbers("± 2.8125, x̄ 0.37500001"), "± 2.813, x̄ 0.375");
    }
}
