//! Slow clients, over real sockets on 127.0.0.1 (issue 25, item 5): with no read timeout,
//! no connection cap and hyper's 400 KB head buffer, 20,000 half-sent requests made every
//! new request time out, and 9,000 connections each holding a 400 KB partial header took
//! the server to 3.97 GB, still 3.92 GB after they closed. Now a head must arrive within
//! 5 s and a body within 10 s, a head is at most 32 KiB (431 beyond), at most 512
//! connections are open (a new one closes the oldest idle one), and the memory of a
//! connection is bounded and freed. (The numbers are the README's caps,
//! `bikestab_web::conn`.) Everything runs in one test: memory is measured for the whole
//! process, so no other test may open connections meanwhile.

use std::io::{Read, Write};
use std::net::TcpStream;
use std::time::{Duration, Instant};

const HEADER_TIMEOUT: Duration = Duration::from_secs(5);
const BODY_TIMEOUT: Duration = Duration::from_secs(10);
const MAX_HEADER_BYTES: usize = 32 * 1024;
const MAX_CONNECTIONS: usize = 512;

/// What the server sends before it closes, or `None` if the connection is still open
/// after `wait`.
fn until_closed(s: &mut TcpStream, wait: Duration) -> Option<String> {
    s.set_read_timeout(Some(wait)).unwrap();
    let mut text = Vec::new();
    match s.read_to_end(&mut text) {
        Ok(_) => Some(String::from_utf8_lossy(&text).into_owned()),
        // A reset after the server's answer or its close: closed.
        Err(e) if e.kind() == std::io::ErrorKind::ConnectionReset => {
            Some(String::from_utf8_lossy(&text).into_owned())
        }
        Err(_) => None,
    }
}

fn presets(addr: &str) -> (u16, Duration) {
    let t = Instant::now();
    let mut s = TcpStream::connect(addr).unwrap();
    write!(
        s,
        "POST /api/presets HTTP/1.1\r\nHost: {addr}\r\nContent-Type: application/json\r\nContent-Length: 2\r\nConnection: close\r\n\r\n{{}}"
    )
    .unwrap();
    let text = until_closed(&mut s, Duration::from_secs(30)).expect("an answer");
    (
        text.get(9..12).and_then(|c| c.parse().ok()).unwrap_or(0),
        t.elapsed(),
    )
}

/// A connection that has sent `head` (not a whole request head) and waits.
fn half_sent(addr: &str, head: &[u8]) -> TcpStream {
    let mut s = TcpStream::connect(addr).unwrap();
    s.set_write_timeout(Some(Duration::from_secs(5))).unwrap();
    // The server may close once it has seen too much: that is not an error here.
    let _ = s.write_all(head);
    s
}

fn rss_mib() -> f64 {
    let status = std::fs::read_to_string("/proc/self/status").unwrap();
    let kb: f64 = status
        .lines()
        .find_map(|l| l.strip_prefix("VmRSS:"))
        .and_then(|v| v.trim().trim_end_matches("kB").trim().parse().ok())
        .unwrap();
    kb / 1024.0
}

#[test]
fn slow_clients_are_timed_out_capped_and_their_memory_freed() {
    let rt = bikestab_web::runtime().unwrap();
    let listener = rt
        .block_on(tokio::net::TcpListener::bind("127.0.0.1:0"))
        .unwrap();
    let addr = listener.local_addr().unwrap().to_string();
    let (stop, stopped) = tokio::sync::oneshot::channel::<()>();
    let server = rt.spawn(bikestab_web::serve_on(
        listener,
        bikestab_web::AppState::new(vec![]),
        async {
            let _ = stopped.await;
        },
    ));
    assert_eq!(presets(&addr).0, 200);

    // Timeouts, side by side (each waits its bound; 5 s of margin for a loaded machine,
    // far below "never", which is what the server did before).
    let a = addr.clone();
    let head = std::thread::spawn(move || {
        let mut s = half_sent(
            &a,
            format!("POST /api/presets HTTP/1.1\r\nHost: {a}\r\n").as_bytes(),
        );
        let t = Instant::now();
        let closed = until_closed(&mut s, HEADER_TIMEOUT + Duration::from_secs(5));
        assert!(
            closed.is_some(),
            "a half-sent head still open after {:?}",
            t.elapsed()
        );
        let mut quiet = TcpStream::connect(&a).unwrap();
        let closed = until_closed(&mut quiet, HEADER_TIMEOUT + Duration::from_secs(5));
        assert!(
            closed.is_some(),
            "a connection that sends nothing still open"
        );
    });
    let a = addr.clone();
    let body = std::thread::spawn(move || {
        let mut s = half_sent(
            &a,
            format!("POST /api/presets HTTP/1.1\r\nHost: {a}\r\nContent-Type: application/json\r\nContent-Length: 100\r\n\r\n{{\"bicycle\"").as_bytes(),
        );
        let text = until_closed(&mut s, BODY_TIMEOUT + Duration::from_secs(5))
            .expect("a stalled body still open");
        assert!(text.starts_with("HTTP/1.1 408"), "{text}");
        assert!(text.contains("within 10 s"), "{text}");
    });

    // A head over the cap: 431 at once.
    let mut s = half_sent(
        &addr,
        format!(
            "POST /api/presets HTTP/1.1\r\nHost: {addr}\r\nX-Pad: {}\r\nContent-Length: 2\r\n\r\n{{}}",
            "a".repeat(MAX_HEADER_BYTES + 1000)
        )
        .as_bytes(),
    );
    let text = until_closed(&mut s, Duration::from_secs(10)).expect("a large head still open");
    assert!(text.starts_with("HTTP/1.1 431"), "{text}");

    // Memory: 300 connections each sending a 300 KB partial header. Held whole, that is
    // 88 MiB; bounded, each is closed at 32 KiB (9.4 MiB in all, if every one were held
    // at once). 40 MiB of growth leaves room for the allocator's slack and the tasks,
    // and is half of what the unbounded server holds.
    let before = rss_mib();
    let pad = format!(
        "POST /api/presets HTTP/1.1\r\nHost: {addr}\r\nX-Pad: {}",
        "b".repeat(300_000)
    );
    let big: Vec<TcpStream> = (0..300).map(|_| half_sent(&addr, pad.as_bytes())).collect();
    std::thread::sleep(Duration::from_secs(1));
    let during = rss_mib();
    assert!(
        during - before < 40.0,
        "{before:.1} MiB before, {during:.1} MiB with 300 large heads"
    );
    drop(big);
    std::thread::sleep(Duration::from_secs(1));
    let after = rss_mib();
    assert!(
        after - before < 40.0,
        "{before:.1} MiB before, {after:.1} MiB after they closed"
    );

    // The cap: 100 more half-sent requests than connections allowed, held open; new
    // requests are still answered, at once (each closes the oldest idle connection).
    // 1 s is ten times a loaded machine's worst for one preset list; the 20,000 of the
    // issue would need 40,000 descriptors in this one process.
    let held: Vec<TcpStream> = (0..MAX_CONNECTIONS + 100)
        .map(|_| {
            half_sent(
                &addr,
                format!("POST /api/presets HTTP/1.1\r\nHost: {addr}\r\n").as_bytes(),
            )
        })
        .collect();
    for _ in 0..3 {
        let (st, t) = presets(&addr);
        assert_eq!(st, 200);
        assert!(
            t < Duration::from_secs(1),
            "{t:?} with {} slow clients",
            held.len()
        );
    }
    drop(held);

    head.join().unwrap();
    body.join().unwrap();
    let _ = stop.send(());
    rt.block_on(server).unwrap().unwrap();
    rt.shutdown_timeout(Duration::from_secs(2));
}
