//! `paroll daemon --demo`: the onboard half in one command, without a broker installed. An
//! embedded MQTT broker (rumqttd) on loopback, the daemon on the bundled sample database
//! (`tools/demo/app3-demo.prdb`, built by `tools/sample.sh` from config/nr667-app3.toml and
//! config/assessment-demo.toml), the bundled NMEA track (`tools/demo/track.nmea`: the App 3 ship
//! at 22 kn turning from beam seas into the stern-quartering region to avoid and back) replayed
//! at `--speed-up`, and App 3's Hs 7 m, Tp 12.5 s sea state published as a wave radar would.

use super::daemon::DaemonArgs;
use anyhow::Context;
use paroll::onboard::config::{DaemonConfig, NamedSource};
use paroll::onboard::daemon::{self, Control};
use paroll::onboard::sources::NmeaSource;
use std::path::{Path, PathBuf};
use std::time::Duration;
use tokio::sync::{mpsc, watch};

/// The bundled demo files, from the source tree this binary was built in.
fn bundled(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tools/demo")
        .join(name)
}

/// The embedded broker's configuration: one MQTT 3.1.1 listener on loopback, anonymous.
fn broker_config(port: u16) -> anyhow::Result<rumqttd::Config> {
    let text = format!(
        r#"
id = 0
[router]
max_connections = 64
max_outgoing_packet_count = 200
max_segment_size = 104857600
max_segment_count = 10
[v4.1]
name = "paroll-demo"
listen = "127.0.0.1:{port}"
next_connection_delay_ms = 1
[v4.1.connections]
connection_timeout_ms = 60000
max_payload_size = 8388608
max_inflight_count = 100
dynamic_filters = true
"#
    );
    toml::from_str(&text).context("embedded broker configuration")
}

/// The number of seconds the track spans (from its first to its last RMC time).
fn track_span_s(track: &Path) -> anyhow::Result<f64> {
    let text = std::fs::read_to_string(track).with_context(|| format!("{}", track.display()))?;
    let times: Vec<f64> = text
        .lines()
        .filter_map(|l| paroll::onboard::nmea::line_utc_seconds_of_day(l.as_bytes()))
        .collect();
    match (times.first(), times.last()) {
        (Some(a), Some(b)) => Ok((b - a).rem_euclid(86_400.0)),
        _ => anyhow::bail!("{}: no RMC times", track.display()),
    }
}

/// Runs the demo until the track ends (or `--duration-s`, or SIGINT).
pub fn run(
    rt: &tokio::runtime::Runtime,
    args: &DaemonArgs,
    stop_rx: watch::Receiver<bool>,
    reload_rx: mpsc::Receiver<()>,
    stop_tx: watch::Sender<bool>,
) -> anyhow::Result<()> {
    anyhow::ensure!(
        args.speed_up.is_finite() && (0.1..=1000.0).contains(&args.speed_up),
        "--speed-up must be in [0.1, 1000] (got {})",
        args.speed_up
    );
    let db = bundled("app3-demo.prdb");
    let track = bundled("track.nmea");
    for f in [&db, &track] {
        anyhow::ensure!(
            f.exists(),
            "{} is missing: the demo runs from the paroll source tree",
            f.display()
        );
    }
    // The broker, on its own thread (rumqttd's start() blocks).
    let cfg = broker_config(args.port)?;
    std::thread::Builder::new()
        .name("demo-broker".into())
        .spawn(move || {
            let mut broker = rumqttd::Broker::new(cfg);
            if let Err(e) = broker.start() {
                tracing::error!(error = %e, "embedded broker stopped");
            }
        })
        .context("broker thread")?;
    let mut daemon_cfg = DaemonConfig::from_toml(
        &format!(
            r#"
[database]
path = "{}"
[inputs]
initial_condition = "App 3 condition"
[mqtt]
port = {}
client_id = "paroll-daemon-demo"
"#,
            db.display(),
            args.port
        ),
        Path::new("(demo)"),
    )?;
    daemon_cfg.nmea.sources.push(NamedSource {
        name: "demo-track".into(),
        source: NmeaSource::File {
            path: track.clone(),
            speed_up: args.speed_up,
            interval_s: 1.0,
            loop_replay: false,
        },
    });
    let span = args
        .duration_s
        .unwrap_or(track_span_s(&track)? / args.speed_up + 5.0);
    eprintln!(
        "paroll demo: broker on 127.0.0.1:{port}, database {}, track {} at {}× ({span:.0} s).\n\
         Watch it: paroll guidance --port {port}   (or mosquitto_sub -p {port} -t 'paroll/#' -v)",
        db.display(),
        track.display(),
        args.speed_up,
        port = args.port
    );
    let port = args.port;
    rt.block_on(async move {
        // The wave radar: App 3's Hs 7 m, Tp 12.5 s, waves from the north, retained.
        let radar = paroll::onboard::config::MqttConfig {
            port,
            ..Default::default()
        };
        let (client, eventloop) = paroll::onboard::mqtt::connect(&radar, "demo-wave-radar", None)?;
        let (tx, mut rx) = mpsc::channel(16);
        tokio::spawn(paroll::onboard::mqtt::drive(eventloop, tx));
        let sea = br#"{"hs_m": 7.0, "tp_s": 12.5, "direction_true_deg": 0.0, "source": "demo wave radar"}"#;
        client
            .publish("paroll/in/sea-state", rumqttc::QoS::AtLeastOnce, true, sea.to_vec())
            .await?;
        tokio::spawn(async move { while rx.recv().await.is_some() {} });
        let stopper = stop_tx.clone();
        tokio::spawn(async move {
            tokio::time::sleep(Duration::from_secs_f64(span)).await;
            let _ = stopper.send(true);
        });
        daemon::run(
            daemon_cfg,
            Control {
                shutdown: stop_rx,
                reload: reload_rx,
            },
        )
        .await?;
        anyhow::Ok(())
    })
}
