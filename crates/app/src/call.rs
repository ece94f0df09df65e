//! A command named by a string with its request as JSON: the entry point of the Python
//! module. The request is deserialised into the command's request type (a key the type
//! does not have is refused, naming it), run on a pool of its own with the call's options
//! and cancel token, and its output serialised.

use crate::{AppError, Cancel, Run, RunOptions, Silent};
use serde::Serialize;
use serde::de::DeserializeOwned;
use softfuse_design::surrogate::Surrogates;

/// The commands [`call_json`] serves.
pub const COMMANDS: [&str; 12] = [
    "qc",
    "size",
    "verify",
    "fold",
    "profile",
    "branch",
    "sweep",
    "plot",
    "report",
    "simulate",
    "characteristic",
    "law",
];

/// Runs `command` on the JSON object `request` and returns its output as JSON.
pub fn call_json(
    command: &str,
    request: &str,
    options: RunOptions,
    cancel: &Cancel,
) -> Result<String, AppError> {
    let cancel = cancel.clone();
    let command = command.to_string();
    let request = request.to_string();
    // The calculator's commands answer from the surrogates in microseconds: on the
    // caller's thread with the run's budget; the solver's get a pool of their own.
    let on_surrogates = matches!(command.as_str(), "qc" | "size" | "sweep");
    let work = move || {
        let run = Run::new(&Silent, &cancel);
        let surrogates = Surrogates::embedded();
        let out = (|| match command.as_str() {
            "qc" => document(&crate::design::qc(&parse(&request)?, surrogates)?),
            "size" => document(&crate::design::size(&parse(&request)?, surrogates)?),
            "verify" => document(&crate::design::verify(&parse(&request)?, surrogates, run)?),
            "fold" => document(&crate::fold::fold(&parse(&request)?, run)?),
            "profile" => document(&crate::profile::profile(
                &parse(&request)?,
                surrogates,
                run,
            )?),
            "branch" => document(&crate::branch::branch(&parse(&request)?, run)?),
            "sweep" => document(&crate::figures::sweep(&parse(&request)?)?),
            "plot" => document(&crate::figures::plot(&parse(&request)?)?),
            "report" => document(&crate::figures::report(&parse(&request)?, run)?),
            "simulate" => document(&crate::time::simulate(&parse(&request)?, run)?),
            "characteristic" => document(&crate::time::characteristic(&parse(&request)?, run)?),
            "law" => document(&crate::law::law(&parse(&request)?, surrogates, run)?),
            other => Err(AppError::Input(format!(
                "command: unknown `{other}`; expected one of {}",
                COMMANDS.join(", ")
            ))),
        })();
        out.map_err(|e| {
            if cancel.is_cancelled() {
                AppError::Cancelled
            } else {
                e
            }
        })
    };
    if on_surrogates {
        options.run_here(work)?
    } else {
        options.in_own_pool(work)?
    }
}

fn document<T: Serialize>(output: &T) -> Result<String, AppError> {
    serde_json::to_string(output).map_err(|e| AppError::Output(e.to_string()))
}

/// The request `text` as `T`, refusing a key `T` does not have: the keys of `T`
/// serialised back must include every key given.
fn parse<T: DeserializeOwned + Serialize>(text: &str) -> Result<T, AppError> {
    let given: serde_json::Map<String, serde_json::Value> = serde_json::from_str(text)
        .map_err(|e| AppError::Input(format!("request: not a JSON object ({e})")))?;
    let request: T = serde_json::from_value(serde_json::Value::Object(given.clone()))
        .map_err(|e| AppError::Input(format!("request: {e}")))?;
    let known = match serde_json::to_value(&request) {
        Ok(serde_json::Value::Object(m)) => m,
        _ => serde_json::Map::new(),
    };
    if let Some(unknown) = given.keys().find(|k| !known.contains_key(*k)) {
        return Err(AppError::Input(format!(
            "{unknown}: not an input of this command"
        )));
    }
    Ok(request)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn call(command: &str, request: &str) -> Result<serde_json::Value, AppError> {
        let text = call_json(command, request, RunOptions::default(), &Cancel::default())?;
        Ok(serde_json::from_str(&text).expect("the output is JSON"))
    }

    #[test]
    fn a_request_gives_the_commands_document() {
        let v = call("qc", r#"{"preset": "pnas-small", "gap": "120um"}"#).expect("qc runs");
        assert_eq!(v["inputs"]["gap"]["value"].as_f64(), Some(120e-6));
        let q = v["critical_flux"]["value"].as_f64().expect("a cutoff flux");
        assert!(q > 0.0 && q.is_finite());
    }

    #[test]
    fn an_unknown_key_a_wrong_type_and_an_unknown_command_are_input_errors() {
        let e = call("qc", r#"{"preset": "pnas-small", "gapp": "1um"}"#).expect_err("unknown key");
        assert!(e.is_input() && e.to_string().starts_with("gapp:"), "{e}");
        let e = call("qc", r#"{"samples": "many"}"#).expect_err("a string for a count");
        assert!(e.is_input() && e.to_string().contains("request:"), "{e}");
        let e = call("size", r#"{"parameter": "colour", "target": "1mL/min"}"#)
            .expect_err("no such parameter");
        assert!(e.is_input() && e.to_string().contains("colour"), "{e}");
        let e = call("qcc", "{}").expect_err("no such command");
        assert!(e.is_input() && e.to_string().contains("qc, size"), "{e}");
        let e = call("qc", "[1]").expect_err("not an object");
        assert!(e.is_input(), "{e}");
    }

    #[test]
    fn every_listed_command_is_served() {
        for command in COMMANDS {
            // An empty request is refused by the command itself (a missing input), not
            // as an unknown command.
            if let Err(e) = call(command, "{}") {
                assert!(!e.to_string().starts_with("command:"), "{command}: {e}");
            }
        }
    }

    #[test]
    fn a_request_refuses_what_the_command_line_refuses_before_running() {
        let both = r#"{"preset": "pnas-small", "bulk_modulus": "1GPa", "poisson": "0.49"}"#;
        assert!(
            call("qc", both)
                .expect_err("two compressibilities")
                .is_input()
        );
        let seed = r#"{"preset": "pnas-small", "seed": 3}"#;
        assert!(
            call("qc", seed)
                .expect_err("a seed without samples")
                .is_input()
        );
    }

    #[test]
    fn a_set_token_cancels_a_fold_at_its_first_report() {
        let cancel = Cancel::default();
        cancel.cancel();
        let e = call_json(
            "fold",
            r#"{"aspect": "8.57"}"#,
            RunOptions::default(),
            &cancel,
        )
        .expect_err("cancelled");
        assert!(matches!(e, AppError::Cancelled), "{e}");
    }

    #[test]
    fn a_calls_budget_is_its_own() {
        let mut tight = RunOptions::default();
        tight.budget.bytes = 1e6;
        let request = r#"{"aspect": "8.57", "no_error": true}"#;
        let e = call_json("fold", request, tight, &Cancel::default()).expect_err("over budget");
        assert!(e.to_string().contains("memory"), "{e}");
        let ok = call_json("fold", request, RunOptions::default(), &Cancel::default());
        assert!(ok.is_ok(), "{ok:?}");
    }
}
