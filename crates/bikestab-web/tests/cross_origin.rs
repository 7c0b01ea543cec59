//! Cross-site requests, over a real socket on 127.0.0.1 (what `curl` sends): a request
//! carrying another site's `Origin` is refused with 403 before it reaches a route (a
//! page elsewhere cannot start, cancel or read jobs, nor run an analysis), and every
//! POST must say `Content-Type: application/json` (415 otherwise), so a browser must
//! preflight a cross-site POST, and the preflight (`OPTIONS` with that `Origin`) is
//! refused too. The server's own page (same `Origin` as the `Host` it calls) and
//! clients that send no `Origin` (curl, scripts) are served.

use std::io::{Read, Write};
use std::time::Duration;

/// One request over a fresh connection: (status, head, body).
fn send(
    addr: &str,
    method: &str,
    path: &str,
    headers: &[(&str, &str)],
    body: &str,
) -> (u16, String, String) {
    let mut s = std::net::TcpStream::connect(addr).unwrap();
    s.set_read_timeout(Some(Duration::from_secs(30))).unwrap();
    let mut req = format!("{method} {path} HTTP/1.1\r\nHost: {addr}\r\nConnection: close\r\n");
    for (k, v) in headers {
        req.push_str(&format!("{k}: {v}\r\n"));
    }
    req.push_str(&format!("Content-Length: {}\r\n\r\n{body}", body.len()));
    s.write_all(req.as_bytes()).unwrap();
    let mut text = String::new();
    s.read_to_string(&mut text).unwrap();
    let status = text[9..12].parse().unwrap();
    let (head, body) = text.split_once("\r\n\r\n").unwrap_or((&text, ""));
    (status, head.to_string(), body.to_string())
}

const MAP: &str =
    r#"{"bicycle":"baseline","kind":"map","x-steps":100,"y-steps":100,"index":"onset-speed"}"#;
const EVIL: &str = "http://evil.example";

fn job_id(body: &str) -> u64 {
    let v: serde_json::Value = serde_json::from_str(body).unwrap();
    v["job"]
        .as_u64()
        .unwrap_or_else(|| panic!("no job id in {body}"))
}

#[test]
fn foreign_origins_and_non_json_posts_are_refused() {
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
    // Each map cell pauses 1 ms: a 10 000-cell map runs for seconds, so a map started by
    // the foreign page would still hold its slot when the user's own maps start.
    let server = rt.spawn(bikestab_web::serve_on(
        listener,
        bikestab_web::AppState::with_map_pause(vec![], Duration::from_millis(1)),
        async {
            let _ = stopped.await;
        },
    ));
    let json = ("Content-Type", "application/json");
    let evil = ("Origin", EVIL);

    // The issue's request, twice (both map slots): refused, no job runs.
    for _ in 0..2 {
        let (st, _, body) = send(
            &addr,
            "POST",
            "/api/jobs/map",
            &[evil, ("Content-Type", "text/plain")],
            MAP,
        );
        assert_eq!(st, 403, "{body}");
        assert!(body.contains("Origin http://evil.example"), "{body}");
    }
    // A foreign Origin is refused whatever the content type, on every route and method.
    for (method, path, body) in [
        ("POST", "/api/jobs/map", MAP),
        ("POST", "/api/indices", r#"{"bicycle":"baseline"}"#),
        ("GET", "/api/initial", ""),
        ("GET", "/api/jobs/1", ""),
        ("DELETE", "/api/jobs/1", ""),
        ("GET", "/", ""),
    ] {
        let (st, _, text) = send(&addr, method, path, &[evil, json], body);
        assert_eq!(st, 403, "{method} {path}: {text}");
    }
    // Other foreign origins: another port on this machine, another scheme, `null`
    // (a sandboxed frame or a file:// page).
    let port = addr.rsplit_once(':').unwrap().1;
    for origin in [
        format!(
            "http://127.0.0.1:{}",
            port.parse::<u16>().unwrap().wrapping_add(1)
        ),
        format!("https://{addr}"),
        format!("http://localhost:{port}"),
        "null".to_string(),
    ] {
        let (st, _, text) = send(
            &addr,
            "POST",
            "/api/indices",
            &[("Origin", &origin), json],
            r#"{"bicycle":"baseline"}"#,
        );
        assert_eq!(st, 403, "Origin {origin}: {text}");
    }
    // The preflight a browser sends for a cross-site JSON POST is refused, and grants
    // nothing.
    let (st, head, _) = send(
        &addr,
        "OPTIONS",
        "/api/jobs/map",
        &[
            evil,
            ("Access-Control-Request-Method", "POST"),
            ("Access-Control-Request-Headers", "content-type"),
        ],
        "",
    );
    assert_eq!(st, 403);
    assert!(
        !head.to_ascii_lowercase().contains("access-control-allow"),
        "{head}"
    );

    // A POST that is not JSON is refused, Origin or not (a simple cross-site request
    // cannot be application/json).
    for ct in [
        None,
        Some("text/plain"),
        Some("application/x-www-form-urlencoded"),
        Some("multipart/form-data; boundary=x"),
        Some("application/jsonx"),
    ] {
        let mut h = vec![];
        if let Some(c) = ct {
            h.push(("Content-Type", c));
        }
        let (st, _, body) = send(&addr, "POST", "/api/jobs/map", &h, MAP);
        assert_eq!(st, 415, "Content-Type {ct:?}: {body}");
        assert!(body.contains("application/json"), "{body}");
    }

    // The user's own page: same Origin as the Host it calls, JSON (with a charset too).
    let own = format!("http://{addr}");
    let (st, _, body) = send(
        &addr,
        "POST",
        "/api/indices",
        &[
            ("Origin", &own),
            ("Content-Type", "application/json; charset=utf-8"),
        ],
        r#"{"bicycle":"baseline"}"#,
    );
    assert_eq!(st, 200, "{body}");
    // Both map slots are still free for the user: nothing foreign started a job.
    let (st, _, a) = send(
        &addr,
        "POST",
        "/api/jobs/map",
        &[("Origin", &own), json],
        MAP,
    );
    assert_eq!(st, 202, "{a}");
    let (st, _, b) = send(&addr, "POST", "/api/jobs/map", &[json], MAP);
    assert_eq!(st, 202, "{b}");
    // A foreign page cannot cancel them.
    for id in [job_id(&a), job_id(&b)] {
        let (st, _, _) = send(&addr, "DELETE", &format!("/api/jobs/{id}"), &[evil], "");
        assert_eq!(st, 403);
        let (st, _, text) = send(&addr, "GET", &format!("/api/jobs/{id}"), &[], "");
        assert_eq!(st, 200);
        assert!(text.contains("\"running\""), "{text}");
        let (st, _, _) = send(
            &addr,
            "DELETE",
            &format!("/api/jobs/{id}"),
            &[("Origin", &own)],
            "",
        );
        assert_eq!(st, 200);
    }
    let _ = stop.send(());
    rt.block_on(server).unwrap().unwrap();
}
