//! Property tests of the daemon's JSON inputs (src/guidance/messages.rs, NR 667 Sec 1 [4.3.2]):
//! arbitrary bytes never panic, and whatever a sea-state, loading, forecast or acknowledgement
//! payload holds, what is accepted is inside the shared ranges of src/ranges.rs, so nothing
//! absurd reaches the guidance.

use paroll::guidance::messages::{
    AckMessage, ForecastMessage, LoadingMessage, SeaStateMessage, parse, parse_signalk_value,
};
use paroll::ranges;
use proptest::prelude::*;

/// A JSON number or a value that is not one (strings, null, huge, negative, NaN text).
fn number() -> impl Strategy<Value = String> {
    prop_oneof![
        (-1e6f64..1e6).prop_map(|x| format!("{x}")),
        (0.0f64..40.0).prop_map(|x| format!("{x}")),
        Just("1e400".to_string()),
        Just("-0".to_string()),
        Just("NaN".to_string()),
        Just("null".to_string()),
        Just("\"5\"".to_string()),
        Just("[]".to_string()),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(3000))]

    #[test]
    fn arbitrary_bytes_never_panic(bytes in proptest::collection::vec(any::<u8>(), 0..512)) {
        let _ = parse::<SeaStateMessage>(&bytes).map(|m| m.check());
        let _ = parse::<LoadingMessage>(&bytes).map(|m| m.check(&[("C".into(), 2.0)]));
        let _ = parse::<ForecastMessage>(&bytes).map(|m| m.check());
        let _ = parse::<AckMessage>(&bytes);
        let _ = parse_signalk_value(&bytes);
    }

    #[test]
    fn accepted_sea_states_are_in_range(
        hs in number(), tz in number(), dir in number(), tp in any::<bool>(),
    ) {
        let key = if tp { "tp_s" } else { "tz_s" };
        let text = format!(r#"{{"hs_m": {hs}, "{key}": {tz}, "direction_true_deg": {dir}}}"#);
        if let Ok(s) = parse::<SeaStateMessage>(text.as_bytes()).and_then(|m| m.check()) {
            prop_assert!(ranges::HS_OR_CALM_M.contains(s.sea.hs_m), "{text}");
            prop_assert!(ranges::TZ_S.contains(s.sea.tz_s), "{text}");
            prop_assert!((0.0..360.0).contains(&s.sea.wave_from_true_deg), "{text}");
        }
    }

    #[test]
    fn accepted_forecasts_are_in_range_and_sorted(
        pts in proptest::collection::vec((0u32..200_000, number(), number(), number(), number()), 0..20),
    ) {
        let points: Vec<String> = pts
            .iter()
            .map(|(t, hs, tz, d, v)| format!(
                r#"{{"valid_time": "{}", "hs_m": {hs}, "tz_s": {tz}, "direction_true_deg": {d}, "speed_kn": {v}}}"#,
                paroll::utc::format_rfc3339(1_797_000_000.0 + f64::from(*t))
            ))
            .collect();
        let text = format!(r#"{{"points": [{}]}}"#, points.join(","));
        if let Ok(f) = parse::<ForecastMessage>(text.as_bytes()).and_then(|m| m.check()) {
            for w in f.points.windows(2) {
                prop_assert!(w[0].valid_unix_s <= w[1].valid_unix_s);
            }
            for p in &f.points {
                prop_assert!(ranges::HS_OR_CALM_M.contains(p.sea.hs_m));
                prop_assert!(ranges::TZ_S.contains(p.sea.tz_s));
                prop_assert!(p.speed_kn.is_none_or(|v| ranges::SPEED_KN.contains(v)));
            }
        }
    }

    #[test]
    fn accepted_loadings_are_in_range(gm in number()) {
        let text = format!(r#"{{"gm_m": {gm}}}"#);
        if let Ok(l) = parse::<LoadingMessage>(text.as_bytes()).and_then(|m| m.check(&[])) {
            prop_assert!(ranges::GM_M.contains(l.gm_m), "{text}");
        }
    }
}
