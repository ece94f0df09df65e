//! The `softfuse` binary: the command-line front end of [`softfuse_cli`].

use std::process::ExitCode;

fn main() -> ExitCode {
    // Like every Unix filter, end quietly when the reader of stdout goes away
    // (`softfuse simulate ... --csv | head`) instead of panicking on the broken pipe.
    #[cfg(unix)]
    // SAFETY: restoring the default disposition of SIGPIPE before any thread exists.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
    softfuse_app::return_large_blocks_to_the_system();
    softfuse_cli::main_with()
}
