//! Workbench benchmark.
//!
//! 1. **One slider move, server side**: what the page asks for when a slider moves — the
//!    eigenvalues at 400 speeds and the indices of the reduced model — for a bicycle sent
//!    as TOML text whose trail changes every move: (a) through the API handlers exactly as
//!    a request runs (parse the body and the bicycle, compute, write the JSON), (b) the
//!    same analysis without the API (sweep written to a buffer + `indices`), and beside
//!    it (c) the indices by the grid method the exact boundaries replaced (a 400-speed
//!    sweep + `stability_indices_grid`). Median and 90th percentile of 200 moves.
//! 2. **Loopback load**: the server on 127.0.0.1 (2 worker threads, as `bikestab serve`),
//!    32 client threads × 50 `POST /api/indices` each on keep-alive connections, bounded
//!    by socket timeouts; throughput, p50/p99 latency, errors.
//!
//! `cargo bench -p bikestab-web --bench serve`

use bikestab_analysis as an;
use bikestab_web::api::{handle, workbench_table, Command};
use std::io::{BufRead, BufReader, Read, Write};
use std::time::{Duration, Instant};

fn percentile(sorted: &[f64], p: f64) -> f64 {
    let k = ((sorted.len() as f64 - 1.0) * p).round() as usize;
    sorted[k.min(sorted.len() - 1)]
}

fn stats(name: &str, mut ms: Vec<f64>) {
    ms.sort_by(|a, b| a.total_cmp(b));
    println!(
        "  {name:<58} median {:>7.3} ms   p90 {:>7.3} ms",
        percentile(&ms, 0.5),
        percentile(&ms, 0.9)
    );
}

fn slider_moves() {
    let base = bikestab_input::presets::find("baseline").unwrap().text;
    let moves = 200;
    // Trails 2.0 .. 4.0 in, as a slider drag would send them.
    let texts: Vec<String> = (0..moves)
        .map(|k| {
            base.replace(
                "trail = \"3.0 in\"",
                &format!("trail = \"{} in\"", 2.0 + 2.0 * k as f64 / moves as f64),
            )
        })
        .collect();
    println!("one slider move (baseline, trail 2..4 in, reduced model, 400 speeds + indices):");
    let mut api = Vec::new();
    for t in &texts {
        let sweep =
            serde_json::json!({"bicycle_toml": t, "bicycle_name": "bike.toml", "points": 400})
                .to_string();
        let table =
            serde_json::json!({"bicycles": [{"bicycle_toml": t, "bicycle_name": "bike.toml"}]})
                .to_string();
        let s = Instant::now();
        let a = handle(Command::Sweep, sweep.as_bytes());
        let b = workbench_table(table.as_bytes());
        api.push(s.elapsed().as_secs_f64() * 1e3);
        assert_eq!((a.status, b.status), (200, 200));
    }
    stats("(a) API: POST sweep (400) + POST workbench/table", api);
    let mut direct = Vec::new();
    let mut grid = Vec::new();
    for t in &texts {
        let s = Instant::now();
        let subject = an::Subject::from_text(t, "bike.toml").unwrap();
        let built = subject.build(subject.default_model()).unwrap();
        let d = subject.defaults();
        // The sweep as the API computes it (400 speeds, followed by continuity).
        let mut tracker = bikestab_model::modes::Tracker::new(&built.model).unwrap();
        let (lo, hi) = (d.si(d.sweep.0), d.si(d.sweep.1));
        let mut n = 0;
        for k in 0..400 {
            let v = lo + (hi - lo) * k as f64 / 399.0;
            n += tracker.advance_to(v).unwrap().roots.len();
        }
        let (settings, _) = an::indices::settings(&Default::default(), &d).unwrap();
        let ix = bikestab_model::indices::stability_indices(&built.model, &settings).unwrap();
        direct.push(s.elapsed().as_secs_f64() * 1e3);
        let s = Instant::now();
        let mut tracker = bikestab_model::modes::Tracker::new(&built.model).unwrap();
        for k in 0..400 {
            let v = lo + (hi - lo) * k as f64 / 399.0;
            n += tracker.advance_to(v).unwrap().roots.len();
        }
        let g = bikestab_model::indices::stability_indices_grid(&built.model, &settings).unwrap();
        grid.push(s.elapsed().as_secs_f64() * 1e3);
        assert!(n > 0 && ix.model == g.model);
    }
    stats(
        "(b) analysis: 400-speed sweep + indices (exact boundaries)",
        direct,
    );
    stats(
        "(c) beside it: 400-speed sweep + indices by the grid method",
        grid,
    );
}

/// One keep-alive connection: POSTs `body` to `path` `n` times; latencies (ms) and errors.
fn client(addr: std::net::SocketAddr, path: &str, body: &str, n: usize) -> (Vec<f64>, usize) {
    let mut lat = Vec::with_capacity(n);
    let mut errors = 0;
    let s = std::net::TcpStream::connect(addr).unwrap();
    s.set_read_timeout(Some(Duration::from_secs(30))).unwrap();
    s.set_write_timeout(Some(Duration::from_secs(30))).unwrap();
    let mut w = s.try_clone().unwrap();
    let mut r = BufReader::new(s);
    let req = format!(
        "POST {path} HTTP/1.1\r\nHost: {addr}\r\nContent-Type: application/json\r\nContent-Length: {}\r\n\r\n{body}",
        body.len()
    );
    for _ in 0..n {
        let t = Instant::now();
        if w.write_all(req.as_bytes()).is_err() {
            errors += 1;
            continue;
        }
        let mut status = String::new();
        if r.read_line(&mut status).is_err() || !status.starts_with("HTTP/1.1 200") {
            errors += 1;
            break;
        }
        let mut len = 0usize;
        for _ in 0..64 {
            let mut h = String::new();
            if r.read_line(&mut h).is_err() {
                errors += 1;
                break;
            }
            if h == "\r\n" {
                break;
            }
            if let Some(v) = h.to_ascii_lowercase().strip_prefix("content-length:") {
                len = v.trim().parse().unwrap_or(0);
            }
        }
        let mut buf = vec![0u8; len];
        if r.read_exact(&mut buf).is_err() {
            errors += 1;
            break;
        }
        lat.push(t.elapsed().as_secs_f64() * 1e3);
    }
    (lat, errors)
}

fn load() {
    let rt = tokio::runtime::Builder::new_multi_thread()
        .worker_threads(2)
        .max_blocking_threads(8)
        .enable_all()
        .build()
        .unwrap();
    let listener = rt
        .block_on(tokio::net::TcpListener::bind("127.0.0.1:0"))
        .unwrap();
    let addr = listener.local_addr().unwrap();
    assert!(addr.ip().is_loopback());
    let (stop, stopped) = tokio::sync::oneshot::channel::<()>();
    let server = rt.spawn(bikestab_web::serve_on(
        listener,
        bikestab_web::AppState::new(vec![]),
        async {
            let _ = stopped.await;
        },
    ));
    let (clients, each) = (32, 50);
    println!(
        "loopback load: {clients} clients x {each} POST /api/indices (baseline), 2 server threads:"
    );
    for (label, body) in [
        ("preset", "{\"bicycle\": \"baseline\"}".to_string()),
        (
            "TOML text",
            serde_json::json!({"bicycle_toml": bikestab_input::presets::find("baseline").unwrap().text}).to_string(),
        ),
    ] {
        let t = Instant::now();
        let handles: Vec<_> = (0..clients)
            .map(|_| {
                let body = body.clone();
                std::thread::spawn(move || client(addr, "/api/indices", &body, each))
            })
            .collect();
        let mut lat = Vec::new();
        let mut errors = 0;
        for h in handles {
            let (l, e) = h.join().unwrap();
            lat.extend(l);
            errors += e;
        }
        let wall = t.elapsed().as_secs_f64();
        lat.sort_by(|a, b| a.total_cmp(b));
        println!(
            "  bicycle as {label:<9}: {} requests in {wall:.2} s = {:.0} req/s; latency p50 {:.2} ms, p99 {:.2} ms, max {:.2} ms; errors {errors}",
            lat.len(),
            lat.len() as f64 / wall,
            percentile(&lat, 0.5),
            percentile(&lat, 0.99),
            lat.last().copied().unwrap_or(0.0)
        );
    }
    let _ = stop.send(());
    rt.block_on(server).unwrap().unwrap();
}

fn main() {
    // `cargo bench` passes `--bench`; nothing else is taken.
    slider_moves();
    load();
}
