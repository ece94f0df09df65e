//! The README's examples of the design calculator are the binary's output: every
//! `$ softfuse qc ...` and `$ softfuse size ...` of a radial design in a console block is
//! run, and the lines shown under it (a `...` line skips output) appear in its output in
//! that order, each run of lines contiguous.

mod common;
use common::{softfuse, stderr, stdout};

/// The README's console blocks as (command, the lines shown under it).
fn examples() -> Vec<(String, Vec<String>)> {
    let readme = include_str!("../../../README.md");
    let mut out = Vec::new();
    let mut in_console = false;
    let mut current: Option<(String, Vec<String>)> = None;
    for line in readme.lines() {
        if line.starts_with("```") {
            in_console = !in_console && line == "```console";
            out.extend(current.take());
            continue;
        }
        if !in_console {
            continue;
        }
        if let Some(cmd) = line.strip_prefix("$ ") {
            out.extend(current.take());
            current = Some((cmd.to_string(), Vec::new()));
        } else if let Some((_, shown)) = current.as_mut() {
            shown.push(line.to_string());
        }
    }
    out
}

#[test]
fn the_readmes_design_examples_are_what_the_binary_prints() {
    let mut checked = 0;
    for (cmd, shown) in examples() {
        let words: Vec<&str> = cmd.split_whitespace().collect();
        let radial = matches!(words.get(1), Some(&"qc") | Some(&"size") | Some(&"sweep"))
            && !cmd.contains("--channel-");
        if words.first() != Some(&"softfuse") || !radial {
            continue;
        }
        let o = softfuse(&words[1..]);
        assert!(o.status.success(), "{cmd}: {}", stderr(&o));
        let printed: Vec<String> = stdout(&o).lines().map(str::to_string).collect();
        // Each run of shown lines between `...` is a contiguous run of the output, after
        // the previous run.
        let mut from = 0;
        for run in shown.split(|l| l == "...").filter(|r| !r.is_empty()) {
            let at = (from..=printed.len().saturating_sub(run.len()))
                .find(|&k| printed[k..k + run.len()] == *run)
                .unwrap_or_else(|| {
                    panic!(
                        "{cmd}: the README shows\n{}\nbut the binary prints\n{}",
                        run.join("\n"),
                        printed.join("\n")
                    )
                });
            from = at + run.len();
        }
        checked += 1;
    }
    assert!(checked >= 4, "the README's qc and size examples: {checked}");
}
