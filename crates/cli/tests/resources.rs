//! End-to-end checks of what a solve costs: work over the memory or time budget refused
//! before it starts (with the estimate and the remedy), the error bar's reference mesh
//! giving way under a tight budget, and running out of memory said in words.

mod common;

use common::{refused, stderr, stdout, succeeds};
use serde_json::Value;

#[test]
fn out_of_memory_is_said_in_words() {
    let bin = assert_cmd::cargo::cargo_bin!("softfuse");
    let o = std::process::Command::new("bash")
        .args([
            "-c",
            &format!(
                "ulimit -v 80000; exec '{}' fold --aspect 8.57 --mesh xfine --no-error",
                bin.display()
            ),
        ])
        .output()
        .expect("bash runs");
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{e}");
    assert_eq!(e.trim_end().lines().count(), 1, "{e}");
    assert!(
        e.contains("out of memory for") && e.contains("coarser --mesh"),
        "{e}"
    );
    assert!(!e.contains("Generic("), "{e}");
}

/// Options accepted but unable to work are refused with the range that
/// works, in one line.
#[test]
fn work_beyond_the_budget_is_refused_before_it_starts() {
    for (args, needles) in [
        // A study at A = 100: its fourth mesh is estimated at 422 MB, over a 400 MB
        // budget; refused before the first mesh is solved.
        (
            &[
                "convergence",
                "--aspect",
                "100",
                "--mesh",
                "coarse",
                "--memory-budget",
                "400MB",
            ][..],
            &["mesh xfine at A = 100", "memory budget", "--memory-budget"][..],
        ),
        // At A = 1000 and spacing 0.1: estimated 7 s, over a 5 s budget.
        (
            &[
                "fold",
                "--aspect",
                "1000",
                "--mesh",
                "0.1",
                "--no-error",
                "--time-budget",
                "5s",
            ],
            &["time budget of 5 s", "--time-budget"],
        ),
        (
            &[
                "fold",
                "--aspect",
                "8.57",
                "--mesh",
                "fine",
                "--no-error",
                "--memory-budget",
                "40MB",
            ],
            &["mesh fine at A = 8.57", "estimated", "40 MB"],
        ),
        (
            &[
                "fold",
                "--aspect",
                "1000",
                "--mesh",
                "fine",
                "--time-budget",
                "2s",
            ],
            &["time budget of 2 s", "--time-budget"],
        ),
        (
            &["fold", "--aspect", "8", "--memory-budget", "lots"],
            &["memory-budget", "8GB"],
        ),
    ] {
        refused(args, 2, needles);
    }
    // The environment sets it too, and a raised budget lets the same run through.
    let bin = assert_cmd::cargo::cargo_bin!("softfuse");
    let o = std::process::Command::new(bin)
        .args(["fold", "--aspect", "8.57", "--mesh", "coarse", "--no-error"])
        .env("SOFTFUSE_MEMORY_BUDGET", "1MB")
        .output()
        .expect("runs");
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    succeeds(&[
        "fold",
        "--aspect",
        "8.57",
        "--mesh",
        "coarse",
        "--no-error",
        "--memory-budget",
        "200MB",
    ]);
    // With the error bar, a reference mesh over the budget gives way to the coarser one
    // (default 22 MB, fine 52 MB estimated).
    let o = succeeds(&[
        "fold",
        "--aspect",
        "8.57",
        "--mesh",
        "default",
        "--memory-budget",
        "40MB",
        "--json",
    ]);
    let v: Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert!(
        v["c_err_method"]
            .as_str()
            .is_some_and(|m| m.contains("coarser")),
        "{v}"
    );
}
