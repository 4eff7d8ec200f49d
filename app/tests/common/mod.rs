//! Shared by the link process tests: `taskman` children whose stdout JSON lines arrive on a
//! channel. Readiness comes from those lines (the `listening` line carries the port); the
//! timeouts here are failure guards only.

#![allow(dead_code, clippy::unwrap_used, clippy::expect_used)]

use std::io::{BufRead, BufReader, Read};
use std::process::{Child, Command, Stdio};
use std::sync::mpsc;
use std::thread::JoinHandle;
use std::time::Duration;

use serde_json::Value;

/// How long any one line may take before the test fails.
pub const GUARD: Duration = Duration::from_secs(90);

/// A `taskman` child process and its stdout lines, parsed.
pub struct Proc {
    /// The child (killed on drop).
    pub child: Child,
    lines: mpsc::Receiver<Value>,
    /// The reader of its stderr, when captured ([`Proc::spawn_capturing`]).
    stderr: Option<JoinHandle<String>>,
}

impl Proc {
    /// Runs `taskman ARGS` (its stderr goes to the test's).
    pub fn spawn(args: &[&str]) -> Self {
        Self::start(args, false)
    }

    /// Runs `taskman ARGS`, keeping its stderr for [`Proc::wait_stderr`].
    pub fn spawn_capturing(args: &[&str]) -> Self {
        Self::start(args, true)
    }

    fn start(args: &[&str], capture: bool) -> Self {
        let mut child = Command::new(env!("CARGO_BIN_EXE_taskman"))
            .args(args)
            // Masters and slaves of this test binary share a default pairing key, made by the
            // first of them, in a directory of their own (never the user's).
            .env("XDG_CONFIG_HOME", config_home())
            .stdout(Stdio::piped())
            .stderr(if capture {
                Stdio::piped()
            } else {
                Stdio::inherit()
            })
            .spawn()
            .expect("run taskman");
        let stderr = child.stderr.take().map(|mut err| {
            std::thread::spawn(move || {
                let mut text = String::new();
                let _ = err.read_to_string(&mut text);
                text
            })
        });
        let out = child.stdout.take().unwrap();
        let (tx, lines) = mpsc::channel();
        std::thread::spawn(move || {
            for line in BufReader::new(out).lines() {
                let Ok(line) = line else { break };
                let v: Value = serde_json::from_str(&line)
                    .unwrap_or_else(|e| panic!("not a JSON line ({e}): {line}"));
                if tx.send(v).is_err() {
                    break;
                }
            }
        });
        Self {
            child,
            lines,
            stderr,
        }
    }

    /// The next line.
    pub fn next(&self) -> Value {
        self.lines
            .recv_timeout(GUARD)
            .expect("a line before the guard timeout")
    }

    /// The address of the first (`listening`) line.
    pub fn listening(&self) -> String {
        let v = self.next();
        assert_eq!(v["event"], "listening", "{v}");
        v["addr"].as_str().unwrap().to_string()
    }

    /// Lines up to and including the first for which `stop` holds.
    pub fn until(&self, stop: impl Fn(&Value) -> bool) -> Vec<Value> {
        let mut all = Vec::new();
        loop {
            let v = self.next();
            let done = stop(&v);
            all.push(v);
            if done {
                return all;
            }
        }
    }

    /// The first line whose `event` is `event`.
    pub fn event(&self, event: &str) -> Value {
        self.until(|v| v["event"] == event).pop().unwrap()
    }

    /// Waits for the child to exit; returns its exit status and what it wrote to stderr
    /// (captured children only; the reader ends when the pipe closes).
    pub fn wait_stderr(&mut self) -> (std::process::ExitStatus, String) {
        let status = self.child.wait().unwrap();
        let text = self
            .stderr
            .take()
            .map(|h| h.join().unwrap())
            .unwrap_or_default();
        (status, text)
    }

    /// Waits for the child to exit successfully.
    pub fn wait_ok(&mut self) {
        let s = self.child.wait().unwrap();
        assert!(s.success(), "{s}");
    }
}

/// The `XDG_CONFIG_HOME` of the children: a temporary directory for this test binary.
pub fn config_home() -> &'static std::path::Path {
    static DIR: std::sync::OnceLock<tempfile::TempDir> = std::sync::OnceLock::new();
    DIR.get_or_init(|| tempfile::tempdir().expect("a temporary directory"))
        .path()
}

/// `taskman ARGS` run to its end, with the config directory of this test binary
/// ([`config_home`]), so that no test touches the user's.
pub fn taskman(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_taskman"))
        .args(args)
        .env("XDG_CONFIG_HOME", config_home())
        .output()
        .expect("run taskman")
}

/// `taskman master` on the synthetic operator (seed 3) performing `script`, JSON status lines,
/// then `extra`.
pub fn master_args<'a>(addr: &'a str, script: &'a str, extra: &[&'a str]) -> Vec<&'a str> {
    let mut args = vec![
        "master",
        "--connect",
        addr,
        "--input",
        "synthetic:3",
        "--script",
        script,
        "--json-status",
    ];
    args.extend_from_slice(extra);
    args
}

/// `taskman slave --listen 127.0.0.1:0 --json-status EXTRA…`, and the address it listens on.
pub fn slave(extra: &[&str]) -> (Proc, String) {
    let mut args = vec!["slave", "--listen", "127.0.0.1:0", "--json-status"];
    args.extend_from_slice(extra);
    let p = Proc::spawn(&args);
    let addr = p.listening();
    (p, addr)
}

/// The slave states an `exit` line lists, in the order they were entered.
pub fn states(exit: &Value) -> Vec<&str> {
    exit["states"]
        .as_array()
        .expect("an exit line lists states")
        .iter()
        .filter_map(Value::as_str)
        .collect()
}

impl Drop for Proc {
    fn drop(&mut self) {
        // Only our own child, by its handle.
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// The hands a session test runs on: the built-in one and, with the corpus
/// (`TASKMAN_HAND_CORPUS`), a URDF hand through the generic adapter (the right Allegro).
pub fn hands() -> Vec<String> {
    let mut hands = vec!["builtin:dlr_hit_hand".to_string()];
    match std::env::var_os("TASKMAN_HAND_CORPUS") {
        Some(dir) => hands.push(
            std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
                .join("..")
                .join(dir)
                .join("allegro_hand/allegro_hand_right.urdf")
                .to_string_lossy()
                .into_owned(),
        ),
        None => println!("skipped the corpus hand: TASKMAN_HAND_CORPUS is not set"),
    }
    hands
}

/// A free loopback port (bound, then released for Zenoh to listen on).
pub fn free_port() -> u16 {
    std::net::TcpListener::bind("127.0.0.1:0")
        .unwrap()
        .local_addr()
        .unwrap()
        .port()
}

/// A Zenoh router in this process, listening on a loopback port: the lab and its endpoint.
#[cfg(feature = "zenoh")]
pub fn router(lab: &str) -> (lab::Lab, String) {
    let ep = format!("tcp/127.0.0.1:{}", free_port());
    let r = lab::Lab::open(&lab::LabConfig {
        mode: lab::Mode::Router,
        listen: vec![ep.clone()],
        ..lab::LabConfig::new(lab)
    })
    .unwrap();
    (r, ep)
}
