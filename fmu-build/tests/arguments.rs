//! The command line (clap): every flag is listed by `--help`, and a bad argument is one line on
//! stderr with exit status 2, before anything is built.

use std::process::Command;

fn fmu_build(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_fmu-build"))
        .args(args)
        .output()
        .expect("runs fmu-build")
}

#[test]
fn help_lists_every_flag() {
    let out = fmu_build(&["--help"]);
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    for flag in [
        "--profile",
        "--out",
        "--skip-build",
        "--update-model-descriptions",
    ] {
        assert!(text.contains(flag), "{flag} missing from:\n{text}");
    }
}

#[test]
fn a_bad_argument_is_one_line_and_exit_status_2() {
    for args in [
        &["--bogus"][..],
        &["--profile"],
        &["--out"],
        &["stray"],
        &["--skip-build=yes"],
    ] {
        let out = fmu_build(args);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8(out.stderr).unwrap();
        assert_eq!(err.lines().count(), 1, "{args:?}: {err}");
        assert!(
            err.starts_with("fmu-build: ") && err.contains("(see --help)"),
            "{err}"
        );
        assert!(out.stdout.is_empty(), "{args:?}");
    }
}
