//! Caps of the API over a real socket on 127.0.0.1: a Bode plot's speed list is capped
//! like a plot's points (issue 25, item 3: one 1 MB body with 174,000 speeds took 84 s,
//! 8 GB of memory and answered 1.6 GB of SVG). The answer is a 400 naming the cap, at once.

use std::io::{Read, Write};
use std::time::{Duration, Instant};

fn post(addr: &str, path: &str, body: &str) -> (u16, String) {
    let mut s = std::net::TcpStream::connect(addr).unwrap();
    s.set_read_timeout(Some(Duration::from_secs(60))).unwrap();
    write!(
        s,
        "POST {path} HTTP/1.1\r\nHost: {addr}\r\nContent-Type: application/json\r\nContent-Length: {}\r\nConnection: close\r\n\r\n{body}",
        body.len()
    )
    .unwrap();
    let mut text = Vec::new();
    s.read_to_end(&mut text).unwrap();
    let text = String::from_utf8_lossy(&text).into_owned();
    let status = text[9..12].parse().unwrap();
    let body = text.split_once("\r\n\r\n").map(|x| x.1).unwrap_or("");
    (status, body.to_string())
}

fn bode(n: usize) -> String {
    let speeds: Vec<String> = (1..=n).map(|k| format!("{} mph", 5 + k % 20)).collect();
    serde_json::json!({"bicycle": "baseline", "kind": "bode", "speed": speeds}).to_string()
}

#[test]
fn a_bode_plot_takes_at_most_32_speeds() {
    let rt = tokio::runtime::Builder::new_multi_thread()
        .worker_threads(2)
        .enable_all()
        .build()
        .unwrap();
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
    let (st, body) = post(&addr, "/api/plot", &bode(33));
    assert_eq!(st, 400, "33 speeds: {}", &body[..body.len().min(300)]);
    assert!(
        body.contains("--speed") && body.contains("33 speeds") && body.contains("at most 32"),
        "{body}"
    );
    // The body: just under 1 MB of speeds, refused at once.
    let big = bode(70_000);
    assert!(big.len() < 1 << 20, "{}", big.len());
    let t = Instant::now();
    let (st, body) = post(&addr, "/api/plot", &big);
    assert_eq!(st, 400, "{}", &body[..body.len().min(300)]);
    assert!(body.contains("70000 speeds"), "{body}");
    assert!(body.len() < 1000, "{body}");
    assert!(t.elapsed() < Duration::from_secs(10), "{:?}", t.elapsed());
    // At the cap the plot is drawn.
    let (st, body) = post(&addr, "/api/plot", &bode(32));
    assert_eq!(st, 200, "{}", &body[..body.len().min(300)]);
    assert!(body.starts_with("<svg"));
    let _ = stop.send(());
    rt.block_on(server).unwrap().unwrap();
}
