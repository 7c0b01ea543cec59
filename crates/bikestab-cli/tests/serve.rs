//! `bikestab serve`: its API answers exactly what the binary prints for the same request,
//! refuses what the binary refuses with the same message, and the server itself binds
//! 127.0.0.1, answers over a real socket and stops cleanly on Ctrl-C (SIGINT).

use bikestab_web::api::{handle, Command as Api, Reply};
use std::io::{BufRead, BufReader, Read, Write};
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

fn bikestab_in(dir: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_bikestab"))
        .args(args)
        .current_dir(dir)
        .env("RUST_BACKTRACE", "0")
        .output()
        .expect("run bikestab")
}

fn here() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn api(cmd: Api, body: serde_json::Value) -> Reply {
    handle(cmd, body.to_string().as_bytes())
}

/// The API's answer is byte for byte the CLI's standard output.
fn same(dir: &Path, cmd: Api, body: serde_json::Value, args: &[&str]) {
    let r = api(cmd, body.clone());
    let out = bikestab_in(dir, args);
    assert!(
        out.status.success(),
        "bikestab {args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert_eq!(
        r.status,
        200,
        "{body}: {}",
        String::from_utf8_lossy(&r.body)
    );
    assert_eq!(
        String::from_utf8_lossy(&r.body),
        String::from_utf8_lossy(&out.stdout),
        "API {} {body} differs from bikestab {args:?}",
        cmd.name()
    );
}

#[test]
fn every_command_answers_what_the_cli_prints() {
    use serde_json::json;
    let d = here();
    same(
        &d,
        Api::Presets,
        json!({}),
        &["presets", "--format", "json"],
    );
    same(
        &d,
        Api::Show,
        json!({"bicycle": "baseline", "units": "metric"}),
        &["show", "baseline", "--units", "metric", "--format", "json"],
    );
    same(
        &d,
        Api::Show,
        json!({"bicycle": "long-trail", "format": "toml"}),
        &["show", "long-trail", "--format", "toml"],
    );
    same(
        &d,
        Api::Roots,
        json!({"bicycle": "benchmark", "speed": "5 m/s"}),
        &["roots", "benchmark", "--speed", "5 m/s", "--format", "json"],
    );
    same(
        &d,
        Api::Sweep,
        json!({"bicycle": "short-trail", "from": "4 mph", "to": "24 mph", "points": 6, "model": "calspan-full"}),
        &[
            "sweep",
            "short-trail",
            "--from",
            "4 mph",
            "--to",
            "24 mph",
            "--points",
            "6",
            "--model",
            "calspan-full",
            "--format",
            "json",
        ],
    );
    same(
        &d,
        Api::Sweep,
        json!({"bicycle": "baseline", "points": "400", "format": "csv"}),
        &["sweep", "baseline", "--points", "400", "--format", "csv"],
    );
    same(
        &d,
        Api::Indices,
        json!({"bicycle": "baseline"}),
        &["indices", "baseline", "--format", "json"],
    );
    same(
        &d,
        Api::Indices,
        json!({"bicycle": "baseline", "model": "calspan-full", "eval_speed": "20 km/h", "speed-unit": "km/h"}),
        &[
            "indices",
            "baseline",
            "--model",
            "calspan-full",
            "--eval-speed",
            "20 km/h",
            "--speed-unit",
            "km/h",
            "--format",
            "json",
        ],
    );
    same(
        &d,
        Api::Indices,
        json!({"bicycle": "baseline", "format": "csv"}),
        &["indices", "baseline", "--format", "csv"],
    );
    same(
        &d,
        Api::Gains,
        json!({"bicycle": "baseline", "speed": "10 mph"}),
        &["gains", "baseline", "--speed", "10 mph", "--format", "json"],
    );
    same(
        &d,
        Api::Tf,
        json!({"bicycle": "baseline", "speed": "12 mph", "input": "lean", "output": "roll", "model": "calspan-full"}),
        &[
            "tf",
            "baseline",
            "--speed",
            "12 mph",
            "--input",
            "lean",
            "--output",
            "roll",
            "--model",
            "calspan-full",
            "--format",
            "json",
        ],
    );
    same(
        &d,
        Api::Compare,
        json!({"bicycles": ["benchmark"], "model": ["whipple", "calspan-full", "calspan-reduced"]}),
        &[
            "compare",
            "benchmark",
            "--model",
            "whipple,calspan-full,calspan-reduced",
            "--format",
            "json",
        ],
    );
    same(
        &d,
        Api::Compare,
        json!({"bicycles": ["baseline", "short-trail", "long-trail"], "format": "table", "layout": "columns"}),
        &[
            "compare",
            "baseline",
            "short-trail",
            "long-trail",
            "--layout",
            "columns",
        ],
    );
    same(
        &d,
        Api::Simulate,
        json!({"bicycle": "baseline", "speed": "14 mph", "input": "lean", "samples": 101, "model": "calspan-full"}),
        &[
            "simulate",
            "baseline",
            "--speed",
            "14 mph",
            "--input",
            "lean",
            "--samples",
            "101",
            "--model",
            "calspan-full",
            "--format",
            "json",
        ],
    );
    same(
        &d,
        Api::Convert,
        json!({"bicycle": "benchmark", "to": "calspan"}),
        &["convert", "benchmark", "--to", "calspan"],
    );
    same(
        &d,
        Api::Modes,
        json!({"bicycle": "baseline", "speed": "12 mph", "model": "calspan-full"}),
        &[
            "modes",
            "baseline",
            "--speed",
            "12 mph",
            "--model",
            "calspan-full",
            "--format",
            "json",
        ],
    );
    same(
        &d,
        Api::Sensitivity,
        json!({"bicycle": "baseline", "index": "weave_speed"}),
        &[
            "sensitivity",
            "baseline",
            "--index",
            "weave_speed",
            "--format",
            "json",
        ],
    );
    same(
        &d,
        Api::Uncertainty,
        json!({"bicycle": "baseline", "sigma": ["trail=0.1 in"], "samples": 200, "seed": 7}),
        &[
            "uncertainty",
            "baseline",
            "--sigma",
            "trail=0.1 in",
            "--samples",
            "200",
            "--seed",
            "7",
            "--format",
            "json",
        ],
    );
    // `check` exits 1 when the design fails; its JSON is printed all the same.
    let r = api(Api::Check, json!({"bicycle": "short-trail"}));
    assert_eq!(r.status, 200);
    let out = bikestab_in(&d, &["check", "short-trail", "--format", "json"]);
    assert_eq!(
        String::from_utf8_lossy(&r.body),
        String::from_utf8_lossy(&out.stdout)
    );
    let criteria = "[[criterion]]\nindex = \"weave_speed\"\nmax = \"12 mph\"\n";
    let dir = std::env::temp_dir().join(format!("bikestab-serve-crit-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("criteria.toml"), criteria).unwrap();
    let r = api(
        Api::Check,
        json!({"bicycle": "baseline", "criteria_toml": criteria}),
    );
    let out = bikestab_in(
        &dir,
        &[
            "check",
            "baseline",
            "--criteria",
            "criteria.toml",
            "--format",
            "json",
        ],
    );
    assert_eq!(
        String::from_utf8_lossy(&r.body),
        String::from_utf8_lossy(&out.stdout),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    // `improve` answers the CLI's JSON (the CLI also writes the file; the server only
    // answers it, in "file").
    same(
        &dir,
        Api::Improve,
        json!({"bicycle": "short-trail", "vary": "trail", "within": ["trail=0.5 in..5 in"]}),
        &[
            "improve",
            "short-trail",
            "--vary",
            "trail",
            "--within",
            "trail=0.5 in..5 in",
            "-o",
            "better.toml",
            "--format",
            "json",
        ],
    );
    let _ = std::fs::remove_dir_all(&dir);
    same(
        &d,
        Api::New,
        json!({"template": "road"}),
        &["new", "--template", "road"],
    );
}

/// A bicycle sent as text answers what the CLI prints for the same file (its name is the
/// file's name: the origin and label agree), in every format the loader reads.
#[test]
fn bicycles_as_text_answer_as_files() {
    use serde_json::json;
    let dir = std::env::temp_dir().join(format!("bikestab-serve-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let toml = bikestab_input::presets::find("soft-tyres").unwrap().text;
    std::fs::write(dir.join("my-bike.toml"), toml).unwrap();
    same(
        &dir,
        Api::Indices,
        json!({"bicycle_toml": toml, "bicycle_name": "my-bike.toml", "model": "calspan-full"}),
        &[
            "indices",
            "my-bike.toml",
            "--model",
            "calspan-full",
            "--format",
            "json",
        ],
    );
    same(
        &dir,
        Api::Compare,
        json!({"bicycles": ["baseline", {"bicycle_toml": toml, "bicycle_name": "my-bike.toml"}]}),
        &["compare", "baseline", "my-bike.toml", "--format", "json"],
    );
    let data = here().join("../bikestab-input/tests/data/bicycleparameters");
    for (file, format) in [
        ("BrowserBenchmark.txt", "bicycleparameters"),
        ("benchmark-benchmark.yml", "yaml"),
    ] {
        let text = std::fs::read_to_string(data.join(file)).unwrap();
        std::fs::write(dir.join(file), &text).unwrap();
        same(
            &dir,
            Api::Indices,
            json!({"bicycle_text": text, "bicycle_format": format, "bicycle_name": file}),
            &["indices", file, "--format", "json"],
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// Errors: 400 with the CLI's own message for a bad option, 422 for a bicycle that fails
/// validation, never a 500; the server reads no file a request names.
#[test]
fn errors_are_the_clis_with_a_status() {
    use serde_json::json;
    let d = here();
    let cli_error = |args: &[&str]| {
        let out = bikestab_in(&d, args);
        assert!(!out.status.success());
        let e = String::from_utf8(out.stderr).unwrap();
        e.trim().strip_prefix("error: ").unwrap().to_string()
    };
    let err = |r: &Reply| -> String {
        let v: serde_json::Value = serde_json::from_slice(&r.body).unwrap();
        v["error"].as_str().unwrap().to_string()
    };
    let cases: Vec<(Api, serde_json::Value, Vec<&str>, u16)> = vec![
        (
            Api::Roots,
            json!({"bicycle": "baseline", "speed": "fast"}),
            vec!["roots", "baseline", "--speed", "fast"],
            400,
        ),
        (
            Api::Roots,
            json!({"bicycle": "baseline", "speed": "0 mph"}),
            vec!["roots", "baseline", "--speed", "0 mph"],
            400,
        ),
        (
            Api::Indices,
            json!({"bicycle": "baseline", "max-speed": "-3 mph"}),
            vec!["indices", "baseline", "--max-speed", "-3 mph"],
            400,
        ),
        (
            Api::Roots,
            json!({"bicycle": "baseline", "speed": "5 m/s", "model": "whipple"}),
            vec![
                "roots", "baseline", "--speed", "5 m/s", "--model", "whipple",
            ],
            400,
        ),
        (
            Api::Sweep,
            json!({"bicycle": "baseline", "points": 0}),
            vec!["sweep", "baseline", "--points", "0"],
            400,
        ),
    ];
    for (cmd, body, args, status) in cases {
        let r = api(cmd, body.clone());
        assert_eq!(r.status, status, "{body}: {}", err(&r));
        assert_eq!(err(&r), cli_error(&args), "{body}");
    }
    // A bicycle that fails validation: 422, the loader's message (the CLI's for the file).
    let bad = bikestab_input::presets::find("baseline")
        .unwrap()
        .text
        .replace(
            "total_weight = \"200.8 lbf\"",
            "total_weight = \"-200.8 lbf\"",
        );
    let r = api(
        Api::Indices,
        json!({"bicycle_toml": bad, "bicycle_name": "bad.toml"}),
    );
    assert_eq!(r.status, 422, "{}", err(&r));
    let dir = std::env::temp_dir().join(format!("bikestab-serve-bad-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("bad.toml"), &bad).unwrap();
    let out = bikestab_in(&dir, &["indices", "bad.toml"]);
    assert_eq!(
        format!("error: {}\n", err(&r)),
        String::from_utf8(out.stderr).unwrap()
    );
    let _ = std::fs::remove_dir_all(&dir);
    // Unknown keys, wrong types, malformed JSON, caps: 400, each naming what is wrong.
    for (cmd, body, says) in [
        (
            Api::Indices,
            "{\"bicycle\": \"baseline\", \"speed\": \"1 mph\"}",
            "unknown option `speed`",
        ),
        (Api::Indices, "{\"bicycle\": ", "not valid JSON"),
        (Api::Indices, "[1]", "must be a JSON object"),
        (Api::Indices, "{}", "give the bicycle"),
        (Api::Indices, "{\"bicycle\": 3}", "must be a string"),
        (
            Api::Sweep,
            "{\"bicycle\": \"baseline\", \"points\": 10001}",
            "at most 10000",
        ),
        (
            Api::Simulate,
            "{\"bicycle\": \"baseline\", \"speed\": \"5 m/s\", \"samples\": 100001}",
            "at most 100000",
        ),
        (
            Api::Plot,
            "{\"bicycles\": [\"baseline\"], \"kind\": \"map\", \"x-steps\": 101, \"y-steps\": 100}",
            "at most 10000 cells",
        ),
        (
            Api::Plot,
            "{\"bicycles\": [\"baseline\"], \"kind\": \"eigenvalues\", \"width\": 9000}",
            "from 200 to 4000 px",
        ),
        (
            Api::Plot,
            "{\"bicycles\": [\"baseline\"], \"kind\": \"design-chart\", \"rule\": \"/etc/passwd\"}",
            "reads no files",
        ),
        (
            Api::Indices,
            "{\"bicycle_text\": \"x\", \"bicycle_format\": \"docx\"}",
            "not one of toml",
        ),
    ] {
        let r = handle(cmd, body.as_bytes());
        assert_eq!(r.status, 400, "{body}: {}", err(&r));
        assert!(err(&r).contains(says), "{body}: {}", err(&r));
    }
    let many: Vec<&str> = vec!["baseline"; 17];
    let r = api(Api::Compare, json!({ "bicycles": many }));
    assert_eq!(r.status, 400);
    assert!(err(&r).contains("at most 16"), "{}", err(&r));
    // No file is read: a path to an existing bicycle file, or any file, is not a preset.
    for path in [
        here().join("../bikestab-input/presets/baseline.toml"),
        PathBuf::from("/etc/hostname"),
    ] {
        let r = api(Api::Indices, json!({ "bicycle": path.to_string_lossy() }));
        assert_eq!(r.status, 400, "{}", err(&r));
        assert!(err(&r).contains("reads no files"), "{}", err(&r));
        let r = api(
            Api::Compare,
            json!({ "bicycles": ["baseline", path.to_string_lossy()] }),
        );
        assert_eq!(r.status, 400, "{}", err(&r));
    }
    // A text's name is a label only: a name that is a path to a file does not read it.
    let r = api(
        Api::Indices,
        json!({"bicycle_toml": bikestab_input::presets::find("baseline").unwrap().text, "bicycle_name": "/etc/hostname"}),
    );
    assert_eq!(r.status, 200, "{}", err(&r));
    let v: serde_json::Value = serde_json::from_slice(&r.body).unwrap();
    assert_eq!(v["bicycle"], "Schwinn Suburban, 22 in (Calspan Table 6)");
}

fn http(addr: &str, method: &str, path: &str, body: &str) -> (u16, String) {
    let mut s = std::net::TcpStream::connect(addr).unwrap();
    write!(
        s,
        "{method} {path} HTTP/1.1\r\nHost: {addr}\r\nContent-Type: application/json\r\nContent-Length: {}\r\nConnection: close\r\n\r\n{body}",
        body.len()
    )
    .unwrap();
    let mut text = String::new();
    s.read_to_string(&mut text).unwrap();
    let status = text[9..12].parse().unwrap();
    let body = text.split_once("\r\n\r\n").map(|x| x.1).unwrap_or("");
    (status, body.to_string())
}

/// The real server: listens on 127.0.0.1 (port 0: a free one), prints its URL, serves the
/// page and the API, answers 404/413 as JSON, and exits 0 on SIGINT.
#[cfg(unix)]
#[test]
fn serve_binds_loopback_and_stops_on_ctrl_c() {
    let mut child = Command::new(env!("CARGO_BIN_EXE_bikestab"))
        .args(["serve", "--port", "0"])
        .env("RUST_BACKTRACE", "0")
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut lines = BufReader::new(child.stdout.take().unwrap()).lines();
    let first = lines.next().unwrap().unwrap();
    let url = first
        .split_whitespace()
        .find(|w| w.starts_with("http://"))
        .unwrap()
        .to_string();
    assert!(url.starts_with("http://127.0.0.1:"), "{first}");
    let addr = url.trim_start_matches("http://").trim_end_matches('/');
    let (st, page) = http(addr, "GET", "/", "");
    assert_eq!(st, 200);
    assert!(page.contains("id=\"indices\""));
    // Nothing from the network: no absolute URL in the page or its script.
    for asset in ["/", "/app.js", "/app.css"] {
        let (st, text) = http(addr, "GET", asset, "");
        assert_eq!(st, 200);
        assert!(
            !text.contains("https://") && !text.contains("src=\"http"),
            "{asset}"
        );
    }
    let (st, body) = http(addr, "POST", "/api/indices", "{\"bicycle\": \"baseline\"}");
    assert_eq!(st, 200);
    let cli = bikestab_in(&here(), &["indices", "baseline", "--format", "json"]);
    assert_eq!(body.as_bytes(), cli.stdout.as_slice());
    let (st, body) = http(addr, "GET", "/nothing-here", "");
    assert_eq!(st, 404);
    assert!(body.contains("\"error\""));
    let (st, body) = http(addr, "POST", "/api/nothing", "{}");
    assert_eq!(st, 404);
    assert!(body.contains("no command `nothing`"));
    let big = format!("{{\"bicycle_toml\": \"{}\"}}", "x".repeat(1 << 20));
    let (st, body) = http(addr, "POST", "/api/indices", &big);
    assert_eq!(st, 413);
    assert!(body.contains("1 MB"), "{body}");
    // A page elsewhere whose name resolves here (DNS rebinding) is refused.
    let mut s = std::net::TcpStream::connect(addr).unwrap();
    write!(
        s,
        "GET /api/initial HTTP/1.1\r\nHost: evil.example:80\r\nConnection: close\r\n\r\n"
    )
    .unwrap();
    let mut text = String::new();
    s.read_to_string(&mut text).unwrap();
    assert!(text.starts_with("HTTP/1.1 403"), "{text}");
    let (st, body) = http(addr, "GET", "/api/initial", "");
    assert_eq!(st, 200);
    assert!(body.contains("baseline"));
    let pid = child.id().to_string();
    assert!(Command::new("kill")
        .args(["-INT", &pid])
        .status()
        .unwrap()
        .success());
    let status = child.wait().unwrap();
    assert!(status.success(), "{status:?}");
    assert_eq!(lines.next().unwrap().unwrap(), "stopped");
}

#[test]
fn the_nonlinear_bicycle_answers_what_the_cli_prints_within_bounds() {
    use serde_json::json;
    let d = here();
    // POST /api/state: the CLI's JSON (and its table), byte for byte.
    let state = json!({
        "bicycle": "benchmark",
        "lean": "0.6206670416476966 rad",
        "steer": "-0.2311385135743 rad",
        "lean-rate": "-0.6068425835418 rad/s",
        "steer_rate": "-0.4859824687093 rad/s",
        "rear-wheel-rate": "-8.912989661489 rad/s",
    });
    let args = [
        "state",
        "benchmark",
        "--lean",
        "0.6206670416476966 rad",
        "--steer",
        "-0.2311385135743 rad",
        "--lean-rate",
        "-0.6068425835418 rad/s",
        "--steer-rate",
        "-0.4859824687093 rad/s",
        "--rear-wheel-rate",
        "-8.912989661489 rad/s",
    ];
    let mut j = args.to_vec();
    j.extend(["--format", "json"]);
    same(&d, Api::State, state.clone(), &j);
    let mut t = state.clone();
    t["format"] = json!("table");
    same(&d, Api::State, t, &args);
    same(
        &d,
        Api::State,
        json!({"bicycle": "benchmark", "lean": "10 deg", "speed": "18 km/h", "steer-torque": "1 N*m", "hold-speed": true}),
        &[
            "state",
            "benchmark",
            "--lean",
            "10 deg",
            "--speed",
            "18 km/h",
            "--steer-torque",
            "1 N*m",
            "--hold-speed",
            "--format",
            "json",
        ],
    );
    // POST /api/simulate with "model": "whipple-nonlinear": a ride, and a fall in CSV.
    same(
        &d,
        Api::Simulate,
        json!({"bicycle": "benchmark", "model": "whipple-nonlinear", "speed": "5 m/s", "push": "50 N*s", "duration": "2 s", "samples": 51}),
        &[
            "simulate",
            "benchmark",
            "--model",
            "whipple-nonlinear",
            "--speed",
            "5 m/s",
            "--push",
            "50 N*s",
            "--duration",
            "2 s",
            "--samples",
            "51",
            "--format",
            "json",
        ],
    );
    same(
        &d,
        Api::Simulate,
        json!({"bicycle": "benchmark", "model": "whipple-nonlinear", "speed": "3 m/s", "push": "50 N*s", "fall-lean": "20 deg", "samples": 101, "format": "csv"}),
        &[
            "simulate",
            "benchmark",
            "--model",
            "whipple-nonlinear",
            "--speed",
            "3 m/s",
            "--push",
            "50 N*s",
            "--fall-lean",
            "20 deg",
            "--samples",
            "101",
        ],
    );
    // The linearised ride beside it: "linearised": true is --linearised.
    same(
        &d,
        Api::Simulate,
        json!({"bicycle": "benchmark", "model": "whipple-nonlinear", "speed": "3 m/s", "push": "10 N*s", "duration": "3 s", "samples": 61, "linearised": true}),
        &[
            "simulate",
            "benchmark",
            "--model",
            "whipple-nonlinear",
            "--speed",
            "3 m/s",
            "--push",
            "10 N*s",
            "--duration",
            "3 s",
            "--samples",
            "61",
            "--linearised",
            "--format",
            "json",
        ],
    );
    // Bounded on the server: samples, duration; a file is never read.
    for (body, needle) in [
        (
            json!({"bicycle": "benchmark", "model": "whipple-nonlinear", "speed": "5 m/s", "samples": 200000}),
            "--samples 200000: at most",
        ),
        (
            json!({"bicycle": "benchmark", "model": "whipple-nonlinear", "speed": "5 m/s", "duration": "120 s"}),
            "--duration 120 s: at most 60 s",
        ),
        (
            json!({"bicycle": "benchmark", "model": "whipple-nonlinear", "speed": "5 m/s", "torque-file": "/etc/passwd"}),
            "unknown option `torque-file`",
        ),
        (
            json!({"bicycle": "baseline", "model": "whipple-nonlinear", "speed": "5 m/s"}),
            "needs the benchmark parameters",
        ),
        (
            json!({"bicycle": "benchmark", "speed": "5 m/s", "push": "50 N*s"}),
            "`push` is not used by `simulate`",
        ),
    ] {
        let r = api(Api::Simulate, body.clone());
        assert_eq!(r.status, 400, "{body}");
        let text = String::from_utf8_lossy(&r.body);
        assert!(text.contains(needle), "{body}: {text}");
    }
    // A torque table travels as text.
    let r = api(
        Api::Simulate,
        json!({"bicycle": "benchmark", "model": "whipple-nonlinear", "speed": "5 m/s", "torque-csv": "0,0\n0.5,x\n", "duration": "1 s"}),
    );
    assert_eq!(r.status, 400);
    assert!(String::from_utf8_lossy(&r.body).contains("torque_csv: line 2"));
}
