//! The workbench in a real browser: headless Chromium driven through chromedriver
//! (WebDriver, fantoccini). Needs Debian's `chromium` and `chromium-driver`; `.ci/run`
//! installs them and runs this with `--ignored`. A screenshot of each state is written to
//! `target/screenshots/`.
//!
//! The scenario: load the page (the indices table shows the baseline's Table 7 values),
//! move the trail slider with the keyboard, type a trail and check the table and the
//! plot's stable band are what `/api/indices` gives for that trail, pin and compare,
//! reset to the pin, open a file with the file picker and another by drag-and-drop,
//! download the TOML and read it back, reload from the URL, draw a design map.

use bikestab_web::api::{handle, workbench_table, Command};
use fantoccini::{Client, ClientBuilder, Locator};
use serde_json::{json, Value};
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

const CHROMEDRIVER: &str = "/usr/bin/chromedriver";

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .canonicalize()
        .unwrap()
}

fn shots() -> PathBuf {
    let d = root().join("target/screenshots");
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// A chromedriver on a free port, killed when dropped.
struct Driver {
    child: std::process::Child,
    url: String,
}

impl Drop for Driver {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

fn free_port() -> u16 {
    std::net::TcpListener::bind("127.0.0.1:0")
        .unwrap()
        .local_addr()
        .unwrap()
        .port()
}

fn driver() -> Driver {
    assert!(
        Path::new(CHROMEDRIVER).exists(),
        "{CHROMEDRIVER} is missing: apt-get install chromium chromium-driver (.ci/run does)"
    );
    let port = free_port();
    let child = std::process::Command::new(CHROMEDRIVER)
        .arg(format!("--port={port}"))
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    let t = Instant::now();
    while std::net::TcpStream::connect(("127.0.0.1", port)).is_err() {
        assert!(
            t.elapsed() < Duration::from_secs(20),
            "chromedriver did not start"
        );
        std::thread::sleep(Duration::from_millis(50));
    }
    Driver {
        child,
        url: format!("http://127.0.0.1:{port}"),
    }
}

async fn browser(driver: &Driver, downloads: &Path) -> Client {
    // One profile per browser: the tests of this file may run at once.
    static N: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
    let n = N.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let profile =
        std::env::temp_dir().join(format!("bikestab-chromium-{}-{n}", std::process::id()));
    let caps = json!({
        "browserName": "chrome",
        "goog:chromeOptions": {
            "binary": "/usr/bin/chromium",
            "args": [
                "--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
                "--disable-component-update", "--disable-sync", "--no-first-run",
                "--window-size=1400,1000", format!("--user-data-dir={}", profile.display()),
            ],
            "prefs": {
                "download.default_directory": downloads.to_string_lossy(),
                "download.prompt_for_download": false,
                // Several downloads from one page without asking.
                "profile.default_content_setting_values.automatic_downloads": 1,
            },
        },
    });
    let Value::Object(caps) = caps else {
        unreachable!()
    };
    let connector = hyper_util::client::legacy::connect::HttpConnector::new();
    ClientBuilder::new(connector)
        .capabilities(caps)
        .connect(&driver.url)
        .await
        .expect("a chromium session")
}

async fn shot(c: &Client, name: &str) {
    let png = c.screenshot().await.unwrap();
    std::fs::write(shots().join(name), png).unwrap();
}

/// Clicks a button by script (the download buttons sit under the sticky header when
/// WebDriver scrolls them to the top of the window).
async fn click(c: &Client, css: &str) {
    let e = c.find(Locator::Css(css)).await.unwrap();
    c.execute(
        "arguments[0].click()",
        vec![serde_json::to_value(&e).unwrap()],
    )
    .await
    .unwrap();
}

async fn js(c: &Client, script: &str) -> Value {
    c.execute(script, vec![]).await.unwrap()
}

/// Waits until the page has drawn a result newer than `after` (its `data-updated`).
async fn updated_after(c: &Client, after: &str) -> String {
    let t = Instant::now();
    loop {
        let v = js(c, "return document.body.dataset.updated || ''").await;
        let v = v.as_str().unwrap_or("").to_string();
        if !v.is_empty() && v != after {
            // Let a debounced update that is still pending land too.
            tokio::time::sleep(Duration::from_millis(400)).await;
            let v2 = js(c, "return document.body.dataset.updated || ''").await;
            if v2.as_str() == Some(v.as_str()) {
                return v;
            }
            continue;
        }
        assert!(
            t.elapsed() < Duration::from_secs(30),
            "the page did not update"
        );
        tokio::time::sleep(Duration::from_millis(50)).await;
    }
}

async fn indices_rows(c: &Client) -> Vec<(String, String)> {
    let v = js(c, "return [...document.querySelectorAll('#indices tbody tr')].map(r => [r.cells[0].textContent, r.cells[1].textContent])").await;
    v.as_array()
        .unwrap()
        .iter()
        .map(|r| {
            (
                r[0].as_str().unwrap().to_string(),
                r[1].as_str().unwrap().to_string(),
            )
        })
        .collect()
}

/// The rows the server gives for `toml` (the same function the page's table calls).
fn rows_for(toml: &str) -> Vec<(String, String)> {
    let r = workbench_table(
        json!({"bicycles": [{"bicycle_toml": toml, "bicycle_name": "baseline.toml"}]})
            .to_string()
            .as_bytes(),
    );
    assert_eq!(r.status, 200, "{}", String::from_utf8_lossy(&r.body));
    let v: Value = serde_json::from_slice(&r.body).unwrap();
    v["rows"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| {
            (
                r[0].as_str().unwrap().to_string(),
                r[1][0].as_str().unwrap().to_string(),
            )
        })
        .collect()
}

fn indices_json(toml: &str) -> Value {
    let r = handle(
        Command::Indices,
        json!({"bicycle_toml": toml, "bicycle_name": "baseline.toml"})
            .to_string()
            .as_bytes(),
    );
    assert_eq!(r.status, 200, "{}", String::from_utf8_lossy(&r.body));
    serde_json::from_slice(&r.body).unwrap()
}

async fn wait_for<F: Fn(&Value) -> bool>(c: &Client, script: &str, ok: F, what: &str) -> Value {
    let t = Instant::now();
    loop {
        let v = js(c, script).await;
        if ok(&v) {
            return v;
        }
        assert!(
            t.elapsed() < Duration::from_secs(60),
            "timed out waiting for {what}: {v}"
        );
        tokio::time::sleep(Duration::from_millis(100)).await;
    }
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
#[ignore = "needs chromium and chromium-driver: .ci/run installs them and runs this"]
async fn workbench_in_headless_chromium() {
    let listener = tokio::net::TcpListener::bind("127.0.0.1:0").await.unwrap();
    let addr = listener.local_addr().unwrap();
    let (stop, stopped) = tokio::sync::oneshot::channel::<()>();
    // Each map cell pauses 1 ms, so the 10 000-cell map of step 11 runs for seconds
    // (5 s on 2 cores) and its cancellation cannot lose a race with its end, however
    // fast the machine (unpaused it ends in under a second).
    let server = tokio::spawn(bikestab_web::serve_on(
        listener,
        bikestab_web::AppState::with_map_pause(vec![], Duration::from_millis(1)),
        async {
            let _ = stopped.await;
        },
    ));
    let downloads = std::env::temp_dir().join(format!("bikestab-downloads-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&downloads);
    std::fs::create_dir_all(&downloads).unwrap();
    // This run's screenshots only.
    for f in std::fs::read_dir(shots()).unwrap().flatten() {
        if f.path().extension().is_some_and(|e| e == "png") {
            let _ = std::fs::remove_file(f.path());
        }
    }
    let d = driver();
    let c = browser(&d, &downloads).await;
    let url = format!("http://{addr}/");

    // 1. The page opens on the Table 6 baseline; the table shows its indices.
    c.goto(&url).await.unwrap();
    let mut seen = updated_after(&c, "").await;
    let baseline = bikestab_input::presets::find("baseline").unwrap().text;
    let rows = indices_rows(&c).await;
    assert_eq!(rows, rows_for(baseline));
    let range = rows
        .iter()
        .find(|r| r.0.starts_with("speed range for unconditional stability"))
        .unwrap();
    assert_eq!(range.1, "10.72–16.90", "Table 7, configuration 1");
    let n_inputs = js(&c, "return [...document.querySelectorAll('input, select')].filter(e => e.type !== 'file' && !e.dataset.key).length").await;
    assert_eq!(n_inputs, json!(0), "every input carries data-key");
    let unlabelled = js(&c, "return [...document.querySelectorAll('input, select, button')].filter(e => !(e.labels && e.labels.length) && !e.getAttribute('aria-label') && !e.textContent.trim()).map(e => e.id)").await;
    assert_eq!(unlabelled, json!([]), "every control has a label");
    shot(&c, "1-baseline.png").await;

    // 2. The trail slider, moved with the keyboard: the table changes.
    let slider = c
        .find(Locator::Css("input[type=range][data-key=\"trail\"]"))
        .await
        .unwrap();
    let right: String = std::iter::repeat_n(char::from(fantoccini::key::Key::Right), 30).collect();
    slider.send_keys(&right).await.unwrap();
    seen = updated_after(&c, &seen).await;
    let moved = indices_rows(&c).await;
    assert_ne!(moved, rows, "the indices follow the slider");
    let text = js(&c, "return window.workbench.text").await;
    assert_eq!(indices_rows(&c).await, rows_for(text.as_str().unwrap()));

    // 3. A trail typed into its box: table and stable band are the API's for that trail.
    let num = c
        .find(Locator::Css("input[type=number][data-key=\"trail\"]"))
        .await
        .unwrap();
    num.clear().await.unwrap();
    num.send_keys("2\t").await.unwrap();
    seen = updated_after(&c, &seen).await;
    let two = baseline.replace("trail = \"3.0 in\"", "trail = \"2 in\"");
    assert_ne!(two, baseline);
    assert_eq!(indices_rows(&c).await, rows_for(&two));
    let windows = js(
        &c,
        "return window.workbench.table.compare.columns[0].stable_speed_windows_m_per_s",
    )
    .await;
    assert_eq!(windows, indices_json(&two)["stable_speed_windows_m_per_s"]);
    let band = js(&c, "const r = document.querySelector('#eig-re .stable-band'); return r ? [+r.getAttribute('x'), +r.getAttribute('width')] : null").await;
    let w = &indices_json(&two)["stable_speed_windows_m_per_s"][0];
    let (lo, hi) = (
        w[0].as_f64().unwrap() / 0.44704,
        w[1].as_f64().unwrap() / 0.44704,
    );
    // The chart maps 1 mph (first sweep speed) .. 40 mph onto x = 56 .. W - 12 (its margins;
    // W the viewBox's width, the width it is shown at).
    let width = js(
        &c,
        "return document.querySelector('#eig-re svg').viewBox.baseVal.width",
    )
    .await
    .as_f64()
    .unwrap();
    let x = |v: f64| 56.0 + (v - 1.0) / 39.0 * (width - 68.0);
    let b = band.as_array().expect("a shaded stable band");
    assert!(
        (b[0].as_f64().unwrap() - x(lo)).abs() < 0.01,
        "{band} vs {lo}"
    );
    assert!(
        (b[1].as_f64().unwrap() - (x(hi) - x(lo))).abs() < 0.01,
        "{band} vs {hi}"
    );
    shot(&c, "2-trail-2in.png").await;

    // 4. Pin, change, compare (Table 7 layout with differences), reset to the pin.
    c.find(Locator::Id("pin"))
        .await
        .unwrap()
        .click()
        .await
        .unwrap();
    num.clear().await.unwrap();
    num.send_keys("4\t").await.unwrap();
    let _ = updated_after(&c, &seen).await;
    let head = wait_for(
        &c,
        "return [...document.querySelectorAll('#compare thead th')].map(t => t.textContent)",
        |v| v.as_array().is_some_and(|a| a.len() == 3),
        "the comparison",
    )
    .await;
    assert_eq!(head[2], "baseline-pin1");
    let diffs = js(
        &c,
        "return document.querySelectorAll('#compare .diff').length",
    )
    .await;
    assert!(diffs.as_u64().unwrap() > 5, "differences shown: {diffs}");
    shot(&c, "3-pinned-compare.png").await;
    c.find(Locator::Css("#pins button"))
        .await
        .unwrap()
        .click()
        .await
        .unwrap();
    wait_for(
        &c,
        "return document.querySelector('input[type=number][data-key=\"trail\"]').value",
        |v| v == "2",
        "the reset",
    )
    .await;

    // 5. A file by the file picker (BicycleParameters), then one dropped (a Calspan TOML).
    let txt =
        root().join("crates/bikestab-input/tests/data/bicycleparameters/BrowserBenchmark.txt");
    let picker = c.find(Locator::Id("file")).await.unwrap();
    picker.send_keys(&txt.to_string_lossy()).await.unwrap();
    wait_for(&c, "return !!document.querySelector('input[data-key=\"IBxx\"]') && !!document.querySelector('#indices caption') && document.querySelector('#indices caption').textContent", |v| v.as_str().is_some_and(|s| s.contains("BrowserBenchmark")), "the opened file").await;
    shot(&c, "4-file-picker.png").await;
    let long = bikestab_input::presets::find("long-trail").unwrap().text;
    c.execute(
        "const dt = new DataTransfer(); dt.items.add(new File([arguments[0]], 'dropped.toml'));
         document.dispatchEvent(new DragEvent('drop', { dataTransfer: dt, bubbles: true }));",
        vec![json!(long)],
    )
    .await
    .unwrap();
    wait_for(
        &c,
        "const c = document.querySelector('#indices caption'); return c && c.textContent",
        |v| v.as_str().is_some_and(|s| s.starts_with("dropped")),
        "the dropped file",
    )
    .await;
    let _ = updated_after(&c, "").await;
    assert_eq!(indices_rows(&c).await, rows_for(long));
    shot(&c, "5-dropped.png").await;

    // 6. Download the TOML and read it back: the same bicycle, the same indices.
    c.find(Locator::Id("dl-toml"))
        .await
        .unwrap()
        .click()
        .await
        .unwrap();
    let file = downloads.join("dropped.toml");
    let t = Instant::now();
    while !file.exists() {
        assert!(
            t.elapsed() < Duration::from_secs(20),
            "no download in {}",
            downloads.display()
        );
        tokio::time::sleep(Duration::from_millis(100)).await;
    }
    tokio::time::sleep(Duration::from_millis(300)).await;
    let back = std::fs::read_to_string(&file).unwrap();
    assert_eq!(back, long);
    assert_eq!(indices_json(&back), indices_json(long));

    // 7. The URL holds the design: a fresh page on the same URL opens it.
    let here = c.current_url().await.unwrap();
    assert!(here.fragment().is_some_and(|f| f.contains("design=")));
    c.goto("about:blank").await.unwrap();
    c.goto(here.as_str()).await.unwrap();
    let _ = updated_after(&c, "").await;
    assert_eq!(js(&c, "return window.workbench.text").await, json!(long));
    assert_eq!(indices_rows(&c).await, rows_for(long));

    // 8. Mode shapes: the phasors are the eigenvector `/api/modes` gives.
    c.execute("document.getElementById('modes-speed').value = '12 mph'; document.getElementById('modes-mode').value = 'oscillatory'", vec![]).await.unwrap();
    c.find(Locator::Id("modes-go"))
        .await
        .unwrap()
        .click()
        .await
        .unwrap();
    let drawn = wait_for(&c, "return [...document.querySelectorAll('#modes line.phasor')].map(l => [l.dataset.state, +l.getAttribute('x2') - +l.getAttribute('x1'), +l.getAttribute('y1') - +l.getAttribute('y2')])", |v| v.as_array().is_some_and(|a| !a.is_empty()), "the phasors").await;
    let r = handle(
        Command::Modes,
        json!({"bicycle_toml": long, "bicycle_name": "dropped.toml", "speed": "12 mph", "model": "calspan-full"}).to_string().as_bytes(),
    );
    let modes: Value = serde_json::from_slice(&r.body).unwrap();
    let shape = modes["modes"]
        .as_array()
        .unwrap()
        .iter()
        .find(|m| m["mode"] == "oscillatory")
        .unwrap();
    let comps = shape["components"].as_array().unwrap();
    assert_eq!(drawn.as_array().unwrap().len(), comps.len());
    for (d, c) in drawn.as_array().unwrap().iter().zip(comps) {
        assert_eq!(d[0], c["state"]);
        let phase = d[2]
            .as_f64()
            .unwrap()
            .atan2(d[1].as_f64().unwrap())
            .to_degrees();
        let want = c["phase_deg"].as_f64().unwrap();
        // Drawn to 0.1 px at up to 105 px: the angle to a few tenths of a degree.
        let diff = ((phase - want + 540.0) % 360.0) - 180.0;
        assert!(
            diff.abs() < 0.5,
            "{}: drawn {phase} deg, eigenvector {want} deg",
            c["state"]
        );
    }
    c.execute(
        "document.getElementById('modes-h').scrollIntoView()",
        vec![],
    )
    .await
    .unwrap();
    shot(&c, "6-modes.png").await;

    // 8b. The design assistant: the criteria with margins are `/api/check`'s, the smallest
    // passing change opens as the current design, and the tornado chart is drawn.
    click(&c, "#check-go").await;
    let rows = wait_for(
        &c,
        "return [...document.querySelectorAll('#check tbody tr')].map(r => [...r.cells].map(c => c.textContent))",
        |v| v.as_array().is_some_and(|a| !a.is_empty()),
        "the criteria table",
    )
    .await;
    let r = handle(
        Command::Check,
        json!({"bicycle_toml": long, "bicycle_name": "dropped.toml"})
            .to_string()
            .as_bytes(),
    );
    let checked: Value = serde_json::from_slice(&r.body).unwrap();
    let verdicts = checked["criteria"].as_array().unwrap();
    assert_eq!(rows.as_array().unwrap().len(), verdicts.len());
    for (row, v) in rows.as_array().unwrap().iter().zip(verdicts) {
        assert_eq!(
            row[4],
            if v["pass"] == true { "pass" } else { "FAIL" },
            "{row}"
        );
        assert!(row[0]
            .as_str()
            .unwrap()
            .starts_with(v["index"].as_str().unwrap()));
    }
    c.execute(
        "document.getElementById('improve-within').value = 'trail=0.5 in..5 in'",
        vec![],
    )
    .await
    .unwrap();
    click(&c, "#improve-go").await;
    wait_for(
        &c,
        "return document.querySelectorAll('#improve td').length",
        |v| v.as_u64().unwrap_or(0) >= 3,
        "the improvement",
    )
    .await;
    click(&c, "#tornado-go").await;
    wait_for(
        &c,
        "return document.querySelectorAll('#tornado svg').length",
        |v| v.as_u64() == Some(1),
        "the tornado chart",
    )
    .await;
    c.execute(
        "document.getElementById('assist-h').scrollIntoView()",
        vec![],
    )
    .await
    .unwrap();
    shot(&c, "6b-assistant.png").await;

    // 9. Overlay of a second model: its sweep is drawn dashed beside the first.
    let before = js(&c, "return document.body.dataset.updated").await;
    c.execute("const s = document.getElementById('overlay'); s.value = 'calspan-full'; s.dispatchEvent(new Event('change'))", vec![]).await.unwrap();
    let _ = updated_after(&c, before.as_str().unwrap()).await;
    let dashed = js(
        &c,
        "return document.querySelectorAll('#eig-re path.series[stroke-dasharray=\"5 3\"]').length",
    )
    .await;
    assert!(
        dashed.as_u64().unwrap() >= 4,
        "the overlay's tracks: {dashed}"
    );
    assert_eq!(
        js(&c, "return window.workbench.overlay.model").await,
        json!("calspan-full")
    );

    // 10. The design chart, a time response and a Bode plot, drawn by the server; plots
    // downloaded as SVG (drawn here) and PNG (rendered by the server).
    for (button, box_) in [
        ("rule-go", "rule"),
        ("resp-go", "response"),
        ("bode-go", "bode"),
    ] {
        c.find(Locator::Id(button))
            .await
            .unwrap()
            .click()
            .await
            .unwrap();
        wait_for(
            &c,
            &format!("return !!document.querySelector('#{box_} svg')"),
            |v| v == &json!(true),
            box_,
        )
        .await;
    }
    let verdict = js(
        &c,
        "return document.getElementById('rule-messages').textContent",
    )
    .await;
    // The long-trail configuration (3) is outside the rule, as the report says.
    assert!(
        verdict.as_str().unwrap().starts_with("dropped: fails"),
        "{verdict}"
    );
    c.execute("document.getElementById('rule-h').scrollIntoView()", vec![])
        .await
        .unwrap();
    shot(&c, "7-design-rule.png").await;
    c.execute("document.getElementById('resp-h').scrollIntoView()", vec![])
        .await
        .unwrap();
    shot(&c, "8-response-bode.png").await;
    click(&c, "[aria-label='Download the locus plot as SVG']").await;
    click(&c, "[aria-label='Download the bode plot as PNG']").await;
    for (name, magic) in [
        ("dropped-locus.svg", &b"<svg"[..]),
        ("dropped-bode.png", &b"\x89PNG"[..]),
    ] {
        let f = downloads.join(name);
        let t = Instant::now();
        while !f.exists() || std::fs::metadata(&f).unwrap().len() == 0 {
            assert!(t.elapsed() < Duration::from_secs(20), "no {name}");
            tokio::time::sleep(Duration::from_millis(100)).await;
        }
        tokio::time::sleep(Duration::from_millis(300)).await;
        assert!(std::fs::read(&f).unwrap().starts_with(magic), "{name}");
    }

    // 11. A design map, with its progress, to the end.
    c.execute("document.getElementById('map-steps').value = '8'; document.getElementById('map-go').scrollIntoView({block: 'center'})", vec![])
        .await
        .unwrap();
    c.find(Locator::Id("map-go"))
        .await
        .unwrap()
        .click()
        .await
        .unwrap();
    wait_for(
        &c,
        "return !!document.querySelector('#map svg')",
        |v| v == &json!(true),
        "the map",
    )
    .await;
    c.execute("document.getElementById('map-h').scrollIntoView()", vec![])
        .await
        .unwrap();
    shot(&c, "9-map.png").await;

    // A large map, cancelled from the page: the job stops and the page says so.
    c.execute("document.getElementById('map-steps').value = '100'; document.getElementById('map-go').scrollIntoView({block: 'center'})", vec![]).await.unwrap();
    c.find(Locator::Id("map-go"))
        .await
        .unwrap()
        .click()
        .await
        .unwrap();
    wait_for(
        &c,
        "return document.getElementById('map-cancel').disabled",
        |v| v == &json!(false),
        "a running map",
    )
    .await;
    c.find(Locator::Id("map-cancel"))
        .await
        .unwrap()
        .click()
        .await
        .unwrap();
    wait_for(
        &c,
        "return document.getElementById('status').textContent",
        |v| v == &json!("map cancelled"),
        "the cancellation",
    )
    .await;

    // 12. A bicycle as built (the geometry form): its sections' keys, its indices.
    let before = js(&c, "return document.body.dataset.updated").await;
    c.execute("const s = document.getElementById('template'); s.value = 'road'; s.dispatchEvent(new Event('change'))", vec![]).await.unwrap();
    let _ = updated_after(&c, before.as_str().unwrap()).await;
    for key in ["head_angle", "fork_offset", "rear_frame.mass", "rider.mass"] {
        let q = format!("return !!document.querySelector('input[type=range][data-key=\"{key}\"]')");
        assert_eq!(js(&c, &q).await, json!(true), "{key}");
    }
    let road = bikestab_input::templates::template(bikestab_input::templates::Template::Road);
    assert_eq!(indices_rows(&c).await, rows_for(road));
    c.execute("window.scrollTo(0, 0)", vec![]).await.unwrap();
    shot(&c, "10-geometry-road.png").await;
    let before = js(&c, "return document.body.dataset.updated").await;
    c.execute("const s = document.getElementById('preset'); s.value = 'long-trail'; s.dispatchEvent(new Event('change'))", vec![]).await.unwrap();
    let _ = updated_after(&c, before.as_str().unwrap()).await;

    // 13. Imperial to metric: the keys of a metric file, the same bicycle (the indices'
    // speeds agree to the rounding of the unit conversion, 1e-6 relative).
    let imperial = js(
        &c,
        "return window.workbench.table.compare.columns[0].weave_speed_m_per_s",
    )
    .await;
    let before = js(&c, "return document.body.dataset.updated").await;
    c.execute("const s = document.getElementById('units'); s.value = 'metric'; s.dispatchEvent(new Event('change'))", vec![]).await.unwrap();
    let _ = updated_after(&c, before.as_str().unwrap()).await;
    assert_eq!(
        js(
            &c,
            "return !!document.querySelector('input[data-key=\"total_mass\"]')"
        )
        .await,
        json!(true)
    );
    let metric = js(
        &c,
        "return window.workbench.table.compare.columns[0].weave_speed_m_per_s",
    )
    .await;
    let (a, b) = (imperial.as_f64().unwrap(), metric.as_f64().unwrap());
    assert!(((a - b) / a).abs() < 1e-6, "{a} vs {b}");

    c.close().await.unwrap();
    let _ = stop.send(());
    server.await.unwrap().unwrap();
}

/// Issue 25, item 1, in a real browser: a page served from another origin (another port of
/// 127.0.0.1) tries to start map jobs on the workbench — a simple `text/plain` POST in
/// `no-cors` mode (sent without a preflight), a JSON POST (preflighted), and a form post.
/// None starts a job: both map slots are still free for the user afterwards.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
#[ignore = "needs chromium and chromium-driver: .ci/run installs them and runs this"]
async fn a_page_from_another_origin_cannot_start_jobs() {
    let listener = tokio::net::TcpListener::bind("127.0.0.1:0").await.unwrap();
    let addr = listener.local_addr().unwrap();
    let (stop, stopped) = tokio::sync::oneshot::channel::<()>();
    // 1 ms per cell: a map started by the page would still run when the user's start.
    let server = tokio::spawn(bikestab_web::serve_on(
        listener,
        bikestab_web::AppState::with_map_pause(vec![], Duration::from_millis(1)),
        async {
            let _ = stopped.await;
        },
    ));
    let body =
        r#"{"bicycle":"baseline","kind":"map","x-steps":100,"y-steps":100,"index":"onset-speed"}"#;
    let target = format!("http://{addr}/api/jobs/map");
    let page = format!(
        r#"<!doctype html><html><body>
<form id="f" method="post" enctype="text/plain" action="{target}" target="sink">
<input name='{{"bicycle":"baseline","kind":"map","x-steps":100,"y-steps":100,"index":"onset-speed","pad":"' value='"}}'></form>
<iframe name="sink"></iframe>
<script>
window.results = [];
const body = {body:?};
async function go() {{
  for (const opts of [
    {{ method: 'POST', mode: 'no-cors', headers: {{ 'Content-Type': 'text/plain' }}, body }},
    {{ method: 'POST', mode: 'no-cors', body }},
    {{ method: 'POST', headers: {{ 'Content-Type': 'application/json' }}, body }},
  ]) {{
    try {{ const r = await fetch({target:?}, opts); results.push(r.type + ' ' + r.status); }}
    catch (e) {{ results.push('refused: ' + e.message); }}
  }}
  document.getElementById('f').submit();
  setTimeout(() => {{ window.done = true; }}, 1500);
}}
go();
</script></body></html>"#
    );
    // The other origin: a second server on another port, serving only that page.
    let evil = tokio::net::TcpListener::bind("127.0.0.1:0").await.unwrap();
    let evil_addr = evil.local_addr().unwrap();
    let evil_app = axum::Router::new().route(
        "/",
        axum::routing::get(move || {
            let page = page.clone();
            async move { axum::response::Html(page) }
        }),
    );
    let evil_server = tokio::spawn(async move { axum::serve(evil, evil_app).await });

    let downloads =
        std::env::temp_dir().join(format!("bikestab-downloads-x-{}", std::process::id()));
    std::fs::create_dir_all(&downloads).unwrap();
    let d = driver();
    let c = browser(&d, &downloads).await;
    c.goto(&format!("http://{evil_addr}/")).await.unwrap();
    let results = wait_for(
        &c,
        "return window.done ? window.results : null",
        |v| !v.is_null(),
        "the page's requests",
    )
    .await;
    shot(&c, "x-cross-origin.png").await;
    // What the page saw: opaque answers to the simple requests, a failed fetch for JSON
    // (its preflight is refused).
    let r: Vec<String> = serde_json::from_value(results).unwrap();
    assert!(r[2].starts_with("refused"), "{r:?}");
    c.close().await.unwrap();

    // The user's own two maps start: no slot is held by the other page's requests.
    let (a, b) = tokio::task::spawn_blocking(move || {
        let start = || {
            use std::io::{Read, Write};
            let mut s = std::net::TcpStream::connect(addr).unwrap();
            write!(
                s,
                "POST /api/jobs/map HTTP/1.1\r\nHost: {addr}\r\nOrigin: http://{addr}\r\nContent-Type: application/json\r\nContent-Length: {}\r\nConnection: close\r\n\r\n{body}",
                body.len()
            )
            .unwrap();
            let mut text = String::new();
            s.read_to_string(&mut text).unwrap();
            text
        };
        (start(), start())
    })
    .await
    .unwrap();
    assert!(a.starts_with("HTTP/1.1 202"), "{a}");
    assert!(
        b.starts_with("HTTP/1.1 202"),
        "the other page holds a map slot: {b}"
    );
    let _ = stop.send(());
    server.await.unwrap().unwrap();
    evil_server.abort();
    let _ = std::fs::remove_dir_all(&downloads);
}

/// One number of a JSON value.
fn f(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"))
}

/// Issue 19, item 4, in a real browser at 1024 and 1400 px: the ride panel refuses a
/// Calspan bicycle with a message; with the benchmark bicycle a push at 3 m/s is ridden by
/// the nonlinear model and its linearisation (both fall: the events are shown in the
/// panel and on the timeline, as the API gives them); the animation advances at the
/// replay speed while playing, stops when paused, and the scrub slider moves it; at every
/// scrubbed sample the front contact the page's drawing computes from its own pose of the
/// bodies is the simulation's (`front_contact_x_m`, `_y_m`) to 1e-6 m and on the ground,
/// and the wheels drawn have the radii r_R and r_F.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
#[ignore = "needs chromium and chromium-driver: .ci/run installs them and runs this"]
async fn the_ride_animates_the_bicycle_in_headless_chromium() {
    let listener = tokio::net::TcpListener::bind("127.0.0.1:0").await.unwrap();
    let addr = listener.local_addr().unwrap();
    let (stop, stopped) = tokio::sync::oneshot::channel::<()>();
    let server = tokio::spawn(bikestab_web::serve_on(
        listener,
        bikestab_web::AppState::new(vec![]),
        async {
            let _ = stopped.await;
        },
    ));
    let downloads =
        std::env::temp_dir().join(format!("bikestab-downloads-ride-{}", std::process::id()));
    std::fs::create_dir_all(&downloads).unwrap();
    let dir = shots().join("ride");
    std::fs::create_dir_all(&dir).unwrap();
    let d = driver();
    let url = format!("http://{addr}/");
    for (width, height) in [(1024u32, 1250u32), (1400, 1000)] {
        let c = browser(&d, &downloads).await;
        c.set_window_size(width, height).await.unwrap();
        c.goto(&url).await.unwrap();
        let seen = updated_after(&c, "").await;

        // A Calspan bicycle (the baseline): no ride, and why.
        assert_eq!(
            js(&c, "return document.getElementById('ride-go').disabled").await,
            json!(true)
        );
        let why = js(
            &c,
            "return document.getElementById('ride-message').textContent",
        )
        .await;
        assert!(
            why.as_str()
                .unwrap()
                .contains("needs a bicycle in benchmark form"),
            "{why}"
        );

        // The benchmark bicycle: a push of 10 N*s at 3 m/s, replayed at a quarter speed.
        c.execute("const s = document.getElementById('preset'); s.value = 'benchmark'; s.dispatchEvent(new Event('change'))", vec![]).await.unwrap();
        let _ = updated_after(&c, &seen).await;
        assert_eq!(
            js(
                &c,
                "return document.getElementById('ride-speed-unit').textContent"
            )
            .await,
            json!("m/s")
        );
        c.execute(
            "const v = (id, x) => { const e = document.getElementById(id); e.value = x; e.dispatchEvent(new Event('change')); };
             v('ride-speed', '3'); v('ride-push', '10'); v('ride-push-height', '1'); v('ride-torque', '0'); v('ride-duration', '6');
             v('ride-rate', '0.25');
             document.getElementById('ride-h').scrollIntoView();",
            vec![],
        )
        .await
        .unwrap();
        click(&c, "#ride-go").await;
        let events = wait_for(
            &c,
            "return document.getElementById('ride-events').textContent",
            |v| {
                v.as_str()
                    .is_some_and(|s| s.contains("Nonlinear: ") && s.contains("Linearised: "))
            },
            "the ride's events",
        )
        .await;
        let events = events.as_str().unwrap().to_string();

        // The API's rides for the page's own requests: the events shown are theirs.
        let bodies = js(&c, "return window.workbench.ride.bodies").await;
        assert_eq!(bodies["nonlinear"]["speed"], json!("3 m/s"));
        assert_eq!(bodies["nonlinear"]["push"], json!("10 N*s"));
        assert_eq!(bodies["linearised"]["linearised"], json!(true));
        let mut api_runs = serde_json::Map::new();
        for name in ["nonlinear", "linearised"] {
            let r = handle(Command::Simulate, bodies[name].to_string().as_bytes());
            assert_eq!(r.status, 200, "{}", String::from_utf8_lossy(&r.body));
            let v: Value = serde_json::from_slice(&r.body).unwrap();
            let e = &v["event"];
            let kind = match e["kind"].as_str().unwrap() {
                "steer-limit" => "steer limit",
                "no-solution" => "no solution",
                k => k,
            };
            let shown = format!("{kind} at t = {:.2} s", f(&e["time_s"]));
            assert!(events.contains(&shown), "{shown} not in {events}");
            api_runs.insert(name.to_string(), v);
        }
        assert_eq!(
            api_runs["linearised"]["dynamics"],
            json!("linearised"),
            "the linearised ride says so"
        );
        assert!(api_runs["nonlinear"].get("dynamics").is_none());
        let marks = js(
            &c,
            "return [...document.querySelectorAll('#ride-marks span')].map(s => s.textContent)",
        )
        .await;
        assert_eq!(marks.as_array().unwrap().len(), 2, "{marks}");

        // Playing: the shown time advances at a quarter of real time.
        let read = "return [window.workbench.ride.t, performance.now(), +document.getElementById('ride-time').dataset.t, window.workbench.ride.playing]";
        let a = js(&c, read).await;
        tokio::time::sleep(Duration::from_millis(1200)).await;
        let b = js(&c, read).await;
        assert_eq!(a[3], json!(true), "playing after Run: {a}");
        let (dt, dwall) = (f(&b[0]) - f(&a[0]), (f(&b[1]) - f(&a[1])) / 1000.0);
        assert!(dt > 0.0, "the animation advances: {a} then {b}");
        assert!(
            (0.15..0.32).contains(&(dt / dwall)),
            "x0.25 of real time: {dt} s in {dwall} s"
        );
        assert_eq!(b[0], b[2], "the time shown is the time drawn");
        // The bicycle is drawn: the rear frame's blue and the front frame's vermillion.
        let colours = js(
            &c,
            "const cv = document.getElementById('ride-nonlinear'), d = cv.getContext('2d').getImageData(0, 0, cv.width, cv.height).data;
             let blue = 0, red = 0;
             for (let i = 0; i < d.length; i += 4) {
               if (Math.abs(d[i] - 0) < 30 && Math.abs(d[i + 1] - 114) < 30 && Math.abs(d[i + 2] - 178) < 30) blue++;
               if (Math.abs(d[i] - 213) < 30 && Math.abs(d[i + 1] - 94) < 30 && Math.abs(d[i + 2] - 0) < 30) red++;
             }
             return [blue, red];",
        )
        .await;
        assert!(
            f(&colours[0]) > 200.0 && f(&colours[1]) > 100.0,
            "frames drawn: {colours}"
        );
        shot(&c, &format!("ride/ride-{width}-playing.png")).await;

        // Paused: the time stands still.
        click(&c, "#ride-pause").await;
        let a = js(&c, read).await;
        tokio::time::sleep(Duration::from_millis(600)).await;
        let b = js(&c, read).await;
        assert_eq!(a[0], b[0], "paused");
        assert_eq!(b[3], json!(false));

        // Scrubbed: the slider sets the time; at each sample the drawing's front contact
        // is the simulation's, on the ground, and the wheels have the bicycle's radii.
        let t_max = f(&js(&c, "return window.workbench.ride.tMax").await);
        for t in [0.0, 0.37, 1.0, 1.5, t_max] {
            c.execute(
                "const s = document.getElementById('ride-scrub'); s.value = String(arguments[0]); s.dispatchEvent(new Event('input'));",
                vec![json!(t)],
            )
            .await
            .unwrap();
            let shown = js(&c, "return [window.workbench.ride.t, document.getElementById('ride-time').textContent, window.workbench.ride.views]").await;
            assert!(
                (f(&shown[0]) - t.min(t_max)).abs() < 0.006,
                "scrubbed to {t}: {}",
                shown[0]
            );
            assert_eq!(shown[1], json!(format!("t = {:.2} s", f(&shown[0]))));
            for name in ["nonlinear", "linearised"] {
                let v = &shown[2][name];
                let s = &api_runs[name]["series"];
                let k = v["k"].as_u64().unwrap() as usize;
                let times = s["time_s"].as_array().unwrap();
                // The sample at or before the time shown.
                let want_k = times
                    .iter()
                    .rposition(|x| f(x) <= f(&shown[0]) + 1e-9)
                    .unwrap();
                assert_eq!(k, want_k, "{name} at {t}");
                let fc = &v["front_contact"];
                let (x, y) = (f(&s["front_contact_x_m"][k]), f(&s["front_contact_y_m"][k]));
                assert!(
                    (f(&fc[0]) - x).abs() < 1e-6 && (f(&fc[1]) - y).abs() < 1e-6,
                    "{name} at sample {k}: drawn front contact {fc}, simulated ({x}, {y})"
                );
                assert!(f(&fc[2]).abs() < 1e-6, "{name}: on the ground: {fc}");
                assert!((f(&v["rear_radius"]) - 0.3).abs() < 1e-12, "{v}");
                assert!((f(&v["front_radius"]) - 0.35).abs() < 1e-12, "{v}");
                // The drawn front rim touches the ground (72 points: within r(1 - cos 2.5°)).
                assert!(f(&v["front_rim_lowest_z"]).abs() < 1e-3, "{v}");
            }
            if (t - 1.0).abs() < 1e-9 {
                shot(&c, &format!("ride/ride-{width}-1s.png")).await;
                // The panel alone (the README's picture: docs/workbench-ride.png).
                let panel = c.find(Locator::Id("ride-section")).await.unwrap();
                let png = panel.screenshot().await.unwrap();
                std::fs::write(dir.join(format!("ride-panel-{width}.png")), png).unwrap();
            }
        }
        shot(&c, &format!("ride/ride-{width}-fell.png")).await;

        // Legible: nothing overflows the window; the two views are at least 300 px wide.
        let layout = js(&c, "const a = document.getElementById('ride-nonlinear').getBoundingClientRect(), b = document.getElementById('ride-linearised').getBoundingClientRect(); return [document.documentElement.scrollWidth, window.innerWidth, a.width, b.width]").await;
        assert!(f(&layout[0]) <= f(&layout[1]), "no overflow: {layout}");
        assert!(f(&layout[2]) >= 300.0 && f(&layout[3]) >= 300.0, "{layout}");
        // Play again from the end: it starts over.
        click(&c, "#ride-play").await;
        let t = js(&c, "return window.workbench.ride.t").await;
        assert!(f(&t) < 0.5, "replayed from the start: {t}");
        c.close().await.unwrap();
    }
    let _ = stop.send(());
    server.await.unwrap().unwrap();
    let _ = std::fs::remove_dir_all(&downloads);
}
