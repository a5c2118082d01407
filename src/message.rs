//! What taut prints of an error: lines of bounded length, a bounded number of lines, and numbers
//! that would print with dozens of digits (`1e300` formatted as a decimal) in scientific notation.
//! A message is for a person: an excerpt of a one-line file, or a 301-digit value, is not.

/// `n word`, the word in the plural unless `n` is 1 (`1 step`, `2 steps`, `0 errors`): every
/// count in human output goes through here.
pub fn count(n: u64, word: &str) -> String {
    if n == 1 {
        format!("1 {word}")
    } else {
        format!("{n} {word}s")
    }
}

/// Longest line of an error message printed, characters.
pub const MAX_LINE_CHARS: usize = 400;
/// Most lines of an error message printed.
pub const MAX_LINES: usize = 60;
/// Digits of a number above which it is shown in scientific notation.
const MAX_DIGITS: usize = 20;

/// `msg` with long numbers shortened, every line cut to [`MAX_LINE_CHARS`] and at most
/// [`MAX_LINES`] lines.
pub fn tidy(msg: &str) -> String {
    let msg = short_numbers(msg);
    let n = msg.lines().count();
    let mut lines: Vec<String> = msg
        .lines()
        .take(MAX_LINES)
        .map(|l| {
            let n = l.chars().count();
            if n > MAX_LINE_CHARS {
                // the middle goes: a line's start says what, its end often which flag or key
                let head: String = l.chars().take(MAX_LINE_CHARS / 2).collect();
                let tail: String = l.chars().skip(n - MAX_LINE_CHARS / 2).collect();
                format!("{head} ... {tail}")
            } else {
                l.to_string()
            }
        })
        .collect();
    if n > MAX_LINES {
        lines.push(format!("... ({} more lines)", n - MAX_LINES));
    }
    lines.join("\n")
}

/// Every run of more than [`MAX_DIGITS`] digits (with its sign and decimals) that reads as a
/// number, in scientific notation: `1000...000.00000` (301 digits) becomes `1e300`.
pub fn short_numbers(s: &str) -> String {
    let b = s.as_bytes();
    let mut out = String::with_capacity(s.len());
    let mut i = 0;
    let mut last = 0;
    while i < b.len() {
        if b[i].is_ascii_digit() {
            let start = if i > 0 && b[i - 1] == b'-' { i - 1 } else { i };
            let mut j = i;
            while j < b.len() && (b[j].is_ascii_digit() || b[j] == b'.') {
                j += 1;
            }
            let digits = b[i..j].iter().filter(|c| c.is_ascii_digit()).count();
            let text = s[start..j].trim_end_matches('.');
            if digits > MAX_DIGITS {
                if let Ok(v) = text.parse::<f64>() {
                    out.push_str(&s[last..start]);
                    out.push_str(&format!("{v:e}"));
                    last = start + text.len();
                }
            }
            i = j;
        } else {
            i += 1;
        }
    }
    out.push_str(&s[last..]);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn counts_are_singular_only_for_one() {
        assert_eq!(count(0, "error"), "0 errors");
        assert_eq!(count(1, "step"), "1 step");
        assert_eq!(count(2, "scenario"), "2 scenarios");
    }

    #[test]
    fn long_numbers_and_lines_are_cut() {
        let big = format!("{:.5}", 1e300);
        let s = short_numbers(&format!("cannot be below m1 zG1^2 = {big} kg m^2, got -{big}."));
        assert_eq!(s, "cannot be below m1 zG1^2 = 1e300 kg m^2, got -1e300.");
        assert_eq!(short_numbers("t = 0.1234 s, 12 steps"), "t = 0.1234 s, 12 steps");
        let t = tidy(&"x".repeat(10_000));
        assert!(t.len() < MAX_LINE_CHARS + 10, "{}", t.len());
        let t = tidy(&format!("start {} end", "x".repeat(10_000)));
        assert!(
            t.starts_with("start") && t.ends_with("end") && t.contains(" ... "),
            "{t}"
        );
        let many = vec!["line"; 1000].join("\n");
        assert!(tidy(&many).ends_with("(940 more lines)"));
    }
}
