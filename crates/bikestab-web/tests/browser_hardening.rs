//! Issue 25, items 15–17, in a real browser (headless Chromium through chromedriver, as
//! `browser.rs`; the set-up is `support/chrome.rs`), each at 1024 and 1400 px. Needs Debian's
//! `chromium` and `chromium-driver`; run with `--ignored`. Screenshots go to
//! `target/screenshots/hardening/`.
//!
//! 15. An error is shown where the action was taken: beside the design assistant's, the mode
//!     shapes' and the time response's buttons, in the window, in the error colour.
//! 16. Every panel names the bicycle and model it shows and is cleared when either changes
//!     (a file opened, the model chosen), marked when the design is edited; a design reopened
//!     from its URL shows its own Bicycle selector and its pins; Units reads what was chosen;
//!     a mode's colour is the mode's in every session.
//! 17. Tick labels of every plot (the page's charts and the server's) are at least 11 px
//!     high as shown; mode-shape labels do not overlap.

use bikestab_web::api::{handle, Command};
use fantoccini::{Client, Locator};
use serde_json::{json, Value};
use std::time::{Duration, Instant};

/// Screenshots go to `target/screenshots/hardening/`; Chromium profiles are named after it.
const SUITE: &str = "hardening";

#[path = "support/chrome.rs"]
mod chrome;
use chrome::*;
/// The sizes tested: (width, height) of the window.
const SIZES: [(u32, u32); 2] = [(1024, 900), (1400, 1000)];

/// A server on a free port; it stops when the sender is dropped.
async fn server() -> (String, tokio::sync::oneshot::Sender<()>) {
    let listener = tokio::net::TcpListener::bind("127.0.0.1:0").await.unwrap();
    let addr = listener.local_addr().unwrap();
    let (stop, stopped) = tokio::sync::oneshot::channel::<()>();
    tokio::spawn(bikestab_web::serve_on(
        listener,
        bikestab_web::AppState::new(vec![]),
        async {
            let _ = stopped.await;
        },
    ));
    (format!("http://{addr}/"), stop)
}

/// A fresh browser (its own profile) at `width` × `height` on `url`, once the page has drawn.
async fn page(d: &Driver, (width, height): (u32, u32), url: &str) -> Client {
    static N: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
    let c = browser(d, N.fetch_add(1, std::sync::atomic::Ordering::Relaxed)).await;
    c.set_window_size(width, height).await.unwrap();
    c.goto(url).await.unwrap();
    let _ = updated_after(&c, "").await;
    c
}

/// Waits until the page has drawn a result newer than `after` (its `data-updated`) and no
/// debounced update is still due.
async fn updated_after(c: &Client, after: &str) -> String {
    let t = Instant::now();
    loop {
        let v = js(c, "return document.body.dataset.updated || ''").await;
        let v = v.as_str().unwrap_or("").to_string();
        if !v.is_empty() && v != after {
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

async fn updated(c: &Client) -> String {
    js(c, "return document.body.dataset.updated || ''")
        .await
        .as_str()
        .unwrap()
        .to_string()
}

/// Clicks a control as a user does: scrolled to the middle of the window, then clicked.
async fn press(c: &Client, id: &str) {
    let e = c.find(Locator::Id(id)).await.unwrap();
    c.execute(
        "arguments[0].scrollIntoView({block: 'center'})",
        vec![serde_json::to_value(&e).unwrap()],
    )
    .await
    .unwrap();
    e.click().await.unwrap();
}

async fn set_value(c: &Client, id: &str, value: &str) {
    c.execute(
        "const e = document.getElementById(arguments[0]); e.value = arguments[1]; e.dispatchEvent(new Event('change'));",
        vec![json!(id), json!(value)],
    )
    .await
    .unwrap();
}

async fn shot(c: &Client, name: &str) {
    std::fs::write(shots().join(name), c.screenshot().await.unwrap()).unwrap();
}

async fn section_shot(c: &Client, id: &str, name: &str) {
    let Ok(e) = c.find(Locator::Id(id)).await else {
        eprintln!("no #{id} to photograph");
        return;
    };
    c.execute(
        "arguments[0].scrollIntoView({block: 'start'}); window.scrollBy(0, -150);",
        vec![serde_json::to_value(&e).unwrap()],
    )
    .await
    .unwrap();
    tokio::time::sleep(Duration::from_millis(150)).await;
    std::fs::write(shots().join(name), e.screenshot().await.unwrap()).unwrap();
}

/// The API's error for a request (what the page must show).
fn api_error(cmd: Command, body: Value) -> String {
    let r = handle(cmd, body.to_string().as_bytes());
    assert_eq!(r.status, 400, "{}", String::from_utf8_lossy(&r.body));
    let v: Value = serde_json::from_slice(&r.body).unwrap();
    v["error"].as_str().unwrap().to_string()
}

/// The error line of a section once shown, and where it is against its button, the sticky
/// header and the window.
async fn error_beside(c: &Client, section: &str, button: &str, what: &str) -> Value {
    let sel = format!("#{section} .local-status.error");
    wait_for(
        c,
        &format!("const p = document.querySelector('{sel}'); return p && p.textContent ? p.textContent : null"),
        |v| v.is_string(),
        what,
    )
    .await;
    js(
        c,
        &format!(
            "const e = document.querySelector('{sel}'), p = e.getBoundingClientRect(), b = document.getElementById('{button}').getBoundingClientRect(),
               h = document.querySelector('header').getBoundingClientRect();
             return {{text: e.textContent, top: p.top, bottom: p.bottom, height: p.height, button_bottom: b.bottom, header_bottom: h.bottom,
               window: innerHeight, colour: getComputedStyle(e).color}};"
        ),
    )
    .await
}

fn assert_beside(v: &Value, message: &str) {
    assert!(
        v["text"].as_str().unwrap().contains(message),
        "the server's message {message:?} shown: {v}"
    );
    // In the window, under the header, just below the button pressed.
    assert!(
        f(&v["top"]) >= f(&v["header_bottom"]) && f(&v["bottom"]) <= f(&v["window"]),
        "in view: {v}"
    );
    let below = f(&v["top"]) - f(&v["button_bottom"]);
    assert!((0.0..120.0).contains(&below), "beside the button: {v}");
    assert_eq!(v["colour"], json!("rgb(176, 0, 32)"), "an error: {v}");
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
#[ignore = "needs chromium and chromium-driver: .ci/run installs them and runs this"]
async fn errors_are_shown_where_the_action_was_taken_in_headless_chromium() {
    let (url, _stop) = server().await;
    let d = driver();
    let baseline = bikestab_input::presets::find("baseline").unwrap().text;
    let bike = |extra: Value| {
        let mut b = json!({"bicycle_toml": baseline, "bicycle_name": "baseline.toml"});
        b.as_object_mut()
            .unwrap()
            .extend(extra.as_object().unwrap().clone());
        b
    };
    for size in SIZES {
        let w = size.0;
        let c = page(&d, size, &url).await;
        // The smallest passing change, far down the page, for a parameter there is not.
        c.execute(
            "document.getElementById('improve-vary').value = 'no_such_key'",
            vec![],
        )
        .await
        .unwrap();
        press(&c, "improve-go").await;
        let v = error_beside(&c, "assist-section", "improve-go", "the improve error").await;
        let message = api_error(Command::Improve, bike(json!({"vary": ["no_such_key"]})));
        assert_beside(&v, &message);
        shot(&c, &format!("15-improve-error-{w}.png")).await;
        // Mode shapes at a speed that is not one.
        c.execute(
            "document.getElementById('modes-speed').value = 'fast'",
            vec![],
        )
        .await
        .unwrap();
        press(&c, "modes-go").await;
        let v = error_beside(&c, "modes-section", "modes-go", "the modes error").await;
        let message = api_error(
            Command::Modes,
            bike(json!({"speed": "fast", "model": "calspan-full"})),
        );
        assert_beside(&v, &message);
        shot(&c, &format!("15-modes-error-{w}.png")).await;
        // The time response at a speed that is not one.
        c.execute(
            "document.getElementById('resp-speed').value = 'abc'",
            vec![],
        )
        .await
        .unwrap();
        press(&c, "resp-go").await;
        let v = error_beside(&c, "resp-section", "resp-go", "the response error").await;
        assert!(
            v["text"]
                .as_str()
                .unwrap()
                .contains("\"abc\" does not start with a number"),
            "{v}"
        );
        assert_beside(&v, "abc");
        shot(&c, &format!("15-response-error-{w}.png")).await;
        // Done right, the error goes.
        c.execute(
            "document.getElementById('improve-vary').value = 'trail'; document.getElementById('improve-within').value = 'trail=0.5 in..5 in'",
            vec![],
        )
        .await
        .unwrap();
        press(&c, "improve-go").await;
        wait_for(
            &c,
            "return document.querySelectorAll('#improve td').length",
            |v| v.as_u64().unwrap_or(0) >= 3,
            "the improvement",
        )
        .await;
        let gone = js(&c, "const p = document.querySelector('#assist-section .local-status'); return p ? [p.textContent, p.classList.contains('error')] : null").await;
        assert_eq!(gone, json!(["", false]), "{gone}");
        c.close().await.unwrap();
    }
}

/// Records a failed check and goes on (so one run shows every check that fails).
macro_rules! soft {
    ($fails:expr, $ok:expr, $($msg:tt)+) => {
        let ok: bool = $ok;
        if !ok {
            let m = format!($($msg)+);
            eprintln!("FAILED: {m}");
            $fails.push(m);
        }
    };
}

/// Each drawn series' colour by its name, in the real-parts chart.
async fn colours(c: &Client) -> Value {
    js(
        c,
        "const o = {}; for (const p of document.querySelectorAll('#eig-re path.series')) o[p.dataset.name] = p.getAttribute('stroke'); return o;",
    )
    .await
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
#[ignore = "needs chromium and chromium-driver: .ci/run installs them and runs this"]
async fn panels_follow_the_bicycle_and_model_in_headless_chromium() {
    let (url, _stop) = server().await;
    let d = driver();
    let dir = std::env::temp_dir().join(format!("bikestab-hardening-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("mybike.toml");
    std::fs::write(&file, bikestab_input::presets::BENCHMARK_PRESET).unwrap();
    let rows = "return document.querySelectorAll('#check tbody tr').length";
    let mut fails: Vec<String> = Vec::new();
    let shows = |s: &str| {
        format!("const p = document.querySelector('#{s} p.shows'); return p ? p.textContent : ''")
    };
    for size in SIZES {
        let w = size.0;
        let c = page(&d, size, &url).await;
        let baseline_colours = colours(&c).await;
        // The check table, the tornado chart and the time response of the baseline.
        press(&c, "check-go").await;
        wait_for(&c, rows, |v| v.as_u64().unwrap_or(0) > 0, "the criteria").await;
        press(&c, "tornado-go").await;
        wait_for(
            &c,
            "return document.querySelectorAll('#tornado svg').length",
            |v| v == &json!(1),
            "the tornado",
        )
        .await;
        press(&c, "resp-go").await;
        wait_for(
            &c,
            "return document.querySelectorAll('#response svg').length",
            |v| v == &json!(1),
            "the response",
        )
        .await;
        // A new file: none of them still shows the baseline.
        let before = updated(&c).await;
        c.find(Locator::Id("file"))
            .await
            .unwrap()
            .send_keys(&file.to_string_lossy())
            .await
            .unwrap();
        wait_for(
            &c,
            "const c = document.querySelector('#indices caption'); return c && c.textContent",
            |v| v.as_str().is_some_and(|s| s.starts_with("mybike")),
            "the opened file",
        )
        .await;
        let _ = updated_after(&c, &before).await;
        let left = js(&c, "return {check: document.querySelectorAll('#check tbody tr').length, verdict: document.getElementById('check-verdict').textContent,
            tornado: document.querySelectorAll('#tornado svg').length, response: document.querySelectorAll('#response svg').length}").await;
        let units = js(
            &c,
            "const u = document.getElementById('units'); return [u.value, u.disabled]",
        )
        .await;
        soft!(
            fails,
            units == json!(["metric", true]),
            "{w} px: Units of a benchmark (SI) file: {units}"
        );
        soft!(
            fails,
            left == json!({"check": 0, "verdict": "", "tornado": 0, "response": 0}),
            "{w} px: nothing of the baseline left after opening mybike.toml: {left}"
        );
        // Computed again: each says which bicycle and model it shows.
        press(&c, "check-go").await;
        wait_for(&c, rows, |v| v.as_u64().unwrap_or(0) > 0, "the criteria").await;
        press(&c, "resp-go").await;
        wait_for(
            &c,
            "return document.querySelectorAll('#response svg').length",
            |v| v == &json!(1),
            "the response",
        )
        .await;
        for s in ["assist-section", "resp-section"] {
            let t = js(&c, &shows(s)).await;
            let t = t.as_str().unwrap();
            soft!(
                fails,
                t.contains("mybike") && t.contains("Benchmark bicycle") && t.contains("whipple"),
                "{w} px: {s} names the bicycle and model: {t:?}"
            );
        }
        let eig = js(
            &c,
            "const e = document.getElementById('eig-shows'); return e ? e.textContent : ''",
        )
        .await;
        soft!(
            fails,
            eig.as_str()
                .is_some_and(|e| e.contains("mybike") && e.contains("whipple")),
            "{w} px: the eigenvalue chart names them: {eig}"
        );
        section_shot(&c, "assist-section", &format!("16-assist-names-{w}.png")).await;
        // An edit: marked as the design before it.
        let before = updated(&c).await;
        c.execute("const n = document.querySelector('#params input[type=number][data-key=\"c\"]'); n.value = '0.07'; n.dispatchEvent(new Event('change'));", vec![]).await.unwrap();
        let _ = updated_after(&c, &before).await;
        let stale = js(&c, "const p = document.querySelector('#assist-section p.shows'); return p ? [p.textContent, p.classList.contains('stale')] : ['', false]").await;
        soft!(
            fails,
            stale[1] == json!(true)
                && stale[0]
                    .as_str()
                    .unwrap()
                    .contains("before the latest edit"),
            "{w} px: an edit marks the check as the earlier design's: {stale}"
        );
        section_shot(&c, "assist-section", &format!("16-assist-stale-{w}.png")).await;
        // Another model: cleared.
        let before = updated(&c).await;
        set_value(&c, "model", "whipple").await;
        let _ = updated_after(&c, &before).await;
        let left = js(&c, "return [document.querySelectorAll('#check tbody tr').length, document.querySelectorAll('#response svg').length]").await;
        soft!(
            fails,
            left == json!([0, 0]),
            "{w} px: cleared by the model's change: {left}"
        );
        let before = updated(&c).await;
        set_value(&c, "model", "").await;
        let _ = updated_after(&c, &before).await;
        // Mode colours: the mode's own, whatever was opened before (here the baseline).
        let first = colours(&c).await;
        soft!(
            fails,
            first["capsize"] == baseline_colours["capsize"],
            "{w} px: capsize's colour is capsize's: {first} {baseline_colours}"
        );
        // And the Turns panel's: weave orange, capsize blue.
        soft!(
            fails,
            first["weave"] == json!("#E69F00") && first["capsize"] == json!("#0072B2") && baseline_colours["oscillatory"] == json!("#E69F00"),
            "{w} px: weave (oscillatory) orange and capsize blue as in the Turns panel: {first} {baseline_colours}"
        );
        // A pin, then the URL in a fresh page: the design, its Bicycle selector, its pin.
        press(&c, "pin").await;
        let here = c.current_url().await.unwrap();
        soft!(
            fails,
            here.fragment().is_some_and(|f| f.contains("pin=")),
            "{w} px: the pin in the URL"
        );
        c.close().await.unwrap();
        let c = page(&d, size, here.as_str()).await;
        let v = js(&c, "const s = document.getElementById('preset'); return [s.value, s.options[s.selectedIndex].text, window.workbench.pins.map(p => p.name), document.querySelectorAll('#pins li').length, document.querySelector('#compare thead') ? document.querySelector('#compare thead').textContent : '']").await;
        soft!(
            fails,
            v[0] == json!("") && v[1] == json!("(not a preset)"),
            "{w} px: the reopened design's Bicycle selector is not a preset: {v}"
        );
        soft!(
            fails,
            v[2] == json!(["mybike-pin1"])
                && v[3] == json!(1)
                && v[4].as_str().unwrap().contains("mybike-pin1"),
            "{w} px: the pin kept in the URL and compared: {v}"
        );
        let again = colours(&c).await;
        soft!(
            fails,
            again == first,
            "{w} px: the same colours in a new session: {again} vs {first}"
        );
        shot(&c, &format!("16-reopened-{w}.png")).await;
        // A preset reopened from its URL names itself.
        let before = updated(&c).await;
        set_value(&c, "preset", "benchmark").await;
        let _ = updated_after(&c, &before).await;
        let here = c.current_url().await.unwrap();
        c.goto("about:blank").await.unwrap();
        c.goto(here.as_str()).await.unwrap();
        let _ = updated_after(&c, "").await;
        let p = js(&c, "return document.getElementById('preset').value").await;
        soft!(
            fails,
            p == json!("benchmark"),
            "{w} px: a preset reopened from its URL: {p}"
        );
        // Units: metric chosen, metric read (the baseline's name says "22 in").
        let before = updated(&c).await;
        set_value(&c, "preset", "baseline").await;
        let _ = updated_after(&c, &before).await;
        assert_eq!(
            js(&c, "return document.getElementById('units').value").await,
            json!("imperial")
        );
        let before = updated(&c).await;
        set_value(&c, "units", "metric").await;
        let _ = updated_after(&c, &before).await;
        let u = js(&c, "return [document.getElementById('units').value, /\"[0-9.]+ in\"/.test(window.workbench.text), /\"[0-9.e-]+ kg\"/.test(window.workbench.text)]").await;
        soft!(
            fails,
            u == json!(["metric", false, true]),
            "{w} px: Units reads metric after choosing metric: {u}"
        );
        c.close().await.unwrap();
    }
    assert!(
        fails.is_empty(),
        "{} checks failed:\n{}",
        fails.len(),
        fails.join("\n")
    );
}

/// The rendered heights (px) of the numeric labels (ticks) of every SVG in `sel`.
const TICKS: &str = "const num = /^[−+-]?(\\d+\\.?\\d*|\\.\\d+)(e[−+-]?\\d+)?$/;
  const h = (sel) => [...document.querySelectorAll(sel + ' svg text')].filter(t => num.test(t.textContent.trim())).map(t => t.getBoundingClientRect().height);
  return {eig_re: h('#eig-re'), eig_im: h('#eig-im'), locus: h('#locus'), response: h('#response'), tornado: h('#tornado'), bode: h('#bode'), rule: h('#rule'),
    overflow: document.documentElement.scrollWidth - innerWidth};";

/// Whether two boxes `[left, top, right, bottom]` meet.
fn meet(a: &Value, b: &Value) -> bool {
    f(&a[0]) < f(&b[2]) && f(&b[0]) < f(&a[2]) && f(&a[1]) < f(&b[3]) && f(&b[1]) < f(&a[3])
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
#[ignore = "needs chromium and chromium-driver: .ci/run installs them and runs this"]
async fn plots_and_mode_shapes_are_legible_in_headless_chromium() {
    let (url, _stop) = server().await;
    let d = driver();
    let mut fails: Vec<String> = Vec::new();
    for size in SIZES {
        let w = size.0;
        let c = page(&d, size, &url).await;
        for (go, boxed) in [
            ("resp-go", "response"),
            ("tornado-go", "tornado"),
            ("bode-go", "bode"),
            ("rule-go", "rule"),
        ] {
            press(&c, go).await;
            wait_for(
                &c,
                &format!("return document.querySelectorAll('#{boxed} svg').length"),
                |v| v == &json!(1),
                boxed,
            )
            .await;
        }
        let t = js(&c, TICKS).await;
        for k in [
            "eig_re", "eig_im", "locus", "response", "tornado", "bode", "rule",
        ] {
            let h: Vec<f64> = t[k].as_array().unwrap().iter().map(f).collect();
            assert!(!h.is_empty(), "{k}: tick labels found: {t}");
            let min = h.iter().cloned().fold(f64::INFINITY, f64::min);
            soft!(
                fails,
                min >= 11.0,
                "{k} at {w} px: tick labels {min:.1} px high: {}",
                t[k]
            );
        }
        soft!(fails, f(&t["overflow"]) <= 0.0, "{w} px: no overflow: {t}");
        section_shot(&c, "fig-eig", &format!("17-eigenvalues-{w}.png")).await;
        section_shot(&c, "resp-section", &format!("17-response-{w}.png")).await;
        // Mode shapes: every mode at three speeds, each state's label clear of the others.
        let modes = js(
            &c,
            "return [...document.getElementById('modes-mode').options].map(o => o.value)",
        )
        .await;
        for speed in ["6 mph", "12 mph", "25 mph"] {
            for mode in modes.as_array().unwrap() {
                let mode = mode.as_str().unwrap();
                c.execute(
                    "document.getElementById('modes-speed').value = arguments[0]; document.getElementById('modes-mode').value = arguments[1]; window.workbench.modes = null;",
                    vec![json!(speed), json!(mode)],
                )
                .await
                .unwrap();
                press(&c, "modes-go").await;
                wait_for(
                    &c,
                    "return !!window.workbench.modes",
                    |v| v == &json!(true),
                    "the mode shape",
                )
                .await;
                let l = js(&c, "const states = [...document.querySelectorAll('#modes-table tbody tr')].map(r => r.cells[0].textContent);
                    const ts = [...document.querySelectorAll('#modes svg text')].filter(t => states.includes(t.textContent));
                    return {states, shown: document.querySelector('#modes svg').getAttribute('aria-label'),
                      svg: (() => { const r = document.querySelector('#modes svg').getBoundingClientRect(); return [r.left, r.top, r.right, r.bottom]; })(),
                      dots: [...document.querySelectorAll('#modes svg circle.phasor-tip')].map(c => { const r = c.getBoundingClientRect(); return [r.left, r.top, r.right, r.bottom]; }),
                      boxes: ts.map(t => { const r = t.getBoundingClientRect(); return [r.left, r.top, r.right, r.bottom, t.textContent]; })};").await;
                if mode == "oscillatory" && speed != "25 mph" {
                    // The shapes whose "steer" and "yaw_rate" labels overlapped.
                    let name = format!("17-modes-oscillatory-{}-{w}.png", speed.replace(' ', ""));
                    section_shot(&c, "modes-section", &name).await;
                }
                let boxes = l["boxes"].as_array().unwrap();
                assert_eq!(boxes.len(), l["states"].as_array().unwrap().len(), "{l}");
                for (i, a) in boxes.iter().enumerate() {
                    soft!(
                        fails,
                        f(&a[3]) - f(&a[1]) >= 11.0,
                        "{mode} at {speed}, {w} px: {a} 11 px high"
                    );
                    let svg = &l["svg"];
                    soft!(
                        fails,
                        f(&a[0]) >= f(&svg[0])
                            && f(&a[2]) <= f(&svg[2])
                            && f(&a[1]) >= f(&svg[1])
                            && f(&a[3]) <= f(&svg[3]),
                        "{mode} at {speed}, {w} px: {} inside the picture: {l}",
                        a[4]
                    );
                    for dot in l["dots"].as_array().unwrap() {
                        soft!(
                            fails,
                            !meet(a, dot),
                            "{mode} at {speed}, {w} px: {} covers an arrow's tip: {l}",
                            a[4]
                        );
                    }
                    for b in &boxes[i + 1..] {
                        soft!(
                            fails,
                            !meet(a, b),
                            "{mode} at {speed}, {w} px: {} overlaps {}: {l}",
                            a[4],
                            b[4]
                        );
                    }
                }
            }
        }
        section_shot(&c, "modes-section", &format!("17-modes-{w}.png")).await;
        c.close().await.unwrap();
    }
    assert!(
        fails.is_empty(),
        "{} checks failed:\n{}",
        fails.len(),
        fails.join("\n")
    );
}
