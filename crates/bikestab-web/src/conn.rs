//! Connections: how many, how long a request may take to arrive, how large its head.
//!
//! A client that opens a connection and sends its request slowly, or not at all, holds
//! the connection's memory and a place; without bounds, 20,000 half-sent requests made
//! every new request time out and 9,000 partial 400 KB headers took 3.97 GB. So:
//!
//! * a request's head (request line and headers) must arrive within [`HEADER_TIMEOUT`]
//!   (the same for the wait for the next request on a kept-alive connection), else the
//!   connection is closed; a head over [`MAX_HEADER_BYTES`] is answered 431 and closed;
//! * a request's body must arrive within [`BODY_TIMEOUT`], else 408;
//! * at most [`MAX_CONNECTIONS`] connections are open at once. A new connection beyond
//!   the cap closes the oldest one that is not inside a request (a slow or idle client),
//!   so a new request is served however many slow clients wait; when every connection is
//!   inside a request, the new one is answered 503 with `Retry-After`.
//!
//! The memory of a connection is at most its head buffer and a task; it is freed when
//! the connection closes.

use axum::body::Body;
use axum::http::{header, StatusCode};
use axum::response::{IntoResponse, Response};
use hyper_util::rt::{TokioIo, TokioTimer};
use std::collections::HashMap;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};
use tokio::sync::{watch, Notify};

/// Most connections open at once.
pub const MAX_CONNECTIONS: usize = 512;
/// A request's head must arrive within this (a local browser sends it in microseconds).
pub const HEADER_TIMEOUT: Duration = Duration::from_secs(5);
/// A request's body (at most 1 MB) must arrive within this.
pub const BODY_TIMEOUT: Duration = Duration::from_secs(10);
/// Largest request head (request line and headers), bytes: 431 beyond.
pub const MAX_HEADER_BYTES: usize = 32 * 1024;
/// How long the server waits for open connections to finish when it stops.
const SHUTDOWN_GRACE: Duration = Duration::from_secs(5);

/// One open connection.
struct Open {
    opened: Instant,
    /// Requests being answered on it now (0 or 1 over HTTP/1.1 without pipelining).
    in_request: Arc<AtomicUsize>,
    close: Arc<Notify>,
}

/// The open connections of a server.
#[derive(Default)]
struct Registry {
    next: usize,
    open: HashMap<usize, Open>,
}

/// Decrements a counter when dropped.
struct Count(Arc<AtomicUsize>);
impl Drop for Count {
    fn drop(&mut self) {
        self.0.fetch_sub(1, Ordering::AcqRel);
    }
}

/// Reads a POST's body within [`BODY_TIMEOUT`] (408 beyond), at most the API's body cap
/// (413 beyond), before any route runs.
pub async fn body_in_time(req: axum::extract::Request, next: axum::middleware::Next) -> Response {
    let (parts, body) = req.into_parts();
    let read = axum::body::to_bytes(body, crate::api::MAX_BODY_BYTES);
    let bytes = match tokio::time::timeout(BODY_TIMEOUT, read).await {
        Err(_) => {
            let e = crate::api::ApiError::Timeout(format!(
                "the request body did not arrive within {} s (the most the server waits for a body)",
                BODY_TIMEOUT.as_secs()
            ));
            return crate::reply(e.reply());
        }
        Ok(Err(_)) => {
            return crate::reply(
                crate::api::ApiError::TooLarge(format!(
                    "the request body is over {} bytes (1 MB), the most the server reads, or was cut off",
                    crate::api::MAX_BODY_BYTES
                ))
                .reply(),
            )
        }
        Ok(Ok(b)) => b,
    };
    next.run(axum::extract::Request::from_parts(parts, Body::from(bytes)))
        .await
}

fn refuse_full() -> Response {
    let mut r = (
        StatusCode::SERVICE_UNAVAILABLE,
        [(header::CONTENT_TYPE, "application/json")],
        format!(
            r#"{{"error": "{MAX_CONNECTIONS} connections are open and every one is inside a request (at most {MAX_CONNECTIONS} at once): retry in {} s"}}"#,
            crate::work::RETRY_AFTER_S
        ),
    )
        .into_response();
    r.headers_mut().insert(
        header::RETRY_AFTER,
        header::HeaderValue::from(crate::work::RETRY_AFTER_S),
    );
    r
}

/// Serves `app` on `listener` with the bounds above until `shutdown` completes; then
/// stops accepting, lets open requests finish (at most 5 s) and returns.
pub async fn serve(
    listener: tokio::net::TcpListener,
    app: axum::Router,
    shutdown: impl std::future::Future<Output = ()> + Send + 'static,
) -> std::io::Result<()> {
    let registry = Arc::new(Mutex::new(Registry::default()));
    let (stop_tx, stop_rx) = watch::channel(false);
    let mut tasks = tokio::task::JoinSet::new();
    let mut shutdown = std::pin::pin!(shutdown);
    let mut builder = hyper::server::conn::http1::Builder::new();
    builder
        .timer(TokioTimer::new())
        .header_read_timeout(HEADER_TIMEOUT)
        .max_header_size(MAX_HEADER_BYTES)
        .max_buf_size(MAX_HEADER_BYTES);
    loop {
        while tasks.try_join_next().is_some() {}
        let stream = tokio::select! {
            r = listener.accept() => match r {
                Ok((s, _)) => s,
                Err(_) => {
                    // Out of descriptors or a connection reset before it was taken: wait
                    // a moment rather than spin.
                    tokio::time::sleep(Duration::from_millis(20)).await;
                    continue;
                }
            },
            _ = &mut shutdown => break,
        };
        let in_request = Arc::new(AtomicUsize::new(0));
        let close = Arc::new(Notify::new());
        let id = {
            let mut reg = registry.lock().unwrap_or_else(|p| p.into_inner());
            if reg.open.len() >= MAX_CONNECTIONS {
                let idle = reg
                    .open
                    .iter()
                    .filter(|(_, o)| o.in_request.load(Ordering::Acquire) == 0)
                    .min_by_key(|(_, o)| o.opened)
                    .map(|(k, _)| *k);
                match idle {
                    Some(k) => {
                        if let Some(o) = reg.open.remove(&k) {
                            o.close.notify_one();
                        }
                    }
                    None => {
                        drop(reg);
                        let svc = hyper::service::service_fn(|_req| async {
                            Ok::<_, std::convert::Infallible>(refuse_full())
                        });
                        let conn = builder.serve_connection(TokioIo::new(stream), svc);
                        tasks.spawn(async move {
                            let _ = tokio::time::timeout(HEADER_TIMEOUT, conn).await;
                        });
                        continue;
                    }
                }
            }
            reg.next += 1;
            let id = reg.next;
            reg.open.insert(
                id,
                Open {
                    opened: Instant::now(),
                    in_request: in_request.clone(),
                    close: close.clone(),
                },
            );
            id
        };
        let app = app.clone();
        let svc = hyper::service::service_fn(move |req| {
            in_request.fetch_add(1, Ordering::AcqRel);
            let count = Count(in_request.clone());
            let svc = hyper_util::service::TowerToHyperService::new(app.clone());
            async move {
                let r = hyper::service::Service::call(&svc, req).await;
                drop(count);
                r
            }
        });
        let conn = builder.serve_connection(TokioIo::new(stream), svc);
        let registry = registry.clone();
        let mut stop = stop_rx.clone();
        tasks.spawn(async move {
            let mut conn = std::pin::pin!(conn);
            tokio::select! {
                _ = conn.as_mut() => {}
                _ = close.notified() => {}
                _ = async { let _ = stop.wait_for(|s| *s).await.map(|_| ()); } => {
                    conn.as_mut().graceful_shutdown();
                    let _ = tokio::time::timeout(SHUTDOWN_GRACE, conn).await;
                }
            }
            registry
                .lock()
                .unwrap_or_else(|p| p.into_inner())
                .open
                .remove(&id);
        });
    }
    let _ = stop_tx.send(true);
    let _ = tokio::time::timeout(SHUTDOWN_GRACE + Duration::from_secs(1), async {
        while tasks.join_next().await.is_some() {}
    })
    .await;
    tasks.abort_all();
    Ok(())
}
