//! Heavy work under load, over real sockets on 127.0.0.1 (issue 25, item 4): with 20 heavy
//! maps sent at once, `POST /api/presets` took 65.8 s (every blocking thread held a map,
//! the rest queued without bound), and a request whose client had gone kept computing.
//! Now heavy requests wait in a bounded queue (429 with `Retry-After` beyond it), small
//! requests are answered at once while the maps run, and a request whose client closed
//! its connection stops (waiting: never starts; running: at its next map cell).

use std::io::{Read, Write};
use std::net::TcpStream;
use std::time::{Duration, Instant};

/// Sends a POST on a fresh connection and returns the open stream.
fn send(addr: &str, path: &str, body: &str) -> TcpStream {
    let mut s = TcpStream::connect(addr).unwrap();
    write!(
        s,
        "POST {path} HTTP/1.1\r\nHost: {addr}\r\nContent-Type: application/json\r\nContent-Length: {}\r\nConnection: close\r\n\r\n{body}",
        body.len()
    )
    .unwrap();
    s
}

/// Reads the answer (head, body) within `wait`, or `None` if none came.
fn answer(s: &mut TcpStream, wait: Duration) -> Option<(u16, String, String)> {
    s.set_read_timeout(Some(wait)).unwrap();
    let mut text = Vec::new();
    match s.read_to_end(&mut text) {
        Ok(_) if text.len() >= 12 => {}
        _ => return None,
    }
    let text = String::from_utf8_lossy(&text).into_owned();
    let status = text[9..12].parse().ok()?;
    let (head, body) = text.split_once("\r\n\r\n").unwrap_or((&text, ""));
    Some((status, head.to_string(), body.to_string()))
}

fn map(steps: u32) -> String {
    serde_json::json!({"bicycle": "baseline", "kind": "map", "x-steps": steps, "y-steps": steps, "index": "onset-speed"})
        .to_string()
}

#[test]
fn heavy_work_is_queued_within_a_bound_and_dropped_with_its_client() {
    // The server's own runtime (2 workers, 8 blocking threads), as `bikestab serve` runs.
    let rt = bikestab_web::runtime().unwrap();
    let listener = rt
        .block_on(tokio::net::TcpListener::bind("127.0.0.1:0"))
        .unwrap();
    let addr = listener.local_addr().unwrap().to_string();
    let (stop, stopped) = tokio::sync::oneshot::channel::<()>();
    // Each map cell pauses 2 ms: a 10,000-cell map lasts at least 10 s on the two rayon
    // threads however fast the machine, longer than this test's measurements.
    let server = rt.spawn(bikestab_web::serve_on(
        listener,
        bikestab_web::AppState::with_map_pause(vec![], Duration::from_millis(2)),
        async {
            let _ = stopped.await;
        },
    ));

    // The load: 20 heavy maps at once.
    let mut heavy: Vec<TcpStream> = (0..20)
        .map(|_| send(&addr, "/api/plot", &map(100)))
        .collect();
    // Those beyond the queue are refused at once (a 429 takes no work: 10 s is only for
    // a loaded machine); the others are running or waiting, and answer nothing yet.
    let started = Instant::now();
    let mut busy = 0;
    let mut kept = Vec::new();
    for mut s in heavy.drain(..) {
        let left = Duration::from_secs(10).saturating_sub(started.elapsed());
        match answer(&mut s, left.max(Duration::from_millis(300))) {
            Some((st, head, body)) => {
                assert_eq!(st, 429, "{head}\n{body}");
                assert!(
                    head.to_ascii_lowercase().contains("retry-after: "),
                    "{head}"
                );
                assert!(body.contains("at most"), "{body}");
                busy += 1;
            }
            None => kept.push(s),
        }
    }
    let queued = bikestab_web::work::HEAVY_RUNNING + bikestab_web::work::HEAVY_WAITING;
    assert_eq!(busy, 20 - queued, "{busy} refused");
    assert_eq!(kept.len(), queued);

    // Small requests while the maps run: 15 in turn, each timed. The 90th percentile
    // must be under 100 ms: one preset list is microseconds of work, so only waiting
    // behind the maps could take that long; the percentile (not the maximum) leaves
    // room for one or two scheduling stalls on this shared 2-core machine.
    let mut times: Vec<Duration> = (0..15)
        .map(|_| {
            let t = Instant::now();
            let mut s = send(&addr, "/api/presets", "{}");
            let (st, _, body) = answer(&mut s, Duration::from_secs(120)).expect("presets");
            assert_eq!(st, 200, "{body}");
            t.elapsed()
        })
        .collect();
    times.sort();
    let p90 = times[13];
    eprintln!("presets under load: {times:?}");
    assert!(
        p90 < Duration::from_millis(100),
        "90th percentile {p90:?} of {times:?}"
    );

    // The clients go away: their maps stop (the waiting ones never start, the running
    // ones at their next cell), so a small map is answered at once. Without that it
    // would wait for the two running maps, 10 s or more; 5 s is the bound for a 100-cell
    // map (0.1 s of pauses on two threads) on a loaded machine.
    drop(kept);
    std::thread::sleep(Duration::from_millis(200));
    let t = Instant::now();
    let mut s = send(&addr, "/api/plot", &map(10));
    let (st, _, body) = answer(&mut s, Duration::from_secs(60)).expect("small map");
    assert_eq!(st, 200, "{}", &body[..body.len().min(300)]);
    assert!(t.elapsed() < Duration::from_secs(5), "{:?}", t.elapsed());

    let _ = stop.send(());
    rt.block_on(server).unwrap().unwrap();
    rt.shutdown_timeout(Duration::from_secs(2));
}
