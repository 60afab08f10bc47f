//! UTC times as the project writes and reads them: RFC 3339 text (`2026-12-16T09:30:00Z`) and
//! seconds since 1970-01-01T00:00:00Z (Unix time, leap seconds not counted, as POSIX).
//!
//! Used by the database header (its creation time), the onboard messages (a sea state's time of
//! validity, a forecast's valid times, an alert's times: NR 667 Sec 1 [4.3.4]) and the logs. No
//! time-zone database: offsets are read as given (`+02:00`), and every time written is UTC (`Z`).

use std::time::{SystemTime, UNIX_EPOCH};

/// Why a text is not an RFC 3339 time.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("\"{text}\" is not an RFC 3339 time like 2026-12-16T09:30:00Z ({reason})")]
pub struct TimeError {
    /// The text (at most 64 characters of it).
    pub text: String,
    /// What is wrong.
    pub reason: &'static str,
}

/// The present time, s since the Unix epoch (0 if the clock is before 1970).
pub fn now_unix_s() -> f64 {
    SystemTime::now()
        .duration_since(UNIX_EPOCH)
        .map_or(0.0, |d| d.as_secs_f64())
}

/// Days since 1970-01-01 of a civil date (proleptic Gregorian; H. Hinnant's algorithm).
fn days_from_civil(y: i64, m: i64, d: i64) -> i64 {
    let y = if m <= 2 { y - 1 } else { y };
    let era = y.div_euclid(400);
    let yoe = y - era * 400;
    let mp = (m + 9) % 12;
    let doy = (153 * mp + 2) / 5 + d - 1;
    let doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
    era * 146_097 + doe - 719_468
}

/// The civil date (y, m, d) of a day count since 1970-01-01 (inverse of [`days_from_civil`]).
fn civil_from_days(days: i64) -> (i64, i64, i64) {
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    (yoe + era * 400 + i64::from(m <= 2), m, d)
}

/// `secs` (Unix time) as RFC 3339 UTC to the whole second (`2026-12-16T09:30:00Z`); fractions
/// are truncated towards the past.
pub fn format_rfc3339(secs: f64) -> String {
    let s = if secs.is_finite() {
        secs.floor() as i64
    } else {
        0
    };
    let (days, rem) = (s.div_euclid(86_400), s.rem_euclid(86_400));
    let (y, m, d) = civil_from_days(days);
    format!(
        "{y:04}-{m:02}-{d:02}T{:02}:{:02}:{:02}Z",
        rem / 3600,
        rem / 60 % 60,
        rem % 60
    )
}

/// The Unix time of an RFC 3339 time: `YYYY-MM-DDTHH:MM:SS[.f…](Z|±HH:MM)` (`t` or a space for
/// `T`, `z` for `Z` accepted). Years 1970–9999.
pub fn parse_rfc3339(text: &str) -> Result<f64, TimeError> {
    let err = |reason| TimeError {
        text: text.chars().take(64).collect(),
        reason,
    };
    let b = text.as_bytes();
    if b.len() < 20 || b.len() > 40 {
        return Err(err("wrong length"));
    }
    let num = |r: std::ops::Range<usize>| -> Result<i64, TimeError> {
        let s = &b[r];
        if !s.iter().all(u8::is_ascii_digit) {
            return Err(err("a digit expected"));
        }
        Ok(s.iter().fold(0i64, |a, &c| a * 10 + i64::from(c - b'0')))
    };
    if b[4] != b'-' || b[7] != b'-' || !matches!(b[10], b'T' | b't' | b' ') {
        return Err(err("date separators"));
    }
    if b[13] != b':' || b[16] != b':' {
        return Err(err("time separators"));
    }
    let (y, mo, d) = (num(0..4)?, num(5..7)?, num(8..10)?);
    let (h, mi, s) = (num(11..13)?, num(14..16)?, num(17..19)?);
    if !(1970..=9999).contains(&y) || !(1..=12).contains(&mo) {
        return Err(err("year or month out of range"));
    }
    let month_days = [31, 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31];
    let leap = (y % 4 == 0 && y % 100 != 0) || y % 400 == 0;
    let max_d = month_days[(mo - 1) as usize] + i64::from(mo == 2 && leap);
    if d < 1 || d > max_d || h > 23 || mi > 59 || s > 60 {
        return Err(err("day or time of day out of range"));
    }
    let mut i = 19;
    let mut frac = 0.0;
    if b[i] == b'.' {
        let start = i + 1;
        i = start;
        while i < b.len() && b[i].is_ascii_digit() {
            i += 1;
        }
        if i == start {
            return Err(err("digits expected after the decimal point"));
        }
        frac = text[start - 1..i]
            .parse::<f64>()
            .map_err(|_| err("fraction of a second"))?;
    }
    let offset_s = match &b[i..] {
        [b'Z' | b'z'] => 0,
        [sign @ (b'+' | b'-'), _, _, b':', _, _] => {
            let (oh, om) = (num(i + 1..i + 3)?, num(i + 4..i + 6)?);
            if oh > 23 || om > 59 {
                return Err(err("offset out of range"));
            }
            let o = oh * 3600 + om * 60;
            if *sign == b'+' { o } else { -o }
        }
        _ => return Err(err("Z or an offset ±HH:MM expected at the end")),
    };
    let days = days_from_civil(y, mo, d);
    Ok((days * 86_400 + h * 3600 + mi * 60 + s - offset_s) as f64 + frac)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn known_epochs() {
        assert_eq!(format_rfc3339(0.0), "1970-01-01T00:00:00Z");
        assert_eq!(format_rfc3339(1_700_000_000.0), "2023-11-14T22:13:20Z");
        assert_eq!(format_rfc3339(951_782_400.0), "2000-02-29T00:00:00Z");
        // 2000-03-01 (after a 400-year leap day) = 11 017 days.
        assert_eq!(format_rfc3339(11_017.0 * 86_400.0), "2000-03-01T00:00:00Z");
        assert_eq!(
            parse_rfc3339("2000-02-29T00:00:00Z"),
            Ok(11_016.0 * 86_400.0)
        );
        // date -u -d 2026-12-16T09:30:00Z +%s
        assert_eq!(parse_rfc3339("2026-12-16T09:30:00Z"), Ok(1_797_413_400.0));
    }

    #[test]
    fn offsets_fractions_and_round_trip() {
        let t = parse_rfc3339("2026-12-16T11:30:00.25+02:00").unwrap();
        assert_eq!(t, 1_797_413_400.25);
        for secs in [0.0, 951_782_400.0, 1_797_413_400.0, 4_102_444_799.0] {
            assert_eq!(parse_rfc3339(&format_rfc3339(secs)), Ok(secs));
        }
    }

    #[test]
    fn refusals() {
        for bad in [
            "",
            "2026-12-16",
            "2026-13-01T00:00:00Z",
            "2026-02-29T00:00:00Z",
            "2026-12-16T24:00:00Z",
            "2026-12-16T09:30:00",
            "2026-12-16T09:30:00+2:00",
            "2026-12-16T09:30:00.Z",
            "１９７０-01-01T00:00:00Z",
        ] {
            assert!(parse_rfc3339(bad).is_err(), "{bad}");
        }
    }
}
