//! `taskman bench lab`: many cells at once on one lab network on loopback, as a lab runs
//! them — a Zenoh router in this process, and per cell one `taskman slave --transport zenoh`
//! and one `taskman master --transport zenoh` process (clients of the router), every master
//! performing the same script with the synthetic operator in real time. It reports per cell
//! the CPU its two processes used (user + system, from `/proc/PID/stat`) against the wall
//! time, the slave's missed control cycles (100 Hz expected over its run, minus the cycles it
//! ran) and its overruns, the fail-safe holds and held commands, and whether the master
//! ended in sync (feature `zenoh`; Linux).

#[cfg(feature = "zenoh")]
use serde::Serialize;

use super::session;

/// Arguments of `taskman bench lab`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// How many cells (a slave and a master each).
    #[arg(long, default_value_t = 8)]
    pub cells: usize,
    /// What every master's synthetic operator performs (see `taskman master --script`).
    #[arg(long, default_value = session::ACCEPTANCE_SCRIPT)]
    pub script: String,
    /// Operator seed (cell k uses seed + k).
    #[arg(long, default_value_t = 3)]
    pub seed: u64,
    /// Print one JSON object.
    #[arg(long)]
    pub json: bool,
}

/// One cell's figures.
#[cfg(feature = "zenoh")]
#[derive(Debug, Serialize)]
struct CellReport {
    cell: String,
    /// Wall time from the master's start to its end (s).
    wall_s: f64,
    master_cpu_s: f64,
    slave_cpu_s: f64,
    /// The master's CPU over its wall time plus the slave's over its own, % of one core.
    cpu_percent: f64,
    slave_seconds: f64,
    slave_cycles: u64,
    /// 100 Hz over the slave's run, minus the cycles it ran.
    slave_missed_cycles: u64,
    slave_overruns: u64,
    slave_holds: u64,
    held_commands: u64,
    applied: u64,
    sent: u64,
    sync: bool,
    rtt_p50_ms: Option<f64>,
    rtt_p99_ms: Option<f64>,
}

/// The whole run.
#[cfg(feature = "zenoh")]
#[derive(Debug, Serialize)]
struct Report {
    cells: usize,
    /// The CPUs this machine offers the run.
    cpus: usize,
    script: String,
    /// Mean and largest per-cell CPU (% of one core).
    cpu_percent_mean: f64,
    cpu_percent_max: f64,
    missed_cycles_total: u64,
    missed_cycles_max: u64,
    all_in_sync: bool,
    per_cell: Vec<CellReport>,
}

/// Runs the benchmark.
#[cfg(feature = "zenoh")]
pub fn run(args: &Args) -> anyhow::Result<()> {
    run_lab(args)
}

/// Without the `zenoh` feature: a clear error.
#[cfg(not(feature = "zenoh"))]
pub fn run(_args: &Args) -> anyhow::Result<()> {
    Err(super::transport::no_zenoh())
}

#[cfg(feature = "zenoh")]
fn run_lab(args: &Args) -> anyhow::Result<()> {
    use anyhow::{Context, bail};

    use self::procs::Child;
    use super::net::{self, r3};

    if args.cells == 0 || args.cells > 64 {
        bail!("--cells {}: use 1 to 64 cells", args.cells);
    }
    let port = std::net::TcpListener::bind("127.0.0.1:0")?
        .local_addr()?
        .port();
    let ep = format!("tcp/127.0.0.1:{port}");
    let router = lab::Lab::open(&lab::LabConfig {
        mode: lab::Mode::Router,
        listen: vec![ep.clone()],
        ..lab::LabConfig::new("bench")
    })?;
    let z = [
        "--transport",
        "zenoh",
        "--lab",
        "bench",
        "--zenoh-mode",
        "client",
    ];
    let cells: Vec<String> = (0..args.cells).map(|k| format!("c{k}")).collect();
    let mut slaves = Vec::new();
    for c in &cells {
        let mut a: Vec<&str> = vec!["slave", "--cell", c, "--zenoh-connect", &ep];
        a.extend(z);
        a.extend([
            "--json-status",
            "--insecure",
            "--idle-exit",
            "1.0",
            "--duration",
            "600",
        ]);
        let s = Child::spawn(&a)?;
        s.until("listening")
            .with_context(|| format!("the slave of {c}"))?;
        slaves.push(s);
    }
    let mut masters = Vec::new();
    for (k, c) in cells.iter().enumerate() {
        let seed = format!("synthetic:{}", args.seed + k as u64);
        let mut a: Vec<&str> = vec!["master", "--cell", c, "--zenoh-connect", &ep];
        a.extend(z);
        a.extend(["--operator", c, "--input", &seed, "--script", &args.script]);
        a.extend(["--json-status", "--insecure"]);
        masters.push(Child::spawn(&a)?);
    }
    let mut per_cell = Vec::new();
    for ((c, m), s) in cells.iter().zip(&mut masters).zip(&mut slaves) {
        let done = m
            .until("done")
            .with_context(|| format!("the master of {c}"))?;
        let (m_cpu, wall) = (m.cpu_s(), m.started.elapsed().as_secs_f64());
        m.finish()?;
        let exit = s
            .until("exit")
            .with_context(|| format!("the slave of {c}"))?;
        let s_cpu = s.cpu_s();
        s.finish()?;
        let u = |v: &serde_json::Value| v.as_u64().unwrap_or(0);
        let slave_seconds = exit["t"].as_f64().unwrap_or(0.0);
        let cycles = u(&exit["cycles"]);
        let expected = (slave_seconds / workcell::CONTROL_PERIOD).floor() as u64;
        per_cell.push(CellReport {
            cell: c.clone(),
            wall_s: r3(wall),
            master_cpu_s: r3(m_cpu),
            slave_cpu_s: r3(s_cpu),
            cpu_percent: r3((m_cpu / wall.max(1e-9) + s_cpu / slave_seconds.max(1e-9)) * 100.0),
            slave_seconds,
            slave_cycles: cycles,
            slave_missed_cycles: expected.saturating_sub(cycles),
            slave_overruns: u(&exit["overruns"]),
            slave_holds: u(&exit["holds"]),
            held_commands: u(&exit["rejected"]["held"]),
            applied: u(&exit["applied"]),
            sent: u(&done["link"]["sent"]),
            sync: done["sync"] == true,
            rtt_p50_ms: done["rtt_p50_ms"].as_f64(),
            rtt_p99_ms: done["rtt_p99_ms"].as_f64(),
        });
    }
    router.close();
    let n = per_cell.len().max(1) as f64;
    let report = Report {
        cells: args.cells,
        cpus: std::thread::available_parallelism().map_or(1, usize::from),
        script: args.script.clone(),
        cpu_percent_mean: r3(per_cell.iter().map(|c| c.cpu_percent).sum::<f64>() / n),
        cpu_percent_max: r3(per_cell.iter().map(|c| c.cpu_percent).fold(0.0, f64::max)),
        missed_cycles_total: per_cell.iter().map(|c| c.slave_missed_cycles).sum(),
        missed_cycles_max: per_cell
            .iter()
            .map(|c| c.slave_missed_cycles)
            .max()
            .unwrap_or(0),
        all_in_sync: per_cell.iter().all(|c| c.sync),
        per_cell,
    };
    if args.json {
        net::json_line(&report)
    } else {
        net::text_line(&report.text())
    }
}

#[cfg(feature = "zenoh")]
impl Report {
    /// The report in sentences.
    fn text(&self) -> String {
        let mut out = format!(
            "{} cells at once on {} CPUs ({}): CPU per cell (master + slave) {:.1} % of one \
             core on average, {:.1} % at most; {} missed slave control cycles in all ({} in the \
             worst cell); {}.",
            self.cells,
            self.cpus,
            self.script,
            self.cpu_percent_mean,
            self.cpu_percent_max,
            self.missed_cycles_total,
            self.missed_cycles_max,
            if self.all_in_sync {
                "every master ended in sync"
            } else {
                "some masters did not end in sync"
            }
        );
        for c in &self.per_cell {
            out.push_str(&format!(
                "\n{}: {:.1} % CPU (master {:.2} s, slave {:.2} s over {:.1} s), {} of {} \
                 cycles missed, {} overruns, {} holds, {} held, {} of {} applied, sync {}",
                c.cell,
                c.cpu_percent,
                c.master_cpu_s,
                c.slave_cpu_s,
                c.wall_s,
                c.slave_missed_cycles,
                c.slave_cycles + c.slave_missed_cycles,
                c.slave_overruns,
                c.slave_holds,
                c.held_commands,
                c.applied,
                c.sent,
                if c.sync { "yes" } else { "no" }
            ));
        }
        out
    }
}

/// The benchmark's child processes.
#[cfg(feature = "zenoh")]
mod procs {
    use std::io::{BufRead, BufReader};
    use std::process::{Command, Stdio};
    use std::sync::mpsc;
    use std::time::{Duration, Instant};

    use anyhow::{Context, bail};
    use serde_json::Value;

    /// How long one awaited line may take.
    const GUARD: Duration = Duration::from_secs(300);

    /// A `taskman` child and its stdout JSON lines.
    pub struct Child {
        child: std::process::Child,
        lines: mpsc::Receiver<Value>,
        /// When it was started.
        pub started: Instant,
    }

    impl Child {
        /// Runs this taskman with `args`, its stderr passed through.
        pub fn spawn(args: &[&str]) -> anyhow::Result<Self> {
            let exe = std::env::current_exe().context("this taskman's path")?;
            let mut child = Command::new(exe)
                .args(args)
                .stdout(Stdio::piped())
                .stderr(Stdio::inherit())
                .spawn()
                .context("starting taskman")?;
            let out = child.stdout.take().context("the child's stdout")?;
            let (tx, lines) = mpsc::channel();
            std::thread::spawn(move || {
                for line in BufReader::new(out).lines() {
                    let Ok(line) = line else { break };
                    // Lines that are not JSON (none expected) are skipped.
                    if let Ok(v) = serde_json::from_str::<Value>(&line)
                        && tx.send(v).is_err()
                    {
                        break;
                    }
                }
            });
            Ok(Self {
                child,
                lines,
                started: Instant::now(),
            })
        }

        /// The first line whose `event` is `event`.
        pub fn until(&self, event: &str) -> anyhow::Result<Value> {
            loop {
                match self.lines.recv_timeout(GUARD) {
                    Ok(v) if v["event"] == event => return Ok(v),
                    Ok(_) => {}
                    Err(_) => bail!("no `{event}` line within {} s", GUARD.as_secs()),
                }
            }
        }

        /// The CPU time (user + system, s) the process used so far: read from
        /// `/proc/PID/stat` (also once it exited and is not yet waited for), in the kernel's
        /// USER_HZ ticks of 1/100 s.
        pub fn cpu_s(&self) -> f64 {
            let path = format!("/proc/{}/stat", self.child.id());
            let Ok(text) = std::fs::read_to_string(path) else {
                return f64::NAN;
            };
            // After the command name's closing parenthesis: state, then fields 4 …; utime and
            // stime are fields 14 and 15.
            let rest = text.rsplit_once(')').map_or("", |(_, r)| r);
            let f: Vec<&str> = rest.split_whitespace().collect();
            let tick = |i: usize| f.get(i).and_then(|v| v.parse::<f64>().ok());
            match (tick(11), tick(12)) {
                (Some(u), Some(s)) => (u + s) / 100.0,
                _ => f64::NAN,
            }
        }

        /// Waits for it to exit; a failure is an error.
        pub fn finish(&mut self) -> anyhow::Result<()> {
            let status = self.child.wait()?;
            if !status.success() {
                bail!("a taskman of the run ended with {status}");
            }
            Ok(())
        }
    }

    impl Drop for Child {
        fn drop(&mut self) {
            // A run that failed midway leaves no process behind.
            if matches!(self.child.try_wait(), Ok(None)) {
                let _ = self.child.kill();
                let _ = self.child.wait();
            }
        }
    }
}
