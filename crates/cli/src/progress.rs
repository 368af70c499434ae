//! Progress of long runs: after two seconds, a line on standard error per stage and every
//! few seconds — only when standard error is a terminal (scripts and logs stay quiet).

use std::io::IsTerminal;
use std::sync::mpsc::{Receiver, RecvTimeoutError, Sender, channel};
use std::time::{Duration, Instant};

/// Runs shorter than this show nothing.
const QUIET_FOR: Duration = Duration::from_secs(2);

/// How often a long stage says it is still running.
const EVERY: Duration = Duration::from_secs(5);

/// The progress of one command: [`Progress::stage`] names what it is doing now,
/// [`Progress::done`] (or dropping it) ends the reports.
pub(crate) struct Progress {
    tx: Option<Sender<Option<String>>>,
}

impl Progress {
    /// Starts reporting (on a terminal) with the first stage.
    pub(crate) fn start(stage: &str) -> Self {
        if !std::io::stderr().is_terminal() || crate::output::quiet() {
            return Self { tx: None };
        }
        let (tx, rx) = channel();
        let first = stage.to_string();
        std::thread::spawn(move || report(&rx, first));
        Self { tx: Some(tx) }
    }

    /// The stage now running.
    pub(crate) fn stage(&self, stage: &str) {
        if let Some(tx) = &self.tx {
            let _ = tx.send(Some(stage.to_string()));
        }
    }

    /// Ends the reports.
    pub(crate) fn done(mut self) {
        self.stop();
    }

    fn stop(&mut self) {
        if let Some(tx) = self.tx.take() {
            let _ = tx.send(None);
        }
    }
}

impl Drop for Progress {
    fn drop(&mut self) {
        self.stop();
    }
}

fn report(rx: &Receiver<Option<String>>, first: String) {
    use std::io::Write as _;
    let start = Instant::now();
    let mut stage = first;
    let mut shown: Option<Instant> = None;
    loop {
        let wait = match shown {
            None => QUIET_FOR.saturating_sub(start.elapsed()),
            Some(t) => EVERY.saturating_sub(t.elapsed()),
        };
        match rx.recv_timeout(wait) {
            Ok(Some(next)) => {
                stage = next;
                if shown.is_some() {
                    let _ = writeln!(
                        std::io::stderr(),
                        "ratmotion: {stage}… ({:.1} s)",
                        start.elapsed().as_secs_f64()
                    );
                    shown = Some(Instant::now());
                }
            }
            Ok(None) | Err(RecvTimeoutError::Disconnected) => return,
            Err(RecvTimeoutError::Timeout) => {
                let _ = writeln!(
                    std::io::stderr(),
                    "ratmotion: {stage}… ({:.1} s)",
                    start.elapsed().as_secs_f64()
                );
                shown = Some(Instant::now());
            }
        }
    }
}
