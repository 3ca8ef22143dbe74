//! Parsing of the location prefix of driver compile-log lines.

/// Parses a driver log line: `(severity prefix, source string, line, message)`.
pub(super) fn parse_location(line: &str) -> Option<(Option<&str>, u32, u32, &str)> {
    fn number(s: &mut &str) -> Option<u32> {
        let end = s.find(|c: char| !c.is_ascii_digit()).unwrap_or(s.len());
        let n = s[..end].parse().ok()?;
        *s = &s[end..];
        Some(n)
    }
    fn eat(s: &mut &str, c: char) -> bool {
        *s = s.trim_start_matches(' ');
        s.strip_prefix(c).map(|rest| *s = rest).is_some()
    }
    let mut s = line.trim_start();
    let mut severity = None;
    if let Some((word, rest)) = s.split_once(':') {
        if !word.is_empty() && word.chars().all(|c| c.is_ascii_uppercase()) {
            severity = Some(word);
            s = rest.trim_start();
        }
    }
    let src = number(&mut s)?;
    let ln;
    if eat(&mut s, ':') {
        ln = number(&mut s)?;
        if eat(&mut s, '(') {
            number(&mut s)?;
            eat(&mut s, ')').then_some(())?;
        }
    } else if eat(&mut s, '(') {
        ln = number(&mut s)?;
        eat(&mut s, ')').then_some(())?;
    } else {
        return None;
    }
    eat(&mut s, ':').then_some(())?;
    Some((severity, src, ln, s.trim_start()))
}
