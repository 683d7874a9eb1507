//! Running external commands for `pipe:`, external filters and `ssh` — only ever reached
//! after the caller enabled it.

use std::io::{self, Read, Write};
use std::process::{Child, ChildStdin, ChildStdout, Command, Stdio};

/// A command line run by the shell.
pub(crate) fn shell(cmd: &str) -> Command {
    let mut c = Command::new("sh");
    c.arg("-c").arg(cmd);
    c
}

/// `ssh [user@]host <remote command>`; BatchMode so that it never prompts.
pub(crate) fn ssh(user: Option<&str>, host: &str, remote: &str) -> Command {
    let mut c = Command::new("ssh");
    c.arg("-o").arg("BatchMode=yes");
    let target = match user {
        Some(u) => format!("{u}@{host}"),
        None => host.to_string(),
    };
    c.arg(target).arg(remote);
    c
}

/// Quotes a word for a POSIX shell.
pub(crate) fn shell_quote(word: &str) -> String {
    format!("'{}'", word.replace('\'', "'\\''"))
}

fn spawn(mut cmd: Command, name: &str, stdin: Stdio, stdout: Stdio) -> crate::Result<Child> {
    cmd.stdin(stdin)
        .stdout(stdout)
        .stderr(Stdio::inherit())
        .spawn()
        .map_err(|e| crate::Error::io(name, e))
}

/// Reads a child's standard output; at its end, a failed exit status is an error.
pub(crate) struct ChildReader {
    child: Child,
    stdout: ChildStdout,
    done: bool,
}

impl ChildReader {
    pub(crate) fn start(cmd: Command, name: &str) -> crate::Result<Self> {
        let mut child = spawn(cmd, name, Stdio::null(), Stdio::piped())?;
        let stdout = child
            .stdout
            .take()
            .ok_or_else(|| crate::Error::io(name, io::Error::other("no stdout")))?;
        Ok(ChildReader {
            child,
            stdout,
            done: false,
        })
    }
}

impl Read for ChildReader {
    fn read(&mut self, buf: &mut [u8]) -> io::Result<usize> {
        let n = self.stdout.read(buf)?;
        if n == 0 && !buf.is_empty() && !self.done {
            self.done = true;
            let status = self.child.wait()?;
            if !status.success() {
                return Err(io::Error::other(format!("command failed: {status}")));
            }
        }
        Ok(n)
    }
}

impl Drop for ChildReader {
    fn drop(&mut self) {
        if !self.done {
            let _ = self.child.kill();
            let _ = self.child.wait();
        }
    }
}

/// Writes to a child's standard input; [`ChildWriter::finish`] waits for it.
pub(crate) struct ChildWriter {
    child: Child,
    stdin: Option<ChildStdin>,
}

impl ChildWriter {
    pub(crate) fn start(cmd: Command, name: &str) -> crate::Result<Self> {
        let mut child = spawn(cmd, name, Stdio::piped(), Stdio::inherit())?;
        let stdin = child.stdin.take();
        Ok(ChildWriter { child, stdin })
    }

    pub(crate) fn finish(mut self) -> io::Result<()> {
        drop(self.stdin.take());
        let status = self.child.wait()?;
        if status.success() {
            Ok(())
        } else {
            Err(io::Error::other(format!("command failed: {status}")))
        }
    }
}

impl Write for ChildWriter {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        match &mut self.stdin {
            Some(s) => s.write(buf),
            None => Err(io::Error::from(io::ErrorKind::BrokenPipe)),
        }
    }

    fn flush(&mut self) -> io::Result<()> {
        match &mut self.stdin {
            Some(s) => s.flush(),
            None => Ok(()),
        }
    }
}

/// Runs `cmd` with `input` on its standard input and returns its standard output.
pub(crate) fn filter(cmd: Command, name: &str, input: &[u8]) -> crate::Result<Vec<u8>> {
    let mut child = spawn(cmd, name, Stdio::piped(), Stdio::piped())?;
    let mut stdin = child
        .stdin
        .take()
        .ok_or_else(|| crate::Error::io(name, io::Error::other("no stdin")))?;
    let data = input.to_vec();
    let feeder = std::thread::spawn(move || {
        let r = stdin.write_all(&data);
        drop(stdin);
        r
    });
    let out = child
        .wait_with_output()
        .map_err(|e| crate::Error::io(name, e))?;
    // A filter may legitimately stop reading early; only its exit status matters.
    let _ = feeder.join();
    if !out.status.success() {
        return Err(crate::Error::io(
            name,
            io::Error::other(format!("filter failed: {}", out.status)),
        ));
    }
    Ok(out.stdout)
}
