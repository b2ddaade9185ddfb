//! `uav-track-master --serve`: flights from JSON lines on stdin (see `serve`);
//! `uav-track-master fly REQUEST.json` (or `-` for stdin): one flight, its answer on stdout.

use std::process::ExitCode;

use uav_track_master::serve::{serve, Server};

const USAGE: &str = "usage: uav-track-master --serve | uav-track-master fly REQUEST.json|-\n\
  --serve   read flight requests, one JSON object a line, from stdin; answer one line each\n\
  fly       fly one request (a JSON file, or - for stdin) and print the answer";

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match args
        .iter()
        .map(String::as_str)
        .collect::<Vec<_>>()
        .as_slice()
    {
        ["--serve"] => match serve() {
            Ok(()) => ExitCode::SUCCESS,
            Err(e) => {
                eprintln!("uav-track-master: {e}");
                ExitCode::FAILURE
            }
        },
        ["fly", path] => {
            let text = if *path == "-" {
                std::io::read_to_string(std::io::stdin())
            } else {
                std::fs::read_to_string(path)
            };
            let text = match text {
                Ok(t) => t,
                Err(e) => {
                    eprintln!("uav-track-master: {path}: {e}");
                    return ExitCode::from(2);
                }
            };
            let mut server = Server::default();
            let answer = server.handle(&text);
            server.close();
            println!("{answer}");
            if answer.get("error").is_some() {
                ExitCode::from(2)
            } else {
                ExitCode::SUCCESS
            }
        }
        ["--help"] | ["-h"] => {
            println!("{USAGE}");
            ExitCode::SUCCESS
        }
        _ => {
            eprintln!("{USAGE}");
            ExitCode::from(2)
        }
    }
}
