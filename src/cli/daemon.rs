//! `paroll daemon`: the onboard guidance service of NR 667 Sec 1 [4.3] (see
//! `paroll::onboard::daemon`). The process side lives here: the tokio runtime, SIGTERM/SIGINT
//! for a clean stop, SIGHUP to reload the database; `--demo` adds an embedded MQTT broker and a
//! replayed voyage (see `cli::demo`).

use super::Output;
use anyhow::Context;
use clap::Args;
use paroll::onboard::config::DaemonConfig;
use paroll::onboard::daemon::{self, Control};
use std::path::PathBuf;
use tokio::sync::{mpsc, watch};

/// `paroll daemon`.
#[derive(Debug, Args)]
pub struct DaemonArgs {
    /// The configuration file (see config/daemon.toml).
    #[arg(long, required_unless_present = "demo")]
    pub config: Option<PathBuf>,
    /// A self-contained demonstration: an embedded MQTT broker on loopback, the bundled sample
    /// database, a replayed NMEA track across a region to avoid and a sea state; watch it with
    /// `paroll guidance --port PORT`.
    #[arg(long)]
    pub demo: bool,
    /// Port of the demo's embedded broker.
    #[arg(long, default_value_t = 18830, requires = "demo")]
    pub port: u16,
    /// Replay speed of the demo's NMEA track (1 = real time).
    #[arg(long = "speed-up", default_value_t = 10.0, requires = "demo")]
    pub speed_up: f64,
    /// Stop the demo after this many seconds (default: when the track ends).
    #[arg(long = "duration-s", requires = "demo")]
    pub duration_s: Option<f64>,
}

/// Stops on SIGTERM or SIGINT; reloads on SIGHUP.
fn signals(
    rt: &tokio::runtime::Runtime,
) -> anyhow::Result<(
    watch::Receiver<bool>,
    mpsc::Receiver<()>,
    watch::Sender<bool>,
)> {
    use tokio::signal::unix::{SignalKind, signal};
    let (stop_tx, stop_rx) = watch::channel(false);
    let (reload_tx, reload_rx) = mpsc::channel(4);
    let _guard = rt.enter();
    let mut term = signal(SignalKind::terminate()).context("SIGTERM handler")?;
    let mut int = signal(SignalKind::interrupt()).context("SIGINT handler")?;
    let mut hup = signal(SignalKind::hangup()).context("SIGHUP handler")?;
    let stop = stop_tx.clone();
    rt.spawn(async move {
        loop {
            tokio::select! {
                _ = term.recv() => { tracing::info!("SIGTERM"); let _ = stop.send(true); }
                _ = int.recv() => { tracing::info!("SIGINT"); let _ = stop.send(true); }
                _ = hup.recv() => { tracing::info!("SIGHUP: reloading the database"); let _ = reload_tx.try_send(()); }
            }
        }
    });
    Ok((stop_rx, reload_rx, stop_tx))
}

/// Runs `paroll daemon`.
pub fn run(args: &DaemonArgs, _out: &Output) -> anyhow::Result<()> {
    let rt = tokio::runtime::Builder::new_multi_thread()
        .worker_threads(2)
        .enable_all()
        .build()
        .context("tokio runtime")?;
    let (stop_rx, reload_rx, stop_tx) = signals(&rt)?;
    if args.demo {
        return super::demo::run(&rt, args, stop_rx, reload_rx, stop_tx);
    }
    let path = args.config.as_ref().context("--config is required")?;
    let cfg = DaemonConfig::from_file(path)?;
    rt.block_on(daemon::run(
        cfg,
        Control {
            shutdown: stop_rx,
            reload: reload_rx,
        },
    ))?;
    Ok(())
}
