//! Every route of the server, through the router (no socket): the page and its assets,
//! the page's table, plots as SVG/PNG/JSON, the report, map jobs (progress, result,
//! cancel, 404, 429), and a slow request not blocking a fast one.

use axum::body::Body;
use axum::http::{Request, StatusCode};
use bikestab_web::{router, AppState, Initial};
use serde_json::{json, Value};
use tower::ServiceExt;

async fn call(
    app: &axum::Router,
    method: &str,
    path: &str,
    body: Value,
) -> (StatusCode, String, Vec<u8>) {
    let req = Request::builder()
        .method(method)
        .uri(path)
        .header("content-type", "application/json")
        .body(if body.is_null() {
            Body::empty()
        } else {
            Body::from(body.to_string())
        })
        .unwrap();
    let r = app.clone().oneshot(req).await.unwrap();
    let status = r.status();
    let ct = r
        .headers()
        .get("content-type")
        .map(|v| v.to_str().unwrap().to_string())
        .unwrap_or_default();
    let bytes = axum::body::to_bytes(r.into_body(), usize::MAX)
        .await
        .unwrap();
    (status, ct, bytes.to_vec())
}

fn app() -> axum::Router {
    router(AppState::new(vec![]))
}

#[tokio::test]
async fn page_assets_and_initial() {
    let a = app();
    for (path, ct) in [
        ("/", "text/html"),
        ("/app.js", "text/javascript"),
        ("/app.css", "text/css"),
    ] {
        let (s, c, body) = call(&a, "GET", path, Value::Null).await;
        assert_eq!(s, StatusCode::OK, "{path}");
        assert!(c.starts_with(ct), "{path}: {c}");
        assert!(!body.is_empty());
    }
    let (s, _, body) = call(&a, "GET", "/api/initial", Value::Null).await;
    assert_eq!(s, StatusCode::OK);
    let v: Value = serde_json::from_slice(&body).unwrap();
    assert_eq!(v["bicycles"][0]["name"], "baseline");
    // The bicycles given on the command line, in order.
    let a2 = router(AppState::new(vec![
        Initial {
            name: "my.toml".into(),
            text: Some("name = \"x\"".into()),
        },
        Initial {
            name: "short-trail".into(),
            text: None,
        },
    ]));
    let (_, _, body) = call(&a2, "GET", "/api/initial", Value::Null).await;
    let v: Value = serde_json::from_slice(&body).unwrap();
    assert_eq!(v["bicycles"][0]["text"], "name = \"x\"");
    assert_eq!(v["bicycles"][1]["name"], "short-trail");
    // Another method on a route answers JSON 405.
    let (s, c, body) = call(&a, "GET", "/api/indices", Value::Null).await;
    assert_eq!(s, StatusCode::METHOD_NOT_ALLOWED);
    assert!(c.starts_with("application/json"));
    assert!(String::from_utf8(body)
        .unwrap()
        .contains("POST /api/<command>"));
    // Unknown routes answer JSON 404.
    let (s, c, _) = call(&a, "GET", "/api/indices/extra", Value::Null).await;
    assert_eq!(s, StatusCode::NOT_FOUND);
    assert!(c.starts_with("application/json"));
}

/// The page's table: the rows of `bikestab indices` (one bicycle) or Table 7 with
/// differences (several), and the compare JSON itself.
#[tokio::test]
async fn workbench_table_is_the_comparison_grid() {
    let a = app();
    let (s, _, body) = call(
        &a,
        "POST",
        "/api/workbench/table",
        json!({"bicycles": ["baseline", "short-trail"]}),
    )
    .await;
    assert_eq!(s, StatusCode::OK, "{}", String::from_utf8_lossy(&body));
    let v: Value = serde_json::from_slice(&body).unwrap();
    assert_eq!(v["labels"], json!(["baseline", "short-trail"]));
    assert_eq!(v["unit"], "mph");
    let rows = v["rows"].as_array().unwrap();
    let range = rows
        .iter()
        .find(|r| {
            r[0].as_str()
                .unwrap()
                .starts_with("speed range for unconditional stability")
        })
        .unwrap();
    // Table 7: 10.72–16.90 mph for the baseline (the model's own Table 7 test holds the
    // published numbers; here the cell is the exporter's text of the same result).
    assert_eq!(range[1][0], "10.72–16.90");
    assert!(
        range[1][1].as_str().unwrap().contains('\n'),
        "a difference under the value"
    );
    let col: &Value = &v["compare"]["columns"][0];
    let ws = col["weave_speed_m_per_s"].as_f64().unwrap();
    assert!((ws / 0.44704 - 10.72).abs() < 0.005, "{ws}");
}

#[tokio::test]
async fn plots_report_and_every_format() {
    let a = app();
    let (s, c, body) = call(
        &a,
        "POST",
        "/api/plot",
        json!({"bicycles": ["baseline"], "kind": "root-locus", "width": 400, "height": 300}),
    )
    .await;
    assert_eq!(s, StatusCode::OK, "{}", String::from_utf8_lossy(&body));
    assert_eq!(c, "image/svg+xml");
    assert!(String::from_utf8(body).unwrap().starts_with("<svg"));
    let (s, c, body) = call(&a, "POST", "/api/plot", json!({"bicycles": ["baseline"], "kind": "bode", "format": "png", "width": 400, "height": 300})).await;
    assert_eq!(s, StatusCode::OK);
    assert_eq!(c, "image/png");
    assert_eq!(&body[1..4], b"PNG");
    let (s, _, body) = call(
        &a,
        "POST",
        "/api/plot",
        json!({"bicycles": ["baseline", "long-trail"], "kind": "design-chart", "format": "json"}),
    )
    .await;
    assert_eq!(s, StatusCode::OK);
    let v: Value = serde_json::from_slice(&body).unwrap();
    assert!(v["svg"].as_str().unwrap().contains("<svg"));
    assert!(!v["messages"].as_array().unwrap().is_empty());
    let (s, _, body) = call(
        &a,
        "POST",
        "/api/plot",
        json!({"bicycles": ["baseline"], "kind": "response", "speed": "14 mph", "format": "json"}),
    )
    .await;
    assert_eq!(s, StatusCode::OK, "{}", String::from_utf8_lossy(&body));
    let (s, c, body) = call(
        &a,
        "POST",
        "/api/report",
        json!({"bicycles": ["baseline", "short-trail"]}),
    )
    .await;
    assert_eq!(s, StatusCode::OK);
    assert!(c.starts_with("text/html"));
    assert!(String::from_utf8(body).unwrap().contains("<html"));
}

async fn poll(a: &axum::Router, id: u64) -> Value {
    for _ in 0..2000 {
        let (s, _, body) = call(a, "GET", &format!("/api/jobs/{id}"), Value::Null).await;
        assert_eq!(s, StatusCode::OK);
        let v: Value = serde_json::from_slice(&body).unwrap();
        if v["state"] != "running" {
            return v;
        }
        tokio::time::sleep(std::time::Duration::from_millis(20)).await;
    }
    panic!("job {id} did not finish");
}

/// A map runs as a job: it finishes with the SVG and the grid, or is cancelled; at most
/// two run at once; a finished job is answered once.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn map_jobs_finish_or_cancel() {
    let a = app();
    let small = json!({"bicycles": ["baseline"], "kind": "map", "x-steps": 6, "y-steps": 5});
    let (s, _, body) = call(&a, "POST", "/api/jobs/map", small).await;
    assert_eq!(s, StatusCode::ACCEPTED);
    let id = serde_json::from_slice::<Value>(&body).unwrap()["job"]
        .as_u64()
        .unwrap();
    let v = poll(&a, id).await;
    assert_eq!(v["state"], "done", "{v}");
    let csv = v["result"]["map_csv"].as_str().unwrap();
    assert_eq!(csv.lines().count(), 1 + 30, "a header and one row per cell");
    let (s, _, _) = call(&a, "GET", &format!("/api/jobs/{id}"), Value::Null).await;
    assert_eq!(s, StatusCode::NOT_FOUND, "answered once");
    // A large map, cancelled: it stops long before its 10,000 cells.
    let big = json!({"bicycles": ["baseline"], "kind": "map", "x-steps": 100, "y-steps": 100, "model": "calspan-full"});
    let (s, _, body) = call(&a, "POST", "/api/jobs/map", big.clone()).await;
    assert_eq!(s, StatusCode::ACCEPTED);
    let id = serde_json::from_slice::<Value>(&body).unwrap()["job"]
        .as_u64()
        .unwrap();
    let (_, _, body2) = call(&a, "POST", "/api/jobs/map", big.clone()).await;
    let id2 = serde_json::from_slice::<Value>(&body2).unwrap()["job"]
        .as_u64()
        .unwrap();
    // A third is refused while two run.
    let (s, _, _) = call(&a, "POST", "/api/jobs/map", big).await;
    assert_eq!(s, StatusCode::TOO_MANY_REQUESTS);
    // A fast request is answered while the maps run.
    let t = std::time::Instant::now();
    let (s, _, _) = call(&a, "POST", "/api/indices", json!({"bicycle": "baseline"})).await;
    assert_eq!(s, StatusCode::OK);
    let fast = t.elapsed();
    for k in [id, id2] {
        let (s, _, _) = call(&a, "DELETE", &format!("/api/jobs/{k}"), Value::Null).await;
        assert_eq!(s, StatusCode::OK);
    }
    for k in [id, id2] {
        let v = poll(&a, k).await;
        assert_eq!(v["state"], "cancelled", "{v}");
    }
    assert!(fast < std::time::Duration::from_secs(20), "{fast:?}");
    // Bad job requests: 400 at once; unknown job: 404.
    let (s, _, _) = call(
        &a,
        "POST",
        "/api/jobs/map",
        json!({"bicycles": ["baseline"], "kind": "map", "x": "wings"}),
    )
    .await;
    assert_eq!(
        s,
        StatusCode::ACCEPTED,
        "the parameter is checked by the analysis, as a failed job"
    );
    let (s, _, _) = call(
        &a,
        "POST",
        "/api/jobs/map",
        json!({"bicycles": ["nope"], "kind": "map"}),
    )
    .await;
    assert_eq!(s, StatusCode::BAD_REQUEST);
    let (s, _, _) = call(&a, "GET", "/api/jobs/999999", Value::Null).await;
    assert_eq!(s, StatusCode::NOT_FOUND);
}
