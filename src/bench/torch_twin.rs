//! The PyTorch MiniUNet of `benches/mini_unet_torch.py`, started as a child process and stepped over
//! a pipe, so `bench train` can time both frameworks interleaved on the same machine.

use std::io::{BufRead, BufReader, Write};
use std::path::PathBuf;
use std::process::{Child, ChildStdin, ChildStdout, Command, Stdio};

use super::BenchError;

pub struct TorchTwin {
    child: Child,
    stdin: ChildStdin,
    stdout: BufReader<ChildStdout>,
    script: PathBuf,
    /// PyTorch's version, as the twin reports it.
    pub version: String,
}

impl TorchTwin {
    /// The twin script shipped in the repository.
    pub fn script() -> PathBuf {
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("benches/mini_unet_torch.py")
    }

    /// Starts `python` on the twin script and waits for its `ready <version>` line.
    pub fn start(python: &str) -> Result<Self, BenchError> {
        let script = Self::script();
        let err = |message: String| BenchError::Twin {
            script: script.clone(),
            message,
        };
        let mut child = Command::new(python)
            .arg(&script)
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::null())
            .spawn()
            .map_err(|e| err(format!("cannot start {python}: {e}")))?;
        let (Some(stdin), Some(stdout)) = (child.stdin.take(), child.stdout.take()) else {
            let _ = child.kill();
            return Err(err("no pipe to the child".into()));
        };
        let mut stdout = BufReader::new(stdout);
        let mut line = String::new();
        let read = stdout.read_line(&mut line);
        let Some(version) = line.trim().strip_prefix("ready ") else {
            let _ = child.kill();
            return Err(err(format!(
                "{python} could not run it (is torch installed?){}",
                read.err().map(|e| format!(": {e}")).unwrap_or_default()
            )));
        };
        let version = version.to_string();
        Ok(Self {
            child,
            stdin,
            stdout,
            script,
            version,
        })
    }

    /// Seconds the twin reports for one `train` or `infer` command.
    pub fn time(&mut self, command: &str) -> Result<f64, BenchError> {
        let script = self.script.clone();
        let err = |message: String| BenchError::Twin {
            script: script.clone(),
            message,
        };
        writeln!(self.stdin, "{command}")
            .and_then(|_| self.stdin.flush())
            .map_err(|e| err(format!("cannot send {command}: {e}")))?;
        let mut line = String::new();
        self.stdout
            .read_line(&mut line)
            .map_err(|e| err(format!("no answer to {command}: {e}")))?;
        line.trim()
            .parse()
            .map_err(|_| err(format!("answered {line:?} to {command}")))
    }
}

impl Drop for TorchTwin {
    fn drop(&mut self) {
        let _ = writeln!(self.stdin, "quit");
        let _ = self.child.wait();
    }
}
