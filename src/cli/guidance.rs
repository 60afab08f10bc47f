//! `paroll guidance`: the master's view of the onboard guidance (NR 667 Sec 1 [4.3.1]: the
//! guidance shown in graphical form, conditions to avoid clearly marked; Sec 1 [4.3.4]: with
//! the forecast ahead).
//!
//! Three ways to run it:
//! - live (default): subscribes to the daemon's retained status (`<prefix>/status`) and shows a
//!   full-screen terminal view (ratatui, crossterm): the polar plot with the ship's point and
//!   its cell, the verdict, the plot used, margins, alternatives, forecast, alerts and the age
//!   of every input; `a` acknowledges the first unacknowledged warning (`<prefix>/in/ack`),
//!   `q` or Esc quits; the terminal is restored on exit and on panic;
//! - `--once`: the same content as plain text (no escape codes, a stable layout) from the first
//!   status received, then exits; fails when none arrives within `--timeout-s`;
//! - `--db FILE` and the situation on the command line: the guidance from the database alone
//!   (no broker), as the same text, or `--json` as the guidance document.

use super::{Output, PeriodArgs, escape, show_path};
use anyhow::{Context, bail, ensure};
use clap::Args;
use paroll::guidance::alerts::{Alert, AlertState, Priority};
use paroll::guidance::messages::{
    self, AckMessage, DatabaseInfo, InputsStatus, STATUS_SCHEMA, Status,
};
use paroll::guidance::{
    self, DeviceSelection, Guidance, GuidanceOptions, SeaState, Situation, VerdictWord,
};
use paroll::onboard::config::{MqttConfig, Topics};
use paroll::onboard::mqtt::{self, MqttEvent};
use paroll::plots::terminal::{self, CellKind, PlotSize, ShipMark};
use paroll::ranges;
use paroll::waves::WaveSide;
use std::path::PathBuf;
use std::time::{Duration, Instant};

/// `paroll guidance`.
#[derive(Debug, Args)]
pub struct GuidanceArgs {
    /// MQTT broker host.
    #[arg(long, default_value = "127.0.0.1")]
    pub host: String,
    /// MQTT broker port (`paroll daemon --demo` listens on 18830).
    #[arg(long, default_value_t = 1883)]
    pub port: u16,
    /// Topic prefix of the daemon (its `[mqtt] prefix`).
    #[arg(long, default_value = "paroll")]
    pub prefix: String,
    /// MQTT user name.
    #[arg(long)]
    pub username: Option<String>,
    /// A file holding the MQTT password (first line).
    #[arg(long = "password-file", requires = "username")]
    pub password_file: Option<PathBuf>,
    /// Print the first status received as plain text and exit.
    #[arg(long, conflicts_with = "db")]
    pub once: bool,
    /// With --once: how long to wait for a status, s.
    #[arg(long = "timeout-s", default_value_t = 10.0)]
    pub timeout_s: f64,
    /// Answer from this roll database alone (no broker), for the situation given by --hs-m,
    /// --tz-s or --tp-s, --wave-from-deg, --course-deg, --speed-kn and --gm-m.
    #[arg(long, conflicts_with_all = ["username", "password_file"])]
    pub db: Option<PathBuf>,
    /// With --db: significant wave height Hs, m.
    #[arg(long = "hs-m", requires = "db")]
    pub hs_m: Option<f64>,
    /// With --db: the wave period.
    #[command(flatten)]
    pub period: PeriodArgs,
    /// With --db: the direction the waves come from, deg true.
    #[arg(long = "wave-from-deg", requires = "db")]
    pub wave_from_deg: Option<f64>,
    /// With --db: the ship's course, deg true.
    #[arg(long = "course-deg", requires = "db")]
    pub course_deg: Option<f64>,
    /// With --db: the speed through the water, kn.
    #[arg(long = "speed-kn", requires = "db")]
    pub speed_kn: Option<f64>,
    /// With --db: the metacentric height GM of the present loading, m (on the database's GM
    /// axis: without a simulated tank's free surface, unless --gm-includes-tank-free-surface).
    #[arg(long = "gm-m", requires = "db")]
    pub gm_m: Option<f64>,
    /// With --db: --gm-m includes the free-surface correction of the simulated anti-roll tank
    /// (a loading computer's GM): each device state's loss is added back before the lookup.
    #[arg(long = "gm-includes-tank-free-surface", requires = "db")]
    pub gm_includes_tank_free_surface: bool,
    /// With --db: the anti-rolling device state, by name (`paroll db info` lists them;
    /// Sec 1 [1.2.1]); repeated: the worst of those states. Default: the database's only
    /// state, or the worst of all its states.
    #[arg(long = "device-state", requires = "db")]
    pub device_state: Vec<String>,
    /// With --db: the worst of the bracketing plots and cells instead of the nearest.
    #[arg(long, requires = "db")]
    pub conservative: bool,
    /// With --db: the lashing notation, index into the database's criteria (0-based).
    #[arg(long, default_value_t = 0, requires = "db")]
    pub notation: usize,
}

/// Runs `paroll guidance`.
pub fn run(args: &GuidanceArgs, out: &Output) -> anyhow::Result<()> {
    if let Some(db) = &args.db {
        return run_db(args, db, out);
    }
    // The situation options belong to --db: a usage error (clap's exit status 2) without it.
    let situation_given = [
        ("--hs-m", args.hs_m.is_some()),
        ("--tz-s", args.period.tz_s.is_some()),
        ("--tp-s", args.period.tp_s.is_some()),
        ("--wave-from-deg", args.wave_from_deg.is_some()),
        ("--course-deg", args.course_deg.is_some()),
        ("--speed-kn", args.speed_kn.is_some()),
        ("--gm-m", args.gm_m.is_some()),
        (
            "--gm-includes-tank-free-surface",
            args.gm_includes_tank_free_surface,
        ),
        ("--device-state", !args.device_state.is_empty()),
        ("--conservative", args.conservative),
        ("--notation", args.notation != 0),
    ];
    if let Some((opt, _)) = situation_given.iter().find(|(_, given)| *given) {
        clap::Error::raw(
            clap::error::ErrorKind::MissingRequiredArgument,
            format!("{opt} needs --db FILE (the guidance from the database alone)\n"),
        )
        .exit();
    }
    ensure!(
        args.timeout_s.is_finite() && args.timeout_s > 0.0 && args.timeout_s <= 3600.0,
        "--timeout-s must be in (0, 3600] s, got {}",
        args.timeout_s
    );
    ensure!(
        !args.prefix.is_empty() && !args.prefix.contains(['#', '+']),
        "--prefix must be a topic prefix without wildcards, got {:?}",
        escape(&args.prefix)
    );
    let rt = tokio::runtime::Builder::new_multi_thread()
        .worker_threads(1)
        .enable_all()
        .build()
        .context("tokio runtime")?;
    if args.once {
        let status = rt.block_on(first_status(args))?;
        if out.json {
            println!("{}", serde_json::to_string_pretty(&status)?);
        } else {
            print!(
                "{}",
                report_text(&status, Origin::Daemon { received_s: 0.0 })
            );
        }
        return Ok(());
    }
    ensure!(!out.json, "--json needs --once or --db");
    live(&rt, args)
}

// ---------------------------------------------------------------------------------------------
// --db: the database alone.

/// `--db`: the guidance for the situation of the command line.
fn run_db(args: &GuidanceArgs, db_path: &std::path::Path, out: &Output) -> anyhow::Result<()> {
    let need = |v: Option<f64>, name: &str| {
        v.with_context(|| format!("--db needs {name} (the situation to answer for)"))
    };
    let hs = ranges::HS_OR_CALM_M.check("--hs-m", need(args.hs_m, "--hs-m")?)?;
    let tz = args
        .period
        .tz_s(None)
        .context("--db needs the wave period")?;
    let wave_from = ranges::COMPASS_DEG.check(
        "--wave-from-deg",
        need(args.wave_from_deg, "--wave-from-deg")?,
    )?;
    let course =
        ranges::COMPASS_DEG.check("--course-deg", need(args.course_deg, "--course-deg")?)?;
    let speed = ranges::SPEED_KN.check("--speed-kn", need(args.speed_kn, "--speed-kn")?)?;
    let gm = ranges::GM_M.check("--gm-m", need(args.gm_m, "--gm-m")?)?;
    let situation = Situation {
        course_true_deg: course % 360.0,
        speed_kn: speed,
        sea: SeaState {
            hs_m: hs,
            tz_s: tz,
            wave_from_true_deg: wave_from % 360.0,
        },
        gm_m: gm,
        gm_includes_tank_free_surface: args.gm_includes_tank_free_surface,
    };
    guidance::check_situation(&situation)?;
    let db = paroll::database::Database::open(db_path)
        .with_context(|| format!("cannot open the database {}", show_path(db_path)))?;
    let h = db.header();
    ensure!(
        args.notation < h.criteria.len(),
        "--notation {}: the database has {} notation(s)",
        args.notation,
        h.criteria.len()
    );
    let states = &h.axes.device_states;
    let devices = if args.device_state.is_empty() {
        DeviceSelection::all(states.len())
    } else {
        let mut picked = Vec::with_capacity(args.device_state.len());
        for name in &args.device_state {
            let i = db.device_state_index(name).with_context(|| {
                format!(
                    "--device-state {:?}: the database has {}",
                    escape(name),
                    states
                        .iter()
                        .map(|s| format!("\"{}\"", escape(&s.name)))
                        .collect::<Vec<_>>()
                        .join(", ")
                )
            })?;
            picked.push(i);
        }
        DeviceSelection::of(picked)
    };
    let options = GuidanceOptions {
        notation: args.notation,
        conservative: args.conservative,
        devices,
        ..GuidanceOptions::default()
    };
    let g = guidance::evaluate(&db, &situation, &options)?;
    if out.json {
        println!("{}", serde_json::to_string_pretty(&g)?);
        return Ok(());
    }
    let status = Status {
        schema: STATUS_SCHEMA.into(),
        time: paroll::utc::format_rfc3339(paroll::utc::now_unix_s()),
        version: env!("CARGO_PKG_VERSION").into(),
        database: Some(DatabaseInfo {
            path: db_path.display().to_string(),
            ship: h.ship.name.clone(),
            ship_sha256: h.ship.file_sha256.clone(),
            created: h.created.clone(),
            notation: h.criteria[args.notation].notation.clone(),
        }),
        inputs: InputsStatus::default(),
        guidance: Some(g),
        guidance_unavailable: None,
        forecast: None,
        alerts: Vec::new(),
        counters: serde_json::Value::Null,
    };
    print!("{}", report_text(&status, Origin::CommandLine));
    Ok(())
}

// ---------------------------------------------------------------------------------------------
// The report: the same sections in the terminal view and as plain text.

/// Where a status comes from.
#[derive(Debug, Clone, Copy)]
enum Origin {
    /// The daemon's status topic, received this many seconds ago.
    Daemon { received_s: f64 },
    /// The command line and the database (no inputs, no alerts).
    CommandLine,
}

/// How a section's line is shown in the terminal view.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Tone {
    Normal,
    Good,
    Caution,
    Danger,
    Dim,
}

/// One titled section of the report.
struct Section {
    title: &'static str,
    lines: Vec<(Tone, String)>,
}

fn deg3(x: f64) -> String {
    format!("{:05.1}°", x.rem_euclid(360.0))
}

fn opt_deg(x: Option<f64>) -> String {
    x.map_or_else(|| "—".to_string(), |t| format!("{t:.1}°"))
}

fn side_word(s: WaveSide) -> &'static str {
    match s {
        WaveSide::Port => "from port",
        WaveSide::Starboard => "from starboard",
        WaveSide::AheadOrAstern => "from ahead or astern",
    }
}

/// A duration in s as `42 s`, `12 min 05 s`, `3 h 07 min`.
fn span(s: f64) -> String {
    if !s.is_finite() {
        return "?".into();
    }
    let neg = s < 0.0;
    let a = s.abs();
    let t = if a < 60.0 {
        format!("{a:.1} s")
    } else if a < 3600.0 {
        format!("{} min {:02} s", (a / 60.0).floor(), (a % 60.0).floor())
    } else {
        format!(
            "{} h {:02} min",
            (a / 3600.0).floor(),
            ((a % 3600.0) / 60.0).floor()
        )
    };
    if neg { format!("-{t}") } else { t }
}

fn verdict_section(st: &Status) -> Section {
    let mut lines = Vec::new();
    match &st.guidance {
        Some(g) => {
            let (tone, word) = match g.cell.verdict {
                VerdictWord::Forbidden => (
                    Tone::Danger,
                    "FORBIDDEN: a condition to avoid (Sec 1 [4.1.1]), change speed or course",
                ),
                VerdictWord::Allowed => (Tone::Good, "ALLOWED: θsh below the limit"),
                VerdictWord::NoVerdict => (
                    Tone::Caution,
                    "NO VERDICT for the present cell: navigate with care",
                ),
            };
            lines.push((tone, word.to_string()));
            lines.push((
                Tone::Normal,
                format!(
                    "θsh {} vs limit θPR/γPR {} (notation {})",
                    opt_deg(g.cell.theta_sh_deg),
                    opt_deg(g.cell.limit_deg),
                    escape(&g.notation)
                ),
            ));
            lines.push((
                Tone::Normal,
                format!(
                    "cell {:.1} kn, β {:.0}° ({})",
                    g.cell.speed_kn,
                    g.cell.heading_deg,
                    escape(&g.cell.status)
                ),
            ));
            let s = &g.situation;
            lines.push((
                Tone::Normal,
                format!(
                    "course {} T, speed {:.1} kn, waves from {} T: β {:.1}° {}",
                    deg3(s.course_true_deg),
                    s.speed_kn,
                    deg3(s.sea.wave_from_true_deg),
                    g.relative.beta_deg,
                    side_word(g.relative.from_side)
                ),
            ));
        }
        None => {
            lines.push((
                Tone::Caution,
                format!(
                    "NO GUIDANCE: {}",
                    escape(
                        st.guidance_unavailable
                            .as_deref()
                            .unwrap_or("no reason given")
                    )
                ),
            ));
        }
    }
    Section {
        title: "Verdict",
        lines,
    }
}

fn plot_section(g: &Guidance) -> Section {
    let p = &g.plot;
    let s = &g.situation;
    let flags = if p.flags.is_empty() {
        "none".to_string()
    } else {
        p.flags
            .iter()
            .map(|f| escape(f))
            .collect::<Vec<_>>()
            .join(", ")
    };
    // The ship's GM, and the GM looked up when the tank's loss was added back.
    let ship_gm = if (p.gm_lookup_m - s.gm_m).abs() >= 0.005 && p.gm_lookup_m > 0.0 {
        format!(
            "ship {:.2} m, {:.2} m without the tank's free surface",
            s.gm_m, p.gm_lookup_m
        )
    } else {
        format!("ship {:.2} m", s.gm_m)
    };
    let mut lines = vec![(
        Tone::Normal,
        format!(
            "\"{}\" GM {:.2} m ({ship_gm}), Hs {:.1} m (sea {:.2} m), Tz {:.2} s (sea {:.2} s)",
            escape(&p.condition),
            p.gm_m,
            p.hs_m,
            s.sea.hs_m,
            p.tz_s,
            s.sea.tz_s
        ),
    )];
    // The device state (Sec 1 [1.2.1]), unless it is the one state of a ship file as declared.
    let quoted = |v: &[String]| {
        v.iter()
            .map(|n| format!("\"{}\"", escape(n)))
            .collect::<Vec<_>>()
            .join(", ")
    };
    match g.device_states.as_slice() {
        [] => {}
        [one] if one == paroll::devices::DECLARED_STATE_NAME => {}
        [one] => lines.push((
            Tone::Normal,
            format!("anti-rolling devices: \"{}\"", escape(one)),
        )),
        several => lines.push((
            Tone::Caution,
            format!(
                "anti-rolling devices: the worst of {} ({} here)",
                quoted(several),
                quoted(std::slice::from_ref(&p.device_state))
            ),
        )),
    }
    lines.push((
        if p.flags.iter().any(|f| f != "heading_mirrored") {
            Tone::Caution
        } else {
            Tone::Normal
        },
        format!(
            "lookup {}, flags: {flags}",
            if g.conservative {
                "conservative (worst of the bracketing plots)"
            } else {
                "nearest"
            }
        ),
    ));
    Section {
        title: "Plot used (Sec 1 [4.3.3])",
        lines,
    }
}

fn margins_section(g: &Guidance) -> Section {
    let m = &g.margins;
    let speed = match m.speed_kn {
        Some(x) if x <= 0.0 => (
            Tone::Danger,
            "speed: 0 kn (in a forbidden cell)".to_string(),
        ),
        Some(x) => (
            if x < 2.0 { Tone::Caution } else { Tone::Normal },
            format!("speed: ±{x:.1} kn to a forbidden cell"),
        ),
        None => (
            Tone::Good,
            "speed: no forbidden cell at this course".to_string(),
        ),
    };
    let course = |x: Option<f64>, side: &str| match x {
        Some(d) if d <= 0.0 => (
            Tone::Danger,
            format!("course to {side}: 0° (in a forbidden cell)"),
        ),
        Some(d) => (
            if d < 10.0 {
                Tone::Caution
            } else {
                Tone::Normal
            },
            format!("course to {side}: {d:.0}° to a forbidden cell"),
        ),
        None => (
            Tone::Good,
            format!("course to {side}: no forbidden cell within 180°"),
        ),
    };
    Section {
        title: "Margins",
        lines: vec![
            speed,
            course(m.course_to_port_deg, "port"),
            course(m.course_to_starboard_deg, "starboard"),
        ],
    }
}

fn alternatives_section(g: &Guidance) -> Section {
    let a = &g.alternatives;
    let speed = match &a.speed {
        Some(s) if s.change_kn.abs() < 0.05 => format!(
            "speed: the present speed is allowed with its clearance, θsh {}",
            opt_deg(s.theta_sh_deg)
        ),
        Some(s) => format!(
            "speed {:.1} kn ({:+.1} kn) at this course, θsh {}",
            s.speed_kn,
            s.change_kn,
            opt_deg(s.theta_sh_deg)
        ),
        None => "speed: none allowed at this course".into(),
    };
    let course = |c: &Option<guidance::CourseAlternative>, side: &str| match c {
        Some(c) if c.change_deg < 0.5 => {
            format!("to {side}: the present course is allowed with its clearance")
        }
        Some(c) => format!(
            "to {side}: course {} T ({:.0}° to {side}), β {:.0}°, θsh {}",
            deg3(c.course_true_deg),
            c.change_deg,
            c.beta_deg,
            opt_deg(c.theta_sh_deg)
        ),
        None => format!("to {side}: no allowed course at this speed"),
    };
    Section {
        title: "Nearest safe alternatives",
        lines: vec![
            (Tone::Normal, speed),
            (Tone::Normal, course(&a.port, "port")),
            (Tone::Normal, course(&a.starboard, "starboard")),
        ],
    }
}

/// At most this many forecast steps listed.
const MAX_STEPS_SHOWN: usize = 8;

fn forecast_section(st: &Status, origin: Origin) -> Section {
    let mut lines = Vec::new();
    match (&st.forecast, origin) {
        (_, Origin::CommandLine) => lines.push((Tone::Dim, "not used (--db)".into())),
        (None, _) => lines.push((Tone::Dim, "no forecast received".into())),
        (Some(o), _) => {
            match o.first_forbidden_step() {
                Some(f) => lines.push((
                    Tone::Danger,
                    format!(
                        "first forbidden: {} (in {}), Hs {:.1} m, Tz {:.2} s, course {} T, {:.1} kn, β {:.0}°",
                        escape(&f.valid_time),
                        span(f.in_s),
                        f.sea.hs_m,
                        f.sea.tz_s,
                        deg3(f.course_true_deg),
                        f.speed_kn,
                        f.beta_deg
                    ),
                )),
                None => lines.push((Tone::Good, "no forbidden time ahead".into())),
            }
            lines.push((
                Tone::Normal,
                format!("{} step(s) ahead, {} skipped", o.steps.len(), o.skipped),
            ));
            for s in o.steps.iter().take(MAX_STEPS_SHOWN) {
                lines.push((
                    match s.verdict {
                        VerdictWord::Forbidden => Tone::Danger,
                        VerdictWord::NoVerdict => Tone::Caution,
                        VerdictWord::Allowed => Tone::Normal,
                    },
                    format!(
                        "  {} +{:<14} Hs {:4.1} m Tz {:5.2} s {} T {:4.1} kn β {:3.0}° {}",
                        escape(&s.valid_time),
                        span(s.in_s),
                        s.sea.hs_m,
                        s.sea.tz_s,
                        deg3(s.course_true_deg),
                        s.speed_kn,
                        s.beta_deg,
                        match s.verdict {
                            VerdictWord::Forbidden => "forbidden",
                            VerdictWord::Allowed => "allowed",
                            VerdictWord::NoVerdict => "no verdict",
                        }
                    ),
                ));
            }
            if o.steps.len() > MAX_STEPS_SHOWN {
                lines.push((
                    Tone::Dim,
                    format!("  … {} more", o.steps.len() - MAX_STEPS_SHOWN),
                ));
            }
        }
    }
    Section {
        title: "Forecast ahead (Sec 1 [4.3.4])",
        lines,
    }
}

fn state_word(s: AlertState) -> &'static str {
    match s {
        AlertState::ActiveUnacknowledged => "active, unacknowledged",
        AlertState::ActiveAcknowledged => "active, acknowledged",
        AlertState::RectifiedUnacknowledged => "rectified, unacknowledged",
        AlertState::Cleared => "cleared",
    }
}

/// Whether `a` is a warning waiting for an acknowledgement.
fn needs_ack(a: &Alert) -> bool {
    a.priority == Priority::Warning
        && matches!(
            a.state,
            AlertState::ActiveUnacknowledged | AlertState::RectifiedUnacknowledged
        )
}

fn alerts_section(st: &Status, origin: Origin) -> Section {
    let mut lines = Vec::new();
    if matches!(origin, Origin::CommandLine) {
        lines.push((Tone::Dim, "none (--db: no daemon)".into()));
    } else if st.alerts.is_empty() {
        lines.push((Tone::Good, "none".into()));
    }
    for a in &st.alerts {
        let tone = match (a.priority, a.state) {
            (_, AlertState::Cleared) => Tone::Dim,
            (Priority::Warning, AlertState::ActiveUnacknowledged) => Tone::Danger,
            _ => Tone::Caution,
        };
        let mut line = format!(
            "{} {} ({}) {}: {}",
            match a.priority {
                Priority::Warning => "WARNING",
                Priority::Caution => "caution",
            },
            escape(&a.name),
            a.id,
            state_word(a.state),
            escape(&a.text)
        );
        if let Some(by) = &a.acknowledged_by {
            line.push_str(&format!(
                " [acknowledged by {} at {}]",
                escape(by),
                escape(a.acknowledged_time.as_deref().unwrap_or("?"))
            ));
        }
        lines.push((tone, line));
    }
    Section {
        title: "Alerts",
        lines,
    }
}

fn inputs_section(st: &Status, origin: Origin) -> Section {
    let mut lines = Vec::new();
    let now = paroll::utc::now_unix_s();
    match origin {
        Origin::CommandLine => {
            lines.push((Tone::Dim, "given on the command line (no broker)".into()));
        }
        Origin::Daemon { received_s } => {
            let age = paroll::utc::parse_rfc3339(&st.time)
                .map(|t| span(now - t))
                .unwrap_or_else(|_| "?".into());
            lines.push((
                if received_s > 15.0 {
                    Tone::Caution
                } else {
                    Tone::Normal
                },
                format!(
                    "status published {} (age {age}), received {} ago, daemon {}",
                    escape(&st.time),
                    span(received_s),
                    escape(&st.version)
                ),
            ));
            let i = &st.inputs;
            let fix = |f: &Option<messages::InputFix>, what: &str, unit: &str| match f {
                Some(f) => (
                    Tone::Normal,
                    format!(
                        "{what} {:.1}{unit} ({}), age {}",
                        f.value,
                        escape(&f.source),
                        span(f.age_s)
                    ),
                ),
                None => (Tone::Caution, format!("{what}: none")),
            };
            lines.push(fix(&i.heading, "heading", "° T"));
            lines.push(fix(&i.speed, "speed", " kn"));
            lines.push(fix(&i.course_over_ground, "course over ground", "° T"));
            lines.push(match &i.sea_state {
                Some(s) => (
                    Tone::Normal,
                    format!(
                        "sea state Hs {:.1} m, Tz {:.2} s, from {} T ({}), age {}",
                        s.value.sea.hs_m,
                        s.value.sea.tz_s,
                        deg3(s.value.sea.wave_from_true_deg),
                        escape(&s.value.source),
                        span(s.age_s)
                    ),
                ),
                None => (Tone::Caution, "sea state: none".into()),
            });
            lines.push(match &i.loading {
                Some(l) => (
                    Tone::Normal,
                    format!(
                        "loading GM {:.2} m{} ({}), age {}",
                        l.value.gm_m,
                        l.value
                            .condition
                            .as_deref()
                            .map(|c| format!(" \"{}\"", escape(c)))
                            .unwrap_or_default(),
                        escape(&l.value.source),
                        span(l.age_s)
                    ),
                ),
                None => (Tone::Caution, "loading: none".into()),
            });
            // Sec 1 [1.2.1] PaRoll2: what the ship reports of its anti-rolling devices.
            lines.push(match &i.devices {
                Some(d) => (
                    Tone::Normal,
                    format!(
                        "anti-rolling devices {} ({}), age {}",
                        escape(&d.value.describe()),
                        escape(&d.value.source),
                        span(d.age_s)
                    ),
                ),
                None => (Tone::Dim, "anti-rolling devices: none reported".into()),
            });
            lines.push((
                Tone::Normal,
                format!(
                    "forecast: {}",
                    i.forecast_source
                        .as_deref()
                        .map(escape)
                        .unwrap_or_else(|| "none".into())
                ),
            ));
        }
    }
    Section {
        title: "Inputs",
        lines,
    }
}

/// The report's sections, in their order.
fn sections(st: &Status, origin: Origin) -> Vec<Section> {
    let mut v = vec![verdict_section(st)];
    if let Some(g) = &st.guidance {
        v.push(plot_section(g));
        v.push(margins_section(g));
        v.push(alternatives_section(g));
    }
    v.push(forecast_section(st, origin));
    v.push(alerts_section(st, origin));
    v.push(inputs_section(st, origin));
    v
}

/// The title line.
fn title(st: &Status) -> String {
    match &st.database {
        Some(d) => format!(
            "paroll guidance (NR 667 Sec 1 [4.3]): {}, database {}",
            escape(&d.ship),
            escape(&d.path)
        ),
        None => "paroll guidance (NR 667 Sec 1 [4.3]): no database".into(),
    }
}

/// The ship's mark on the plot of `g`.
fn ship_mark(g: &Guidance) -> ShipMark {
    let p = &g.polar;
    let idx = |axis: &[f64], x: f64| axis.iter().position(|&a| (a - x).abs() < 1e-9);
    let cell = idx(&p.speeds_kn, g.cell.speed_kn).zip(idx(&p.headings_deg, g.cell.heading_deg));
    ShipMark {
        beta_deg: g.relative.beta_deg,
        speed_kn: g.situation.speed_kn,
        side: g.relative.from_side,
        cell,
    }
}

/// The legend of the plot.
const LEGEND: &str =
    "# forbidden  . allowed  ? no verdict  @ ship; bow up, β 180° head seas at the top";

/// The size of the plain-text plot: a disc of 12 rows radius.
const TEXT_PLOT: PlotSize = PlotSize {
    width: 73,
    height: 31,
    cell_aspect: 2.0,
};

/// The whole report as plain text (`--once`, `--db`).
fn report_text(st: &Status, origin: Origin) -> String {
    let mut s = format!("{}\n", title(st));
    for sec in sections(st, origin) {
        s.push('\n');
        s.push_str(sec.title);
        s.push_str(":\n");
        for (_, l) in &sec.lines {
            s.push_str("  ");
            s.push_str(l);
            s.push('\n');
        }
    }
    if let Some(g) = &st.guidance {
        s.push_str(&format!(
            "\nPolar plot, \"{}\", Hs {:.1} m, Tz {:.2} s ({LEGEND}):\n",
            escape(&g.plot.condition),
            g.plot.hs_m,
            g.plot.tz_s
        ));
        let plot = terminal::render(&g.polar, Some(&ship_mark(g)), TEXT_PLOT);
        s.push_str(&plot.to_text());
    }
    s
}

// ---------------------------------------------------------------------------------------------
// MQTT.

/// The MQTT settings of the command line.
fn mqtt_config(args: &GuidanceArgs) -> MqttConfig {
    MqttConfig {
        host: args.host.clone(),
        port: args.port,
        client_id: format!("paroll-guidance-{}", std::process::id()),
        username: args.username.clone(),
        password_file: args.password_file.clone(),
        prefix: args.prefix.clone(),
        ..MqttConfig::default()
    }
}

/// A received status payload, checked.
fn parse_status(payload: &[u8]) -> anyhow::Result<Status> {
    let st: Status = messages::parse(payload).context("status payload")?;
    ensure!(
        st.schema == STATUS_SCHEMA,
        "status schema {:?}, this program reads {STATUS_SCHEMA}",
        escape(&st.schema)
    );
    Ok(st)
}

/// `--once`: the first status received within `--timeout-s`.
async fn first_status(args: &GuidanceArgs) -> anyhow::Result<Status> {
    let cfg = mqtt_config(args);
    let topics = Topics::new(&args.prefix);
    let (client, eventloop) = mqtt::connect(&cfg, &cfg.client_id, None)?;
    let (tx, mut rx) = tokio::sync::mpsc::channel(64);
    let task = tokio::spawn(mqtt::drive(eventloop, tx));
    let mut last_problem: Option<String> = None;
    let got = tokio::time::timeout(Duration::from_secs_f64(args.timeout_s), async {
        while let Some(ev) = rx.recv().await {
            match ev {
                MqttEvent::Connected => {
                    client
                        .subscribe(&topics.status, rumqttc::QoS::AtLeastOnce)
                        .await
                        .context("MQTT subscribe")?;
                }
                MqttEvent::Disconnected(e) => last_problem = Some(format!("MQTT: {e}")),
                MqttEvent::Message { topic, payload } if topic == topics.status => {
                    match parse_status(&payload) {
                        Ok(st) => return Ok(st),
                        Err(e) => last_problem = Some(format!("{e:#}")),
                    }
                }
                MqttEvent::Message { .. } => {}
            }
        }
        bail!("the MQTT connection ended")
    })
    .await;
    let _ = client.try_disconnect();
    let _ = tokio::time::timeout(Duration::from_millis(300), task).await;
    match got {
        Ok(r) => r,
        Err(_) => bail!(
            "no status on topic {} from the broker {}:{} within {} s (is `paroll daemon` running?){}",
            escape(&topics.status),
            escape(&args.host),
            args.port,
            args.timeout_s,
            last_problem
                .map(|p| format!("; last problem: {}", escape(&p)))
                .unwrap_or_default()
        ),
    }
}

/// This machine's name, for the `by` of an acknowledgement.
fn hostname() -> String {
    let mut buf = [0u8; 256];
    // SAFETY: `buf` is valid for writes of `buf.len()` bytes; the result is read only up to the
    // first NUL, or the whole buffer when the name was truncated without one.
    let rc = unsafe { libc::gethostname(buf.as_mut_ptr().cast(), buf.len()) };
    if rc != 0 {
        return "unknown".into();
    }
    let n = buf.iter().position(|&b| b == 0).unwrap_or(buf.len());
    let name: String = String::from_utf8_lossy(&buf[..n])
        .chars()
        .filter(|c| !c.is_control())
        .take(40)
        .collect();
    if name.is_empty() {
        "unknown".into()
    } else {
        name
    }
}

// ---------------------------------------------------------------------------------------------
// The live view.

/// What the live view knows.
struct LiveState {
    status: Option<(Status, Instant)>,
    connected: bool,
    online: Option<bool>,
    problem: Option<String>,
    message: Option<(String, Instant)>,
}

/// The file descriptor stderr was saved to while silenced (-1: not silenced).
static SAVED_STDERR: std::sync::atomic::AtomicI32 = std::sync::atomic::AtomicI32::new(-1);

/// stderr sent to /dev/null until dropped (or [`QuietStderr::restore_saved`] on a panic).
struct QuietStderr;

impl QuietStderr {
    /// Silences stderr; does nothing if /dev/null cannot be opened.
    fn new() -> QuietStderr {
        use std::os::fd::AsRawFd;
        if let Ok(null) = std::fs::OpenOptions::new().write(true).open("/dev/null") {
            // SAFETY: dup and dup2 on valid descriptors (2, and the open /dev/null); the
            // duplicate of stderr is kept in SAVED_STDERR until restored.
            unsafe {
                let saved = libc::dup(2);
                if saved >= 0 && libc::dup2(null.as_raw_fd(), 2) >= 0 {
                    SAVED_STDERR.store(saved, std::sync::atomic::Ordering::SeqCst);
                } else if saved >= 0 {
                    libc::close(saved);
                }
            }
        }
        QuietStderr
    }

    /// Gives stderr back (once).
    fn restore_saved() {
        let saved = SAVED_STDERR.swap(-1, std::sync::atomic::Ordering::SeqCst);
        if saved >= 0 {
            // SAFETY: `saved` is the descriptor dup'ed from stderr in `new`, closed only here.
            unsafe {
                libc::dup2(saved, 2);
                libc::close(saved);
            }
        }
    }
}

impl Drop for QuietStderr {
    fn drop(&mut self) {
        QuietStderr::restore_saved();
    }
}

/// Restores the terminal when dropped (normal exit and errors; ratatui's panic hook covers
/// panics).
struct TerminalGuard;

impl Drop for TerminalGuard {
    fn drop(&mut self) {
        ratatui::restore();
    }
}

fn live(rt: &tokio::runtime::Runtime, args: &GuidanceArgs) -> anyhow::Result<()> {
    use ratatui::crossterm::event::{self, Event, KeyCode, KeyEventKind, KeyModifiers};
    use std::io::IsTerminal;
    ensure!(
        std::io::stdout().is_terminal(),
        "the live view needs a terminal; use --once for plain text"
    );
    let cfg = mqtt_config(args);
    let topics = Topics::new(&args.prefix);
    let by = format!("paroll-guidance@{}", hostname());
    let enter = rt.enter();
    let (client, eventloop) = mqtt::connect(&cfg, &cfg.client_id, None)?;
    let (tx, mut rx) = tokio::sync::mpsc::channel(64);
    let task = rt.spawn(mqtt::drive(eventloop, tx));

    // Log lines on stderr would scribble over the screen: stderr goes to /dev/null while the
    // view is up, and comes back before any message (normal exit, error or panic).
    let quiet = QuietStderr::new();
    // ratatui::init installs a panic hook that restores the terminal before the message; ours
    // runs first and gives stderr back so the message is seen.
    let mut terminal = ratatui::init();
    let guard = TerminalGuard;
    let ratatui_hook = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        QuietStderr::restore_saved();
        ratatui_hook(info);
    }));
    let mut state = LiveState {
        status: None,
        connected: false,
        online: None,
        problem: None,
        message: None,
    };
    loop {
        while let Ok(ev) = rx.try_recv() {
            match ev {
                MqttEvent::Connected => {
                    state.connected = true;
                    state.problem = None;
                    for t in [&topics.status, &topics.online] {
                        if let Err(e) = client.try_subscribe(t.as_str(), rumqttc::QoS::AtLeastOnce)
                        {
                            state.problem = Some(format!("subscribe: {e}"));
                        }
                    }
                }
                MqttEvent::Disconnected(e) => {
                    state.connected = false;
                    state.problem = Some(format!("MQTT: {e}"));
                }
                MqttEvent::Message { topic, payload } if topic == topics.status => {
                    match parse_status(&payload) {
                        Ok(st) => state.status = Some((st, Instant::now())),
                        Err(e) => state.problem = Some(format!("{e:#}")),
                    }
                }
                MqttEvent::Message { topic, payload } if topic == topics.online => {
                    state.online = match payload.as_slice() {
                        b"true" => Some(true),
                        b"false" => Some(false),
                        _ => None,
                    };
                }
                MqttEvent::Message { .. } => {}
            }
        }
        terminal
            .draw(|f| draw(f, &state, args))
            .context("drawing the terminal view")?;
        if !event::poll(Duration::from_millis(250)).context("terminal events")? {
            continue;
        }
        let Event::Key(k) = event::read().context("terminal events")? else {
            continue;
        };
        if k.kind != KeyEventKind::Press {
            continue;
        }
        match k.code {
            KeyCode::Char('q') | KeyCode::Esc => break,
            KeyCode::Char('c') if k.modifiers.contains(KeyModifiers::CONTROL) => break,
            KeyCode::Char('a') => {
                let target = state
                    .status
                    .as_ref()
                    .and_then(|(st, _)| st.alerts.iter().find(|a| needs_ack(a)).cloned());
                let msg = match target {
                    None => "no unacknowledged warning".to_string(),
                    Some(a) => {
                        let ack = AckMessage {
                            alert: a.name.clone(),
                            instance: Some(a.instance),
                            by: Some(by.clone()),
                        };
                        match serde_json::to_vec(&ack)
                            .map_err(anyhow::Error::from)
                            .and_then(|p| {
                                client
                                    .try_publish(
                                        topics.ack.as_str(),
                                        rumqttc::QoS::AtLeastOnce,
                                        false,
                                        p,
                                    )
                                    .map_err(anyhow::Error::from)
                            }) {
                            Ok(()) => {
                                format!("acknowledgement of {} sent as {by}", escape(&a.name))
                            }
                            Err(e) => format!("acknowledgement not sent: {e}"),
                        }
                    }
                };
                state.message = Some((msg, Instant::now()));
            }
            _ => {}
        }
    }
    drop(guard);
    drop(quiet);
    drop(enter);
    let _ = client.try_disconnect();
    let _ = rt.block_on(async { tokio::time::timeout(Duration::from_millis(300), task).await });
    Ok(())
}

fn tone_style(t: Tone) -> ratatui::style::Style {
    use ratatui::style::{Color, Modifier, Style};
    match t {
        Tone::Normal => Style::default(),
        Tone::Good => Style::default().fg(Color::Green),
        Tone::Caution => Style::default().fg(Color::Yellow),
        Tone::Danger => Style::default().fg(Color::Red).add_modifier(Modifier::BOLD),
        Tone::Dim => Style::default().fg(Color::DarkGray),
    }
}

fn cell_style(c: &terminal::Cell) -> ratatui::style::Style {
    use ratatui::style::{Color, Modifier, Style};
    let s = match c.kind {
        CellKind::Empty => Style::default(),
        CellKind::Allowed => Style::default().fg(Color::Green),
        CellKind::Forbidden => Style::default().fg(Color::White).bg(Color::Red),
        CellKind::NoVerdict => Style::default().fg(Color::DarkGray),
        CellKind::Axis => Style::default().fg(Color::DarkGray),
        CellKind::Label => Style::default().fg(Color::Cyan),
        CellKind::Ship => Style::default()
            .fg(Color::Black)
            .bg(Color::Yellow)
            .add_modifier(Modifier::BOLD),
    };
    if c.present && c.kind != CellKind::Ship {
        s.add_modifier(Modifier::REVERSED)
    } else {
        s
    }
}

fn draw(f: &mut ratatui::Frame, state: &LiveState, args: &GuidanceArgs) {
    use ratatui::layout::{Constraint, Direction, Layout};
    use ratatui::style::{Modifier, Style};
    use ratatui::text::{Line, Span};
    use ratatui::widgets::{Block, Borders, Paragraph, Wrap};
    let area = f.area();
    let rows = Layout::default()
        .direction(Direction::Vertical)
        .constraints([
            Constraint::Length(1),
            Constraint::Min(5),
            Constraint::Length(1),
        ])
        .split(area);
    let link = format!(
        "{}:{} {}{}",
        escape(&args.host),
        args.port,
        if state.connected {
            "connected"
        } else {
            "not connected"
        },
        match state.online {
            Some(true) => ", daemon online",
            Some(false) => ", DAEMON OFFLINE",
            None => "",
        }
    );
    let head = match &state.status {
        Some((st, _)) => format!("{}  [{link}]", title(st)),
        None => format!(
            "paroll guidance (NR 667 Sec 1 [4.3]): waiting for {}  [{link}]",
            escape(&Topics::new(&args.prefix).status)
        ),
    };
    f.render_widget(
        Paragraph::new(head).style(Style::default().add_modifier(Modifier::BOLD)),
        rows[0],
    );
    let footer = match (&state.message, &state.problem) {
        (Some((m, t)), _) if t.elapsed() < Duration::from_secs(8) => m.clone(),
        (_, Some(p)) => escape(p),
        _ => String::new(),
    };
    f.render_widget(
        Paragraph::new(format!("q quit  a acknowledge warning   {footer}")),
        rows[2],
    );
    let Some((st, received)) = &state.status else {
        return;
    };
    let origin = Origin::Daemon {
        received_s: received.elapsed().as_secs_f64(),
    };
    let cols = Layout::default()
        .direction(Direction::Horizontal)
        .constraints([Constraint::Percentage(50), Constraint::Percentage(50)])
        .split(rows[1]);
    let plot_block = Block::default()
        .borders(Borders::ALL)
        .title(match &st.guidance {
            Some(g) => format!(
                " Polar plot \"{}\" Hs {:.1} m Tz {:.2} s ",
                escape(&g.plot.condition),
                g.plot.hs_m,
                g.plot.tz_s
            ),
            None => " Polar plot ".into(),
        });
    let inner = plot_block.inner(cols[0]);
    f.render_widget(plot_block, cols[0]);
    if let Some(g) = &st.guidance {
        let size = PlotSize {
            width: inner.width as usize,
            height: inner.height.saturating_sub(1) as usize,
            cell_aspect: 2.0,
        };
        let plot = terminal::render(&g.polar, Some(&ship_mark(g)), size);
        let mut lines: Vec<Line> = plot
            .rows()
            .map(|row| {
                Line::from(
                    row.iter()
                        .map(|c| Span::styled(c.ch.to_string(), cell_style(c)))
                        .collect::<Vec<_>>(),
                )
            })
            .collect();
        lines.push(Line::from(Span::styled(LEGEND, tone_style(Tone::Dim))));
        f.render_widget(Paragraph::new(lines), inner);
    } else {
        f.render_widget(
            Paragraph::new("no guidance").style(tone_style(Tone::Caution)),
            inner,
        );
    }
    let mut lines: Vec<Line> = Vec::new();
    for sec in sections(st, origin) {
        lines.push(Line::from(Span::styled(
            sec.title,
            Style::default().add_modifier(Modifier::BOLD | Modifier::UNDERLINED),
        )));
        for (t, l) in sec.lines {
            lines.push(Line::from(Span::styled(format!(" {l}"), tone_style(t))));
        }
    }
    f.render_widget(
        Paragraph::new(lines)
            .wrap(Wrap { trim: false })
            .block(Block::default().borders(Borders::ALL)),
        cols[1],
    );
}
