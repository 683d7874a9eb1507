//! Conversions between Maya ASCII token text and values: string escapes, numbers in Maya's
//! spelling, booleans.

use std::borrow::Cow;

use super::codepage::CodePage;

/// The contents of a quoted string token (quotes included in `token`), escapes resolved:
/// `\n`, `\t`, `\r`, `\"`, `\\`; any other escaped byte stands for itself. Borrowed when the
/// string holds no backslash.
pub fn unescape(token: &[u8]) -> Cow<'_, [u8]> {
    unescape_in(token, CodePage::SingleByte)
}

/// Appends the unescaped form of a string's inner bytes to `out`.
pub fn unescape_into(inner: &[u8], out: &mut Vec<u8>) {
    let mut i = 0;
    while i < inner.len() {
        match memchr::memchr(b'\\', &inner[i..]) {
            None => {
                out.extend_from_slice(&inner[i..]);
                break;
            }
            Some(k) => {
                out.extend_from_slice(&inner[i..i + k]);
                match inner.get(i + k + 1) {
                    Some(b'n') => out.push(b'\n'),
                    Some(b't') => out.push(b'\t'),
                    Some(b'r') => out.push(b'\r'),
                    Some(&c) => out.push(c),
                    None => {}
                }
                i += k + 2;
            }
        }
    }
}

/// [`unescape`] for a file in code page `cp`: escapes are read per character, so the
/// trail byte 0x5C of a double-byte character (`表` in Shift_JIS) is part of it, and a
/// backslash escapes the whole character after it (see [`super::codepage`]).
///
/// Inline: nearly every string of a scene has no backslash, and its callers (the scene
/// build reads every name and plug through it) then pay one `memchr` and no call; the
/// copy with escapes resolved is made out of line.
#[inline]
pub fn unescape_in(token: &[u8], cp: CodePage) -> Cow<'_, [u8]> {
    let inner = match token {
        [b'"', inner @ .., b'"'] => inner,
        [b'"', inner @ ..] => inner,
        other => other,
    };
    if memchr::memchr(b'\\', inner).is_none() {
        return Cow::Borrowed(inner);
    }
    Cow::Owned(unescaped(inner, cp))
}

/// The inner bytes of a string holding a backslash, escapes resolved in code page `cp`.
#[inline(never)]
fn unescaped(inner: &[u8], cp: CodePage) -> Vec<u8> {
    let mut out = Vec::with_capacity(inner.len());
    unescape_into_in(inner, &mut out, cp);
    out
}

/// [`unescape_into`] in code page `cp`.
pub fn unescape_into_in(inner: &[u8], out: &mut Vec<u8>, cp: CodePage) {
    if !cp.is_double_byte() {
        return unescape_into(inner, out);
    }
    let mut i = 0;
    while i < inner.len() {
        let n = cp.char_len(inner, i);
        if inner[i] != b'\\' {
            out.extend_from_slice(&inner[i..i + n]);
            i += n;
            continue;
        }
        let m = cp.char_len(inner, i + 1);
        match inner.get(i + 1) {
            Some(b'n') => out.push(b'\n'),
            Some(b't') => out.push(b'\t'),
            Some(b'r') => out.push(b'\r'),
            Some(_) => out.extend_from_slice(&inner[i + 1..i + 1 + m]),
            None => {}
        }
        i += 1 + m.max(1);
    }
}

/// [`quote_into`] for a file in code page `cp`: a double-byte character is written as it
/// is, its trail byte 0x5C included, as Maya writes it (see [`super::codepage`]).
pub fn quote_into_in(value: &[u8], out: &mut Vec<u8>, cp: CodePage) {
    if !cp.is_double_byte() {
        return quote_into(value, out);
    }
    out.reserve(value.len() + 2);
    out.push(b'"');
    let mut i = 0;
    while i < value.len() {
        let n = cp.char_len(value, i);
        if n == 2 {
            out.extend_from_slice(&value[i..i + 2]);
        } else {
            escape_byte(value[i], out);
        }
        i += n;
    }
    out.push(b'"');
}

/// [`quote_in`] as a new vector.
pub fn quote_in(value: &[u8], cp: CodePage) -> Vec<u8> {
    let mut out = Vec::new();
    quote_into_in(value, &mut out, cp);
    out
}

#[inline]
fn escape_byte(b: u8, out: &mut Vec<u8>) {
    match b {
        b'"' => out.extend_from_slice(b"\\\""),
        b'\\' => out.extend_from_slice(b"\\\\"),
        b'\n' => out.extend_from_slice(b"\\n"),
        b'\t' => out.extend_from_slice(b"\\t"),
        b'\r' => out.extend_from_slice(b"\\r"),
        _ => out.push(b),
    }
}

/// Appends `value` as a quoted string in Maya's spelling (escaping `"`, `\`, newline, tab
/// and carriage return; every other byte as is).
pub fn quote_into(value: &[u8], out: &mut Vec<u8>) {
    out.reserve(value.len() + 2);
    out.push(b'"');
    // Runs with nothing to escape (most plugs and paths: all of it) are copied at once.
    let mut rest = value;
    while let Some(i) = escape_at(rest) {
        out.extend_from_slice(&rest[..i]);
        escape_byte(rest[i], out);
        rest = &rest[i + 1..];
    }
    out.extend_from_slice(rest);
    out.push(b'"');
}

fn needs_escape(b: u8) -> bool {
    matches!(b, b'"' | b'\\' | b'\n' | b'\t' | b'\r')
}

/// The first byte of `b` that [`quote_into`] escapes, eight bytes at a time: a word with
/// no `"`, no backslash and no byte below 0x0e (tab, newline and carriage return are 9, 10 and
/// 13) has none, and only a word with one of those is looked at byte by byte.
fn escape_at(b: &[u8]) -> Option<usize> {
    const ONES: u64 = 0x0101_0101_0101_0101;
    const HIGH: u64 = 0x8080_8080_8080_8080;
    // Some byte of `x` below `n` (n <= 0x80): the high bit of `byte - n` without `byte`'s own.
    let below = |x: u64, n: u8| x.wrapping_sub(ONES * u64::from(n)) & !x & HIGH != 0;
    let may_escape = |w: &[u8]| {
        let x = u64::from_le_bytes([w[0], w[1], w[2], w[3], w[4], w[5], w[6], w[7]]);
        below(x ^ (ONES * u64::from(b'"')), 1)
            || below(x ^ (ONES * u64::from(b'\\')), 1)
            || below(x, 0x0e)
    };
    let first = |w: &[u8], at: usize| w.iter().position(|&c| needs_escape(c)).map(|k| at + k);
    if b.len() < 8 {
        return first(b, 0);
    }
    let mut words = b.chunks_exact(8);
    let mut at = 0;
    for w in &mut words {
        if may_escape(w) {
            if let Some(k) = first(w, at) {
                return Some(k);
            }
        }
        at += 8;
    }
    // The last bytes as the word ending the string (overlapping the words before).
    let tail = b.len() - 8;
    match words.remainder() {
        [] => None,
        _ if !may_escape(&b[tail..]) => None,
        rest => first(rest, at),
    }
}

/// `value` quoted, as a new vector.
pub fn quote(value: &[u8]) -> Vec<u8> {
    let mut out = Vec::new();
    quote_into(value, &mut out);
    out
}

/// Parses a number token (see [`super::lexer::is_number`]) as a double.
pub fn parse_f64(token: &[u8]) -> Option<f64> {
    let s = std::str::from_utf8(token).ok()?;
    if let Ok(v) = s.parse::<f64>() {
        return Some(v);
    }
    let (neg, rest) = match s.as_bytes().first() {
        Some(b'-') => (true, &s[1..]),
        Some(b'+') => (false, &s[1..]),
        _ => (false, s),
    };
    let hash = rest.find(".#")?;
    let what = rest.get(hash + 2..)?;
    let v = if what.starts_with("INF") {
        f64::INFINITY
    } else {
        f64::NAN
    };
    Some(if neg { -v } else { v })
}

/// Parses an integer token (decimal, optional sign).
pub fn parse_i64(token: &[u8]) -> Option<i64> {
    std::str::from_utf8(token).ok()?.parse().ok()
}

/// Parses the boolean spellings MEL accepts: `yes/no`, `on/off`, `true/false`, `1/0`.
pub fn parse_bool(token: &[u8]) -> Option<bool> {
    match token {
        b"yes" | b"on" | b"true" | b"1" => Some(true),
        b"no" | b"off" | b"false" | b"0" => Some(false),
        _ => None,
    }
}

/// Appends a double in Maya's spelling: the shortest digits that read back as the same
/// double, laid out like C's `%g` at 17 digits of precision (`0`, `-0`, `1000.1`, `1e+20`,
/// `-4.206630956285875e-16`, `3.4028234663852886e+38`). Non-finite values are written
/// `inf`, `-inf` and `nan`.
pub fn format_f64_into(value: f64, out: &mut Vec<u8>) {
    if value.is_nan() {
        out.extend_from_slice(b"nan");
        return;
    }
    if value.is_infinite() {
        out.extend_from_slice(if value < 0.0 { b"-inf" } else { b"inf" });
        return;
    }
    if value == 0.0 {
        out.extend_from_slice(if value.is_sign_negative() {
            b"-0"
        } else {
            b"0"
        });
        return;
    }
    // An integer below 2^53 is its own shortest round-trip form (its neighbours are at
    // most 1 away), written as `%g` lays out its digits: the integer itself.
    if value.abs() < 1e15 && (value as i64) as f64 == value {
        out.extend_from_slice(itoa::Buffer::new().format(value as i64).as_bytes());
        return;
    }
    // A double whose shortest form has at most 8 digits (most values of a file: an f32's
    // digits read back, short decimals) has those digits as the only 8-digit decimal that
    // reads back as it (two 8-digit decimals are never within one double's rounding of
    // each other, so no tie between shortest candidates either): found from its exact 17
    // digits as Maya's `%.8g` is ([`short8`]), laid out from the integer.
    if let Some((d, exp)) = digits17(value.abs(), Ties::Even) {
        if let Some((c, e)) = short8(value.abs(), d, exp) {
            push_g_digits(value < 0.0, c, 8, e, 17, out);
            return;
        }
    }
    // zmij (Schubfach) gives the shortest round-trip digits, as std's `{:e}` does, except
    // when the double is exactly halfway between two shortest candidates: zmij rounds such
    // a tie to even, std up (`750.3486938476562` vs `...563`, a widened f32). Such doubles
    // are found exactly, in integers (`Expansion`), and take std's digits: the upper
    // candidate (computed), or std's own text where the two candidates are not equally
    // placed (a power of two) or the expansion was not computed.
    let mut z = zmij::Buffer::new();
    let printed = z.format_finite(value).as_bytes();
    let std_digits = match Expansion::of(value) {
        Expansion::Long => false,
        Expansion::Digits { digits, .. } if digits != significant_digits(printed) + 1 => false,
        Expansion::Digits {
            expansion,
            digits,
            fraction,
            power_of_two: false,
        } => {
            round_half_up(value < 0.0, expansion, digits, fraction, out);
            return;
        }
        Expansion::Digits { .. } | Expansion::Unknown => true,
    };
    if std_digits {
        let mut buf = StackText::default();
        let _ = std::fmt::Write::write_fmt(&mut buf, format_args!("{value:e}"));
        let (neg, digits, n, exp) = shortest_digits(buf.as_bytes());
        lay_out(neg, &digits[..n], exp, out);
        return;
    }
    // Most of zmij's text is already `%g`'s layout: copied with its exponent respelled.
    if !copy_layout(printed, out) {
        let (neg, digits, n, exp) = shortest_digits(printed);
        lay_out(neg, &digits[..n], exp, out);
    }
}

/// Appends zmij's text of a non-integral double in `%g`'s layout when that is a copy:
/// fixed `ddd.ddd` / `0.00ddd` for decimal exponents -4..=15 (zmij writes fixed for
/// -5..=15 and drops trailing zeros), `d.ddde-07` / `d.ddde+20` for the scientific form
/// (zmij writes `e-7`, `e20`). False, with nothing written, for anything else (exponent
/// -5 or 16, or a spelling not expected), which [`lay_out`] then writes.
fn copy_layout(printed: &[u8], out: &mut Vec<u8>) -> bool {
    let body = printed.strip_prefix(b"-").unwrap_or(printed);
    let sign = &printed[..printed.len() - body.len()];
    // An exponent is at most `e-324`: only the last 5 bytes are looked at for its `e`.
    let tail = body.len().saturating_sub(5);
    let e_at = body
        .get(tail..)
        .and_then(|t| t.iter().position(|&b| b == b'e'))
        .map(|i| tail + i);
    match e_at {
        None => {
            // `0.0000d`: exponent -5, scientific in `%g`.
            if body.starts_with(b"0.0000") || !body.contains(&b'.') {
                return false;
            }
            let text = printed.strip_suffix(b".0").unwrap_or(printed);
            if text.len() == printed.len() && text.ends_with(b"0") {
                return false;
            }
            out.extend_from_slice(text);
            true
        }
        Some(i) => {
            let (mantissa, exp) = (&body[..i], &body[i + 1..]);
            let (exp_neg, exp_digits) = match exp.split_first() {
                Some((b'-', rest)) => (true, rest),
                Some((b'+', rest)) => (false, rest),
                _ => (false, exp),
            };
            if exp_digits.is_empty()
                || exp_digits.len() > 3
                || exp_digits[0] == b'0'
                || !exp_digits.iter().all(u8::is_ascii_digit)
                || mantissa.is_empty()
                || (mantissa.contains(&b'.') && mantissa.ends_with(b"0"))
            {
                return false;
            }
            let e = exp_digits
                .iter()
                .fold(0i32, |e, &d| e * 10 + i32::from(d - b'0'));
            if !exp_neg && e < 17 || exp_neg && e <= 4 {
                return false;
            }
            out.extend_from_slice(sign);
            out.extend_from_slice(mantissa);
            out.push(b'e');
            out.push(if exp_neg { b'-' } else { b'+' });
            if exp_digits.len() == 1 {
                out.push(b'0');
            }
            out.extend_from_slice(exp_digits);
            true
        }
    }
}

/// Writes significant digits `digits` with decimal exponent `exp` as C's `%g` at 17
/// digits lays them out.
fn lay_out(neg: bool, digits: &[u8], exp: i32, out: &mut Vec<u8>) {
    if neg {
        out.push(b'-');
    }
    push_g_layout(digits, exp, 17, out);
}

/// Lays out significant `digits` (no trailing zeros) times 10^`exp` as C's `%g` does at
/// `precision` digits: `d.ddde[+-]xx` below 1e-4 or from 10^precision on, else fixed.
fn push_g_layout(digits: &[u8], exp: i32, precision: i32, out: &mut Vec<u8>) {
    if exp < -4 || exp >= precision {
        out.push(digits[0]);
        if digits.len() > 1 {
            out.push(b'.');
            out.extend_from_slice(&digits[1..]);
        }
        out.push(b'e');
        out.push(if exp < 0 { b'-' } else { b'+' });
        if exp.unsigned_abs() < 10 {
            out.push(b'0');
        }
        out.extend_from_slice(itoa::Buffer::new().format(exp.unsigned_abs()).as_bytes());
    } else if exp < 0 {
        out.extend_from_slice(b"0.");
        out.resize(out.len() + (-exp - 1) as usize, b'0');
        out.extend_from_slice(digits);
    } else {
        let int_len = exp as usize + 1;
        let head = int_len.min(digits.len());
        out.extend_from_slice(&digits[..head]);
        out.resize(out.len() + int_len - head, b'0');
        if digits.len() > int_len {
            out.push(b'.');
            out.extend_from_slice(&digits[int_len..]);
        }
    }
}

/// The two-digit strings `00` to `99`, one after the other.
static DIGIT_PAIRS: [u8; 200] = {
    let mut t = [0u8; 200];
    let mut i = 0;
    while i < 100 {
        t[2 * i] = b'0' + (i / 10) as u8;
        t[2 * i + 1] = b'0' + (i % 10) as u8;
        i += 1;
    }
    t
};

/// The 8 decimal digits of `x` (below 10^8, leading zeros included) as bytes of 0 to 9 in
/// one word, the first digit in the lowest byte (the order of `to_le_bytes`): split into
/// halves, quarters and single digits in every lane at once by multiplies and shifts.
fn eight_digits(x: u32) -> u64 {
    let (hi, lo) = (u64::from(x / 10_000), u64::from(x % 10_000));
    let merged = hi | lo << 32;
    // x / 100 in each 32-bit lane (exact below 10^4).
    let top = ((merged * 10_486) >> 20) & 0x0000_007f_0000_007f;
    let hundreds = (merged - 100 * top) << 16 | top;
    // x / 10 in each 16-bit lane (exact below 100).
    let tens = ((hundreds * 103) >> 10) & 0x000f_000f_000f_000f;
    (hundreds - 10 * tens) << 8 | tens
}

/// How many of the last digits of an [`eight_digits`] word are zeros (8 for 0).
fn trailing_zero_digits(w: u64) -> usize {
    (w.leading_zeros() / 8) as usize
}

/// Where [`push_g_digits`] puts the digits in its buffer: room for the sign and `0.000`
/// before them, and for a whole word of leading zeros.
const DIGITS_AT: usize = 32;

/// [`push_g_layout`] of the `n` significant digits of the integer `d` (below 10^n, at
/// most 20 digits; trailing zeros allowed, they are dropped), after a `-` when `neg`:
/// the same bytes, made in a buffer on the stack (8 digits at a time: [`eight_digits`])
/// and appended at once.
fn push_g_digits(neg: bool, d: u64, n: usize, exp: i32, precision: i32, out: &mut Vec<u8>) {
    const ZEROS: u64 = u64::from_le_bytes([b'0'; 8]);
    const B: usize = DIGITS_AT;
    let mut buf = [0u8; 96];
    let n = n.clamp(1, 20);
    // The digits at B..B + n, in words of 8 from the end (the first word's leading
    // zeros fall before B).
    let end = B + n;
    let lo = eight_digits((d % 100_000_000) as u32);
    buf[end - 8..end].copy_from_slice(&(lo | ZEROS).to_le_bytes());
    let mut zeros = trailing_zero_digits(lo);
    if n > 8 {
        let rest = d / 100_000_000;
        let mid = eight_digits((rest % 100_000_000) as u32);
        buf[end - 16..end - 8].copy_from_slice(&(mid | ZEROS).to_le_bytes());
        if lo == 0 {
            zeros += trailing_zero_digits(mid);
        }
        if n > 16 {
            let top = eight_digits((rest / 100_000_000 % 100_000_000) as u32);
            buf[end - 24..end - 16].copy_from_slice(&(top | ZEROS).to_le_bytes());
            if lo == 0 && mid == 0 {
                zeros += trailing_zero_digits(top);
            }
        }
    }
    let k = n.saturating_sub(zeros).max(1);
    let (mut start, end) = if exp < -4 || exp >= precision {
        // d.ddde+XX: the first digit one byte back, the point in its place.
        buf[B - 1] = buf[B];
        let mut e = B;
        if k > 1 {
            buf[B] = b'.';
            e = B + k;
        }
        buf[e] = b'e';
        buf[e + 1] = if exp < 0 { b'-' } else { b'+' };
        let x = exp.unsigned_abs() as usize;
        let pair = 2 * (x % 100);
        if x < 100 {
            buf[e + 2] = DIGIT_PAIRS[pair];
            buf[e + 3] = DIGIT_PAIRS[pair + 1];
            (B - 1, e + 4)
        } else {
            buf[e + 2] = b'0' + (x / 100 % 10) as u8;
            buf[e + 3] = DIGIT_PAIRS[pair];
            buf[e + 4] = DIGIT_PAIRS[pair + 1];
            (B - 1, e + 5)
        }
    } else if exp < 0 {
        // 0.000ddd: `0.` and -exp - 1 zeros before the digits.
        let z = exp.unsigned_abs() as usize;
        buf[B - 8..B].copy_from_slice(&ZEROS.to_le_bytes());
        buf[B - z] = b'.';
        (B - z - 1, B + k)
    } else {
        let int_len = exp as usize + 1;
        if k > int_len && int_len < 8 {
            // The integer digits one byte back, the point after them, the fraction's
            // digits where they are: one word written at B - 1.
            let mut word = [0u8; 8];
            word.copy_from_slice(&buf[B..B + 8]);
            let digits = u64::from_le_bytes(word);
            word.copy_from_slice(&buf[B - 1..B + 7]);
            let before = u64::from_le_bytes(word);
            let int_mask = (1u64 << (8 * int_len)) - 1;
            let dot_mask = 0xffu64 << (8 * int_len);
            let w = (digits & int_mask)
                | (u64::from(b'.') << (8 * int_len))
                | (before & !(int_mask | dot_mask));
            buf[B - 1..B + 7].copy_from_slice(&w.to_le_bytes());
            (B - 1, B + k)
        } else if k > int_len {
            buf.copy_within(B..B + int_len, B - 1);
            buf[B - 1 + int_len] = b'.';
            (B - 1, B + k)
        } else {
            // Zeros after the digits up to the point (at most 20).
            for i in 0..3 {
                let at = B + k + 8 * i;
                buf[at..at + 8].copy_from_slice(&ZEROS.to_le_bytes());
            }
            (B, B + int_len)
        }
    };
    if neg {
        start -= 1;
        buf[start] = b'-';
    }
    // At most 26 bytes: one fixed-size copy, then cut back.
    let len = out.len() + (end - start);
    let mut piece = [0u8; 32];
    piece.copy_from_slice(&buf[start..start + 32]);
    out.extend_from_slice(&piece);
    out.truncate(len);
}

/// How many significant digits a printed double has (`-0.00120` and `1.2e-3`: 2).
fn significant_digits(printed: &[u8]) -> usize {
    let mantissa = match printed.iter().position(|&b| b == b'e') {
        Some(i) => &printed[..i],
        None => printed,
    };
    let (mut n, mut zeros, mut started) = (0usize, 0usize, false);
    for &c in mantissa {
        match c {
            b'0' if started => zeros += 1,
            b'1'..=b'9' => {
                started = true;
                n += zeros + 1;
                zeros = 0;
            }
            _ => {}
        }
    }
    n
}

/// The significant digits (trailing zeros dropped, at least one) and decimal exponent of
/// a finite non-zero double printed as `[-]d.ddde[+-]x` or `[-]ddd.ddd`, and its sign.
pub(crate) fn shortest_digits(printed: &[u8]) -> (bool, [u8; 24], usize, i32) {
    let (neg, printed) = match printed.split_first() {
        Some((b'-', rest)) => (true, rest),
        _ => (false, printed),
    };
    let (mantissa, exp_text) = match memchr::memchr2(b'e', b'E', printed) {
        Some(i) => (&printed[..i], &printed[i + 1..]),
        None => (printed, &b""[..]),
    };
    let mut explicit = 0i32;
    let (exp_neg, exp_digits) = match exp_text.split_first() {
        Some((b'-', rest)) => (true, rest),
        Some((b'+', rest)) => (false, rest),
        _ => (false, exp_text),
    };
    for &d in exp_digits {
        explicit = explicit * 10 + i32::from(d.wrapping_sub(b'0'));
    }
    if exp_neg {
        explicit = -explicit;
    }
    // Significant digits (at most 17 for a double) and where the point was.
    let mut digits = [b'0'; 24];
    let mut n = 0usize;
    let mut before_point = 0i32;
    let mut seen_point = false;
    let mut leading = 0i32;
    for &c in mantissa {
        if c == b'.' {
            seen_point = true;
            continue;
        }
        if !seen_point {
            before_point += 1;
        }
        if n == 0 && c == b'0' {
            leading += 1;
            continue;
        }
        if n < digits.len() {
            digits[n] = c;
            n += 1;
        }
    }
    while n > 1 && digits[n - 1] == b'0' {
        n -= 1;
    }
    (neg, digits, n.max(1), before_point - leading - 1 + explicit)
}

/// The exact decimal expansion of a finite non-zero double, as far as ties need it. It
/// is `m * 5^s / 10^s` for the odd mantissa `m` and `s` fractional bits: an odd multiple
/// of 5, so the double lies exactly halfway between two candidates of `n` significant
/// digits (the only doubles where zmij's digits and std's differ) only when its
/// expansion has exactly `n + 1` digits, at most 18.
enum Expansion {
    /// Over 18 significant digits: never a tie.
    Long,
    /// `expansion` x 10^-`fraction`, of `digits` significant digits.
    Digits {
        expansion: u64,
        digits: usize,
        fraction: u32,
        power_of_two: bool,
    },
    /// An integer of 2^53 or more (smaller ones do not come here): std decides.
    Unknown,
}

/// 5^0 ..= 5^26 (5^26 has 19 digits; 5^27 still fits a u64).
const POW5: [u64; 27] = {
    let mut t = [1u64; 27];
    let mut i = 1;
    while i < 27 {
        t[i] = t[i - 1] * 5;
        i += 1;
    }
    t
};

impl Expansion {
    fn of(value: f64) -> Expansion {
        let bits = value.to_bits();
        let exp_bits = ((bits >> 52) & 0x7ff) as i32;
        let frac = bits & ((1u64 << 52) - 1);
        let (m, e) = if exp_bits == 0 {
            (frac, -1074)
        } else {
            (frac | (1u64 << 52), exp_bits - 1075)
        };
        if m == 0 {
            return Expansion::Long;
        }
        let tz = m.trailing_zeros() as i32;
        let (m, e) = (m >> tz, e + tz);
        if e >= 0 {
            return Expansion::Unknown;
        }
        let s = e.unsigned_abs();
        let Some(&pow) = POW5.get(s as usize) else {
            return Expansion::Long;
        };
        match u64::try_from(u128::from(m) * u128::from(pow)) {
            Ok(x) if x < 1_000_000_000_000_000_000 => Expansion::Digits {
                expansion: x,
                digits: x.ilog10() as usize + 1,
                fraction: s,
                power_of_two: m == 1,
            },
            _ => Expansion::Long,
        }
    }
}

/// Writes a double that lies exactly halfway between two shortest candidates as std
/// does: the upper one. `expansion` x 10^-`fraction` is its exact value, of `digits`
/// digits (the last a 5); the candidates have one digit less.
fn round_half_up(neg: bool, expansion: u64, digits: usize, fraction: u32, out: &mut Vec<u8>) {
    let up = expansion / 10 + 1;
    let mut buf = itoa::Buffer::new();
    let text = buf.format(up).as_bytes();
    // `99.5` -> `100`: one digit more, the exponent one up.
    let mut exp = digits as i32 - 1 - fraction as i32;
    if text.len() == digits {
        exp += 1;
    }
    let mut n = text.len();
    while n > 1 && text[n - 1] == b'0' {
        n -= 1;
    }
    lay_out(neg, &text[..n], exp, out);
}

/// A small text buffer on the stack for one formatted number (`{:e}` of a double is at
/// most 24 bytes).
struct StackText {
    buf: [u8; 40],
    len: usize,
}

impl Default for StackText {
    fn default() -> Self {
        StackText {
            buf: [0; 40],
            len: 0,
        }
    }
}

impl StackText {
    fn as_bytes(&self) -> &[u8] {
        &self.buf[..self.len]
    }
}

impl std::fmt::Write for StackText {
    fn write_str(&mut self, s: &str) -> std::fmt::Result {
        let end = self.len + s.len();
        let dst = self.buf.get_mut(self.len..end).ok_or(std::fmt::Error)?;
        dst.copy_from_slice(s.as_bytes());
        self.len = end;
        Ok(())
    }
}

/// Maya's significant digits of a finite non-zero f32 (see [`format_f32_maya_into`]):
/// `digits` (`len` of them, at most 13, trailing zeros not yet dropped) times
/// 10^(`exp` - `len` + 1), laid out by `%g` at `precision`.
#[derive(Debug, Clone, Copy)]
struct MayaF32 {
    neg: bool,
    digits: u64,
    len: u32,
    exp: i32,
    precision: i32,
}

impl MayaF32 {
    /// None for `0`, `-0`, `nan` and the infinities (spelled as doubles).
    fn of(value: f32, point: bool) -> Option<MayaF32> {
        const fn powers<const N: usize>(base: u128) -> [u128; N] {
            let mut t = [1u128; N];
            let mut i = 1;
            while i < N {
                t[i] = t[i - 1] * base;
                i += 1;
            }
            t
        }
        // 5^k times a 24-bit mantissa fits a u128 for k <= 44; 10^38 < 2^128.
        const POW5: [u128; 45] = powers(5);
        const POW10: [u128; 39] = powers(10);
        // Decimal digits of n: from its bit length (floor((bits - 1) log10 2), 1233/4096
        // just below log10 2, is the digit count less one or two), then one comparison.
        let digits_of = |n: u128| {
            if n == 0 {
                return 0;
            }
            let est = ((127 - n.leading_zeros() as usize) * 1233) >> 12;
            est + 1 + usize::from(POW10.get(est + 1).is_some_and(|&t| n >= t))
        };
        let a = value.abs();
        if !a.is_finite() || a == 0.0 {
            return None;
        }
        let bits = a.to_bits();
        let frac = u128::from(bits & 0x7f_ffff);
        let (m, e) = match (bits >> 23) as i32 {
            0 => (frac, -149),
            x => (frac | 1 << 23, x - 150),
        };
        let tz = m.trailing_zeros() as i32;
        let (m, e) = (m >> tz, e + tz);
        let (q, mut exp, precision, len);
        if e > -45 {
            // The exact value: n / 10^k, n with d digits.
            let k = (-e).max(0) as usize;
            let n = if e >= 0 { m << e } else { m * POW5[k] };
            let d = digits_of(n);
            exp = d as i32 - 1 - k as i32;
            let p = if point && exp >= 0 {
                // The fraction's digits (k of them, leading zeros included): n mod 10^k,
                // which is (m mod 2^k) 5^k as n = m 5^k and 10^k = 2^k 5^k (no division).
                let fraction = if k == 0 {
                    0
                } else {
                    (m & ((1u128 << k) - 1)) * POW5[k]
                };
                let lead = if fraction == 0 {
                    0
                } else {
                    k - digits_of(fraction) + 8
                };
                (exp as usize + 1 + lead).min(13)
            } else {
                8
            };
            let mut r = n;
            if d > p {
                let s = d - p;
                r = if s <= k && e < 0 {
                    // n / 10^s = m 5^(k-s) / 2^s: a shift, the rest's half its bit s - 1
                    // (always so for a fraction: an f32 below 2^24 has at most 8 integer
                    // digits, fewer than the 8 or more kept).
                    let x = m * POW5[k - s];
                    (x >> s) + ((x >> (s - 1)) & 1)
                } else {
                    let unit = POW10[s];
                    let t = n / unit;
                    let rest = n - t * unit;
                    t + u128::from(rest >= 5 * POW10[s - 1])
                };
                if r == POW10[p] {
                    r /= 10;
                    exp += 1;
                }
            }
            // At most 13 digits here (p <= 13, or n itself below 10^p): p when rounded, else
            // n's d.
            q = r as u64;
            len = d.min(p) as u32;
            precision = p as i32;
        } else {
            // Below 2^-21: `%.8g` only, and never a tie (the exact value has >= 32 digits).
            let mut t = StackText::default();
            let _ = std::fmt::Write::write_fmt(&mut t, format_args!("{:.7e}", f64::from(a)));
            let (_, digits, n, x) = shortest_digits(t.as_bytes());
            q = digits[..n.min(24)]
                .iter()
                .fold(0u64, |q, &c| q * 10 + u64::from(c.wrapping_sub(b'0') % 10));
            len = n.clamp(1, 20) as u32;
            exp = x;
            precision = 8;
        }
        Some(MayaF32 {
            neg: value.is_sign_negative(),
            digits: q,
            len,
            exp,
            precision,
        })
    }

    /// Appends the digits laid out by `%g` at `precision`.
    fn write(self, precision: i32, out: &mut Vec<u8>) {
        push_g_digits(
            self.neg,
            self.digits,
            self.len as usize,
            self.exp,
            precision,
            out,
        );
    }

    /// The double these digits read back as: one correctly rounded operation when the
    /// digits and the power of ten are both exact doubles (at most 13 digits, a power
    /// within 10^±22), else the text read back.
    fn value(self) -> f64 {
        const POW10: [f64; 23] = [
            1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15,
            1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22,
        ];
        let p10 = self.exp - self.len as i32 + 1;
        let q = self.digits as f64;
        let v = match POW10.get(p10.unsigned_abs() as usize) {
            Some(&t) if p10 >= 0 => q * t,
            Some(&t) => q / t,
            None => {
                let mut text = Vec::with_capacity(24);
                self.write(self.precision, &mut text);
                return parse_f64(&text).unwrap_or(f64::NAN);
            }
        };
        if self.neg {
            -v
        } else {
            v
        }
    }
}

/// Appends a float (an f32 of a `.mb`) in Maya's own `.ma` spelling, which is not the
/// shortest round-trip form (NOTES-mb.md "Float32 values", checked on every Maya `.ma` of
/// the corpus and the `.mb` twins):
/// - attribute values (`float2`/`float3` chunks, `.pt`, `.n` ...): `%.8g`, 8 significant
///   digits (`18.150337`, `2.3841858e-07`, `1e+20`);
/// - `point`, a mesh's vertex and UV coordinates (`.vt`, `.uvst[i].uvsp`): `%.8g` below 1;
///   from 1 on, the integer part, then the fraction to 8 significant digits, at most 13
///   digits in all (`2.34218884`, `70.00038909912`, `1.000000119209`).
///
/// Digits are rounded from the exact value, a tie away from zero (`12.0751953125` ->
/// `12.075195313`); `nan`, `inf`, `0` and `-0` are spelled as [`format_f64_into`] does.
pub fn format_f32_maya_into(value: f32, point: bool, out: &mut Vec<u8>) {
    match MayaF32::of(value, point) {
        Some(m) => m.write(m.precision, out),
        None => format_f64_into(f64::from(value), out),
    }
}

/// The double that [`format_f32_maya_into`]'s text reads back as (the value a `.ma` reader
/// gives for Maya's spelling of the f32), without making the text.
pub fn maya_f32_value(value: f32, point: bool) -> f64 {
    match MayaF32::of(value, point) {
        Some(m) => m.value(),
        None => f64::from(value),
    }
}

/// Appends [`maya_f32_value`] as [`format_f64_into`] writes it, straight from Maya's
/// digits: the same bytes, since those digits (at most 13) are the shortest that read back
/// as that double (two decimals of at most 15 digits never read back as the same double),
/// laid out as `%g` at 17 digits.
pub fn format_f32_maya_f64_into(value: f32, point: bool, out: &mut Vec<u8>) {
    match MayaF32::of(value, point) {
        Some(m) => m.write(17, out),
        None => format_f64_into(f64::from(value), out),
    }
}

/// How an exact tie at the 17th digit is rounded by [`format_f64_17g_into`]: to the even
/// digit (glibc, macOS, and Maya from 2022 on Windows) or away from zero (Maya 2018 and
/// 2020 on Windows: 9 tokens of the corpus `.ma` files, none the other way).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Ties {
    #[default]
    Even,
    Up,
}

/// Appends a double as Maya's `.ma` writes an attribute's double value: `%.8g` when that
/// reads back as the same double (`100.1`, `0.5`, `2.324`), else `%.17g`
/// ([`format_f64_17g_into`]: `50.155796051025391`, `398.99999999998198`, `8.5012673236135505`
/// although `8.50126732361355` reads back). Evidence (tools/ma_number_spelling.py, the 193
/// corpus `.ma` files): of the 23,523 number tokens of double values (not f32 values nor
/// curve/surface data), 23,475 are this rule's with the file's tie rule ([`Ties`]),
/// 12,972 the shortest form's and 22,594 `%.17g`'s; where the rules disagree, the
/// shortest form has at most 8 digits in every `%.8g` token and at least 13 in every
/// `%.17g` one (no token tells 9 to 12 digits apart). The 48 others are 26 hand-written
/// (`360.0`) and 22 `%.17g` of 1 to 8 digits (`3.1000000000000001`, plug-in files).
pub fn format_f64_maya_into(value: f64, ties: Ties, out: &mut Vec<u8>) {
    write_maya(value, ties, false, out);
}

/// Appends a double as C's `%.17g`: 17 significant digits rounded from the exact value
/// (trailing zeros dropped, so `0.5` stays short), a tie rounded by `ties`
/// (`0.10000000000000001`, `27.448684692382812`, `-1.5362412514799934e-16`). Maya writes
/// curve and surface data so: all 2,811 number tokens of `nurbsCurve` data in the corpus
/// `.ma` files (`-9.4085780000000003`). `0`, `-0`, `nan` and the infinities are spelled as
/// [`format_f64_into`] does.
pub fn format_f64_17g_into(value: f64, ties: Ties, out: &mut Vec<u8>) {
    write_maya(value, ties, true, out);
}

/// [`format_f64_maya_into`] (`full`: [`format_f64_17g_into`]).
fn write_maya(value: f64, ties: Ties, full: bool, out: &mut Vec<u8>) {
    let a = value.abs();
    if !a.is_finite() || a == 0.0 {
        return format_f64_into(value, out);
    }
    if value < 0.0 {
        out.push(b'-');
    }
    // An integer below 10^17 has at most 17 digits: both write it exactly, fixed.
    // (`as i64` truncates, exactly below 2^63: the same test as `fract() == 0`, without
    // the libm call.)
    if a < 1e17 && (a as i64) as f64 == a {
        out.extend_from_slice(itoa::Buffer::new().format(a as u64).as_bytes());
        return;
    }
    let Some((d, exp)) = digits17(a, ties) else {
        // Outside 1e-16..1e17, or subnormal: no tie is possible there (a tie's exact
        // value has 18 digits, which needs a decimal exponent of at least -8), so std's
        // correctly rounded digits are `%.17g`'s whatever the tie rule.
        if !full {
            let start = out.len();
            format_f64_into(a, out);
            if significant_digits(&out[start..]) <= 8 {
                return;
            }
            out.truncate(start);
        }
        let mut buf = StackText::default();
        let _ = std::fmt::Write::write_fmt(&mut buf, format_args!("{a:.16e}"));
        let (_, digits, n, exp) = shortest_digits(buf.as_bytes());
        push_g_layout(&digits[..n], exp, 17, out);
        return;
    };
    // 8 digits from `short8` (10^7 to 10^8), else 17 (10^16 to 10^17).
    let (d, n, exp) = match short8(a, d, exp) {
        Some((c, e)) if !full => (c, 8, e),
        _ => (d, 17, exp),
    };
    push_g_digits(false, d, n, exp, 17, out);
}

/// The 8 significant digits of `a` (from its 17, `d` x 10^(`exp` - 16)) when they read
/// back as `a`: then they are its shortest form (two decimals of 8 digits are never
/// within one double's rounding of each other). Rounding the 17 digits again gives the
/// 8 digits of `a` except where `a` is within a 17th digit of halfway between two of 8
/// digits, and neither of those reads back.
fn short8(a: f64, d: u64, exp: i32) -> Option<(u64, i32)> {
    const POW10: [f64; 23] = [
        1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15, 1e16,
        1e17, 1e18, 1e19, 1e20, 1e21, 1e22,
    ];
    let (q, r) = (d / 1_000_000_000, d % 1_000_000_000);
    let mut c = q + u64::from(r >= 500_000_000);
    let mut e = exp;
    if c == 100_000_000 {
        c = 10_000_000;
        e += 1;
    }
    // c x 10^k: one correctly rounded operation on two exact doubles.
    let k = e - 7;
    let p = *POW10.get(k.unsigned_abs() as usize)?;
    let back = if k >= 0 { c as f64 * p } else { c as f64 / p };
    (back == a).then_some((c, e))
}

/// The 17 significant digits of a normal positive double from 1e-16 up to 1e17 (as an
/// integer from 10^16 to 10^17) and its decimal exponent, correctly rounded, exactly in
/// integers: `a * 10^j` for `j = 16 - exp` is `m * 5^j * 2^(e + j)` (a = m 2^e), and
/// `m * 5^j` fits a u128 for `j <= 32`. None outside that range.
fn digits17(a: f64, ties: Ties) -> Option<(u64, i32)> {
    const POW5: [u128; 33] = {
        let mut t = [1u128; 33];
        let mut i = 1;
        while i < 33 {
            t[i] = t[i - 1] * 5;
            i += 1;
        }
        t
    };
    const LOW: u128 = 10_000_000_000_000_000;
    let bits = a.to_bits();
    let biased = (bits >> 52) as i32;
    if biased == 0 {
        return None;
    }
    let m = u128::from((bits & ((1u64 << 52) - 1)) | (1u64 << 52));
    let e = biased - 1075;
    // floor(log10 a) is this or one more (1233 / 4096 is just below log10 2); the loop
    // corrects either way, and a rounding up to 10^17 becomes 10^16 one exponent up.
    let mut exp = ((e + 52) * 1233) >> 12;
    for _ in 0..3 {
        let j = 16 - exp;
        let pow = *POW5.get(usize::try_from(j).ok()?)?;
        let n = m * pow;
        let s = -(e + j);
        let d = if s <= 0 {
            n.checked_shl(s.unsigned_abs())?
        } else if s < 128 {
            let q = n >> s;
            let rest = n & ((1u128 << s) - 1);
            let half = 1u128 << (s - 1);
            let up = rest > half || rest == half && (ties == Ties::Up || q & 1 == 1);
            q + u128::from(up)
        } else {
            return None;
        };
        if d < LOW {
            exp -= 1;
        } else if d >= 10 * LOW {
            exp += 1;
        } else {
            return Some((d as u64, exp));
        }
    }
    None
}

/// [`format_f64_into`] as a string.
pub fn format_f64(value: f64) -> String {
    let mut out = Vec::new();
    format_f64_into(value, &mut out);
    String::from_utf8(out).unwrap_or_default()
}

#[cfg(test)]
mod tests {

    #[test]
    // The inputs are the exact expansions the twins print (more digits than an f32 holds).
    #[allow(clippy::excessive_precision)]
    fn f32s_are_spelled_as_maya_writes_them() {
        let maya = |v: f32, point: bool| {
            let mut out = Vec::new();
            format_f32_maya_into(v, point, &mut out);
            String::from_utf8(out).unwrap()
        };
        // Mesh points and UVs (the rig_example_02 twin and the corpus `.ma` files).
        for (v, text) in [
            (2.342_188_8_f32, "2.34218884"),
            (66.568_115_234_375, "66.56811523"),
            (71.017_036_437_988_28, "71.017036438"),
            (70.000_389_099_121_09, "70.00038909912"),
            (1.000_000_119_209_289_6, "1.000000119209"),
            (12.075_195_312_5, "12.075195313"),
            (1.734_040_498_733_520_5, "1.7340405"),
            (-0.013_038_986_362_516_88, "-0.013038986"),
            (2.384_185_791_015_625e-7, "2.3841858e-07"),
            (3.0, "3"),
            (0.5, "0.5"),
        ] {
            assert_eq!(maya(v, true), text, "{v}");
        }
        // Attribute values: `%.8g`.
        for (v, text) in [
            (18.150_337_219_238_28_f32, "18.150337"),
            (1.083_333_373_069_763_2, "1.0833334"),
            (1e20, "1e+20"),
            (-1e20, "-1e+20"),
            (123_456_792.0, "1.2345679e+08"),
            (f32::MAX, "3.4028235e+38"),
            (5.587_935_4e-9, "5.5879354e-09"),
            (f32::from_bits(1), "1.4012985e-45"),
            (0.000_244_140_625, "0.00024414063"),
            (0.588, "0.588"),
            (-0.0, "-0"),
            (0.0, "0"),
            (16_777_216.0, "16777216"),
        ] {
            assert_eq!(maya(v, false), text, "{v}");
        }
        assert_eq!(maya(1.083_333_4, true), "1.083333373");
        assert_eq!(maya(f32::NAN, false), "nan");
        assert_eq!(maya(f32::NEG_INFINITY, true), "-inf");
        // `%.8g` can lose the last bit (Maya's `.ma` does: no corpus `.ma` has a 9-digit
        // float attribute value): a spelling reads back within one step of the f32 and
        // spells itself again; points from 1 on (at least 9 digits) read back exactly.
        for bits in (0..u32::MAX).step_by(999_983) {
            let v = f32::from_bits(bits);
            if v.is_finite() {
                for point in [false, true] {
                    let text = maya(v, point);
                    let back: f32 = text.parse().unwrap();
                    let step = back.to_bits().abs_diff(v.to_bits());
                    assert!(step <= 1, "{v:e} {point}: {text}");
                    assert_eq!(maya(back, point), text, "{v:e} {point}");
                    if point && v.abs() >= 1.0 {
                        assert_eq!(step, 0, "{v:e}: {text}");
                    }
                }
            }
        }
    }
    use super::*;

    /// Maya's f32 digits by the exact value's division (the arithmetic `MayaF32::of`
    /// had before its shifts): digits, exponent and precision.
    fn maya_f32_by_division(value: f32, point: bool) -> (u64, i32, i32) {
        let pow = |b: u128, k: usize| (0..k).fold(1u128, |t, _| t * b);
        let digits_of = |n: u128| if n == 0 { 0 } else { n.to_string().len() };
        let bits = value.abs().to_bits();
        let frac = u128::from(bits & 0x7f_ffff);
        let (m, e) = match (bits >> 23) as i32 {
            0 => (frac, -149),
            x => (frac | 1 << 23, x - 150),
        };
        let tz = m.trailing_zeros() as i32;
        let (m, e) = (m >> tz, e + tz);
        let k = (-e).max(0) as usize;
        let n = if e >= 0 { m << e } else { m * pow(5, k) };
        let d = digits_of(n);
        let mut exp = d as i32 - 1 - k as i32;
        let p = if point && exp >= 0 {
            let fraction = if k == 0 { 0 } else { n % pow(10, k) };
            let lead = if fraction == 0 {
                0
            } else {
                k - digits_of(fraction) + 8
            };
            (exp as usize + 1 + lead).min(13)
        } else {
            8
        };
        let mut r = n;
        if d > p {
            let s = d - p;
            let t = n / pow(10, s);
            r = t + u128::from(n - t * pow(10, s) >= 5 * pow(10, s - 1));
            if r == pow(10, p) {
                r /= 10;
                exp += 1;
            }
        }
        let mut q = r as u64;
        while q >= 10 && q.is_multiple_of(10) {
            q /= 10;
        }
        (q, exp, p as i32)
    }

    /// `MayaF32::of`'s shifts give the digits the exact division gives, on a sweep of
    /// f32 bit patterns (the corpus's f32s: `mb_to_ma_bytes_are_unchanged`).
    #[test]
    fn maya_f32_shifts_are_the_exact_division() {
        for bits in (0..0x7f80_0000u32)
            .step_by(9_973)
            .chain(0x3f80_0000..0x3f80_4000)
        {
            let v = f32::from_bits(bits);
            // Below 2^-21 the digits come from std's `%.8e`, not this arithmetic.
            if v < f32::from_bits(0x3500_0000) {
                continue;
            }
            for point in [false, true] {
                let m = MayaF32::of(v, point).unwrap();
                let mut digits = m.digits;
                while digits >= 10 && digits.is_multiple_of(10) {
                    digits /= 10;
                }
                assert_eq!(
                    (digits, m.exp, m.precision),
                    maya_f32_by_division(v, point),
                    "{v:e} {point}"
                );
            }
        }
    }

    /// The stack-buffer layout of an integer's digits is [`push_g_layout`]'s of its text,
    /// every exponent and precision the writers use, signs, trailing zeros.
    #[test]
    fn g_digits_are_the_g_layout() {
        let mut seeds = vec![1u64, 5, 10, 12, 100, 1_000_000_000_000, 9_999_999_999_999];
        let mut x = 0x9e37_79b9_7f4a_7c15u64;
        for _ in 0..200 {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            seeds.push(x % 100_000_000_000_000_000);
        }
        for &seed in &seeds {
            for n in 1..=17usize {
                let d = seed % 10u64.pow(n as u32);
                // Trailing zeros kept as given (`d` may have fewer than n digits when the
                // caller counts leading zeros: not a case the writers make, but laid out
                // the same way as the digits text).
                if d < 10u64.pow(n as u32 - 1) {
                    continue;
                }
                let mut text = d.to_string().into_bytes();
                while text.len() > 1 && text.last() == Some(&b'0') {
                    text.pop();
                }
                for exp in (-330..-300).chain(-20..30).chain(300..309) {
                    for precision in [8, 13, 17] {
                        for neg in [false, true] {
                            let mut want = Vec::new();
                            if neg {
                                want.push(b'-');
                            }
                            push_g_layout(&text, exp, precision, &mut want);
                            let mut got = Vec::new();
                            push_g_digits(neg, d, n, exp, precision, &mut got);
                            assert_eq!(got, want, "{d} {n} {exp} {precision}");
                        }
                    }
                }
            }
        }
    }

    fn g17(v: f64, ties: Ties) -> String {
        let mut out = Vec::new();
        format_f64_17g_into(v, ties, &mut out);
        String::from_utf8(out).unwrap()
    }

    fn maya(v: f64, ties: Ties) -> String {
        let mut out = Vec::new();
        format_f64_maya_into(v, ties, &mut out);
        String::from_utf8(out).unwrap()
    }

    /// Number tokens of Maya's own `.ma` files (tools/ma_number_spelling.py), read as
    /// doubles and spelled again: the same bytes.
    #[test]
    // The inputs are Maya's text, 17 digits: more than a double's shortest form.
    #[allow(clippy::excessive_precision)]
    fn doubles_are_spelled_as_maya_writes_them() {
        use Ties::{Even, Up};
        for (text, ties) in [
            // Exact ties at the 17th digit: to even on macOS/Linux/Windows 2022+ ...
            ("27.448684692382812", Even), // rig_example_02.ma (Mac, 2015)
            ("-8.5499038696289062", Even), // InstancerTestMash.ma (Linux, 2018)
            ("237.14285278320312", Even), // testHDR.ma (Windows, 2025)
            ("5.9604644775390625e-08", Even), // exact in 17 digits: no tie
            // ... away from zero on Windows 2018 and 2020.
            ("237.14285278320313", Up),  // UsdExportUVSetMappingsTest.ma
            ("401.43386840820313", Up),  // SimpleDisplacement.ma
            ("-98.571426391601563", Up), // SimpleDisplacement.ma
            // 17 digits where 16 or 15 read back.
            ("50.155796051025391", Even), // rig_example_02.ma (shortest ...39)
            ("398.99999999998198", Even), // rig_example_02.ma
            ("8.5012673236135505", Even), // shortest 8.50126732361355
            ("-45.000000000000028", Even), // testArnoldLights.ma
            ("0.80000001192092896", Even), // testHDR.ma: a widened f32 in a double
            ("9.7692438216715594e-15", Even), // testFootPrintNodeSaved.ma
            // A 17th digit 0: 16 digits shown.
            ("402.3809363917706", Even), // testMayaDefaultMaterial_...ma
            ("44.82186966202994", Even), // RedMtlxSphere.ma
            ("9.759117958196839e-10", Even), // UsdExportSkeleton.ma
            // Exponents, small and huge (the std path beyond 1e-16 .. 1e17).
            ("-1.5362412514799934e-16", Even), // testArnoldLights.ma
            ("2.2151169432669688e-18", Even),
            ("3.4028234663852886e+38", Even),
            ("1e+30", Even),
            ("-1e+30", Even),
            // `%.8g` reads back: those digits.
            ("100.1", Even),      // rig_example_02.ma, the ortho cameras
            ("2.324", Even),      // testArnoldLights.ma
            ("0.1", Up),          // testMayaDefaultMaterial_...ma
            ("-365.86", Even),    // ProxyShapeDrawAndTransformTest.ma
            ("0.42857143", Even), // UsdExportStrokeTest.ma
            ("0.0001", Up),
            ("1e-05", Even),
            ("100", Even),
            ("-0", Even),
            ("0", Even),
            ("12345678901234568", Even),
        ] {
            let v: f64 = text.parse().unwrap();
            assert_eq!(maya(v, ties), text, "{v:e}");
        }
        // Curve data is `%.17g` throughout (strokes.ma), as are the 22 tokens of 1 to 8
        // digits that are not `%.8g` (ProxyShapeDrawLightingTest.ma).
        for text in [
            "-9.4085780000000003",
            "-2.4849000000000001",
            "0.041120999999999998",
            "3.1000000000000001",
            "0.10000000000000001",
            "1.0000000000000001e-05",
            "27.448684692382812",
            "0.5",
            "1e+17",
            "2.2250738585072014e-308",
            "4.9406564584124654e-324",
            "1.7976931348623157e+308",
        ] {
            let v: f64 = text.parse().unwrap();
            assert_eq!(g17(v, Even), text, "{v:e}");
        }
        // The other tie rule gives the other neighbour.
        assert_eq!(g17(27.448_684_692_382_812_5, Up), "27.448684692382813");
        assert_eq!(g17(237.142_852_783_203_125, Even), "237.14285278320312");
        assert_eq!(maya(f64::NAN, Even), "nan");
        assert_eq!(maya(f64::NEG_INFINITY, Even), "-inf");
        // `%.8g`, else `%.17g`: the shortest form when it has at most 8 digits.
        let mut short = 0;
        for bits in (0..u64::MAX).step_by(0x0000_7000_0000_0001) {
            let v = f64::from_bits(bits);
            let s = format_f64(v);
            let want = if significant_digits(s.as_bytes()) <= 8 || !v.is_finite() {
                short += 1;
                s
            } else {
                g17(v, Even)
            };
            assert_eq!(maya(v, Even), want, "{v:e}");
        }
        for i in 1..200_000u32 {
            let v = (f64::from(i) - 3000.0) / 1000.0;
            let s = format_f64(v);
            assert!(significant_digits(s.as_bytes()) <= 8);
            assert_eq!(maya(v, Up), s, "{v:e}");
        }
        assert!(short > 50, "{short}");
    }

    /// `%.17g` against std's correctly rounded 17 digits (`{:.16e}`) over a sweep of bit
    /// patterns and of widened f32s (where exact ties are): the same digits, except exact
    /// ties, which go by the rule asked for.
    #[test]
    fn doubles_at_17_digits_are_correctly_rounded() {
        let std17 = |v: f64| {
            let sci = format!("{:.16e}", v.abs());
            let (neg, digits, n, exp) = shortest_digits(sci.as_bytes());
            let mut out = Vec::new();
            if v < 0.0 && !neg {
                out.push(b'-');
            }
            push_g_layout(&digits[..n], exp, 17, &mut out);
            String::from_utf8(out).unwrap()
        };
        let (mut ties, mut differ) = (0, 0);
        let mut check = |v: f64| {
            if !v.is_finite() || v == 0.0 {
                return;
            }
            let (even, up) = (g17(v, Ties::Even), g17(v, Ties::Up));
            assert_eq!(even.parse::<f64>().unwrap(), v, "{v:e}");
            assert_eq!(up.parse::<f64>().unwrap(), v, "{v:e}");
            let tie = matches!(Expansion::of(v), Expansion::Digits { digits: 18, .. });
            if tie {
                // The two differ when the digit below the tie is even.
                ties += 1;
                differ += usize::from(even != up);
                let s = std17(v);
                assert!(s == even || s == up, "{v:e}");
            } else {
                assert_eq!(even, up, "{v:e}");
                assert_eq!(even, std17(v), "{v:e}");
            }
        };
        for bits in (0..u64::MAX).step_by(0x0000_3000_0000_0001) {
            check(f64::from_bits(bits));
        }
        for bits in (0..u32::MAX).step_by(4_999) {
            check(f64::from(f32::from_bits(bits)));
        }
        for i in 1..20_000u32 {
            check(f64::from(i) / 64.0 + 0.1);
            check(f64::from(i) * 1e-9);
        }
        assert!(ties > 1000 && differ > 400, "{ties} ties, {differ} differ");
    }

    /// The allocating layout this replaced (std's shortest `{:e}` digits), kept as the oracle.
    fn format_f64_std(value: f64) -> String {
        if !value.is_finite() || value == 0.0 {
            return format_f64(value);
        }
        let sci = format!("{value:e}");
        let (mantissa, exp) = sci.split_once('e').unwrap_or((&sci, "0"));
        let exp: i32 = exp.parse().unwrap_or(0);
        let (neg, mantissa) = match mantissa.strip_prefix('-') {
            Some(m) => ("-", m),
            None => ("", mantissa),
        };
        let digits: String = mantissa.chars().filter(char::is_ascii_digit).collect();
        let body = if !(-4..17).contains(&exp) {
            let rest = if digits.len() > 1 {
                format!(".{}", &digits[1..])
            } else {
                String::new()
            };
            let sign = if exp < 0 { '-' } else { '+' };
            format!("{}{rest}e{sign}{:02}", &digits[..1], exp.unsigned_abs())
        } else if exp < 0 {
            format!("0.{}{digits}", "0".repeat((-exp - 1) as usize))
        } else {
            let int_len = exp as usize + 1;
            if digits.len() <= int_len {
                format!("{digits}{}", "0".repeat(int_len - digits.len()))
            } else {
                format!("{}.{}", &digits[..int_len], &digits[int_len..])
            }
        };
        format!("{neg}{body}")
    }

    #[test]
    #[allow(clippy::excessive_precision)]
    fn doubles_are_written_as_before() {
        let mut special = vec![
            1.0,
            -1.0,
            0.1,
            1000.1,
            1e16,
            1e17,
            1.5e17,
            123456789012345678.0,
            1e-4,
            1e-5,
            0.00012345,
            -4.2066309562858749e-16,
            3.4028234663852886e38,
            5e-324,
            f64::MAX,
            f64::MIN_POSITIVE,
            2.5,
            100.0,
            1e100,
            1e-100,
            0.3,
            2.0f64.powi(60),
        ];
        // Every f32 widened is a common case (float chunks).
        special.extend([0.1f32, 1.1f32, 3.3f32, 16777217.0f32, 750.3487f32].map(f64::from));
        for v in special {
            assert_eq!(format_f64(v), format_f64_std(v), "{v:e}");
        }
        // Pseudo-random bit patterns over the whole range, and random short decimals.
        let mut x = 0x9E37_79B9_7F4A_7C15u64;
        for i in 0..200_000u64 {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            let v = f64::from_bits(x);
            if v.is_finite() {
                assert_eq!(format_f64(v), format_f64_std(v), "{v:e}");
            }
            let d = (x % 2_000_000) as f64 / 1000.0 - 1000.0;
            assert_eq!(format_f64(d), format_f64_std(d), "{d:e}");
            let f = f64::from(f32::from_bits((x >> 32) as u32));
            if f.is_finite() {
                assert_eq!(format_f64(f), format_f64_std(f), "{f:e} ({i})");
            }
        }
    }

    /// Maya's f32 digits straight to text and to a double give what the text read back
    /// gives (the double, and [`format_f64_into`]'s bytes of it).
    #[test]
    fn maya_f32_digits_are_the_double_they_read_back_as() {
        let mut text = Vec::new();
        let mut direct = Vec::new();
        let mut shortest = Vec::new();
        let mut check = |v: f32| {
            for point in [false, true] {
                text.clear();
                format_f32_maya_into(v, point, &mut text);
                let back = parse_f64(&text).unwrap();
                let value = maya_f32_value(v, point);
                assert!(
                    value.to_bits() == back.to_bits() || value.is_nan() && back.is_nan(),
                    "{v:e} {point}"
                );
                shortest.clear();
                format_f64_into(back, &mut shortest);
                direct.clear();
                format_f32_maya_f64_into(v, point, &mut direct);
                assert_eq!(direct, shortest, "{v:e} {point}");
            }
        };
        for bits in (0..u32::MAX).step_by(49_999) {
            check(f32::from_bits(bits));
        }
        for v in [
            0.0,
            -0.0,
            f32::NAN,
            f32::INFINITY,
            f32::MIN_POSITIVE,
            1e-40,
            1e13,
            1e16,
        ] {
            check(v);
        }
        // Mesh-like coordinates: every f32 in a few ranges.
        for start in [0.5f32, 1.0, 2.342, 66.5, 1000.0, -3.0] {
            let b = start.to_bits();
            for i in 0..20_000 {
                check(f32::from_bits(b + i));
            }
        }
    }

    #[test]
    fn quoting_escapes_every_byte_maya_escapes() {
        for len in 0..40 {
            for at in 0..len {
                for c in [
                    b'"', b'\\', b'\n', b'\t', b'\r', 1u8, 0x0e, b'a', 0x80, 0xff,
                ] {
                    let mut v = vec![b'x'; len];
                    v[at] = c;
                    let mut want = vec![b'"'];
                    for &b in &v {
                        escape_byte(b, &mut want);
                    }
                    want.push(b'"');
                    assert_eq!(quote(&v), want, "{len} {at} {c}");
                }
            }
        }
    }

    #[test]
    fn escapes_round_trip() {
        let token = br#""a\"b\\c\nd\te""#;
        let value = unescape(token);
        assert_eq!(&*value, b"a\"b\\c\nd\te");
        assert_eq!(quote(&value), token);
        assert!(matches!(unescape(b"\"plain\""), Cow::Borrowed(b"plain")));
        assert_eq!(&*unescape(b"\"\\q\\"), b"q");
    }

    /// Issue 15: `"A表B"` in Shift_JIS read back as `A稗` (the trail byte 0x5C of 表 taken
    /// for an escape). Read per character it is itself; a real escape next to it is too,
    /// and both spellings round-trip.
    #[test]
    fn escapes_are_per_character_in_double_byte_code_pages() {
        let cases: [(CodePage, &'static encoding_rs::Encoding, &str); 3] = [
            (
                CodePage::ShiftJis,
                encoding_rs::SHIFT_JIS,
                "A表B ソ能\\十\"申\n",
            ),
            (CodePage::Gbk, encoding_rs::GBK, "乗俓\\僜\""),
            (CodePage::Big5, encoding_rs::BIG5, "許功\\吒\t"),
        ];
        for (cp, enc, text) in cases {
            let (bytes, _, bad) = enc.encode(text);
            assert!(!bad);
            let quoted = quote_in(&bytes, cp);
            // Maya's spelling: trail bytes as they are, real backslashes doubled.
            let trail_5c = bytes
                .windows(2)
                .filter(|w| w[1] == b'\\' && w[0] >= 0x81)
                .count();
            assert!(trail_5c >= 2, "{cp:?}");
            let back = unescape_in(&quoted, cp);
            assert_eq!(&*back, &*bytes, "{cp:?}");
            assert_eq!(enc.decode(&back).0, text);
            // The scanner finds the same end.
            assert_eq!(
                super::super::scan::string_end_in(&quoted, 0, cp),
                Ok(quoted.len())
            );
        }
        let (sjis, _, _) = encoding_rs::SHIFT_JIS.encode("A表B");
        let token = [b"\"".as_slice(), &sjis, b"\""].concat();
        assert_eq!(&*unescape_in(&token, CodePage::ShiftJis), &*sjis);
        // Byte by byte (the old reading) it was A稗.
        let per_byte = unescape(&token);
        let (wrong, _, _) = encoding_rs::SHIFT_JIS.decode(&per_byte);
        assert_eq!(wrong, "A稗");
        // A backslash escapes the whole next character: "\表" is 表.
        let token = [b"\"\\".as_slice(), &sjis[1..3], b"\""].concat();
        assert_eq!(&*unescape_in(&token, CodePage::ShiftJis), &sjis[1..3]);
    }

    #[test]
    // The inputs are the 17-digit spellings Maya writes.
    #[allow(clippy::excessive_precision)]
    fn doubles_are_spelled_like_maya() {
        for (v, s) in [
            (0.0, "0"),
            (-0.0, "-0"),
            (1000.1, "1000.1"),
            (2.0, "2"),
            (-6.96, "-6.96"),
            (1e20, "1e+20"),
            (-1e30, "-1e+30"),
            (3.4028234663852886e38, "3.4028234663852886e+38"),
            (-4.2066309562858749e-16, "-4.206630956285875e-16"),
            (34.999999999999993, "34.99999999999999"),
            (0.0001, "0.0001"),
            (0.00001, "1e-05"),
            (1e16, "10000000000000000"),
            (1e17, "1e+17"),
            (f64::INFINITY, "inf"),
        ] {
            assert_eq!(format_f64(v), s, "{v:e}");
            if v.is_finite() {
                assert_eq!(parse_f64(s.as_bytes()), Some(v));
            }
        }
        assert_eq!(parse_f64(b"-1.#INF"), Some(f64::NEG_INFINITY));
        assert!(parse_f64(b"1.#QNAN").unwrap().is_nan());
    }

    #[test]
    fn booleans() {
        assert_eq!(parse_bool(b"yes"), Some(true));
        assert_eq!(parse_bool(b"off"), Some(false));
        assert_eq!(parse_bool(b"maybe"), None);
    }
}
