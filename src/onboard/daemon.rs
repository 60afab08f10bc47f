//! `paroll daemon`: the onboard guidance of NR 667 Sec 1 [4.3] as a service.
//!
//! Heading and speed arrive as NMEA 0183 ([`super::sources`], [`super::nmea`]); the sea state,
//! the loading condition, the anti-rolling device state, forecasts and acknowledgements as MQTT
//! messages ([`crate::guidance::messages`]). The device state picks the database's set of polar
//! plots (Sec 1 [1.2.1] PaRoll2); unknown, it is the worst of the sets that may apply
//! ([`crate::guidance::devices`]). On every accepted input the guidance is evaluated from the
//! memory-mapped database ([`crate::guidance::evaluate`], Sec 1 [4.3.2]–[4.3.3]), the forecast
//! looked ahead (Sec 1 [4.3.4]) and the alerts updated ([`crate::guidance::alerts`],
//! Sec 1 [4.3.1]); a changed alert is published at once, the status at a fixed rate and on
//! every change. A refused input is counted and logged and changes nothing.
//!
//! [`run`] takes its shutdown and reload signals as arguments: the binary wires them to SIGTERM,
//! SIGINT and SIGHUP; tests drive them directly. On shutdown the final status and alerts are
//! published (and `online` set to `false`) before the connection is closed.

use super::config::{DaemonConfig, PeriodKind, Topics};
use super::mqtt::{self, MqttEvent};
use super::nmea::{self, NavState, NmeaCounters, ParseOptions};
use super::sources::{self, RawLine};
use crate::database::Database;
use crate::database::DeviceStateAxis;
use crate::guidance::alerts::{Alert, Inputs, Monitor};
use crate::guidance::devices::{self, DevicesInput};
use crate::guidance::forecast::{Outlook, look_ahead};
use crate::guidance::messages::{
    self, AckMessage, Aged, DatabaseInfo, DevicesMessage, ForecastInput, ForecastMessage, InputFix,
    InputsStatus, LoadingInput, LoadingMessage, SeaStateInput, SeaStateMessage, Status,
};
use crate::guidance::{Guidance, GuidanceOptions, SeaState, Situation, evaluate};
use rumqttc::{AsyncClient, QoS};
use std::collections::BTreeMap;
use std::path::Path;
use std::time::{Duration, Instant, SystemTime};
use tokio::sync::{mpsc, watch};

/// Why the daemon could not start.
#[derive(Debug, thiserror::Error)]
pub enum DaemonError {
    /// The MQTT options cannot be built (credentials, TLS files).
    #[error(transparent)]
    Mqtt(#[from] mqtt::MqttError),
    /// The NMEA alert socket cannot be opened.
    #[error("NMEA alert output: {0}")]
    AlertSocket(std::io::Error),
    /// A value of the configuration the daemon cannot use.
    #[error("{0}")]
    Config(String),
}

/// The signals of [`run`].
#[derive(Debug)]
pub struct Control {
    /// Becomes `true` to stop the daemon (SIGTERM, SIGINT).
    pub shutdown: watch::Receiver<bool>,
    /// A message reloads the database (SIGHUP).
    pub reload: mpsc::Receiver<()>,
}

/// What identifies a version of the database file.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
struct FileId {
    len: u64,
    modified: Option<SystemTime>,
    #[cfg(unix)]
    ino: u64,
}

fn file_id(p: &Path) -> Option<FileId> {
    let m = std::fs::metadata(p).ok()?;
    Some(FileId {
        len: m.len(),
        modified: m.modified().ok(),
        #[cfg(unix)]
        ino: std::os::unix::fs::MetadataExt::ino(&m),
    })
}

/// The database in use.
struct LoadedDb {
    db: Database,
    info: DatabaseInfo,
    notation: usize,
    conditions: Vec<(String, f64)>,
    /// The device states (Sec 1 [1.2.1]), one set of polar plots each.
    device_states: Vec<DeviceStateAxis>,
}

/// The latest Signal K wave values (value, when received).
#[derive(Debug, Default, Clone, Copy)]
struct SignalKParts {
    hs_m: Option<(f64, Instant)>,
    period_s: Option<(f64, Instant)>,
    direction_rad: Option<(f64, Instant)>,
}

/// Everything the daemon knows.
struct State {
    cfg: DaemonConfig,
    opts: GuidanceOptions,
    topics: Topics,
    started: Instant,
    db: Option<LoadedDb>,
    db_error: Option<String>,
    reload_refused: Option<String>,
    nav: NavState,
    parse_opts: ParseOptions,
    nmea_counters: NmeaCounters,
    mqtt_counters: BTreeMap<String, u64>,
    sea: Option<(SeaStateInput, Instant, f64)>,
    signalk: SignalKParts,
    loading: Option<(LoadingInput, Instant)>,
    /// The anti-rolling devices as last reported, or why the last report was refused (a
    /// refused report makes the state unknown: the devices may have changed).
    devices: Result<(DevicesInput, Instant), String>,
    /// Why the guidance is not from one reported device state ([`devices::resolve`]).
    devices_caution: Option<String>,
    forecast: Option<ForecastInput>,
    monitor: Monitor,
    guidance: Option<Guidance>,
    guidance_unavailable: Option<String>,
    outlook: Option<Outlook>,
    status_signature: String,
    last_status: Option<Instant>,
    /// Alerts changed outside [`State::evaluate`] (acknowledgements), to publish.
    pending_alerts: Vec<Alert>,
    /// The version of the database file last looked at (loaded or refused).
    seen_id: Option<FileId>,
}

fn count(c: &mut BTreeMap<String, u64>, key: String) {
    *c.entry(key).or_insert(0) += 1;
}

/// Opens and checks the database of `cfg` (the ship file's hash when given).
fn open_db(cfg: &DaemonConfig) -> Result<LoadedDb, String> {
    let path = &cfg.database.path;
    let db = match &cfg.database.ship {
        Some(ship) => {
            let bytes = std::fs::read(ship).map_err(|e| format!("{}: {e}", ship.display()))?;
            let sha = crate::database::sha256_hex(&bytes);
            Database::open_for_ship(path, &sha)
        }
        None => Database::open(path),
    }
    .map_err(|e| e.to_string())?;
    let h = db.header();
    if h.shard.is_some() {
        return Err(format!(
            "{} is one shard of a cluster build: merge the shards with paroll merge-db",
            path.display()
        ));
    }
    let notation = match &cfg.guidance.notation {
        None => 0,
        Some(n) => h
            .criteria
            .iter()
            .position(|c| &c.notation == n)
            .ok_or_else(|| {
                format!(
                    "the database has no notation {n:?} (it has: {})",
                    h.criteria
                        .iter()
                        .map(|c| c.notation.as_str())
                        .collect::<Vec<_>>()
                        .join(", ")
                )
            })?,
    };
    let info = DatabaseInfo {
        path: path.display().to_string(),
        ship: h.ship.name.clone(),
        ship_sha256: h.ship.file_sha256.clone(),
        created: h.created.clone(),
        notation: h.criteria[notation].notation.clone(),
    };
    let conditions = h
        .axes
        .conditions
        .iter()
        .map(|c| (c.name.clone(), c.gm_m))
        .collect();
    let device_states = h.axes.device_states.clone();
    Ok(LoadedDb {
        db,
        info,
        notation,
        conditions,
        device_states,
    })
}

impl State {
    fn new(cfg: DaemonConfig) -> State {
        let opts = cfg.guidance.options();
        let topics = Topics::new(&cfg.mqtt.prefix);
        let parse_opts = ParseOptions {
            variation_deg: cfg.nmea.variation_deg,
            ..ParseOptions::default()
        };
        let nav = NavState::new(cfg.nmea.policy.clone()).unwrap_or_else(|_| {
            // The policy was validated with the configuration.
            NavState::new(nmea::NavPolicy::default()).expect("default policy is valid")
        });
        let monitor = Monitor::new(cfg.alerts);
        let no_devices = format!("no device state received on {}", topics.devices);
        let mut s = State {
            opts,
            topics,
            started: Instant::now(),
            db: None,
            db_error: None,
            reload_refused: None,
            nav,
            parse_opts,
            nmea_counters: NmeaCounters::default(),
            mqtt_counters: BTreeMap::new(),
            sea: None,
            signalk: SignalKParts::default(),
            loading: None,
            devices: Err(no_devices),
            devices_caution: None,
            forecast: None,
            monitor,
            guidance: None,
            guidance_unavailable: None,
            outlook: None,
            status_signature: String::new(),
            last_status: None,
            pending_alerts: Vec::new(),
            seen_id: None,
            cfg,
        };
        s.seen_id = file_id(&s.cfg.database.path);
        match open_db(&s.cfg) {
            Ok(db) => {
                tracing::info!(path = %s.cfg.database.path.display(), ship = %db.info.ship, "database loaded");
                s.opts.notation = db.notation;
                s.db = Some(db);
            }
            Err(e) => {
                tracing::error!(error = %e, "database unusable");
                s.db_error = Some(e);
            }
        }
        s.initial_loading();
        s.initial_devices();
        s
    }

    /// The device state of `[devices] initial_state` until a report arrives.
    fn initial_devices(&mut self) {
        if self.devices.is_ok() {
            return;
        }
        let Some(name) = self.cfg.devices.initial_state.clone() else {
            return;
        };
        let msg = DevicesMessage {
            state: Some(name),
            tank: None,
            tank_level_m: None,
            fins: None,
            source: Some("config".into()),
        };
        match msg.check(&self.device_state_names()) {
            Ok(d) => self.devices = Ok((d, Instant::now())),
            Err(e) => tracing::warn!(error = %e, "initial device state not usable"),
        }
    }

    /// The names of the database's device states (none without a database).
    fn device_state_names(&self) -> Vec<String> {
        self.db.as_ref().map_or_else(Vec::new, |d| {
            d.device_states.iter().map(|s| s.name.clone()).collect()
        })
    }

    /// The loading of `[inputs]` until one arrives.
    fn initial_loading(&mut self) {
        if self.loading.is_some() {
            return;
        }
        let i = &self.cfg.inputs;
        let msg = LoadingMessage {
            gm_m: i.initial_gm_m,
            condition: i.initial_condition.clone(),
            source: Some("config".into()),
        };
        if msg.gm_m.is_none() && msg.condition.is_none() {
            return;
        }
        let conds = self.db.as_ref().map_or(&[][..], |d| &d.conditions[..]);
        match msg.check(conds) {
            Ok(l) => self.loading = Some((l, Instant::now())),
            Err(e) => tracing::warn!(error = %e, "initial loading condition not usable"),
        }
    }

    /// (Re)loads the database; a refused file leaves the old one in use.
    fn reload_db(&mut self, why: &str) {
        match open_db(&self.cfg) {
            Ok(db) => {
                tracing::info!(reason = why, path = %self.cfg.database.path.display(), "database reloaded");
                self.opts.notation = db.notation;
                self.db = Some(db);
                self.db_error = None;
                self.reload_refused = None;
                // A condition given by name keeps its GM from the new file.
                if let Some((l, t)) = &self.loading
                    && let Some(name) = &l.condition
                {
                    let conds = &self.db.as_ref().map_or(&[][..], |d| &d.conditions[..]);
                    if let Some((_, gm)) = conds.iter().find(|(n, _)| n == name) {
                        let mut l = l.clone();
                        l.gm_m = *gm;
                        self.loading = Some((l, *t));
                    }
                }
                self.initial_loading();
                self.initial_devices();
            }
            Err(e) => {
                tracing::error!(reason = why, error = %e, "new database refused");
                if self.db.is_some() {
                    self.reload_refused = Some(e);
                } else {
                    self.db_error = Some(e);
                }
            }
        }
    }

    /// Reloads the file when it changed since it was last looked at (a refused version is
    /// tried again only when it changes again).
    fn poll_db_file(&mut self) {
        let now = file_id(&self.cfg.database.path);
        if now.is_some() && now != self.seen_id {
            self.seen_id = now;
            self.reload_db("file changed");
        }
    }

    fn sea_state_reason(&self, now_unix: f64) -> Result<(), String> {
        let max = self.cfg.inputs.sea_state_max_age_s;
        match &self.sea {
            None => Err("no sea state received".into()),
            Some((s, _, received_unix)) => {
                let age = now_unix - s.valid_unix_s.unwrap_or(*received_unix);
                if age > max {
                    Err(format!("sea state is {:.0} s old (limit {max:.0} s)", age))
                } else {
                    Ok(())
                }
            }
        }
    }

    fn loading_reason(&self, now: Instant) -> Result<(), String> {
        match (&self.loading, self.cfg.inputs.loading_max_age_s) {
            (None, _) => Err("no loading condition received".into()),
            (Some((_, t)), Some(max)) if now.duration_since(*t).as_secs_f64() > max => {
                Err(format!("loading condition older than {max:.0} s"))
            }
            _ => Ok(()),
        }
    }

    /// The device report in use, or why there is none (missing, refused, stale).
    fn devices_report(&self, now: Instant) -> Result<&DevicesInput, String> {
        match (&self.devices, self.cfg.devices.max_age_s) {
            (Err(why), _) => Err(why.clone()),
            (Ok((_, t)), Some(max)) if now.duration_since(*t).as_secs_f64() > max => Err(format!(
                "the device report is {:.0} s old (limit {max:.0} s)",
                now.duration_since(*t).as_secs_f64()
            )),
            (Ok((d, _)), _) => Ok(d),
        }
    }

    /// Re-evaluates the guidance and the alerts; returns the alerts that changed.
    fn evaluate(&mut self, now: Instant, now_unix: f64) -> Vec<Alert> {
        let heading = self.nav.heading(now);
        let speed = self.nav.speed(now);
        let stale_s = self.cfg.nmea.policy.stale_after_s;
        let heading_r: Result<(), String> = heading.map(|_| ()).ok_or_else(|| {
            format!(
                "no heading for {stale_s:.0} s (sources {:?})",
                self.cfg.nmea.policy.heading_sources
            )
        });
        let speed_r: Result<(), String> = speed
            .map(|_| ())
            .ok_or_else(|| format!("no speed for {stale_s:.0} s"));
        let sea_r = self.sea_state_reason(now_unix);
        let loading_r = self.loading_reason(now);
        let db_r: Result<(), String> = match (&self.db, &self.db_error) {
            (Some(_), _) => Ok(()),
            (None, Some(e)) => Err(e.clone()),
            (None, None) => Err("no database".into()),
        };
        let mut unavailable = None;
        self.guidance = None;
        self.outlook = None;
        if let (Some(h), Some(v), Ok(()), Ok(()), Some(db)) =
            (heading, speed, &sea_r, &loading_r, &self.db)
        {
            let sea = self.sea.as_ref().map(|s| s.0.sea);
            let loading = self.loading.as_ref().map(|l| &l.0);
            // Sec 1 [1.2.1]: the device states the guidance reads.
            let report = self.devices_report(now);
            let resolution = devices::resolve(
                &db.device_states,
                report.as_ref().map_err(String::as_str).copied(),
                self.cfg.devices.tank_level_tolerance_m,
            );
            self.opts.devices = resolution.selection;
            self.devices_caution = resolution.caution;
            if let (Some(sea), Some(l)) = (sea, loading) {
                let s = Situation {
                    course_true_deg: h.value,
                    speed_kn: v.value,
                    sea,
                    gm_m: l.gm_m,
                    // A condition by name is on the database's axis; a number is the loading
                    // computer's, with the tank's free surface as configured.
                    gm_includes_tank_free_surface: l.condition.is_none()
                        && self.cfg.devices.loading_gm_includes_tank_free_surface,
                };
                match evaluate(&db.db, &s, &self.opts) {
                    Ok(g) => {
                        if let Some(f) = &self.forecast {
                            self.outlook =
                                Some(look_ahead(&db.db, &f.points, &s, now_unix, &self.opts));
                        }
                        self.guidance = Some(g);
                    }
                    Err(e) => unavailable = Some(format!("guidance refused: {e}")),
                }
            }
        } else {
            let reasons: Vec<String> = [&heading_r, &speed_r, &sea_r, &loading_r, &db_r]
                .iter()
                .filter_map(|r| r.as_ref().err().cloned())
                .collect();
            unavailable = Some(reasons.join("; "));
        }
        self.guidance_unavailable = unavailable;
        // During the start-up grace a missing input raises no caution yet.
        let grace =
            now.duration_since(self.started).as_secs_f64() < self.cfg.inputs.startup_grace_s;
        let g = |r: &Result<(), String>| -> Result<(), String> {
            if grace { Ok(()) } else { r.clone() }
        };
        let (hr, vr, sr, lr) = (g(&heading_r), g(&speed_r), g(&sea_r), g(&loading_r));
        let inputs = Inputs {
            guidance: self.guidance.as_ref(),
            outlook: self.outlook.as_ref(),
            heading: hr.as_ref().map(|_| ()).map_err(String::as_str),
            speed: vr.as_ref().map(|_| ()).map_err(String::as_str),
            sea_state: sr.as_ref().map(|_| ()).map_err(String::as_str),
            loading: lr.as_ref().map(|_| ()).map_err(String::as_str),
            database: db_r.as_ref().map(|_| ()).map_err(String::as_str),
            reload_refused: self.reload_refused.as_deref(),
            devices: if grace || self.db.is_none() {
                None
            } else {
                self.devices_caution.as_deref()
            },
        };
        self.monitor.update(now_unix, &inputs)
    }

    /// One NMEA line: parsed, counted; true when it changed the navigation state.
    fn nmea_line(&mut self, line: &RawLine) -> bool {
        let r = nmea::parse_line_with(&line.bytes, &self.parse_opts);
        self.nmea_counters.record(&r);
        match r {
            Ok(reading) => {
                self.nav.update(&reading, line.received);
                true
            }
            Err(e) => {
                tracing::debug!(source = %line.source, error = %e, "NMEA line refused");
                false
            }
        }
    }

    /// One MQTT message; true when it changed an input.
    fn mqtt_message(&mut self, topic: &str, payload: &[u8], now_unix: f64) -> bool {
        let t = &self.topics;
        let now = Instant::now();
        let (name, result): (&str, Result<(), messages::MessageError>) = if topic == t.sea_state {
            let r = messages::parse::<SeaStateMessage>(payload).and_then(|m| m.check());
            (
                "sea_state",
                r.and_then(|s| self.accept_sea_state(s, now, now_unix)),
            )
        } else if topic == t.loading {
            let conds = self.db.as_ref().map_or(&[][..], |d| &d.conditions[..]);
            let r = messages::parse::<LoadingMessage>(payload).and_then(|m| m.check(conds));
            (
                "loading",
                r.map(|l| {
                    tracing::info!(gm_m = l.gm_m, condition = ?l.condition, source = %l.source, "loading condition");
                    self.loading = Some((l, now));
                }),
            )
        } else if topic == t.devices {
            let names = self.device_state_names();
            let r = messages::parse::<DevicesMessage>(payload).and_then(|m| m.check(&names));
            let r = match r {
                Ok(d) => {
                    tracing::info!(report = %d.describe(), source = %d.source, "anti-rolling devices");
                    self.devices = Ok((d, now));
                    Ok(())
                }
                Err(e) => {
                    // The devices may have changed to what the report could not say.
                    self.devices = Err(format!("the last device report was refused ({e})"));
                    Err(e)
                }
            };
            ("devices", r)
        } else if topic == t.forecast {
            let r = messages::parse::<ForecastMessage>(payload).and_then(|m| m.check());
            (
                "forecast",
                r.map(|f| {
                    tracing::info!(points = f.points.len(), source = %f.source, "forecast");
                    self.forecast = Some(f);
                }),
            )
        } else if topic == t.ack {
            let r = messages::parse::<AckMessage>(payload).and_then(|m| {
                self.monitor
                    .book
                    .acknowledge(&m.alert, m.instance, &m.by(), now_unix)
                    .map(|a| {
                        tracing::info!(alert = %a.name, by = %m.by(), "alert acknowledged");
                        self.pending_alerts.push(a);
                    })
                    .map_err(|e| messages::MessageError::Invalid(e.to_string()))
            });
            ("ack", r)
        } else if let Some(sk) = self.cfg.mqtt.signalk.clone() {
            let which = if topic == sk.significant_height {
                0
            } else if topic == sk.period {
                1
            } else if topic == sk.direction_true {
                2
            } else {
                count(&mut self.mqtt_counters, "unknown_topic".into());
                return false;
            };
            let r = messages::parse_signalk_value(payload).and_then(|v| {
                let (range, key) = match which {
                    0 => (crate::ranges::HS_OR_CALM_M, "significantHeight"),
                    1 => (
                        if sk.period_kind == PeriodKind::Tz {
                            crate::ranges::TZ_S
                        } else {
                            crate::ranges::TP_S
                        },
                        "period",
                    ),
                    _ => (
                        crate::ranges::Range {
                            quantity: "wave direction",
                            unit: "rad",
                            min: 0.0,
                            max: std::f64::consts::TAU,
                            min_inclusive: true,
                            max_inclusive: true,
                        },
                        "directionTrue",
                    ),
                };
                let v = range.check(key, v)?;
                let slot = Some((v, now));
                match which {
                    0 => self.signalk.hs_m = slot,
                    1 => self.signalk.period_s = slot,
                    _ => self.signalk.direction_rad = slot,
                }
                self.signalk_sea_state(now, now_unix, sk.period_kind)
            });
            ("signalk", r)
        } else {
            count(&mut self.mqtt_counters, "unknown_topic".into());
            return false;
        };
        match result {
            Ok(()) => {
                count(&mut self.mqtt_counters, format!("{name}.accepted"));
                true
            }
            Err(e) => {
                tracing::warn!(topic, error = %e, "MQTT message refused");
                count(&mut self.mqtt_counters, format!("{name}.{}", e.kind()));
                false
            }
        }
    }

    fn accept_sea_state(
        &mut self,
        s: SeaStateInput,
        now: Instant,
        now_unix: f64,
    ) -> Result<(), messages::MessageError> {
        if let Some(v) = s.valid_unix_s
            && v > now_unix + 1800.0
        {
            return Err(messages::MessageError::Invalid(format!(
                "valid_time {} is more than 30 min ahead: send a forecast on the forecast topic",
                crate::utc::format_rfc3339(v)
            )));
        }
        tracing::info!(hs_m = s.sea.hs_m, tz_s = s.sea.tz_s, from_deg = s.sea.wave_from_true_deg, source = %s.source, "sea state");
        self.sea = Some((s, now, now_unix));
        Ok(())
    }

    /// Assembles a sea state from the three Signal K values once all are known and recent.
    fn signalk_sea_state(
        &mut self,
        now: Instant,
        now_unix: f64,
        kind: PeriodKind,
    ) -> Result<(), messages::MessageError> {
        let k = self.signalk;
        let max = Duration::from_secs_f64(self.cfg.nmea.policy.stale_after_s.max(60.0));
        let fresh = |x: Option<(f64, Instant)>| x.filter(|(_, t)| now.duration_since(*t) <= max);
        if let (Some((hs, _)), Some((p, _)), Some((d, _))) =
            (fresh(k.hs_m), fresh(k.period_s), fresh(k.direction_rad))
        {
            let tz = match kind {
                PeriodKind::Tz => p,
                PeriodKind::Tp => p / crate::waves::PM_TP_OVER_TZ,
            };
            let s = SeaStateInput {
                sea: SeaState {
                    hs_m: hs,
                    tz_s: tz,
                    wave_from_true_deg: d.to_degrees().rem_euclid(360.0),
                },
                valid_unix_s: None,
                source: "signalk".into(),
            };
            self.sea = Some((s, now, now_unix));
        }
        Ok(())
    }

    fn status(&self, now: Instant, now_unix: f64) -> Status {
        let fix = |f: Option<nmea::Fix>| {
            f.map(|f| InputFix {
                value: f.value,
                source: format!("{}{}", f.talker, f.source),
                age_s: f.age_s,
            })
        };
        let inputs = InputsStatus {
            heading: fix(self.nav.heading(now)),
            speed: fix(self.nav.speed(now)),
            course_over_ground: fix(self.nav.course_over_ground(now)),
            sea_state: self.sea.as_ref().map(|(s, _, received)| Aged {
                value: s.clone(),
                age_s: now_unix - s.valid_unix_s.unwrap_or(*received),
            }),
            loading: self.loading.as_ref().map(|(l, t)| Aged {
                value: l.clone(),
                age_s: now.duration_since(*t).as_secs_f64(),
            }),
            forecast_source: self.forecast.as_ref().map(|f| f.source.clone()),
            devices: self.devices.as_ref().ok().map(|(d, t)| Aged {
                value: d.clone(),
                age_s: now.duration_since(*t).as_secs_f64(),
            }),
        };
        Status {
            schema: messages::STATUS_SCHEMA.into(),
            time: crate::utc::format_rfc3339(now_unix),
            version: env!("CARGO_PKG_VERSION").into(),
            database: self.db.as_ref().map(|d| d.info.clone()),
            inputs,
            guidance: self.guidance.clone(),
            guidance_unavailable: self.guidance_unavailable.clone(),
            forecast: self.outlook.clone(),
            alerts: self.monitor.book.pending(),
            counters: serde_json::json!({
                "nmea": self.nmea_counters,
                "mqtt": self.mqtt_counters,
            }),
        }
    }

    /// What makes a status different from the last one (not the time and the ages).
    fn signature(&self) -> String {
        serde_json::json!({
            "g": self.guidance.as_ref().map(|g| (&g.cell, &g.plot, &g.margins, &g.alternatives, &g.device_states)),
            "u": self.guidance_unavailable,
            "a": self.monitor.book.pending().iter().map(|a| (a.id, a.state, a.revision)).collect::<Vec<_>>(),
            "f": self.outlook.as_ref().map(|o| o.first_forbidden),
            "d": self.db.as_ref().map(|d| &d.info.created),
        })
        .to_string()
    }
}

/// The daemon's MQTT side: the client and the NMEA alert socket.
struct Out {
    client: AsyncClient,
    topics: Topics,
    udp: Option<(tokio::net::UdpSocket, super::config::NmeaAlertsConfig)>,
    dropped: u64,
}

impl Out {
    fn publish(&mut self, topic: &str, retain: bool, payload: Vec<u8>) {
        if let Err(e) = self
            .client
            .try_publish(topic, QoS::AtLeastOnce, retain, payload)
        {
            self.dropped += 1;
            tracing::warn!(topic, error = %e, "MQTT publication dropped (broker unreachable?)");
        }
    }

    fn alert(&mut self, a: &Alert, seq: &mut u8) {
        match serde_json::to_vec(a) {
            Ok(j) => {
                let t = format!("{}/{}", self.topics.alerts, a.name);
                self.publish(&t, true, j);
            }
            Err(e) => tracing::error!(error = %e, "alert not serialisable"),
        }
        if let Some((sock, cfg)) = &self.udp {
            let fields = fields_of(a);
            let talker =
                nmea::Talker::new(&cfg.talker).unwrap_or(nmea::Talker::new("II").expect("II"));
            let mut lines = super::alert_sentences::alf(talker, *seq, &fields).unwrap_or_default();
            if cfg.alr
                && let Ok(l) = super::alert_sentences::alr(talker, &fields)
            {
                lines.push(l);
            }
            *seq = (*seq + 1) % 10;
            let datagram: String = lines.concat();
            if let Err(e) = sock.try_send_to(datagram.as_bytes(), cfg.target) {
                tracing::debug!(error = %e, "NMEA alert datagram not sent");
            }
        }
    }

    fn alc(&mut self, alerts: &[Alert], seq: &mut u8) {
        if let Some((sock, cfg)) = &self.udp {
            let fields: Vec<_> = alerts.iter().map(fields_of).collect();
            let talker =
                nmea::Talker::new(&cfg.talker).unwrap_or(nmea::Talker::new("II").expect("II"));
            let lines = super::alert_sentences::alc(talker, *seq, &fields).unwrap_or_default();
            *seq = (*seq + 1) % 10;
            let _ = sock.try_send_to(lines.concat().as_bytes(), cfg.target);
        }
    }
}

/// Runs the daemon until `control.shutdown` becomes true. Starts even when the database or the
/// broker is not reachable yet (a system caution says so, the broker is retried with a
/// backoff); refuses only a configuration it cannot use at all.
pub async fn run(cfg: DaemonConfig, mut control: Control) -> Result<(), DaemonError> {
    cfg.check().map_err(DaemonError::Config)?;
    let topics = Topics::new(&cfg.mqtt.prefix);
    let (client, eventloop) = mqtt::connect(
        &cfg.mqtt,
        &cfg.mqtt.client_id,
        Some((&topics.online, "false")),
    )?;
    let udp = match &cfg.nmea_alerts {
        Some(a) => {
            let bind = if a.target.is_ipv4() {
                "0.0.0.0:0"
            } else {
                "[::]:0"
            };
            let s = tokio::net::UdpSocket::bind(bind)
                .await
                .map_err(DaemonError::AlertSocket)?;
            Some((s, a.clone()))
        }
        None => None,
    };
    let (mqtt_tx, mut mqtt_rx) = mpsc::channel::<MqttEvent>(1024);
    let mqtt_task = tokio::spawn(mqtt::drive(eventloop, mqtt_tx));

    // NMEA sources.
    let (nmea_tx, mut nmea_rx) = mpsc::channel::<RawLine>(4096);
    let (src_stop_tx, src_stop_rx) = watch::channel(false);
    // The sources run on their own I/O thread (a current-thread runtime): reading sockets and
    // ttys never competes with the guidance, and their futures need not be `Send`.
    let specs: Vec<(String, sources::NmeaSource)> = cfg
        .nmea
        .sources
        .iter()
        .map(|s| (s.name.clone(), s.source.clone()))
        .collect();
    let nmea_thread = if specs.is_empty() {
        None
    } else {
        let (tx, stop) = (nmea_tx.clone(), src_stop_rx.clone());
        let rt = tokio::runtime::Builder::new_current_thread()
            .enable_all()
            .build()
            .map_err(|e| DaemonError::Config(format!("NMEA input runtime: {e}")))?;
        let thread = std::thread::Builder::new()
            .name("nmea-input".into())
            .spawn(move || {
                let local = tokio::task::LocalSet::new();
                local.block_on(&rt, async move {
                    let mut tasks = Vec::new();
                    for (name, src) in specs {
                        let (tx, stop) = (tx.clone(), stop.clone());
                        tasks.push(tokio::task::spawn_local(async move {
                            if let Err(e) = sources::run_source(src, name.clone(), tx, stop).await {
                                tracing::error!(source = %name, error = %e, "NMEA source stopped");
                            }
                        }));
                    }
                    for t in tasks {
                        let _ = t.await;
                    }
                });
            })
            .map_err(|e| DaemonError::Config(format!("NMEA input thread: {e}")))?;
        Some(thread)
    };
    drop(nmea_tx);

    let watch_every = Duration::from_secs_f64(cfg.database.watch_interval_s);
    let status_every = Duration::from_secs_f64(cfg.status.interval_s);
    let alc_every = Duration::from_secs_f64(
        cfg.nmea_alerts
            .as_ref()
            .map_or(3600.0, |a| a.alc_interval_s),
    );
    let mut st = State::new(cfg);
    let mut out = Out {
        client,
        topics: st.topics.clone(),
        udp,
        dropped: 0,
    };
    let mut tick = tokio::time::interval(Duration::from_millis(250));
    tick.set_missed_tick_behavior(tokio::time::MissedTickBehavior::Skip);
    let mut watch_tick = tokio::time::interval(watch_every);
    watch_tick.set_missed_tick_behavior(tokio::time::MissedTickBehavior::Skip);
    let mut alc_tick = tokio::time::interval(alc_every);
    let mut nmea_open = true;
    let mut seq = 0u8;
    tracing::info!(broker = %format!("{}:{}", st.cfg.mqtt.host, st.cfg.mqtt.port), prefix = %st.cfg.mqtt.prefix, "daemon started");

    loop {
        let mut changed_input = false;
        let mut force_status = false;
        tokio::select! {
            r = control.shutdown.changed() => {
                if r.is_err() || *control.shutdown.borrow() {
                    break;
                }
            }
            Some(()) = control.reload.recv() => {
                st.seen_id = file_id(&st.cfg.database.path);
                st.reload_db("reload requested (SIGHUP)");
                changed_input = true;
            }
            line = nmea_rx.recv(), if nmea_open => match line {
                Some(l) => {
                    changed_input = st.nmea_line(&l);
                    // Drain what else has arrived, evaluating once.
                    while let Ok(l) = nmea_rx.try_recv() {
                        changed_input |= st.nmea_line(&l);
                    }
                }
                None => nmea_open = false,
            },
            ev = mqtt_rx.recv() => match ev {
                Some(MqttEvent::Connected) => {
                    let t = &st.topics;
                    for topic in [&t.sea_state, &t.loading, &t.forecast, &t.ack, &t.devices] {
                        let _ = out.client.try_subscribe(topic.clone(), QoS::AtLeastOnce);
                    }
                    if let Some(sk) = &st.cfg.mqtt.signalk {
                        for topic in [&sk.significant_height, &sk.period, &sk.direction_true] {
                            let _ = out.client.try_subscribe(topic.clone(), QoS::AtLeastOnce);
                        }
                    }
                    let online = st.topics.online.clone();
                    out.publish(&online, true, b"true".to_vec());
                    // Re-publish every alert's state and the status (a restarted broker has
                    // lost the retained ones).
                    for a in st.monitor.book.all().cloned().collect::<Vec<_>>() {
                        out.alert(&a, &mut seq);
                    }
                    force_status = true;
                }
                Some(MqttEvent::Disconnected(_)) => {}
                Some(MqttEvent::Message { topic, payload }) => {
                    changed_input = st.mqtt_message(&topic, &payload, crate::utc::now_unix_s());
                }
                None => break,
            },
            _ = tick.tick() => { changed_input = true; }
            _ = watch_tick.tick() => { st.poll_db_file(); }
            _ = alc_tick.tick() => {
                let pending = st.monitor.book.pending();
                out.alc(&pending, &mut seq);
            }
        }
        let now = Instant::now();
        let now_unix = crate::utc::now_unix_s();
        let mut alerts = std::mem::take(&mut st.pending_alerts);
        if changed_input {
            alerts.extend(st.evaluate(now, now_unix));
        }
        for a in &alerts {
            tracing::info!(alert = %a.name, state = ?a.state, text = %a.text, "alert");
            out.alert(a, &mut seq);
        }
        let sig = st.signature();
        let due = st
            .last_status
            .is_none_or(|t| now.duration_since(t) >= status_every);
        if force_status || due || sig != st.status_signature {
            publish_status(&mut st, &mut out, now, now_unix);
            st.status_signature = sig;
        }
    }

    // Shutdown: stop the sources, publish the final state, close the connection.
    tracing::info!("daemon stopping");
    let _ = src_stop_tx.send(true);
    let now = Instant::now();
    let now_unix = crate::utc::now_unix_s();
    let alerts = st.evaluate(now, now_unix);
    for a in &alerts {
        out.alert(a, &mut seq);
    }
    publish_status(&mut st, &mut out, now, now_unix);
    let online = st.topics.online.clone();
    out.publish(&online, true, b"false".to_vec());
    let _ = out.client.try_disconnect();
    if tokio::time::timeout(Duration::from_secs(3), mqtt_task)
        .await
        .is_err()
    {
        tracing::warn!("MQTT connection did not close within 3 s");
    }
    drop(nmea_rx);
    if let Some(t) = nmea_thread {
        // The sources return on the stop signal; the thread is not waited for longer than 2 s.
        let waited = tokio::task::spawn_blocking(move || t.join());
        if tokio::time::timeout(Duration::from_secs(2), waited)
            .await
            .is_err()
        {
            tracing::warn!("NMEA input did not stop within 2 s");
        }
    }
    tracing::info!("daemon stopped");
    Ok(())
}

/// An alert as the IEC 61162-1 alert sentences carry it.
fn fields_of(a: &Alert) -> super::alert_sentences::AlertSentenceFields {
    use super::alert_sentences::{AlertCategory, AlertPriority, AlertState as S};
    use crate::guidance::alerts::{AlertState, Priority};
    let time = crate::utc::parse_rfc3339(&a.changed_time).ok().map(|t| {
        let sod = t.rem_euclid(86_400.0);
        nmea::UtcTime {
            hour: (sod / 3600.0) as u8,
            minute: (sod / 60.0 % 60.0) as u8,
            second: sod % 60.0,
        }
    });
    super::alert_sentences::AlertSentenceFields {
        time,
        category: AlertCategory::B,
        priority: match a.priority {
            Priority::Warning => AlertPriority::Warning,
            Priority::Caution => AlertPriority::Caution,
        },
        state: match a.state {
            AlertState::ActiveUnacknowledged => S::ActiveUnacknowledged,
            AlertState::ActiveAcknowledged => S::ActiveAcknowledged,
            AlertState::RectifiedUnacknowledged => S::RectifiedUnacknowledged,
            AlertState::Cleared => S::Normal,
        },
        manufacturer: None,
        identifier: a.id,
        instance: Some(a.instance),
        revision: (a.revision % 99 + 1) as u8,
        escalation: 0,
        text: a.name.clone(),
        description: a.text.clone(),
    }
}

fn publish_status(st: &mut State, out: &mut Out, now: Instant, now_unix: f64) {
    let mut s = st.status(now, now_unix);
    if let Some(m) = s.counters.get_mut("mqtt").and_then(|m| m.as_object_mut()) {
        m.insert("publications_dropped".into(), out.dropped.into());
    }
    match serde_json::to_vec(&s) {
        Ok(j) => {
            let topic = st.topics.status.clone();
            out.publish(&topic, true, j);
        }
        Err(e) => tracing::error!(error = %e, "status not serialisable"),
    }
    st.last_status = Some(now);
}
